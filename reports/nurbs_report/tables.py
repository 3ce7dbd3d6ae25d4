"""The report's tables: rows built from the tools' JSON, one function per table, each with
its header (units in the column names)."""
import os
import re

import numpy as np


def program_order(name):
    """A sort key that puts a program's moves in their order: "part 2" before "part 10"."""
    return [(0, int(t), "") if t.isdigit() else (1, 0, t) for t in re.findall(r"\d+|\D+", name)]


def run_order(r):
    """Runs by curve (in program order), variant, scalar type and feed."""
    return program_order(r["curve"]), r["variant"], r.get("scalar", "double"), r["feed_mm_s"]


def fmt(v, spec):
    return "-" if v is None else format(v, spec)


def decided(run, key, scale, spec):
    """A figure with the digits its enclosure decides: the most significant digits on which both
    ends agree (at least those of `spec`'s format, where they agree on them too), then a mark;
    without an enclosure (mp50, older files) the figure in `spec`. An enclosure that decides not
    even one digit is shown as [lo, hi]."""
    v, lo, hi = run.get(key), run.get(key + "_lo"), run.get(key + "_hi")
    if v is None or lo is None or hi is None or run.get("reference_tier") != "certified":
        return fmt(None if v is None else v * scale, spec)
    lo, hi = lo * scale, hi * scale
    digits = 0
    for n in range(1, 16):
        if format(lo, f".{n}g") != format(hi, f".{n}g"):
            break
        digits = n
    if digits == 0:
        return f"[{lo:.3g}, {hi:.3g}]"
    return format(hi, f".{digits}g") + CERTIFIED_MARK


# Marks a figure whose shown digits are certified (its enclosure decides them).
CERTIFIED_MARK = "†"


def reference_of(run):
    """Which reference tier measured a run, with the steps it left undecided, to its wide arithmetic
    or to the fallback."""
    tier = run.get("reference_tier", "mp50")
    notes = []
    if run.get("steps_undecided"):
        notes.append(f"{run['steps_undecided']} undecided")
    if run.get("steps_by_wide"):
        notes.append(f"{run['steps_by_wide']} in wide intervals")
    if run.get("steps_by_fallback"):
        notes.append(f"{run['steps_by_fallback']} by mp50")
    if run.get("feet_by_wide"):
        notes.append(f"{run['feet_by_wide']} feet in wide intervals")
    if run.get("feet_by_fallback"):
        notes.append(f"{run['feet_by_fallback']} feet by mp50")
    return tier + (f" ({', '.join(notes)})" if notes else "")


def accuracy_rows(runs):
    rows = []
    for r in sorted(runs, key=run_order):
        tol = r.get("chord_tol_mm")
        over_tol = tol is not None and r["chord_error_max_mm"] > tol
        rows.append({
            "cells": [r["curve"], r["variant"], r.get("scalar", "double"), fmt(r["feed_mm_s"], "g"),
                      fmt(r["period_s"] * 1e3, "g"), fmt(tol * 1e3 if tol else None, "g"),
                      decided(r, "chord_error_max_mm", 1e3, ".4f"), fmt(r["chord_error_rms_mm"] * 1e3, ".4f"),
                      contour_max_um(r),
                      fmt(r.get("steps_over_tol"), "d"), fmt(r["feed_fluctuation_max"], ".3e"),
                      fmt(r["feed_fluctuation_rms"], ".3e"), fmt(r["feed_min_mm_s"], ".3f"),
                      fmt(r["duration_s"], ".3f"), reference_of(r), inputs_of(r)],
            "flag": over_tol, "flag_cells": (6, 9)})  # max chord, steps over tol
    return rows


def inputs_of(run):
    """The input files that hold a run (several where two hold it alike), by their names."""
    return ", ".join(os.path.basename(p) for p in run.get("_sources", [run.get("_source", "")]))


