"""Keyframe timing: a hold keeps the shape still for a while (and the path C1 across it), ease scales the
velocity at a keyframe down to rest."""

from __future__ import annotations

import numpy as np
import pytest

from shapes_core.errors import InvalidInputError
from shapes_core.morph import Keyframe, Morph
from shapes_core.sample_shapes import SAMPLE_SHAPES
from shapes_core.settings import MorphSettings

SETTINGS = MorphSettings(n_samples=64)


def keyframes(timing=None):
    """Three keyframes; ``timing`` maps a keyframe index to its hold/ease."""
    shapes = [SAMPLE_SHAPES[n]() * 100 + 200 for n in ("rabbit", "turtle", "heart")]
    return [Keyframe(xy, name=str(i), **(timing or {}).get(i, {})) for i, xy in enumerate(shapes)]


def test_a_hold_keeps_the_shape_still_and_shifts_the_later_keyframes():
    m = Morph(keyframes({1: {"hold": 0.5}}), SETTINGS)
    np.testing.assert_allclose(m.times, [0.0, 1.0, 2.5])
    held = m.outlines([1.0, 1.1, 1.25, 1.49, 1.5])
    for frame in held[1:]:
        np.testing.assert_array_equal(frame, held[0])  # exactly still
    np.testing.assert_allclose(held[0], m.keyframe_outlines[1], atol=1e-9)  # and it is the keyframe
    np.testing.assert_allclose(m.outlines([2.5])[0], m.keyframe_outlines[2], atol=1e-9)
    plain = Morph(keyframes(), SETTINGS.with_())
    # after the hold the path is the same path, later by the hold
    np.testing.assert_allclose(m.path_time(np.array([0.5, 1.0, 1.75, 2.5])), [0.5, 1.0, 1.25, 2.0])
    assert plain.t_end == 2.0 and m.t_end == 2.5


def test_the_path_is_c1_across_a_hold_it_arrives_and_leaves_at_rest():
    m = Morph(keyframes({1: {"hold": 0.5}}), SETTINGS)
    eps = 1e-3
    v = m.speed(np.array([1.0 - eps, 1.2, 1.5 + eps, 0.5, 2.0]))
    assert v[0] < 0.02 * v[3] and v[2] < 0.02 * v[4]  # slows to rest at both ends of the hold
    assert v[1] == 0.0  # still during it
    a, b = m.outlines([1.5 - eps, 1.5 + eps])
    assert np.abs(a - b).max() < 0.05  # no jump where the hold ends (pixels)


def test_ease_scales_the_velocity_at_a_keyframe_down_to_rest():
    ts = np.array([0.98, 1.02])
    free = Morph(keyframes(), SETTINGS).speed(ts)
    half = Morph(keyframes({1: {"ease": 0.5}}), SETTINGS).speed(ts)
    rest = Morph(keyframes({1: {"ease": 0.0}}), SETTINGS).speed(ts)
    assert np.all(rest < 0.15 * free) and np.all(half < free) and np.all(half > rest)


def test_holds_with_explicit_times_and_in_a_loop():
    kf = keyframes({0: {"hold": 0.3}})
    for k, t in zip(kf, (0.0, 1.0, 3.0)):
        k.time = t
    m = Morph(kf, SETTINGS.with_(timing="explicit"))
    np.testing.assert_allclose(m.times, [0.0, 1.0, 3.0])  # the given times are where the keyframes start
    np.testing.assert_array_equal(m.outlines([0.0])[0], m.outlines([0.29])[0])
    kf[0].hold = 1.5  # longer than the 1.0 until the next keyframe
    with pytest.raises(InvalidInputError, match="keyframe 1's hold of 1.5 does not end before the next"):
        Morph(kf, SETTINGS.with_(timing="explicit"))
    loop = Morph(keyframes({0: {"hold": 0.5}}), SETTINGS.with_(loop=True))
    assert loop.t_end - loop.t_start == pytest.approx(3.5)
    np.testing.assert_array_equal(loop.outlines([0.0])[0], loop.outlines([0.4])[0])
    np.testing.assert_allclose(loop.outlines([loop.t_end])[0], loop.outlines([loop.t_start])[0], atol=1e-6)


@pytest.mark.parametrize("bad", [{"hold": -1.0}, {"hold": float("nan")}, {"ease": 1.5}, {"ease": -0.1}])
def test_bad_timing_values_are_refused(bad):
    with pytest.raises(InvalidInputError, match="keyframe 2's"):
        Morph(keyframes({1: bad}), SETTINGS)


