"""Outlines -> antialiased RGBA frames.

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

Antialiasing
------------
Frames are rasterised by Skia (:mod:`shapes_core.raster`): analytic coverage, about 100x faster than the
exact rasteriser below and equal to it within a level or two of 255 at edge pixels. The exact rasteriser is
kept as the reference (:func:`render_frame_exact`, which the tests and ``benchmarks/bench_render.py`` compare
against).

The exact rasteriser fills with **exact area coverage** (a box filter): every polygon edge is cut at the pixel
grid and each piece adds its signed area to the pixel it lies in (:func:`area_coverage`, the accumulation
scheme of font rasterisers), so the alpha of a frame sums to the polygon's area. The outline (stroke) is the
union of one rectangle per edge and a round join at every vertex; since those overlap, it is rasterised with
the exact nonzero rule on ``RenderStyle.supersample`` scanlines per pixel row, exact along each scanline
(:func:`scanline_coverage`).

Compositing is the Porter-Duff *over* operator in sRGB space (as browsers do for SVG): background, then fill,
then outline, each with alpha ``colour alpha * coverage``. With a transparent background the result is
un-premultiplied to straight alpha (RGB is 0 where alpha is 0).
"""

from __future__ import annotations

import re
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, cast

import numpy as np
from numpy.typing import ArrayLike

from .cancel import ProgressFn, StopFn, check_stop
from .errors import DegenerateShapeError, InvalidInputError
from .raster import rasterize

#: An RGBA colour, each channel an int in 0..255.
RGBA = tuple[int, int, int, int]
#: A colour as :func:`parse_color` reads it: ``'#rrggbb'``, ``'#rrggbbaa'``, or 3 or 4 ints in 0..255.
ColorLike = str | tuple[int, ...] | list[int] | np.ndarray

#: the one default fill colour of a morph (render style, project files, the command line, the GUI)
DEFAULT_FILL = "#1f4e9c"

_HEX_COLOUR = re.compile(r"#([0-9a-fA-F]{6}|[0-9a-fA-F]{8})")


def parse_color(value: ColorLike, *, name: str = "colour") -> RGBA:
    """Parse a colour into an RGBA tuple of ints in 0..255.

    Parameters
    ----------
    value : str or sequence of int
        ``'#rrggbb'`` (opaque), ``'#rrggbbaa'``, or a tuple/list of 3 (opaque) or 4 integers in 0..255.
    name : str, optional
        Name of the parameter, used in the error message.

    Returns
    -------
    tuple of 4 int
        ``(r, g, b, a)``, each in 0..255.

    Raises
    ------
    InvalidInputError
        If ``value`` is not one of the accepted forms.

    Examples
    --------
    >>> parse_color('#ff8000')
    (255, 128, 0, 255)
    >>> parse_color((0, 0, 255, 128))
    (0, 0, 255, 128)
    """
    expected = "'#rrggbb', '#rrggbbaa' or a tuple of 3 or 4 integers in 0..255"
    if isinstance(value, str):
        if not _HEX_COLOUR.fullmatch(value.strip()):
            raise InvalidInputError(f"{name} must be {expected}; got {value!r}")
        digits = value.strip()[1:]
        channels = [int(digits[k : k + 2], 16) for k in range(0, len(digits), 2)]
    elif isinstance(value, (tuple, list, np.ndarray)):
        channels = list(value)
        ok = len(channels) in (3, 4) and all(
            isinstance(c, (int, np.integer)) and not isinstance(c, bool) and 0 <= c <= 255 for c in channels
        )
        if not ok:
            raise InvalidInputError(f"{name} must be {expected}; got {value!r}")
        channels = [int(c) for c in channels]
    else:
        raise InvalidInputError(f"{name} must be {expected}; got {value!r}")
    if len(channels) == 3:
        channels.append(255)
    r, g, b, a = channels
    return r, g, b, a


def color_to_hex(color: RGBA) -> str:
    """Format an RGBA tuple as ``'#rrggbb'`` (the alpha channel is dropped)."""
    return "#{:02x}{:02x}{:02x}".format(*color[:3])


