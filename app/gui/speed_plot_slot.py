"""Where the window's speed plot goes, until it is built: matplotlib is imported in the background.

matplotlib takes about half a second to import (its Qt backend, the figure and the text machinery: 40 % of
the window's imports, more on a busy machine), and the speed plot is the last thing a morph shows (its curve
comes after every frame). So the window does not import it: a :class:`SpeedPlotSlot` stands where the plot
will be, with the plot's own placeholder text, and when the first speed curve arrives (the first
:meth:`SpeedPlotSlot.set_data` with one: after the morph's frames, so that the import does not slow the first
frame) a background job imports :mod:`app.gui.speed_plot`; the
:class:`~app.gui.speed_plot.SpeedPlot` is then built on the GUI thread and given what the slot was told
meanwhile. :meth:`SpeedPlotSlot.build` builds it at once (importing on the GUI thread if need be).

Once built, the slot is a thin frame around the plot: its attributes (``canvas``, ``axes``, ``times`` ...)
are the plot's.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

import numpy as np
from PySide6.QtCore import QThreadPool, Signal
from PySide6.QtWidgets import QLabel, QSizePolicy, QVBoxLayout, QWidget

from .workers import JobSlot

if TYPE_CHECKING:
    from .speed_plot import SpeedPlot

#: what the plot shows before a morph (:meth:`app.gui.speed_plot.SpeedPlot._build_empty` says the same)
PLACEHOLDER = "shape-space speed appears here"


class SpeedPlotSlot(QWidget):
    """Stands for a :class:`~app.gui.speed_plot.SpeedPlot` (same methods, same ``timeRequested`` signal) and
    builds it when the first morph is shown, matplotlib imported on ``pool`` meanwhile.

    Parameters
    ----------
    pool : QThreadPool
        Where matplotlib is imported.
    """

    timeRequested = Signal(float)

    def __init__(self, pool: QThreadPool, parent: QWidget | None = None):
        super().__init__(parent)
        self.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Expanding)
        self.setMinimumHeight(110)  # as the plot's canvas
        self._layout = QVBoxLayout(self)
        self._layout.setContentsMargins(0, 0, 0, 0)
        self._placeholder = QLabel(PLACEHOLDER)
        self._placeholder.setStyleSheet("color: grey; font-size: 8pt; background: white")
        self._placeholder.setMinimumHeight(110)
        self._layout.addWidget(self._placeholder)
        self.plot: SpeedPlot | None = None  # once built
        self._loader = JobSlot(pool, "speed plot")
        self._margins: tuple[int, int] | None = None
        self._data: tuple | None = None  # the last set_data arguments
        self._time: float | None = None
        self._view: tuple[float, float] | None = None
        self._flush = False

    # ------------------------------------------------------------------------------------------ building
    @property
    def built(self) -> bool:
        """Whether the plot exists."""
        return self.plot is not None

    def load(self) -> None:
        """Import matplotlib in the background, then build the plot (nothing when under way or built)."""
        if self.plot is None and not self._loader.busy:
            self._loader.start(
                lambda ctx: importlib.import_module("app.gui.speed_plot"),
                on_result=lambda module: self.build(),
                on_error=lambda message: self.build(),  # built here then, where the error shows
            )

    def build(self) -> SpeedPlot:
        """The plot, built now if it is not (given the margins, data, playhead and flush it was told)."""
        if self.plot is None:
            from .speed_plot import SpeedPlot

            plot = SpeedPlot(self)
            plot.timeRequested.connect(self.timeRequested)
            self._layout.removeWidget(self._placeholder)
            self._placeholder.deleteLater()
            self._layout.addWidget(plot)
            self.plot = plot
            if self._margins is not None:
                plot.set_axis_margins(*self._margins)
            plot.set_view(self._view)
            if self._data is not None:
                plot.set_data(*self._data)
            plot.set_time(self._time)
            if self._flush:
                plot.flush()
        return self.plot

    def wait(self, timeout_s: float = 10.0) -> bool:
        """Block until the background import ended (for shutdown)."""
        return self._loader.wait(timeout_s)

    def __getattr__(self, name):
        # the plot's attributes (canvas, axes, figure ...) once it is built
        plot = self.__dict__.get("plot") if name != "plot" else None
        if plot is None:
            raise AttributeError(f"{type(self).__name__} has no {name!r} (the speed plot is not built yet)")
        return getattr(plot, name)

    # ------------------------------------------------------------------------------------------ SpeedPlot's API
    @property
    def times(self) -> np.ndarray:
        """The times of the curve's samples (none before the plot is built)."""
        return np.zeros(0) if self.plot is None else self.plot.times

    @property
    def speed(self) -> np.ndarray:
        """The curve's speeds (none before the plot is built)."""
        return np.zeros(0) if self.plot is None else self.plot.speed

    def set_axis_margins(self, left: int, right: int) -> None:
        """See :meth:`app.gui.speed_plot.SpeedPlot.set_axis_margins`."""
        self._margins = (int(left), int(right))
        if self.plot is not None:
            self.plot.set_axis_margins(left, right)

    def set_data(self, times, speed, key_times, key_names, span=None) -> None:
        """See :meth:`app.gui.speed_plot.SpeedPlot.set_data`; the first call with a curve loads the plot (not
        the empty one a new morph starts with: the import would compete with its first frames)."""
        self._data, self._flush = (times, speed, list(key_times), list(key_names), span), False
        if self.plot is not None:
            self.plot.set_data(times, speed, key_times, key_names, span)
        elif times is not None:
            self.load()

    def set_view(self, view: tuple[float, float] | None) -> None:
        """See :meth:`app.gui.speed_plot.SpeedPlot.set_view`."""
        self._view = None if view is None else (float(view[0]), float(view[1]))
        if self.plot is not None:
            self.plot.set_view(view)

    def set_time(self, t: float | None) -> None:
        """See :meth:`app.gui.speed_plot.SpeedPlot.set_time`."""
        self._time = t
        if self.plot is not None:
            self.plot.set_time(t)

    def flush(self) -> None:
        """See :meth:`app.gui.speed_plot.SpeedPlot.flush`."""
        self._flush = True
        if self.plot is not None:
            self.plot.flush()

    def playhead_time(self) -> float | None:
        """See :meth:`app.gui.speed_plot.SpeedPlot.playhead_time` (None before the plot is built)."""
        return None if self.plot is None else self.plot.playhead_time()
