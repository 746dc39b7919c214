"""The speed plot: shape-space speed of the morph's path against time, with the playhead and keyframe ticks.

A C1 path has no jumps in speed at the keyframes (the seed paper's Figs. 2 and 5), which this plot shows at a
glance. matplotlib is embedded with ``FigureCanvasQTAgg``. Moving the playhead blits one animated line over a
saved background (a full redraw costs ~35 ms, too much at 24 fps during playback).

While the curve fills in, chunk by chunk, the axes are built once per morph: each chunk only replaces the
line's data (and the y limits when they change), and full redraws are throttled to one per
:data:`REDRAW_INTERVAL_MS`, the last one always coming, so the GUI thread is never held for a redraw per chunk.

The axes keep fixed pixel margins (:meth:`SpeedPlot.set_axis_margins`): the window gives it the timeline
ruler's, so that a time sits at the same x in the plot and on the ruler below it; when the ruler is zoomed in,
the window gives the plot the ruler's range of time (:meth:`SpeedPlot.set_view`), which it keeps for the next
morph's curve too.
"""

from __future__ import annotations

import time

import numpy as np
from matplotlib.backends.backend_qtagg import FigureCanvasQTAgg
from matplotlib.figure import Figure
from PySide6.QtCore import QTimer, Signal
from PySide6.QtWidgets import QSizePolicy, QVBoxLayout, QWidget

#: At most one full redraw of the figure per this many milliseconds while data arrives.
REDRAW_INTERVAL_MS = 200


