"""The pin editor zooms about the pointer and pans (middle drag, Space or Alt with the left button), fits again
with F or a double-click on the background, and places, snaps and grabs pins at any zoom, in screen pixels."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("PySide6")

from PySide6.QtCore import QEvent, QPoint, QPointF, Qt  # noqa: E402
from PySide6.QtGui import QMouseEvent, QWheelEvent  # noqa: E402
from PySide6.QtTest import QTest  # noqa: E402
from PySide6.QtWidgets import QApplication  # noqa: E402

from app.gui.document import Document  # noqa: E402
from app.gui.pin_editor import GRAB_PX, SNAP_PX, PinEditor  # noqa: E402


def _blob(centre, radius, wobble, n=720):
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    r = radius * (1 + wobble * np.sin(5 * t))
    return np.column_stack([centre[0] + r * np.cos(t), centre[1] + r * np.sin(t)])


@pytest.fixture
def editor(qtbot):
    """A pin editor (no morph: A and B only) over two keyframes: a 400 x 300 image with a wobbly disc, and
    a smaller 200 x 200 one."""
    doc = Document()
    doc.add_images(["a.png", "b.png"])
    a, b = doc.keyframes
    a.image, a.outline = np.zeros((300, 400, 4), np.uint8), _blob((200, 150), 100, 0.1)
    b.image, b.outline = np.zeros((200, 200, 4), np.uint8), _blob((100, 100), 60, 0.15)
    notices: list[str] = []
    widget = PinEditor(doc, lambda ua, ub: None, notices.append)
    qtbot.addWidget(widget)
    widget.resize(900, 500)
    widget.show()
    qtbot.waitExposed(widget)
    widget.refresh()
    return widget


def wheel(canvas, pos: QPointF, steps: float = 1.0, modifiers=Qt.KeyboardModifier.NoModifier) -> None:
    event = QWheelEvent(
        pos, canvas.mapToGlobal(pos), QPoint(), QPoint(0, int(120 * steps)), Qt.MouseButton.NoButton,
        modifiers, Qt.ScrollPhase.NoScrollPhase, False,
    )  # fmt: skip
    QApplication.sendEvent(canvas, event)


def mouse(canvas, kind, pos: QPointF, button=Qt.MouseButton.LeftButton, modifiers=Qt.KeyboardModifier.NoModifier):
    """A mouse event at the exact (fractional) widget point ``pos``."""
    types = {"press": QEvent.Type.MouseButtonPress, "move": QEvent.Type.MouseMove,
             "release": QEvent.Type.MouseButtonRelease, "double": QEvent.Type.MouseButtonDblClick}  # fmt: skip
    held = Qt.MouseButton.NoButton if kind == "release" else button
    event = QMouseEvent(types[kind], pos, canvas.mapToGlobal(pos), button, held, modifiers)
    QApplication.sendEvent(canvas, event)


def drag(
    canvas, start: QPointF, end: QPointF, button=Qt.MouseButton.LeftButton, modifiers=Qt.KeyboardModifier.NoModifier
):
    mouse(canvas, "press", start, button, modifiers)
    mouse(canvas, "move", (start + end) / 2, button, modifiers)
    mouse(canvas, "move", end, button, modifiers)
    mouse(canvas, "release", end, button, modifiers)


def screen(canvas, side, xy) -> QPointF:
    return canvas.transform(side).map(QPointF(*xy))


def test_the_wheel_zooms_about_the_pointer_and_every_panel_follows_while_linked(editor):
    canvas, a = editor.canvas, editor.doc.keyframes[0]
    pos = screen(canvas, 0, a.outline[90]) + QPointF(7.3, -4.6)  # anywhere, not the panel's centre
    under = canvas.to_image(0, pos)
    scale, scale_b = canvas.transform(0).m11(), canvas.transform(1).m11()
    wheel(canvas, pos, steps=3)
    assert canvas.transform(0).m11() == pytest.approx(scale * 1.15**3)
    after = screen(canvas, 0, under)
    assert abs(after.x() - pos.x()) < 1 and abs(after.y() - pos.y()) < 1  # the image point stays put
    assert canvas.transform(1).m11() == pytest.approx(scale_b * 1.15**3)  # linked: B zooms too
    wheel(canvas, pos, steps=1, modifiers=Qt.KeyboardModifier.ControlModifier)  # Ctrl+wheel zooms the same way
    assert canvas.transform(0).m11() == pytest.approx(scale * 1.15**4)
    after = screen(canvas, 0, under)
    assert abs(after.x() - pos.x()) < 1 and abs(after.y() - pos.y()) < 1


def test_unlinked_only_the_panel_under_the_pointer_zooms_and_linking_again_shares_its_view(editor):
    canvas, b = editor.canvas, editor.doc.keyframes[1]
    editor.link_action.setChecked(False)
    scale_a, scale_b = canvas.transform(0).m11(), canvas.transform(1).m11()
    pos = screen(canvas, 1, b.outline[10])
    under = canvas.to_image(1, pos)
    wheel(canvas, pos, steps=2)
    assert canvas.transform(0).m11() == pytest.approx(scale_a)  # A stays
    assert canvas.transform(1).m11() == pytest.approx(scale_b * 1.15**2)
    after = screen(canvas, 1, under)
    assert abs(after.x() - pos.x()) < 1 and abs(after.y() - pos.y()) < 1
    editor.link_action.setChecked(True)  # B was used last: A takes its zoom
    assert canvas.transform(0).m11() == pytest.approx(scale_a * 1.15**2)


def test_to_image_is_the_inverse_of_the_transform_after_zoom_and_pan(editor):
    canvas = editor.canvas
    wheel(canvas, QPointF(130.5, 180.25), steps=4)
    start = QPointF(300, 250)
    before = canvas.transform(0).map(QPointF(10, 20))
    drag(canvas, start, start + QPointF(-37, 21), Qt.MouseButton.MiddleButton)
    moved = canvas.transform(0).map(QPointF(10, 20))
    assert (moved.x() - before.x(), moved.y() - before.y()) == pytest.approx((-37, 21))  # the pan follows the drag
    for side in (0, 1):
        for xy in ((0.0, 0.0), (123.4, 56.7), (199.0, 180.5)):
            back = canvas.to_image(side, screen(canvas, side, xy))
            assert back == pytest.approx(xy, abs=1e-6)


def test_space_or_alt_with_the_left_button_pans_and_a_tap_of_space_still_plays(editor):
    canvas = editor.canvas
    taps = []
    canvas.space_tapped = lambda: taps.append(1)
    canvas.setFocus()
    empty = QPointF(canvas.panel(0).left() + 5, canvas.panel(0).bottom() - 5)  # the panel's corner: background
    for modifiers, space in ((Qt.KeyboardModifier.NoModifier, True), (Qt.KeyboardModifier.AltModifier, False)):
        before = canvas.transform(0).map(QPointF(50, 50))
        if space:
            QTest.keyPress(canvas, Qt.Key.Key_Space)
        drag(canvas, empty, empty + QPointF(25, 15), Qt.MouseButton.LeftButton, modifiers)
        if space:
            QTest.keyRelease(canvas, Qt.Key.Key_Space)
        after = canvas.transform(0).map(QPointF(50, 50))
        assert (after.x() - before.x(), after.y() - before.y()) == pytest.approx((25, 15))
        assert canvas.pending is None  # a pan places nothing
    assert taps == []  # Space was held for a pan: no play
    QTest.keyClick(canvas, Qt.Key.Key_Space)
    assert taps == [1]


def test_a_click_zoomed_in_places_the_pin_end_at_the_image_point_under_it(editor):
    canvas, a = editor.canvas, editor.doc.keyframes[0]
    target = a.outline[200]
    wheel(canvas, screen(canvas, 0, a.outline[260]), steps=8)  # about another point: the target moves on screen
    assert canvas.panel(0).contains(screen(canvas, 0, target))
    mouse(canvas, "press", screen(canvas, 0, target))
    mouse(canvas, "release", screen(canvas, 0, target))
    assert canvas.pending is not None
    assert np.linalg.norm(np.subtract(canvas.pending, target)) < 0.05
    # and a pin placed at the zoom is grabbed there: its end is found within GRAB_PX screen pixels
    b = editor.doc.keyframes[1]
    editor.add(tuple(target), tuple(b.outline[100]))
    canvas.pending = None
    near = screen(canvas, 0, target) + QPointF(0.6 * GRAB_PX, 0)
    assert canvas.pin_at(0, near) == ("pins", 0)


def test_snapping_stays_within_snap_px_screen_pixels_at_any_zoom(editor):
    canvas, a = editor.canvas, editor.doc.keyframes[0]
    k = 100
    centre = np.array([200.0, 150.0])
    outward = (a.outline[k] - centre) / np.linalg.norm(a.outline[k] - centre)

    def off(pixels):  # screen point ``pixels`` screen pixels out from outline point k
        return screen(canvas, 0, a.outline[k] + outward * pixels / canvas.transform(0).m11())

    for steps in (0, 6):
        wheel(canvas, screen(canvas, 0, a.outline[k]), steps=steps)
        assert canvas.snapped(0, off(0.5 * SNAP_PX)) is not None
        assert canvas.snapped(0, off(1.5 * SNAP_PX)) is None  # at zoom 2.3 that is 0.65 SNAP_PX of the fitted view
        mouse(canvas, "move", off(0.5 * SNAP_PX), Qt.MouseButton.NoButton)
        assert canvas.hover is not None and canvas.hover[0] == 0  # the preview shows where it would snap


def test_f_the_fit_action_and_a_double_click_on_the_background_fit_again(editor):
    canvas = editor.canvas
    fitted = [canvas.transform(side) for side in (0, 1)]
    canvas.setFocus()
    background = QPointF(canvas.panel(1).right() - 4, canvas.panel(1).top() + 30)
    for fit in (
        lambda: QTest.keyClick(canvas, Qt.Key.Key_F),
        editor.fit_action.trigger,
        lambda: mouse(canvas, "double", background),
    ):
        wheel(canvas, QPointF(200, 200), steps=3)
        drag(canvas, QPointF(300, 250), QPointF(320, 240), Qt.MouseButton.MiddleButton)
        assert not canvas.views.is_fit
        fit()
        assert canvas.views.is_fit
        assert [canvas.transform(side) for side in (0, 1)] == fitted


def test_a_double_click_on_an_outline_is_not_a_fit(editor):
    canvas, a = editor.canvas, editor.doc.keyframes[0]
    wheel(canvas, QPointF(200, 200), steps=2)
    mouse(canvas, "double", screen(canvas, 0, a.outline[30]))
    assert not canvas.views.is_fit and canvas.pending is not None
