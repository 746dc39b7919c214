import numpy as np
import pytest

from shapes_core.shape_space.align import align_outline, srv_of_outline
from shapes_core.shape_space.closed import closure_residual, project_tangent
from shapes_core.shape_space.geodesic import (
    evaluate_path,
    exp_shoot,
    great_circle_path,
    path_energy,
    path_length,
    path_straightening,
)
from shapes_core.shape_space.srv import l2_inner, l2_norm, prepare_outline, quarter_turn, rotate
from tests.shape_space.curves import blob, ellipse, star

N = 100


def _q(xy):
    return srv_of_outline(prepare_outline(xy), N)


@pytest.fixture(scope="module")
def pair():
    q0 = _q(star(k=3, amp=0.3))
    q1 = align_outline(q0, prepare_outline(blob(7, rot=0.4)), elastic=True).q
    return q0, q1


@pytest.fixture(scope="module")
def result(pair):
    return path_straightening(*pair)


def test_converges_and_every_curve_of_the_path_is_closed(result):
    assert result.converged and result.gradient_norm < 1e-9
    assert result.closure < 1e-8
    res = np.linalg.norm(closure_residual(result.path), axis=-1)  # gap / length (unit-length curves)
    assert np.all(res < 1e-8)
    np.testing.assert_allclose(l2_inner(result.path, result.path), 1.0, atol=1e-13)


def test_energy_decreases_and_length_never_exceeds_the_great_circle(pair, result):
    hist = result.energy_history[~np.isnan(result.energy_history)]
    assert len(hist) == result.iterations + 1
    assert np.all(np.diff(hist) <= 0)
    gc = great_circle_path(*pair)
    assert result.energy <= path_energy(gc)
    assert result.length <= path_length(gc) + 1e-12
    assert result.energy < path_energy(gc) - 1e-9  # the projection bends the great circle


def test_geodesic_between_points_on_a_great_circle_in_c_stays_on_it():
    q0 = _q(ellipse(a=2.0, b=1.0))
    theta = 1.1
    q1 = rotate(q0, theta)  # R(s) q0 = cos s q0 + sin s J q0 is a great circle in C
    res = path_straightening(q0, q1, n_path=10)
    s = theta * np.arange(11) / 10
    np.testing.assert_allclose(res.path, rotate(np.broadcast_to(q0, (11, N, 2)), s), atol=1e-10)
    np.testing.assert_allclose(res.length, theta, rtol=1e-12)


def test_batched_equals_stacked():
    qs = np.stack([_q(blob(s)) for s in range(4)])
    q1 = np.stack([align_outline(qs[0], prepare_outline(blob(s + 10))).q for s in range(4)])
    batched = path_straightening(qs, q1, optimize_rotation=True)
    for i in range(4):
        single = path_straightening(qs[i], q1[i], optimize_rotation=True)
        np.testing.assert_allclose(batched.path[i], single.path, atol=1e-13)
        np.testing.assert_allclose(batched.length[i], single.length, atol=1e-14)
        np.testing.assert_allclose(batched.theta[i], single.theta, atol=1e-14)
        assert batched.iterations[i] == single.iterations


def test_exp_of_log_recovers_the_end_point(pair, result):
    end = exp_shoot(pair[0], result.log())[-1]
    np.testing.assert_allclose(end, pair[1], atol=1e-7)
    np.testing.assert_allclose(l2_norm(result.log()), result.length, rtol=1e-13)


@pytest.mark.parametrize("size", [0.05, 0.3])
def test_log_of_exp_recovers_the_vector(size):
    rng = np.random.default_rng(4)
    q0 = _q(blob(2))
    v = project_tangent(q0, rng.normal(size=q0.shape))
    v *= size / l2_norm(v)
    path = exp_shoot(q0, v)
    np.testing.assert_allclose(path_length(path), size, rtol=1e-12)
    res = path_straightening(q0, path[-1])
    np.testing.assert_allclose(res.log(), v, atol=1e-8)


def test_log_is_horizontal_when_the_rotation_is_optimised(pair):
    q0, q1 = pair
    misaligned = rotate(q1, 0.3)
    plain = path_straightening(q0, misaligned)
    assert abs(l2_inner(plain.log(), quarter_turn(q0))) > 0.1  # the check can fail
    res = path_straightening(q0, misaligned, optimize_rotation=True)
    assert abs(l2_inner(res.log(), quarter_turn(q0))) < 1e-8 * res.length
    assert res.length < plain.length
    np.testing.assert_allclose(res.path[-1], rotate(misaligned, res.theta), atol=1e-15)


def test_warm_start_converges_faster_to_the_same_path(pair, result):
    q0, q1 = pair
    rng = np.random.default_rng(5)
    q1b = exp_shoot(q1, 0.01 * project_tangent(q1, rng.normal(size=q1.shape)))[-1]
    cold = path_straightening(q0, q1b)
    warm = path_straightening(q0, q1b, init_path=result.path)
    assert warm.iterations <= cold.iterations
    # the warm initial path is much closer (in energy) to the geodesic than the great circle
    excess_cold = cold.energy_history[0] - cold.energy
    excess_warm = warm.energy_history[0] - warm.energy
    assert excess_warm < 0.2 * excess_cold
    np.testing.assert_allclose(warm.path, cold.path, atol=1e-8)


def test_warm_start_with_unchanged_ends_is_one_gradient_check(pair):
    q0, q1 = pair
    first = path_straightening(q0, q1, optimize_rotation=True)
    again = path_straightening(q0, q1, optimize_rotation=True, init_path=first.path)
    assert again.iterations == 0 and again.converged
    np.testing.assert_allclose(again.path, first.path, atol=1e-14)
    np.testing.assert_allclose(again.theta, first.theta, atol=1e-14)


def test_evaluate_path_interpolates_nodes_and_ends(result):
    k = result.path.shape[0] - 1
    pts = evaluate_path(result.path, np.arange(k + 1) / k)
    np.testing.assert_array_equal(pts[0], result.path[0])
    np.testing.assert_array_equal(pts[-1], result.path[-1])
    np.testing.assert_allclose(pts, result.path, atol=1e-15)
    mid = evaluate_path(result.path, 0.5 / k)
    assert np.linalg.norm(closure_residual(mid)) < 1e-11
    np.testing.assert_allclose(l2_norm(mid - result.path[0]), l2_norm(mid - result.path[1]), rtol=1e-6)
