"""The shape-preserving options of the C1 fit (:func:`shapes_core.bezier.fit_c1`): the corridor bound on the
handles, Fritsch–Carlson monotone coordinates, and the Kochanek–Bartels tension, continuity and bias."""

import numpy as np
import pytest

from shapes_core.bezier import fit_c1, pull_weight
from shapes_core.errors import InvalidInputError
from shapes_core.manifolds import Euclidean, Sphere

#: a step in 1-D, the classic data on which a C1 cubic fit overshoots
STEP = np.array([[0.0], [0.0], [0.1], [1.0], [1.0], [1.0]])


def _dense(curve, n=4001):
    ts = np.linspace(curve.times[0], curve.times[-1], n)
    return ts, curve.evaluate(ts)


def _one_sided_velocities(curve, t, eps=1e-6):
    before = (curve.evaluate(np.array([t - eps]))[0] - curve.evaluate(np.array([t - 2 * eps]))[0]) / eps
    after = (curve.evaluate(np.array([t + 2 * eps]))[0] - curve.evaluate(np.array([t + eps]))[0]) / eps
    return before, after


def test_the_plain_fit_overshoots_a_step_and_the_monotone_one_does_not():
    plain = fit_c1(Euclidean(1), STEP, directions="free")
    mono = fit_c1(Euclidean(1), STEP, directions="free", monotone=True)
    _, x = _dense(plain)
    assert x.max() > 1.0 + 1e-3 or x.min() < -1e-3  # the data this guards against
    ts, y = _dense(mono)
    assert np.all(np.diff(y[:, 0]) >= -1e-12)  # non-decreasing data, non-decreasing curve
    assert y.min() >= -1e-12 and y.max() <= 1.0 + 1e-12
    np.testing.assert_allclose(mono.evaluate(mono.times), STEP, atol=1e-12)  # still interpolating


def test_monotone_keeps_c1_and_bounds_the_overshoot_at_an_extremum():
    data = np.array([[0.0, 0.0], [1.0, 2.0], [2.0, 1.0], [3.0, 3.0]])  # y has extrema at knots 1 and 2
    curve = fit_c1(Euclidean(2), data, monotone=True)
    for t in curve.times[1:-1]:
        before, after = _one_sided_velocities(curve, t)
        np.testing.assert_allclose(before, after, atol=1e-4)
    ts, xy = _dense(curve)
    assert np.all(np.diff(xy[:, 0]) >= -1e-12)  # x is monotone data: monotone curve
    seg = (ts >= 0) & (ts <= 1)
    # at the maximum y = 2 the velocity is kept (the path moves on) but the overshoot is a small share of the chord
    assert xy[seg, 1].max() - 2.0 < 0.1 * 1.0
    assert np.linalg.norm(curve.knot_velocities[0]) > 0


def test_monotone_needs_a_euclidean_space():
    pts = np.array([[1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0]])
    with pytest.raises(InvalidInputError, match="Euclidean"):
        fit_c1(Sphere(2), pts, monotone=True)


@pytest.mark.parametrize("kappa", [0.1, 0.25])
def test_handle_bound_keeps_every_control_point_within_the_corridor(kappa):
    sphere = Sphere(2)
    rng = np.random.default_rng(3)
    pts = np.column_stack([rng.normal(size=(6, 2)), np.full(6, 2.0)])
    pts /= np.linalg.norm(pts, axis=1, keepdims=True)
    times = np.array([0.0, 0.4, 1.5, 1.9, 3.0, 3.3])  # uneven: long velocities next to short segments
    plain = fit_c1(sphere, pts, times)
    bounded = fit_c1(sphere, pts, times, handle_bound=kappa)
    segs_p, segs_b = plain.segments, bounded.segments
    shrunk = 0
    for k, (seg_p, seg_b) in enumerate(zip(segs_p, segs_b)):
        d = float(sphere.dist(seg_b[0], seg_b[-1]))
        for end, ctrl, open_end in ((seg_b[0], seg_b[1], k == 0), (seg_b[-1], seg_b[-2], k == len(segs_b) - 1)):
            handle = float(sphere.dist(end, ctrl))
            if not open_end:
                assert handle <= kappa * d * (1 + 1e-9) + 1e-12
        shrunk += int(not np.allclose(seg_p, seg_b))
    assert shrunk > 0  # the bound did bite on this data
    for t in bounded.times[1:-1]:  # C1: the direction is kept, only the length changes
        before, after = _one_sided_velocities(bounded, t)
        np.testing.assert_allclose(before, after, atol=1e-3)


def test_a_loose_bound_is_the_plain_fit():
    pts = np.array([[0.0, 0.0], [1.0, 0.3], [2.0, -0.2], [3.0, 0.5]])
    np.testing.assert_array_equal(
        np.concatenate(fit_c1(Euclidean(2), pts, handle_bound=100.0).segments),
        np.concatenate(fit_c1(Euclidean(2), pts).segments),
    )


