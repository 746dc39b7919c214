"""Argument checks, and :class:`CheckedExport`: what an export writes, checked once where the export begins.

:func:`check_export` (called by :func:`shapes_core.export.export`) and the public ``write_*`` functions check
their arguments and build a :class:`CheckedExport`; the writers behind them (the registry's ``writer``
functions) trust it and check nothing again.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from ..boundary_layout import BoundaryLayout
from ..cancel import StopFn, check_stop
from ..errors import InvalidInputError
from ..options import BOUNDS, DEFAULT_VIDEO_QUALITY
from ..render.raster import rasterize
from ..render.style import RenderStyle, validate_style
from ..render.validate import validate_size
from .stream import FrameOutlines, as_frame_outlines

#: ``painter(index, outline)``: the RGBA frame (H, W, 4) uint8 of frame ``index`` (among the frames given), whose
#: outline in output pixels is ``outline`` (N, 2)
Painter = Callable[[int, np.ndarray], np.ndarray]


@dataclass(frozen=True, eq=False)
class CheckedExport:
    """Export inputs that passed the checks; writers use them as they are.

    Attributes
    ----------
    outlines : FrameOutlines
        The outlines of the frames given, (F0, N, 2) in output pixels, N >= 3, computed as they are read
        (:mod:`.stream`); :attr:`source` says which are written, in which order.
    size : tuple of int
        ``(W, H)``, positive.
    style : RenderStyle
    fps : float
        Finite, > 0.
    loop : int
        Number of plays, >= 0 (0 = forever).
    times : ndarray of shape (F,), or None
        Morph time of each frame written; None where the writer does not store times.
    quality : int
        Video quality 1..100 (``BOUNDS["quality"]``; the H.264 and VP9 writers).
    painter : callable or None
        ``painter(index, outline)`` draws frame ``index`` (among the frames given) of that outline, instead
        of the outlines being rendered with ``style`` (the picture morph, :mod:`shapes_core.render.texture`).
    source : ndarray of int, shape (F,)
        For each frame written, its index among the frames given (frame range and ping-pong applied).
    """

    outlines: FrameOutlines
    size: tuple[int, int]
    style: RenderStyle = field(default_factory=RenderStyle)
    fps: float = 24.0
    loop: int = 0
    times: np.ndarray | None = None
    quality: int = DEFAULT_VIDEO_QUALITY
    painter: Painter | None = None
    source: np.ndarray = field(default_factory=lambda: np.zeros(0, np.intp))

    @property
    def n_frames(self) -> int:
        """Frames written (F)."""
        return int(self.source.shape[0])

    @property
    def n_points(self) -> int:
        """Points of every outline (N)."""
        return self.outlines.n_points

    @property
    def layout(self) -> BoundaryLayout | None:
        """Which points of a frame are which boundary (parts and holes), or None for one outline a frame."""
        return self.outlines.layout

    def shapes(self, outline: np.ndarray) -> np.ndarray | list[np.ndarray]:
        """A frame's points as the rasteriser fills them: the outline, or its boundaries."""
        layout = self.outlines.layout
        return outline if layout is None else layout.split(outline)

    def _read(self, step: int) -> Iterator[np.ndarray]:
        """The outlines of every ``step``-th frame: every frame as it is written, or, with ``step`` > 1, a
        sample of them (:meth:`~shapes_core.export.stream.FrameOutlines.sample`: only those frames computed)."""
        indices = self.source[::step]
        return self.outlines.iter(indices) if step == 1 else self.outlines.sample(indices)

    def outline_frames(self, should_stop: StopFn = None, step: int = 1) -> Iterator[np.ndarray]:
        """The outline (N, 2) of every ``step``-th frame to write, one at a time (computed as it is read);
        ``should_stop`` is polled before each. With ``step`` > 1 a sample (:meth:`_read`)."""
        for outline in self._read(step):
            check_stop(should_stop, "export cancelled")
            yield outline

    def frames(self, should_stop: StopFn = None, step: int = 1) -> Iterator[np.ndarray]:
        """Every ``step``-th frame to write, as straight RGBA uint8 (H, W, 4), one at a time (with ``step`` > 1
        a sample, :meth:`_read`)."""
        outlines = self._read(step)
        if self.painter is None:
            for outline in outlines:
                check_stop(should_stop, "rendering cancelled")
                yield rasterize(self.shapes(outline), self.size, self.style)
            return
        for k, outline in zip(self.source[::step].tolist(), outlines):
            check_stop(should_stop, "export cancelled")
            yield self.painter(k, outline)


