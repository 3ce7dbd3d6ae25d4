"""The nurbs-report command: parse -> read -> figures -> sections -> write.

  nurbs-report [--verify FILE|DIR ...] [--trace FILE ...] [--bench FILE|DIR ...]
               [--baseline FILE|DIR ...] [--cyclic FILE|DIR ...] [--fail-on-regression PCT] --out DIR

Reads only the tools' JSON, traces and geometry CSVs (never their logs). Writes
DIR/index.html (figures embedded, and also beside it as PNG), DIR/summary.md and prints the
path of index.html. Exit codes: 0 done, 1 --fail-on-regression exceeded, 2 bad input.
"""
import argparse
import math
import os
import sys

from . import tables
from .cyclic import CYCLIC_HEAD, CYCLIC_NOTE, cyclic_docs, cyclic_figure, cyclic_rows
from .compare import COMPARE_HEAD, compare
from .figures import Figures, curve_figures, extra_traces_figure, motion_figure, plt
from .inputs import BadInput, bench_docs, expand, resolve, verify_runs
from .outputs import OutputDir
from .programs import PROGRAM_HEAD, PROGRAM_NOTE, program_docs, program_figure, program_rows
from .render import Document

DEFAULT_REGRESSION_PCT = 5.0  # flagged in the comparison table without --fail-on-regression

MOTION_NOTE = ("lookahead's machining time against two lower bounds on the same feed limit: the "
               "acceleration-limited, jerk-free time-optimal profile, and the jerk-limited bound (the feed "
               "around each binding minimum of the limit as far as A_max and J_max let it rise; no motion "
               "within both limits is faster than either).")
# A toolpath of many moves has the figures of its first few and the tables of all: a program of
# 1,000 arcs would take a quarter of an hour to draw (four figures a move).
MAX_FIGURED_SEGMENTS = 8
PATHS_NOTE = ("Totals over the segments of each toolpath file (G-code moves and NURBS blocks, DXF splines), in file "
              f"order. Figures are drawn for the first {MAX_FIGURED_SEGMENTS} segments of a toolpath; the tables "
              "hold every one.")


