"""Benchmark of :mod:`shapes_core.polygon` self-intersection detection against brute force.

Run by hand: ``.venv/bin/python benchmarks/bench_polygon.py`` (``--quick`` skips the slow brute-force rows,
``--full`` adds brute force at M = 8000). Prints two tables:

* one polygon -- a smooth simple "wiggly star" ``r = 1 + 0.3 sin(37 t)`` and a figure-eight that crosses
  once -- at several vertex counts: median time of :func:`self_intersections`, and of a vectorised O(M^2)
  brute force (same answers, asserted);
* :func:`crossing_frames` on morph-sized batches (a slightly wiggly circle blending linearly into a
  figure-eight), against a Python loop of :func:`self_intersections` over the frames (best of repeats).

Targets: M = 5000 in 20 ms or less, M = 200 in 1 ms or less.

Measured with ``--full`` on the project's 2-core machine while other jobs were running (load average ~3, so
expect +-30 % between runs)::

         M  polygon       pairs  self_intersections  brute force  speed-up
       200  wiggly star       0             0.24 ms      1.35 ms        6x
       500  wiggly star       0             0.33 ms      9.41 ms       29x
      1000  wiggly star       0             0.52 ms     38.73 ms       74x
      2000  wiggly star       0             0.81 ms    144.82 ms      180x
      5000  wiggly star       0             2.00 ms    836.18 ms      418x
      8000  wiggly star       0             3.48 ms      2.58 s       742x
      5000  figure-eight      1             1.03 ms    738.74 ms      719x

      frames x M  crossing      batched         loop
      120 x 200          58      6.47 ms     22.21 ms
      300 x 1000        157     80.48 ms    120.80 ms
       60 x 5000         32     91.73 ms     67.19 ms

    targets: M=200 <= 1 ms: met; M=5000 <= 20 ms: met

Frames of 5000 vertices are swept one at a time (above ``BATCH_EDGES``), so there the batched call is just
the loop, give or take noise (interleaved repeats: 71-92 ms against 67-91 ms).
"""

from __future__ import annotations

import os

# one OpenBLAS thread, as the app runs (app/__init__.py; README, Performance): read when numpy is first imported
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from shapes_core.polygon import crossing_frames, self_intersections  # noqa: E402


def wiggly_star(m, k=37, a=0.3):
    t = np.linspace(0, 2 * np.pi, m, endpoint=False)
    r = 1 + a * np.sin(k * t)
    return np.c_[r * np.cos(t), r * np.sin(t)]


def figure_eight(m):
    t = 2 * np.pi * (np.arange(m) + 0.5) / m
    return np.c_[np.sin(t), np.sin(t) * np.cos(t)]


def brute_force(xy, rows_per_chunk=512):
    """All O(M^2) non-adjacent pairs, segment test vectorised over blocks of rows (no broad phase)."""
    m = len(xy)
    p, q = xy, np.roll(xy, -1, axis=0)
    d = q - p
    lo, hi = np.minimum(p, q), np.maximum(p, q)
    out = []
    for i0 in range(0, m, rows_per_chunk):
        i = np.arange(i0, min(i0 + rows_per_chunk, m))[:, None]
        j = np.arange(m)[None, :]
        # which side of edge j are the ends of edge i, and vice versa
        wx, wy = p[i, 0] - p[j, 0], p[i, 1] - p[j, 1]
        s1 = d[j, 0] * wy - d[j, 1] * wx
        s2 = s1 + (d[j, 0] * d[i, 1] - d[j, 1] * d[i, 0])
        s3 = d[i, 1] * wx - d[i, 0] * wy
        s4 = s3 + (d[i, 0] * d[j, 1] - d[i, 1] * d[j, 0])
        boxes = (
            (lo[i, 0] <= hi[j, 0])
            & (lo[j, 0] <= hi[i, 0])  # needed for collinear pairs
            & (lo[i, 1] <= hi[j, 1])
            & (lo[j, 1] <= hi[i, 1])
        )
        hit = (s1 * s2 <= 0) & (s3 * s4 <= 0) & boxes & (j > i + 1) & ~((i == 0) & (j == m - 1))
        ii, jj = np.nonzero(hit)
        out.append(np.c_[ii + i0, jj])
    return np.concatenate(out)


def timeit(fn, min_time=0.3, max_reps=2000, stat=np.median):
    fn()  # warm-up
    times = []
    start = time.perf_counter()
    while len(times) < max_reps and (time.perf_counter() - start < min_time or len(times) < 3):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return float(stat(times))


def fmt(t):
    return f"{t * 1e3:8.2f} ms" if t < 1 else f"{t:8.2f} s "


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="skip brute force above M = 1000")
    parser.add_argument("--full", action="store_true", help="also brute force M = 8000 (about a minute)")
    args = parser.parse_args(argv)
    brute_max = 1000 if args.quick else 8000 if args.full else 5000

    print("one polygon")
    print(f"{'M':>6}  {'polygon':<13} {'pairs':>5}  {'self_intersections':>18}  {'brute force':>11}  {'speed-up':>8}")
    cases = [(m, "wiggly star", wiggly_star(m)) for m in (200, 500, 1000, 2000, 5000, 8000)]
    cases += [(5000, "figure-eight", figure_eight(5000))]
    results = {}
    for m, name, xy in cases:
        t_fast = timeit(lambda: self_intersections(xy))
        pairs = self_intersections(xy)
        results[(m, name)] = t_fast
        if m <= brute_max:
            t_brute = timeit(lambda: brute_force(xy), min_time=0.5, max_reps=20 if m <= 2000 else 3)
            assert np.array_equal(brute_force(xy), pairs), (m, name)
            brute, speed = fmt(t_brute), f"{t_brute / t_fast:7.0f}x"
        else:
            brute, speed = f"{'-':>11}", f"{'-':>8}"
        print(f"{m:>6}  {name:<13} {len(pairs):>5}  {fmt(t_fast):>18}  {brute:>11}  {speed:>8}")

    print("\ncrossing_frames on a morph-like batch (circle -> figure-eight, linear blend)")
    print(f"{'frames x M':>12}  {'crossing':>8}  {'batched':>11}  {'loop':>11}")
    for n_frames, m in ((120, 200), (300, 1000), (60, 5000)):
        s = np.linspace(0, 1, n_frames)[:, None, None]
        frames = (1 - s) * wiggly_star(m, a=0.05) + s * figure_eight(m)
        t_batch = timeit(lambda: crossing_frames(frames), min_time=0.5, max_reps=20, stat=min)
        t_loop = timeit(lambda: [len(self_intersections(f)) > 0 for f in frames], min_time=0.5, max_reps=20, stat=min)
        got = crossing_frames(frames)
        assert got.tolist() == [len(self_intersections(f)) > 0 for f in frames]
        print(f"{n_frames:>5} x {m:<5}  {int(got.sum()):>8}  {fmt(t_batch):>11}  {fmt(t_loop):>11}")

    ok200, ok5000 = results[(200, "wiggly star")] <= 1e-3, results[(5000, "wiggly star")] <= 20e-3
    print(f"\ntargets: M=200 <= 1 ms: {'met' if ok200 else 'MISSED'}; M=5000 <= 20 ms: {'met' if ok5000 else 'MISSED'}")


if __name__ == "__main__":
    main()
