"""nurbs-cyclic results: the real-time loop's table (latency, compute, total, overruns, headroom,
cyclictest's latency beside ours) and its histograms on a log count axis (cyclictest -h's 1 us bins)."""
import os

import numpy as np
from matplotlib.ticker import FuncFormatter

from .figures import literal
from .inputs import BadInput, finite_number, load_json, refuse_non_finite

CYCLIC_HEAD = ["variant", "curve", "T (µs)", "cycles", "scheduling", "load", "latency max (µs)",
               "compute max (µs)", "compute p99.99 (µs)", "total max (µs)", "total p99 (µs)", "overruns",
               "headroom (µs)", "cyclictest max (µs)", "cyclictest p99 (µs)", "interpolator share (µs)",
               "share at p99 (µs)"]
CYCLIC_NOTE = ("One interpolation period per cycle of a thread woken at absolute times every T. Latency: the "
               "wake-up after its time; compute: the period; total: both, against T. The interpolator's share is our "
               "worst total minus cyclictest's worst latency in the same session; at p99 the same of the 99th "
               "percentiles, the figure that holds where rare stalls (a hypervisor's) set both maxima. Runs marked "
               "'not real-time' ran under the normal scheduler (no SCHED_FIFO or no locked memory): not a real-time "
               "measurement.")


# Bins nurbs-cyclic writes at most: 100 ms of 1 µs bins (histogram.hpp), cyclictest's -h 10000.
MAX_BINS = 100_000
MAX_CYCLICTEST_BINS = 10_001
# The figures the table reads: (object, key); an object of None is the top level.
NUMBERS = ([("settings", "period_s"), ("overruns", "count"), ("overruns", "max_ns"), (None, "cycles")]
           + [(h, k) for h in ("latency_ns", "compute_ns", "total_ns") for k in ("max", "p99", "p9999")])
OPTIONAL_NUMBERS = ("headroom_ns", "interpolator_share_ns", "interpolator_share_p99_ns")


def check_cyclic(path, doc):
    """Every figure the table and the figure read: present, finite, of its kind; bounded lists."""
    def bad(where, v, what="a finite number"):
        raise BadInput(f"{path}: '{where}' is {'null' if v is None else repr(v)[:40]}, not {what}")
    for key in ("settings", "latency_ns", "compute_ns", "total_ns", "overruns", "histogram_us"):
        if not isinstance(doc.get(key), dict):
            raise BadInput(f"{path}: a nurbs-cyclic result without '{key}'")
    for obj, key in NUMBERS:
        v = (doc if obj is None else doc[obj]).get(key)
        if not finite_number(v):
            bad(key if obj is None else f"{obj}.{key}", v)
    for key in OPTIONAL_NUMBERS:
        if key in doc and not finite_number(doc[key]):
            bad(key, doc[key])
    for key in ("variant", "curve"):
        if not isinstance(doc["settings"].get(key), str):
            bad(f"settings.{key}", doc["settings"].get(key), "a string")
    for key in ("scheduling", "cyclictest", "load"):
        if doc.get(key) is not None and not isinstance(doc[key], dict):
            bad(key, doc[key], "an object or null")
    if doc.get("load") is not None and not isinstance(doc["load"].get("on"), str):
        bad("load.on", doc["load"].get("on"), "a string")
    lists = [(f"histogram_us.{k}", doc["histogram_us"].get(k, []), MAX_BINS) for k in ("latency", "compute", "total")]
    ct = doc.get("cyclictest") or {}
    for key in ("max_us", "p99_us"):
        if key in ct and not finite_number(ct[key]):
            bad(f"cyclictest.{key}", ct[key])
    lists.append(("cyclictest.histogram_us", ct.get("histogram_us") or [], MAX_CYCLICTEST_BINS))
    for where, counts, most in lists:
        if not isinstance(counts, list) or len(counts) > most:
            bad(where, f"{len(counts)} bins" if isinstance(counts, list) else counts,
                f"a list of at most {most} bins")
        if not all(finite_number(c) and c >= 0 for c in counts):
            bad(where, next(c for c in counts if not (finite_number(c) and c >= 0)), "a list of counts")


