"""The window fits a 1024 x 700 screen: the side panels scroll instead of widening the window."""

from __future__ import annotations

import pytest

pytest.importorskip("PySide6")

from PySide6.QtWidgets import QDockWidget  # noqa: E402

from app.cli import sample_keyframe_paths  # noqa: E402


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


def test_the_window_module_does_not_load_the_shape_space_at_start():
    """The window shows within 2 s: the shape space (scipy.optimize, about 0.5 s to import) loads in the
    background jobs, not when the window is built."""
    import subprocess
    import sys

    code = (
        "import sys, app.gui.main_window; "
        "print(sorted(m for m in ('shapes_core.shape_space', 'scipy.optimize') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_the_window_module_does_not_load_matplotlib_and_the_speed_plot_comes_with_the_first_morph(
    qtbot, make_window, wait_for_frames
):
    """matplotlib (about half a second) is imported in the background once a morph is shown, not before the
    window is."""
    import subprocess
    import sys

    code = "import sys, app.gui.main_window; print([m for m in ('matplotlib',) if m in sys.modules])"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
    w = make_window()
    assert not w.speed_plot.built and w.speed_plot.times.size == 0 and w.speed_plot.playhead_time() is None
    w.files.add_images(sample_keyframe_paths())
    wait_for_frames(w)
    qtbot.waitUntil(lambda: w.speed_plot.built and len(w.speed_plot.times) == 16, timeout=20000)
    assert w.speed_plot.axes.get_xlim() == pytest.approx((w.session.cache.times[0], w.session.cache.times[-1]))


def test_at_1024_by_700_the_side_panels_show_whole_and_come_back_whole(qtbot, make_window, wait_for_frames):
    from PySide6.QtWidgets import QScrollArea

    w = make_window(samples=True)
    w.show()
    wait_for_frames(w)

    def sideways() -> list[int]:
        areas = [d.widget() for d in w.findChildren(QDockWidget) if isinstance(d.widget(), QScrollArea)]
        return [a.horizontalScrollBar().maximum() for a in areas]

    for size in ((1024, 700), (1400, 900), (1024, 700)):
        w.resize(*size)
        qtbot.waitUntil(lambda size=size: (w.width(), w.height()) == size, timeout=5000)
        # the docks are fitted once the new size is laid out: Remove, ▲/▼ and T, C, B show without scrolling
        qtbot.waitUntil(lambda: bool(sideways()) and all(m == 0 for m in sideways()), timeout=3000)
    assert w.canvas.width() >= 300
