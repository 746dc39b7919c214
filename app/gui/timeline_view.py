"""The timeline's visible range of frames: zoom about a point, scroll, follow the playhead, and the frame ticks
that fit the zoom.

:class:`TimeAxis` maps (fractional) frames to pixels for the ruler: the whole timeline (frames 0 .. F-1 over
the ruler's width) or, zoomed in, a window ``[start, start + span]`` of it, from the whole range down to
:data:`MIN_SPAN` frames across. It is plain Python (no Qt): :class:`app.gui.timeline.TimelineRuler` draws and
hit-tests with it, and the speed plot above shows the same range of time (the window converts it).
"""

from __future__ import annotations

import math
from collections.abc import Iterator

#: The narrowest zoom: this many frames across the ruler (or the whole timeline when it is shorter).
MIN_SPAN = 8.0
#: Where a page turn leaves the playhead, as a fraction of the span from the left (from the right for a step
#: back): :meth:`TimeAxis.follow`.
PAGE_MARGIN = 0.05


class TimeAxis:
    """The frames shown between pixels ``left`` and ``right``: ``[start, start + span]`` of ``0 .. n_frames - 1``.

    Not zoomed, the span is the whole timeline (``n_frames - 1``, at least 1) and ``start`` is 0.

    Parameters
    ----------
    n_frames : int
        Frames of the timeline.
    left, right : float
        Pixels of the first and the last frame shown.
    """

    def __init__(self, n_frames: int = 1, left: float = 0.0, right: float = 1.0):
        self.left, self.right = float(left), float(right)
        self.n_frames = max(1, int(n_frames))
        self.start = 0.0
        self._span: float | None = None  # None: the whole timeline

    # ------------------------------------------------------------------------------------------ state
    @property
    def full(self) -> float:
        """The whole timeline's span in frames (``n_frames - 1``, at least 1)."""
        return float(max(1, self.n_frames - 1))

    @property
    def span(self) -> float:
        """Frames across the ruler."""
        return self.full if self._span is None else self._span

    @property
    def end(self) -> float:
        """The last (fractional) frame shown."""
        return self.start + self.span

    @property
    def zoomed(self) -> bool:
        """True when less than the whole timeline shows."""
        return self._span is not None

    @property
    def min_span(self) -> float:
        """The narrowest span: :data:`MIN_SPAN` frames, or the whole timeline when it is shorter."""
        return min(MIN_SPAN, self.full)

    @property
    def px_per_frame(self) -> float:
        """Pixels from one frame to the next."""
        return max(1.0, self.right - self.left) / self.span

    def set_count(self, n_frames: int) -> None:
        """A new frame count: the zoom and the first frame shown stay where they can (clamped)."""
        self.n_frames = max(1, int(n_frames))
        self.set_view(self.start, self.span if self.zoomed else self.full)

    # ------------------------------------------------------------------------------------------ mapping
    def x(self, frame: float) -> float:
        """The pixel of (fractional) ``frame``."""
        return self.left + (self.right - self.left) * (frame - self.start) / self.span

    def position(self, x: float) -> float:
        """The (fractional, unclamped) frame at pixel ``x``: the inverse of :meth:`x`."""
        return self.start + (x - self.left) / max(1.0, self.right - self.left) * self.span

    def clamp_x(self, x: float) -> float:
        """``x`` held between the first and the last frame shown."""
        return min(max(x, self.left), self.right)

    # ------------------------------------------------------------------------------------------ changes
    def set_view(self, start: float, span: float) -> bool:
        """Show ``span`` frames from ``start`` (both clamped: the span to ``[min_span, full]``, the view inside
        the timeline). Returns whether the view changed."""
        before = (self.start, self._span)
        span = min(max(float(span), self.min_span), self.full)
        if span >= self.full - 1e-9:
            self.start, self._span = 0.0, None
        else:
            self.start, self._span = min(max(float(start), 0.0), self.full - span), span
        return (self.start, self._span) != before

    def zoom(self, factor: float, x: float | None = None) -> bool:
        """Zoom in by ``factor`` (> 1 in, < 1 out) about pixel ``x`` (default the middle): the frame under
        ``x`` stays at ``x`` unless the view reaches an end of the timeline or a zoom limit."""
        x = (self.left + self.right) / 2 if x is None else self.clamp_x(x)
        anchor = self.position(x)
        fraction = (x - self.left) / max(1.0, self.right - self.left)
        span = min(max(self.span / factor, self.min_span), self.full)
        return self.set_view(anchor - fraction * span, span)

    def scroll(self, frames: float) -> bool:
        """Move the view ``frames`` later (earlier when negative), within the timeline."""
        return self.zoomed and self.set_view(self.start + frames, self.span)

    def fit(self) -> bool:
        """Show the whole timeline."""
        return self.set_view(0.0, self.full)

    def show_range(self, first: float, last: float) -> bool:
        """Show frames ``first`` .. ``last`` with half a frame to spare on each side (centred in the narrowest
        zoom when they are fewer)."""
        span = max(last - first + 1.0, self.min_span)
        return self.set_view((first + last) / 2 - span / 2, span)

    def follow(self, frame: int, previous: int | None = None) -> bool:
        """Turn the page when ``frame`` (the playhead, coming from ``previous``) is outside the view: a step
        forward lands near the left edge, a step back near the right edge, a jump in the middle."""
        if not self.zoomed or self.start - 1e-9 <= frame <= self.end + 1e-9:
            return False
        span = self.span
        step = None if previous is None else frame - previous
        if step == 1:
            start = frame - PAGE_MARGIN * span
        elif step == -1:
            start = frame - (1 - PAGE_MARGIN) * span
        else:
            start = frame - span / 2
        return self.set_view(start, span)


def nice_steps() -> Iterator[int]:
    """1, 2, 5, 10, 20, 50, 100 ...: the steps between numbered ticks."""
    for power in range(0, 12):
        for m in (1, 2, 5):
            yield m * 10**power


def tick_steps(px_per_frame: float, label_px: float, min_minor_px: float = 5.0) -> tuple[int, int]:
    """Frames between numbered ticks and between small ticks, for a ruler of ``px_per_frame``.

    The numbered step is the least of :func:`nice_steps` whose ticks are at least ``label_px`` apart (the widest
    label and a gap: labels never overlap); the small step is the least divisor of it among those steps whose
    ticks are ``min_minor_px`` apart (the numbered step itself when none is).
    """
    px = max(float(px_per_frame), 1e-9)
    major = next(s for s in nice_steps() if s * px >= label_px or s >= 10**11)
    minor = next((s for s in nice_steps() if s >= major or (major % s == 0 and s * px >= min_minor_px)), major)
    return major, min(minor, major)


def numbered_frames(start: float, end: float, step: int) -> range:
    """The 1-based frame numbers that are multiples of ``step`` with their frame (number - 1) in
    ``[start, end]``."""
    first = max(step, math.ceil((start + 1) / step - 1e-9) * step)
    return range(first, math.floor(end + 1 + 1e-9) + 1, step)