def cyclic_docs(files, named=()):
    """The nurbs-cyclic results among `files`; a file in `named` (given by name, not found in a
    folder) must be one."""
    docs = []
    for path in files:
        doc = load_json(path)
        if not isinstance(doc, dict) or not isinstance(doc.get("context"), dict) or \
                doc["context"].get("tool") != "nurbs-cyclic":
            if path in named:
                raise BadInput(f"{path}: not a nurbs-cyclic result (no context.tool 'nurbs-cyclic')")
            continue
        refuse_non_finite(path, doc, "nurbs-cyclic")
        check_cyclic(path, doc)
        docs.append((path, doc))
    return docs


def label(doc):
    s = doc["settings"]
    return s["variant"] + (f" x{s['channels']}" if s["variant"] == "batched" else "")


def us(ns):
    return f"{ns / 1e3:.3f}"


def cyclic_rows(docs):
    rows = []
    for _, d in docs:
        s, sched, ct = d["settings"], d.get("scheduling", {}), d.get("cyclictest") or {}
        policy = f"{sched.get('policy', '?')} {sched.get('priority', '')}".strip()
        rt = policy + (", CPU " + str(sched["cpu"]) if sched.get("cpu", -1) >= 0 else "")
        if not d.get("realtime"):
            rt += " (not real-time)"
        o = d["overruns"]
        rows.append([label(d), s["curve"], f"{s['period_s'] * 1e6:g}", d.get("cycles", 0), rt,
                     "stress-ng on " + d["load"]["on"] + " CPUs" if d.get("load") else "idle",
                     us(d["latency_ns"]["max"]), us(d["compute_ns"]["max"]), us(d["compute_ns"]["p9999"]),
                     us(d["total_ns"]["max"]), us(d["total_ns"]["p99"]), f"{o['count']} (worst +{us(o['max_ns'])})",
                     us(d.get("headroom_ns", 0)), f"{ct['max_us']:g}" if "max_us" in ct else "—",
                     f"{ct['p99_us']:g}" if "p99_us" in ct else "—",
                     us(d["interpolator_share_ns"]) if "interpolator_share_ns" in d else "—",
                     us(d["interpolator_share_p99_ns"]) if "interpolator_share_p99_ns" in d else "—"])
    return rows


def cyclic_figure(figs, docs, plt):
    """Per run: latency, compute and total per 1 us bin (counts on a log axis), cyclictest's
    latency beside them, T marked."""
    for i, (path, d) in enumerate(docs):
        h, s = d["histogram_us"], d["settings"]
        fig, ax = plt.subplots(figsize=(7.0, 3.4))
        series = [(h.get(k, []), c, k, "-") for k, c in (("latency", "C0"), ("compute", "C2"), ("total", "C3"))]
        series.append(((d.get("cyclictest") or {}).get("histogram_us") or [], "0.5", "cyclictest latency", "--"))
        for counts, color, name, style in series:
            counts = np.asarray(counts, dtype=float)
            if counts.size:
                edges = np.arange(counts.size + 1, dtype=float)
                edges[0] = 0.5  # the 0-1 µs bin, on a log axis
                ax.stairs(np.where(counts > 0, counts, np.nan), edges, baseline=None, color=color, label=name,
                          linestyle=style)
        ax.axvline(s["period_s"] * 1e6, color="k", linewidth=0.8, linestyle=":", label="T")
        ax.set_xscale("log")  # compute (below 1 µs: the first bin) and wake-ups (tens of µs) on one axis
        ax.set_yscale("log")
        plain = FuncFormatter(lambda v, _: f"{v:g}")
        ax.xaxis.set_major_formatter(plain)
        ax.yaxis.set_major_formatter(plain)
        ax.set_xlabel("time per cycle (µs, 1 µs bins; the first, 0-1 µs, drawn from 0.5)")
        ax.set_ylabel("cycles")
        load = "under load" if d.get("load") else "idle"
        rt = "" if d.get("realtime") else ", not real-time"
        title = f"Real-time loop: {label(d)} on {s['curve']}, T = {s['period_s'] * 1e6:g} µs, {load}{rt}"
        ax.set_title(literal(title))
        ax.legend(fontsize=7)
        name = f"cyclic-{i + 1}-{os.path.splitext(os.path.basename(path))[0]}.png".replace("/", "_")
        figs.add(fig, name, title)
