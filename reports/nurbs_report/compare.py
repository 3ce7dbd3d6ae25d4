"""Two nurbs-bench runs compared: change of the median and a Mann-Whitney U test."""
import numpy as np
from scipy.stats import mannwhitneyu

from .tables import bench_index, fmt


def compare(base_doc, new_doc, threshold_pct):
    """Per benchmark: change of the median real time per period and a Mann-Whitney U p-value
    over repetitions (as Google Benchmark's tools/compare.py); regressions flagged."""
    base, new = bench_index(base_doc), bench_index(new_doc)
    rows, regressions = [], []
    for name in sorted(set(base) & set(new)):
        key = "ns_per_period" if "ns_per_period" in base[name][0] else "real_time"
        b = [e[key] for e in base[name] if key in e]
        n = [e[key] for e in new[name] if key in e]
        if not b or not n:
            continue
        change = (np.median(n) - np.median(b)) / np.median(b) * 100
        p = None
        if len(b) >= 2 and len(n) >= 2:
            p = float(mannwhitneyu(b, n, alternative="two-sided").pvalue)
        # With repetitions, a regression needs significance too; with single runs, the change alone.
        regressed = change > threshold_pct and (p is None or p < 0.05)
        if regressed:
            regressions.append((name, change))
        rows.append({"cells": [name, fmt(float(np.median(b)), ".1f"), fmt(float(np.median(n)), ".1f"),
                               f"{change:+.1f}%", fmt(p, ".3g"), f"{len(b)}/{len(n)}"], "flag": regressed,
                     "flag_cells": (3,)})
    return rows, regressions


COMPARE_HEAD = ["benchmark", "baseline (ns)", "contender (ns)", "change", "U-test p", "repetitions"]
