"""The timeline zooms and scrolls: Ctrl+wheel about the pointer, the wheel scrolls, a scroll bar while zoomed,
double-click for every frame; ticks, keyframes, the strip and the playhead follow the zoom, and scrubbing and
tick drags land on the frame under the pointer."""

from __future__ import annotations

import pytest

pytest.importorskip("PySide6")

from PySide6.QtCore import QPoint, QPointF, Qt  # noqa: E402
from PySide6.QtGui import QColor, QWheelEvent  # noqa: E402
from PySide6.QtTest import QTest  # noqa: E402
from PySide6.QtWidgets import QApplication  # noqa: E402

from app.gui.timeline import CROSSING_COLOUR, PLAYHEAD_COLOUR, TimelinePanel, TimelineRuler  # noqa: E402
from app.gui.timeline_view import MIN_SPAN, TimeAxis, nice_steps, numbered_frames, tick_steps  # noqa: E402

pytestmark = pytest.mark.gui
MOD = Qt.KeyboardModifier
CTRL, NONE, SHIFT = MOD.ControlModifier, MOD.NoModifier, MOD.ShiftModifier


@pytest.fixture
def ruler(qtbot):
    r = TimelineRuler()
    qtbot.addWidget(r)
    r.resize(652, 60)  # 600 px for 240 frame steps
    r.set_frames(241)
    r.set_keyframes([0.0, 80.0, 160.0, 240.0], ["a", "b", "c", "d"])
    return r


def wheel(widget, x: float, notches: float, modifiers=NONE, horizontal: bool = False) -> bool:
    """Send a wheel event of ``notches`` (120ths) at widget x ``x``; True when the widget accepted it."""
    delta = QPoint(int(120 * notches), 0) if horizontal else QPoint(0, int(120 * notches))
    pos = QPointF(x, 30)
    event = QWheelEvent(
        pos, widget.mapToGlobal(pos), QPoint(), delta, Qt.MouseButton.NoButton, modifiers,
        Qt.ScrollPhase.NoScrollPhase, False,
    )  # fmt: skip
    QApplication.sendEvent(widget, event)
    return event.isAccepted()


def test_ctrl_wheel_keeps_the_frame_under_the_pointer_in_place(ruler):
    for x, notches in ((100.0, 1), (500.0, 2), (333.3, 1), (620.0, 3), (45.0, -1), (250.0, 0.5)):
        frame = ruler.axis.position(x)
        span = ruler.axis.span
        assert wheel(ruler, x, notches, CTRL)
        assert ruler.axis.span == pytest.approx(max(span / 1.25**notches, MIN_SPAN)) or notches < 0
        assert ruler._x(frame) == pytest.approx(x, abs=1.0), (x, notches)
    assert ruler.zoomed


def test_zoom_stops_at_eight_frames_and_at_the_whole_timeline(ruler):
    changes = []
    ruler.viewChanged.connect(lambda a, b: changes.append((a, b)))
    for _ in range(40):
        wheel(ruler, 300, 1, CTRL)
    assert ruler.axis.span == pytest.approx(MIN_SPAN)
    start, end = ruler.visible_range()
    assert end - start == pytest.approx(MIN_SPAN) and changes[-1] == (start, end)
    for _ in range(40):
        wheel(ruler, 300, -1, CTRL)
    assert not ruler.zoomed and ruler.visible_range() == (0.0, 240.0)
    assert ruler._x(0) == pytest.approx(40) and ruler._x(240) == pytest.approx(640)


def test_frame_at_and_x_are_inverse_under_zoom_and_scroll(ruler):
    for start, span in ((0.0, 240.0), (10.0, 50.0), (100.25, 8.0), (180.0, 60.0), (37.5, 12.5)):
        ruler.set_view(start, span)
        lo, hi = ruler.visible_range()
        assert (lo, hi) == pytest.approx((start, start + span))
        for frame in range(int(lo) + 1, int(hi)):
            assert ruler.frame_at(ruler._x(frame)) == frame
            assert ruler.frame_at(ruler._x(frame) + 0.4 * ruler.axis.px_per_frame) == frame
            assert ruler.position_at(ruler._x(frame + 0.3)) == pytest.approx(frame + 0.3)
        ruler.scroll_by(3.0)
        assert ruler.visible_range()[0] == pytest.approx(min(start + 3.0, 240.0 - span) if span < 240 else 0.0)