def validate_fps(fps: float) -> float:
    """``fps`` as a float, or :class:`InvalidInputError` unless it is a finite number > 0."""
    if isinstance(fps, bool) or not isinstance(fps, (int, float, np.number)) or not (np.isfinite(fps) and fps > 0):
        raise InvalidInputError(f"fps must be a finite number > 0; got {fps!r}")
    return float(fps)


def validate_loop(loop: int) -> int:
    """``loop`` as an int, or :class:`InvalidInputError` unless it is an integer >= 0."""
    if isinstance(loop, bool) or not isinstance(loop, (int, np.integer)) or loop < 0:
        raise InvalidInputError(f"loop must be an integer >= 0 (0 = forever); got {loop!r}")
    return int(loop)


def validate_times(times: ArrayLike | None, n_frames: int, fps: float) -> np.ndarray:
    """``n_frames`` finite frame times as floats; None gives ``arange(n_frames) / fps``."""
    if times is None:
        return np.arange(n_frames) / fps
    arr = np.asarray(times, dtype=float)
    if arr.shape != (n_frames,) or not np.all(np.isfinite(arr)):
        raise InvalidInputError(f"times must be {n_frames} finite numbers (one per frame); got shape {arr.shape}")
    return arr


def _frame_range(frames: tuple[int, int], n_frames: int) -> tuple[int, int]:
    try:
        start, stop = (int(v) for v in frames)
    except (TypeError, ValueError):
        raise InvalidInputError(f"frames must be (start, stop); got {frames!r}") from None
    if not 0 <= start < stop <= n_frames:
        raise InvalidInputError(
            f"frames must satisfy 0 <= start < stop <= {n_frames} (the frame count); got {frames!r}"
        )
    return start, stop


def check_writer_args(
    outlines: ArrayLike | FrameOutlines,
    size: tuple[int, int],
    *,
    fps: float = 24.0,
    style: RenderStyle | None = None,
    loop: int = 0,
    times: ArrayLike | None = None,
    layout: BoundaryLayout | None = None,
) -> CheckedExport:
    """:func:`check_export` for a public ``write_*`` function: every frame, in order (no range, no ping-pong)."""
    return check_export(
        outlines, times=times, size=size, fps=fps, style=style, loop=loop, frames=None, ping_pong=False, layout=layout
    )


def check_export(
    outlines: ArrayLike | FrameOutlines,
    *,
    times: ArrayLike | None,
    size: tuple[int, int],
    fps: float,
    style: RenderStyle | None,
    loop: int,
    frames: tuple[int, int] | None,
    ping_pong: bool,
    quality: int = DEFAULT_VIDEO_QUALITY,
    painter: Painter | None = None,
    layout: BoundaryLayout | None = None,
) -> CheckedExport:
    """Check the arguments of :func:`shapes_core.export.export` and select the frames to write.

    The frame range ``frames`` (``(start, stop)``, slice convention) is applied first, then ping-pong (the
    frames in reverse without repeating the ends are appended, to ``times`` too): to the frame times and the
    indices of the frames to write (:attr:`CheckedExport.source`), not to the outlines, which are computed as
    the writer reads them. An array of outlines is checked here; a :class:`FrameOutlines` checks each chunk
    as it is computed.

    Returns
    -------
    CheckedExport

    Raises
    ------
    InvalidInputError
        On any bad argument.
    """
    stream = as_frame_outlines(outlines, layout)
    fps = validate_fps(fps)
    size = validate_size(size)
    style = validate_style(style)
    loop = validate_loop(loop)
    quality = int(BOUNDS["quality"].check(quality, "quality"))
    all_times = validate_times(times, stream.n_frames, fps)
    source = np.arange(stream.n_frames)
    if frames is not None:
        start, stop = _frame_range(frames, stream.n_frames)
        all_times, source = all_times[start:stop], source[start:stop]
    if ping_pong and source.shape[0] > 2:
        all_times = np.concatenate([all_times, all_times[-2:0:-1]])
        source = np.concatenate([source, source[-2:0:-1]])
    return CheckedExport(
        outlines=stream,
        size=size,
        style=style,
        fps=fps,
        loop=loop,
        times=all_times,
        quality=quality,
        painter=painter,
        source=source,
    )
