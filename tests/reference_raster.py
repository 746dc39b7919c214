"""The exact-coverage reference rasteriser, for the tests and ``benchmarks/bench_render.py`` only.

The frames of the product are drawn by Skia (:mod:`shapes_core.render.raster`): analytic coverage, about 100x
faster than this rasteriser and equal to it within a level or two of 255 at edge pixels. This one is kept as
the reference they are compared against (:func:`render_frame_exact`), with the same conventions as
:mod:`shapes_core.render.frames`.

The fill has **exact area coverage** (a box filter): every polygon edge is cut at the pixel grid and each piece
adds its signed area to the pixel it lies in (:func:`area_coverage`, the accumulation scheme of font
rasterisers), so the alpha of a frame sums to the polygon's area. The outline (stroke) is the union of one
rectangle per edge and a round join at every vertex; since those overlap, it is rasterised with the exact
nonzero rule on ``RenderStyle.supersample`` scanlines per pixel row, exact along each scanline
(:func:`scanline_coverage`).

Compositing is the Porter-Duff *over* operator in sRGB space (as browsers do for SVG): background, then fill,
then outline, each with alpha ``colour alpha * coverage``. With a transparent background the result is
un-premultiplied to straight alpha (RGB is 0 where alpha is 0).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from shapes_core.render.style import RenderStyle, validate_style
from shapes_core.render.validate import validate_outline, validate_size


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


def render_frame_exact(outline: ArrayLike, size: tuple[int, int], style: RenderStyle | None = None) -> np.ndarray:
    """:func:`shapes_core.render.render_frame` drawn by the exact-coverage numpy rasteriser (about 100x slower).

    The alpha of the fill sums to the polygon's area to rounding; the stroke is exact along
    ``style.supersample`` scanlines per pixel row.
    """
    style = validate_style(style)
    return _render_exact(validate_outline(outline), validate_size(size), style)
