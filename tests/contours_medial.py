#!/usr/bin/env python3
"""Turn a segmented contour clip (*_segdata.txt) into a trajectory CSV.

    python3 tests/contours_medial.py IN_segdata.txt OUT.csv [--fps HZ] [--mm-per-px X]

A second, independent conversion beside `glissando import-contours`,
written from the data's description (../shared/data/real/README.md) and
the seed's definition of a trajectory, without reading glissando's own
importer: where the two agree, neither has a private mistake; where they
differ, the difference is a measure of how much the choices below matter.

Input: line 1 a '#' comment, then two lines per frame, the left and then
the right contour, 256 whole numbers each: for each image row the column
of that fold's edge, 0 where the glottis is not open on that row.

Method (the seed: each fold's distance from the glottal midline, averaged
over the medial third of the glottal length; midline and length from the
contours themselves):

1. A row of a frame is open when both edges are given (> 0) and the right
   edge is not left of the left one.
2. The midline is a straight line x = a + b y (x column, y row) fitted to
   the midpoints (left + right) / 2 of every open row of every frame, by
   iteratively reweighted least squares with Tukey's biweight (scale from
   the median absolute deviation), so that a few ragged rows (the ends of
   the glottis, a mucus strand) do not tilt it. One midline per clip: the
   camera is taken as still over these few cycles.
3. The glottal length runs from the first to the last row that is open in
   any frame. Its medial third is the middle third of that span; rows on
   its limits count with the fraction of their height inside it. The
   midline runs along the rows, so a third of the rows is a third of the
   length along the midline.
4. Per frame and row, each fold's distance from the midline is measured
   perpendicular to the midline (the horizontal offset times cos of the
   midline's tilt); an edge on the far side of the midline counts 0; closed
   rows count 0. The trajectory is the weighted mean over the medial third.
   Edge columns are taken as coordinates (a row whose two edges are equal is
   open by zero width).
5. Distances in mm at 0.1 mm per pixel (assumed: the clips carry no
   calibration) and the frame rate from the file name (8000 fps for _pre,
   _lombard and _adapt clips, 10000 otherwise), unless given.

Only NumPy and the standard library are used.
"""

import argparse
import os
import sys

import numpy as np

ROW_VALUES = 256
SLOW_CONDITIONS = ("_pre", "_lombard", "_adapt")


def fail(msg):
    sys.exit(f"contours_medial: {msg}")


def read_contours(path):
    """The left and right edge columns, frames x rows (int arrays)."""
    lines = []
    with open(path) as f:
        for number, line in enumerate(f, 1):
            text = line.strip()
            if not text or text.startswith("#"):
                continue
            try:
                values = [int(v) for v in text.split()]
            except ValueError:
                fail(f"{path}:{number}: not whole numbers")
            if len(values) != ROW_VALUES:
                fail(f"{path}:{number}: {len(values)} values, want {ROW_VALUES}")
            lines.append(values)
    if not lines or len(lines) % 2:
        fail(f"{path}: {len(lines)} contour lines, want a positive even number")
    a = np.array(lines, dtype=np.int64)
    if (a < 0).any():
        fail(f"{path}: negative column")
    return a[0::2], a[1::2]


def frame_rate_from_name(path):
    name = os.path.basename(path)
    return 8000.0 if any(c in name for c in SLOW_CONDITIONS) else 10000.0


def robust_line(y, x, iterations=50):
    """x = a + b y through the points, Tukey biweight IRLS; returns a, b."""
    w = np.ones_like(x, dtype=float)
    a = b = 0.0
    design = np.column_stack([np.ones_like(y, dtype=float), y.astype(float)])
    for _ in range(iterations):
        sw = np.sqrt(w)
        (a_new, b_new), *_ = np.linalg.lstsq(design * sw[:, None], x * sw, rcond=None)
        res = x - (a_new + b_new * y)
        mad = np.median(np.abs(res - np.median(res)))
        scale = max(1.4826 * mad, 0.5)  # half a pixel at least: columns are whole
        u = res / (4.685 * scale)
        w = np.where(np.abs(u) < 1, (1 - u * u) ** 2, 0.0)
        done = abs(a_new - a) < 1e-9 and abs(b_new - b) < 1e-12
        a, b = a_new, b_new
        if done:
            break
    return float(a), float(b)