def plugin_rows(runs):
    """Each plug-in measured, once: its name, file, SHA-256 and heap allocations in step() over
    its runs (a real-time property, apart from the accuracy; nurbs-verify --plugin)."""
    seen = {}
    for r in runs:
        p = r.get("plugin")
        if not (isinstance(p, dict) and p.get("sha256")):
            continue
        row = seen.setdefault((p.get("name"), p["sha256"]), {"cells": [str(p.get("name")), str(p.get("file")),
                                                                       p["sha256"]], "allocs": 0, "steps": 0,
                                                             "counted": True, "messages": 0, "printed": 0})
        row["messages"] += p.get("message_count") or 0
        row["printed"] += p.get("printed_lines") or 0
        if p.get("step_allocations") is None:
            row["counted"] = False
        else:
            row["allocs"] += p["step_allocations"]
            row["steps"] += r.get("steps") or 0
    rows = []
    for k in sorted(seen):
        row = seen[k]
        counted = "not counted" if not row["counted"] else f"{row['allocs']} in {row['steps']} periods"
        rows.append(row["cells"] + [counted, row["messages"], row["printed"]])
    return rows


PLUGIN_HEAD = ["plug-in", "file", "SHA-256", "allocations in step()", "messages", "lines printed on stdout"]


def plugin_message_rows(runs):
    """What each plug-in run said: its periods' messages (the first kept by nurbs-verify) and the
    first lines it printed on stdout, one row each."""
    rows = []
    for r in runs:
        p = r.get("plugin")
        if not isinstance(p, dict):
            continue
        where = [str(p.get("name")), str(r.get("curve")), fmt(r.get("feed_mm_s"), ".6g")]
        for m in p.get("messages") or []:
            rows.append(where + [str(m.get("period")), "message", str(m.get("text"))])
        for line in p.get("printed") or []:
            rows.append(where + ["", "stdout", str(line)])
    return rows


PLUGIN_MESSAGE_HEAD = ["plug-in", "curve", "feed (mm/s)", "period", "kind", "text"]


def contour_max_um(run):
    """A recorded stream's largest distance from the curve; a variant's commanded points' (rounding),
    in um, with the digits its enclosure decides where the run is certified."""
    # By source: a stream has samples and no commanded C(u); a variant has C(u) and no samples.
    return decided(run, "contour_error_max_mm" if run.get("variant") == "recorded" else "eval_error_max_mm", 1e3,
                   ".4g")


ACCURACY_HEAD = ["curve", "variant", "scalar", "feed (mm/s)", "T (ms)", "e_max (µm)", "max chord (µm)",
                 "RMS chord (µm)", "max contour (µm)", "steps over tol", "max feed fluct.", "RMS feed fluct.",
                 "min feed (mm/s)", "duration (s)", "reference", "input"]


def path_rows(paths):
    """The totals nurbs-verify gives for each toolpath of several curves, one row each."""
    rows = []
    for p in paths:
        over = p.get("steps_over_tol")
        rows.append({"cells": [os.path.basename(p["toolpath_file"]), p["variant"], fmt(p["feed_mm_s"], "g"),
                               fmt(p["period_s"] * 1e3, "g"), str(p["segments"]), str(p["steps"]),
                               fmt(p.get("duration_s"), ".3f"), fmt(p["chord_error_max_mm"] * 1e3, ".4f"),
                               fmt((p.get("chord_error_rms_mm") or 0) * 1e3, ".4f"), "-" if over is None else str(over),
                               fmt(p.get("feed_fluctuation_max"), ".3e")],
                     "flag": bool(over), "flag_cells": [9]})
    return rows


PATHS_HEAD = ["toolpath", "variant", "feed (mm/s)", "T (ms)", "segments", "steps", "duration (s)",
              "max chord (µm)", "RMS chord (µm)", "steps over tol", "max feed fluct."]


