#!/usr/bin/python3
"""The largest distance of a recorded stream from its G1 program, computed a second way.

    polyline_contour.py PROGRAM.ngc STREAM.samples RESULT.json

An independent check of `nurbs-verify --recorded` on a program of straight feeds (issue #47):
the program's points read here by a parser of its own (X, Y, Z words, modal, G21 mm), every
sample from the first G1's line on measured against every chord of the polyline with numpy,
and the largest distance set beside RESULT.json's recorded.contour_error_max_mm. Prints one
line; exits 1 when the two differ by more than CHECK_REL_TOL of the larger."""
import json
import re
import sys

import numpy as np

CHECK_REL_TOL = 0.01  # the 1 %
SAMPLE_CHUNK = 2048   # samples measured against every chord at once: bounded memory


def program_points(path):
    """The polyline's points (the G0's end, then each feed move's) and the first G1's line."""
    pos = [0.0, 0.0, 0.0]
    points, first_g1, motion = [], None, None
    with open(path) as f:
        for number, text in enumerate(f, 1):
            code = re.sub(r"\([^)]*\)|;.*", "", text).upper()
            for g in re.findall(r"G\s*([0-9.]+)", code):
                if float(g) in (0, 1):
                    motion = int(float(g))
            words = dict((a, float(v)) for a, v in re.findall(r"([XYZ])\s*([-+0-9.]+)", code))
            if not words:
                continue
            for i, a in enumerate("XYZ"):
                pos[i] = words.get(a, pos[i])
            if motion == 0:
                points = [list(pos)]
            elif motion == 1:
                points.append(list(pos))
                first_g1 = first_g1 or number
    return np.asarray(points), first_g1


def stream_samples(path, first_line):
    """halsampler's table: tag x_um y_um z_um v line type, from the first G1's line on."""
    rows = np.loadtxt(path, ndmin=2)
    keep = rows[:, 5] >= first_line
    start = int(np.argmax(keep))
    return rows[start:, 1:4] / 1000.0


def distances(q, pts):
    a, b = pts[:-1], pts[1:]
    ab = b - a
    len2 = np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-300)
    out = np.empty(len(q))
    for lo in range(0, len(q), SAMPLE_CHUNK):
        x = q[lo:lo + SAMPLE_CHUNK, None, :]
        t = np.clip(np.einsum("kij,ij->ki", x - a[None], ab) / len2, 0, 1)
        d = np.linalg.norm(x - (a[None] + t[..., None] * ab[None]), axis=2)
        out[lo:lo + SAMPLE_CHUNK] = d.min(axis=1)
    return out


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    pts, first = program_points(sys.argv[1])
    if first is None or len(pts) < 2:
        print(f"polyline_contour.py: {sys.argv[1]}: no G1 moves", file=sys.stderr)
        return 2
    q = stream_samples(sys.argv[2], first)
    with open(sys.argv[3]) as f:
        suite = json.load(f)["recorded"]["contour_error_max_mm"]
    mine = float(distances(q, pts).max())
    ok = abs(mine - suite) <= CHECK_REL_TOL * max(mine, suite)
    print(f"{sys.argv[2]}: {len(q)} samples against {len(pts) - 1} chords: largest distance {mine * 1e3:.4f} um, "
          f"nurbs-verify {suite * 1e3:.4f} um: {'agree' if ok else 'DISAGREE'} within {CHECK_REL_TOL:.0%}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
