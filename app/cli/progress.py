"""The command line's progress bar on stderr (``--quiet`` silences it)."""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from typing import TextIO


class ProgressBar:
    """Progress on stderr: a redrawn bar on a terminal; otherwise (a log, a pipe) a line every ``period``
    seconds while a stage runs and one when it ends, so a long job is never silent for minutes.

    ``quiet`` silences it. :meth:`stage` starts a named stage; calling the object reports a fraction.

    Parameters
    ----------
    quiet : bool
        Print nothing.
    stream : text stream, optional
        Where to print (default ``sys.stderr`` as it is when the bar is made).
    width : int
        Characters of the redrawn bar.
    period : float
        Seconds between two lines in a log.
    clock : callable () -> float
        The time in seconds (a test's fake clock).
    """

    def __init__(
        self,
        quiet: bool = False,
        stream: TextIO | None = None,
        width: int = 30,
        period: float = 5.0,
        clock: Callable[[], float] = time.monotonic,
    ):
        self.quiet = quiet
        self.stream = stream or sys.stderr
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.width = width
        self.period, self.clock = period, clock
        self.label = ""
        self._last = -1.0
        self._printed = clock()

    def stage(self, label: str) -> None:
        """Finish the current stage and start a new one."""
        self._finish()
        self.label = label
        self._last = -1.0
        self._printed = self.clock()
        self(0.0)

    def __call__(self, fraction: float) -> None:
        if self.quiet or not self.label:
            return
        fraction = min(max(float(fraction), 0.0), 1.0)
        if fraction - self._last < 0.01 and fraction < 1.0:
            return
        self._last = fraction
        if self.tty:
            filled = int(round(fraction * self.width))
            self.stream.write(f"\r{self.label:<22} [{'#' * filled}{'.' * (self.width - filled)}] {fraction:4.0%}")
            self.stream.flush()
        elif fraction < 1.0 and self.clock() - self._printed >= self.period:
            self._printed = self.clock()
            self.stream.write(f"{self.label}: {fraction:.0%}\n")
            self.stream.flush()

    def _finish(self) -> None:
        if self.quiet or not self.label:
            return
        if self.tty:
            self.stream.write("\n")
        elif self._last >= 1.0:
            self.stream.write(f"{self.label}: 100%\n")
        self.stream.flush()
        self.label = ""

    def done(self) -> None:
        """End the last stage (also after an error, so the error message starts on its own line)."""
        self._finish()


__all__ = ["ProgressBar"]
