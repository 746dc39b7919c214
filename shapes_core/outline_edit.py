"""Outlines edited by hand: a keyframe's outline as a few control points instead of thousands of vertices.

An extracted outline has a vertex about every pixel (2,000 for a 600 px silhouette): far too many to drag.
:func:`control_points` simplifies it to a closed **control polygon** whose interpolating curve stays within
:data:`TOLERANCE_SHARE` of its size (at least a pixel) of the traced outline; :func:`outline_from_controls`
is that curve, a periodic cubic spline through the control points (chord-length parameter, C2 everywhere: no
corners appear where a point is dragged), sampled about a pixel apart like a traced outline. Editing moves,
adds (:func:`insert_control`) and deletes control points; the project saves the control points (a keyframe's
``edited_outline``) and the keyframe's outline is then :func:`outline_from_controls` of them instead of the
traced one (:func:`apply_outline_edit`): extraction options no longer change it, and removing the edit (the
app's *Reset outline*) brings the traced outline back.

The control points are in pixels of the image as extracted, like strokes and pins: after a mirror, of the
mirrored image (:func:`mirrored_controls` flips them with it).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from .errors import InvalidInputError, InvalidOptionError

if TYPE_CHECKING:
    from scipy.spatial import cKDTree

    from .topology import Artwork

# scipy and the topology module are imported where they are used: project files and the app's document load
# this module at start, before anything needs a spline

#: how far the curve through the control points may stray from the traced outline: this share of the
#: outline's bounding-box diagonal, at least :data:`MIN_TOLERANCE_PX` (a 350 px bird: 1.4 px, ~70 points)
TOLERANCE_SHARE = 0.004
MIN_TOLERANCE_PX = 1.0
#: control points :func:`control_points` starts from, spread evenly along the outline
START_POINTS = 8
#: most control points of a simplified outline (and of a saved edit)
MAX_CONTROL_POINTS = 400
#: fewest control points of an edited outline (a triangle's worth)
MIN_CONTROL_POINTS = 3
#: spline samples per control-point span used to measure the curve (and to find where a click lies on it)
_SPAN_SAMPLES = 24


def outline_from_controls(controls: ArrayLike, spacing: float = 1.0) -> np.ndarray:
    """The closed curve through ``controls``, sampled every ``spacing`` pixels of arc length.

    Parameters
    ----------
    controls : array_like of shape (K, 2)
        Control points in order around the outline (K >= 3, the first not repeated at the end).
    spacing : float
        Distance between consecutive samples (about one pixel, like a traced outline).

    Returns
    -------
    ndarray of shape (M, 2)
        The outline, the first sample at ``controls[0]``, in the controls' direction.

    Raises
    ------
    InvalidInputError
        Fewer than 3 points, non-finite values, two consecutive points equal, or no area.
    """
    pts = _checked_points(controls)
    dense, _ = _dense_curve(pts, _SPAN_SAMPLES)
    dense = np.vstack([dense, dense[:1]])  # closed, so that the last step is as long as the others
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(dense, axis=0), axis=1))])
    n = max(MIN_CONTROL_POINTS, int(np.ceil(arc[-1] / spacing)))
    at = np.linspace(0.0, arc[-1], n, endpoint=False)
    outline = np.column_stack([np.interp(at, arc, dense[:, 0]), np.interp(at, arc, dense[:, 1])])
    if abs(_signed_area(outline)) < 1.0:
        raise InvalidInputError("the edited outline has no area (its points lie on a line)")
    return outline


def control_points(outline: ArrayLike, tolerance: float | None = None) -> np.ndarray:
    """A few outline points whose curve (:func:`outline_from_controls`) stays within ``tolerance`` of it.

    Starts from :data:`START_POINTS` points evenly spread by arc length and, while a span between two control
    points strays further than ``tolerance`` from the outline (either way: the outline from the curve, or
    the curve from the outline), adds the outline point of that span furthest from the curve, up to
    :data:`MAX_CONTROL_POINTS` in all.

    Parameters
    ----------
    outline : array_like of shape (M, 2)
        A closed outline (the first vertex not repeated), e.g. a traced one (about a pixel apart).
    tolerance : float, optional
        Largest distance, in pixels, between the outline and the curve through the control points (default:
        :data:`TOLERANCE_SHARE` of the outline's bounding-box diagonal, at least :data:`MIN_TOLERANCE_PX`).

    Returns
    -------
    ndarray of shape (K, 2)
        Points of ``outline`` (its vertex 0 first), in its order.
    """
    xy = np.asarray(outline, dtype=float)
    if xy.ndim != 2 or xy.shape[1] != 2 or len(xy) < MIN_CONTROL_POINTS or not np.all(np.isfinite(xy)):
        raise InvalidInputError(f"an outline of at least {MIN_CONTROL_POINTS} finite (x, y) points is needed")
    if tolerance is None:
        tolerance = max(MIN_TOLERANCE_PX, TOLERANCE_SHARE * float(np.linalg.norm(np.ptp(xy, axis=0))))
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(xy, axis=0), axis=1))])
    start = min(START_POINTS, len(xy))
    chosen = np.unique(np.searchsorted(arc, np.linspace(0.0, arc[-1], start, endpoint=False)))
    chosen = chosen[chosen < len(xy)]
    from scipy.spatial import cKDTree

    outline_tree = cKDTree(xy)
    while len(chosen) < MAX_CONTROL_POINTS:
        add = _points_to_add(xy, chosen, outline_tree, tolerance)
        if add.size == 0:
            break
        chosen = np.union1d(chosen, add[: MAX_CONTROL_POINTS - len(chosen)])
    return xy[chosen].copy()


def _points_to_add(xy: np.ndarray, chosen: np.ndarray, outline_tree: cKDTree, tolerance: float) -> np.ndarray:
    """One new outline index for every span of ``chosen`` whose curve strays more than ``tolerance``."""
    from scipy.spatial import cKDTree

    dense, span_of_sample = _dense_curve(xy[chosen], _SPAN_SAMPLES)
    curve_tree = cKDTree(dense)
    off_outline = outline_tree.query(dense)[0]  # the curve's distance from the outline, per curve sample
    off_curve = curve_tree.query(xy)[0]  # each outline vertex's distance from the curve
    k = len(chosen)
    # the span each outline vertex lies in: between chosen[j] and chosen[j + 1] (the last wraps around)
    span_of_vertex = (np.searchsorted(chosen, np.arange(len(xy)), side="right") - 1) % k
    worst_vertex = np.zeros(k)
    np.maximum.at(worst_vertex, span_of_vertex, off_curve)
    worst_curve = np.zeros(k)
    np.maximum.at(worst_curve, span_of_sample, off_outline)
    bad = np.flatnonzero(np.maximum(worst_vertex, worst_curve) > tolerance)
    if bad.size == 0:
        return bad
    # in each bad span its vertex furthest from the curve; where that one is near the curve (the curve strays,
    # not the outline), the span's middle vertex
    m = len(xy)
    order = np.lexsort((-off_curve, span_of_vertex))
    candidates = order[np.searchsorted(span_of_vertex[order], bad)]
    start, end = chosen[bad], chosen[(bad + 1) % k]
    middle = (start + ((end - start) % m) // 2) % m
    add = np.where(off_curve[candidates] > tolerance, candidates, middle)
    return np.unique(add[~np.isin(add, chosen)])


def insert_control(controls: ArrayLike, point: ArrayLike) -> tuple[np.ndarray, int]:
    """``controls`` with ``point`` added in the span of the curve nearest to it.

    Returns
    -------
    controls : ndarray of shape (K + 1, 2)
    index : int
        Where the new point is in the returned array.
    """
    pts = _checked_points(controls)
    dense, span_of_sample = _dense_curve(pts, _SPAN_SAMPLES)
    nearest = int(np.argmin(np.linalg.norm(dense - np.asarray(point, float), axis=1)))
    index = int(span_of_sample[nearest]) + 1
    return np.insert(pts, index, np.asarray(point, float), axis=0), index


def curve_distance(controls: ArrayLike, point: ArrayLike) -> float:
    """Distance from ``point`` to the curve through ``controls`` (pixels, to within a few tenths: measured to
    samples of the curve, for picking it with a pointer)."""
    dense, _ = _dense_curve(_checked_points(controls), _SPAN_SAMPLES)
    return float(np.min(np.linalg.norm(dense - np.asarray(point, float), axis=1)))


def mirrored_controls(controls: ArrayLike, width: int) -> np.ndarray:
    """The control points flipped left-right with an image ``width`` pixels wide, as a mirror flips a traced
    outline (``x -> width - x``: outline coordinates put pixel ``c``'s centre at ``c + 0.5``)."""
    pts = np.array(controls, dtype=float).reshape(-1, 2)
    pts[:, 0] = width - pts[:, 0]
    return pts


def apply_outline_edit(
    outline: np.ndarray, artwork: Artwork | None, controls: ArrayLike | None
) -> tuple[np.ndarray, Artwork | None]:
    """A keyframe's outline and artwork with its edit: the main part's outer boundary replaced by the curve
    through ``controls`` (its holes and the other parts stay as traced); unchanged without an edit."""
    if controls is None or np.size(controls) == 0:
        return outline, artwork
    from .topology import Artwork, Part

    edited = outline_from_controls(controls)
    if artwork is None:
        return edited, None
    main = artwork.parts[0]
    parts = (Part(edited, main.holes), *artwork.parts[1:])
    return edited, Artwork(parts, artwork.image_size, artwork.n_specks)


def checked_outline_edit(value: Any, where: str) -> tuple:
    """A saved edit as a tuple of ``(x, y)`` float pairs (empty: no edit), validated.

    Raises
    ------
    InvalidOptionError
        Not a list of 3 .. :data:`MAX_CONTROL_POINTS` finite ``[x, y]`` pairs, or a curve with no area or
        with two consecutive points equal.
    """
    expected = f"a list of {MIN_CONTROL_POINTS} to {MAX_CONTROL_POINTS} points [x, y] (an empty list: no edit)"
    if value is None:
        return ()
    if isinstance(value, (str, bytes, dict)) or not hasattr(value, "__len__"):
        raise InvalidOptionError(where, expected, value)
    if len(value) == 0:
        return ()
    try:
        pts = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise InvalidOptionError(where, expected, value) from None
    if pts.ndim != 2 or pts.shape[1] != 2 or not MIN_CONTROL_POINTS <= len(pts) <= MAX_CONTROL_POINTS:
        raise InvalidOptionError(where, expected, value)
    try:
        outline_from_controls(pts)
    except InvalidInputError as exc:
        raise InvalidOptionError(where, f"{expected}: {exc}", value) from None
    return tuple((float(x), float(y)) for x, y in pts)


def _checked_points(controls: ArrayLike) -> np.ndarray:
    pts = np.asarray(controls, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 2 or len(pts) < MIN_CONTROL_POINTS:
        raise InvalidInputError(f"an edited outline needs at least {MIN_CONTROL_POINTS} points (x, y)")
    if not np.all(np.isfinite(pts)):
        raise InvalidInputError("an edited outline's points must be finite numbers")
    if np.any(np.linalg.norm(pts - np.roll(pts, -1, axis=0), axis=1) < 1e-6):
        raise InvalidInputError("two consecutive points of the edited outline are at the same place")
    return pts


def _dense_curve(pts: np.ndarray, per_span: int) -> tuple[np.ndarray, np.ndarray]:
    """The periodic spline through ``pts`` at ``per_span`` samples per span (closed: the first sample is not
    repeated), and the span of every sample."""
    from scipy.interpolate import CubicSpline

    closed = np.vstack([pts, pts[:1]])
    t = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(closed, axis=0), axis=1))])
    spline = CubicSpline(t, closed, bc_type="periodic")
    frac = np.arange(per_span) / per_span
    at = (t[:-1, None] + frac[None, :] * np.diff(t)[:, None]).ravel()
    return spline(at), np.repeat(np.arange(len(pts)), per_span)


def _signed_area(xy: np.ndarray) -> float:
    x, y = xy[:, 0], xy[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


__all__ = [
    "MAX_CONTROL_POINTS",
    "MIN_CONTROL_POINTS",
    "MIN_TOLERANCE_PX",
    "TOLERANCE_SHARE",
    "apply_outline_edit",
    "checked_outline_edit",
    "control_points",
    "curve_distance",
    "insert_control",
    "mirrored_controls",
    "outline_from_controls",
]
