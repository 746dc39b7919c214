"""The default frames: a frame exactly on every keyframe (and hold end), the same count for equal segments,
whatever the timing; an explicit count stays evenly spaced."""

import numpy as np
import pytest

from app.cli import main, sample_keyframe_paths
from shapes_core.export import load_outlines
from shapes_core.frame_placement import frames_on_knots, knots
from shapes_core.morph import Keyframe, Morph
from shapes_core.project import KeyframeEntry, OutputOptions, Project, load_project, save_project
from shapes_core.sample_shapes import fish, heart, rabbit, star
from shapes_core.settings import MorphSettings


def morph(hold=0.0, **settings):
    kfs = [Keyframe(o) for o in (rabbit(), fish(), star(), heart())]
    kfs[1].hold = hold
    return Morph(kfs, MorphSettings(n_samples=48, detail=False, **settings))


def on_frames(times, key_times):
    return max(float(np.min(np.abs(times - t))) for t in key_times)


def test_uniform_timing_gets_40_frames_per_segment_evenly_spaced():
    m = morph()
    assert m.default_frame_count() == 121
    ts = m.default_frame_times()
    np.testing.assert_allclose(ts, m.frame_times(121), atol=1e-12)
    assert on_frames(ts, m.times) < 1e-12
    assert on_frames(m.frame_times(120), m.times) > 0.005  # what 120 evenly spaced frames did: t=1 at frame 39.67


def test_distance_timing_puts_every_keyframe_on_a_frame_with_nearly_even_steps():
    m = morph(timing="distance")
    ts = m.default_frame_times()
    assert len(ts) == m.default_frame_count() == 121
    assert on_frames(ts, m.times) < 1e-12
    assert not np.allclose(np.diff(m.times), 1.0)  # the segments do differ
    steps = np.diff(ts)
    assert steps.min() > 0 and steps.max() / steps.min() < 1 + 2.0 / 30  # at most about a frame per segment


def test_a_loop_has_40_frames_per_segment_without_the_wrap():
    m = morph(loop=True)
    ts = m.default_frame_times()
    assert len(ts) == 160 and ts[-1] < m.t_end
    assert on_frames(ts, m.times[:-1]) < 1e-12


def test_a_hold_gets_frames_in_proportion_and_one_at_its_end():
    m = morph(hold=0.5)
    ts = m.default_frame_times()
    assert len(ts) == 141  # 3 segments of 40 steps and half a segment of hold: 140 steps
    assert on_frames(ts, m.times) < 1e-12 and on_frames(ts, [m.times[1] + 0.5]) < 1e-12
    held = m.outlines(ts[(ts >= m.times[1]) & (ts <= m.times[1] + 0.5)])
    assert np.abs(held - held[0]).max() < 1e-9


def test_frames_on_knots_shares_steps_by_duration():
    ts = frames_on_knots(np.array([0.0, 1.0, 3.0]), 7, loop=False)  # 6 steps: 2 and 4
    np.testing.assert_allclose(ts, [0, 0.5, 1, 1.5, 2, 2.5, 3])
    assert knots(np.array([0.0, 1.0, 2.0]), np.array([0.0, 0.25, 0.0]), 0.0, 2.0).tolist() == [0, 1, 1.25, 2]


def test_the_project_default_is_auto_and_batch_renders_keyframes_on_frames(tmp_path, capsys):
    assert OutputOptions().frames is None
    project = Project([KeyframeEntry(p) for p in sample_keyframe_paths()], MorphSettings(n_samples=48))
    save_project(project, tmp_path / "p.json")
    assert load_project(tmp_path / "p.json").output.frames is None
    out = tmp_path / "f.npz"
    assert main(["batch", "--project", str(tmp_path / "p.json"), "-o", str(out)]) == 0
    assert "(121 frames)" in capsys.readouterr().err
    got = load_outlines(out)
    assert len(got["times"]) == 121 and on_frames(got["times"], [0, 1, 2, 3]) < 1e-9
    assert main(["batch", "--project", str(tmp_path / "p.json"), "-o", str(out), "--frames", "7", "--quiet"]) == 0
    np.testing.assert_allclose(load_outlines(out)["times"], np.linspace(0, 3, 7))


@pytest.mark.parametrize("timing", ["uniform", "distance"])
def test_the_timeline_shows_keyframes_on_whole_frames_by_default(qtbot, timing):
    from app.gui.jobs import SyncRunner
    from app.gui.session import Session

    runner = SyncRunner()
    session = Session(runner)
    session.add_keyframes(sample_keyframe_paths())
    session.set_settings(timing=timing, n_samples=48)
    runner.run_until_idle()
    assert session.n_frames == 121
    positions = session.key_frame_positions()
    np.testing.assert_allclose(positions, np.round(positions), atol=1e-9)
    assert session.cache is not None and len(session.cache) == 121
