"""The C1 piecewise-Bézier fit: optimality against an independent numerical minimiser, invariances,
interpolation and C1 on several manifolds, degenerate data, and input validation."""

import numpy as np
import pytest
from scipy.optimize import minimize
from scipy.special import comb

from shapes_core.bezier import de_casteljau, fit_c1
from shapes_core.errors import (
    CutLocusError,
    InvalidInputError,
    NonIncreasingTimesError,
    NotOnManifoldError,
    TooFewPointsError,
)
from shapes_core.manifolds import SO3, Euclidean, Product, Sphere
from tests.manifold_samplers import random_point, random_tangent

R2, R3 = Euclidean(2), Euclidean(3)


# ------------------------------------------------------------------ an independent exact energy
def bernstein_second_derivative(ctrl, s):
    """B''(s) of a Euclidean Bézier curve by the Bernstein formula, shape (len(s), m)."""
    k = ctrl.shape[0] - 1
    if k < 2:
        return np.zeros((s.size, ctrl.shape[1]))
    d2 = ctrl[2:] - 2 * ctrl[1:-1] + ctrl[:-2]
    basis = np.stack([comb(k - 2, i) * s**i * (1 - s) ** (k - 2 - i) for i in range(k - 1)], axis=1)
    return k * (k - 1) * basis @ d2


def exact_energy(segments, times):
    """int |beta''(t)|^2 dt by 8-point Gauss-Legendre per segment (exact for these polynomials)."""
    x, w = np.polynomial.legendre.leggauss(8)
    s, w = 0.5 * (x + 1), 0.5 * w
    total = 0.0
    for ctrl, h in zip(segments, np.diff(times)):
        acc = bernstein_second_derivative(ctrl, s)
        total += np.sum(w * np.sum(acc**2, axis=1)) / h**3
    return total


def euclidean_segments(points, times, u, periodic=False):
    """Control points from knot velocities u, written directly from c1-bezier.md section 3."""
    h = np.diff(times)
    if periodic:
        n = len(points)
        return [
            np.stack(
                [points[k], points[k] + h[k] * u[k], points[(k + 1) % n] - h[k] * u[(k + 1) % n], points[(k + 1) % n]]
            )
            for k in range(n)
        ]
    n = len(points) - 1
    if n == 2:
        return [
            np.stack([points[0], points[1] - 1.5 * h[0] * u[0], points[1]]),
            np.stack([points[1], points[1] + 1.5 * h[1] * u[0], points[2]]),
        ]
    segs = [np.stack([points[0], points[1] - 1.5 * h[0] * u[0], points[1]])]
    for k in range(2, n):  # segment from p_{k-1} to p_k, knots k-1 and k are rows k-2 and k-1 of u
        segs.append(
            np.stack([points[k - 1], points[k - 1] + h[k - 1] * u[k - 2], points[k] - h[k - 1] * u[k - 1], points[k]])
        )
    segs.append(np.stack([points[n - 1], points[n - 1] + 1.5 * h[n - 1] * u[n - 2], points[n]]))
    return segs


def bisector(points, periodic=False):
    nxt = np.roll(points, -1, 0) if periodic else points[2:]
    prv = np.roll(points, 1, 0) if periodic else points[:-2]
    base = points if periodic else points[1:-1]
    vp = (nxt - base) / np.linalg.norm(nxt - base, axis=1, keepdims=True)
    vm = (prv - base) / np.linalg.norm(prv - base, axis=1, keepdims=True)
    d = vp - vm
    return d / np.linalg.norm(d, axis=1, keepdims=True)


