"""Issue 22: a keyframe from the playhead: the in-between frame becomes a keyframe at its time, one undo step."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("PySide6")

from app.gui.playhead_keyframe import keyframe_folder  # noqa: E402
from shapes_core.render.raster import coverage  # noqa: E402


def test_the_playhead_s_frame_becomes_a_keyframe_at_its_time(qtbot, make_window, wait_for_frames, tmp_path):
    w = make_window(samples=True, frames=13)
    wait_for_frames(w)
    assert w.files.save_to(tmp_path / "p.smproj")
    frame = 2  # between rabbit (frame 0) and turtle (frame 4)
    w.seek(frame)
    t = w.session.frame_time(frame)
    old = np.array(w.session.cache.get(frame))
    size = w.session.morph.frame_size
    w.actions_by_key["keyframe_here"].trigger()
    names = [k.name for k in w.doc.keyframes]
    assert names == ["rabbit", "frame-0003", "turtle", "bottle", "heart"]
    new = w.doc.keyframes[1]
    assert new.entry.image.parent == keyframe_folder(w.doc, tmp_path) == tmp_path / "p-keyframes"
    assert w.doc.settings.timing == "explicit" and new.entry.time == pytest.approx(t, abs=1e-6)
    fit = w.session.fit
    qtbot.waitUntil(lambda: w.session.fit is not fit and w.session.frames_complete, timeout=60000)
    assert np.asarray(w.session.morph.times)[1] == pytest.approx(t, abs=1e-6)
    # the new keyframe is the frame that was shown: its outline fills what the old frame filled
    a, b = coverage(old, size) > 127, coverage(new.outline, size) > 127
    assert (a & b).sum() / (a | b).sum() > 0.97
    w.actions_by_key["undo"].trigger()  # one step
    assert [k.name for k in w.doc.keyframes] == ["rabbit", "turtle", "bottle", "heart"]


def test_on_a_keyframe_nothing_is_added(qtbot, make_window, wait_for_frames, tmp_path):
    w = make_window(samples=True, frames=13)
    wait_for_frames(w)
    w.seek(4)  # turtle's frame
    w.actions_by_key["keyframe_here"].trigger()
    assert len(w.doc.keyframes) == 4 and "keyframe" in w.statusBar().currentMessage()
