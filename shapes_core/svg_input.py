"""SVG keyframes: the filled shapes of an SVG file as artwork (parts and holes), sampled from the geometry.

:func:`read_svg_artwork` parses the file with `svgelements <https://github.com/meerk40t/svgelements>`_ (paths
with lines, quadratic and cubic Béziers and arcs, rectangles, circles, ellipses, polygons; ``transform``,
``viewBox``, ``<use>``, CSS ``style``; every shape in document pixels), keeps the shapes with a fill, and
samples each closed subpath about every :data:`SPACING` pixels along its length: no rasterising, so a
keyframe's outline is the drawing's own. Each shape's fill rule (``nonzero`` or ``evenodd``) decides which of
its subpaths are outer boundaries and which are holes:

* the winding number just inside and just outside each subpath is counted from the subpaths of the same shape
  that enclose it; a subpath with fill on its inside only is an outer boundary, with fill on its outside only
  a hole (of the smallest outer boundary around it), and one with fill (or none) on both sides bounds nothing
  and is dropped;
* the shapes of a file are painted over one another, so the parts of all of them make the artwork (a shape
  inside another's hole is a part of its own).

The artwork is in the document's pixels (``width`` x ``height``, or the ``viewBox`` size): a keyframe SVG and
a PNG exported from it at 1:1 give the same outlines, up to the PNG's antialiasing. :func:`render_svg` draws
the file (Skia's SVG renderer) for the picture fill.
"""

from __future__ import annotations

import math
import os
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from .errors import ContourError, InvalidInputError
from .limits import check_regular_file
from .polygon import resample_closed, signed_area
from .topology import Artwork, Part

#: the file names read as SVG
SVG_SUFFIXES = (".svg",)
#: pixels between two samples of a boundary (as far apart as the points of an image's outline)
SPACING = 1.0
#: samples of one boundary at least / at most
MIN_SAMPLES, MAX_SAMPLES = 16, 20_000
#: parts and holes smaller than this many square pixels are dropped (hairlines, invisible slivers)
MIN_AREA = 4.0


def is_svg(path: str | os.PathLike[str]) -> bool:
    """Whether ``path`` names an SVG file (by its extension)."""
    return Path(path).suffix.lower() in SVG_SUFFIXES


def read_svg_artwork(path: str | os.PathLike[str], *, mirror: bool = False, max_pixels: int = 50_000_000) -> Artwork:
    """The filled shapes of an SVG file as an :class:`~shapes_core.topology.Artwork` (module docstring).

    Parameters
    ----------
    path : str or PathLike
    mirror : bool
        Flip left-right within the document's width (as an image keyframe's ``mirror``).
    max_pixels : int
        Largest accepted document ``width * height`` (pixels).

    Returns
    -------
    Artwork
        Parts largest first, outer boundaries with positive shoelace area, holes negative; ``image_size``
        the document's size rounded up.

    Raises
    ------
    ContourError
        Missing or unreadable file, not SVG, no document size, a document over ``max_pixels``, or no filled
        shape.
    """
    path = Path(path)
    try:
        check_regular_file(path, "SVG file")
    except InvalidInputError as exc:
        raise ContourError(str(exc)) from None
    svg = _parse(path)
    width, height = _document_size(svg, path)
    if width * height > max_pixels:
        raise ContourError(f"{path.name} is {width} x {height} pixels, over the limit of {max_pixels} pixels")
    loops = _filled_loops(svg)
    if mirror:
        loops = [(np.column_stack([width - xy[:, 0], xy[:, 1]]), rule, group) for xy, rule, group in loops]
    parts = _parts(loops)
    if not parts:
        raise ContourError(
            f"{path.name} has no filled shape (a path, rectangle, circle, ellipse or polygon with a fill); "
            "strokes and text are not outlines"
        )
    return Artwork(tuple(parts), (width, height))


def _parse(path: Path):
    import svgelements as se

    try:
        return se.SVG.parse(str(path), reify=True)
    except ET.ParseError as exc:
        raise ContourError(f"{path.name} is not an SVG file shapemorph can read: {exc}") from None
    except (OSError, ValueError, TypeError, AttributeError, IndexError, KeyError, ZeroDivisionError) as exc:
        raise ContourError(f"could not read the SVG {path.name}: {exc}") from None


def _document_size(svg, path: Path) -> tuple[int, int]:
    given = getattr(svg, "values", {})
    if given.get("viewBox") is None and (given.get("width") is None or given.get("height") is None):
        raise ContourError(f"{path.name} has no size: give the <svg> a width and height or a viewBox")
    width, height = getattr(svg, "width", None), getattr(svg, "height", None)
    try:
        w, h = float(width), float(height)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        w = h = float("nan")
    if not (math.isfinite(w) and math.isfinite(h) and w > 0 and h > 0):
        raise ContourError(f"{path.name} has no size: give the <svg> a width and height or a viewBox")
    return max(1, math.ceil(w - 1e-6)), max(1, math.ceil(h - 1e-6))


def _filled(element) -> bool:
    fill = getattr(element, "fill", None)
    if fill is None or getattr(fill, "value", None) is None:
        return False
    alpha = getattr(fill, "alpha", 255)
    opacity = element.values.get("fill-opacity", 1) if hasattr(element, "values") else 1
    try:
        return alpha > 0 and float(opacity) > 0
    except (TypeError, ValueError):
        return alpha > 0


