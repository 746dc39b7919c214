"""Speed of the shape space: distances, geodesics, warm starts; fdasrsf for comparison if it is installed.

Run by hand: ``.venv/bin/python benchmarks/bench_shape_space.py``. Prints tables; asserts nothing.
``--no-fdasrsf`` (or ``SHAPEMORPH_BENCH_NO_FDASRSF=1``) skips the fdasrsf comparison, which takes minutes;
``--dp`` prints only the table of the elastic matching's dynamic programme (compiled vs its numpy reference);
``--pairs`` only the table of distances and geodesics between real outlines (elastic against rigid, in one run).
"""

from __future__ import annotations

import os

# one OpenBLAS thread, as the app runs (app/__init__.py; README, Performance): read when numpy is first imported
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import contextlib
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from shapes_core.contours import extract_contour  # noqa: E402
from shapes_core.shape_space import ShapeSpace, align, dp  # noqa: E402
from shapes_core.shape_space.closed import project_tangent  # noqa: E402
from shapes_core.shape_space.geodesic import exp_shoot, path_straightening  # noqa: E402


def radial(radius, n=1000, rot=0.0):
    t = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    r = radius(t)
    return np.stack([r * np.cos(t + rot), r * np.sin(t + rot)], axis=1)


def blob(seed, n=1000, rot=0.0):
    rng = np.random.default_rng(seed)
    k = np.arange(1, 5)
    a, b = rng.normal(size=(2, 4)) * 0.15 / k
    return radial(lambda t: 1.0 + np.sum(a * np.cos(k * t[:, None]) + b * np.sin(k * t[:, None]), axis=1), n, rot)


PAIRS = {
    "star3 / blob": (radial(lambda t: 1 + 0.3 * np.cos(3 * t)), blob(7, rot=0.4)),
    "ellipse / star5": (
        radial(lambda t: 2.0 / np.sqrt(np.cos(t) ** 2 + 4 * np.sin(t) ** 2)),
        radial(lambda t: 1 + 0.2 * np.cos(5 * t), rot=1.0),
    ),
    "blob / blob": (blob(1), blob(2, rot=2.0)),
}


def best_time(fn, repeat=5):
    best = np.inf
    out = None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def table_ours():
    print("shapemorph: one aligned geodesic (xy_b aligned to xy_a, then path-straightening, K = 16), and")
    print("distance() = the smaller of both directions (symmetric); best of 5, milliseconds")
    head = (
        f"{'N':>4} {'pair':<16} {'geo rigid':>9} {'it':>3} {'length':>8} {'geo elastic':>11} {'it':>3} "
        f"{'length':>8} {'dist rigid':>10} {'dist elastic':>12}"
    )
    print(head)
    print("-" * len(head))
    for n in (100, 200, 400):
        for name, (a, b) in PAIRS.items():
            s = ShapeSpace(n)
            tr, (rr, _) = best_time(lambda: s.shape_geodesic(a, b, elastic=False))
            te, (re, _) = best_time(lambda: s.shape_geodesic(a, b, elastic=True))
            tdr, _ = best_time(lambda: s.distance(a, b, elastic=False), 3)
            tde, _ = best_time(lambda: s.distance(a, b, elastic=True), 3)
            print(
                f"{n:>4} {name:<16} {1e3 * tr:>9.1f} {int(rr.iterations):>3} {float(rr.length):>8.4f} "
                f"{1e3 * te:>11.1f} {int(re.iterations):>3} {float(re.length):>8.4f} {1e3 * tdr:>10.1f} "
                f"{1e3 * tde:>12.1f}"
            )


MPEG7 = Path(__file__).resolve().parents[2] / "shared/real-shapes/mpeg7"  # next to the repository, if there
REAL_PAIRS = (("horse-1", "deer-1"), ("bird-1", "butterfly-1"), ("camel-1", "elephant-1"))


def real_pairs():
    """Outline pairs of real MPEG-7 silhouettes, or of the procedural ones of tests/hard_shapes.py without them."""
    if MPEG7.is_dir():
        return {f"{a} / {b}": tuple(extract_contour(MPEG7 / f"{x}.gif") for x in (a, b)) for a, b in REAL_PAIRS}
    from tests import hard_shapes as hs

    names = (("horse", "deer"), ("bird", "fish"), ("camel", "elephant"))
    return {f"{a} / {b} (drawn)": tuple(extract_contour(hs.SHAPES[x]()) for x in (a, b)) for a, b in names}


@contextlib.contextmanager
def reference_dp():
    """The elastic matching on the numpy reference of the DP (the code before numba) instead of the compiled one."""
    compiled = align.reparametrize_dp
    align.reparametrize_dp = align.reparametrize_dp_reference
    try:
        yield
    finally:
        align.reparametrize_dp = compiled


