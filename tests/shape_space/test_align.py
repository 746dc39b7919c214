import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from shapes_core.polygon import sample_closed
from shapes_core.shape_space.align import (
    _Sampler,
    _unit_srv,
    align_outline,
    align_to_reference,
    best_rotation_shift,
    optimal_rotation,
    reparametrize_dp,
    rotation_shift_correlation,
    srv_of_outline,
)
from shapes_core.shape_space.srv import l2_inner, prepare_outline, rotate, srv_from_curve
from tests.shape_space.curves import blob, star


def _brute_force(q0, q1, n_angles=7200):
    """Best <q0, R(theta) q1(. + tau)> over every shift and a fine grid of angles, refined once by parabola."""
    angles = np.linspace(-np.pi, np.pi, n_angles, endpoint=False)
    best = (-np.inf, None, None)
    for tau in range(q0.shape[0]):
        shifted = np.roll(q1, -tau, axis=0)
        vals = l2_inner(q0[None], rotate(np.broadcast_to(shifted, (n_angles,) + shifted.shape), angles))
        i = int(np.argmax(vals))
        if vals[i] > best[0]:
            best = (vals[i], tau, angles[i])
    return best


@settings(max_examples=10, deadline=None)
@given(seed=st.integers(0, 100_000), n=st.integers(5, 16))
def test_fft_rotation_and_shift_equal_brute_force(seed, n):
    rng = np.random.default_rng(seed)
    q0, q1 = rng.normal(size=(2, n, 2))
    tau, theta, value = best_rotation_shift(q0, q1)
    v_bf, tau_bf, theta_bf = _brute_force(q0, q1)
    # the brute force is on a grid of spacing 2 pi / 7200, so it is below the optimum by O(spacing^2)
    assert v_bf <= value + 1e-12
    assert value - v_bf < 1e-6 * np.sqrt(l2_inner(q0, q0) * l2_inner(q1, q1))
    np.testing.assert_allclose(l2_inner(q0, rotate(np.roll(q1, -tau, axis=0), theta)), value, rtol=1e-12)
    second_best = np.sort(np.abs(rotation_shift_correlation(q0, q1)))[-2]
    if value - second_best > 1e-6:
        assert tau == tau_bf  # a unique best shift
        assert abs(np.angle(np.exp(1j * (theta - theta_bf)))) < 2e-3


def test_sign_convention_recovers_a_known_rotation_and_shift():
    q0 = srv_of_outline(prepare_outline(blob(5)), 64)
    q1 = rotate(np.roll(q0, 7, axis=0), -0.8)  # q1(. + 7) = R(-0.8) q0
    tau, theta, value = best_rotation_shift(q0, q1)
    assert tau == 7
    np.testing.assert_allclose(theta, 0.8, atol=1e-12)
    np.testing.assert_allclose(value, 1.0, atol=1e-12)
    np.testing.assert_allclose(optimal_rotation(q0, rotate(q0, 2.5)), -2.5, atol=1e-12)


def test_batched_fft_alignment_equals_single():
    rng = np.random.default_rng(3)
    q0, q1 = rng.normal(size=(2, 6, 20, 2))
    tau, theta, value = best_rotation_shift(q0, q1)
    for i in range(6):
        t1, th1, v1 = best_rotation_shift(q0[i], q1[i])
        assert tau[i] == t1
        np.testing.assert_allclose([theta[i], value[i]], [th1, v1], atol=1e-14)


def test_dp_of_identical_curves_is_the_identity():
    q = srv_of_outline(prepare_outline(star()), 100)
    np.testing.assert_allclose(reparametrize_dp(q, q), np.linspace(0, 1, 101), atol=1e-12)


def test_dp_undoes_a_reparametrisation():
    n = 128
    poly = prepare_outline(star(k=4, amp=0.35))
    u = np.arange(n) / n
    q0 = srv_from_curve(sample_closed(poly, u))
    q0 /= np.sqrt(l2_inner(q0, q0))
    warp = u + 0.08 * np.sin(2 * np.pi * u)  # increasing, fixes 0 and 1
    q1 = srv_from_curve(sample_closed(poly, warp))
    q1 /= np.sqrt(l2_inner(q1, q1))
    gamma = reparametrize_dp(q0, q1)
    assert np.all(np.diff(gamma) > 0) and gamma[0] == 0 and gamma[-1] == 1
    # q1 o gamma ~ q0 means warp(gamma(t)) ~ t
    back = np.interp(gamma[:-1], np.append(u, 1.0), np.append(warp, 1.0))
    assert np.max(np.abs(back - u)) < 2.0 / n
    q1g = srv_from_curve(sample_closed(poly, back))
    q1g /= np.sqrt(l2_inner(q1g, q1g))
    assert 1 - l2_inner(q0, q1g) < 0.05 * (1 - l2_inner(q0, q1))


def test_elastic_alignment_improves_on_rigid_alignment():
    q0 = srv_of_outline(prepare_outline(star(k=3, amp=0.3)), 100)
    poly = prepare_outline(blob(11, rot=0.7, start=1.0))
    rigid = align_outline(q0, poly, elastic=False)
    elastic = align_outline(q0, poly, elastic=True)
    assert elastic.value > rigid.value + 1e-3
    for al in (rigid, elastic):
        np.testing.assert_allclose(l2_inner(al.q, al.q), 1.0, atol=1e-13)
        assert np.all(np.diff(al.u) > 0) and al.u[-1] < al.u[0] + 1


def test_the_cached_sampler_resamples_as_unit_srv_does():
    poly = prepare_outline(blob(11, rot=0.7, start=1.0))
    sampler = _Sampler(poly)
    rng = np.random.default_rng(5)
    for u in (np.arange(64) / 64, np.sort(rng.uniform(-0.3, 0.9, 64)), np.arange(64) / 64 + 0.999):
        q, length = sampler.unit_srv(u)
        q_ref, length_ref = _unit_srv(poly, u)
        np.testing.assert_allclose(q, q_ref, rtol=0, atol=1e-14)
        assert length == pytest.approx(length_ref, rel=1e-14)
    # an outline with a repeated vertex (a zero-length edge) samples without NaN
    poly2 = np.insert(poly, 5, poly[5], axis=0)
    q, _ = _Sampler(poly2).unit_srv(np.arange(64) / 64)
    np.testing.assert_allclose(q, _unit_srv(poly2, np.arange(64) / 64)[0], rtol=0, atol=1e-14)


def test_align_to_reference_keeps_the_better_of_both_sides():
    n = 64
    ref_poly = prepare_outline(star(k=3, amp=0.3))
    ref_curve = sample_closed(ref_poly, np.arange(n) / n)
    q0 = srv_of_outline(ref_poly, n)
    poly = prepare_outline(blob(11, rot=0.7, start=1.0))
    both = align_to_reference(q0, ref_curve, poly, elastic=True)
    direct = align_outline(q0, poly, elastic=True)
    assert both.value >= direct.value
    assert both.value == pytest.approx(float(l2_inner(q0, both.q)), abs=1e-9)
    np.testing.assert_allclose(l2_inner(both.q, both.q), 1.0, atol=1e-13)
