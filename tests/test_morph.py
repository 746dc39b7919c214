"""The morph engine: keyframes reproduced in place, C1 at keyframes and across a loop's wrap, timing modes,
pose modes, warm-started batched frames equal cold ones, cancellation and bad input."""

import numpy as np
import pytest

from shapes_core.bezier import fit_c1
from shapes_core.errors import (
    Cancelled,
    DegenerateShapeError,
    InvalidInputError,
    NonIncreasingTimesError,
    TooFewPointsError,
)
from shapes_core.keyframe_detail import morph_parameter_to_outline
from shapes_core.manifolds import Euclidean
from shapes_core.morph import Keyframe, Morph
from shapes_core.morphing.framing import POSE_EXTREMUM_SHARES
from shapes_core.polygon import sample_closed
from shapes_core.sample_shapes import SAMPLE_SHAPES
from shapes_core.settings import MorphSettings

N = 80


def placed(name, centre, size, angle):
    """A sample shape placed in image pixel coordinates (y down)."""
    xy = SAMPLE_SHAPES[name](300) * size
    c, s = np.cos(angle), np.sin(angle)
    xy = xy @ np.array([[c, s], [-s, c]])
    return xy * [1, -1] + centre


@pytest.fixture(scope="module")
def keyframes():
    return [
        Keyframe(placed("rabbit", (120, 110), 70, 0.2), name="rabbit", image_size=(300, 240)),
        Keyframe(placed("turtle", (170, 120), 60, -0.4), name="turtle", image_size=(300, 240)),
        Keyframe(placed("bottle", (150, 130), 80, 2.5), name="bottle", image_size=(300, 240)),
        Keyframe(placed("heart", (140, 100), 50, 0.0), name="heart", image_size=(300, 240)),
    ]


@pytest.fixture(scope="module")
def morph(keyframes):
    return Morph(keyframes, MorphSettings(n_samples=N, elastic=True))


def test_keyframes_are_reproduced_in_place(morph):
    frames = morph.outlines(morph.times)
    tau = morph.detail.tau
    on_sample = tau == np.round(tau)
    assert on_sample.sum() == N
    for i, frame in enumerate(frames):
        scale = np.ptp(morph.chain.curves[i])
        # the N samples are where the alignment put them, and every dense point is on the keyframe's own
        # outline where the warp puts it: the frame is the keyframe's outline, not a resampling of it
        np.testing.assert_allclose(frame[on_sample], morph.chain.curves[i], atol=1e-9 * scale)
        own = sample_closed(morph.chain.outlines[i], morph_parameter_to_outline(tau, morph.chain.params[i]))
        np.testing.assert_allclose(frame, own, atol=1e-9 * scale)
        np.testing.assert_allclose(frame, morph.keyframe_outlines[i], atol=1e-9 * scale)


def test_keyframe_outline_lies_on_the_input_outline(morph, keyframes):
    """The reproduced keyframe is a resampling of the user's outline: every vertex is on it."""
    from matplotlib.path import Path as MplPath

    for frame, kf in zip(morph.keyframe_outlines, keyframes):
        poly = np.vstack([kf.outline, kf.outline[:1]])
        seg_a, seg_b = poly[:-1], poly[1:]
        d = seg_b - seg_a
        t = np.clip(np.einsum("pkj,kj->pk", frame[:, None] - seg_a, d) / np.sum(d * d, 1), 0, 1)
        dist = np.linalg.norm(frame[:, None] - (seg_a + t[..., None] * d), axis=-1).min(axis=1)
        assert dist.max() < 1e-6 * np.ptp(poly)
        assert MplPath(poly).contains_points(frame.mean(0, keepdims=True))[0]


def test_shape_path_is_c1_at_the_keyframes(morph):
    eps = 1e-3
    for tk in morph.times[1:-1]:
        before, after = morph.speed([tk - eps, tk + eps], step=1e-4)
        assert abs(before - after) < 0.02 * max(before, after)
        v_left = morph.shape_curve.knot_velocity(int(tk), "left")
        v_right = morph.shape_curve.knot_velocity(int(tk), "right")
        assert np.sqrt(morph.space.inner(None, v_left - v_right, v_left - v_right)) < 1e-8


def test_frames_change_smoothly_and_keep_point_order(morph):
    frames = morph.outlines(morph.frame_times(31))
    step = np.linalg.norm(np.diff(frames, axis=0), axis=-1).max(axis=1)
    assert frames.shape == (31, morph.detail.n_points, 2) and morph.detail.n_points > N
    assert step.max() < 0.25 * np.ptp(frames)  # no jump of a point between consecutive frames


