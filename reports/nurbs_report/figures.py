"""The report's figures (matplotlib, files only): the paper's Fig. 2-5 per curve, lookahead's
motion, extra traces. Each is saved as PNG beside the report and kept for embedding."""
import base64
import io
import os
import textwrap

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .inputs import BadInput, control_polygon, geometry_of, read_columns, trace_of  # noqa: E402

# Figures readable on screen and in print: 150 dpi, labelled axes with units. Mathtext stays on
# (the log axes' tick labels are powers); names drawn go through literal().
plt.rcParams.update({"figure.dpi": 150, "savefig.dpi": 150, "font.size": 9, "axes.grid": True,
                     "grid.alpha": 0.3, "figure.figsize": (7.0, 3.6)})


def literal(name):
    """A name as drawn text: a "$" in a curve's, a variant's or a file's name is no mathtext."""
    return str(name).replace("$", r"\$")


class Figures:
    def __init__(self, out):
        self.out = out  # an OutputDir
        self.items = []  # (title, file name, base64 png)

    def add(self, fig, name, title, source=None):
        """Saves the figure as `name`; where an earlier figure of another input has that name, the
        later is named and titled by its input (`source`), so neither is overwritten."""
        if source is not None and any(n == name for _, n, _ in self.items):
            stem = os.path.splitext(os.path.basename(source))[0]
            name = f"{os.path.splitext(name)[0]}-{stem}.png"
            title = f"{title} [{os.path.basename(source)}]"
        buf = io.BytesIO()
        fig.tight_layout()
        fig.savefig(buf, format="png")
        self.out.write(name, buf.getvalue())
        plt.close(fig)
        self.items.append((title, name, base64.b64encode(buf.getvalue()).decode()))


def motion_of(run, tr):
    """Feed, tangential acceleration and jerk per period from the reference arcs, as
    nurbs-verify measures them (v_k = arc_k / T, differences over the full periods; the
    last, partial period is left out); a recorded stream's from its own steps, as its run's
    accelerations are."""
    T = run["period_s"]
    steps = tr.get("step", tr["arc"])  # a recorded stream's own steps where its trace has them
    arc = steps[:-1] if len(steps) > 1 else steps
    t = tr["t"][: len(arc)]
    v = arc / T
    a = np.diff(v) / T
    j = np.diff(a) / T
    return {"t": t, "v": v, "ta": t[1:], "a": a, "tj": t[2:], "j": j}


def motion_figure(figs, curve, runs):
    """Feed, acceleration and jerk against time: chord-limited beside lookahead, or beside a
    recorded stream (a controller's motion), per feed."""
    safe = curve.replace("/", "_")
    planned = [r for r in runs if r["variant"] in ("lookahead", "recorded")
               and (trace_of(r) or {}).get("arc") is not None]
    for la in sorted(planned, key=lambda r: (r["feed_mm_s"], r["period_s"])):
        peers = [r for r in runs if r["variant"] == "chord-limited" and r["feed_mm_s"] == la["feed_mm_s"]
                 and r["period_s"] == la["period_s"] and (trace_of(r) or {}).get("arc") is not None]
        columns = [(p, "chord-limited") for p in peers[:1]] + [(la, la["variant"])]
        lim = la.get("motion_limits", {})
        fig, axes = plt.subplots(3, len(columns), sharex="col", figsize=(5.0 * len(columns), 6.4), squeeze=False)
        for c, (r, name) in enumerate(columns):
            m = motion_of(r, trace_of(r))
            ax_v, ax_a, ax_j = axes[0][c], axes[1][c], axes[2][c]
            ax_v.plot(m["t"], m["v"], lw=0.8, color="C2")
            ax_v.axhline(r["feed_mm_s"], color="0.5", ls=":", lw=0.8)
            ax_a.plot(m["ta"], m["a"], lw=0.8, color="C0")
            ax_j.plot(m["tj"], m["j"], lw=0.8, color="C1")
            for ax, key in ((ax_a, "accel_mm_s2"), (ax_j, "jerk_mm_s3")):
                if lim.get(key):
                    for sign in (1, -1):
                        ax.axhline(sign * lim[key], color="C3", ls="--", lw=0.8)
            ax_v.set_title(f"{literal(name)}: {r['duration_s']:.3f} s"
                           + (f" (bounds {r['time_bound_s']:.3f} s jerk-free, {r['time_bound_jerk_s']:.3f} s "
                              "jerk-limited)" if r.get("time_bound_jerk_s") else
                              f" (bound {r['time_bound_s']:.3f} s)" if r.get("time_bound_s") else ""), fontsize=9)
            ax_j.set_xlabel("time (s)")
            if c == 0:
                ax_v.set_ylabel("feed (mm/s)")
                ax_a.set_ylabel("accel. (mm/s²)")
                ax_j.set_ylabel("jerk (mm/s³)")
        held = [f"{name} = {lim[key]:g} {unit}" for key, name, unit in
                (("accel_mm_s2", "A_max", "mm/s²"), ("jerk_mm_s3", "J_max", "mm/s³")) if lim.get(key)]
        what = ("held to " + ", ".join(held) + " (dashed)") if held else "no motion limit given"
        if la["variant"] == "recorded":
            what = "the stream's own motion, " + what
        fig.suptitle(textwrap.fill(f"{literal(curve)} at {la['feed_mm_s']:g} mm/s: {what}; each column on its own "
                                   "scale", 64 * len(columns)), fontsize=9)
        tag = "" if la["variant"] == "lookahead" else "-recorded" + (f"-s{la['segment']}" if la.get("segment") else "")
        figs.add(fig, f"motion-{safe}-{la['feed_mm_s']:g}{tag}.png",
                 f"{curve}: feed, acceleration and jerk against time, "
                 f"{'chord-limited and ' if peers else ''}{la['variant']} at {la['feed_mm_s']:g} mm/s", la["_source"])