@dataclass(frozen=True)
class RenderStyle:
    """How outlines are drawn.

    Colours may be given as ``'#rrggbb'``, ``'#rrggbbaa'`` or tuples of 3 or 4 ints in 0..255; they are
    stored as RGBA tuples.

    Attributes
    ----------
    fill : RGBA
        Fill colour of the shape. Default :data:`DEFAULT_FILL` (``'#1f4e9c'``).
    outline : RGBA or None
        Outline (stroke) colour, or None for no outline. Default None.
    outline_width : float
        Outline width in output pixels, centred on the polygon edges. Default 2.0.
    background : RGBA or None
        Background colour, or None for a transparent background. Default opaque white.
    supersample : int
        Scanlines per pixel row of the exact reference rasteriser's outline (:func:`render_frame_exact`,
        1..32; its fill is always exact). Default 5.
    """

    # the defaults are ColorLike strings, like any colour given: __post_init__ stores them as RGBA
    fill: RGBA = cast(RGBA, DEFAULT_FILL)
    outline: RGBA | None = None
    outline_width: float = 2.0
    background: RGBA | None = cast(RGBA, "#ffffff")
    supersample: int = 5

    if TYPE_CHECKING:  # what the generated __init__ accepts: colours as any ColorLike

        def __init__(
            self,
            fill: ColorLike = DEFAULT_FILL,
            outline: ColorLike | None = None,
            outline_width: float = 2.0,
            background: ColorLike | None = "#ffffff",
            supersample: int = 5,
        ) -> None: ...

    def __post_init__(self) -> None:
        object.__setattr__(self, "fill", parse_color(self.fill, name="fill"))
        if self.outline is not None:
            object.__setattr__(self, "outline", parse_color(self.outline, name="outline"))
        if self.background is not None:
            object.__setattr__(self, "background", parse_color(self.background, name="background"))
        width = self.outline_width
        if (
            isinstance(width, bool)
            or not isinstance(width, (int, float, np.number))
            or not (np.isfinite(width) and width >= 0)
        ):
            raise InvalidInputError(f"outline_width must be a finite number >= 0 (pixels); got {width!r}")
        object.__setattr__(self, "outline_width", float(width))
        ss = self.supersample
        if isinstance(ss, bool) or not isinstance(ss, (int, np.integer)) or not 1 <= ss <= 32:
            raise InvalidInputError(f"supersample must be an integer in 1..32; got {ss!r}")
        object.__setattr__(self, "supersample", int(ss))

    @property
    def transparent(self) -> bool:
        """True when the background is transparent (``background is None``)."""
        return self.background is None


# ---------------------------------------------------------------------------------------------- validation
def validate_size(size: Sequence[int]) -> tuple[int, int]:
    """Check an output size ``(W, H)`` and return it as a tuple of two positive ints.

    Raises
    ------
    InvalidInputError
        If ``size`` is not two positive integers.
    """
    try:
        w, h = size
    except (TypeError, ValueError):
        raise InvalidInputError(f"size must be (width, height) in pixels; got {size!r}") from None
    for v in (w, h):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 1:
            raise InvalidInputError(f"size must be two positive integers (width, height); got {size!r}")
    return int(w), int(h)


def validate_style(style: RenderStyle | None) -> RenderStyle:
    """Check a render style: ``None`` gives the default ``RenderStyle()``; anything else must be a RenderStyle.

    Raises
    ------
    InvalidInputError
        If ``style`` is neither None nor a :class:`RenderStyle`.
    """
    if style is None:
        return RenderStyle()
    if not isinstance(style, RenderStyle):
        raise InvalidInputError(f"style must be a RenderStyle; got {type(style).__name__}")
    return style