def table_dp():
    """The DP of the elastic matching alone, compiled vs numpy reference, and an elastic distance with each."""
    rng = np.random.default_rng(0)
    q0, q1 = rng.normal(size=(200, 2)), rng.normal(size=(200, 2))
    t0 = time.perf_counter()
    align.reparametrize_dp(q0, q1)
    first = time.perf_counter() - t0
    warm, _ = best_time(lambda: align.reparametrize_dp(q0, q1))
    print("reparametrize_dp (neighbourhood 4) of a batch of B: cost grid + DP; reference = numpy (cost grid")
    print("vectorised per step, one Python loop over the rows for the batch), compiled = numba; best of 5, ms")
    print(f"  first call in this process {1e3 * first:.0f} ms (numba cache load, or compiling), then {1e3 * warm:.1f}")
    head = (
        f"{'N':>4} {'B':>2} {'costs ref':>9} {'compiled':>8} {'DP ref':>7} {'compiled':>8} "
        f"{'total ref':>9} {'compiled':>8} {'speed-up':>8}"
    )
    print(head)
    print("-" * len(head))
    steps = dp.dp_steps(4)
    for n in (100, 200, 400):
        for batch in (1, 3):
            q0, q1 = rng.normal(size=(n, 2)), rng.normal(size=(batch, n, 2))
            costs = dp.edge_costs(q0, q1, steps)
            times = [
                best_time(lambda: dp.edge_costs_reference(q0, q1, steps))[0],
                best_time(lambda: dp.edge_costs(q0, q1, steps))[0],
                best_time(lambda: dp.solve_dp_reference(costs, steps))[0],
                best_time(lambda: dp.solve_dp(costs, steps))[0],
            ]
            t_ref, _ = best_time(lambda: align.reparametrize_dp_reference(q0, q1))
            t_new, _ = best_time(lambda: align.reparametrize_dp(q0, q1))
            cells = " ".join(f"{1e3 * t:>{w}.2f}" for t, w in zip(times + [t_ref, t_new], (9, 8, 7, 8, 9, 8)))
            print(f"{n:>4} {batch:>2} {cells} {t_ref / t_new:>7.1f}x")
    print("\nShapeSpace(n_samples=200, elastic=True).distance(a, b), best of 3, milliseconds")
    head = f"{'pair':<26} {'reference DP':>12} {'compiled':>8} {'speed-up':>8} {'same distance':>13}"
    print(head)
    print("-" * len(head))
    s = ShapeSpace(n_samples=200, elastic=True)
    for name, (a, b) in real_pairs().items():
        with reference_dp():
            t_ref, d_ref = best_time(lambda: s.distance(a, b), 3)
        t_new, d_new = best_time(lambda: s.distance(a, b), 3)
        print(f"{name:<26} {1e3 * t_ref:>12.0f} {1e3 * t_new:>8.0f} {t_ref / t_new:>7.2f}x {str(d_ref == d_new):>13}")


def best_cpu_and_wall(fn, repeat=5):
    """Best CPU time (this process) and best wall time of ``repeat`` calls, in seconds."""
    cpu = wall = np.inf
    for _ in range(repeat):
        c0, w0 = time.process_time(), time.perf_counter()
        fn()
        cpu, wall = min(cpu, time.process_time() - c0), min(wall, time.perf_counter() - w0)
    return cpu, wall


def table_pairs(n=200):
    """Elastic against rigid on real outlines, measured in the same run, interleaved pair by pair."""
    print(f"ShapeSpace({n}) on real outlines: distance() rigid (rotation + start point) and elastic, and the elastic")
    print("geodesics: shape_geodesic (one-sided) and geodesic_curves(a, b, 9) (the shorter of both sides, as")
    print("distance); best of 5, CPU ms of this process / wall ms; one BLAS thread")
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    head = (
        f"{'pair':<26} {'rigid':>11} {'elastic':>11} {'ratio':>5} {'shape_geodesic':>14} {'geodesic_curves':>15} "
        f"{'d elastic':>9}"
    )
    print(head)
    print("-" * len(head))
    s = ShapeSpace(n)
    pairs = real_pairs()
    s.distance(*next(iter(pairs.values())))  # compiled kernels loaded
    for name, (a, b) in pairs.items():
        rigid = best_cpu_and_wall(lambda: s.distance(a, b, elastic=False))
        elastic = best_cpu_and_wall(lambda: s.distance(a, b, elastic=True))
        one = best_cpu_and_wall(lambda: s.shape_geodesic(a, b, elastic=True))
        curves = best_cpu_and_wall(lambda: s.geodesic_curves(a, b, 9, elastic=True))
        cells = " ".join(f"{1e3 * c:>5.0f}/{1e3 * w:<5.0f}" for c, w in (rigid, elastic))
        print(
            f"{name:<26} {cells} {elastic[0] / rigid[0]:>5.2f} {1e3 * one[0]:>6.0f}/{1e3 * one[1]:<7.0f} "
            f"{1e3 * curves[0]:>7.0f}/{1e3 * curves[1]:<7.0f} {s.distance(a, b):>9.4f}"
        )
    after = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"load average (1 min) {load:.2f} before, {after:.2f} after, on {os.cpu_count()} CPUs")