def random_times(rng, n, uniform):
    if uniform:
        return np.arange(n + 1, dtype=float)
    return np.concatenate([[0.0], np.cumsum(rng.uniform(0.2, 3.0, size=n))])


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("uniform", [True, False])
@pytest.mark.parametrize("n", [2, 3, 4, 5, 6, 7])
def test_alpha_is_the_minimiser_of_the_exact_energy(dim, uniform, n):
    rng = np.random.default_rng(100 * n + 10 * dim + uniform)
    points = rng.normal(size=(n + 1, dim))
    times = random_times(rng, n, uniform)
    v = bisector(points)

    def energy(alpha):
        return exact_energy(euclidean_segments(points, times, alpha[:, None] * v), times)

    best = minimize(energy, np.zeros(n - 1), method="BFGS", options={"gtol": 1e-11})
    curve = fit_c1(Euclidean(dim), points, times)
    np.testing.assert_allclose(curve.alphas, best.x, atol=2e-6 * max(1.0, np.abs(best.x).max()))
    assert curve.energy() == pytest.approx(best.fun, rel=1e-9)
    assert curve.energy() == pytest.approx(exact_energy(curve.segments, times), rel=1e-12)


@pytest.mark.parametrize("uniform", [True, False])
@pytest.mark.parametrize("n", [2, 3, 5, 7])
def test_free_velocities_minimise_the_exact_energy(uniform, n):
    rng = np.random.default_rng(7 * n + uniform)
    points = rng.normal(size=(n + 1, 2))
    times = random_times(rng, n, uniform)

    def energy(x):
        return exact_energy(euclidean_segments(points, times, x.reshape(n - 1, 2)), times)

    best = minimize(energy, np.zeros(2 * (n - 1)), method="BFGS", options={"gtol": 1e-11})
    free = fit_c1(R2, points, times, directions="free")
    np.testing.assert_allclose(
        free.knot_velocities / 3, best.x.reshape(n - 1, 2), atol=2e-6 * max(1.0, np.abs(best.x).max())
    )
    assert free.energy() <= fit_c1(R2, points, times).energy() + 1e-12


@pytest.mark.parametrize("n", [2, 3, 5])
@pytest.mark.parametrize("directions", ["bisector", "free"])
def test_periodic_fit_minimises_the_cyclic_energy(n, directions):
    rng = np.random.default_rng(n)
    points = rng.normal(size=(n + 1, 2))  # n + 1 points, n + 1 cubic segments around the loop
    times = random_times(rng, n + 1, False)
    v = bisector(points, periodic=True)

    def energy(x):
        u = x[:, None] * v if directions == "bisector" else x.reshape(-1, 2)
        return exact_energy(euclidean_segments(points, times, u, periodic=True), times)

    size = (n + 1) if directions == "bisector" else 2 * (n + 1)
    best = minimize(energy, np.zeros(size), method="BFGS", options={"gtol": 1e-11})
    curve = fit_c1(R2, points, times, directions=directions, periodic=True)
    assert curve.energy() == pytest.approx(best.fun, rel=1e-8)
    # closed and C1 across the wrap
    np.testing.assert_allclose(curve(times[-1]), points[0], atol=1e-12)
    np.testing.assert_allclose(curve.knot_velocity(0, "left"), curve.knot_velocity(0, "right"), atol=1e-12)
    # evaluation wraps modulo the period
    np.testing.assert_allclose(curve(times[0] + 0.3), curve(times[-1] + 0.3), atol=1e-12)


def test_the_seed_printed_sign_of_c_n_minus_1_is_worse():
    """The corrected last row gives the optimum; the seed's printed sign gives more energy."""
    rng = np.random.default_rng(5)
    points = rng.normal(size=(6, 2))
    curve = fit_c1(R2, points)
    v = curve.directions
    n = 5
    a = np.diag(np.full(n - 1, 4.0)) + np.diag(np.sum(v[:-1] * v[1:], 1), 1) + np.diag(np.sum(v[:-1] * v[1:], 1), -1)
    a[0] *= 3
    a[-1] *= 3
    c = np.array([np.dot(points[i + 1] - points[i - 1], v[i - 1]) for i in range(1, n)])
    c[0] = 3 * np.dot(points[2] - points[1], v[0]) - 2 * np.dot(points[0] - points[1], v[0])
    c[-1] = 3 * np.dot(points[n - 2] - points[n - 1], v[-1]) - 2 * np.dot(points[n] - points[n - 1], v[-1])  # seed
    seed_alpha = np.linalg.solve(a, c)
    seed_energy = exact_energy(euclidean_segments(points, np.arange(6.0), seed_alpha[:, None] * v), np.arange(6.0))
    assert seed_energy > curve.energy() * 1.01
    c[-1] = -c[-1]  # the corrected sign reproduces our solution
    np.testing.assert_allclose(np.linalg.solve(a, c), curve.alphas, atol=1e-12)


