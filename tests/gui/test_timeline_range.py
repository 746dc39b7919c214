"""The in/out play range: set at the playhead (Alt+I, Alt+O; buttons; the ruler's menu), cleared (Alt+X),
clamped to the frame count; playback stays inside it in every mode; Home/End go to its ends; the ruler shades
what is outside it. It is the window's, not the project's."""

from __future__ import annotations

import pytest

pytest.importorskip("PySide6")

from PySide6.QtCore import QPoint, Qt  # noqa: E402
from PySide6.QtGui import QColor  # noqa: E402

from app.gui.playback import (  # noqa: E402
    Player,
    clamp_range,
    jump_target,
    next_frame,
    range_with_in,
    range_with_out,
)
from app.gui.timeline import TimelinePanel, TimelineRuler  # noqa: E402

pytestmark = pytest.mark.gui


def played(player: Player, ticks: int) -> list[int]:
    """The frames shown by ``ticks`` timer ticks (driven directly: no waiting)."""
    shown = []
    player.frameChanged.connect(shown.append)
    for _ in range(ticks):
        if not player.playing:
            break
        player._tick()
    player.frameChanged.disconnect()
    return shown


@pytest.fixture
def player(qtbot):
    p = Player()
    p.set_frame_count(30)
    p.set_play_range((10, 14))
    yield p
    p.pause()


def test_loop_plays_only_the_range_and_comes_in_from_outside(player):
    player.seek(3)
    player.play()
    assert player.frame == 10  # started outside: from the In point
    assert played(player, 12) == [11, 12, 13, 14, 10, 11, 12, 13, 14, 10, 11, 12]
    player.pause()
    player.seek(25)  # moved out of it while paused ...
    player.play()
    assert player.frame == 10


def test_a_scrub_out_of_the_range_while_playing_comes_back_in(player):
    player.seek(12)
    player.play()
    player.seek(20)
    assert played(player, 3) == [10, 11, 12]


def test_ping_pong_turns_at_the_range_ends(player):
    player.ping_pong = True
    player.seek(12)
    player.play()
    assert played(player, 10) == [13, 14, 13, 12, 11, 10, 11, 12, 13, 14]
    player.loop = False
    player.pause()
    player.seek(10)
    player.play()
    assert played(player, 20) == [11, 12, 13, 14, 13, 12, 11, 10]  # forward, back, then it stops
    assert not player.playing and player.frame == 10


def test_once_stops_at_the_out_point_and_plays_again_from_the_in_point(player):
    player.loop = False
    player.seek(12)
    player.play()
    assert played(player, 10) == [13, 14]
    assert not player.playing and player.frame == 14
    player.play()
    assert player.frame == 10 and played(player, 2) == [11, 12]


def test_without_a_range_every_frame_plays(player):
    player.clear_play_range()
    player.seek(27)
    player.play()
    assert played(player, 4) == [28, 29, 0, 1]


def test_next_frame_with_a_range():
    assert next_frame(14, 1, 30, True, False, play_range=(10, 14)) == (10, 1, True)
    assert next_frame(14, 1, 30, False, False, play_range=(10, 14)) == (14, 1, False)
    assert next_frame(14, 1, 30, True, True, play_range=(10, 14)) == (13, -1, True)
    assert next_frame(10, -1, 30, False, True, play_range=(10, 14)) == (10, 1, False)
    assert next_frame(2, 1, 30, False, False, play_range=(10, 14)) == (10, 1, True)
    assert next_frame(14, 1, 30, True, False) == (15, 1, True)


def test_in_and_out_points_at_the_playhead(qtbot):
    p = Player()
    p.set_frame_count(30)
    ranges = []
    p.rangeChanged.connect(ranges.append)
    p.seek(8)
    p.set_in()
    assert p.play_range == (8, 29)  # no Out point yet: the last frame
    p.seek(20)
    p.set_out()
    assert p.play_range == (8, 20)
    p.seek(25)
    p.set_in()  # past the Out point: the Out point goes to the end
    assert p.play_range == (25, 29)
    p.seek(5)
    p.set_out()  # before the In point: the In point goes to the start
    assert p.play_range == (0, 5)
    p.seek(0)
    p.set_out()  # a range needs two frames: nothing changes
    assert p.play_range == (0, 5)
    p.clear_play_range()
    assert p.play_range is None and ranges == [(8, 29), (8, 20), (25, 29), (0, 5), None]
    assert range_with_in(None, 29, 30) is None and range_with_out(None, 0, 30) is None


def test_the_range_is_clamped_to_the_frame_count_and_cleared_when_empty(qtbot):
    p = Player()
    p.set_frame_count(100)
    p.set_play_range((40, 90))
    ranges = []
    p.rangeChanged.connect(ranges.append)
    p.set_frame_count(60)
    assert p.play_range == (40, 59)
    p.set_frame_count(41)  # one frame of it left: no range
    assert p.play_range is None and ranges == [(40, 59), None]
    assert clamp_range((3, 2), 10) is None and clamp_range((-2, 5), 10) == (0, 5)


def test_home_and_end_go_to_the_range_ends_then_the_timeline_ends(qtbot):
    p = Player()
    p.set_frame_count(30)
    p.seek(12)
    p.to_start()
    assert p.frame == 0
    p.set_play_range((10, 20))
    p.seek(15)
    p.to_start()
    assert p.frame == 10
    p.to_start()
    assert p.frame == 0
    p.to_end()
    assert p.frame == 20
    p.to_end()
    assert p.frame == 29
    assert jump_target(25, -1, 30, (10, 20)) == 10 and jump_target(5, 1, 30, None) == 29


