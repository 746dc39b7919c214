"""The conformance suite every manifold runs (Manifolds.jl `test_manifold`-style)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from shapes_core.errors import CutLocusError, InvalidInputError, NotOnManifoldError
from shapes_core.manifolds import SO3, Euclidean, Product, Sphere
from shapes_core.manifolds.so3 import matrix_to_rotation_vector, rotation_vector_to_matrix
from tests.manifold_samplers import MANIFOLDS, random_point, random_tangent, safe_radius, tol

names = list(MANIFOLDS)


@pytest.fixture(params=names)
def m(request):
    return MANIFOLDS[request.param]


@pytest.fixture
def rng():
    return np.random.default_rng(12345)


def test_exp_of_zero_is_identity(m, rng):
    p = random_point(m, rng, 7)
    np.testing.assert_allclose(m.exp(p, np.zeros_like(p)), p, atol=tol(m, 1e-14))


def test_exp_log_inverse_inside_injectivity_radius(m, rng):
    p = random_point(m, rng, 50)
    v = random_tangent(m, p, rng, safe_radius(m))
    q = m.exp(p, v)
    m.check_point(q)
    np.testing.assert_allclose(m.log(p, q), v, atol=tol(m, 1e-9))
    np.testing.assert_allclose(m.exp(p, m.log(p, q)), q, atol=tol(m, 1e-12))


def test_log_is_tangent(m, rng):
    p = random_point(m, rng, 20)
    q = m.exp(p, random_tangent(m, p, rng, safe_radius(m)))
    v = m.log(p, q)
    np.testing.assert_allclose(m.project_tangent(p, v), v, atol=tol(m, 1e-12))


def test_dist_is_norm_of_log_and_symmetric(m, rng):
    p = random_point(m, rng, 30)
    q = m.exp(p, random_tangent(m, p, rng, safe_radius(m)))
    d = m.dist(p, q)
    np.testing.assert_allclose(d, m.norm(p, m.log(p, q)), atol=tol(m, 1e-10))
    np.testing.assert_allclose(d, m.dist(q, p), atol=tol(m, 1e-10))
    np.testing.assert_allclose(m.dist(p, p), 0.0, atol=tol(m, 1e-7))


def test_geodesic_endpoints_and_midpoint(m, rng):
    p = random_point(m, rng, 10)
    q = m.exp(p, random_tangent(m, p, rng, safe_radius(m)))
    np.testing.assert_allclose(m.geodesic(p, q, 0.0), p, atol=tol(m, 1e-12))
    np.testing.assert_allclose(m.geodesic(p, q, 1.0), q, atol=tol(m, 1e-10))
    mid = m.geodesic(p, q, 0.5)
    np.testing.assert_allclose(m.dist(p, mid), 0.5 * m.dist(p, q), atol=tol(m, 1e-9))
    np.testing.assert_allclose(m.dist(mid, q), 0.5 * m.dist(p, q), atol=tol(m, 1e-9))


def test_batched_equals_stacked(m, rng):
    p = random_point(m, rng, 6)
    q = m.exp(p, random_tangent(m, p, rng, safe_radius(m)))
    t = np.linspace(0.1, 0.9, 6)
    batched = {
        "exp": m.exp(p, m.log(p, q)),
        "log": m.log(p, q),
        "dist": m.dist(p, q),
        "geodesic": m.geodesic(p, q, t),
        "inner": m.inner(p, m.log(p, q), m.log(p, q)),
    }
    for i in range(6):
        np.testing.assert_allclose(m.log(p[i], q[i]), batched["log"][i], atol=tol(m, 1e-13))
        np.testing.assert_allclose(m.exp(p[i], m.log(p[i], q[i])), batched["exp"][i], atol=tol(m, 1e-13))
        np.testing.assert_allclose(m.dist(p[i], q[i]), batched["dist"][i], atol=tol(m, 1e-13))
        np.testing.assert_allclose(m.geodesic(p[i], q[i], t[i]), batched["geodesic"][i], atol=tol(m, 1e-13))
        np.testing.assert_allclose(
            m.inner(p[i], batched["log"][i], batched["log"][i]), batched["inner"][i], atol=tol(m, 1e-13)
        )


def test_broadcasting_of_leading_axes(m, rng):
    p = random_point(m, rng, 4)
    v = np.stack([random_tangent(m, p, rng, 0.5) for _ in range(3)])  # (3, 4, *shape)
    out = m.exp(p, v)
    assert out.shape == v.shape
    np.testing.assert_allclose(out[2, 1], m.exp(p[1], v[2, 1]), atol=tol(m, 1e-14))


def test_small_vectors_stay_finite(m, rng):
    p = random_point(m, rng, 5)
    v = random_tangent(m, p, rng, 1.0)
    tiny = m._scale(np.full(5, 1e-12), v)
    q = m.exp(p, tiny)
    assert np.all(np.isfinite(q))
    # rounding of p + tiny is eps * |p| ~ 1e-16, i.e. 1e-4 relative to |tiny|
    np.testing.assert_allclose(m.log(p, q), tiny, atol=tol(m, 1e-15))
    assert np.all(np.isfinite(m.log(p, p)))


def test_tangent_basis_is_orthonormal(m, rng):
    p = random_point(m, rng, 4)
    b = m.tangent_basis(p)
    if b is None:  # documented for high-dimensional manifolds (shape space): the fit projects instead
        assert m.dim > 100
        return
    assert b.shape == p.shape + (m.dim,)
    cols = np.moveaxis(b, -1, 1)  # (4, dim, *point_shape)
    gram = m.inner(p[:, None, None], cols[:, :, None], cols[:, None, :])
    np.testing.assert_allclose(gram, np.broadcast_to(np.eye(m.dim), gram.shape), atol=tol(m, 1e-12))
    tangent = np.moveaxis(b, -1, 0)
    np.testing.assert_allclose(m.project_tangent(p, tangent), tangent, atol=tol(m, 1e-12))


def test_invalid_input_is_rejected(m, rng):
    p = random_point(m, rng, 3)
    with pytest.raises(InvalidInputError, match="shape"):
        m.as_points(p[..., :-1] if p.shape[-1] > 1 else p[:, None])
    bad = p.copy()
    bad.flat[0] = np.nan
    with pytest.raises(InvalidInputError, match="NaN"):
        m.as_points(bad)
    if not isinstance(m, Euclidean):
        with pytest.raises(NotOnManifoldError, match="not on"):
            m.as_points(2.0 * p + 0.1)


# ------------------------------------------------------------------ manifold-specific facts
def test_sphere_antipodal_log_raises():
    s = Sphere(2)
    p = np.array([0.0, 0.0, 1.0])
    with pytest.raises(CutLocusError, match="antipodal"):
        s.log(p, -p)
    assert s.dist(p, -p) == pytest.approx(np.pi)


def test_sphere_known_values():
    s = Sphere(2)
    p, q = np.array([1.0, 0, 0]), np.array([0, 1.0, 0])
    np.testing.assert_allclose(s.log(p, q), [0, np.pi / 2, 0], atol=1e-15)
    np.testing.assert_allclose(s.geodesic(p, q, 0.5), [np.sqrt(0.5), np.sqrt(0.5), 0], atol=1e-15)


def test_so3_tangent_convention_and_known_rotation():
    r = SO3()
    rz = rotation_vector_to_matrix(np.array([0, 0, np.pi / 2]))
    np.testing.assert_allclose(rz @ [1, 0, 0], [0, 1, 0], atol=1e-15)
    v = r.log(np.eye(3), rz)
    np.testing.assert_allclose(r.to_body(np.eye(3), v), [0, 0, np.pi / 2], atol=1e-15)
    assert r.dist(np.eye(3), rz) == pytest.approx(np.pi / 2)
    # left-invariance: dist(A R, A Q) = dist(R, Q)
    rng = np.random.default_rng(3)
    a, b, c = rotation_vector_to_matrix(rng.normal(size=(3, 3)))
    assert r.dist(a @ b, a @ c) == pytest.approx(r.dist(b, c), abs=1e-12)


def test_so3_rotation_by_pi_is_deterministic_and_consistent():
    for axis in (np.array([0, 0, 1.0]), np.array([1, -2, 2.0]) / 3, np.array([0, -1.0, 0])):
        rot = rotation_vector_to_matrix(np.pi * axis)
        w = matrix_to_rotation_vector(rot)
        assert np.linalg.norm(w) == pytest.approx(np.pi)
        assert w[np.argmax(np.abs(w))] > 0
        np.testing.assert_allclose(rotation_vector_to_matrix(w), rot, atol=1e-12)
    near = rotation_vector_to_matrix((np.pi - 1e-9) * np.array([1, 2, 2.0]) / 3)
    np.testing.assert_allclose(matrix_to_rotation_vector(near), (np.pi - 1e-9) * np.array([1, 2, 2.0]) / 3, atol=1e-7)


def test_so3_rejects_reflection():
    with pytest.raises(NotOnManifoldError, match="reflection"):
        SO3().as_points(np.diag([1.0, 1.0, -1.0]))


def test_product_is_factorwise():
    rng = np.random.default_rng(0)
    se3 = Product(SO3(), Euclidean(3))
    a, b = rotation_vector_to_matrix(rng.normal(size=(2, 3)))
    x, y = rng.normal(size=(2, 3))
    p, q = se3.join(a, x), se3.join(b, y)
    assert p.shape == (12,)
    rot, trans = se3.split(se3.log(p, q))
    np.testing.assert_allclose(rot, SO3().log(a, b), atol=1e-14)
    np.testing.assert_allclose(trans, y - x, atol=1e-14)
    assert se3.dist(p, q) == pytest.approx(np.hypot(SO3().dist(a, b), np.linalg.norm(y - x)))


# ------------------------------------------------------------------ property tests
@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), t=st.floats(0.0, 1.0), name=st.sampled_from(names))
def test_geodesic_splits_distance(seed, t, name):
    m = MANIFOLDS[name]
    rng = np.random.default_rng(seed)
    p = random_point(m, rng, 1)[0]
    q = m.exp(p, random_tangent(m, p[None], rng, safe_radius(m))[0])
    x = m.geodesic(p, q, t)
    d = m.dist(p, q)
    assert m.dist(p, x) == pytest.approx(t * d, abs=tol(m, 1e-8))
    assert m.dist(x, q) == pytest.approx((1 - t) * d, abs=tol(m, 1e-8))


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), name=st.sampled_from(names))
def test_triangle_inequality(seed, name):
    m = MANIFOLDS[name]
    p, q, r = random_point(m, np.random.default_rng(seed), 3)
    assert m.dist(p, r) <= m.dist(p, q) + m.dist(q, r) + tol(m, 1e-10)
