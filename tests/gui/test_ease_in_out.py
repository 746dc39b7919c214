"""Issue 22: ease in and ease out per keyframe, separately, with a small curve view (keyframe panel)."""

from __future__ import annotations

import json

import numpy as np
import pytest

pytest.importorskip("PySide6")

from app.gui.ease_view import ease_curve  # noqa: E402


@pytest.mark.parametrize("ease_in, ease_out", [(1.0, 1.0), (0.0, 1.0), (0.4, 0.9), (1.0, 0.0)])
def test_the_drawn_curve_has_the_keyframes_slopes(ease_in, ease_out):
    t, y, speed = ease_curve(ease_in, ease_out, n=401)
    half = len(t) // 2
    assert (t[0], y[0], t[-1], y[-1]) == (-1.0, -1.0, 1.0, 1.0) and y[half - 1] == y[half] == 0.0
    # the slopes at the keyframe, from each side, are its factors; at the far ends the path's own (1)
    assert (y[half - 1] - y[half - 2]) / (t[half - 1] - t[half - 2]) == pytest.approx(ease_in, abs=0.01)
    assert (y[half + 1] - y[half]) / (t[half + 1] - t[half]) == pytest.approx(ease_out, abs=0.01)
    assert speed[half - 1] == pytest.approx(ease_in) and speed[half] == pytest.approx(ease_out)
    assert speed[0] == pytest.approx(1.0) and speed[-1] == pytest.approx(1.0)
    np.testing.assert_allclose(np.gradient(y[:half], t[:half]), speed[:half], atol=0.02)
    if ease_in == ease_out == 1.0:
        np.testing.assert_allclose(y, t, atol=1e-12)  # no ease: a straight line


def test_ease_in_and_out_are_set_separately_and_linked_again(qtbot, make_window, wait_for_frames, tmp_path):
    w = make_window(samples=True, frames=9)
    wait_for_frames(w)
    panel = w.keyframe_panel
    item = w.doc.keyframes[1]
    panel.select(item.uid)
    assert panel.ease_link.isChecked() and item.entry.ease_out is None
    panel.ease_out_spin.setValue(0.5)  # linked: both change
    assert (item.entry.ease, item.entry.ease_out) == (0.5, None)
    assert panel.ease_spin.value() == 0.5
    panel.ease_link.setChecked(False)
    panel.ease_out_spin.setValue(0.2)
    assert (item.entry.ease, item.entry.ease_out) == (0.5, 0.2)
    assert panel.ease_curve.eases == (0.5, 0.2)
    old = w.session.morph
    qtbot.waitUntil(lambda: w.session.morph is not old and w.session.frames_complete, timeout=20000)
    timing = w.session.morph.path.timing
    assert timing.ease[1] == 0.5 and timing.ease_out[1] == 0.2  # the morph eases in and out separately
    assert w.files.save_to(tmp_path / "eased.smproj")
    saved = json.loads((tmp_path / "eased.smproj").read_text())["keyframes"][1]
    assert (saved["ease"], saved["ease_out"]) == (0.5, 0.2)
    w.actions_by_key["undo"].trigger()
    assert item.entry.ease_out == 0.5  # the unlinking (ease out = ease) is the step before
    assert panel.ease_out_spin.value() == 0.5 and not panel.ease_link.isChecked()
    panel.ease_link.setChecked(True)
    assert item.entry.ease_out is None and panel.ease_curve.eases == (0.5, 0.5)
