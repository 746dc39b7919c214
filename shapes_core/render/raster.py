"""The native rasteriser of the frames: Skia (skia-python), with analytic antialiasing.

Why Skia (measured side by side, ``benchmarks/bench_render.py``): at 1920x1080 it fills and strokes an outline in
about 1.5 ms against 160-200 ms for the exact-coverage numpy reference rasteriser (``tests/reference_raster.py``),
and its analytic coverage agrees with the exact one: the alpha sum of a shape is its area to 0.1 % even at 40 px,
a straight edge at a sub-pixel offset ``f`` gives a pixel of coverage ``1 - f``, and a 0.2 px sliver gives 0.2.
OpenCV's antialiased ``fillPoly``, as fast, draws a band about one pixel wide *outside* the polygon: 16 % too
much area at 40 px, 3 % at 200 px, a 0.2 px sliver four times too heavy. Qt's ``QPainter`` must stay out of
``shapes_core``; pycairo has no wheels with its library for Linux.

Same conventions as :mod:`shapes_core.render.frames`: pixel ``(i, j)`` covers ``[j, j + 1] x [i, i + 1]``,
nonzero winding fill, the stroke centred on the outline with round joins, painted over the fill, the *over*
operator in sRGB, straight alpha out.
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import lru_cache

import numpy as np
import skia

from .style import FillRule, RenderStyle


def _colour(rgba) -> int:
    r, g, b, a = (int(c) for c in rgba)
    return skia.Color(r, g, b, a)


def _polygon_bytes(outline: np.ndarray) -> bytes:
    """A closed polygon in Skia's path serialisation (version 5): a header, float32 points, verb bytes.

    Building the path from these bytes takes 5 us for 200 points against 80 us for a list of ``skia.Point``.
    """
    n = len(outline)
    verbs = np.full(n + 1, _VERB_LINE, np.uint8)  # move, n - 1 lines, close
    verbs[0], verbs[n] = _VERB_MOVE, _VERB_CLOSE
    header = np.array([_PATH_VERSION, n, 0, n + 1], np.int32)  # version | winding fill, points, conics, verbs
    points = np.ascontiguousarray(outline, np.float32)
    return header.tobytes() + points.tobytes() + verbs.tobytes() + bytes(-(n + 1) % 4)


def _path_from_points(outline: np.ndarray) -> skia.Path:
    return skia.Path.Polygon([skia.Point(x, y) for x, y in outline.tolist()], True)


def _path_from_bytes(outline: np.ndarray) -> skia.Path:
    path = skia.Path()
    path.readFromMemory(_polygon_bytes(outline))
    return path


_PATH_VERSION, _VERB_MOVE, _VERB_LINE, _VERB_CLOSE = 5, 0, 1, 5


def _bytes_format_holds() -> bool:
    """Whether this Skia reads :func:`_polygon_bytes` as the polygon (checked once; else the slow build)."""
    probe = np.array([[0.5, 1.25], [7.0, 2.0], [3.0, 9.5], [1.0, 4.0]])
    try:
        return bytes(_path_from_bytes(probe).serialize()) == bytes(_path_from_points(probe).serialize())
    except Exception:  # noqa: BLE001 - any failure means the format differs
        return False


_path = _path_from_bytes if _bytes_format_holds() else _path_from_points


#: how overlapping boundaries of one frame fill: ``"non-zero"`` winding or ``"even-odd"``
_FILL_TYPES = {"non-zero": skia.PathFillType.kWinding, "even-odd": skia.PathFillType.kEvenOdd}


def _shape_path(outline: np.ndarray | Sequence[np.ndarray], rule: FillRule) -> skia.Path:
    """One polygon's path, or the compound path of several boundaries (parts and holes) filled by ``rule``."""
    if isinstance(outline, np.ndarray):
        path = _path(outline)
    else:
        path = skia.Path()
        for boundary in outline:
            path.addPath(_path(boundary))
    path.setFillType(_FILL_TYPES[rule])
    return path