class SpeedPlot(QWidget):
    """Speed against time with a playhead line; :meth:`set_data` once per morph, :meth:`set_time` per frame.

    A click or a drag in the plot asks for that time: ``timeRequested(float)``.
    """

    timeRequested = Signal(float)

    def __init__(self, parent=None):
        super().__init__(parent)
        self.figure = Figure(figsize=(4, 1.6), dpi=90)
        self.canvas = FigureCanvasQTAgg(self.figure)
        self.canvas.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Expanding)
        self.canvas.setMinimumHeight(110)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(self.canvas)
        self.axes = self.figure.add_subplot(1, 1, 1)
        self._curve = None
        self._playhead = None
        self.times = np.zeros(0)
        self.speed = np.zeros(0)
        self._background = None
        self._shown = None  # (key times, names, span) the axes were built for; "empty" when cleared
        self._span: tuple[float, float] | None = None  # the whole time axis
        self._view: tuple[float, float] | None = None  # the part shown (the zoomed ruler's), None: all
        self._labels: list = []  # (time, annotation) of the keyframe names
        self._last_draw = -float("inf")  # time.monotonic() of the last full draw
        self._redraw_timer = QTimer(self, singleShot=True)
        self._redraw_timer.timeout.connect(self.canvas.draw_idle)
        self.margins = (44, 16)  # left, right in pixels; bottom and top are fixed below
        self.canvas.mpl_connect("draw_event", self._on_draw)
        self.canvas.mpl_connect("button_press_event", self._on_mouse)
        self.canvas.mpl_connect("motion_notify_event", self._on_mouse)
        self.canvas.mpl_connect("resize_event", lambda event: self._apply_margins())
        self.set_data(None, None, [], [])

    def _on_mouse(self, event) -> None:
        if event.inaxes is self.axes and event.xdata is not None and event.button == 1 and self.times.size:
            self.timeRequested.emit(float(event.xdata))

    def set_axis_margins(self, left: int, right: int) -> None:
        """Pixels between the widget's edges and the ends of the time axis."""
        self.margins = (int(left), int(right))
        self._apply_margins()
        self.canvas.draw_idle()

    def _apply_margins(self):
        w, h = max(1, self.canvas.width()), max(1, self.canvas.height())
        left, right = self.margins
        self.figure.subplots_adjust(
            left=min(0.45, left / w), right=max(0.55, 1 - right / w), bottom=min(0.45, 34 / h), top=max(0.55, 1 - 6 / h)
        )

    def set_data(self, times, speed, key_times, key_names, span=None) -> None:
        """Plot ``speed`` (F,) at ``times`` (F,), with vertical ticks at ``key_times``; None clears.

        ``span`` is the time axis's range (default the first and last of ``times``). Called again with the same
        keyframes and span (the next chunk of samples), it only replaces the curve's data.
        """
        if times is None or speed is None or len(times) == 0:
            self.times, self.speed = np.zeros(0), np.zeros(0)
            if self._shown != "empty":
                self._build_empty()
            return
        self.times, self.speed = np.asarray(times, float), np.asarray(speed, float)
        t0, t1 = (self.times[0], self.times[-1]) if span is None else span
        shown = (tuple(float(t) for t in key_times), tuple(key_names), None if span is None else tuple(span))
        if self._curve is not None and shown == self._shown:
            self._curve.set_data(self.times, self.speed)
            if span is None:
                self._span = (float(t0), float(t1))
                self._apply_view()
            ylim = self._ylim()
            if ylim != tuple(self.axes.get_ylim()):
                self.axes.set_ylim(*ylim)
            self._request_draw()
            return
        ax = self._clear_axes()
        (self._curve,) = ax.plot(self.times, self.speed, color="#1f4e9c", lw=1.6)
        for t, name in zip(key_times, list(key_names) + [""] * len(key_times)):
            ax.axvline(t, color="#e0a000", lw=1, ls="--")
            at_end = t >= t1 - 1e-9 * max(1.0, abs(t1 - t0))  # no room on the right: label on the left
            label = ax.annotate(
                name,
                (t, 1),
                xycoords=("data", "axes fraction"),
                fontsize=7,
                color="#806000",
                xytext=(-2 if at_end else 2, -2),
                textcoords="offset points",
                va="top",
                ha="right" if at_end else "left",
            )
            self._labels.append((float(t), label))
        ax.set_ylim(*self._ylim())
        self._span = (float(t0), float(t1))
        self._apply_view()
        self._playhead = ax.axvline(self.times[0], color="#dc2828", lw=1.5, animated=True)
        self._shown = shown
        self._request_draw()

    def set_view(self, view: tuple[float, float] | None) -> None:
        """Show times ``view`` = (first, last) of the time axis (the zoomed ruler's range), or None: all of it.

        Kept for the next curves (a new morph) until changed.
        """
        view = None if view is None else (float(view[0]), float(view[1]))
        if view == self._view:
            return
        self._view = view
        if self._apply_view():
            self.canvas.draw_idle()

    def visible_times(self) -> tuple[float, float]:
        """The times at the ends of the time axis as shown."""
        lo, hi = self.axes.get_xlim()
        return float(lo), float(hi)

    def _apply_view(self) -> bool:
        """Set the time axis's limits to the view (or the whole span); True when there is a curve to show."""
        if self._curve is None or self._span is None:
            return False
        lo, hi = self._span if self._view is None or self._view[1] <= self._view[0] else self._view
        self.axes.set_xlim(lo, hi)
        for t, label in self._labels:  # the names of the keyframes out of view would be drawn in the margins
            label.set_visible(lo - 1e-9 * max(1.0, abs(hi)) <= t <= hi + 1e-9 * max(1.0, abs(hi)))
        return True

    def _ylim(self) -> tuple[float, float]:
        top = float(np.nanmax(self.speed)) if np.isfinite(self.speed).any() else 1.0
        return 0.0, (top * 1.15 if top > 0 else 1.0)

    def _clear_axes(self):
        ax = self.axes
        ax.clear()
        ax.set_xlabel("time", fontsize=8)
        ax.set_ylabel("speed", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(True, alpha=0.3)
        self._curve = self._playhead = None
        self._background = None
        self._labels = []
        return ax

    def _build_empty(self):
        ax = self._clear_axes()
        ax.text(
            0.5,
            0.5,
            "shape-space speed appears here",
            ha="center",
            va="center",
            transform=ax.transAxes,
            fontsize=8,
            color="0.5",
        )
        self._shown = "empty"
        self._request_draw()

    def _request_draw(self) -> None:
        """A full redraw soon: now if the last one is :data:`REDRAW_INTERVAL_MS` old, else when it will be."""
        if self._redraw_timer.isActive():
            return  # the pending redraw will show this change too
        wait_ms = REDRAW_INTERVAL_MS - 1000 * (time.monotonic() - self._last_draw)
        if wait_ms <= 0:
            self.canvas.draw_idle()
        else:
            self._redraw_timer.start(int(wait_ms) + 1)

    def flush(self) -> None:
        """Redraw now what the data says (when the last chunk has arrived)."""
        self._redraw_timer.stop()
        self.canvas.draw_idle()

    def _on_draw(self, event):
        """After a full draw: keep the background without the playhead, then draw the playhead on it."""
        self._last_draw = time.monotonic()
        self._background = self.canvas.copy_from_bbox(self.figure.bbox)
        if self._playhead is not None:
            self.axes.draw_artist(self._playhead)

    def set_time(self, t: float | None) -> None:
        """Move the playhead to time ``t`` (blitted when the background is known)."""
        if self._playhead is None or t is None:
            return
        self._playhead.set_xdata([t, t])
        if self._background is None:
            self._request_draw()
            return
        self.canvas.restore_region(self._background)
        self.axes.draw_artist(self._playhead)
        self.canvas.blit(self.figure.bbox)

    def playhead_time(self) -> float | None:
        """Where the playhead line is (for tests)."""
        return None if self._playhead is None else float(self._playhead.get_xdata()[0])
