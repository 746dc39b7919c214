"""The window fits a 1024 x 700 screen: the side panels scroll instead of widening the window."""

from __future__ import annotations

import pytest

pytest.importorskip("PySide6")

from PySide6.QtWidgets import QDockWidget  # noqa: E402


def test_the_window_works_at_1024_by_700(qtbot, make_window, wait_for_frames):
    w = make_window(samples=True)
    w.show()
    hint = w.minimumSizeHint()
    assert hint.width() <= 1024 and hint.height() <= 700, hint
    w.resize(1024, 700)
    qtbot.waitUntil(lambda: w.width() == 1024 and w.height() == 700, timeout=5000)
    wait_for_frames(w)
    for dock in w.findChildren(QDockWidget):
        g = dock.geometry()
        assert g.right() < 1024 and g.bottom() < 700, (dock.windowTitle(), g)
    for widget in (w.canvas, w.timeline, w.speed_plot):
        top_left = widget.mapTo(w, widget.rect().topLeft())
        bottom_right = widget.mapTo(w, widget.rect().bottomRight())
        assert top_left.x() >= 0 and bottom_right.x() < 1024 and bottom_right.y() < 700, widget
    assert w.canvas.width() >= 300 and w.canvas.height() >= 200  # the canvas shrank but stays usable
