#!/usr/bin/python3
"""The largest distance of a recorded stream from its G1 program, computed a second way.

    polyline_contour.py [--rs274] PROGRAM.ngc STREAM.samples RESULT.json

An independent check of `nurbs-verify --recorded` on a program of straight moves (issue #47):
the program's points read here by a parser of its own (X, Y, Z words, modal, G21 mm), or with
--rs274 from LinuxCNC's interpreter's listing read here (STRAIGHT_FEED and STRAIGHT_TRAVERSE
ends in order, inch or mm; a program with arcs or offsets is refused), every sample from the
first G1's line on but LinuxCNC's rapids (its motion-type column) measured against every chord
of the polyline with numpy, and the largest
distance set beside RESULT.json's recorded.contour_error_max_mm. Prints one line; exits 1 when
the two differ by more than CHECK_REL_TOL of the larger, 2 for a program it cannot read so."""
import json
import re
import subprocess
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


def rs274_points(path):
    """The moves' ends in order from rs274's listing (mm), and the first G1's program line."""
    listing = subprocess.run(["rs274", "-g", path], capture_output=True, text=True, timeout=120).stdout
    scale, points = 1.0, [[0.0, 0.0, 0.0]]
    for call in re.findall(r"([A-Z_0-9]+)\(([^)]*)\)", listing):
        name, args = call
        if name == "USE_LENGTH_UNITS":
            scale = 25.4 if "INCHES" in args else 1.0
        elif name in ("STRAIGHT_FEED", "STRAIGHT_TRAVERSE"):
            points.append([float(v) * scale for v in args.split(",")[:3]])
        elif name in ("ARC_FEED", "NURBS_FEED") or (name in ("SET_G5X_OFFSET", "SET_G92_OFFSET") and any(
                float(v) != 0 for v in args.split(",")[(1 if name == "SET_G5X_OFFSET" else 0):][:3])):
            print(f"polyline_contour.py: {path}: {name} in rs274's listing: not a polyline program", file=sys.stderr)
            sys.exit(2)
    first_g1 = None
    with open(path) as f:
        for number, text in enumerate(f, 1):
            code = re.sub(r"\([^)]*\)|;.*", "", text).upper()
            if re.search(r"G0*1(?![0-9.])", code):
                first_g1 = number
                break
    return np.asarray(points), first_g1


TRAVERSE = 1  # LinuxCNC's motion.motion-type of a rapid (EMC_MOTION_TYPE_TRAVERSE)


def stream_samples(path, first_line):
    """halsampler's table: tag x_um y_um z_um v line type, from the first G1's line on, less the
    samples LinuxCNC itself says are a rapid's (motion type 1): not the program's feed path."""
    rows = np.loadtxt(path, ndmin=2)
    start = int(np.argmax(rows[:, 5] >= first_line))
    rows = rows[start:]
    return rows[rows[:, 6] != TRAVERSE, 1:4] / 1000.0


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
    rs274 = len(sys.argv) > 1 and sys.argv[1] == "--rs274"
    args = sys.argv[2:] if rs274 else sys.argv[1:]
    if len(args) != 3:
        sys.exit(__doc__)
    sys.argv = [sys.argv[0]] + args
    pts, first = rs274_points(args[0]) if rs274 else program_points(args[0])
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
