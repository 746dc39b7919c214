"""``export()``: a morph to the format its path asks for; the inputs checked once, then handed to that format's
writer."""

from __future__ import annotations

import os
from pathlib import Path

from numpy.typing import ArrayLike

from ..boundary_layout import BoundaryLayout
from ..limits import DEFAULT_LIMITS
from ..options import DEFAULT_VIDEO_QUALITY
from ..render.style import RenderStyle
from ._common import ProgressFn, StopFn
from .checked import Painter, check_export
from .compat import check_compatible
from .memory import check_export_memory
from .registry import format_entry_for_path
from .stream import FrameOutlines


def export(
    path: os.PathLike[str] | str,
    outlines: ArrayLike | FrameOutlines,
    *,
    times: ArrayLike | None = None,
    size: tuple[int, int],
    fps: float = 24.0,
    style: RenderStyle = RenderStyle(),
    loop: int = 0,
    ping_pong: bool = False,
    frames: tuple[int, int] | None = None,
    svg_mode: str = "animated",
    quality: int = DEFAULT_VIDEO_QUALITY,
    painter: Painter | None = None,
    progress: ProgressFn = None,
    should_stop: StopFn = None,
    memory_limit: int = DEFAULT_LIMITS.export_bytes,
    layout: BoundaryLayout | None = None,
) -> Path:
    """Export a morph, in the format the path's extension picks.

    The arguments are checked here, once; the format's writer (from
    :data:`~shapes_core.export.registry.EXPORT_FORMATS`) trusts them.

    Parameters
    ----------
    path : str or PathLike
        ``.gif``, ``.apng``, ``.webp``, ``.mp4`` (H.264), ``.webm`` (VP9), ``.svg``, ``.json``, ``.npz``, or a
        folder (an existing one, or a path without extension) for a PNG sequence ``frame-0001.png``, ... With
        ``svg_mode='per-frame'``, ``x.svg`` writes the folder ``x`` with ``frame-0001.svg``, ...
    outlines : array_like of shape (F, N, 2), or FrameOutlines
        One closed polygon per frame, output-pixel coordinates: an array, or outlines computed in chunks as
        the writer reads them (:class:`~shapes_core.export.stream.FrameOutlines`), so that no more than a
        chunk of them is in memory.
    times : array_like of shape (F,), optional
        Morph time of each frame, stored by JSON/NPZ. Default ``arange(F) / fps``.
    size : tuple of int
        Output ``(W, H)`` in pixels.
    fps : float, optional
        Frames per second. Default 24.
    style : RenderStyle, optional
        Colours, outline, background (None = transparent where the format allows it).
    loop : int, optional
        Number of times the animation plays, 0 = forever (GIF and animated SVG). Default 0.
    ping_pong : bool, optional
        Append the frames in reverse without repeating the ends (0 1 2 3 -> 0 1 2 3 2 1), so that a loop goes
        back and forth. Applied after ``frames``.
    frames : tuple of int, optional
        ``(start, stop)``: export frames ``start <= k < stop`` only (Python slice convention).
    svg_mode : {'animated', 'per-frame'}, optional
        One SMIL-animated SVG, or a folder of one SVG per frame.
    quality : int, optional
        Video quality 1..100, higher is better (MP4 and WebM; :func:`shapes_core.export.video.crf`).
        Default :data:`shapes_core.options.DEFAULT_VIDEO_QUALITY`.
    painter : callable, optional
        ``painter(index, outline)`` draws the RGBA frame of frame ``index`` (among the frames given) of its
        outline instead of rendering the outline with ``style`` (the picture morph:
        :class:`shapes_core.render.texture.KeyframePictures`). Raster formats only.
    progress : callable (float) -> None, optional
        Called with the fraction done.
    should_stop : callable () -> bool, optional
        Polled during the export; returning True raises :class:`Cancelled` and leaves nothing behind.
    memory_limit : int, optional
        Most bytes the export may need (:mod:`.memory`); default :attr:`shapes_core.limits.Limits.export_bytes`.
    layout : BoundaryLayout, optional
        Frames of several boundaries (parts and holes) one after another: which points are which
        (:mod:`shapes_core.boundary_layout`; a :class:`FrameOutlines` brings its own). They fill together by
        ``style.fill_rule``, become one SVG path of subpaths, and JSON/NPZ files of layout version 2.

    Returns
    -------
    pathlib.Path
        What was written (a file, or the folder of a sequence).

    Raises
    ------
    InvalidInputError
        On bad arguments, or a frame rate the format cannot play (:mod:`.compat`).
    ExportError
        On an unsupported extension, a picture fill in a format of outlines (:mod:`.compat`), an export that
        would need more memory than :attr:`shapes_core.limits.Limits.export_bytes` (:mod:`.memory`), or a
        failed write (an existing target is then left untouched).
    Cancelled
        When ``should_stop()`` returns True.
    """
    fmt = format_entry_for_path(path, svg_mode)
    if painter is not None:
        check_compatible(fmt, path, fps=0.0, picture=True)
    checked = check_export(
        outlines,
        times=times,
        size=size,
        fps=fps,
        style=style,
        loop=loop,
        frames=frames,
        ping_pong=ping_pong,
        quality=quality,
        painter=painter,
        layout=layout,
    )
    check_compatible(fmt, path, fps=checked.fps)
    check_export_memory(fmt, checked.n_frames, checked.size, checked.n_points, memory_limit)
    target = fmt.target(Path(path))
    fmt.writer(target, checked, progress, should_stop)
    return target
