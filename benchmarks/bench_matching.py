"""Matching quality on real MPEG-7 silhouettes: the issue's table (keyframe fidelity, crossings, canvas, geodesics).

Run by hand: ``.venv/bin/python benchmarks/bench_matching.py [--data DIR] [--frames 61]``. The silhouettes
(``shared/real-shapes/mpeg7/*.gif``, white on black, next to the repository) are not part of the repository;
the script stops with a message when they are missing. The acceptance tests on procedural silhouettes are
``tests/test_matching_quality.py``; this is the same table on real data.

Rows
----
* keyframe IoU (min over the keyframes): the frame at each keyframe's time, filled by pixel centres on the
  keyframe image's (H, W), against the silhouette (largest piece, holes filled); target >= 0.98. The second
  number is the same with ``cv2.fillPoly(np.round((xy - 0.5) * 16), shift=4)``, which fills up to half a pixel
  too much all round (the traced outline itself scores only 0.974-0.992 by it).
* crossings: the share of in-between frames (keyframe frames excluded) whose outline crosses itself; <= 5 %.
* canvas: chains of images of different sizes; the frame must be the union of the image rectangles (max width,
  max height) and hold every keyframe.
* geodesic consistency: ``mid = S.geodesic_curves(a, b, 9)[4]``; ``(d(a, mid) + d(mid, b)) / d(a, b)``,
  target within 2 % of 1; and ``|path length - d(a, b)| / d(a, b)`` of the returned curves, <= 1 %.
* one-sided asymmetry: ``|S.shape_geodesic(a, b)[0].length - S.shape_geodesic(b, a)[0].length|`` relative, <= 2 %.
"""

from __future__ import annotations

import os

# one OpenBLAS thread, as the app runs (app/__init__.py; README, Performance): read when numpy is first imported
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse
import sys
import time
from pathlib import Path

import cv2
import numpy as np
from PIL import Image
from scipy import ndimage

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from shapes_core.contours import extract_contour, load_image  # noqa: E402
from shapes_core.morph import Keyframe, Morph  # noqa: E402
from shapes_core.settings import MorphSettings  # noqa: E402
from shapes_core.shape_space import ShapeSpace  # noqa: E402
from shapes_core.shape_space.srv import srv_from_curve  # noqa: E402
from tests.hard_shapes import fill_outline  # noqa: E402

DEFAULT_DATA = Path(__file__).resolve().parents[2] / "shared/real-shapes/mpeg7"

CHAINS = [
    ("horse-1", "deer-1", "camel-1", "elephant-1"),
    ("horse-2", "deer-2", "camel-2", "elephant-2"),
    ("bird-1", "butterfly-1", "cup-1", "octopus-1"),
]
HORSES = ("horse-1", "horse-2", "horse-3", "horse-4")
SIZE_CHAINS = [  # image sizes (w x h) grow along each chain
    ("bird-2", "butterfly-1", "bird-4"),  # 253x248 -> 500x459 -> 715x739
    ("octopus-1", "camel-1", "deer-4"),  # 256x256 -> 391x355 -> 984x986
]
PAIRS = [
    ("bird-1", "butterfly-1"),
    ("horse-1", "deer-1"),
    ("cup-1", "octopus-1"),
    ("camel-1", "elephant-1"),
    ("horse-1", "horse-3"),
]


# ------------------------------------------------------------------ helpers
def fill_cv(xy, shape):
    m = np.zeros(shape, np.uint8)
    cv2.fillPoly(m, [np.round((np.asarray(xy) - 0.5) * 16).astype(np.int32)], 1, cv2.LINE_8, 4)
    return m.astype(bool)


def iou(a, b):
    return float((a & b).sum() / (a | b).sum())


