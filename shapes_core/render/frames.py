"""Outlines -> antialiased RGBA frames: one frame, every frame of a morph, or frames streamed one at a time.

Conventions
-----------
* Coordinates are output pixels, ``x`` to the right and ``y`` down, in the **SVG / Pillow ImageDraw
  convention**: pixel ``(row i, column j)`` covers the unit square ``[j, j + 1] x [i, i + 1]`` (its centre is at
  ``(j + 0.5, i + 0.5)``) and a ``W x H`` frame spans ``[0, W] x [0, H]``. This is the convention of
  :mod:`shapes_core.contours` and of SVG itself, so an outline extracted from a keyframe image renders exactly
  over it, and the SVG and JSON/NPZ exports line up with the raster ones.
* Frames are ``uint8`` arrays of shape ``(H, W, 4)`` holding **straight** (not premultiplied) RGBA.
* Shapes are filled with the **nonzero** winding rule (the SVG default), so a self-intersecting outline
  renders the same here and in the exported SVG.
* Compositing is the Porter-Duff *over* operator in sRGB space (as browsers do for SVG): background, then fill,
  then outline. With a transparent background the result is straight alpha (RGB is 0 where alpha is 0).

Frames are rasterised by Skia (:mod:`shapes_core.render.raster`), with analytic coverage; the tests and
``benchmarks/bench_render.py`` compare it with an exact-coverage reference rasteriser
(``tests/reference_raster.py``).
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
from numpy.typing import ArrayLike

from ..cancel import ProgressFn, StopFn, check_stop
from .raster import rasterize
from .style import RenderStyle, validate_style
from .validate import validate_outline, validate_outlines, validate_size


def render_frame(outline: ArrayLike, size: tuple[int, int], style: RenderStyle | None = None) -> np.ndarray:
    """Render one filled, antialiased outline.

    Parameters
    ----------
    outline : array_like of shape (N, 2)
        Closed polygon (the last point joins the first), output-pixel coordinates (pixel ``(i, j)`` covers
        ``[j, j + 1] x [i, i + 1]``, the frame spans ``[0, W] x [0, H]``), ``y`` down. It may extend beyond the
        frame (it is clipped).
    size : tuple of int
        Output ``(W, H)`` in pixels.
    style : RenderStyle, optional
        Colours, outline and background. Default ``RenderStyle()``.

    Returns
    -------
    ndarray of shape (H, W, 4), uint8
        Straight-alpha RGBA.

    Raises
    ------
    InvalidInputError
        On a bad outline, size or style.
    """
    style = validate_style(style)
    return rasterize(validate_outline(outline), validate_size(size), style)


def iter_frames(
    outlines: ArrayLike, size: tuple[int, int], style: RenderStyle | None = None, should_stop: StopFn = None
) -> Iterator[np.ndarray]:
    """Render frames one at a time (for exporters that stream them to disk).

    Parameters
    ----------
    outlines : array_like of shape (F, N, 2)
        One closed polygon per frame.
    size : tuple of int
        Output ``(W, H)``.
    style : RenderStyle, optional
        Default ``RenderStyle()``.
    should_stop : callable () -> bool, optional
        Polled before every frame; when it returns True, :class:`Cancelled` is raised.

    Yields
    ------
    ndarray of shape (H, W, 4), uint8
        Straight-alpha RGBA frame.

    Raises
    ------
    InvalidInputError
        On bad inputs (raised at the first ``next``).
    Cancelled
        When ``should_stop()`` returns True.
    """
    arr = validate_outlines(outlines)
    size = validate_size(size)
    style = validate_style(style)
    yield from iter_checked_frames(arr, size, style, should_stop)


def iter_checked_frames(
    outlines: np.ndarray, size: tuple[int, int], style: RenderStyle, should_stop: StopFn = None
) -> Iterator[np.ndarray]:
    """:func:`iter_frames` of inputs already checked: it trusts them and checks nothing.

    For callers that checked their inputs once where their work began (the exporters).

    Parameters
    ----------
    outlines : ndarray of shape (F, N, 2)
        As returned by :func:`validate_outlines`.
    size : tuple of int
        As returned by :func:`validate_size`.
    style : RenderStyle
        As returned by :func:`validate_style`.
    should_stop : callable () -> bool, optional
        Polled before every frame; when it returns True, :class:`Cancelled` is raised.

    Yields
    ------
    ndarray of shape (H, W, 4), uint8
        Straight-alpha RGBA frame.
    """
    for outline in outlines:
        check_stop(should_stop, "rendering cancelled")
        yield rasterize(outline, size, style)


def render_frames(
    outlines: ArrayLike,
    size: tuple[int, int],
    style: RenderStyle | None = None,
    progress: ProgressFn = None,
    should_stop: StopFn = None,
) -> np.ndarray:
    """Render every frame of a morph.

    Parameters
    ----------
    outlines : array_like of shape (F, N, 2)
        One closed polygon per frame, output-pixel coordinates.
    size : tuple of int
        Output ``(W, H)``.
    style : RenderStyle, optional
        Default ``RenderStyle()``.
    progress : callable (float) -> None, optional
        Called with the fraction done (in (0, 1]) after each frame.
    should_stop : callable () -> bool, optional
        Polled before each frame; when it returns True, :class:`Cancelled` is raised.

    Returns
    -------
    ndarray of shape (F, H, W, 4), uint8
        Straight-alpha RGBA frames.

    Raises
    ------
    InvalidInputError
        On bad inputs.
    Cancelled
        When ``should_stop()`` returns True.
    """
    arr = validate_outlines(outlines)
    w, h = validate_size(size)
    out = np.empty((arr.shape[0], h, w, 4), dtype=np.uint8)
    for k, frame in enumerate(iter_frames(arr, (w, h), style, should_stop)):
        out[k] = frame
        if progress is not None:
            progress((k + 1) / arr.shape[0])
    return out


__all__ = ["iter_checked_frames", "iter_frames", "render_frame", "render_frames"]
