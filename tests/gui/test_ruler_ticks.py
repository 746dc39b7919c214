"""Issue 22, defect 1: keyframe ticks on the ruler are held between their neighbours and snap to frames; the
playhead wins where both are under the press."""

from __future__ import annotations

import pytest

pytest.importorskip("PySide6")

from PySide6.QtCore import QPoint, Qt  # noqa: E402
from PySide6.QtTest import QTest  # noqa: E402

from app.gui.timeline import TimelineRuler  # noqa: E402


@pytest.fixture
def ruler(qtbot):
    r = TimelineRuler()
    qtbot.addWidget(r)
    r.resize(452, 60)  # 400 px for 40 frame steps: 10 px a frame
    r.set_frames(41)
    r.set_keyframes([0.0, 20.0, 40.0], ["a", "b", "c"])
    r.set_current(30)
    return r


def _drag(ruler, frame_from: float, frame_to: float):
    moved, scrubbed = [], []
    ruler.keyframeMoved.connect(lambda k, pos: moved.append((k, pos)))
    ruler.frameRequested.connect(scrubbed.append)
    y = 30
    QTest.mousePress(
        ruler, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, QPoint(round(ruler._x(frame_from)), y)
    )
    QTest.mouseMove(ruler, QPoint(round(ruler._x(frame_to)), y))
    QTest.mouseRelease(
        ruler, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, QPoint(round(ruler._x(frame_to)), y)
    )
    return moved, scrubbed


def test_a_tick_dragged_past_its_neighbour_stops_a_frame_before_it(ruler):
    moved, _ = _drag(ruler, 20, 46)
    assert moved == [(1, 39.0)]
    ruler.set_keyframes([0.0, 20.0, 40.0], ["a", "b", "c"])
    moved, _ = _drag(ruler, 20, -5)
    assert moved == [(1, 1.0)]


def test_a_dragged_tick_snaps_to_a_frame(ruler):
    moved, _ = _drag(ruler, 20, 26.4)
    assert moved == [(1, 26.0)]


def test_the_playhead_wins_over_a_tick_under_it(ruler):
    ruler.set_current(20)
    moved, scrubbed = _drag(ruler, 20, 25)
    assert moved == [] and scrubbed[-1] == 25  # a scrub, the keyframe stays
    assert ruler.key_frames == [0.0, 20.0, 40.0]


def test_the_shortcut_list_names_every_key(make_window, dialogs):
    w = make_window()
    w.actions_by_key["shortcuts"].trigger()
    title, text = dialogs.texts[-1]
    keys = {line.split()[0] for line in text.splitlines()}
    assert {"P", "O", "K", "B", "C", "Escape", "Space", "F1", "Ctrl+Z"} <= keys
    if w.picture_action.shortcut().toString():
        assert w.picture_action.shortcut().toString() in keys  # the picture fill's key (I)


def test_the_pin_editor_s_hint_follows_the_keyframes_and_undo(qtbot, make_window, wait_for_frames):
    from app.cli import sample_keyframe_paths
    from app.gui.pin_editor import NEED_TWO, START_HINT

    w = make_window()
    w.resize(1400, 900)
    w.pins_action.trigger()  # opened before any keyframe is there
    assert NEED_TWO in w.pin_editor.hint.text()
    w.files.add_images(sample_keyframe_paths()[:2])
    wait_for_frames(w)
    assert START_HINT in w.pin_editor.hint.text()  # not "Pins need two keyframes" with two loaded
    a = w.doc.keyframes[0]
    w.doc.set_pins(a.uid, [((100.0, 100.0), (120.0, 110.0))], "Add pin 1")
    w.pin_editor.say("Pin 1 moved")
    w.actions_by_key["undo"].trigger()
    assert "moved" not in w.pin_editor.hint.text() and START_HINT in w.pin_editor.hint.text()