def test_the_wheel_scrolls_only_when_zoomed(ruler):
    assert not wheel(ruler, 300, -1)  # not zoomed: left to the parent
    assert ruler.visible_range() == (0.0, 240.0)
    ruler.set_view(100.0, 40.0)
    assert wheel(ruler, 300, -1)  # down: later, by a tenth of the view
    assert ruler.visible_range()[0] == pytest.approx(104.0)
    assert wheel(ruler, 300, 2, SHIFT)
    assert ruler.visible_range()[0] == pytest.approx(96.0)
    assert wheel(ruler, 300, -1, horizontal=True)
    assert ruler.visible_range()[0] == pytest.approx(100.0)
    for _ in range(100):
        wheel(ruler, 300, -1)
    assert ruler.visible_range() == pytest.approx((200.0, 240.0))  # held at the end


def test_a_scrub_zoomed_in_lands_on_the_frame_under_the_cursor(ruler):
    ruler.set_view(100.0, 20.0)  # 30 px a frame
    asked = []
    ruler.frameRequested.connect(asked.append)
    QTest.mousePress(ruler, Qt.MouseButton.LeftButton, NONE, QPoint(round(ruler._x(107)), 30))
    QTest.mouseMove(ruler, QPoint(round(ruler._x(113.4)), 30))
    QTest.mouseRelease(ruler, Qt.MouseButton.LeftButton, NONE, QPoint(round(ruler._x(113.4)), 30))
    assert asked == [107, 113]
    ruler.set_current(113)
    assert ruler.visible_range() == pytest.approx((100.0, 120.0))  # in view: no page turn


def test_a_tick_drag_zoomed_in_snaps_to_the_frame_under_the_cursor(ruler):
    ruler.set_current(200)  # out of the way
    ruler.set_view(70.0, 20.0)
    moved = []
    ruler.keyframeMoved.connect(lambda k, pos: moved.append((k, pos)))
    QTest.mousePress(ruler, Qt.MouseButton.LeftButton, NONE, QPoint(round(ruler._x(80)), 30))
    QTest.mouseMove(ruler, QPoint(round(ruler._x(84.3)), 30))
    assert ruler.key_frames[1] == 84.0  # the tick follows
    QTest.mouseRelease(ruler, Qt.MouseButton.LeftButton, NONE, QPoint(round(ruler._x(86.2)), 30))
    assert moved == [(1, 86.0)]


def test_a_drag_held_past_the_end_scrolls_and_scrubs_on(ruler):
    ruler.set_view(100.0, 20.0)
    asked = []
    ruler.frameRequested.connect(asked.append)
    QTest.mousePress(ruler, Qt.MouseButton.LeftButton, NONE, QPoint(round(ruler._x(110)), 30))
    QTest.mouseMove(ruler, QPoint(ruler.width() + 30, 30))  # past the right end
    assert ruler._auto_scroll.isActive() and asked[-1] == 120  # clamped to the frame at the end
    for _ in range(5):
        ruler._auto_scroll_step()  # what the timer does
    start, end = ruler.visible_range()
    assert start > 100.0 and asked[-1] == round(end) > 120
    QTest.mouseRelease(ruler, Qt.MouseButton.LeftButton, NONE, QPoint(ruler.width() + 30, 30))
    assert not ruler._auto_scroll.isActive()


def test_double_click_shows_every_frame(ruler):
    ruler.set_view(50.0, 10.0)
    QTest.mouseDClick(ruler, Qt.MouseButton.LeftButton, NONE, QPoint(300, 30))
    assert not ruler.zoomed and ruler.visible_range() == (0.0, 240.0)


def test_the_playhead_turns_the_page_when_it_leaves_the_view(ruler):
    ruler.set_current(120)
    ruler.set_view(100.0, 20.0)
    ruler.set_current(121)  # a step forward past the end (playing): it lands near the left edge
    start, end = ruler.visible_range()
    assert start < 121 < start + 0.1 * 20 and end - start == pytest.approx(20)
    ruler.set_view(100.0, 20.0)
    ruler.set_current(100)
    ruler.set_current(99)  # a step back past the start (ping-pong): near the right edge
    start, end = ruler.visible_range()
    assert end - 0.1 * 20 < 99 < end and end - start == pytest.approx(20)
    ruler.set_current(10)  # a jump: in the middle (held at the timeline's start)
    assert ruler.visible_range() == pytest.approx((0.0, 20.0))
    ruler.set_view(150.0, 20.0)
    ruler.set_current(10)  # the same frame again (frames arriving): the view stays where the user put it
    assert ruler.visible_range()[0] == pytest.approx(150.0)