def high_curvature_zones(geo, count=6):
    """Local maxima of curvature at least 5x the median: the paper's A, B, C."""
    kappa = geo["curvature_per_mm"]
    med = np.median(kappa)
    idx = [i for i in range(1, len(kappa) - 1)
           if kappa[i] >= kappa[i - 1] and kappa[i] >= kappa[i + 1] and kappa[i] > 5 * med]
    idx = sorted(idx, key=lambda i: -kappa[i])[:count]
    return sorted(idx, key=lambda i: geo["u"][i])


def geometry_figures(figs, curve, runs, safe):
    """Fig. 2 (curve, control polygon, high-curvature zones) and Fig. 3 (curvature against u)."""
    geo = next((g for g in (geometry_of(r) for r in runs) if g is not None), None)
    if geo is None:
        return
    zones = high_curvature_zones(geo)
    fig, ax = plt.subplots(figsize=(5.5, 5.0))
    poly = control_polygon(runs[0])
    if poly is not None and len(poly):
        ax.plot(poly[:, 0], poly[:, 1], "--o", color="0.6", lw=0.8, ms=3, label="control polygon")
    ax.plot(geo["x"], geo["y"], color="C0", lw=1.4, label=literal(curve))
    for n, i in enumerate(zones):
        ax.plot(geo["x"][i], geo["y"][i], "o", color="C3", ms=5)
        ax.annotate(chr(ord("A") + n), (geo["x"][i], geo["y"][i]), textcoords="offset points", xytext=(5, 5),
                    color="C3", weight="bold")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.legend(loc="best", fontsize=8)
    figs.add(fig, f"fig2-{safe}.png", f"{curve}: curve, control polygon and high-curvature zones (Fig. 2)")

    fig, ax = plt.subplots()
    ax.semilogy(geo["u"], np.maximum(geo["curvature_per_mm"], 1e-12), color="C0")
    for n, i in enumerate(zones):
        ax.annotate(chr(ord("A") + n), (geo["u"][i], geo["curvature_per_mm"][i]), color="C3", weight="bold")
    ax.set_xlabel("parameter u")
    ax.set_ylabel("curvature (1/mm)")
    figs.add(fig, f"fig3-{safe}.png", f"{curve}: curvature against u (Fig. 3)")


