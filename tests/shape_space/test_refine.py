import numpy as np
import pytest
from scipy.optimize import approx_fprime

from shapes_core.polygon import sample_closed
from shapes_core.shape_space.align import align_outline, optimal_rotation, reparametrize_dp, srv_of_outline
from shapes_core.shape_space.refine import _lbfgsb_loop, _WarpObjective, refine_warp
from shapes_core.shape_space.srv import l2_inner, prepare_outline, rotate, srv_from_curve
from tests.shape_space.curves import blob, star

N = 96


def _value(q0, poly, u, theta=None):
    """<q0, R q(u)> / |q(u)| computed independently: resample, SRV, normalise, best (or given) rotation."""
    q = srv_from_curve(sample_closed(poly, u))
    q = q / np.sqrt(l2_inner(q, q))
    return float(l2_inner(q0, rotate(q, optimal_rotation(q0, q) if theta is None else theta)))


@pytest.mark.parametrize("theta", [None, 0.3])
def test_objective_and_gradient_match_an_independent_value_and_finite_differences(theta):
    q0 = srv_of_outline(prepare_outline(star(k=3, amp=0.3)), N)
    poly = prepare_outline(blob(11, rot=0.7, start=1.0))
    objective = _WarpObjective(q0, poly, theta)
    rng = np.random.default_rng(3)
    x = np.concatenate([[0.013], 0.3 * rng.standard_normal(N)])
    f, grad = objective(x)
    u, _ = objective.params(x)
    assert np.all(np.diff(u) > 0) and u[-1] < u[0] + 1
    assert f == pytest.approx(-_value(q0, poly, u, theta), abs=1e-12)
    numeric = approx_fprime(x, lambda y: objective(y)[0], 1e-7)
    np.testing.assert_allclose(grad, numeric, atol=2e-5 * np.max(np.abs(numeric)))


def test_refinement_improves_on_the_dynamic_programme_and_recovers_a_known_warp():
    """A curve against a smoothly re-parametrised copy of itself: the best value is 1 (the warp undone).
    The DP's grid solution falls short of it; the refinement gets much closer, and its value is exact."""
    poly = prepare_outline(star(k=4, amp=0.35))
    t = np.arange(N) / N
    q0 = srv_from_curve(sample_closed(poly, t))
    q0 /= np.sqrt(l2_inner(q0, q0))
    warp = t + 0.08 * np.sin(2 * np.pi * t)
    q1 = srv_from_curve(sample_closed(poly, warp))
    q1 /= np.sqrt(l2_inner(q1, q1))
    gamma = reparametrize_dp(q0, q1)
    u_dp = np.interp(gamma[:-1], np.append(t, 1.0), np.append(warp, 1.0))  # the DP's warp of poly
    dp_gap = 1.0 - _value(q0, poly, u_dp, 0.0)
    u, value = refine_warp(q0, poly, u_dp, theta=0.0)
    assert value == pytest.approx(_value(q0, poly, u, 0.0), abs=1e-12)
    assert 1.0 - value < 0.01 * dp_gap
    assert np.max(np.abs(u - t)) < 0.2 / N < np.max(np.abs(u_dp - t))


def test_elastic_alignment_is_at_least_as_good_as_without_the_refinement(monkeypatch):
    import shapes_core.shape_space.align as align

    q0 = srv_of_outline(prepare_outline(star(k=3, amp=0.3)), N)
    poly = prepare_outline(blob(11, rot=0.7, start=1.0))
    refined = align_outline(q0, poly, elastic=True)
    monkeypatch.setattr(align._Aligner, "refined", lambda self, al: al)
    plain = align_outline(q0, poly, elastic=True)
    assert refined.value >= plain.value
    assert refined.value == pytest.approx(float(l2_inner(q0, refined.q)), abs=1e-9)


@pytest.mark.parametrize("theta", [None, 0.3])
def test_the_optimiser_loop_is_scipys_minimize_to_the_last_bit(theta):
    """refine_warp drives scipy's L-BFGS-B step itself (without minimize's wrappers): the same iterates."""
    from scipy.optimize import minimize

    q0 = srv_of_outline(prepare_outline(star(k=3, amp=0.3)), N)
    poly = prepare_outline(blob(11, rot=0.7, start=1.0))
    objective = _WarpObjective(q0, poly, theta)
    rng = np.random.default_rng(4)
    for iterations in (1, 7, 30):
        x0 = np.concatenate([[0.02], 0.2 * rng.standard_normal(N)])
        expected = minimize(objective, x0, jac=True, method="L-BFGS-B", options={"maxiter": iterations})
        x, f = _lbfgsb_loop(objective, x0, iterations)
        np.testing.assert_array_equal(x, expected.x)
        assert f == float(expected.fun)
