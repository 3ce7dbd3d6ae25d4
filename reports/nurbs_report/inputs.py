"""What the tools wrote, read: nurbs-verify's JSON with its traces and geometry CSVs,
nurbs-bench's JSON. Every defect is a BadInput naming the file."""
import array
import csv
import fnmatch
import json
import math
import os

import numpy as np

# The largest JSON file the report reads, bytes: a verify JSON of 10^4 runs is about 20 MB.
MAX_JSON_BYTES = 256 << 20
# The largest trace or geometry CSV, bytes: about 10^7 periods; read a column at a time.
MAX_CSV_BYTES = 2 << 30


class BadInput(Exception):
    """Bad input: one line naming the file and what is wrong (exit 2)."""


def expand(paths, pattern):
    """Files named, or the matching files inside named directories."""
    out = []
    for p in paths or []:
        if os.path.isdir(p):
            # Links to folders are not followed: two links to "." would make the walk endless.
            found = []
            for root, _, files in os.walk(p, followlinks=False):
                found.extend(os.path.join(root, f) for f in fnmatch.filter(files, pattern))
            out.extend(sorted(found))
        elif os.path.isfile(p):
            out.append(p)
        else:
            raise BadInput(f"{p}: no such file or directory")
    return out


def regular_file(path, limit, what):
    """Refuses what is not a regular file (a FIFO would block for ever) or is over `limit` bytes."""
    try:
        st = os.stat(path)
    except OSError as e:
        raise BadInput(f"{path}: {e.strerror}")
    if not os.path.isfile(path):
        raise BadInput(f"{path}: not a regular file")
    if st.st_size > limit:
        raise BadInput(f"{path}: {st.st_size} bytes, over the {limit >> 20} MB a {what} may have")


def load_json(path):
    regular_file(path, MAX_JSON_BYTES, "JSON result")
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)  # NaN is read: Google Benchmark writes it for counters it did not count
    except (OSError, ValueError) as e:
        raise BadInput(f"{path}: not readable JSON ({str(e)[:200]})")
    except RecursionError:
        raise BadInput(f"{path}: JSON nested too deep")


# The numbers every table reads from a run; a null (a failed run's NaN) or a string is bad input.
RUN_NUMBERS = ("feed_mm_s", "period_s", "chord_error_max_mm", "chord_error_rms_mm", "feed_fluctuation_max",
               "feed_fluctuation_rms", "feed_min_mm_s", "duration_s", "steps")
PATH_NUMBERS = ("feed_mm_s", "period_s", "segments", "steps", "chord_error_max_mm")


def non_finite(doc):
    """The key path of the first number of `doc` that is not finite (NaN, Infinity), or None.
    Only containers are stacked: a list of 5e6 counts costs no tuple or path string a count."""
    def path(at, container, key):
        if isinstance(container, list):
            return f"{at}[{key}]"
        return f"{at}.{key}" if at else str(key)
    if not isinstance(doc, (dict, list)):
        return "the top level" if isinstance(doc, float) and not math.isfinite(doc) else None
    stack = [(doc, "")]
    while stack:
        v, at = stack.pop()
        for key, item in (v.items() if isinstance(v, dict) else enumerate(v)):
            if isinstance(item, float) and not math.isfinite(item):
                return path(at, v, key)
            if isinstance(item, (dict, list)):
                stack.append((item, path(at, v, key)))
    return None


def refuse_non_finite(path, doc, tool):
    """A figure written as NaN or Infinity is no figure: the tools write none (nurbs-verify fails
    such a run), so a file with one was not written by them."""
    at = non_finite(doc)
    if at:
        raise BadInput(f"{path}: '{at}' is not a finite number ({tool} writes none)")


# The figures nurbs-verify writes with their enclosures beside them (KEY_lo, KEY_hi).
ENCLOSED = ("chord_error_max_mm", "eval_error_max_mm", "feed_fluctuation_max", "arc_length_mm", "contour_error_max_mm")


