import numpy as np
import pytest

from shapes_core.errors import ConvergenceError
from shapes_core.polygon import resample_closed
from shapes_core.shape_space.closed import (
    TangentFrame,
    closure_error,
    closure_normals,
    closure_residual,
    normal_basis,
    project_tangent,
    project_to_closed,
)
from shapes_core.shape_space.srv import l2_inner, l2_norm, srv_from_curve
from tests.shape_space.curves import blob, star


@pytest.fixture
def q():
    return srv_from_curve(resample_closed(star(n=500), 100))


def test_projection_closes_exactly_and_has_unit_length(q):
    rng = np.random.default_rng(0)
    noisy = q + 0.3 * rng.normal(size=(5,) + q.shape)  # far from closed
    assert np.all(np.linalg.norm(closure_residual(noisy / l2_norm(noisy)[:, None, None]), axis=-1) > 1e-3)
    p = project_to_closed(noisy)
    np.testing.assert_allclose(l2_inner(p, p), 1.0, atol=1e-14)
    assert np.all(np.linalg.norm(closure_residual(p), axis=-1) < 1e-11)
    np.testing.assert_allclose(project_to_closed(p), p, atol=1e-15)


def test_projection_with_zero_length_edges_has_no_nan(q):
    q = q.copy()
    q[10:20] = 0.0
    p = project_to_closed(q)
    assert np.all(np.isfinite(p))
    assert closure_error(p) < 1e-11


def test_unclosable_curve_raises_instead_of_returning_it():
    straight = np.tile([1.0, 0.0], (50, 1))  # every edge points the same way
    with pytest.raises(ConvergenceError, match="did not converge.*closure residual"):
        project_to_closed(straight)


def test_too_few_iterations_raises(q):
    rng = np.random.default_rng(1)
    with pytest.raises(ConvergenceError, match="after 1 Newton iterations"):
        project_to_closed(q + 0.5 * rng.normal(size=q.shape), max_iter=1)


def test_tangent_projection_is_orthogonal_to_the_normal_space():
    rng = np.random.default_rng(2)
    p = project_to_closed(srv_from_curve(resample_closed(blob(3), 80)))
    v = rng.normal(size=(4,) + p.shape)
    vt = project_tangent(p, v)
    np.testing.assert_allclose(l2_inner(vt, p), 0.0, atol=1e-14)
    np.testing.assert_allclose(l2_inner(vt[:, None], closure_normals(p)), 0.0, atol=1e-13)
    np.testing.assert_allclose(project_tangent(p, vt), vt, atol=1e-14)
    # a tangent vector moves along C to second order
    eps = 1e-5
    moved = (p + eps * vt[0]) / l2_norm(p + eps * vt[0])
    assert np.linalg.norm(closure_residual(moved)) < 10 * eps**2


def test_zero_or_nan_curve_raises_instead_of_returning_nan():
    with pytest.raises(ConvergenceError, match="zero or not finite"):
        project_to_closed(np.zeros((3, 16, 2)))
    q = np.ones((16, 2))
    q[3, 0] = np.nan
    with pytest.raises(ConvergenceError, match="zero or not finite"):
        project_to_closed(q)


def test_tangent_frame_reused_for_several_vectors_matches_the_normal_space_solve():
    rng = np.random.default_rng(3)
    p = project_to_closed(srv_from_curve(resample_closed(blob(4), 60)) + 0.05 * rng.normal(size=(3, 60, 2)))
    frame = TangentFrame(p)
    nu = normal_basis(p)  # (3, 3, N, 2): q, n_1, n_2
    gram = l2_inner(nu[:, :, None], nu[:, None, :])
    for _ in range(2):  # one frame, two vectors
        v = rng.normal(size=p.shape)
        c = np.linalg.solve(gram, l2_inner(nu, v[:, None])[..., None])[..., 0]
        expected = v - np.einsum("bj,bjki->bki", c, nu)
        np.testing.assert_allclose(frame.project(v), expected, atol=1e-13)
    # batch axes broadcast both ways: one point, many vectors; many points, one vector
    v = rng.normal(size=(5, 1) + p.shape[-2:])
    np.testing.assert_allclose(
        TangentFrame(p[0]).project(v), project_tangent(np.broadcast_to(p[0], v.shape), v), atol=1e-13
    )
    assert frame.project(v[0, 0]).shape == p.shape