def kinematics_rows(runs):
    rows = []
    for r in sorted(runs, key=run_order):
        if "accel_max_mm_s2" not in r:
            continue
        rows.append([r["curve"], r["variant"], r.get("scalar", "double"), fmt(r["feed_mm_s"], "g"),
                     fmt(r["accel_max_mm_s2"], ".0f"), fmt(r["jerk_max_mm_s3"], ".3g"),
                     fmt(r["normal_accel_max_mm_s2"], ".0f"), fmt(r.get("execution_rate"), ".9f"),
                     fmt(r.get("end_residual_mm"), ".2e"), fmt(r.get("knot_crossing_steps"), "d"),
                     fmt(r["knot_crossing_feed_fluctuation_max"], ".3e")
                     if r.get("knot_crossing_feed_fluctuation_max") is not None else "-"])
    return rows


KINEMATICS_HEAD = ["curve", "variant", "scalar", "feed (mm/s)", "max tang. accel (mm/s²)", "max jerk (mm/s³)",
                   "max normal accel (mm/s²)", "execution rate", "end residual (mm)", "steps across knots ≥ p",
                   "their max feed fluct."]


def motion_rows(runs):
    rows = []
    for r in runs:
        if r["variant"] != "lookahead" or "motion_limits" not in r:
            continue
        lim = r["motion_limits"]
        rows.append([r["curve"], fmt(r["feed_mm_s"], "g"), fmt(lim["accel_mm_s2"], "g"), fmt(lim["jerk_mm_s3"], "g"),
                     fmt(lim.get("normal_accel_mm_s2") or None, "g"), fmt(r["duration_s"], ".3f"),
                     fmt(r.get("time_bound_s"), ".3f"), fmt(100 * r["time_over_bound"], "+.1f") + " %",
                     fmt(r.get("time_bound_jerk_s"), ".3f"),
                     fmt(100 * r["time_over_jerk_bound"], "+.1f") + " %" if "time_over_jerk_bound" in r else "-",
                     fmt(r["accel_max_mm_s2"], ".0f"), fmt(r["jerk_max_mm_s3"], ".4g"),
                     fmt(r["chord_error_max_mm"] * 1e3, ".4f"), fmt(r.get("start_feed_mm_s"), ".3f"),
                     fmt(r.get("end_feed_mm_s"), ".3f")])
    return rows


MOTION_HEAD = ["curve", "V_max (mm/s)", "A_max (mm/s²)", "J_max (mm/s³)", "A_n,max (mm/s²)", "time (s)",
               "jerk-free bound (s)", "over it", "jerk-limited bound (s)", "over it", "max accel (mm/s²)",
               "max jerk (mm/s³)",
               "max chord (µm)", "start feed (mm/s)", "end feed (mm/s)"]


def bench_index(doc):
    """name -> benchmark entry (iterations only, not aggregates), repetitions grouped."""
    out = {}
    for b in doc["benchmarks"]:
        if b.get("run_type", "iteration") != "iteration":
            continue
        name = b["name"].replace("/manual_time", "")
        name = name.split("/iterations:")[0] if "/iterations:" in name else name
        out.setdefault(name, []).append(b)
    return out


def stat(entries, key):
    vals = [e[key] for e in entries if key in e]
    return float(np.median(vals)) if vals else None


def timing_rows(doc):
    idx = bench_index(doc)
    rows = []
    for name in sorted(idx):
        if not name.startswith("period/") or not name.endswith("/warm"):
            continue
        _, variant, scalar, curve, _ = name.split("/")
        e = idx[name]
        med, p99, mx = stat(e, "p50_ns"), stat(e, "p99_ns"), stat(e, "max_ns")
        mean = stat(e, "ns_per_period")
        scalar_cl = stat(idx.get(f"period/chord-limited/{scalar}/{curve}/warm", []), "ns_per_period")
        peers = []
        if variant == "chord-limited" and scalar == "double":
            for pname in sorted(idx):
                if pname.startswith("peer/") and pname.endswith(f"/period/{curve}"):
                    pv = stat(idx[pname], "ns_per_period")
                    peers.append(f"{pname.split('/')[1]} {pv / mean:.2f}x")
        rows.append([variant, scalar, curve, fmt(med, ".1f"), fmt(p99, ".1f"), fmt(mx, ".0f"),
                     fmt(mean / scalar_cl if scalar_cl else None, ".2f"), ", ".join(peers) or "-",
                     fmt(p99 / 1e6 * 100 if p99 else None, ".4f"), fmt(p99 / 250e3 * 100 if p99 else None, ".4f"),
                     fmt(p99 / 125e3 * 100 if p99 else None, ".4f")])
    return rows


