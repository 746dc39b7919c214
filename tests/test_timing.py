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
