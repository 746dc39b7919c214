"""Ground-floor closed-polygon geometry: signed area, area centroid, perimeter, arc-length sampling and
resampling, mean-value coordinates, and fast self-intersection detection.

Conventions
-----------
A polygon is an ndarray of shape ``(M, 2)`` of float ``(x, y)`` vertices; it is closed implicitly (the first
vertex is *not* repeated at the end). Edge ``k`` joins vertex ``k`` to vertex ``(k + 1) % M``, so edge
``M - 1`` is the closing edge back to vertex 0. "Counter-clockwise" means counter-clockwise in math
orientation of the numbers as given (y up), which is a **positive** :func:`signed_area`; outlines in image
coordinates (y down) that are positive therefore look clockwise on screen (see :mod:`shapes_core.contours`).

Self-intersection
-----------------
:func:`self_intersections` reports every pair of edges ``(i, j)``, ``i < j``, whose closed segments have a
point in common -- a proper crossing, a vertex touching another edge or vertex, or a collinear overlap --
except pairs of *adjacent* edges, which always share their common vertex (this includes the closing pair
``(0, M - 1)``). Zero-length edges (a vertex repeated consecutively, also across the wrap-around) are
dropped before the test: the edges on either side of a run of repeated vertices count as adjacent, and a
zero-length edge is never reported itself (a repeated vertex that touches another edge is reported through
its non-degenerate neighbours). Note that the adjacency exclusion also hides a zero-angle *spike*
(``A -> B -> A``): two adjacent edges folding back onto each other are not reported.

Algorithm
---------
1. **Broad phase** (sort and sweep, vectorised). Every edge gets its axis-aligned bounding box. The edges are
   sorted by the box minimum along a sweep axis; for each edge ``np.searchsorted`` gives the range of later
   edges whose minimum is ``<=`` its maximum, i.e. whose boxes overlap it along the axis. The sweep axis (x or
   y) is the one giving fewer candidate pairs (both counts are computed exactly, which costs one extra sort).
   The candidate pairs are expanded with ``np.repeat`` / ``cumsum`` in chunks of at most
   :data:`PAIR_CHUNK` pairs, so memory stays bounded even in the quadratic worst case, and filtered by
   overlap along the other axis and by adjacency.
2. **Narrow phase**: the textbook segment test on the survivors -- the segments intersect iff each separates
   the endpoints of the other strictly (a proper crossing), or an endpoint of one lies on the other (touching,
   including collinear overlap) -- evaluated with four orientation determinants per pair.

There are no Python loops over edges or points; only over the few memory chunks, and in
:func:`crossing_frames` over batches of frames (small frames share one sweep, frame ``f`` being mapped to its
own disjoint band of the sweep axis). A smooth simple outline gives ``O(M)`` candidate pairs, so the cost is
dominated by an ``O(M log M)`` sort; a polygon whose edges all overlap each other (e.g. a ``{M/k}`` star)
has ``O(M^2)`` true intersections anyway.

Robustness
----------
Let ``s`` be the largest absolute coordinate of the polygon and ``delta = ORIENT_EPS * s``
(:data:`ORIENT_EPS` ``= 1e-12``, some 4500 rounding units of its coordinates). The
orientation ``orient(a, b, c) = (b - a) x (c - a) = ux vy - uy vx`` is evaluated in float64 and treated as
**zero** when ``|orient| <= delta (|ux| + |uy| + |vx| + |vy|)``, the most it can change when any of the three
points moves by ``delta`` in each coordinate: a point within about ``delta`` of a line counts as on it.
Because ``|ux|, |uy| <= 2 s``, this band is over a thousand times Shewchuk's forward error bound
``3.3e-16 (|ux vy| + |uy vx|)`` of the float evaluation, so every nonzero sign is certain and an orientation
that rounding could flip is always read as collinear. "On the segment" also asks the point to lie in the
segment's bounding box widened by ``delta``; the broad phase uses the same widening, and an edge no longer than
``delta`` in both coordinates counts as zero-length. The test therefore errs on the side of reporting an
intersection for configurations within about ``delta`` of touching (for instance a vertex computed as
``a + t (b - a)``, which rounding leaves on either side of edge ``a b``), and never misses a real one.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike

from .errors import InvalidInputError

__all__ = [
    "signed_area",
    "area_centroid",
    "polygon_length",
    "radius_of_gyration",
    "outline_size",
    "arc_fractions",
    "sample_closed",
    "nearest_fractions",
    "outline_to_morph_parameter",
    "morph_parameter_to_outline",
    "resample_closed",
    "mean_value_coordinates",
    "self_intersections",
    "is_simple",
    "crossing_frames",
    "MIN_AREA_RATIO",
    "MIN_AREA_SHARE",
    "ORIENT_EPS",
    "PAIR_CHUNK",
    "BATCH_EDGES",
]

#: a polygon whose area is below this fraction of its squared length is treated as having zero area
MIN_AREA_RATIO = 1e-8
#: relative tolerance: points within ``ORIENT_EPS`` times the polygon's largest absolute coordinate of a line
#: or box count as on it (see the module docstring)
ORIENT_EPS = 1e-12
#: most candidate edge pairs expanded at once (bounds the memory of the broad phase to some tens of MB)
PAIR_CHUNK = 1 << 17
#: :func:`crossing_frames` sweeps consecutive frames together up to about this many edges in all
BATCH_EDGES = 1 << 13


# ------------------------------------------------------------------ area
#: :func:`outline_size` counts the square root of the area as at least this share of the radius of gyration
#: (a circle has 1.77, a galloping horse about 1.4, a thin letter I about 0.6): an outline that crosses itself
#: can cancel its own area, and would otherwise be scaled up without bound
MIN_AREA_SHARE = 0.3


def outline_size(beta: np.ndarray) -> np.ndarray:
    """The size a morph gives an outline: the geometric mean of its radius of gyration ``r``
    (:func:`radius_of_gyration`, its extent) and the square root of its |area| ``A`` (its mass), the latter
    floored at :data:`MIN_AREA_SHARE` ``r``: ``sqrt(r max(sqrt(A), 0.3 r))``, shape ``(...)``.

    Either alone misleads between dissimilar shapes: a horse becoming a fish keeps a monotone radius of
    gyration while its area swells 15 % past both (the legs go, the body fills in), and the area of an
    outline that folds cancels. The geometric mean halves both errors in log size; it is equivariant to
    scaling and invariant to translation and rotation, like both.
    """
    r = radius_of_gyration(beta)
    root_area = np.sqrt(np.abs(signed_area(beta)))
    return np.sqrt(r * np.maximum(root_area, MIN_AREA_SHARE * r))


def signed_area(xy: ArrayLike) -> np.ndarray | float:
    """Signed (shoelace) area of closed polygons.

    Parameters
    ----------
    xy : array_like, shape (..., M, 2)
        Vertices ``(x, y)`` of one or more closed polygons (first vertex not repeated), batched over any
        leading axes.

    Returns
    -------
    ndarray or float, shape (...)
        The signed area (a float64 scalar for a single polygon): positive when the vertices run
        counter-clockwise in math orientation of the numbers (y up), negative when clockwise; zero for fewer
        than three vertices. The sum is taken relative to the vertex mean, which keeps it accurate for
        polygons far from the origin.

    Examples
    --------
    >>> float(signed_area([[0, 0], [1, 0], [1, 1], [0, 1]]))      # counter-clockwise unit square
    1.0
    """
    xy = np.asarray(xy, dtype=float)
    if xy.ndim < 2 or xy.shape[-1] != 2:
        raise InvalidInputError(f"polygons must have shape (..., M, 2), got {xy.shape}")
    if xy.shape[-2] == 0:
        return np.zeros(xy.shape[:-2])[()]
    b = xy - xy.mean(axis=-2, keepdims=True)
    nxt = np.roll(b, -1, axis=-2)
    return (0.5 * np.sum(b[..., 0] * nxt[..., 1] - nxt[..., 0] * b[..., 1], axis=-1))[()]


def area_centroid(beta: np.ndarray) -> np.ndarray:
    """Area centroid of closed polygons ``beta`` of shape ``(..., N, 2)``; returns shape ``(..., 2)``.

    Computed relative to the vertex mean, which keeps it accurate for outlines far from the origin. A polygon
    whose net signed area (nearly) vanishes, such as a figure-eight that an extreme morph may pass through,
    has no area centroid: the vertex mean is returned for it instead of dividing by zero.
    """
    mean = beta.mean(axis=-2, keepdims=True)
    b = beta - mean
    nxt = np.roll(b, -1, axis=-2)
    cross = b[..., 0] * nxt[..., 1] - nxt[..., 0] * b[..., 1]
    area = 0.5 * cross.sum(axis=-1)
    scale = np.sum(np.linalg.norm(nxt - b, axis=-1), axis=-1) ** 2  # squared perimeter
    ok = np.abs(area) > MIN_AREA_RATIO * scale
    c = np.einsum("...k,...ki->...i", cross, b + nxt) / (6.0 * np.where(ok, area, 1.0)[..., None])
    return np.where(ok[..., None], c, 0.0) + mean[..., 0, :]


def polygon_length(beta: np.ndarray) -> np.ndarray:
    """Perimeter of closed polygons ``beta`` of shape ``(..., N, 2)``; returns shape ``(...)``."""
    return np.linalg.norm(np.roll(beta, -1, axis=-2) - beta, axis=-1).sum(axis=-1)


def radius_of_gyration(beta: np.ndarray) -> np.ndarray:
    """Root-mean-square distance of the points of closed polygons ``beta`` (shape ``(..., N, 2)``) from their
    mean, the mean taken over the outline by arc length (not over the vertices): shape ``(...)``.

    A size of an outline that follows its extent: the same for any vertex density along the same polygon,
    ``r`` for a circle of radius ``r``, ``s / sqrt(3)`` for a square of side ``s``; equivariant to scaling,
    invariant to translation and rotation, and positive for any polygon of positive length.
    """
    a = np.asarray(beta, dtype=float)
    b = np.roll(a, -1, axis=-2)
    seg = np.linalg.norm(b - a, axis=-1)
    total = seg.sum(axis=-1)
    centre = np.sum(0.5 * (a + b) * seg[..., None], axis=-2) / total[..., None]
    a, b = a - centre[..., None, :], b - centre[..., None, :]
    # integral of |p|^2 along a segment from a to b: |b - a| (|a|^2 + a.b + |b|^2) / 3
    second = np.sum(seg * (np.sum(a * a, -1) + np.sum(a * b, -1) + np.sum(b * b, -1)), axis=-1) / 3.0
    return np.sqrt(second / total)


def arc_fractions(beta: np.ndarray) -> np.ndarray:
    """Arc-length fraction of each vertex of a closed polygon ``beta`` (shape (M, 2)) from vertex 0: shape (M,).

    The inverse of :func:`sample_closed`: ``sample_closed(beta, arc_fractions(beta))`` is ``beta``.
    """
    seg = np.linalg.norm(np.roll(beta, -1, axis=0) - beta, axis=1)
    return np.concatenate([[0.0], np.cumsum(seg[:-1])]) / seg.sum()


def sample_closed(poly: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Points of a closed polygon at arc-length fractions ``u``.

    Parameters
    ----------
    poly : ndarray of shape (M, 2)
        Closed polygon (the edge from the last vertex back to the first is implied), trusted.
    u : ndarray of shape (...)
        Arc-length fractions; ``u = 0`` is ``poly[0]``, ``u = 1`` is ``poly[0]`` again, taken modulo 1.

    Returns
    -------
    ndarray of shape (..., 2)
        The points, by linear interpolation along the edges.
    """
    closed = np.vstack([poly, poly[:1]])
    seg = np.linalg.norm(np.diff(closed, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    target = np.mod(u, 1.0) * s[-1]
    idx = np.clip(np.searchsorted(s, target, side="right") - 1, 0, len(seg) - 1)
    # zero-length edges never get picked as idx by searchsorted(side="right"), except a trailing one
    frac = np.where(seg[idx] > 0, (target - s[idx]) / np.where(seg[idx] > 0, seg[idx], 1.0), 0.0)
    return closed[idx] + frac[..., None] * (closed[idx + 1] - closed[idx])


def nearest_fractions(poly: np.ndarray, points: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Arc-length fractions of the points of a closed polygon nearest to ``points``, and their distances.

    Parameters
    ----------
    poly : ndarray of shape (M, 2)
        Closed polygon (trusted).
    points : array_like of shape (P, 2)

    Returns
    -------
    fractions : ndarray of shape (P,)
        In ``[0, 1)``: ``sample_closed(poly, fractions)`` are the nearest points.
    distances : ndarray of shape (P,)
    """
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    a = poly
    edge = np.roll(poly, -1, axis=0) - a
    seg = np.linalg.norm(edge, axis=1)
    start = np.concatenate([[0.0], np.cumsum(seg[:-1])])
    edge_sq = np.where(seg > 0, seg * seg, 1.0)
    rel = pts[:, None, :] - a[None]  # (P, M, 2)
    w = np.clip(np.einsum("pmk,mk->pm", rel, edge) / edge_sq, 0.0, 1.0)
    gap = np.linalg.norm(rel - w[..., None] * edge[None], axis=2)
    best = np.argmin(gap, axis=1)
    rows = np.arange(len(pts))
    fractions = (start[best] + w[rows, best] * seg[best]) / seg.sum()
    return np.mod(fractions, 1.0), gap[rows, best]


def _extended(params):
    """``params`` of shape (N,) with the wrap-around value ``params[0] + 1`` appended."""
    return np.append(params, params[0] + 1.0)


def outline_to_morph_parameter(fractions: np.ndarray, params: np.ndarray) -> np.ndarray:
    """Morph parameters ``tau`` in ``[0, N)`` of points at arc-length ``fractions`` of a keyframe outline.

    ``params`` (shape (N,), increasing, less than one turn) are the arc-length fractions of the keyframe's
    N samples; the map from ``tau`` to arc length is linear between samples.
    """
    n = params.shape[0]
    ext = _extended(params)
    x = np.mod(fractions - params[0], 1.0) + params[0]
    return np.clip(np.interp(x, ext, np.arange(n + 1.0)), 0.0, np.nextafter(float(n), 0.0))


def morph_parameter_to_outline(tau: np.ndarray, params: np.ndarray) -> np.ndarray:
    """Arc-length fractions on a keyframe outline of morph parameters ``tau`` (inverse of the map above)."""
    n = params.shape[0]
    return np.interp(tau, np.arange(n + 1.0), _extended(params))


def resample_closed(xy: ArrayLike, n_points: int) -> np.ndarray:
    """A closed polygon resampled to ``n_points`` vertices evenly spaced by arc length.

    Parameters
    ----------
    xy : array_like of shape (M, 2)
        Vertices of a closed polygon, the closing vertex not repeated (trusted: the shape space validates and
        orients outlines with :func:`~shapes_core.shape_space.srv.prepare_outline` first).
    n_points : int
        Number of vertices wanted (3 or more).

    Returns
    -------
    ndarray of shape (n_points, 2)
        Vertex ``k`` lies at arc-length fraction ``k / n_points`` from the first vertex of ``xy``; the
        orientation is that of ``xy``.
    """
    if isinstance(n_points, bool) or int(n_points) != n_points or n_points < 3:
        raise InvalidInputError(f"n_points must be an integer >= 3, got {n_points!r}")
    return sample_closed(np.asarray(xy, dtype=float), np.arange(int(n_points)) / int(n_points))


# ------------------------------------------------------------------ mean-value coordinates
def mean_value_coordinates(points: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    """Mean-value coordinates of points with respect to a closed polygon (Floater 2003).

    The weight of vertex ``k`` is ``(tan(alpha_{k-1} / 2) + tan(alpha_k / 2)) / r_k``, normalised to sum to one,
    where ``r_k`` is the distance from the point to vertex ``k`` and ``alpha_k`` the signed angle at the point
    of edge ``k``. They are smooth inside any simple polygon, linear on its edges, and have linear precision.

    Parameters
    ----------
    points : ndarray of shape (K, 2)
        The points (trusted: finite).
    polygon : ndarray of shape (N, 2)
        A closed polygon, the closing vertex not repeated.

    Returns
    -------
    ndarray of shape (K, N)
        Rows sum to one and reproduce the point: ``coords @ polygon == points`` (linear precision). A point on
        an edge gets the edge's linear interpolation, a point on a vertex that vertex's unit row (the formula
        is singular there: pixel centres do fall on the edges of traced outlines).
    """
    d = polygon[None, :, :] - points[:, None, :]  # (K, N, 2)
    r = np.hypot(d[..., 0], d[..., 1])
    d_next = np.roll(d, -1, axis=1)
    r_next = np.roll(r, -1, axis=1)
    cross = d[..., 0] * d_next[..., 1] - d[..., 1] * d_next[..., 0]
    dot = (d * d_next).sum(axis=-1)
    with np.errstate(divide="ignore", invalid="ignore"):
        tan_half = cross / (r * r_next + dot)  # tan(alpha_k / 2), alpha_k the angle at the point of edge k
        tan_half = np.where(np.isfinite(tan_half), tan_half, 0.0)
        w = (np.roll(tan_half, 1, axis=1) + tan_half) / r
    w = np.where(np.isfinite(w), w, 0.0)
    total = w.sum(axis=1, keepdims=True)
    coords = w / np.where(np.abs(total) > 1e-300, total, 1.0)
    # a point on an edge (an angle of pi: the formula divides by zero) is the edge's linear interpolation
    scale = r * r_next
    on_edge = (np.abs(cross) <= 1e-12 * np.maximum(scale, 1e-300)) & (dot < 0)
    rows, edges = np.nonzero(on_edge)
    if rows.size:
        n = polygon.shape[0]
        coords[rows] = 0.0
        t = r[rows, edges] / (r[rows, edges] + r_next[rows, edges])
        coords[rows, edges] = 1.0 - t
        coords[rows, (edges + 1) % n] = t
    on_vertex = r < 1e-9
    hit = np.flatnonzero(on_vertex.any(axis=1))
    if hit.size:
        coords[hit] = on_vertex[hit].astype(float)
    return coords


# ------------------------------------------------------------------ self-intersection: the flat core
def _orient_sign(ax, ay, bx, by, cx, cy, slack):
    """Sign (-1, 0, 1, int8) of ``(b - a) x (c - a)``, zero within ``slack * (|ux| + |uy| + |vx| + |vy|)``.

    ``u = b - a``, ``v = c - a``; the band is the most the determinant changes when any of the three points
    moves by ``slack`` in each coordinate (see the module docstring).
    """
    ux, uy, vx, vy = bx - ax, by - ay, cx - ax, cy - ay
    det = ux * vy - uy * vx
    tol = slack * (np.abs(ux) + np.abs(uy) + np.abs(vx) + np.abs(vy))
    return (det > tol).astype(np.int8) - (det < -tol).astype(np.int8)


def _segments_meet(p, q, r, s, slack):
    """Whether closed segments ``p q`` and ``r s`` (arrays of shape (K, 2)) have a point in common.

    ``slack`` (shape (K,)) widens the orientation zero band and the bounding boxes of the "endpoint on the
    other segment" tests (see :func:`_orient_sign`).
    """
    px, py, qx, qy = p[:, 0], p[:, 1], q[:, 0], q[:, 1]
    rx, ry, sx, sy = r[:, 0], r[:, 1], s[:, 0], s[:, 1]
    d1 = _orient_sign(rx, ry, sx, sy, px, py, slack)  # p against line r s
    d2 = _orient_sign(rx, ry, sx, sy, qx, qy, slack)  # q against line r s
    d3 = _orient_sign(px, py, qx, qy, rx, ry, slack)  # r against line p q
    d4 = _orient_sign(px, py, qx, qy, sx, sy, slack)  # s against line p q
    hit = (d1 * d2 < 0) & (d3 * d4 < 0)  # proper crossing

    def within(tx, ty, ax, ay, bx, by):
        return (
            (np.minimum(ax, bx) - slack <= tx)
            & (tx <= np.maximum(ax, bx) + slack)
            & (np.minimum(ay, by) - slack <= ty)
            & (ty <= np.maximum(ay, by) + slack)
        )

    hit |= (d1 == 0) & within(px, py, rx, ry, sx, sy)
    hit |= (d2 == 0) & within(qx, qy, rx, ry, sx, sy)
    hit |= (d3 == 0) & within(rx, ry, px, py, qx, qy)
    hit |= (d4 == 0) & within(sx, sy, px, py, qx, qy)
    return hit


def _candidate_counts(lo, hi):
    """Sort order by ``lo`` and, per sorted edge, how many later edges have ``lo <=`` its ``hi``."""
    order = np.argsort(lo, kind="stable")
    lo_s = lo[order]
    stop = np.searchsorted(lo_s, hi[order], side="right")
    counts = np.maximum(stop - np.arange(1, lo.size + 1), 0)
    return order, counts


def _intersecting_pairs(p, q, group, pos, length, slack, first_only=False):
    """Intersecting non-adjacent pairs among non-degenerate edges ``p -> q`` (flat arrays of shape (N, 2)).

    Edge ``e`` belongs to polygon ``group[e]`` (``group`` non-decreasing, values ``0 .. G-1``) at position
    ``pos[e]`` of that polygon's cyclic list of ``length[group[e]]`` non-degenerate edges; ``slack[e]`` is the
    box widening of its polygon. Returns two int arrays ``(a, b)`` of flat edge indices, ``a < b``, one entry
    per intersecting pair (unordered), pairs never spanning two polygons. With ``first_only`` the caller only
    needs *which* polygons have a hit: candidate pairs of polygons already known to cross are dropped before
    the narrow phase of later chunks, and the pairs returned are then not all of them.
    """
    n = p.shape[0]
    empty = np.zeros(0, dtype=np.intp)
    if n < 2:
        return empty, empty
    xmin = np.minimum(p[:, 0], q[:, 0])
    xmax = np.maximum(p[:, 0], q[:, 0]) + slack
    ymin = np.minimum(p[:, 1], q[:, 1])
    ymax = np.maximum(p[:, 1], q[:, 1]) + slack

    n_groups = int(group[-1]) + 1
    if n_groups > 1:
        # Map polygon g to the band [3g, 3g + 1] of the sweep axis. Every step is a correctly rounded monotone
        # operation, so "lo_b <= hi_a" within a polygon survives the mapping (it can only gain candidates from
        # lost precision, never lose one), and different polygons never overlap.
        starts = np.flatnonzero(np.diff(group, prepend=-1))  # polygons are contiguous runs of edges
        run = np.diff(np.append(starts, n))
        off = np.repeat(3.0 * group[starts], run)

        def banded(lo, hi):
            glo = np.repeat(np.minimum.reduceat(lo, starts), run)
            width = np.maximum.reduceat(hi, starts) - np.minimum.reduceat(lo, starts)
            width = np.repeat(np.where(width > 0, width, 1.0), run)
            return (lo - glo) / width + off, (hi - glo) / width + off

        kx, ky = banded(xmin, xmax), banded(ymin, ymax)
    else:
        kx, ky = (xmin, xmax), (ymin, ymax)

    order_x, counts_x = _candidate_counts(*kx)
    order_y, counts_y = _candidate_counts(*ky)
    if counts_y.sum() < counts_x.sum():
        order, counts = order_y, counts_y
        o_lo, o_hi = xmin[order], xmax[order]  # the other axis, in sweep order
    else:
        order, counts = order_x, counts_x
        o_lo, o_hi = ymin[order], ymax[order]

    cum = np.cumsum(counts)
    total = int(cum[-1])
    found_a, found_b = [], []
    done = np.zeros(n_groups, dtype=bool) if first_only else None
    r0 = 0
    while r0 < n:
        base = int(cum[r0 - 1]) if r0 else 0
        if base >= total:
            break
        r1 = max(int(np.searchsorted(cum, base + PAIR_CHUNK, side="right")), r0 + 1)
        c = counts[r0:r1]
        m = int(c.sum())
        if m:
            rows = np.arange(r0, r1)
            a = np.repeat(rows, c)
            starts = np.repeat(np.cumsum(c) - c, c)
            b = a + 1 + (np.arange(m) - starts)
            keep = (o_lo[b] <= o_hi[a]) & (o_lo[a] <= o_hi[b])
            a, b = order[a[keep]], order[b[keep]]
            if done is not None:
                keep = ~done[group[a]]
                a, b = a[keep], b[keep]
            # adjacency in the cyclic list of non-degenerate edges (same polygon guaranteed by the sweep)
            gap = np.abs(pos[a] - pos[b])
            keep = (gap != 1) & (gap != length[group[a]] - 1)
            a, b = a[keep], b[keep]
            if a.size:
                hit = _segments_meet(p[a], q[a], p[b], q[b], slack[a])
                a, b = a[hit], b[hit]
                if a.size:
                    found_a.append(np.minimum(a, b))
                    found_b.append(np.maximum(a, b))
                    if done is not None:
                        done[group[a]] = True
        r0 = r1
    if not found_a:
        return empty, empty
    return np.concatenate(found_a), np.concatenate(found_b)


def _prepare(polygons):
    """Flatten polygons into the non-degenerate edges of :func:`_intersecting_pairs`.

    ``polygons`` is a list of (M_f, 2) float arrays or one (G, M, 2) array; vectorised over all of them.
    Returns ``(p, q, group, pos, length, slack, edge_index)``; ``edge_index`` is each flat edge's index in its
    own polygon.
    """
    if isinstance(polygons, np.ndarray):
        sizes = np.full(polygons.shape[0], polygons.shape[1], dtype=np.intp)
    else:
        sizes = np.array([xy.shape[0] for xy in polygons], dtype=np.intp)
    n_groups = sizes.size
    if len(set(sizes.tolist())) == 1:
        allxy = np.asarray(polygons) if isinstance(polygons, np.ndarray) else np.stack(polygons)  # (G, M, 2)
        nxt = np.roll(allxy, -1, axis=1).reshape(-1, 2)
        scale = np.abs(allxy).max(axis=(1, 2)) if sizes[0] else np.zeros(n_groups)
        allxy = allxy.reshape(-1, 2)
    else:
        allxy = np.concatenate(polygons) if n_groups else np.zeros((0, 2))
        first = np.cumsum(sizes) - sizes
        nxt_idx = np.arange(allxy.shape[0]) + 1
        last = first + sizes - 1
        nonempty = sizes > 0
        nxt_idx[last[nonempty]] = first[nonempty]
        nxt = allxy[nxt_idx]
        scale = np.zeros(n_groups)
        if np.any(nonempty):
            scale[nonempty] = np.maximum.reduceat(np.abs(allxy).max(axis=1), first[nonempty])
    gid = np.repeat(np.arange(n_groups), sizes)
    s = ORIENT_EPS * scale
    nondeg = np.any(np.abs(nxt - allxy) > s[gid][:, None], axis=1)
    length = np.bincount(gid[nondeg], minlength=n_groups)
    nondeg &= (length >= 4)[gid]  # three or fewer edges are all pairwise adjacent
    length[length < 4] = 0
    sel = np.flatnonzero(nondeg)
    group = gid[sel]
    start = np.cumsum(sizes) - sizes
    edge_index = sel - start[group]
    pos = np.arange(sel.size) - (np.cumsum(length) - length)[group]
    return allxy[sel], nxt[sel], group, pos, length, s[group], edge_index


def _as_polygon(xy, name="xy"):
    xy = np.asarray(xy, dtype=float)
    if xy.ndim != 2 or xy.shape[1] != 2:
        raise InvalidInputError(f"{name} must have shape (M, 2), got {xy.shape}")
    if not np.all(np.isfinite(xy)):
        raise InvalidInputError(f"{name} contains NaN or infinite coordinates")
    return xy


# ------------------------------------------------------------------ self-intersection: public API
def self_intersections(xy: ArrayLike) -> np.ndarray:
    """Pairs of non-adjacent edges of a closed polygon that cross or touch.

    Parameters
    ----------
    xy : array_like, shape (M, 2)
        Vertices of one closed polygon, first vertex not repeated; edge ``k`` joins vertex ``k`` to vertex
        ``(k + 1) % M``.

    Returns
    -------
    ndarray of int, shape (K, 2)
        Edge index pairs ``(i, j)``, ``i < j``, sorted lexicographically, each unordered pair once, whose closed
        segments have a point in common (proper crossing, touching, collinear overlap). Adjacent edges (sharing
        a vertex, including the pair ``(0, M - 1)``) are excluded, and zero-length edges are dropped first, so
        that the edges on either side of a repeated vertex count as adjacent. ``K = 0`` for a simple polygon
        and for ``M < 4``.

    Raises
    ------
    InvalidInputError
        If ``xy`` does not have shape ``(M, 2)`` or holds non-finite numbers.

    Notes
    -----
    Sort-and-sweep broad phase plus exact-sign orientation tests with a relative zero band of
    :data:`ORIENT_EPS`; see the module docstring. Typically ``O(M log M)``; no Python loop over edges.

    Examples
    --------
    >>> self_intersections([[0, 0], [1, 1], [1, 0], [0, 1]])      # a bow-tie: edges 0 and 2 cross
    array([[0, 2]])
    """
    xy = _as_polygon(xy)
    p, q, group, pos, length, slack, edge_index = _prepare([xy])
    a, b = _intersecting_pairs(p, q, group, pos, length, slack)
    i, j = edge_index[a], edge_index[b]
    out = np.stack([np.minimum(i, j), np.maximum(i, j)], axis=1).astype(np.intp)
    return out[np.lexsort((out[:, 1], out[:, 0]))] if out.shape[0] else out.reshape(0, 2)


def is_simple(xy: ArrayLike) -> bool:
    """Whether a closed polygon has no self-intersection (see :func:`self_intersections`).

    Parameters
    ----------
    xy : array_like, shape (M, 2)
        Vertices of one closed polygon, first vertex not repeated.

    Returns
    -------
    bool
        ``True`` when no two non-adjacent edges cross or touch.
    """
    return not bool(crossing_frames([_as_polygon(xy)])[0])


def crossing_frames(outlines: ArrayLike | Sequence[ArrayLike]) -> np.ndarray:
    """Which outlines of a batch (the frames of a morph) cross themselves.

    Parameters
    ----------
    outlines : array_like, shape (F, M, 2), or a sequence of F arrays of shape (M_f, 2)
        One closed polygon per frame.

    Returns
    -------
    ndarray of bool, shape (F,)
        ``True`` for the frames whose outline is not simple in the sense of :func:`self_intersections`.

    Notes
    -----
    Consecutive frames are put together in batches of about :data:`BATCH_EDGES` edges, and each batch goes
    through one vectorised sweep (frame ``f`` is mapped to its own band of the sweep axis, so no candidate
    pair spans two frames). This removes the per-call overhead for many small outlines while keeping the
    working set of large ones in cache; memory stays bounded by :data:`PAIR_CHUNK` candidate pairs at a time.
    """
    polys: np.ndarray | list[np.ndarray]
    if isinstance(outlines, np.ndarray) or not isinstance(outlines, Sequence):
        polys = np.asarray(outlines, dtype=float)
        if polys.ndim != 3 or polys.shape[2] != 2:
            raise InvalidInputError(f"outlines must have shape (F, M, 2), got {polys.shape}")
        if not np.all(np.isfinite(polys)):
            raise InvalidInputError("outlines contain NaN or infinite coordinates")
        sizes = np.full(polys.shape[0], polys.shape[1], dtype=np.intp)
    else:
        polys = [_as_polygon(xy, f"outlines[{f}]") for f, xy in enumerate(outlines)]
        sizes = np.array([xy.shape[0] for xy in polys], dtype=np.intp)
    n = len(polys)
    out = np.zeros(n, dtype=bool)
    cum = np.cumsum(sizes)
    f0 = 0
    while f0 < n:
        base = int(cum[f0 - 1]) if f0 else 0
        f1 = max(int(np.searchsorted(cum, base + BATCH_EDGES, side="right")), f0 + 1)
        p, q, group, pos, length, slack, _ = _prepare(polys[f0:f1])
        a, _ = _intersecting_pairs(p, q, group, pos, length, slack, first_only=True)
        out[f0 + group[a]] = True
        f0 = f1
    return out
