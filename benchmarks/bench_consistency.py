"""Geodesic consistency of the elastic distance against the sample count N: why two rows of issue 8 stay open.

Run by hand: ``.venv/bin/python benchmarks/bench_consistency.py [--n 200 400 800] [--shapes hard|samples]``
(about 10 s at N = 200, 30 s at 400 and 2-3 min at 800 for the four hard pairs).

For each pair ``(a, b)`` and sample count N it prints:

* ``d(a, b)``: ``ShapeSpace(N, elastic=True).distance``;
* ``one-sided``: ``|shape_geodesic(a, b).length - shape_geodesic(b, a).length| / d(a, b)`` (target <= 2 %);
* ``ratio``: ``(d(a, mid) + d(mid, b)) / d(a, b)`` with ``mid = geodesic_curves(a, b, 9)[4]`` (target within
  2 % of 1);
* ``end a``, ``end b``: ``d(a, curves[0])`` and ``d(b, curves[-1])``, the distance from each outline to the
  N-gon that the geodesic actually starts or ends at. One end is the reference's uniform sampling (0 by
  construction); the other is the outline sampled through the elastic warp, which compresses some parts of it
  into few samples. Where that end is far from its outline, the N-sample path is a path between the reference
  and a *coarsened* copy of the other outline, and a distance computed afresh from a midpoint cannot agree
  with it: ``d(mid, b)`` is measured against ``b`` itself. This column is the size of that discretisation
  error; it is what the ratio and one-sided rows measure at small N.

A second table gives the floor under any such comparison, the *sampling noise*: the distance between two
uniform N-gons of the same outline, one started half a sample after the other. No alignment can bring two
different samplings of one outline closer than that, and a distance computed afresh samples the outlines
differently from the path it is compared with. At N = 200 it is several times the 2 % targets (2 % of
``d(a, b)``, about 0.01).
"""

from __future__ import annotations

import os

# one OpenBLAS thread, as the app runs (app/__init__.py; README, Performance): read when numpy is first imported
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import numpy as np  # noqa: E402

from shapes_core.contours import extract_contour  # noqa: E402
from shapes_core.polygon import sample_closed  # noqa: E402
from shapes_core.sample_shapes import SAMPLE_SHAPES  # noqa: E402
from shapes_core.shape_space import ShapeSpace  # noqa: E402
from shapes_core.shape_space.srv import prepare_outline  # noqa: E402
from tests import hard_shapes  # noqa: E402

HARD_PAIRS = [("bird", "fish"), ("horse", "deer"), ("cup", "octopus"), ("camel", "elephant")]
SAMPLE_PAIRS = [("rabbit", "bottle"), ("turtle", "bird"), ("bottle", "hand"), ("fish", "bird"), ("heart", "star")]


def outlines(kind):
    """``[(name_a, outline_a, name_b, outline_b), ...]`` for the chosen set of pairs."""
    if kind == "hard":
        get = {name: extract_contour(hard_shapes.SHAPES[name]()) for pair in HARD_PAIRS for name in pair}
        pairs = HARD_PAIRS
    else:
        get = {name: SAMPLE_SHAPES[name]() for pair in SAMPLE_PAIRS for name in pair}
        pairs = SAMPLE_PAIRS
    return [(a, get[a], b, get[b]) for a, b in pairs]


def sampling_noise(space, xy):
    """``space.distance`` between the uniform N-gon of ``xy`` and the one started half a sample later."""
    poly = prepare_outline(xy)
    n = space.n_samples
    return space.distance(sample_closed(poly, np.arange(n) / n), sample_closed(poly, (np.arange(n) + 0.5) / n))


def measure(space, xy_a, xy_b):
    """The row's figures for one pair (see the module docstring)."""
    d_ab = space.distance(xy_a, xy_b)
    forward = space.shape_geodesic(xy_a, xy_b)[0].length
    backward = space.shape_geodesic(xy_b, xy_a)[0].length
    curves = space.geodesic_curves(xy_a, xy_b, 9)
    ratio = (space.distance(xy_a, curves[4]) + space.distance(curves[4], xy_b)) / d_ab
    ends = space.distance(xy_a, curves[0]), space.distance(xy_b, curves[-1])
    return d_ab, abs(forward - backward) / d_ab, ratio, ends


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, nargs="+", default=[200, 400, 800], help="sample counts N")
    parser.add_argument("--shapes", choices=["hard", "samples"], default="hard")
    args = parser.parse_args(argv)
    pairs = outlines(args.shapes)
    print(f"{'N':>5} {'pair':<18} {'d(a,b)':>7} {'one-sided':>9} {'ratio':>7} {'end a':>6} {'end b':>6} {'s':>6}")
    for n in args.n:
        space = ShapeSpace(n, elastic=True)
        for a, xy_a, b, xy_b in pairs:
            t0 = time.perf_counter()
            d_ab, one_sided, ratio, (end_a, end_b) = measure(space, xy_a, xy_b)
            ok = "" if abs(ratio - 1.0) <= 0.02 and one_sided <= 0.02 else "  *"
            print(
                f"{n:>5} {a + '-' + b:<18} {d_ab:7.4f} {100 * one_sided:8.1f}% {ratio:7.4f} {end_a:6.3f} "
                f"{end_b:6.3f} {time.perf_counter() - t0:6.1f}{ok}",
                flush=True,
            )
    print("* : a target missed (ratio within 2 % of 1, one-sided <= 2 %)")
    names = dict.fromkeys(name for a, _, b, _ in pairs for name in (a, b))
    shapes = {a: xy_a for a, xy_a, _, _ in pairs} | {b: xy_b for _, _, b, xy_b in pairs}
    print("\nsampling noise: d(uniform N-gon, the same started half a sample later)")
    print(f"{'N':>5} " + " ".join(f"{name:>8}" for name in names))
    for n in args.n:
        space = ShapeSpace(n, elastic=True)
        print(f"{n:>5} " + " ".join(f"{sampling_noise(space, shapes[name]):8.3f}" for name in names), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