def crossing(outlines):
    try:
        from shapes_core.polygon import crossing_frames
    except ImportError:  # brute force until shapes_core.polygon exists

        def crossing_frames(frames):
            out = []
            for xy in frames:
                p, q = xy, np.roll(xy, -1, axis=0)
                i, j = np.triu_indices(len(p), 2)
                keep = ~((i == 0) & (j == len(p) - 1))
                i, j = i[keep], j[keep]

                def o(a, b, c):
                    return np.sign(
                        (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
                    )

                out.append(
                    bool(
                        np.any(
                            (o(p[i], q[i], p[j]) * o(p[i], q[i], q[j]) < 0)
                            & (o(p[j], q[j], p[i]) * o(p[j], q[j], q[i]) < 0)
                        )
                    )
                )
            return np.array(out)

    return np.asarray(crossing_frames(np.asarray(outlines)), dtype=bool)


class Data:
    def __init__(self, root: Path):
        self.root = root
        self._cache = {}

    def get(self, name):
        """(outline, mask, (w, h)) of one silhouette."""
        if name not in self._cache:
            path = self.root / f"{name}.gif"
            img = load_image(path)
            xy = extract_contour(img)
            a = np.array(Image.open(path).convert("L")) > 127
            labels, n = ndimage.label(a, structure=np.ones((3, 3), bool))
            largest = int(np.argmax(np.bincount(labels.ravel())[1:])) + 1
            mask = ndimage.binary_fill_holes(labels == largest)
            self._cache[name] = (xy, mask, (img.shape[1], img.shape[0]))
        return self._cache[name]


def run_chain(data, names, n_frames):
    t0 = time.perf_counter()
    items = [data.get(n) for n in names]
    t1 = time.perf_counter()
    morph = Morph(
        [Keyframe(outline=xy, name=n, image_size=size) for n, (xy, _, size) in zip(names, items)], MorphSettings()
    )
    ts = morph.frame_times(n_frames)
    frames = morph.outlines(ts)
    elapsed = time.perf_counter() - t1
    times = np.asarray(morph.times)[: len(names)]
    key = [int(np.argmin(np.abs(ts - t))) for t in times]
    ious = [iou(fill_outline(frames[f], mask.shape), mask) for f, (_, mask, _) in zip(key, items)]
    ious_cv = [iou(fill_cv(frames[f], mask.shape), mask) for f, (_, mask, _) in zip(key, items)]
    inner = np.ones(len(ts), bool)
    inner[key] = False
    cross = crossing(frames)
    w, h = morph.frame_size
    sizes = [size for _, _, size in items]
    expected = (max(s[0] for s in sizes), max(s[1] for s in sizes))
    inside = all(
        frames[f].min() >= -1e-6 and frames[f][:, 0].max() <= w + 1e-6 and frames[f][:, 1].max() <= h + 1e-6
        for f in key
    )
    return dict(
        names=names,
        ious=ious,
        ious_cv=ious_cv,
        crossing=float(cross[inner].mean()),
        points=frames.shape[1],
        frame_size=(w, h),
        expected_size=expected,
        sizes=sizes,
        inside=inside,
        time=elapsed,
        load=t1 - t0,
    )


def unit_srv(c):
    q = srv_from_curve(np.asarray(c, dtype=float))
    return q / np.sqrt(np.sum(q * q) / q.shape[0])


def run_pair(data, space, a, b):
    t0 = time.perf_counter()
    xa, xb = data.get(a)[0], data.get(b)[0]
    d_ab_one = float(space.shape_geodesic(xa, xb)[0].length)
    d_ba_one = float(space.shape_geodesic(xb, xa)[0].length)
    d = float(space.distance(xa, xb))
    curves = space.geodesic_curves(xa, xb, 9)
    q = np.stack([unit_srv(c) for c in curves])
    path = float(np.sum(np.sqrt(np.sum((q[1:] - q[:-1]) ** 2, axis=(1, 2)) / q.shape[1])))
    mid = curves[4]
    ratio = (float(space.distance(xa, mid)) + float(space.distance(mid, xb))) / d
    return dict(
        pair=f"{a} / {b}",
        d=d,
        ratio=ratio,
        path_err=abs(path - d) / d,
        one_sided=abs(d_ab_one - d_ba_one) / min(d_ab_one, d_ba_one),
        ab=d_ab_one,
        ba=d_ba_one,
        time=time.perf_counter() - t0,
    )


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", type=Path, default=DEFAULT_DATA, help=f"MPEG-7 GIF folder (default {DEFAULT_DATA})")
    ap.add_argument("--frames", type=int, default=61)
    args = ap.parse_args(argv)
    if not args.data.is_dir() or not (args.data / "horse-1.gif").is_file():
        sys.exit(
            f"bench_matching: the MPEG-7 silhouettes are not at {args.data} (expected horse-1.gif etc.; "
            "they are not part of the repository: pass --data DIR)"
        )
    data = Data(args.data)
    print(f"MPEG-7 silhouettes from {args.data}; default MorphSettings(); {args.frames} frames\n")

    def chain_row(r, label=None):
        label = label or " -> ".join(r["names"])
        worst = int(np.argmin(r["ious"]))
        print(
            f"  {label:<48} IoU min {min(r['ious']):.3f} ({r['names'][worst]}; fillPoly {min(r['ious_cv']):.3f})"
            f"  crossing {100 * r['crossing']:5.1f} %  P {r['points']:5d}  {r['time']:5.1f} s"
        )

    print("keyframe fidelity (IoU >= 0.98) and in-between frames crossing themselves (<= 5 %)")
    for names in CHAINS:
        chain_row(run_chain(data, names, args.frames))
    print("four horses")
    r = run_chain(data, HORSES, args.frames)
    chain_row(r)
    print("    per keyframe: " + ", ".join(f"{n} {v:.3f}" for n, v in zip(r["names"], r["ious"])))

    print("\ncanvas: images of different sizes (frame = union of the image rectangles, keyframes inside it)")
    for names in SIZE_CHAINS:
        r = run_chain(data, names, args.frames)
        sizes = " -> ".join(f"{w}x{h}" for w, h in r["sizes"])
        ok = r["frame_size"] == r["expected_size"] and r["inside"]
        print(
            f"  {' -> '.join(names):<34} {sizes:<30} frame {r['frame_size'][0]}x{r['frame_size'][1]} "
            f"(expected {r['expected_size'][0]}x{r['expected_size'][1]}), keyframes inside: {r['inside']}, "
            f"IoU min {min(r['ious']):.3f}  {'OK' if ok else 'FAIL'}  {r['time']:.1f} s"
        )

    print("\ngeodesics (ShapeSpace(200, elastic=True))")
    space = ShapeSpace(200, elastic=True)
    rows = [run_pair(data, space, a, b) for a, b in PAIRS]
    for p in rows:
        print(
            f"  {p['pair']:<26} d {p['d']:.4f}  midpoint ratio {p['ratio']:.4f}  path-length error "
            f"{100 * p['path_err']:5.2f} %  one-sided {p['ab']:.4f} / {p['ba']:.4f} ({100 * p['one_sided']:5.2f} %)"
            f"  {p['time']:.1f} s"
        )
    print(
        f"  max |midpoint ratio - 1| {max(abs(p['ratio'] - 1) for p in rows):.4f} (<= 0.02); "
        f"max path-length error {100 * max(p['path_err'] for p in rows):.2f} % (<= 1 %); "
        f"max one-sided asymmetry {100 * max(p['one_sided'] for p in rows):.2f} % (<= 2 %)"
    )


if __name__ == "__main__":
    main()
