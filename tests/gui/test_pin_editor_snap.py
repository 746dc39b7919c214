"""Issue 22, defect 5: the pin editor snaps only near an outline, shows where a click would snap, and draws the
correspondence band along the outline itself."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("PySide6")

from matplotlib.path import Path as MplPath  # noqa: E402
from PySide6.QtCore import QPointF, Qt  # noqa: E402
from PySide6.QtTest import QTest  # noqa: E402

from app.gui.pin_editor import SNAP_PX, band_colours  # noqa: E402


def _open(w, wait_for_frames):
    wait_for_frames(w)
    w.resize(1400, 900)
    w.keyframe_panel.select(w.doc.keyframes[0].uid)
    w.pins_action.trigger()
    return w.pin_editor.canvas, w.doc.keyframes[0]


def _outward(item, k: int, pixels: float, canvas) -> QPointF:
    """Screen point ``pixels`` screen pixels off outline point ``k``, away from the silhouette."""
    xy = item.outline
    normal = np.array([xy[(k + 1) % len(xy), 1] - xy[k - 1, 1], xy[k - 1, 0] - xy[(k + 1) % len(xy), 0]])
    normal /= np.linalg.norm(normal)
    step = pixels / canvas.transform(0).m11()
    out = xy[k] + step * normal
    if MplPath(xy).contains_point(out):
        out = xy[k] - step * normal
    return canvas.transform(0).map(QPointF(*out))


def test_a_click_far_from_the_outline_in_the_background_places_nothing(qtbot, make_window, wait_for_frames):
    w = make_window(samples=True)
    canvas, a = _open(w, wait_for_frames)
    far = _outward(a, 40, 2.2 * SNAP_PX, canvas)
    QTest.mouseClick(canvas, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, far.toPoint())
    assert canvas.pending is None and "Click on an outline" in w.pin_editor.hint.text()
    near = _outward(a, 40, 0.5 * SNAP_PX, canvas)
    QTest.mouseClick(canvas, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, near.toPoint())
    assert canvas.pending is not None  # close to the line: it snaps


def _hover(canvas, pos: QPointF) -> None:
    from PySide6.QtCore import QEvent
    from PySide6.QtGui import QMouseEvent
    from PySide6.QtWidgets import QApplication

    event = QMouseEvent(
        QEvent.Type.MouseMove, pos, canvas.mapToGlobal(pos), Qt.MouseButton.NoButton,
        Qt.MouseButton.NoButton, Qt.KeyboardModifier.NoModifier,
    )  # fmt: skip
    QApplication.sendEvent(canvas, event)


def test_hovering_near_an_outline_shows_where_a_click_would_snap(qtbot, make_window, wait_for_frames):
    w = make_window(samples=True)
    canvas, a = _open(w, wait_for_frames)
    _hover(canvas, _outward(a, 60, 0.5 * SNAP_PX, canvas))
    assert canvas.hover is not None and canvas.hover[0] == 0
    assert np.min(np.linalg.norm(a.outline - np.array(canvas.hover[1]), axis=1)) < 1.5
    _hover(canvas, _outward(a, 60, 3 * SNAP_PX, canvas))
    assert canvas.hover is None


def test_the_band_is_drawn_along_the_outline_coloured_by_the_samples():
    t = np.linspace(0, 2 * np.pi, 400, endpoint=False)
    outline = np.column_stack([np.cos(t), np.sin(t)]) * 100
    samples = outline[::20]  # 20 samples
    colours = band_colours(outline, samples)
    assert len(colours) == len(outline)  # one a piece of the outline, not one a sample
    hues = np.array([c.hue() for c in colours])
    assert np.count_nonzero(np.diff(hues) < 0) <= 1  # once round the wheel, in order