def test_three_points_closed_form():
    rng = np.random.default_rng(2)
    p = rng.normal(size=(3, 2))
    curve = fit_c1(R2, p)
    v = curve.directions[0]
    assert curve.alphas[0] == pytest.approx(np.dot((p[2] - p[1]) - (p[0] - p[1]), v) / 6)
    assert [s.shape[0] for s in curve.segments] == [3, 3]


def test_two_points_give_the_geodesic():
    s2 = Sphere(2)
    p = np.array([[1.0, 0, 0], [0, 1.0, 0]])
    curve = fit_c1(s2, p, times=[2.0, 4.0])
    np.testing.assert_allclose(curve(3.0), s2.geodesic(p[0], p[1], 0.5), atol=1e-15)
    assert curve.alphas.size == 0


def test_affine_time_change_keeps_control_points():
    rng = np.random.default_rng(9)
    p = rng.normal(size=(6, 3))
    times = random_times(rng, 5, False)
    for directions in ("bisector", "free"):
        a = fit_c1(R3, p, times, directions=directions)
        b = fit_c1(R3, p, 2.5 * times - 7.0, directions=directions)
        for sa, sb in zip(a.segments, b.segments):
            np.testing.assert_allclose(sa, sb, atol=3e-14)
        if directions == "bisector":
            np.testing.assert_allclose(b.alphas, a.alphas / 2.5, atol=1e-14)


@pytest.mark.parametrize("manifold", [R2, Sphere(2)], ids=["R2", "S2"])
def test_reversing_the_data_reverses_the_curve(manifold):
    rng = np.random.default_rng(4)
    if isinstance(manifold, Sphere):
        p = manifold.exp(np.array([0, 0, 1.0]), random_tangent(manifold, np.tile([0, 0, 1.0], (6, 1)), rng, 1.2))
    else:
        p = rng.normal(size=(6, 2))
    times = random_times(rng, 5, False)
    fwd = fit_c1(manifold, p, times)
    rev = fit_c1(manifold, p[::-1], times[-1] - times[::-1])
    ts = np.linspace(times[0], times[-1], 37)
    np.testing.assert_allclose(fwd.evaluate(ts), rev.evaluate(times[-1] - ts), atol=1e-12)


def manifold_data(name, rng, n):
    """Smooth random walks on each manifold (steps well inside the injectivity radius)."""
    m = {
        "R2": R2,
        "S2": Sphere(2),
        "SO3": SO3(),
        "SE3": Product(SO3(), Euclidean(3)),
        "SO3xS2": Product(SO3(), Sphere(2)),
    }[name]
    pts = [random_point(m, rng, 1)[0]]
    for _ in range(n):
        pts.append(m.exp(pts[-1], random_tangent(m, pts[-1][None], rng, 0.8)[0]))
    return m, np.stack(pts)