def parse_args(argv):
    ap = argparse.ArgumentParser(prog="nurbs-report", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--verify", nargs="+", default=[], metavar="FILE|DIR", help="nurbs-verify --json output")
    ap.add_argument("--trace", nargs="+", default=[], metavar="FILE",
                    help="traces to plot besides those the verify JSON files name (found on their own)")
    ap.add_argument("--bench", nargs="+", default=[], metavar="FILE|DIR", help="nurbs-bench JSON (contender)")
    ap.add_argument("--baseline", nargs="+", default=[], metavar="FILE|DIR",
                    help="nurbs-bench JSON to compare against")
    ap.add_argument("--cyclic", nargs="+", default=[], metavar="FILE|DIR",
                    help="nurbs-cyclic JSON: the interpolator in a periodic real-time thread")
    ap.add_argument("--fail-on-regression", type=float, metavar="PCT",
                    help="exit 1 if a benchmark is slower than the baseline by more than PCT percent")
    ap.add_argument("--out", required=True, metavar="DIR")
    ap.add_argument("--title", default="NURBS interpolation report")
    return ap.parse_args(argv)


class Inputs:
    """Everything the report reads, checked."""

    def __init__(self, args):
        verify_files = expand(args.verify, "*.json")
        self.runs, self.contexts, self.paths = verify_runs(verify_files)
        self.programs = program_docs(verify_files)
        self.benches = bench_docs(expand(args.bench, "*.json") + [f for f in verify_files if f.endswith(".json")])
        self.baselines = bench_docs(expand(args.baseline, "*.json"))
        self.cyclic = cyclic_docs(expand(args.cyclic, "*.json"), [p for p in args.cyclic if os.path.isfile(p)])
        for t in args.trace:
            if not os.path.isfile(t):
                raise BadInput(f"{t}: no such trace")
        if not self.runs and not self.benches and not self.cyclic:
            raise BadInput("nothing to report: give --verify, --bench and/or --cyclic files")
        pct = args.fail_on_regression
        if pct is not None and not (math.isfinite(pct) and pct >= 0):
            raise BadInput(f"--fail-on-regression: value {pct} must be a number >= 0")
        named = {os.path.realpath(p) for p in (resolve(r["trace_file"], r["_source"]) for r in self.runs
                                               if r.get("trace_file")) if p}
        self.extra_traces = [t for t in args.trace if os.path.realpath(t) not in named]


# What a field of the wrong kind raises in a row builder or a figure (a list where an object goes,
# a string where a number goes, a missing key): one line and exit 2, never a traceback.
READ_ERRORS = (KeyError, TypeError, ValueError, IndexError, AttributeError, ZeroDivisionError, OSError,
               RecursionError, MemoryError)
RUN_TABLES = (tables.accuracy_rows, tables.kinematics_rows, tables.motion_rows, tables.plugin_rows,
              tables.plugin_message_rows)


def check_rows(inputs):
    """Every table's rows of each input alone, so that a field of the wrong kind is named with
    its file and run (the checks of inputs.py cover the fields every table reads)."""
    def named(where, build, *args):
        try:
            build(*args)
        except READ_ERRORS as e:
            raise BadInput(f"{where}: {type(e).__name__} {str(e)[:120]} (in the {build.__name__} table)")
    for r in inputs.runs:
        for build in RUN_TABLES:
            named(f"{r['_source']}: run {r['_index']}", build, [r])
    for path, doc in inputs.benches + inputs.baselines:
        named(path, tables.timing_rows, doc)
        named(path, tables.context_rows, [], [(path, doc)])
    for path, context in inputs.contexts:
        if not isinstance(context, dict):
            raise BadInput(f"{path}: 'context' is not an object")
    for path, doc in inputs.cyclic:
        named(path, cyclic_rows, [(path, doc)])


def make_figures(inputs, out):
    figs = Figures(out)
    for curve in sorted({r["curve"] for r in inputs.runs}, key=tables.program_order):
        runs = [r for r in inputs.runs if r["curve"] == curve and r.get("segment", 1) <= MAX_FIGURED_SEGMENTS]
        if not runs:
            continue
        curve_figures(figs, curve, runs)
        motion_figure(figs, curve, runs)
    for path, rec, trace in inputs.programs:
        program_figure(figs, plt, path, rec, trace)
    if inputs.extra_traces:
        extra_traces_figure(figs, inputs.extra_traces)
    if inputs.cyclic:
        cyclic_figure(figs, inputs.cyclic, plt)
    return figs


def accuracy_sections(doc, inputs):
    acc = tables.accuracy_rows(inputs.runs)
    over = sum(1 for r in acc if r["flag"])
    note = f"{over} of {len(acc)} runs exceed their chord tolerance (flagged)." if over else \
        "No run exceeds its chord tolerance."
    if any(tables.CERTIFIED_MARK in r["cells"][6] for r in acc):
        note += (f" {tables.CERTIFIED_MARK}: the digits the certified reference's enclosure decides (both of its"
                 " ends agree on them).")
    # A recorded program leads with the program: its row, its worst corners, its figure's path.
    if inputs.programs:
        doc.section("Whole programs (recorded)", PROGRAM_HEAD, program_rows(inputs.programs), PROGRAM_NOTE)
    doc.section("Accuracy", tables.ACCURACY_HEAD, acc, note)
    if inputs.paths:
        doc.section("Toolpaths", tables.PATHS_HEAD, tables.path_rows(inputs.paths), PATHS_NOTE)
    kin = tables.kinematics_rows(inputs.runs)
    if kin:
        doc.section("Kinematics", tables.KINEMATICS_HEAD, kin)
    mot = tables.motion_rows(inputs.runs)
    if mot:
        doc.section("Motion (lookahead)", tables.MOTION_HEAD, mot, MOTION_NOTE)
    plugins = tables.plugin_rows(inputs.runs)
    if plugins:
        doc.section("Plug-ins", tables.PLUGIN_HEAD, plugins,
                    "What was measured: each plug-in by its file's SHA-256; its heap allocations in step() are a "
                    "real-time property, judged apart from the accuracy; what it said and printed is below.")
    said = tables.plugin_message_rows(inputs.runs)
    if said:
        doc.section("Plug-in messages", tables.PLUGIN_MESSAGE_HEAD, said,
                    "Each period's message a plug-in wrote, and the lines it printed on stdout (kept out of the "
                    "tools' output), as nurbs-verify kept the first of them.")


def timing_sections(doc, inputs):
    for path, bench in inputs.benches:
        rows = tables.timing_rows(bench)
        if rows:
            label = os.path.basename(path) + (", emulated: not a hardware figure" if tables.is_emulated(bench) else "")
            doc.section(f"Timing ({label})", tables.TIMING_HEAD, rows)
    if len(inputs.benches) >= 2:
        head, rows, note = tables.targets_table(inputs.benches)
        doc.section("Targets", head, rows, note)
    if inputs.cyclic:
        doc.section("Real-time loop (nurbs-cyclic)", CYCLIC_HEAD, cyclic_rows(inputs.cyclic), CYCLIC_NOTE)


def comparison_sections(doc, inputs, fail_pct):
    """Every baseline against every contender; returns the exit status (1: a regression over fail_pct)."""
    status = 0
    for bpath, bdoc in inputs.baselines:
        for npath, ndoc in inputs.benches:
            rows, regressions = compare(bdoc, ndoc, fail_pct if fail_pct is not None else DEFAULT_REGRESSION_PCT)
            note = "Regressions: " + ", ".join(f"{n} ({c:+.1f}%)" for n, c in regressions) if regressions else None
            doc.section(f"Comparison: {os.path.basename(bpath)} → {os.path.basename(npath)}", COMPARE_HEAD, rows,
                        note, "over")
            if regressions and fail_pct is not None:
                status = 1
                for n, c in regressions:
                    print(f"nurbs-report: regression {n}: {c:+.1f}% (limit {fail_pct:g}%)", file=sys.stderr)
    return status


def build(args):
    """The report, read and laid out: (its folder, the document, the exit status)."""
    inputs = Inputs(args)
    check_rows(inputs)
    if os.path.exists(args.out) and not os.path.isdir(args.out):
        raise BadInput(f"--out: '{args.out}' is a file, not a folder")
    os.makedirs(args.out, exist_ok=True)
    out = OutputDir(args.out)
    figs = make_figures(inputs, out)
    doc = Document(args.title)
    doc.section("Runs", tables.CONTEXT_HEAD, tables.context_rows(inputs.contexts, inputs.benches + inputs.baselines))
    if inputs.runs:
        accuracy_sections(doc, inputs)
    doc.figures(figs.items)
    timing_sections(doc, inputs)
    return out, doc, comparison_sections(doc, inputs, args.fail_on_regression)


def main(argv=None):
    args = parse_args(argv)
    try:
        out, doc, status = build(args)
    except BadInput as e:
        print(f"nurbs-report: {e}", file=sys.stderr)
        return 2
    except READ_ERRORS as e:
        # Inputs the checks let through (an odd field deep in a trace or a comparison).
        print(f"nurbs-report: cannot read the inputs: {type(e).__name__}: {str(e)[:200]}", file=sys.stderr)
        return 2
    try:
        print(doc.write(out))
    except OSError as e:
        print(f"nurbs-report: --out: cannot write the report: {e}", file=sys.stderr)
        return 2
    if out.replaced_note():
        print(out.replaced_note(), file=sys.stderr)
    return status