def table_warm(n=200, batch=100, jump=0.01):
    """100 geodesics between nearby pairs (the next animation frame): warm vs cold, batched vs one by one."""
    s = ShapeSpace(n, elastic=False)
    q0 = np.stack([s.from_curve(blob(i)) for i in range(batch)])
    q1 = np.stack([s.align(q0[i], blob(i + 1000)).q for i in range(batch)])
    prev = path_straightening(q0, q1, optimize_rotation=True)
    rng = np.random.default_rng(0)

    def nudge(q):
        v = project_tangent(q, rng.normal(size=q.shape))
        if jump == 0.0:
            return q
        v *= jump / np.sqrt(np.mean(np.sum(v * v, axis=-1), axis=-1))[:, None, None]
        return exp_shoot(q, v)[:, -1]

    p0, p1 = nudge(q0), nudge(q1)
    t_cold, cold = best_time(lambda: path_straightening(p0, p1, optimize_rotation=True), 3)
    t_warm, warm = best_time(lambda: path_straightening(p0, p1, optimize_rotation=True, init_path=prev.path), 3)
    t_seq, _ = best_time(lambda: [path_straightening(p0[i], p1[i], optimize_rotation=True) for i in range(batch)], 1)
    err = np.max(np.abs(warm.path - cold.path))
    print(f"\n{batch} geodesics at N = {n}, end points moved by {jump} (L2) from the previous frame's:")
    print(f"  cold, one by one      {1e3 * t_seq:8.1f} ms")
    print(f"  cold, one batch       {1e3 * t_cold:8.1f} ms   mean iterations {cold.iterations.mean():.2f}")
    print(
        f"  warm, one batch       {1e3 * t_warm:8.1f} ms   mean iterations {warm.iterations.mean():.2f}"
        f"   (max |warm - cold| = {err:.1e})"
    )
    print(
        f"  ratios: cold one-by-one / warm batch = {t_seq / t_warm:.1f}x, "
        f"cold batch / warm batch = {t_cold / t_warm:.2f}x"
    )


def table_fdasrsf():
    try:
        import fdasrsf.curve_functions as cf
        import fdasrsf.geodesic as fg
    except ImportError:
        print("\nfdasrsf is not installed: no comparison (pip install fdasrsf)")
        return
    print("\nfdasrsf (closed curves, rotation, DP; its path-straightening with its default k = 5 path points),")
    print("same pairs resampled to N points; ours elastic with K = 16; milliseconds, best of 3")
    head = (
        f"{'N':>4} {'pair':<16} {'fda ps':>8} {'fda len':>8} {'ours':>7} {'len':>8} {'ratio':>6} "
        f"{'fda dist':>9} {'fda d':>7} {'ours':>7} {'d':>7} {'ratio':>6}"
    )
    print(head)
    print("-" * len(head))
    for n in (100, 200, 400):
        for name, (a, b) in PAIRS.items():
            s = ShapeSpace(n)
            ba, bb = s.to_curve(s.from_curve(a)).T.copy(), s.to_curve(s.from_curve(b)).T.copy()
            tf, out = best_time(lambda: fg.path_straightening(ba, bb, init="rand", T=n, k=5), 3)
            tfd, dd = best_time(lambda: cf.elastic_distance_curve(ba, bb, closed=1), 3)
            to, (res, _) = best_time(lambda: s.shape_geodesic(a, b, elastic=True), 3)
            tod, d = best_time(lambda: s.distance(a, b, elastic=True), 3)
            print(
                f"{n:>4} {name:<16} {1e3 * tf:>8.0f} {float(out[0]):>8.4f} {1e3 * to:>7.1f} "
                f"{float(res.length):>8.4f} {tf / to:>6.0f} {1e3 * tfd:>9.0f} {float(dd[0]):>7.4f} "
                f"{1e3 * tod:>7.1f} {d:>7.4f} {tfd / tod:>6.1f}"
            )


if __name__ == "__main__":
    if "--pairs" in sys.argv[1:]:
        table_pairs()
        sys.exit()
    table_dp()  # first: it reports the first DP call of the process
    if "--dp" in sys.argv[1:]:
        sys.exit()
    print()
    table_pairs()
    print()
    table_ours()
    for jump in (0.0, 0.001, 0.01):
        table_warm(jump=jump)
    if "--no-fdasrsf" in sys.argv[1:] or os.environ.get("SHAPEMORPH_BENCH_NO_FDASRSF"):
        print("\nfdasrsf comparison skipped (--no-fdasrsf)")
    else:
        table_fdasrsf()
