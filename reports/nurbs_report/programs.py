"""Whole programs measured from a controller's stream (nurbs-verify --recorded, its
"recorded"."program" object): a table of each program's corners, axes and time, and a figure of
the path, its samples coloured by their contour error, beside the worst corners zoomed."""

import csv
import os

import numpy as np

from .inputs import MAX_CSV_BYTES, BadInput, load_json, regular_file, resolve

PROGRAM_HEAD = ["stream", "moves", "samples", "max contour (µm)", "corners", "worst blend: off the path / G64 P",
                "max axis accel / limit (mm/s²)", "time / time at F (s)", "failures"]
PROGRAM_NOTE = ("A corner's blend is held to the G64 P in force there: its samples' largest distance from the "
                "programmed path (a blend over P fails the run). Axes from the samples' differences against the "
                "machine's limits; time over the passes against each move's samples at F, from rest to rest.")
ZOOMED_CORNERS = 2


def program_docs(files):
    """(file, its "recorded" object) for each nurbs-verify JSON of a stream with program figures."""
    out = []
    for path in files:
        doc = load_json(path)
        rec = doc.get("recorded") if isinstance(doc, dict) else None
        if not isinstance(rec, dict) or not isinstance(rec.get("program"), dict):
            continue
        program = rec["program"]
        for key in ("corners", "axes", "passes"):
            if not isinstance(program.get(key), list):
                raise BadInput(f"{path}: recorded.program.{key} is not a list")
        trace = next((r.get("trace_file") for r in doc.get("runs", []) if isinstance(r, dict) and r.get("trace_file")),
                     None)
        out.append((path, rec, resolve(trace, path) if trace else None))
    return out


def worst(corners):
    rated = [c for c in corners if c.get("ratio") is not None]
    if rated:
        return sorted(rated, key=lambda c: -c["ratio"])
    return sorted(corners, key=lambda c: -c["deviation_mm"])


def program_rows(programs):
    rows = []
    for path, rec, _ in programs:
        p = rec["program"]
        corners = worst(p["corners"])
        if corners and corners[0].get("ratio") is not None:
            c = corners[0]
            blend = (f"{c['deviation_mm'] * 1e3:.4g} / {c['tolerance_mm'] * 1e3:.4g} µm = {c['ratio']:.3f} "
                     f"(line {c['line']})")
        elif corners:
            blend = f"{corners[0]['deviation_mm'] * 1e3:.4g} µm, no P (line {corners[0]['line']})"
        else:
            blend = "-"
        a = max(p["axes"], key=lambda x: x["accel_max_mm_s2"]) if p["axes"] else None
        accel = "-"
        if a is not None:
            limit = a["accel_limit_mm_s2"]
            accel = f"{a['accel_max_mm_s2']:.5g} / {'-' if limit is None else format(limit, '.5g')} ({a['axis']})"
        time = sum(s["time_s"] for s in p["passes"])
        bound = sum(s["bound_s"] for s in p["passes"])
        failures = rec.get("failures", [])
        rows.append({"cells": [os.path.basename(rec["stream_file"]), str(rec["segments_in_program"]),
                               str(rec["samples"]), f"{rec['contour_error_max_mm'] * 1e3:.4g}",
                               str(len(p["corners"])), blend, accel,
                               f"{time:.3f} / {bound:.3f}" + (f" = {time / bound:.3f}" if bound else ""),
                               str(len(failures))],
                     "flag": bool(failures) or any(c.get("over") for c in p["corners"]), "flag_cells": [5, 8]})
    return rows


def stream_trace(trace):
    """x, y and contour error (µm; NaN for samples outside every move) of a recorded stream's trace."""
    regular_file(trace, MAX_CSV_BYTES, "trace")
    xs, ys, cs = [], [], []
    with open(trace, newline="") as f:
        reader = csv.reader(f)
        header = next(reader, [])
        at = {n: i for i, n in enumerate(header)}
        if not all(k in at for k in ("x", "y", "contour_mm")):
            raise BadInput(f"{trace}: not a recorded stream's trace (no x, y and contour_mm columns)")
        for line, row in enumerate(reader, start=2):
            try:
                xs.append(float(row[at["x"]]))
                ys.append(float(row[at["y"]]))
                cs.append(float(row[at["contour_mm"]]) * 1e3 if row[at["contour_mm"]] else np.nan)
            except (IndexError, ValueError):
                raise BadInput(f"{trace}:{line}: not a number in x, y or contour_mm")
    return np.array(xs), np.array(ys), np.array(cs)


def program_figure(figs, plt, path, rec, trace):
    """The stream's path coloured by contour error, and its worst corners zoomed."""
    if not trace:
        return
    x, y, contour = stream_trace(trace)
    corners = worst(rec["program"]["corners"])[:ZOOMED_CORNERS]
    fig, axes = plt.subplots(1, 1 + len(corners), figsize=(4.2 * (1 + len(corners)), 4.2), squeeze=False)
    axes = axes[0]
    on = np.isfinite(contour)
    axes[0].plot(x[~on], y[~on], ".", ms=0.6, color="0.75")
    dots = axes[0].scatter(x[on], y[on], c=contour[on], s=0.8, cmap="viridis")
    fig.colorbar(dots, ax=axes[0], label="contour error (µm)")
    axes[0].set_aspect("equal", adjustable="datalim")
    axes[0].set_title(os.path.basename(rec["stream_file"]), fontsize=9)
    for ax, corner in zip(axes[1:], corners):
        px, py = corner["point"][0], corner["point"][1]
        half = max(4 * corner["closest_mm"], 4 * corner["deviation_mm"], 0.005)
        near = (np.abs(x - px) < half) & (np.abs(y - py) < half)
        ax.scatter(x[near & on], y[near & on], c=contour[near & on], s=6, cmap="viridis")
        ax.plot(x[near], y[near], lw=0.5, color="0.5")
        ax.plot([px], [py], "+", color="C3", ms=10)
        ax.set_xlim(px - half, px + half)
        ax.set_ylim(py - half, py + half)
        ax.set_aspect("equal")
        tol = corner.get("tolerance_mm")
        ax.set_title(f"line {corner['line']}, {corner['turn_deg']:.0f}°: {corner['deviation_mm'] * 1e3:.3g} µm off"
                     + (f", P {tol * 1e3:g} µm" if tol else ", no P"), fontsize=9)
    stem = os.path.splitext(os.path.basename(path))[0]
    figs.add(fig, f"program-{stem}.png",
             f"{os.path.basename(rec['stream_file'])}: the samples by contour error, the worst corners zoomed "
             "(+ the programmed corner)", path)
