#!/usr/bin/python3
"""A curve file written the way CAM writes it: G1 moves whose chords lie within TOL of the curve.

    cam_g1.py CURVE.json --tol MM --feed MM_MIN --g64 P > part.ngc

The curve (the suite's JSON: degree, knots, control points in mm, weights) is evaluated by its
own de Boor in homogeneous coordinates (scipy's BSpline), independent of the suite's C++, and
cut into chords by halving each piece until 64 points along it lie within TOL of its chord.
Bare "X.. Y.." words after the first G1, as CAM posts write them. A program ends with M2."""
import argparse
import json
import sys

import numpy as np
from scipy.interpolate import BSpline

SAMPLES_PER_CHORD = 64  # points of the curve checked against each chord
MAX_CHORDS = 200000     # a refusal, not a hang, for a tolerance too fine


def curve_points(curve):
    """C(u) for an array of u: the homogeneous B-spline (w P, w) divided by its weight."""
    k = curve["degree"]
    t = np.asarray(curve["knots"], float)
    p = np.asarray(curve["control_points"], float)
    if p.shape[1] == 2:
        p = np.hstack([p, np.zeros((len(p), 1))])
    w = np.asarray(curve.get("weights") or [1.0] * len(p), float)
    spline = BSpline(t, np.hstack([p * w[:, None], w[:, None]]), k)
    lo, hi = t[k], t[len(t) - k - 1]

    def at(u):
        h = spline(np.clip(u, lo, hi))
        return h[:, :3] / h[:, 3:4]

    return at, lo, hi


def chord_deviation(at, a, b):
    """The largest distance of SAMPLES_PER_CHORD curve points over [a, b] from the chord."""
    u = np.linspace(a, b, SAMPLES_PER_CHORD)
    q = at(u)
    d = q[-1] - q[0]
    n = float(np.dot(d, d))
    s = np.clip((q - q[0]) @ d / n, 0, 1) if n > 0 else np.zeros(len(q))
    return float(np.max(np.linalg.norm(q - (q[0] + s[:, None] * d), axis=1)))


def chords(at, lo, hi, tol):
    """The parameters of the chords' ends: each piece halved while its chord strays over tol."""
    out = []
    stack = [(lo, hi)]
    while stack:
        a, b = stack.pop()
        if chord_deviation(at, a, b) > tol:
            m = (a + b) / 2
            stack.append((m, b))
            stack.append((a, m))
        else:
            out.append(b)
        if len(out) > MAX_CHORDS:
            sys.exit(f"cam_g1.py: over {MAX_CHORDS} chords for --tol {tol}")
    return [lo] + out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("curve")
    ap.add_argument("--tol", type=float, default=1e-3, help="chord tolerance, mm (default 0.001)")
    ap.add_argument("--feed", type=float, required=True, help="F, mm/min")
    ap.add_argument("--g64", type=float, required=True, help="G64 P, mm")
    a = ap.parse_args()
    if not (a.tol > 0 and a.feed > 0 and a.g64 >= 0):
        sys.exit("cam_g1.py: --tol and --feed must be > 0, --g64 >= 0")
    with open(a.curve) as f:
        curve = json.load(f)
    at, lo, hi = curve_points(curve)
    us = chords(at, lo, hi, a.tol)
    pts = at(np.asarray(us))
    name = curve.get("name", a.curve)
    print(f"({name} as {len(pts) - 1} G1 chords within {a.tol:g} mm, written by controllers/linuxcnc/cam_g1.py)")
    print(f"G21 G17 G90 G64 P{a.g64:g}")
    print(f"G0 X{pts[0][0]:.6f} Y{pts[0][1]:.6f} Z{pts[0][2]:.6f}")
    print(f"G1 X{pts[1][0]:.6f} Y{pts[1][1]:.6f} F{a.feed:g}")
    for p in pts[2:]:
        print(f"X{p[0]:.6f} Y{p[1]:.6f}")
    print("M2")


if __name__ == "__main__":
    main()