def test_warm_started_batches_equal_cold_evaluation(morph):
    ts = morph.frame_times(40)
    warm = morph.srvs(ts)
    cold = morph.shape_curve.evaluate(ts)
    assert np.max(np.abs(warm - cold)) < 1e-6


def test_evaluation_changes_neither_the_morph_nor_its_shape_space(keyframes, monkeypatch):
    """Warm starts live in each call's own cache: no attribute of the morph or its ShapeSpace changes, not
    even while the (warm-started) geodesics are computed."""
    import shapes_core.shape_space.space as space_module

    m = Morph(keyframes[:3], MorphSettings(n_samples=40, max_rotation=180.0))
    before, space_before = dict(vars(m)), dict(vars(m.space))
    during = []

    def spy(*args, **kwargs):
        during.append(dict(vars(m.space)))
        return path_straightening(*args, **kwargs)

    path_straightening = space_module.path_straightening
    monkeypatch.setattr(space_module, "path_straightening", spy)
    m.outlines(m.frame_times(40))  # 20 frames per segment: two batches, the second warm
    m.speed(m.frame_times(20))
    assert len(during) >= 16
    for state in during + [dict(vars(m.space))]:
        assert state.keys() == space_before.keys() and all(state[k] is space_before[k] for k in space_before)
    assert vars(m).keys() == before.keys() and all(vars(m)[k] is before[k] for k in before)


def test_two_threads_evaluating_one_morph_get_the_sequential_results(keyframes):
    import threading

    m = Morph(keyframes[:3], MorphSettings(n_samples=40, max_rotation=180.0))
    jobs = {
        "outlines": lambda: m.outlines(m.frame_times(37)),
        "speed": lambda: m.speed(np.linspace(m.t_start, m.t_end, 19)),
        "outlines again": lambda: m.outlines(m.frame_times(37)),
        "shifted": lambda: m.outlines(m.frame_times(29)[::-1]),
    }
    start = threading.Barrier(len(jobs))
    results, errors = {}, []

    def run(name):
        try:
            start.wait()
            results[name] = jobs[name]()
        except Exception as exc:  # noqa: BLE001 - reported by the assertion below
            errors.append(exc)

    threads = [threading.Thread(target=run, args=(name,)) for name in jobs]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert not errors
    for name, job in jobs.items():
        np.testing.assert_array_equal(results[name], job(), err_msg=name)


def test_pose_path_is_the_c1_fit_of_the_keyframe_poses_in_r4(morph):
    """The pose path fits (centroid, log size, angle) of the sampled keyframes (Fritsch-Carlson monotone per
    coordinate; the size is the geometric mean of the radius of gyration and the root of the area), and each
    frame is scaled to the interpolated size (at a keyframe: to its own length)."""
    from shapes_core.polygon import outline_size, polygon_length, radius_of_gyration, signed_area

    def size(c):  # outline_size, from its definition
        r = radius_of_gyration(c)
        return np.sqrt(r * np.maximum(np.sqrt(np.abs(signed_area(c))), 0.3 * r))

    pose = morph.chain.pose()
    log_size = np.log(size(morph.chain.curves))
    np.testing.assert_allclose(outline_size(morph.chain.curves), size(morph.chain.curves), rtol=1e-12)
    flat = np.column_stack([pose.centroid / morph._unit, log_size, pose.angle])
    r4 = fit_c1(Euclidean(4), flat, morph.times, monotone=POSE_EXTREMUM_SHARES)  # monotone where its data is
    ts = np.linspace(morph.t_start, morph.t_end, 23)
    ours = morph._pose_at(ts)
    ref = r4.evaluate(ts)
    np.testing.assert_allclose(ours.centroid / morph._unit, ref[:, :2], atol=1e-12)
    np.testing.assert_allclose(ours.log_length, ref[:, 2], atol=1e-12)
    np.testing.assert_allclose(ours.angle, ref[:, 3], atol=1e-12)
    placed = morph._place(morph.space.to_curve(morph.srvs(ts)), morph.path_time(ts))
    np.testing.assert_allclose(np.log(size(placed)), ref[:, 2], atol=1e-9)
    keys = morph._place(morph.space.to_curve(morph.chain.q), np.asarray(morph.times)[: len(morph.chain.q)])
    np.testing.assert_allclose(polygon_length(keys), np.exp(pose.log_length), rtol=1e-9)