def unlimited_figure(figs, curve, runs, safe):
    """Fig. 4: taylor2's chord error against time at each feed, no chord limit."""
    unlimited = [r for r in runs if r["variant"] == "taylor2" and trace_of(r) is not None]
    if not unlimited:
        return
    fig, ax = plt.subplots()
    for r in sorted(unlimited, key=lambda r: r["feed_mm_s"]):
        tr = trace_of(r)
        ax.plot(tr["t"], tr["chord_um"], lw=0.8, label=f"{r['feed_mm_s']:g} mm/s")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("chord error (µm)")
    ax.set_title("taylor2, no chord limit")
    ax.legend(fontsize=8)
    figs.add(fig, f"fig4-{safe}.png", f"{curve}: chord error against time without limit (Fig. 4)")


def enclosed(ax, x, tr, key, color):
    """A step figure as what is proven of it: its enclosure [lo, hi] shaded (visible only where it
    is wide), its upper end drawn, which is the figure the gates hold."""
    lo, hi = tr.get(key + "_lo"), tr.get(key + "_hi")
    if lo is None or hi is None:
        ax.plot(x, tr[key], lw=0.8, color=color)
        return
    ax.fill_between(x, lo, hi, color=color, alpha=0.3, lw=0, label="enclosure")
    ax.plot(x, hi, lw=0.8, color=color, label="upper end")


def limited_figures(figs, curve, runs, safe):
    """Fig. 5: chord error and feed against time, one figure per chord-limited run."""
    limited = [r for r in runs
               if r["variant"] not in ("taylor1", "taylor2") and r.get("chord_tol_mm") and trace_of(r) is not None]
    for r in sorted(limited, key=lambda r: (r["variant"], r["feed_mm_s"])):
        tr = trace_of(r)
        # A recorded stream: its contour error too, and everything along the arc it covered.
        recorded = "contour_um" in tr
        x = np.cumsum(tr["arc"]) if recorded else tr["t"]
        fig, axes = plt.subplots(3 if recorded else 2, 1, sharex=True, figsize=(7.0, 6.4 if recorded else 4.6))
        a1, a2 = axes[0], axes[-1]
        enclosed(a1, x, tr, "chord_um", "C0")
        a1.axhline(r["chord_tol_mm"] * 1e3, color="C3", ls="--", lw=0.8, label="e_max")
        a1.set_ylabel("chord error (µm)")
        a1.legend(fontsize=8)
        if recorded:
            enclosed(axes[1], x, tr, "contour_um", "C1")
            axes[1].set_ylabel("contour error (µm)")
        a2.plot(x, tr["feed"], lw=0.8, color="C2")
        a2.set_ylabel("feed (mm/s)")
        a2.set_xlabel("arc length along the curve (mm)" if recorded else "time (s)")
        where = f", segment {r['segment']}" if r.get("segment") else ""
        stream = f" ({os.path.basename(r['stream_file'])}{where})" if recorded else ""
        a1.set_title(f"{literal(r['variant'] + stream)} at {r['feed_mm_s']:g} mm/s, "
                     f"e_max = {r['chord_tol_mm'] * 1e3:g} µm")
        tag = f"-s{r['segment']}" if r.get("segment") else ""
        figs.add(fig, f"fig5-{safe}-{r['variant']}-{r['feed_mm_s']:g}{tag}.png",
                 f"{curve}: chord error{', contour error' if recorded else ''} and feed, {r['variant']}{stream} at "
                 f"{r['feed_mm_s']:g} mm/s" + ("" if recorded else " (Fig. 5)"), r["_source"])


def curve_figures(figs, curve, runs):
    """The paper's Fig. 2-5 for one curve, from the runs that name their files."""
    safe = curve.replace("/", "_")
    geometry_figures(figs, curve, runs, safe)
    unlimited_figure(figs, curve, runs, safe)
    limited_figures(figs, curve, runs, safe)


def extra_traces_figure(figs, paths):
    """Traces no verify JSON names: chord error per period, labelled by file."""
    fig, ax = plt.subplots()
    for path in paths:
        c = read_columns(path, ("k", "chord_mm"))
        if "chord_mm" not in c or "k" not in c:
            raise BadInput(f"{path}: not a nurbs-verify trace (no k and chord_mm columns)")
        ax.plot(c["k"], c["chord_mm"] * 1e3, lw=0.8, label=literal(os.path.basename(path)))
    ax.set_xlabel("period k")
    ax.set_ylabel("chord error (µm)")
    ax.legend(fontsize=7)
    figs.add(fig, "traces.png", "Chord error of the traces given with --trace")
