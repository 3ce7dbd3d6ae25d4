#!/usr/bin/python3
"""The table of ci/linuxcnc (docs/linuxcnc.md): LinuxCNC's recordings beside the suite's variants.

  summarize.py OUT      reads OUT/NAME-linuxcnc.json and OUT/NAME-suite.json (nurbs-verify --json)
                        and prints Markdown tables, the first a row per program x interpolator.

Every figure is nurbs-verify's, over the moves of the program (rapids are none): contour error (a
sample's distance from the curve; for the suite's variants the commanded point's, rounding only),
chord error (the curve's largest distance
from the segment between two successive samples), steps over 1 um, machining time (periods in the
segments x T) and, for LinuxCNC, the time-optimal bound on the same curves under its 2,000 mm/s^2
(nurbs-verify --accel), feed fluctuation |arc / (V T) - 1| and tangential acceleration from the arcs.

A second table has each recording as a whole program: its moves and samples, the largest contour
error, the worst corner's cut against the G64 P in force there, the largest axis acceleration
against the INI's limit, and the time over its passes against their time at F. A third has every
corner of the corner sweep.
"""

import json
import math
import pathlib
import sys

# The whole-program table is the report's own (one place for its figures).
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "reports"))
from nurbs_report.programs import PROGRAM_HEAD, program_docs, program_rows  # noqa: E402


def totals(runs):
    """One row's figures over the segment runs of one interpolator."""
    steps = sum(r["steps"] for r in runs)
    recorded = runs[0]["variant"] == "recorded"
    # A sample's distance from the curve for a stream; a variant commands C(u), off it by rounding.
    contour_max = max(r["contour_error_max_mm"] if recorded else r["eval_error_max_mm"] for r in runs)
    contour_rms = (math.sqrt(sum(r["contour_error_rms_mm"] ** 2 * (r["steps"] + 1) for r in runs) /
                             sum(r["steps"] + 1 for r in runs)) if recorded else None)
    return {
        "contour_max_um": contour_max * 1e3,
        "contour_rms_um": None if contour_rms is None else contour_rms * 1e3,
        "chord_max_um": max(r["chord_error_max_mm"] for r in runs) * 1e3,
        "chord_rms_um": math.sqrt(sum(r["chord_error_rms_mm"] ** 2 * r["steps"] for r in runs) / steps) * 1e3,
        "over": sum(r["steps_over_tol"] or 0 for r in runs),
        "time_s": sum(r["duration_s"] for r in runs),
        "bound_s": sum(r["time_bound_s"] for r in runs) if all("time_bound_s" in r for r in runs) else None,
        "fluct_max": max(r["feed_fluctuation_max"] for r in runs),
        "fluct_rms": math.sqrt(sum(r["feed_fluctuation_rms"] ** 2 * r["steps"] for r in runs) / steps),
        "accel_max": max(r["accel_max_mm_s2"] for r in runs),
        "segments": len(runs),
    }


def rows(out):
    for recorded_file in sorted(out.glob("*-linuxcnc.json")):
        name = recorded_file.name[: -len("-linuxcnc.json")]
        recorded = json.loads(recorded_file.read_text())
        runs = recorded["runs"]
        yield name, runs[0]["feed_mm_s"], "LinuxCNC 2.9", totals(runs), recorded["recorded"]
        suite_file = out / f"{name}-suite.json"
        if suite_file.exists():
            suite = json.loads(suite_file.read_text())["runs"]
            for variant in ("chord-limited", "chord-exact"):
                mine = [r for r in suite if r["variant"] == variant]
                if mine:
                    yield name, mine[0]["feed_mm_s"], variant, totals(mine), None


def number(v, fmt):
    return "-" if v is None else format(v, fmt)


def main():
    if len(sys.argv) != 2 or not pathlib.Path(sys.argv[1]).is_dir():
        print("usage: summarize.py OUT (the folder ci/linuxcnc writes)", file=sys.stderr)
        sys.exit(2)
    out = pathlib.Path(sys.argv[1])
    print("| program | feed (mm/s) | interpolator | max contour (um) | RMS contour (um) | max chord (um) | "
          "RMS chord (um) | steps over 1 um | time (s) | time bound (s) | max feed fluct. | RMS feed fluct. | "
          "max tang. accel (mm/s^2) |")
    print("|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    notes = []
    for name, feed, who, t, rec in rows(out):
        print(f"| {name} | {feed:g} | {who} | {number(t['contour_max_um'], '.4g')} | "
              f"{number(t['contour_rms_um'], '.4g')} | {t['chord_max_um']:.4g} | {t['chord_rms_um']:.4g} | "
              f"{t['over']} | {t['time_s']:.3f} | {number(t['bound_s'], '.3f')} | {t['fluct_max']:.3g} | "
              f"{t['fluct_rms']:.3g} | "
              f"{t['accel_max']:.4g} |")
        if rec:
            notes.append(f"{name}: {rec['samples']} samples, {rec['segments_matched']} of "
                         f"{rec['segments_in_program']} moves matched, {rec['samples_outside_curves']} "
                         f"samples outside them{'; FAILED: ' + '; '.join(rec['failures']) if rec['failures'] else ''}")
    print()
    for n in notes:
        print(f"- {n}")
    print()
    whole_programs(out)
    print()
    corner_sweep(out)


def whole_programs(out):
    """The report's table of whole programs (nurbs_report.programs), as Markdown."""
    rows = program_rows(program_docs(sorted(str(f) for f in out.glob("*-linuxcnc.json"))))
    print("| " + " | ".join(PROGRAM_HEAD) + " |")
    print("|---|" + "---:|" * (len(PROGRAM_HEAD) - 1))
    for row in rows:
        print("| " + " | ".join(row["cells"]) + " |")


def corner_sweep(out):
    print("| program | line | turn (deg) | G64 P (mm) | blend off the path (mm) | / P | polyline to corner (mm) |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for recorded_file in sorted(out.glob("corners-*-linuxcnc.json")):
        for c in json.loads(recorded_file.read_text())["recorded"]["program"]["corners"]:
            print(f"| {recorded_file.name[: -len('-linuxcnc.json')]} | {c['line']} | {c['turn_deg']:.4g} | "
                  f"{number(c['tolerance_mm'], 'g')} | {c['deviation_mm']:.6f} | {number(c['ratio'], '.3f')} | "
                  f"{c['closest_mm']:.6f} |")


if __name__ == "__main__":
    main()