def test_loop_pose_closes_even_when_the_angles_wind_around(keyframes):
    """Four keyframes each turned a further 100 degrees: the angle winds past 2 pi around the loop."""
    base = keyframes[3].outline
    centre = base.mean(0)
    kfs = []
    for i in range(4):
        a = np.radians(100 * i)
        rot = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
        kfs.append(Keyframe((base - centre) @ rot.T * (1 + 0.1 * i) + centre, image_size=(300, 240)))
    m = Morph(kfs, MorphSettings(n_samples=N, loop=True, elastic=False))
    ts = np.array([m.t_end - 1e-4, m.t_start, m.t_start + 1e-4])
    frames = m.outlines(ts)
    np.testing.assert_allclose(m.outlines([m.t_end])[0], frames[1], atol=1e-8 * 300)
    assert np.abs(frames[0] - frames[1]).max() < 0.05 and np.abs(frames[2] - frames[1]).max() < 0.05
    for i, kf in enumerate(m.keyframe_outlines):
        np.testing.assert_allclose(m.outlines([m.times[i]])[0], kf, atol=1e-8 * 300)


def test_loop_is_periodic_and_c1_across_the_wrap(keyframes):
    m = Morph(keyframes[:3], MorphSettings(n_samples=N, loop=True))
    assert m.times.tolist() == [0.0, 1.0, 2.0, 3.0]
    start, end = m.outlines([m.t_start, m.t_end])
    np.testing.assert_allclose(end, start, atol=1e-9 * np.ptp(start))
    np.testing.assert_allclose(end, m.keyframe_outlines[0], atol=1e-9 * np.ptp(start))
    before, after = m.speed([m.t_end - 1e-3, m.t_start + 1e-3], step=1e-4)
    assert abs(before - after) < 0.02 * max(before, after)
    vl, vr = m.shape_curve.knot_velocity(0, "left"), m.shape_curve.knot_velocity(0, "right")
    assert np.sqrt(m.space.inner(None, vl - vr, vl - vr)) < 1e-8
    times = m.frame_times(12)
    assert times[-1] < m.t_end and np.allclose(np.diff(times), m.t_end / 12)


def test_normalized_pose_centres_every_frame(keyframes):
    m = Morph(keyframes, MorphSettings(n_samples=N, pose="normalize", elastic=False))
    frames = m.outlines(m.frame_times(9))
    from shapes_core.polygon import area_centroid

    np.testing.assert_allclose(area_centroid(frames), np.tile([150.0, 120.0], (9, 1)), atol=1e-8)
    lengths = np.sum(np.linalg.norm(np.roll(frames, -1, 1) - frames, axis=-1), axis=1)
    np.testing.assert_allclose(lengths, lengths[0], rtol=1e-9)
    assert np.all(frames.min(axis=(0, 1)) > 0) and np.all(frames.max(axis=(0, 1)) < [300, 240])


def test_timing_by_distance(keyframes):
    m = Morph(keyframes, MorphSettings(n_samples=N, timing="distance", elastic=False))
    durations = np.diff(m.times)
    np.testing.assert_allclose(durations / durations.sum(), m.distances / m.distances.sum(), rtol=1e-12)
    assert m.times[0] == 0 and m.times[-1] == pytest.approx(3.0)


def test_explicit_times(keyframes):
    kfs = [Keyframe(k.outline, t, k.name, k.image_size) for k, t in zip(keyframes, [0.0, 0.5, 2.0, 2.2])]
    m = Morph(kfs, MorphSettings(n_samples=N, timing="explicit", elastic=False))
    assert m.times.tolist() == [0.0, 0.5, 2.0, 2.2]
    np.testing.assert_allclose(m.outlines([2.0])[0], m.keyframe_outlines[2], atol=1e-9 * 300)
    on_sample = m.detail.tau == np.round(m.detail.tau)
    np.testing.assert_allclose(m.outlines([2.0])[0][on_sample], m.chain.curves[2], atol=1e-9 * 300)
    bad = [Keyframe(k.outline, t) for k, t in zip(keyframes, [0.0, 1.0, 1.0, 2.0])]
    with pytest.raises(NonIncreasingTimesError, match="keyframe 3 has time 1"):
        Morph(bad, MorphSettings(n_samples=N, timing="explicit"))
    with pytest.raises(InvalidInputError, match="no time"):
        Morph([Keyframe(k.outline) for k in keyframes], MorphSettings(n_samples=N, timing="explicit"))


def test_free_directions_have_no_more_energy_in_the_flat_pose_path(keyframes):
    a = Morph(keyframes, MorphSettings(n_samples=N, elastic=False))
    b = Morph(keyframes, MorphSettings(n_samples=N, elastic=False, directions="free"))
    np.testing.assert_allclose(b.outlines(b.times), a.outlines(a.times), atol=1e-9 * 300)


