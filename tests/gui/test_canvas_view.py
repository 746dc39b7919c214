"""Canvas zoom and pan (wheel about the cursor, drag, F fit, 1 for 100 %), and the output frame drawn as a box
with nothing clipped to it."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("PySide6")

from PySide6.QtCore import QPoint, QPointF, Qt  # noqa: E402

from app.gui.canvas import MorphCanvas  # noqa: E402


@pytest.fixture
def canvas(qtbot):
    c = MorphCanvas()
    qtbot.addWidget(c)
    c.resize(500, 500)
    c.set_frame_size((400, 400))
    return c


def test_zoom_keeps_the_point_under_the_cursor_and_fit_and_actual_size_reset(canvas):
    tr = canvas.frame_transform()
    fitted = tr.m11()
    assert fitted == pytest.approx(476 / 400)
    cursor = QPointF(130.0, 310.0)
    under = tr.inverted()[0].map(cursor)  # the frame point under the cursor
    canvas.zoom_by(2.0, cursor)
    tr2 = canvas.frame_transform()
    assert tr2.m11() == pytest.approx(2 * fitted)
    np.testing.assert_allclose([tr2.map(under).x(), tr2.map(under).y()], [130.0, 310.0], atol=1e-9)
    canvas.actual_size()
    assert canvas.frame_transform().m11() == pytest.approx(1.0)
    canvas.fit()
    assert canvas.frame_transform().m11() == pytest.approx(fitted) and canvas.pan == QPointF(0, 0)


def test_dragging_pans_the_view(qtbot, canvas):
    before = canvas.frame_transform().map(QPointF(0, 0))
    qtbot.mousePress(canvas, Qt.MouseButton.MiddleButton, pos=QPoint(100, 100))
    qtbot.mouseMove(canvas, QPoint(160, 130))
    qtbot.mouseRelease(canvas, Qt.MouseButton.MiddleButton, pos=QPoint(160, 130))
    after = canvas.frame_transform().map(QPointF(0, 0))
    assert (after.x() - before.x(), after.y() - before.y()) == pytest.approx((60.0, 30.0))


def test_a_shape_larger_than_the_frame_is_seen_outside_it(canvas):
    canvas.set_style("#ff0000", None, "#ffffff")
    square = np.array([[-50.0, 150.0], [100.0, 150.0], [100.0, 250.0], [-50.0, 250.0]])  # sticks out on the left
    canvas.set_frame(square)
    canvas.zoom_by(0.5)  # zoomed out: room around the frame
    image = canvas.grab().toImage()
    tr = canvas.frame_transform()
    outside = tr.map(QPointF(-25.0, 200.0))  # left of the frame, inside the shape
    colour = image.pixelColor(int(outside.x()), int(outside.y()))
    assert (colour.red(), colour.green(), colour.blue()) == (255, 0, 0)


def test_the_view_menu_has_the_zoom_shortcuts(make_window):
    w = make_window()
    assert w.actions_by_key["fit"].shortcut().toString() == "F"
    assert w.actions_by_key["actual_size"].shortcut().toString() == "1"
    w.canvas.zoom_by(3.0)
    w.actions_by_key["fit"].trigger()
    assert w.canvas.zoom == 1.0


def test_space_drag_pans_and_a_space_tap_still_plays(qtbot, canvas):
    taps = []
    canvas.space_tapped = lambda: taps.append(1)
    canvas.show()
    qtbot.waitExposed(canvas)
    canvas.setFocus()
    before = canvas.frame_transform().map(QPointF(0, 0))
    qtbot.keyPress(canvas, Qt.Key.Key_Space)
    qtbot.mousePress(canvas, Qt.MouseButton.LeftButton, pos=QPoint(100, 100))
    qtbot.mouseMove(canvas, QPoint(140, 80))
    qtbot.mouseRelease(canvas, Qt.MouseButton.LeftButton, pos=QPoint(140, 80))
    qtbot.keyRelease(canvas, Qt.Key.Key_Space)
    after = canvas.frame_transform().map(QPointF(0, 0))
    assert (after.x() - before.x(), after.y() - before.y()) == pytest.approx((40.0, -20.0))
    assert taps == []  # a Space-drag is not a play
    qtbot.keyClick(canvas, Qt.Key.Key_Space)
    assert taps == [1]


def test_space_on_the_focused_canvas_plays_in_the_window(qtbot, make_window, wait_for_frames):
    w = make_window(samples=True)
    wait_for_frames(w)
    w.show()
    qtbot.waitExposed(w)
    w.canvas.setFocus()
    qtbot.keyClick(w.canvas, Qt.Key.Key_Space)
    assert w.player.playing
    qtbot.keyClick(w.canvas, Qt.Key.Key_Space)
    assert not w.player.playing