PTS = np.array([[0.0, 0.0], [1.0, 1.0], [2.5, 0.5], [3.0, 2.0], [4.0, 2.5]])


def test_zero_tcb_is_the_plain_fit_and_tension_scales_the_velocity():
    plain = fit_c1(Euclidean(2), PTS)
    zero = fit_c1(Euclidean(2), PTS, tcb=np.zeros((5, 3)))
    np.testing.assert_array_equal(np.concatenate(zero.segments), np.concatenate(plain.segments))
    tcb = np.zeros((5, 3))
    tcb[1, 0], tcb[2, 0], tcb[3, 0] = 1.0, 0.5, -1.0
    tense = fit_c1(Euclidean(2), PTS, tcb=tcb)
    np.testing.assert_allclose(tense.knot_velocities[0], 0.0, atol=1e-15)  # tension 1: it stops there
    np.testing.assert_allclose(tense.knot_velocities[1], 0.5 * plain.knot_velocities[1])
    np.testing.assert_allclose(tense.knot_velocities[2], 2.0 * plain.knot_velocities[2])


@pytest.mark.parametrize("cont, bias", [(-1.0, 0.0), (0.5, 0.5), (-0.3, -0.8)])
def test_continuity_breaks_c1_by_the_kochanek_bartels_jump(cont, bias):
    """The velocity jump at a knot is KB's out - in tangent difference, c [(1 + b) A - (1 - b) B] with the
    chord velocities A and B, whatever the fit's own velocity."""
    tcb = np.zeros((5, 3))
    tcb[2] = (0.0, cont, bias)
    curve = fit_c1(Euclidean(2), PTS, tcb=tcb)
    t = curve.times[2]
    before, after = _one_sided_velocities(curve, t)
    a = (PTS[2] - PTS[1]) / (curve.times[2] - curve.times[1])
    b = (PTS[3] - PTS[2]) / (curve.times[3] - curve.times[2])
    expected = cont * ((1 + bias) * a - (1 - bias) * b)
    np.testing.assert_allclose(after - before, expected, atol=1e-4)
    np.testing.assert_allclose(curve.evaluate(curve.times), PTS, atol=1e-12)


def test_bias_leans_on_the_incoming_chord():
    tcb = np.zeros((5, 3))
    tcb[2, 2] = 1.0
    curve = fit_c1(Euclidean(2), PTS, tcb=tcb)
    plain = fit_c1(Euclidean(2), PTS)
    a = (PTS[2] - PTS[1]) / (curve.times[2] - curve.times[1])
    b = (PTS[3] - PTS[2]) / (curve.times[3] - curve.times[2])
    # bias 1: the velocity moves by (A - B) / 2 (in units of 3u: the derivative) from the fit's own
    np.testing.assert_allclose(curve.knot_velocities[1] - plain.knot_velocities[1], (a - b) / 2, atol=1e-12)


@pytest.mark.parametrize("bad", [np.zeros((4, 3)), np.full((5, 3), 1.5), np.full((5, 3), np.nan)])
def test_bad_tcb_is_refused(bad):
    with pytest.raises(InvalidInputError, match="tcb"):
        fit_c1(Euclidean(2), PTS, tcb=bad)


def test_pull_weight_vanishes_with_its_slope_at_both_ends_and_is_full_in_the_middle():
    s = np.linspace(0, 1, 1001)
    w = pull_weight(s, 0.2)
    assert w[0] == 0 and w[-1] == 0
    np.testing.assert_allclose(w[(s >= 0.2) & (s <= 0.8)], 1.0)
    h = 1e-6
    assert abs(pull_weight(h, 0.2) / h) < 1e-3 and abs(pull_weight(1 - h, 0.2) / h) < 1e-3


def test_a_zero_extremum_share_is_fritsch_carlson_s_rest_for_that_coordinate_only():
    data = np.array([[0.0, 0.0], [1.0, 2.0], [2.0, 1.0], [3.0, 3.0]])  # y turns back at knots 1 and 2
    curve = fit_c1(Euclidean(2), data, monotone=[0.5, 0.0])
    np.testing.assert_allclose(curve.knot_velocities[:, 1], 0.0, atol=1e-15)  # y rests at its extrema
    assert np.all(curve.knot_velocities[:, 0] > 0)  # x (monotone data) keeps moving
    _, xy = _dense(curve)
    assert xy[:, 1].max() <= 3.0 + 1e-12 and xy[(xy[:, 0] <= 1.0), 1].max() <= 2.0 + 1e-9  # no overshoot in y
    with pytest.raises(InvalidInputError, match="shares"):
        fit_c1(Euclidean(2), data, monotone=[0.5, 1.5])