@lru_cache(maxsize=32)
def _paints(style: RenderStyle) -> tuple[skia.Paint, skia.Paint | None]:
    """The fill paint and the stroke paint (None without an outline) of a style, made once per style."""
    fill = skia.Paint(AntiAlias=True, Color=_colour(style.fill))
    if style.outline is None or style.outline_width <= 0:
        return fill, None
    stroke = skia.Paint(
        AntiAlias=True,
        Color=_colour(style.outline),
        Style=skia.Paint.kStroke_Style,
        StrokeWidth=float(style.outline_width),
        StrokeJoin=skia.Paint.kRound_Join,
    )
    return fill, stroke


@lru_cache(maxsize=32)
def _infos(w: int, h: int) -> tuple[skia.ImageInfo, skia.ImageInfo]:
    """Premultiplied (drawing) and straight (reading back) RGBA image infos of a ``w`` x ``h`` frame."""
    rgba = skia.ColorType.kRGBA_8888_ColorType
    return (
        skia.ImageInfo.Make(w, h, rgba, skia.AlphaType.kPremul_AlphaType),
        skia.ImageInfo.Make(w, h, rgba, skia.AlphaType.kUnpremul_AlphaType),
    )


def rasterize(
    outline: np.ndarray | Sequence[np.ndarray],
    size: tuple[int, int],
    style: RenderStyle,
    rule: FillRule | None = None,
) -> np.ndarray:
    """One frame: ``outline`` (N, 2) filled and optionally stroked over the background, as straight RGBA.

    Parameters
    ----------
    outline : ndarray of shape (N, 2), or a sequence of them
        A closed polygon in output pixels (trusted: validated by the caller), or the boundaries of a shape
        with several parts and holes (:class:`~shapes_core.topology.Artwork`), filled together by ``rule``.
    size : tuple of int
        ``(W, H)``.
    style : RenderStyle
        Validated.
    rule : {"non-zero", "even-odd"}, optional
        The fill rule of several boundaries; default ``style.fill_rule``.

    Returns
    -------
    ndarray of shape (H, W, 4), uint8
    """
    w, h = size
    premul_info, straight_info = _infos(w, h)
    premul = np.empty((h, w, 4), np.uint8)
    surface = skia.Surface.MakeRasterDirect(premul_info, premul)
    canvas = surface.getCanvas()
    canvas.clear(skia.ColorTRANSPARENT if style.background is None else _colour(style.background))
    path = _shape_path(outline, style.fill_rule if rule is None else rule)
    fill, stroke = _paints(style)
    canvas.drawPath(path, fill)
    if stroke is not None:
        canvas.drawPath(path, stroke)
    if style.background is not None and style.background[3] == 255:
        return premul  # opaque: premultiplied and straight alpha are the same
    straight = np.empty_like(premul)
    surface.readPixels(straight_info, straight, 0, 0)
    straight[straight[..., 3] == 0] = 0  # RGB is 0 where nothing is drawn
    return straight


def coverage(
    outline: np.ndarray | Sequence[np.ndarray], size: tuple[int, int], rule: FillRule = "non-zero"
) -> np.ndarray:
    """How much of each pixel a polygon (or several boundaries filled by ``rule``) covers, antialiased.

    The alpha channel of :func:`rasterize` with an opaque fill over no background, drawn straight into a
    one-channel buffer.

    Parameters
    ----------
    outline : ndarray of shape (N, 2), or a sequence of them
        A closed polygon in pixels (trusted), or the boundaries of parts and holes.
    size : tuple of int
        ``(W, H)``.
    rule : {"non-zero", "even-odd"}
        The fill rule of several boundaries.

    Returns
    -------
    ndarray of shape (H, W), uint8
        255 where a pixel is covered whole.
    """
    w, h = size
    alpha = np.zeros((h, w), np.uint8)
    info = skia.ImageInfo.Make(w, h, skia.ColorType.kAlpha_8_ColorType, skia.AlphaType.kPremul_AlphaType)
    surface = skia.Surface.MakeRasterDirect(info, alpha)
    surface.getCanvas().drawPath(_shape_path(outline, rule), _COVERAGE_PAINT)
    return alpha


_COVERAGE_PAINT = skia.Paint(AntiAlias=True, Color=skia.ColorBLACK)


__all__ = ["FillRule", "coverage", "rasterize"]