@pytest.mark.parametrize("name", ["R2", "S2", "SO3", "SE3", "SO3xS2"])
@pytest.mark.parametrize("directions", ["bisector", "free"])
@pytest.mark.parametrize("periodic", [False, True])
def test_interpolates_and_is_c1_at_every_knot(name, directions, periodic):
    rng = np.random.default_rng(len(name))
    m, p = manifold_data(name, rng, 5)
    times = random_times(rng, 6 if periodic else 5, False)
    curve = fit_c1(m, p, times, directions=directions, periodic=periodic)
    knots = times[:-1] if periodic else times
    np.testing.assert_allclose(curve.evaluate(knots), p, atol=1e-12)
    d = 1e-6
    inner_knots = range(len(p)) if periodic else range(1, len(p) - 1)
    for i in inner_knots:
        ti = times[i]
        left = -m.log(p[i], curve(ti - d if i > 0 else times[-1] - d)) / d
        right = m.log(p[i], curve(ti + d)) / d
        scale = max(1.0, float(m.norm(p[i], right)))
        np.testing.assert_allclose(left, right, atol=1e-4 * scale)  # finite-difference accuracy
        np.testing.assert_allclose(right, curve.knot_velocities[list(inner_knots).index(i)], atol=1e-4 * scale)
        np.testing.assert_allclose(curve.knot_velocity(i, "left"), curve.knot_velocity(i, "right"), atol=1e-10 * scale)


def test_velocity_and_speed_on_the_sphere_are_continuous():
    rng = np.random.default_rng(11)
    m, p = manifold_data("S2", rng, 4)
    curve = fit_c1(m, p)
    for ti in curve.times[1:-1]:
        before, after = curve.speed([ti - 1e-4, ti + 1e-4])
        assert abs(before - after) < 1e-3 * max(1.0, after)


def test_equispaced_control_points_on_a_geodesic_reproduce_it():
    s2 = Sphere(2)
    a, b = np.array([1.0, 0, 0]), np.array([0, 0.6, 0.8])
    ctrl = s2.geodesic(a, b, np.array([0, 1 / 3, 2 / 3, 1]))
    s = np.linspace(0, 1, 11)
    np.testing.assert_allclose(de_casteljau(s2, ctrl, s), s2.geodesic(a, b, s), atol=1e-14)
    so3 = SO3()
    r = random_point(so3, np.random.default_rng(0), 2)
    ctrl = so3.geodesic(r[0], r[1], np.linspace(0, 1, 4))
    np.testing.assert_allclose(de_casteljau(so3, ctrl, s), so3.geodesic(r[0], r[1], s), atol=1e-13)


def test_euclidean_de_casteljau_matches_bernstein():
    rng = np.random.default_rng(0)
    ctrl = rng.normal(size=(4, 2))
    s = np.linspace(0, 1, 9)
    bern = sum(comb(3, i) * np.outer(s**i * (1 - s) ** (3 - i), ctrl[i]) for i in range(4))
    np.testing.assert_allclose(de_casteljau(R2, ctrl, s), bern, atol=1e-15)


def test_sphere_energy_estimate_converges_to_the_euclidean_limit():
    """Data in a tiny cap behave like R^2: the discrete energy matches the exact flat energy."""
    s2 = Sphere(2)
    rng = np.random.default_rng(1)
    flat = 1e-3 * rng.normal(size=(5, 2))
    p = s2.exp(np.array([0, 0, 1.0]), np.column_stack([flat, np.zeros(5)]))
    e_sphere = fit_c1(s2, p).energy(samples_per_segment=128)
    e_flat = fit_c1(R2, flat).energy()
    assert e_sphere == pytest.approx(e_flat, rel=2e-3)


# ------------------------------------------------------------------ degenerate data
def test_coincident_points_follow_the_policy():
    p = np.array([[0.0, 0], [1, 0], [1, 0], [2, 1], [3, 0]])
    curve = fit_c1(R2, p)
    v = curve.directions
    np.testing.assert_allclose(v[0], [1, 0], atol=1e-15)  # v_1 = -v_1^- (arrival direction)
    np.testing.assert_allclose(v[1], np.array([1, 1]) / np.sqrt(2), atol=1e-15)  # v_2 = v_2^+
    assert np.all(np.isfinite(curve.evaluate(np.linspace(0, 4, 50))))
    np.testing.assert_allclose(curve.evaluate(curve.times), p, atol=1e-15)