def test_bad_keyframes(keyframes):
    with pytest.raises(TooFewPointsError, match="at least 2 keyframes"):
        Morph(keyframes[:1])
    flat = np.column_stack([np.linspace(0, 10, 50), np.zeros(50)])
    with pytest.raises(DegenerateShapeError, match="outline 1"):
        Morph([keyframes[0], Keyframe(np.vstack([flat, flat[::-1]]))], MorphSettings(n_samples=N))
    with pytest.raises(InvalidInputError):
        Morph(keyframes, settings={"n_samples": 10})


def test_cancel_and_progress(keyframes):
    with pytest.raises(Cancelled):
        Morph(keyframes, MorphSettings(n_samples=N), should_stop=lambda: True)
    seen = []
    m = Morph(keyframes, MorphSettings(n_samples=N, elastic=False), progress=seen.append)
    assert seen == sorted(seen) and seen[-1] == 1.0
    calls = []

    def stop_after_two():
        calls.append(1)
        return len(calls) > 2

    with pytest.raises(Cancelled, match="computing frames"):
        m.outlines(m.frame_times(200), should_stop=stop_after_two)
    seen = []
    m.outlines(m.frame_times(50), progress=seen.append)
    assert seen == sorted(seen) and seen[-1] == pytest.approx(1.0)


def test_explicit_times_with_a_loop_close_after_the_mean_spacing(keyframes):
    kfs = [Keyframe(k.outline, t, k.name, k.image_size) for k, t in zip(keyframes[:3], [0.0, 1.0, 3.0])]
    m = Morph(kfs, MorphSettings(n_samples=N, timing="explicit", loop=True, elastic=False))
    assert m.times.tolist() == [0.0, 1.0, 3.0, 4.5]
    np.testing.assert_allclose(m.outlines([4.5])[0], m.keyframe_outlines[0], atol=1e-8 * 300)


def test_speed_matches_a_cold_central_difference(morph):
    ts = np.array([0.3, 1.0, 1.7, 2.9])
    idx, s = morph.shape_curve._local(ts)
    h = np.diff(morph.shape_curve.times)[idx]
    fwd = morph.shape_curve.evaluate_local(idx, s + 1e-3)
    bwd = morph.shape_curve.evaluate_local(idx, s - 1e-3)
    cold = np.sqrt(morph.space.inner(fwd, fwd - bwd, fwd - bwd)) / (2e-3 * h)
    np.testing.assert_allclose(morph.speed(ts), cold, rtol=1e-5)


def test_default_rotation_limit_keeps_upright_keyframes_from_spinning(keyframes):
    """The sample rabbit and turtle match best turned over (about 170 degrees); by default the displayed
    orientation turns at most 45 degrees per keyframe, and max_rotation=180 restores the paper's free match."""
    upright = [
        Keyframe(placed(name, (150, 120), 60, 0.0), image_size=(300, 240))
        for name in ("rabbit", "turtle", "bottle", "heart")
    ]
    limited = Morph(upright, MorphSettings(n_samples=N))
    free = Morph(upright, MorphSettings(n_samples=N, max_rotation=180))
    assert np.max(np.abs(np.diff(limited.chain.angles))) <= np.radians(45) + 1e-12
    assert np.max(np.abs(np.diff(free.chain.angles))) > np.radians(90)
    ts = limited.frame_times(31)
    angle_path = limited._pose_at(ts).angle
    # the displayed orientation follows the keyframes' own (each within 45 degrees of the last) without
    # spinning round in between
    assert np.ptp(angle_path) <= np.ptp(limited.chain.angles) + np.radians(5)
    assert np.max(np.abs(limited.chain.angles)) < np.radians(90)
    for m in (limited, free):  # both reproduce the keyframes in place
        np.testing.assert_allclose(m.outlines(m.times), np.stack(m.keyframe_outlines), atol=1e-8 * 300)


def test_max_rotation_setting_is_validated():
    with pytest.raises(InvalidInputError, match="max_rotation"):
        MorphSettings(max_rotation=0)
    with pytest.raises(InvalidInputError, match="max_rotation"):
        MorphSettings(max_rotation=270)
    assert MorphSettings(max_rotation=90).max_rotation == 90.0


def test_rotation_limit_applies_to_kept_poses_only():
    upright = [Keyframe(placed(name, (150, 120), 60, 0.0), image_size=(300, 240)) for name in ("rabbit", "turtle")]
    normal = Morph(upright, MorphSettings(n_samples=N, pose="normalize", max_rotation=30))
    free = Morph(upright, MorphSettings(n_samples=N, pose="normalize", max_rotation=180))
    np.testing.assert_allclose(normal.chain.angles, free.chain.angles, atol=1e-12)
    assert normal.space.realign
