"""The timeline's readouts: a typed frame number (click the position, or Ctrl+G) seeks on Enter and leaves the
keyboard to the app otherwise; the frame rate achieved is measured from the frames shown."""

from __future__ import annotations

import pytest

pytest.importorskip("PySide6")

from PySide6.QtCore import QPoint, Qt  # noqa: E402
from PySide6.QtWidgets import QApplication  # noqa: E402

from app.gui.playback import FPS_REPORT_S, FpsMeter, Player  # noqa: E402
from app.gui.timeline import TimelinePanel  # noqa: E402

pytestmark = pytest.mark.gui


class Clock:
    """An injected clock: seconds that move only when told."""

    def __init__(self):
        self.now = 100.0

    def __call__(self) -> float:
        return self.now


@pytest.fixture
def panel(qtbot):
    p = TimelinePanel()
    qtbot.addWidget(p)
    p.resize(900, 140)
    p.show()
    qtbot.waitExposed(p)
    p.ruler.set_frames(40)
    p.set_position(4, 40, 0.25)
    return p


def test_a_typed_frame_seeks_on_enter(qtbot, panel):
    asked = []
    panel.frameRequested.connect(asked.append)
    field = panel.frame_field
    assert field.isHidden()  # no field until asked: it cannot take Space or the arrows
    qtbot.mouseClick(panel.position, Qt.MouseButton.LeftButton, pos=QPoint(10, 5))
    assert field.isVisible() and field.value() == 5 and field.suffix() == " / 40"  # shown 1-based
    assert field.geometry().left() == panel.position.geometry().left()  # over the readout ...
    assert field.width() < panel.position.width()  # ... leaving the time readout beside it
    qtbot.keyClicks(field, "17")
    assert asked == []  # nothing until Enter
    qtbot.keyClick(field, Qt.Key.Key_Return)
    assert asked == [16] and field.isHidden()
    panel.edit_frame()
    qtbot.keyClicks(field, "40")
    qtbot.keyClick(field, Qt.Key.Key_Enter)
    assert asked == [16, 39]


def test_escape_leaves_the_field_without_seeking(qtbot, panel):
    asked = []
    panel.frameRequested.connect(asked.append)
    panel.fps_spin.setFocus()  # where the keyboard was
    panel.actions_by_key["go_to_frame"].trigger()
    field = panel.frame_field
    assert field.isVisible() and field.hasFocus()
    qtbot.keyClicks(field, "30")
    qtbot.keyClick(field, Qt.Key.Key_Escape)
    assert asked == [] and field.isHidden() and QApplication.focusWidget() is panel.fps_spin


def test_the_frame_field_in_the_window_gives_space_back(qtbot, make_window):
    w = make_window(frames=20)
    w.show()
    w.activateWindow()
    qtbot.waitUntil(w.isActiveWindow, timeout=3000)
    w.canvas.setFocus()
    qtbot.keyClick(w.canvas, Qt.Key.Key_G, Qt.KeyboardModifier.ControlModifier)
    field = w.timeline.frame_field
    assert field.isVisible() and field.hasFocus()
    qtbot.keyClicks(field, "12")
    qtbot.keyClick(field, Qt.Key.Key_Return)
    assert w.player.frame == 11 and "frame 12 / 20" in w.timeline.position.toolTip()
    assert field.isHidden() and w.canvas.hasFocus()
    qtbot.keyClick(w.canvas, Qt.Key.Key_Right)  # the arrows step again
    assert w.player.frame == 12
    w.timeline.edit_frame()
    qtbot.keyClicks(field, "3")
    qtbot.keyClick(field, Qt.Key.Key_Escape)  # the window's Escape: the keyboard back to the canvas, no seek
    assert w.player.frame == 12 and field.isHidden() and w.canvas.hasFocus()


def test_the_meter_measures_a_known_rate_from_the_frames_shown():
    clock = Clock()
    meter = FpsMeter(clock, window=1.0)
    meter.reset()
    assert meter.rate() is None  # nothing shown yet
    for _ in range(50):  # 2 s at 25 fps
        clock.now += 0.04
        meter.frame_shown()
    assert meter.rate() == pytest.approx(25.0)
    for _ in range(20):  # then 1 s at 10 fps: the last second only counts
        clock.now += 0.1
        meter.frame_shown()
    assert meter.rate() == pytest.approx(10.0)
    clock.now += 0.5  # a wait for a frame lowers the rate as it lasts
    assert meter.rate() == pytest.approx(5 / 1.0)
    clock.now += 1.0
    assert meter.rate() == 0.0  # nothing shown for a whole second


def test_the_player_reports_the_rate_and_waiting_lowers_it(qtbot):
    clock = Clock()
    slow, asked = [False], set()

    def is_ready(k):  # when slow, each frame is computed a tick after playback first asks for it
        if not slow[0] or k in asked:
            return True
        asked.add(k)
        return False

    player = Player(is_ready=is_ready, clock=clock)
    player.set_frame_count(1000)
    reports = []
    player.fpsMeasured.connect(reports.append)
    player.play()

    def run(seconds, tick=1 / 24):
        for _ in range(round(seconds / tick)):
            clock.now += tick
            player._tick()

    run(2.0)
    assert player.measured_fps == pytest.approx(24.0, rel=0.01)
    assert len(reports) == pytest.approx(2.0 / FPS_REPORT_S, abs=1)  # throttled: a readable readout
    assert reports[-1] == pytest.approx(24.0, rel=0.02)
    slow[0] = True  # frames not computed yet: playback waits a tick on each
    run(2.0)
    assert player.measured_fps == pytest.approx(12.0, rel=0.05)
    player.pause()
    assert reports[-1] is None and player.frame < 1000


def test_the_meter_label_shows_the_rate_and_greys_when_paused(panel):
    panel.fps_spin.setValue(24.0)
    meter = panel.fps_meter
    panel.set_measured_fps(23.8)
    assert meter.text() == "23.8 fps" and meter.playing and "b06000" not in meter.styleSheet()
    panel.set_measured_fps(12.0)  # well below the fps set: amber
    assert meter.text() == "12.0 fps" and "b06000" in meter.styleSheet()
    panel.set_measured_fps(None)
    assert meter.text() == "12.0 fps" and not meter.playing and "grey" in meter.styleSheet()
