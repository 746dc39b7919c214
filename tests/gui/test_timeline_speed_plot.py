"""The speed plot shares the ruler's time axis: zoomed in, it shows the ruler's range of time, so that a time
stays at the same x in both; the range holds through new curves and goes back to the whole span."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("PySide6")

from PySide6.QtCore import QPoint, QThreadPool  # noqa: E402

from app.cli import sample_keyframe_paths  # noqa: E402
from app.gui.speed_plot_slot import SpeedPlotSlot  # noqa: E402

pytestmark = pytest.mark.gui


def test_the_plot_keeps_its_view_through_new_curves(qtbot):
    slot = SpeedPlotSlot(QThreadPool.globalInstance())
    qtbot.addWidget(slot)
    slot.set_view((1.0, 1.5))  # told before it is built
    times = np.linspace(0.0, 3.0, 16)
    slot.set_data(times[:8], np.ones(8), [0.0, 1.0, 2.0, 3.0], ["a", "b", "c", "d"], (0.0, 3.0))
    plot = slot.build()
    assert plot.axes.get_xlim() == pytest.approx((1.0, 1.5))
    slot.set_data(times, np.ones(16), [0.0, 1.0, 2.0, 3.0], ["a", "b", "c", "d"], (0.0, 3.0))  # the next chunk
    assert plot.axes.get_xlim() == pytest.approx((1.0, 1.5))
    slot.set_data(times, np.ones(16), [0.0, 1.2, 3.0], ["a", "b", "d"], (0.0, 3.0))  # a new morph
    assert plot.axes.get_xlim() == pytest.approx((1.0, 1.5))
    shown = {label.get_text(): label.get_visible() for _, label in plot._labels}
    assert shown == {"a": False, "b": True, "d": False}  # names of keyframes out of view are not drawn
    slot.set_view(None)
    assert plot.axes.get_xlim() == pytest.approx((0.0, 3.0)) and all(lb.get_visible() for _, lb in plot._labels)


def test_the_speed_plot_shows_the_zoomed_ruler_s_range_of_time(qtbot, make_window, monkeypatch):
    """The window's wiring, with the frames' times given (a morph of 41 frames over times 0 .. 3)."""
    w = make_window(frames=41)
    monkeypatch.setattr(w.session, "position_time", lambda position: 3.0 * position / 40)
    w.resize(1100, 800)
    w.show()
    qtbot.waitExposed(w)
    plot, ruler = w.speed_plot, w.timeline.ruler
    # the settings make_window sets start the morph timer; with no keyframes it fires into "no morph", which
    # clears the plot: let it fire before the plot is given the curve (on a loaded machine it fired after)
    qtbot.waitUntil(lambda: not w.session.morph_timer.active and not w.session.extracted_timer.active)
    times = np.linspace(0.0, 3.0, 16)
    plot.set_data(times, 1 + np.sin(times), [0.0, 1.0, 2.0, 3.0], ["a", "b", "c", "d"], (0.0, 3.0))
    plot.build()
    qtbot.waitUntil(lambda: plot.canvas.width() == plot.width() > 100, timeout=3000)  # laid out
    ruler.zoom_by(3.0, ruler._x(10))
    start, end = ruler.visible_range()
    assert ruler.zoomed and end - start == pytest.approx(40 / 3)
    assert plot.axes.get_xlim() == pytest.approx((3.0 * start / 40, 3.0 * end / 40))
    plot.canvas.draw()
    ratio = plot.canvas.device_pixel_ratio
    plot_left, ruler_left = plot.canvas.mapTo(w, QPoint(0, 0)).x(), ruler.mapTo(w, QPoint(0, 0)).x()
    for frame in (start + 0.5, (start + end) / 2, end - 0.5):
        x_plot = plot_left + plot.axes.transData.transform((3.0 * frame / 40, 0))[0] / ratio
        assert x_plot == pytest.approx(ruler_left + ruler._x(frame), abs=1.5)  # a time at the same x in both
    w.timeline.scroll_bar.setValue(w.timeline.scroll_bar.maximum())  # scrolled to the end: the plot follows
    assert plot.axes.get_xlim() == pytest.approx((3.0 - 3.0 / 3, 3.0))
    w.timeline.ruler.set_frames(41)  # a new morph's frames: the view is given again
    assert plot.axes.get_xlim() == pytest.approx((2.0, 3.0))
    ruler.fit()
    assert plot.axes.get_xlim() == pytest.approx((0.0, 3.0))


@pytest.mark.slow  # a morph is fitted (about 1.5 s)
def test_with_a_morph_the_zoomed_plot_and_ruler_agree(qtbot, make_window, wait_for_frames):
    """The frames' times of a real morph (explicit count: evenly spaced)."""
    w = make_window(frames=25, n_samples=48)
    w.files.add_images(sample_keyframe_paths()[:2])
    wait_for_frames(w)
    qtbot.waitUntil(lambda: w.speed_plot.built and len(w.speed_plot.times) == 16, timeout=20000)
    ruler, session = w.timeline.ruler, w.session
    ruler.set_view(6.0, 8.0)
    expected = (session.position_time(6.0), session.position_time(14.0))
    assert w.speed_plot.axes.get_xlim() == pytest.approx(expected)
    assert expected == pytest.approx((session.frame_time(6), session.frame_time(14)))