def _filled_loops(svg) -> list[tuple[np.ndarray, str, int]]:
    """Every closed subpath of every filled shape, sampled: ``(points, fill rule, shape index)``."""
    import svgelements as se

    loops = []
    for group, element in enumerate(svg.elements()):
        if not isinstance(element, se.Shape) or not _filled(element):
            continue
        rule = "evenodd" if str(element.values.get("fill-rule", "nonzero")).strip() == "evenodd" else "nonzero"
        whole = se.Path(element)
        whole.reify()  # a transform the parser could not fold into the shape (a rotated rectangle) applied here
        for sub in whole.as_subpaths():
            xy = _sampled(se.Path(sub))
            if xy is not None:
                loops.append((xy, rule, group))
    return loops


def _sampled(subpath) -> np.ndarray | None:
    """About every :data:`SPACING` pixels along a subpath (closed back to its start), evenly spaced."""
    try:
        length = float(subpath.length(error=1e-4))
    except (ValueError, ZeroDivisionError, TypeError):
        return None
    if not math.isfinite(length) or length <= 0:
        return None
    n = int(np.clip(math.ceil(length / SPACING), MIN_SAMPLES, MAX_SAMPLES))
    dense = np.asarray(subpath.npoint(np.linspace(0.0, 1.0, 4 * n, endpoint=False)), float)
    if dense.ndim != 2 or not np.all(np.isfinite(dense)):
        return None
    keep = np.concatenate([[True], np.any(np.abs(np.diff(dense, axis=0)) > 1e-9, axis=1)])
    dense = dense[keep]
    if len(dense) < 3 or abs(float(signed_area(dense))) < MIN_AREA:
        return None
    return resample_closed(dense, n)


def _parts(loops: list[tuple[np.ndarray, str, int]]) -> list[Part]:
    """Outer boundaries and holes of the loops, shape by shape (module docstring), as parts largest first."""
    from matplotlib.path import Path as PolygonPath

    outers: list[np.ndarray] = []
    holes: list[tuple[np.ndarray, int]] = []  # (hole, index of its outer boundary in ``outers``)
    for group in sorted({g for _, _, g in loops}):
        mine = [(xy, rule) for xy, rule, g in loops if g == group]
        areas = [float(signed_area(xy)) for xy, _ in mine]
        paths = [PolygonPath(xy) for xy, _ in mine]
        roles = []
        for i, (xy, rule) in enumerate(mine):
            around = [j for j in range(len(mine)) if j != i and abs(areas[j]) > abs(areas[i])]
            around = [j for j in around if paths[j].contains_point(xy[0])]
            outside = sum(int(np.sign(areas[j])) for j in around)
            inside = outside + int(np.sign(areas[i]))
            filled_in, filled_out = _fills(inside, rule), _fills(outside, rule)
            roles.append("outer" if filled_in and not filled_out else "hole" if filled_out and not filled_in else "")
        first = len(outers)
        kept = [i for i, r in enumerate(roles) if r == "outer"]
        outers.extend(_oriented(mine[i][0], positive=True) for i in kept)
        for i, role in enumerate(roles):
            if role != "hole":
                continue
            around = [k for k in kept if abs(areas[k]) > abs(areas[i]) and paths[k].contains_point(mine[i][0][0])]
            if around:
                parent = min(around, key=lambda k: abs(areas[k]))
                holes.append((_oriented(mine[i][0], positive=False), first + kept.index(parent)))
    parts = [
        Part(outer, tuple(sorted((h for h, p in holes if p == k), key=lambda h: float(signed_area(h)))))
        for k, outer in enumerate(outers)
    ]
    return sorted(parts, key=lambda p: -float(signed_area(p.outer)))


def _fills(winding: int, rule: str) -> bool:
    return winding % 2 == 1 if rule == "evenodd" else winding != 0


def _oriented(xy: np.ndarray, positive: bool) -> np.ndarray:
    return xy if (float(signed_area(xy)) > 0) == positive else xy[::-1].copy()


def render_svg(path: str | os.PathLike[str], size: tuple[int, int], mirror: bool = False) -> np.ndarray:
    """The SVG file drawn over white at ``size`` ``(W, H)`` (its document size): RGB uint8 (H, W, 3), for the
    picture fill of an SVG keyframe.

    Raises
    ------
    ContourError
        The file cannot be drawn.
    """
    import skia

    w, h = size
    stream = skia.Stream.MakeFromFile(str(path))
    dom = skia.SVGDOM.MakeFromStream(stream) if stream is not None else None
    if dom is None:
        raise ContourError(f"could not draw the SVG {Path(path).name}")
    dom.setContainerSize(skia.Size(w, h))
    surface = skia.Surface(w, h)
    canvas = surface.getCanvas()
    canvas.clear(skia.ColorWHITE)
    dom.render(canvas)
    rgba = surface.makeImageSnapshot().toarray(colorType=skia.ColorType.kRGBA_8888_ColorType)
    rgb = np.ascontiguousarray(rgba[..., :3])
    return rgb[:, ::-1].copy() if mirror else rgb


__all__ = ["MIN_AREA", "SPACING", "SVG_SUFFIXES", "is_svg", "read_svg_artwork", "render_svg"]