def check_numbers(path, what, index, entry, keys):
    for key in keys:
        v = entry.get(key)
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            shown = "null" if v is None else repr(v)[:40]
            raise BadInput(f"{path}: {what} {index}: '{key}' is {shown}, not a finite number"
                           + (" (a failed run: see its nurbs-verify exit code)" if v is None else ""))
    for key in ("curve", "variant"):
        if key in entry and not isinstance(entry[key], str):
            raise BadInput(f"{path}: {what} {index}: '{key}' is {repr(entry[key])[:40]}, not a string")
    tol = entry.get("chord_tol_mm")
    if tol is not None and (isinstance(tol, bool) or not isinstance(tol, (int, float)) or not math.isfinite(tol)):
        raise BadInput(f"{path}: {what} {index}: 'chord_tol_mm' is {repr(tol)[:40]}, not a finite number or null")
    for key in ("steps_over_tol", "steps_undecided", "steps_by_wide", "steps_by_fallback", "feet_by_wide",
                "feet_by_fallback"):
        count = entry.get(key)
        if count is not None and (isinstance(count, bool) or not isinstance(count, int) or count < 0):
            raise BadInput(f"{path}: {what} {index}: '{key}' is {repr(count)[:40]}, not a whole number or null")
    for key in ENCLOSED:  # an enclosure's ends, where the run has them: numbers around the figure
        lo, hi = entry.get(key + "_lo"), entry.get(key + "_hi")
        if lo is None and hi is None:
            continue
        for end, v in ((key + "_lo", lo), (key + "_hi", hi)):
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise BadInput(f"{path}: {what} {index}: '{end}' is {repr(v)[:40]}, not a finite number")
        if not lo <= hi:
            raise BadInput(f"{path}: {what} {index}: '{key}_lo' {lo!r} is above '{key}_hi' {hi!r}")
    tier = entry.get("reference_tier")
    if tier is not None and tier not in ("certified", "mp50"):
        raise BadInput(f"{path}: {what} {index}: 'reference_tier' is {repr(tier)[:40]}, not certified or mp50")



def read_columns(path, wanted, keep=None):
    """The columns `wanted` of a CSV with a header, as float arrays (8 bytes a value, whatever the
    file's size); rows for which keep(row, header index) is false are skipped. A column missing
    from the header is absent from the result."""
    regular_file(path, MAX_CSV_BYTES, "trace")
    try:
        with open(path, newline="") as f:
            reader = csv.reader(f)
            header = next(reader, [])
            at = {name: i for i, name in enumerate(header)}
            present = [c for c in wanted if c in at]
            out = {c: array.array("d") for c in present}
            for line, row in enumerate(reader, start=2):
                if keep and not keep(row, at):
                    continue
                for c in present:
                    try:
                        out[c].append(float(row[at[c]]))
                    except (IndexError, ValueError):
                        shown = repr(row[at[c]])[:40] if at[c] < len(row) else "missing"
                        raise BadInput(f"{path}:{line}: column '{c}' is {shown}, not a number")
    except OSError as e:
        raise BadInput(f"{path}: {e}")
    except csv.Error as e:
        raise BadInput(f"{path}: not a CSV file ({e})")
    return {c: np.frombuffer(v, dtype=float) if len(v) else np.array([]) for c, v in out.items()}


def resolve(path, relative_to):
    """A path recorded in a JSON file: as written, else beside the JSON, else by basename."""
    for candidate in (path, os.path.join(os.path.dirname(relative_to), path),
                      os.path.join(os.path.dirname(relative_to), os.path.basename(path))):
        if candidate and os.path.isfile(candidate):
            return candidate
    return None


def verify_runs(files):
    """Every run of every nurbs-verify JSON, with the file it came from and its context, and
    the totals of every path (a G-code or DXF file of several curves)."""
    runs, contexts, paths = [], [], []
    for path in files:
        doc = load_json(path)
        if isinstance(doc, dict) and "benchmarks" in doc:
            continue  # a bench file inside a directory of verify results
        if not isinstance(doc, dict):
            raise BadInput(f"{path}: not nurbs-verify --json output (the top level is no object)")
        refuse_non_finite(path, doc, "nurbs-verify")
        if "runs" not in doc:  # one shape, {"runs": [...]}, whatever the number of runs
            raise BadInput(f"{path}: no 'runs' list (not nurbs-verify --json output?)")
        entries = doc["runs"]
        if not isinstance(entries, list) or not all(isinstance(r, dict) for r in entries):
            raise BadInput(f"{path}: 'runs' is not a list of objects")
        for index, r in enumerate(entries):
            for key in ("curve", "variant", "feed_mm_s", "period_s", "chord_error_max_mm", "steps"):
                if key not in r:
                    raise BadInput(f"{path}: run without '{key}' (not nurbs-verify --json output?)")
            check_numbers(path, "run", index, r, RUN_NUMBERS)
            r = dict(r)
            r["_source"], r["_index"] = path, index
            runs.append(r)
        for index, p in enumerate(doc.get("paths", [])):
            for key in ("toolpath_file", "variant", "feed_mm_s", "period_s", "segments", "steps", "chord_error_max_mm"):
                if key not in p:
                    raise BadInput(f"{path}: path without '{key}' (not nurbs-verify --json output?)")
            check_numbers(path, "path", index, p, PATH_NUMBERS)
            paths.append(p)
        contexts.append((path, doc.get("context", {})))
    return same_runs_once(runs), contexts, paths


# What a run's file names and places say of where it was written, not of what was measured.
WHERE_KEYS = ("_source", "_sources", "_index", "trace_file", "geometry_file", "run_index")