def test_the_ruler_shades_outside_the_range_and_draws_its_brackets(qtbot):
    ruler = TimelineRuler()
    qtbot.addWidget(ruler)
    ruler.resize(452, 60)  # 10 px a frame
    ruler.set_frames(41)
    ruler.set_current(0)
    plain = ruler.grab().toImage()
    ruler.set_play_range((10, 20))
    image = ruler.grab().toImage()

    def grey(img, frame, y=20):
        return QColor(img.pixel(QPoint(round(ruler._x(frame)), y))).lightness()

    assert grey(image, 15) == grey(plain, 15)  # inside: as before
    assert grey(image, 5) < grey(plain, 5) - 10 and grey(image, 30) < grey(plain, 30) - 10  # outside: shaded
    blue = QColor(40, 110, 200).name()
    assert QColor(image.pixel(QPoint(round(ruler._x(9.5)), 30))).name() == blue  # the In bracket
    assert QColor(image.pixel(QPoint(round(ruler._x(20.5)), 30))).name() == blue  # the Out bracket
    ruler.set_frames(15)  # clamped as the player's
    assert ruler.play_range == (10, 14)


def test_the_panel_asks_for_the_range_from_its_buttons_and_menu_and_jumps_to_its_ends(qtbot):
    panel = TimelinePanel()
    qtbot.addWidget(panel)
    panel.resize(900, 140)
    panel.show()
    asked, frames = [], []
    panel.inPointRequested.connect(lambda: asked.append("in"))
    panel.outPointRequested.connect(lambda: asked.append("out"))
    panel.rangeClearRequested.connect(lambda: asked.append("clear"))
    panel.frameRequested.connect(frames.append)
    assert not panel.actions_by_key["clear_range"].isEnabled()
    panel.range_buttons["set_in"].click()
    panel.range_buttons["set_out"].click()
    panel.ruler.set_frames(30)
    panel.set_play_range((5, 19))
    assert panel.actions_by_key["clear_range"].isEnabled() and "frames 6–20" in panel.range_buttons["set_in"].toolTip()
    panel.range_buttons["clear_range"].click()
    assert asked == ["in", "out", "clear"]
    menu = [a.text() for a in panel.ruler.actions() if not a.isSeparator()]
    assert any("In point" in t for t in menu) and any("Out point" in t for t in menu)
    assert any("all frames" in t for t in menu)
    assert panel.ruler.contextMenuPolicy() == Qt.ContextMenuPolicy.ActionsContextMenu
    panel.set_position(7, 30, 0.5)
    panel.buttons["first"].click()
    panel.buttons["last"].click()
    assert frames == [5, 19]
    panel.actions_by_key["zoom_range"].trigger()
    assert panel.ruler.visible_range() == pytest.approx((4.5, 19.5))
    panel.set_play_range((5, 7))  # shorter than the narrowest zoom: centred
    panel.actions_by_key["zoom_range"].trigger()
    assert panel.ruler.visible_range() == pytest.approx((2.0, 10.0))


def test_the_range_keys_in_the_window_and_the_range_is_not_saved(qtbot, make_window, tmp_path):
    w = make_window(frames=20)
    w.show()
    w.activateWindow()
    qtbot.waitUntil(w.isActiveWindow, timeout=3000)  # shortcuts reach an active window only
    w.canvas.setFocus()
    w.seek(4)
    qtbot.keyClick(w.canvas, Qt.Key.Key_I, Qt.KeyboardModifier.AltModifier)
    w.seek(11)
    qtbot.keyClick(w.canvas, Qt.Key.Key_O, Qt.KeyboardModifier.AltModifier)
    assert w.player.play_range == (4, 11) and w.timeline.ruler.play_range == (4, 11)
    qtbot.keyClick(w.canvas, Qt.Key.Key_Home)
    assert w.player.frame == 4
    qtbot.keyClick(w.canvas, Qt.Key.Key_End)
    assert w.player.frame == 11
    with_range = w.session.save_project(tmp_path / "with.shapemorph")
    w.player.clear_play_range()
    without = w.session.save_project(tmp_path / "without.shapemorph")
    assert with_range.read_bytes() == without.read_bytes()  # the project file does not hold the range
    w.player.set_play_range((4, 11))
    w.doc.set_output(frames=8)  # the frame count shrinks: clamped on the player and the ruler
    assert w.player.play_range == (4, 7) and w.timeline.ruler.play_range == (4, 7)
    qtbot.keyClick(w.canvas, Qt.Key.Key_X, Qt.KeyboardModifier.AltModifier)
    assert w.player.play_range is None and w.timeline.ruler.play_range is None
    w.actions_by_key["shortcuts"].trigger()
    keys = {line.split()[0] for line in w.dialogs.texts[-1][1].splitlines()}
    assert {"Alt+I", "Alt+O", "Alt+X", "Ctrl+G", "Ctrl+Wheel"} <= keys


def test_another_project_clears_the_range_and_the_zoom(qtbot, make_window):
    w = make_window(frames=40)
    w.player.set_play_range((5, 30))
    w.timeline.ruler.zoom_by(3.0)
    w.files.new_project()
    assert w.player.play_range is None and w.timeline.ruler.play_range is None and not w.timeline.ruler.zoomed
    assert w.undo_stack.count() == 0  # the undo history is still reset
