"""What the tools wrote, read: nurbs-verify's JSON with its traces and geometry CSVs,
nurbs-bench's JSON. Every defect is a BadInput naming the file."""
import csv
import fnmatch
import json
import math
import os

import numpy as np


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


def load_json(path):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        raise BadInput(f"{path}: not readable JSON ({str(e)[:200]})")
    except RecursionError:
        raise BadInput(f"{path}: JSON nested too deep")


# The numbers every table reads from a run; a null (a failed run's NaN) or a string is bad input.
RUN_NUMBERS = ("feed_mm_s", "period_s", "chord_error_max_mm", "chord_error_rms_mm", "feed_fluctuation_max",
               "feed_fluctuation_rms", "feed_min_mm_s", "duration_s", "steps")
PATH_NUMBERS = ("feed_mm_s", "period_s", "segments", "steps", "chord_error_max_mm")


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


def read_csv(path):
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        raise BadInput(f"{path}: {e}")
    return rows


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
        if "benchmarks" in doc:
            continue  # a bench file inside a directory of verify results
        if not isinstance(doc, dict):
            raise BadInput(f"{path}: not nurbs-verify --json output (the top level is no object)")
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
            r["_source"] = path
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
WHERE_KEYS = ("_source", "_sources", "trace_file", "geometry_file", "run_index")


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


def bench_docs(files):
    docs = []
    for path in files:
        doc = load_json(path)
        if "benchmarks" not in doc:
            continue
        docs.append((path, doc))
    return docs


def trace_of(run):
    f = run.get("trace_file")
    if not f:
        return None
    path = resolve(f, run["_source"])
    if not path:
        return None
    rows = read_csv(path)
    if not rows or "chord_mm" not in rows[0]:
        raise BadInput(f"{path}: not a nurbs-verify trace (no chord_mm column)")
    recorded = "contour_mm" in rows[0]
    if recorded:  # a recorded stream's trace: this segment's steps (samples outside it have no measures)
        segment = str(run.get("segment", 1))
        rows = [r for r in rows if r.get("segment") == segment and r["chord_mm"] != ""]
        if not rows:
            return None
    try:
        k = np.array([int(r["k"]) for r in rows])
    except (KeyError, TypeError, ValueError) as e:
        raise BadInput(f"{path}: column 'k' is not a whole number in every row ({e})")
    out = {"t": (k + 1) * run["period_s"], "chord_um": np.array([float(r["chord_mm"]) for r in rows]) * 1e3,
           "feed": np.array([float(r["feed_mm_s"]) for r in rows])}
    if "arc_mm" in rows[0]:
        out["arc"] = np.array([float(r["arc_mm"]) for r in rows])
    if recorded:
        out["t"] = out["t"] - out["t"][0]
        out["contour_um"] = np.array([float(r["contour_mm"]) for r in rows]) * 1e3
    return out


def geometry_of(run):
    f = run.get("geometry_file")
    path = resolve(f, run["_source"]) if f else None
    if not path:
        return None
    rows = read_csv(path)
    return {c: np.array([float(r[c]) for r in rows]) for c in ("u", "x", "y", "z", "curvature_per_mm")}


def control_polygon(run):
    path = resolve(run.get("curve_file", ""), run["_source"])
    if not path or not path.endswith(".json"):
        return None  # a G-code or DXF toolpath: its curve is drawn from the geometry alone
    doc = load_json(path)
    return np.array([[p[0], p[1]] for p in doc.get("control_points", [])])