def test_all_points_equal_gives_a_constant_curve():
    p = np.tile([[0.3, -1.0]], (5, 1))
    curve = fit_c1(R2, p)
    np.testing.assert_allclose(curve.alphas, 0.0)
    np.testing.assert_allclose(curve.evaluate(np.linspace(0, 4, 20)), np.tile(p[0], (20, 1)))


def test_cusp_uses_the_data_line_and_signed_alpha():
    p = np.array([[0.0, 0], [1, 0], [2, 0], [1, 0], [0, 0]])  # straight out and back
    curve = fit_c1(R2, p)
    np.testing.assert_allclose(np.abs(curve.directions[1]), [1, 0], atol=1e-15)
    assert np.all(np.isfinite(curve.alphas))
    np.testing.assert_allclose(curve.evaluate(curve.times), p, atol=1e-15)


# ------------------------------------------------------------------ validation
def test_bad_inputs_raise_clear_errors():
    with pytest.raises(TooFewPointsError, match="at least 2"):
        fit_c1(R2, np.zeros((1, 2)))
    with pytest.raises(NonIncreasingTimesError, match="strictly increasing"):
        fit_c1(R2, np.eye(2)[[0, 1, 0]], times=[0, 1, 1])
    with pytest.raises(InvalidInputError, match="shape"):
        fit_c1(R2, np.zeros((4, 3)))
    with pytest.raises(InvalidInputError, match="NaN"):
        fit_c1(R2, np.array([[0, 0], [np.nan, 1.0]]))
    with pytest.raises(InvalidInputError, match="times must have shape"):
        fit_c1(R2, np.eye(2), times=[0, 1, 2])
    with pytest.raises(NotOnManifoldError, match="not on"):
        fit_c1(Sphere(2), np.array([[1.0, 0, 0], [0, 2.0, 0]]))
    with pytest.raises(InvalidInputError, match="directions"):
        fit_c1(R2, np.eye(2), directions="optimal")
    with pytest.raises(InvalidInputError, match="outside the curve's domain"):
        fit_c1(R2, np.eye(2))(3.0)
    with pytest.raises(CutLocusError):
        fit_c1(Sphere(2), np.array([[1.0, 0, 0], [-1.0, 0, 0]]))


def test_quasi_periodic_fit_lifts_a_winding_loop():
    """A loop of angles that winds once: beta(t + T) = beta(t) + shift, C1 across the wrap, optimal."""
    rng = np.random.default_rng(8)
    points = np.column_stack([rng.normal(size=4), [0.0, 1.9, 3.8, 5.0]])  # 2nd coordinate winds by 2 pi
    shift = np.array([0.0, 2 * np.pi])
    times = random_times(rng, 4, False)
    curve = fit_c1(R2, points, times, periodic=True, period_shift=shift)
    np.testing.assert_allclose(curve.segments[-1][-1], points[0] + shift, atol=1e-15)
    np.testing.assert_allclose(curve.knot_velocity(0, "left"), curve.knot_velocity(0, "right"), atol=1e-12)
    lifted = np.vstack([points, points[:1] + shift])
    v = bisector(np.vstack([points[-1:] - shift, points, points[:1] + shift]))  # lifted neighbours

    def energy(alpha):
        u = alpha[:, None] * v
        segs = [
            np.stack(
                [
                    lifted[k],
                    lifted[k] + (times[k + 1] - times[k]) * u[k],
                    lifted[k + 1] - (times[k + 1] - times[k]) * u[(k + 1) % 4],
                    lifted[k + 1],
                ]
            )
            for k in range(4)
        ]
        segs[-1][2] = lifted[4] - (times[4] - times[3]) * u[0]
        return exact_energy(segs, times)

    best = minimize(energy, np.zeros(4), method="BFGS", options={"gtol": 1e-11})
    np.testing.assert_allclose(curve.alphas, best.x, atol=2e-6 * max(1.0, np.abs(best.x).max()))
    with pytest.raises(InvalidInputError, match="period_shift"):
        fit_c1(Sphere(2), np.eye(3), periodic=True, period_shift=np.zeros(3))