def test_timing_round_trips_through_a_project_file_and_batch_renders_it(tmp_path):
    import json

    from app.cli import SAMPLE_DIR, main
    from shapes_core.project import KeyframeEntry, Project, load_project, save_project

    images = [SAMPLE_DIR / f"{n}.png" for n in ("rabbit", "turtle", "heart")]
    project = Project(
        [KeyframeEntry(images[0]), KeyframeEntry(images[1], hold=0.5, ease=0.3), KeyframeEntry(images[2])]
    )
    path = tmp_path / "p.smproj"
    save_project(project, path)
    loaded = load_project(path)
    assert [(k.hold, k.ease) for k in loaded.keyframes] == [(0.0, 1.0), (0.5, 0.3), (0.0, 1.0)]
    out = tmp_path / "m.npz"
    assert main(["batch", "--project", str(path), "-o", str(out), "--frames", "11", "--quiet"]) == 0
    data = np.load(out)
    np.testing.assert_allclose(data["times"], np.linspace(0, 2.5, 11))
    frames = data["outlines"]
    assert np.array_equal(frames[4], frames[5]) and np.array_equal(frames[5], frames[6])  # t = 1, 1.25, 1.5
    bad = json.loads(path.read_text())
    bad["keyframes"][1]["ease"] = 2
    path.write_text(json.dumps(bad))
    with pytest.raises(Exception, match=r"keyframes\[1\].ease' must be a number in 0..1"):
        load_project(path)


def test_ease_in_and_ease_out_scale_the_two_sides_of_a_keyframe_separately():
    eps = 1e-4
    ts = np.array([1.0 - eps, 1.0 + eps])
    free = Morph(keyframes(), SETTINGS)
    out_slow = Morph(keyframes({1: {"ease": 1.0, "ease_out": 0.25}}), SETTINGS)
    in_slow = Morph(keyframes({1: {"ease": 0.25, "ease_out": 1.0}}), SETTINGS)
    v_free, v_out, v_in = free.speed(ts), out_slow.speed(ts), in_slow.speed(ts)
    # arriving as the free path does, leaving at a quarter of its speed (and the other way round)
    assert v_out[0] == pytest.approx(v_free[0], rel=1e-3) and v_out[1] == pytest.approx(0.25 * v_free[1], rel=1e-2)
    assert v_in[1] == pytest.approx(v_free[1], rel=1e-3) and v_in[0] == pytest.approx(0.25 * v_free[0], rel=1e-2)
    # the direction stays continuous: the shape path's velocities on the two sides are parallel
    curve = out_slow.path.shape_curve
    before = curve.evaluate(np.array([1.0 - eps])) - curve.evaluate(np.array([1.0 - 2 * eps]))
    after = curve.evaluate(np.array([1.0 + 2 * eps])) - curve.evaluate(np.array([1.0 + eps]))
    cosine = np.sum(before * after) / (np.linalg.norm(before) * np.linalg.norm(after))
    assert cosine > 0.999
    # an ease out equal to the ease is the fit of that ease alone, to the bit
    same = Morph(keyframes({1: {"ease": 0.5, "ease_out": 0.5}}), SETTINGS)
    alone = Morph(keyframes({1: {"ease": 0.5}}), SETTINGS)
    np.testing.assert_array_equal(same.outlines([0.5, 1.3]), alone.outlines([0.5, 1.3]))


def test_a_bad_ease_out_is_refused_and_it_round_trips_through_a_project(tmp_path):
    from app.cli import SAMPLE_DIR
    from shapes_core.project import KeyframeEntry, Project, load_project, save_project

    with pytest.raises(InvalidInputError, match="keyframe 2's ease_out"):
        Morph(keyframes({1: {"ease_out": 1.5}}), SETTINGS)
    images = [SAMPLE_DIR / f"{n}.png" for n in ("rabbit", "turtle")]
    path = tmp_path / "p.smproj"
    save_project(Project([KeyframeEntry(images[0], ease=0.6, ease_out=0.2), KeyframeEntry(images[1])]), path)
    loaded = load_project(path)
    assert [(k.ease, k.ease_out) for k in loaded.keyframes] == [(0.6, 0.2), (1.0, None)]
    import json

    saved = json.loads(path.read_text())["keyframes"]
    assert saved[0]["ease_out"] == 0.2 and "ease_out" not in saved[1]  # written only where it differs
    with pytest.raises(Exception, match="ease_out"):
        KeyframeEntry(images[0], ease_out=-1.0)


def test_fit_c1_takes_separate_incoming_and_outgoing_factors():
    from shapes_core.bezier import fit_c1
    from shapes_core.manifolds import Euclidean

    pts = np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 0.5], [3.0, 2.0]])
    plain = fit_c1(Euclidean(2), pts)
    sided = fit_c1(Euclidean(2), pts, velocity_scale=np.array([[1, 1], [0.5, 1.0], [1.0, 0.2], [1, 1]]))
    h = 1e-6

    def slopes(curve, t):
        left = (curve.evaluate(np.array([t]))[0] - curve.evaluate(np.array([t - h]))[0]) / h
        right = (curve.evaluate(np.array([t + h]))[0] - curve.evaluate(np.array([t]))[0]) / h
        return left, right

    (pl, pr), (l1, r1), (l2, r2) = slopes(plain, 1.0), slopes(sided, 1.0), slopes(sided, 2.0)
    np.testing.assert_allclose(l1, 0.5 * pl, rtol=1e-4)
    np.testing.assert_allclose(r1, pr, rtol=1e-4)
    pl2, pr2 = slopes(plain, 2.0)
    np.testing.assert_allclose(l2, pl2, rtol=1e-4)
    np.testing.assert_allclose(r2, 0.2 * pr2, rtol=1e-4)
    with pytest.raises(InvalidInputError, match="velocity_scale"):
        fit_c1(Euclidean(2), pts, velocity_scale=np.ones((4, 3)))