TIMING_HEAD = ["variant", "scalar", "curve", "p50 (ns)", "p99 (ns)", "max (ns)", "mean / chord-limited",
               "peer period / ours", "p99 % of 1 ms", "% of 250 µs", "% of 125 µs"]


def target_label(doc):
    """"x86_64 AMD EPYC 9R14", or "aarch64 (emulated on AMD EPYC 9R14)": under qemu-user
    the CPU the context names is the host's."""
    c = doc.get("context", {})
    target, cpu = c.get("nurbs_target", "?"), c.get("nurbs_cpu", "")
    if is_emulated(doc):
        return f"{target} (emulated on {cpu or 'an unnamed host'})"
    return f"{target} {cpu}".strip()


def is_emulated(doc):
    return doc.get("context", {}).get("nurbs_emulated", "no") != "no"


def targets_table(benches):
    """One row per warm period and batched benchmark, one column per nurbs-bench file (each a
    machine, or an architecture under emulation): the median ns per period, and each file
    against the first. Emulated columns are marked and their figures are an emulator's, not
    the target's."""
    idx = [bench_index(doc) for _, doc in benches]
    names = sorted({n for i in idx for n in i
                    if (n.startswith("period/") and n.endswith("/warm")) or n.startswith("batched/")})
    head = ["benchmark"]
    for k, (path, doc) in enumerate(benches):
        head.append(f"{target_label(doc)} ({os.path.basename(path)}), ns")
        if k:
            head.append("/ first")
    rows = []
    for name in names:
        cells, first = [name], None
        for k, i in enumerate(idx):
            v = stat(i.get(name, []), "ns_per_period")
            if k == 0:
                first = v
            cells.append(fmt(v, ".1f"))
            if k:
                cells.append(fmt(v / first if v is not None and first else None, ".2f"))
        rows.append(cells)
    emulated = [target_label(doc) for _, doc in benches if is_emulated(doc)]
    note = ("Median ns per period of each file's warm periods and batched channels. "
            + (f"Emulated: {', '.join(emulated)}: timings of an emulator running the target's code, "
               "not hardware figures (they compare nothing but the emulator). " if emulated else "")
            + "Every file's CPU and build are in the Runs table.")
    return head, rows, note


def context_rows(contexts, benches):
    rows = []
    for path, c in contexts:
        rows.append([os.path.basename(path), c.get("tool", "nurbs-verify"), c.get("machine", "-"), c.get("cpu", "-"),
                     c.get("compiler", "-"), (c.get("build_type", "-") + " " + c.get("flags", "")).strip(),
                     c.get("commit", "-"), c.get("date_utc", "-")])
    for path, d in benches:
        c = d.get("context", {})
        emulated = " (emulated)" if c.get("nurbs_emulated", "no") != "no" else ""
        rows.append([os.path.basename(path), "nurbs-bench", c.get("nurbs_target", "-") + emulated,
                     c.get("nurbs_cpu", "-"), c.get("nurbs_compiler", "-"),
                     c.get("nurbs_build_type", "-") + " " + c.get("nurbs_flags", "").strip(),
                     c.get("nurbs_commit", "-"), c.get("date", "-")])
    return rows


CONTEXT_HEAD = ["file", "tool", "machine", "CPU", "compiler", "build / flags", "commit", "date"]
