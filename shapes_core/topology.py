"""Every part of an image's object and every hole of each part, as closed outlines with their roles.

:func:`~shapes_core.contours.extract_contour` keeps one outline: the outer boundary of the largest piece.
Letters, logos, icons and objects with handles have more: the B has two holes, the i two parts, a cup photo
the hole of its handle. :func:`extract_artwork` segments the image exactly as ``extract_contour`` does (the
same feature, level and 8-connected pieces, so its largest part's outer boundary is the very outline
``extract_contour`` gives) and then keeps

* every piece of foreground above the speck limit (``min_area`` pixels, and 0.5 % of the largest piece) as a
  :class:`Part`, largest first;
* in each part, every hole (a 4-connected piece of background enclosed by it; foreground is 8-connected) of
  ``min_area`` pixels and :data:`HOLE_FRACTION` of the part's area or more, traced at the same level from the
  same unblurred feature, so that antialiased edges place it between pixels as they place the outer
  boundary. Smaller holes are filled: light patches of a photo's or a texture's object (about 1 % of it
  each) are no holes, while a letter's counters (17 % and more of the letter in DejaVu Sans) and a cup's
  handle are.

Orientation follows the fill rules: outer boundaries have positive shoelace area on ``(x, y)`` (as
``extract_contour`` gives them), holes negative, so both the non-zero and the even-odd rule fill the object.
A part inside another part's hole (a dot in an O) is a part of its own.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
from scipy import ndimage
from skimage.measure import find_contours

from .contours import (
    _PAD,
    DEFAULT_MAX_PIXELS,
    _check_params,
    _smooth_closed,
    _trace,
    label_pieces,
    largest_traced,
    segment,
)
from .errors import ContourError
from .polygon import signed_area
from .strokes import Stroke

#: a hole smaller than this share of its part's area (inside its outer boundary) is filled
HOLE_FRACTION = 0.02

#: the role of a boundary in its part
Role = Literal["outer", "hole"]
#: one boundary of an artwork: ``(part, hole)``, hole None for the part's outer boundary (parts and their holes
#: numbered from 0, largest first, as ``shapemorph contour`` lists them and project files name them)
BoundaryRef = tuple[int, int | None]


@dataclass(frozen=True, eq=False)
class Part:
    """One connected piece of the object: its outer boundary and its holes.

    Attributes
    ----------
    outer : ndarray (M, 2)
        The outer boundary, positive shoelace area, in image pixel coordinates.
    holes : tuple of ndarray (K, 2)
        Each hole's boundary, negative shoelace area, largest first.
    """

    outer: np.ndarray
    holes: tuple[np.ndarray, ...] = ()


@dataclass(frozen=True, eq=False)
class Artwork:
    """The parts of an image's object, largest first (see the module docstring).

    Attributes
    ----------
    parts : tuple of Part
        At least one.
    image_size : tuple of int
        ``(width, height)`` of the image.
    n_specks : int
        Pieces of foreground dropped as specks.
    """

    parts: tuple[Part, ...]
    image_size: tuple[int, int]
    n_specks: int = 0

    def boundaries(self) -> list[tuple[np.ndarray, Role, int]]:
        """Every boundary as ``(outline, role, part index)``: each part's outer boundary, then its holes."""
        out: list[tuple[np.ndarray, Role, int]] = []
        for k, part in enumerate(self.parts):
            out.append((part.outer, "outer", k))
            out.extend((hole, "hole", k) for hole in part.holes)
        return out

    def refs(self) -> list[tuple[BoundaryRef, np.ndarray]]:
        """Every boundary with its reference ``(part, hole)``, in the order of :meth:`boundaries`."""
        out: list[tuple[BoundaryRef, np.ndarray]] = []
        for k, part in enumerate(self.parts):
            out.append(((k, None), part.outer))
            out.extend(((k, h), hole) for h, hole in enumerate(part.holes))
        return out

    def outline_of(self, ref: BoundaryRef) -> np.ndarray:
        """The boundary ``ref`` (``(part, hole)``, hole None for the outer boundary)."""
        part = self.parts[ref[0]]
        return part.outer if ref[1] is None else part.holes[ref[1]]

    def same_as(self, other: object) -> bool:
        """Whether ``other`` is an artwork of the very same boundaries (every coordinate equal) and size."""
        if not isinstance(other, Artwork) or other.image_size != self.image_size or len(other.parts) != len(self.parts):
            return False
        for p, q in zip(self.parts, other.parts):
            if len(p.holes) != len(q.holes) or not np.array_equal(p.outer, q.outer):
                return False
            if not all(np.array_equal(a, b) for a, b in zip(p.holes, q.holes)):
                return False
        return True

    @property
    def n_holes(self) -> int:
        """The holes of all parts."""
        return sum(len(p.holes) for p in self.parts)

    def mask(
        self, size: tuple[int, int] | None = None, rule: Literal["even-odd", "non-zero"] = "even-odd"
    ) -> np.ndarray:
        """The filled artwork as a boolean (H, W) array, a pixel inside when its centre is (``rule`` fills).

        Parameters
        ----------
        size : tuple of int, optional
            ``(width, height)``; default :attr:`image_size`.
        rule : {"even-odd", "non-zero"}
            How overlapping boundaries fill (with the orientation given here both fill the same).
        """
        width, height = self.image_size if size is None else size
        winding = np.zeros((height, width), np.int32)
        for outline, _role, _part in self.boundaries():
            inside = _inside(outline, width, height)
            winding += np.where(inside, 1 if signed_area(outline) > 0 else -1, 0).astype(np.int32)
        return (winding % 2 == 1) if rule == "even-odd" else winding != 0