def test_the_frame_count_keeps_the_zoom_where_it_can(ruler):
    ruler.set_view(200.0, 30.0)
    ruler.set_frames(221)
    assert ruler.visible_range() == pytest.approx((190.0, 220.0))
    ruler.set_frames(31)
    assert not ruler.zoomed and ruler.visible_range() == (0.0, 30.0)
    ruler.set_frames(5)  # shorter than the narrowest zoom: no zoom at all
    ruler.zoom_by(4.0)
    assert not ruler.zoomed


def test_tick_steps_keep_labels_apart_and_go_down_to_every_frame():
    for px in (0.05, 0.3, 1.0, 2.5, 3.7, 7.0, 13.0, 30.0, 75.0):
        major, minor = tick_steps(px, 30.0)
        assert major * px >= 30.0 and major % minor == 0 and minor * px >= min(5.0, major * px)
        smaller = [s for s in nice_steps() if s < major]
        assert not smaller or smaller[-1] * px < 30.0  # the least step that fits
    assert tick_steps(600 / MIN_SPAN, 30.0) == (1, 1)  # zoomed right in: every frame numbered
    assert list(numbered_frames(99.6, 120.4, 5)) == [105, 110, 115, 120]
    assert list(numbered_frames(-0.5, 12.5, 1)) == list(range(1, 14))


def test_the_time_axis_alone():
    axis = TimeAxis(101, left=10.0, right=510.0)  # 5 px a frame
    assert axis.x(0) == 10.0 and axis.x(100) == 510.0 and axis.position(260.0) == 50.0
    assert axis.zoom(2.0, 260.0) and axis.span == 50.0 and axis.x(50.0) == pytest.approx(260.0)
    assert axis.show_range(10, 19) and (axis.start, axis.span) == (9.5, 10.0)
    assert not axis.scroll(0.0) and axis.scroll(-100.0) and axis.start == 0.0
    assert axis.fit() and not axis.zoomed and not axis.scroll(5.0)


def test_strip_ticks_keyframes_and_playhead_are_drawn_where_the_zoom_puts_them(ruler):
    import numpy as np

    flags = np.zeros(241, bool)
    flags[[105, 111]] = True
    ruler.crossing = flags  # as set_crossing does (without the import of the crossing summary's module)
    ruler.set_current(108)
    ruler.set_view(100.0, 20.0)
    ruler.set_keyframes([0.0, 114.0, 240.0], ["a", "b", "c"])
    image = ruler.grab().toImage()
    strip_y = ruler.height() - 14 + 4
    red, key = CROSSING_COLOUR.name(), QColor(240, 170, 0).name()

    def colour(x, y):
        return QColor(image.pixel(QPoint(round(x), y))).name()

    assert colour(ruler._x(105), strip_y) == red and colour(ruler._x(111), strip_y) == red
    assert colour(ruler._x(107), strip_y) != red
    assert colour(ruler._x(108), 20) == PLAYHEAD_COLOUR.name()
    assert colour(ruler._x(114), 7) == key  # the diamond's middle
    assert colour(ruler._x(114) - 40, 7) != key


def test_the_scroll_bar_shows_while_zoomed_and_moves_the_view(qtbot):
    panel = TimelinePanel()
    qtbot.addWidget(panel)
    panel.resize(700, 140)
    panel.show()
    ruler, bar = panel.ruler, panel.scroll_bar
    ruler.set_frames(241)
    assert bar.isHidden() and panel.fit_button.isHidden()
    height = panel.sizeHint().height()
    ruler.zoom_by(4.0)
    assert not bar.isHidden() and not panel.fit_button.isHidden()
    assert panel.sizeHint().height() == height  # its room was kept: the ruler does not jump
    bar.setValue(bar.maximum())
    assert ruler.visible_range()[1] == pytest.approx(240.0)
    ruler.scroll_by(-30.0)
    assert bar.value() == round(ruler.visible_range()[0] * 100)
    panel.fit_button.click()
    assert not ruler.zoomed and bar.isHidden()
    # the scroll bar runs under the ruler's frames
    ruler.zoom_by(4.0)
    left = bar.mapTo(panel, QPoint(0, 0)).x()
    assert abs(left - ruler.mapTo(panel, QPoint(round(ruler.axis.left), 0)).x()) <= 1
