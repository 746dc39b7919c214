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

from ..cancel import StopFn, check_stop
from ..errors import InvalidInputError
from ..options import BOUNDS, DEFAULT_VIDEO_QUALITY
from ..render.frames import iter_checked_frames
from ..render.style import RenderStyle, validate_style
from ..render.validate import validate_outlines, validate_size

#: ``painter(indices)``: the RGBA frames (H, W, 4) uint8 of those frame indices, one at a time
Painter = Callable[[np.ndarray], Iterator[np.ndarray]]


@dataclass(frozen=True, eq=False)
class CheckedExport:
    """Export inputs that passed the checks; writers use them as they are.

    Attributes
    ----------
    outlines : ndarray of shape (F, N, 2)
        float64, finite, N >= 3: the frames to write (frame range and ping-pong already applied).
    size : tuple of int
        ``(W, H)``, positive.
    style : RenderStyle
    fps : float
        Finite, > 0.
    loop : int
        Number of plays, >= 0 (0 = forever).
    times : ndarray of shape (F,), or None
        Morph time of each frame; None where the writer does not store times.
    quality : int
        Video quality 1..100 (``BOUNDS["quality"]``; the H.264 and VP9 writers).
    painter : callable or None
        ``painter(indices)`` yields the RGBA frames of the given original frame indices, drawn by someone
        else (the picture morph, :mod:`shapes_core.render.texture`); None: the outlines are rendered with ``style``.
    source : ndarray of int, shape (F,), or None
        For each frame written, its index among the frames given (frame range and ping-pong applied).
    """

    outlines: np.ndarray
    size: tuple[int, int]
    style: RenderStyle = field(default_factory=RenderStyle)
    fps: float = 24.0
    loop: int = 0
    times: np.ndarray | None = None
    quality: int = DEFAULT_VIDEO_QUALITY
    painter: Painter | None = None
    source: np.ndarray | None = None

    def frames(self, should_stop: StopFn = None, step: int = 1) -> Iterator[np.ndarray]:
        """Every ``step``-th frame to write, as straight RGBA uint8 (H, W, 4), one at a time."""
        if self.painter is None:
            yield from iter_checked_frames(self.outlines[::step], self.size, self.style, should_stop)
            return
        source = np.arange(self.outlines.shape[0]) if self.source is None else self.source
        for frame in self.painter(source[::step]):
            check_stop(should_stop, "export cancelled")
            yield frame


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
    outlines: ArrayLike,
    size: tuple[int, int],
    *,
    fps: float = 24.0,
    style: RenderStyle | None = None,
    loop: int = 0,
    times: ArrayLike | None = None,
) -> CheckedExport:
    """:func:`check_export` for a public ``write_*`` function: every frame, in order (no range, no ping-pong)."""
    return check_export(outlines, times=times, size=size, fps=fps, style=style, loop=loop, frames=None, ping_pong=False)


def check_export(
    outlines: ArrayLike,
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
) -> CheckedExport:
    """Check the arguments of :func:`shapes_core.export.export` and select the frames to write.

    The frame range ``frames`` (``(start, stop)``, slice convention) is applied first, then ping-pong (the
    frames in reverse without repeating the ends are appended, to ``times`` too).

    Returns
    -------
    CheckedExport

    Raises
    ------
    InvalidInputError
        On any bad argument.
    """
    arr = validate_outlines(outlines)
    fps = validate_fps(fps)
    size = validate_size(size)
    style = validate_style(style)
    loop = validate_loop(loop)
    quality = int(BOUNDS["quality"].check(quality, "quality"))
    all_times = validate_times(times, arr.shape[0], fps)
    source = np.arange(arr.shape[0])
    if frames is not None:
        start, stop = _frame_range(frames, arr.shape[0])
        arr, all_times, source = arr[start:stop], all_times[start:stop], source[start:stop]
    if ping_pong and arr.shape[0] > 2:
        arr = np.concatenate([arr, arr[-2:0:-1]])
        all_times = np.concatenate([all_times, all_times[-2:0:-1]])
        source = np.concatenate([source, source[-2:0:-1]])
    return CheckedExport(
        outlines=arr,
        size=size,
        style=style,
        fps=fps,
        loop=loop,
        times=all_times,
        quality=quality,
        painter=painter,
        source=source,
    )