def validate_outlines(outlines: ArrayLike, *, name: str = "outlines") -> np.ndarray:
    """Check a stack of outlines and return it as a float64 array of shape (F, N, 2).

    Parameters
    ----------
    outlines : array_like of shape (F, N, 2)
        F closed polygons of N >= 3 points each, finite.

    Raises
    ------
    InvalidInputError
        On a wrong shape, fewer than 3 points, no frames, or non-finite values.
    """
    arr = np.asarray(outlines, dtype=float)
    if arr.ndim != 3 or arr.shape[2] != 2:
        raise InvalidInputError(f"{name} must have shape (F, N, 2); got {arr.shape}")
    if arr.shape[0] < 1 or arr.shape[1] < 3:
        raise InvalidInputError(f"{name} needs at least 1 frame of at least 3 points; got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InvalidInputError(f"{name} contains NaN or infinite coordinates")
    return arr


def _validate_outline(outline: ArrayLike) -> np.ndarray:
    arr = np.asarray(outline, dtype=float)
    if arr.ndim != 2 or arr.shape[1] != 2 or arr.shape[0] < 3:
        raise InvalidInputError(f"outline must have shape (N, 2) with N >= 3; got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InvalidInputError("outline contains NaN or infinite coordinates")
    return arr


# ---------------------------------------------------------------------------------------------- geometry
def fit_outlines_to_size(outlines: ArrayLike, size: tuple[int, int], margin: float = 0.05) -> np.ndarray:
    """Map outlines into a ``W x H`` frame, keeping the aspect ratio, with one transform for all frames.

    The bounding box of *all* frames together is scaled uniformly and centred so that it fits inside the
    frame less a margin; using one transform for the whole animation keeps it from jittering.

    Parameters
    ----------
    outlines : array_like of shape (F, N, 2)
        Outlines in arbitrary coordinates (for example pose-normalised shapes), ``y`` down.
    size : tuple of int
        Output ``(W, H)`` in pixels.
    margin : float, optional
        Empty border on each side, as a fraction of the smaller frame side, in ``[0, 0.5)``. Default 0.05.

    Returns
    -------
    ndarray of shape (F, N, 2)
        The outlines in output-pixel coordinates (the frame spans ``[0, W] x [0, H]``), centred on
        ``(W / 2, H / 2)``.

    Raises
    ------
    InvalidInputError
        On bad outlines, size or margin.
    DegenerateShapeError
        If all points coincide.
    """
    arr = validate_outlines(outlines)
    w, h = validate_size(size)
    if isinstance(margin, bool) or not isinstance(margin, (int, float, np.number)) or not 0 <= margin < 0.5:
        raise InvalidInputError(f"margin must be a fraction in [0, 0.5); got {margin!r}")
    lo = arr.reshape(-1, 2).min(axis=0)
    hi = arr.reshape(-1, 2).max(axis=0)
    extent = hi - lo
    if not np.any(extent > 0):
        raise DegenerateShapeError("cannot fit outlines whose points all coincide")
    pad = margin * min(w, h)
    # the drawable area is [0, W] x [0, H] (pixel (i, j) covers [j, j + 1] x [i, i + 1])
    avail = np.array([w - 2 * pad, h - 2 * pad])
    with np.errstate(divide="ignore"):
        scale = np.min(np.where(extent > 0, avail / extent, np.inf))
    centre_src = (lo + hi) / 2
    centre_dst = np.array([w, h]) / 2
    return (arr - centre_src) * scale + centre_dst


def _ring_edges(rings: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Edges of closed rings: (K, M, 2) -> start and end points, each of shape (K * M, 2)."""
    start = rings.reshape(-1, 2)
    end = np.roll(rings, -1, axis=1).reshape(-1, 2)
    return start, end


def _stroke_rings(outline: np.ndarray, width: float) -> list[np.ndarray]:
    """Rings whose nonzero-winding union is the stroke of a closed polygon (round joins).

    Returns a list of ring arrays of shape (K, M, 2), all with positive signed area.
    """
    p = outline
    q = np.roll(outline, -1, axis=0)
    d = q - p
    length = np.hypot(d[:, 0], d[:, 1])
    half = width / 2
    with np.errstate(invalid="ignore", divide="ignore"):
        normal = np.where(length[:, None] > 0, np.stack([-d[:, 1], d[:, 0]], axis=1) / length[:, None], 0.0)
    normal *= half
    rects = np.stack([p + normal, q + normal, q - normal, p - normal], axis=1)  # (N, 4, 2)
    n_seg = int(np.clip(np.ceil(2 * np.pi * half / 0.5), 8, 64))
    angles = np.linspace(0.0, 2 * np.pi, n_seg, endpoint=False)
    circle = half * np.stack([np.cos(angles), np.sin(angles)], axis=1)
    joins = p[:, None, :] + circle[None, :, :]  # (N, n_seg, 2)
    return [_orient_positive(rects), _orient_positive(joins)]


def _orient_positive(rings: np.ndarray) -> np.ndarray:
    """Reverse the rings of shape (K, M, 2) whose shoelace signed area is negative."""
    x, y = rings[..., 0], rings[..., 1]
    area2 = np.sum(x * np.roll(y, -1, axis=1) - np.roll(x, -1, axis=1) * y, axis=1)
    return np.where((area2 < 0)[:, None, None], rings[:, ::-1, :], rings)


def area_coverage(start: np.ndarray, end: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    """Exact area coverage of the region bounded by closed rings of directed edges.

    Every edge is cut at the pixel grid lines into pieces that each lie in one pixel; a piece adds its
    signed trapezoid area to its pixel and its full height ("cover") to the pixels on its right, through a
    cumulative sum along the row (the accumulation rasteriser of font renderers). The result is the exact
    box-filtered coverage for simple polygons. The absolute value, clipped to 1, gives the nonzero rule in
    fully covered pixels; only edge pixels where the polygon overlaps itself are approximate.

    Parameters
    ----------
    start, end : ndarray of shape (E, 2)
        Edge end points in output-pixel coordinates (pixel ``(i, j)`` covers ``[j, j + 1] x [i, i + 1]``); the
        edges form closed rings.
    size : tuple of int
        Output ``(W, H)``.

    Returns
    -------
    ndarray of shape (H, W), float64
        Fraction of each pixel covered, in [0, 1].
    """
    w, h = size
    p0 = start  # pixel (i, j) covers [j, j + 1) x [i, i + 1)
    p1 = end
    d = p1 - p0
    # parameters t where an edge crosses a grid line inside the frame; outside it needs no cuts
    ts = [np.zeros(len(d)), np.ones(len(d))]
    ids = [np.arange(len(d)), np.arange(len(d))]
    for axis, limit in ((0, w), (1, h)):
        lo = np.clip(np.ceil(np.minimum(p0[:, axis], p1[:, axis])), 0, limit).astype(np.int64)
        hi = np.clip(np.floor(np.maximum(p0[:, axis], p1[:, axis])), -1, limit).astype(np.int64)
        counts = np.maximum(hi - lo + 1, 0) * (d[:, axis] != 0)
        edge = np.repeat(np.arange(len(d)), counts)
        line = lo[edge] + np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
        ts.append((line - p0[edge, axis]) / d[edge, axis])
        ids.append(edge)
    t = np.concatenate(ts)
    edge = np.concatenate(ids)
    order = np.lexsort((t, edge))
    t, edge = t[order], edge[order]
    same = edge[:-1] == edge[1:]
    e, ta, tb = edge[:-1][same], t[:-1][same], t[1:][same]
    a = p0[e] + ta[:, None] * d[e]
    b = p0[e] + tb[:, None] * d[e]
    row = np.floor((a[:, 1] + b[:, 1]) / 2).astype(np.int64)
    keep = (row >= 0) & (row < h) & (b[:, 1] != a[:, 1])
    a, b, row = a[keep], b[keep], row[keep]
    xa = np.clip(a[:, 0], 0, w)  # a piece left (right) of the frame covers (misses) the whole row
    xb = np.clip(b[:, 0], 0, w)
    dy = b[:, 1] - a[:, 1]
    col = np.minimum(np.floor((xa + xb) / 2), w).astype(np.int64)
    xm = (xa + xb) / 2 - col
    base = row * (w + 2)
    acc = np.bincount(
        np.concatenate([base + col, base + col + 1]),
        weights=np.concatenate([dy * (1 - xm), dy * xm]),
        minlength=h * (w + 2),
    ).reshape(h, w + 2)
    return np.minimum(np.abs(np.cumsum(acc, axis=1)[:, :w]), 1.0)


def scanline_coverage(start: np.ndarray, end: np.ndarray, size: tuple[int, int], supersample: int) -> np.ndarray:
    """Coverage of the union of closed rings (exact nonzero winding rule), sampled on scanlines.

    Each pixel row is sampled on ``supersample`` horizontal scanlines; along a scanline the covered length
    of each pixel is exact. Used for the outline, which is the union of many overlapping rings.

    Parameters
    ----------
    start, end : ndarray of shape (E, 2)
        Edge end points in output-pixel coordinates (pixel ``(i, j)`` covers ``[j, j + 1] x [i, i + 1]``); the
        edges must form closed rings (every scanline then crosses them with total winding zero).
    size : tuple of int
        Output ``(W, H)``.
    supersample : int
        Scanlines per pixel row.

    Returns
    -------
    ndarray of shape (H, W), float64
        Fraction of each pixel covered, in [0, 1].
    """
    w, h = size
    s = supersample
    # pixel j covers [j, j + 1) in x, and scanline r sits at y = (r + 0.5) / s
    x0, y0 = start[:, 0], start[:, 1]
    x1, y1 = end[:, 0], end[:, 1]
    direction = np.sign(y1 - y0)
    ylo, yhi = np.minimum(y0, y1), np.maximum(y0, y1)
    # scanlines r with ylo <= (r + 0.5) / s < yhi (half-open, so a vertex is crossed once)
    r_first = np.clip(np.ceil(ylo * s - 0.5), 0, h * s).astype(np.int64)
    r_stop = np.clip(np.ceil(yhi * s - 0.5), 0, h * s).astype(np.int64)
    counts = np.maximum(r_stop - r_first, 0)
    total = int(counts.sum())
    if total == 0:
        return np.zeros((h, w))
    edge = np.repeat(np.arange(len(counts)), counts)
    row = r_first[edge] + np.arange(total) - np.repeat(np.cumsum(counts) - counts, counts)
    y = (row + 0.5) / s
    x = x0[edge] + (y - y0[edge]) / (y1[edge] - y0[edge]) * (x1[edge] - x0[edge])
    order = np.lexsort((x, row))
    row, x, dirs = row[order], x[order], direction[edge][order]
    # every scanline's crossings sum to zero winding, so a global cumsum is the per-row winding number
    winding = np.cumsum(dirs)
    inside = (winding[:-1] != 0) & (row[:-1] == row[1:])
    xa = np.clip(x[:-1][inside], 0, w)
    xb = np.clip(x[1:][inside], 0, w)
    prow = row[:-1][inside] // s
    # exact box-filtered coverage of the span [xa, xb], written as differences along the row
    ja = np.floor(xa).astype(np.int64)
    jb = np.floor(xb).astype(np.int64)
    a0 = ja + 1 - xa
    a1 = xb - jb
    base = prow * (w + 2)
    idx = np.concatenate([base + ja, base + ja + 1, base + jb, base + jb + 1])
    val = np.concatenate([a0, 1 - a0, a1 - 1, -a1]) / s
    diff = np.bincount(idx, weights=val, minlength=h * (w + 2)).reshape(h, w + 2)
    return np.clip(np.cumsum(diff, axis=1)[:, :w], 0.0, 1.0)


# ---------------------------------------------------------------------------------------------- rendering
def _render(outline: np.ndarray, size: tuple[int, int], style: RenderStyle) -> np.ndarray:
    """Render one validated outline with the native rasteriser; see :func:`render_frame`."""
    return rasterize(outline, size, style)


def _render_exact(outline: np.ndarray, size: tuple[int, int], style: RenderStyle) -> np.ndarray:
    """Render one validated outline with exact coverage; see :func:`render_frame_exact`."""
    w, h = size
    layers = [(style.fill, area_coverage(*_ring_edges(outline[None]), size))]
    if style.outline is not None and style.outline_width > 0:
        edges = [_ring_edges(r) for r in _stroke_rings(outline, style.outline_width)]
        start = np.concatenate([e[0] for e in edges])
        end = np.concatenate([e[1] for e in edges])
        layers.append((style.outline, scanline_coverage(start, end, size, style.supersample)))
    # Porter-Duff "over", premultiplied, float32 in [0, 1]
    bg = np.zeros(4, np.float32) if style.background is None else np.asarray(style.background, np.float32) / 255
    rgb = np.empty((h, w, 3), np.float32)
    rgb[:] = bg[:3] * bg[3]
    alpha = np.full((h, w, 1), bg[3], np.float32)
    for colour, cov in layers:
        c = np.asarray(colour, np.float32) / 255
        a = (c[3] * cov.astype(np.float32))[..., None]
        rgb *= 1 - a
        rgb += c[:3] * a
        alpha *= 1 - a
        alpha += a
    if style.background is None or bg[3] < 1:
        np.divide(rgb, alpha, out=rgb, where=alpha > 0)  # straight alpha
    out = np.empty((h, w, 4), np.uint8)
    out[..., :3] = np.rint(np.clip(rgb, 0, 1) * 255)
    out[..., 3:] = np.rint(np.clip(alpha, 0, 1) * 255)
    return out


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
        Colours, outline, background and antialiasing. Default ``RenderStyle()``.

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
    return _render(_validate_outline(outline), validate_size(size), style)


def render_frame_exact(outline: ArrayLike, size: tuple[int, int], style: RenderStyle | None = None) -> np.ndarray:
    """:func:`render_frame` with the exact-coverage numpy rasteriser (the reference; about 100x slower).

    The alpha of the fill sums to the polygon's area to rounding; the stroke is exact along
    ``style.supersample`` scanlines per pixel row.
    """
    style = validate_style(style)
    return _render_exact(_validate_outline(outline), validate_size(size), style)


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
        yield _render(outline, size, style)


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