def _inside(outline: np.ndarray, width: int, height: int) -> np.ndarray:
    """Pixels whose centre ``(j + 0.5, i + 0.5)`` is inside the closed polygon ``outline`` (exact test, on
    the polygon's bounding box only)."""
    from matplotlib.path import Path as PolygonPath

    inside = np.zeros((height, width), bool)
    lo = np.clip(np.floor(outline.min(axis=0)).astype(int), 0, [width, height])
    hi = np.clip(np.ceil(outline.max(axis=0)).astype(int) + 1, 0, [width, height])
    if np.any(hi <= lo):
        return inside
    yy, xx = np.mgrid[lo[1] : hi[1], lo[0] : hi[0]] + 0.5
    hits = PolygonPath(outline).contains_points(np.column_stack([xx.ravel(), yy.ravel()]))
    inside[lo[1] : hi[1], lo[0] : hi[0]] = hits.reshape(xx.shape)
    return inside


def extract_artwork(
    path_or_array: str | os.PathLike[str] | np.ndarray,
    *,
    threshold: float | None = None,
    invert: bool | None = None,
    smoothing: float = 1.0,
    min_area: int = 64,
    mirror: bool = False,
    max_pixels: int = DEFAULT_MAX_PIXELS,
    strokes: Sequence[Stroke] = (),
) -> Artwork:
    """Every part of the image's object and the holes of each, as closed sub-pixel outlines.

    Parameters
    ----------
    path_or_array, threshold, invert, smoothing, min_area, mirror, max_pixels, strokes
        As for :func:`~shapes_core.contours.extract_contour`; ``min_area`` (pixels) is also the smallest
        hole kept, with 0.5 % of the part's area.

    Returns
    -------
    Artwork
        The parts, largest first; each outline as ``extract_contour`` gives its one (evenly spaced vertices
        about one pixel apart when ``smoothing > 0``).

    Raises
    ------
    ContourError
        As ``extract_contour``: unreadable image, no object, an object smaller than ``min_area``, ...
    """
    threshold, invert, smoothing, min_area, mirror = _check_params(threshold, invert, smoothing, min_area, mirror)
    seg = segment(path_or_array, threshold, invert, mirror, max_pixels, strokes)
    feature, level = seg.feature, seg.level
    w, h = seg.size
    pieces = label_pieces(feature > level, min_area)
    kept = [k for k in np.argsort(-pieces.areas, kind="stable") if pieces.areas[k] >= pieces.speck_limit]
    parts = []
    for k in kept:
        rows, cols = pieces.window(k)
        mask = pieces.labels[rows, cols] == k + 1
        window = feature[rows, cols]
        origin = (cols.start, rows.start)
        outer = _smoothed(_trace(window, mask, level, origin), smoothing)
        hole_limit = max(min_area, HOLE_FRACTION * pieces.areas[k])
        parts.append(Part(outer, tuple(_holes(window, mask, level, origin, hole_limit, smoothing))))
    return Artwork(tuple(parts), (w, h), n_specks=len(pieces.areas) - len(kept))


def _smoothed(xy: np.ndarray, smoothing: float) -> np.ndarray:
    return _smooth_closed(xy, smoothing) if smoothing > 0 else xy


def _holes(
    feature: np.ndarray, mask: np.ndarray, level: float, origin: tuple[int, int], limit: float, smoothing: float
) -> list[np.ndarray]:
    """The holes of the part ``mask`` (in the window ``feature``) of ``limit`` pixels or more, largest first,
    each traced at ``level`` and smoothed, with negative shoelace area."""
    enclosed = ndimage.binary_fill_holes(mask) & ~mask
    labels, n = ndimage.label(enclosed)  # background is 4-connected where the foreground is 8-
    if n == 0:
        return []
    areas = np.bincount(labels.ravel(), minlength=n + 1)[1:]
    holes = []
    for k in np.argsort(-areas, kind="stable"):
        if areas[k] < limit:
            break
        hole = labels == k + 1
        holes.append(_trace_hole(feature, mask, hole, level, origin, smoothing))
    return holes


def _trace_hole(
    feature: np.ndarray,
    mask: np.ndarray,
    hole: np.ndarray,
    level: float,
    origin: tuple[int, int],
    smoothing: float,
) -> np.ndarray:
    """The boundary of one ``hole`` of the part ``mask``, traced on ``feature`` at ``level``.

    The field is the feature on the hole and the part pixels next to it, and full object elsewhere: its
    level set around the hole is the hole's edge, placed between pixels by the antialiased values as the
    outer boundary is (:func:`~shapes_core.contours._trace`), with nothing else to trace.
    """
    near = ndimage.binary_dilation(hole, structure=np.ones((3, 3), bool))
    solid = max(float(feature.max()), level + 1.0)
    field = np.where(near & (hole | mask), feature, solid)
    # the object's pixels (high) 8-connected, as the part was labelled: the hole's then 4-connected
    contours = find_contours(np.pad(field, _PAD, constant_values=solid), level, fully_connected="high")
    if not contours:
        raise ContourError(f"could not trace a hole at level {level:.4g}")
    xy = largest_traced(contours, origin)
    return np.ascontiguousarray(_smoothed(xy, smoothing)[::-1])  # holes turn the other way


__all__ = [
    "HOLE_FRACTION",
    "Artwork",
    "BoundaryRef",
    "Part",
    "Role",
    "extract_artwork",
]