def same_runs_once(runs):
    """A run that two inputs hold alike (every setting and figure equal) is one run, shown once,
    with every input that holds it in "_sources"; runs that differ keep their own rows."""
    seen, out = {}, []
    for r in runs:
        key = json.dumps({k: v for k, v in r.items() if k not in WHERE_KEYS}, sort_keys=True, default=str)
        if key in seen:
            first = seen[key]
            if r["_source"] not in first["_sources"]:
                first["_sources"].append(r["_source"])
            continue
        r["_sources"] = [r["_source"]]
        seen[key] = r
        out.append(r)
    return out


def finite_number(v):
    return not isinstance(v, bool) and isinstance(v, (int, float)) and math.isfinite(v)


BENCH_NUMBERS = ("p50_ns", "p99_ns", "max_ns", "ns_per_period")


def bench_docs(files):
    docs = []
    for path in files:
        doc = load_json(path)
        if not isinstance(doc, dict) or "benchmarks" not in doc:
            continue
        entries = doc["benchmarks"]
        if not isinstance(entries, list) or not all(isinstance(b, dict) for b in entries):
            raise BadInput(f"{path}: 'benchmarks' is not a list of objects")
        if not isinstance(doc.get("context", {}), dict):
            raise BadInput(f"{path}: 'context' is not an object")
        for i, b in enumerate(entries):
            name = b.get("name")
            if not isinstance(name, str):
                raise BadInput(f"{path}: benchmark {i}: 'name' is {repr(name)[:40]}, not a string")
            base = name.replace("/manual_time", "").split("/iterations:")[0]
            if base.startswith("period/") and base.endswith("/warm") and len(base.split("/")) != 5:
                raise BadInput(f"{path}: benchmark {i}: '{name[:80]}' is not period/VARIANT/SCALAR/CURVE/warm")
            for key in BENCH_NUMBERS:
                if key in b and not finite_number(b[key]):
                    raise BadInput(f"{path}: benchmark {i} ({name[:60]}): '{key}' is {repr(b[key])[:40]}, "
                                   "not a finite number")
        docs.append((path, doc))
    return docs


def trace_of(run):
    f = run.get("trace_file")
    if not f:
        return None
    path = resolve(f, run["_source"])
    if not path:
        return None
    regular_file(path, MAX_CSV_BYTES, "trace")
    with open(path, newline="") as f:
        header = next(csv.reader(f), [])
    if "chord_mm" not in header:
        raise BadInput(f"{path}: not a nurbs-verify trace (no chord_mm column)")
    recorded = "contour_mm" in header
    keep = None
    if recorded:  # a recorded stream's trace: this segment's steps (samples outside it have no measures)
        segment = str(run.get("segment", 1))

        def keep(row, at):
            return len(row) == len(at) and row[at["segment"]] == segment and row[at["chord_mm"]] != ""
    c = read_columns(path, ("k", "chord_mm", "feed_mm_s", "arc_mm", "contour_mm", "step_mm", "chord_mm_lo",
                            "chord_mm_hi", "contour_mm_lo", "contour_mm_hi"), keep)
    for needed in ("k", "feed_mm_s"):
        if needed not in c:
            raise BadInput(f"{path}: not a nurbs-verify trace (no {needed} column)")
    if not c["k"].size:
        return None
    out = {"t": (c["k"] + 1) * run["period_s"], "chord_um": c["chord_mm"] * 1e3, "feed": c["feed_mm_s"]}
    if "arc_mm" in c:
        out["arc"] = c["arc_mm"]
    if "chord_mm_lo" in c and "chord_mm_hi" in c:  # what is proven about each step (traces since issue 49)
        out["chord_um_lo"], out["chord_um_hi"] = c["chord_mm_lo"] * 1e3, c["chord_mm_hi"] * 1e3
    if recorded:
        out["t"] = out["t"] - out["t"][0]
        out["contour_um"] = c["contour_mm"] * 1e3
        if "contour_mm_lo" in c and "contour_mm_hi" in c:
            out["contour_um_lo"], out["contour_um_hi"] = c["contour_mm_lo"] * 1e3, c["contour_mm_hi"] * 1e3
        if "step_mm" in c:  # the stream's own steps: its motion, not its feet's
            out["step"] = c["step_mm"]
    return out


def geometry_of(run):
    f = run.get("geometry_file")
    path = resolve(f, run["_source"]) if f else None
    if not path:
        return None
    wanted = ("u", "x", "y", "z", "curvature_per_mm")
    c = read_columns(path, wanted)
    missing = [w for w in wanted if w not in c]
    if missing:
        raise BadInput(f"{path}: not a nurbs-verify geometry (no {missing[0]} column)")
    return c


def control_polygon(run):
    path = resolve(run.get("curve_file", ""), run["_source"])
    if not path or not path.endswith(".json"):
        return None  # a G-code or DXF toolpath: its curve is drawn from the geometry alone
    doc = load_json(path)
    return np.array([[p[0], p[1]] for p in doc.get("control_points", [])])