def medial_weights(first, last):
    """Per row 0..255: the fraction of its height inside the medial third
    of the rows first..last (row y covers [y - 0.5, y + 0.5])."""
    lo = first - 0.5
    length = last - first + 1.0
    m0, m1 = lo + length / 3.0, lo + 2.0 * length / 3.0
    y = np.arange(ROW_VALUES, dtype=float)
    return np.clip(np.minimum(y + 0.5, m1) - np.maximum(y - 0.5, m0), 0.0, 1.0)


def convert(left, right):
    """Per-frame medial-third distances (px) of both folds, and the geometry."""
    is_open = (left > 0) & (right > 0) & (right >= left)
    if not is_open.any():
        fail("the glottis is never open")
    frames, rows = np.nonzero(is_open)
    mid = 0.5 * (left[frames, rows] + right[frames, rows])
    a, b = robust_line(rows.astype(float), mid.astype(float))
    ever = np.nonzero(is_open.any(axis=0))[0]
    first, last = int(ever[0]), int(ever[-1])
    w = medial_weights(first, last)
    y = np.arange(ROW_VALUES, dtype=float)
    cos_tilt = 1.0 / np.hypot(1.0, b)
    midline = a + b * y  # column of the midline on each row
    dl = np.where(is_open, np.maximum(0.0, midline[None, :] - left), 0.0) * cos_tilt
    dr = np.where(is_open, np.maximum(0.0, right - midline[None, :]), 0.0) * cos_tilt
    wl = (dl * w).sum(axis=1) / w.sum()
    wr = (dr * w).sum(axis=1) / w.sum()
    medial = np.nonzero(w > 0)[0]
    geometry = dict(midline_a_px=a, midline_b=b, glottal_rows=f"{first}-{last}",
                    medial_rows=f"{int(medial[0])}-{int(medial[-1])}")
    return wl, wr, geometry


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("input", help="contour clip (*_segdata.txt)")
    ap.add_argument("output", help="trajectory CSV to write")
    ap.add_argument("--fps", type=float, help="frame rate (default: from the file name)")
    ap.add_argument("--mm-per-px", type=float, help="calibration (default: 0.1, assumed)")
    args = ap.parse_args()
    left, right = read_contours(args.input)
    wl, wr, geo = convert(left, right)
    fs = args.fps if args.fps else frame_rate_from_name(args.input)
    mm = args.mm_per_px if args.mm_per_px else 0.1
    if fs <= 0 or mm <= 0:
        fail("--fps and --mm-per-px must be positive")
    out = [
        "# trajectory from segmented contours by tests/contours_medial.py: each fold's "
        "perpendicular distance from a robust midline, mean over the medial third",
        f"# fs_hz={fs:g}",
        f"# mm_per_px={mm:g}",
        f"# mm_per_px_source={'given' if args.mm_per_px else 'assumed'}",
        f"# fs_source={'given' if args.fps else 'assumed_from_file_name'}",
        f"# source={os.path.basename(args.input)}",
        "# left_side=first_line_smaller_x",
        f"# midline_col_at_row0_px={geo['midline_a_px']:.4f}",
        f"# midline_col_per_row={geo['midline_b']:.6f}",
        f"# glottal_rows={geo['glottal_rows']}",
        f"# medial_rows={geo['medial_rows']}",
        "time_s,left_mm,right_mm",
    ]
    for i, (l, r) in enumerate(zip(wl, wr)):
        out.append(f"{i / fs:.7f},{l * mm:.5f},{r * mm:.5f}")
    # Whole or not at all: a temporary beside the output, then a rename.
    tmp = args.output + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(out) + "\n")
    os.replace(tmp, args.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
