"""Closed polygons and their square-root velocity (SRV) functions, edge form (design note, section 1).

A closed polygon ``beta`` of shape ``(N, 2)`` has edges ``e_k = beta_{k+1} - beta_k`` (indices mod N). Its SRV is
``q_k = N e_k / sqrt(|N e_k|)``, so that with the L2 inner product ``<u, v> = (1/N) sum_k u_k . v_k``

* ``<q, q>`` is the length of the polygon,
* ``(1/N) sum_k q_k |q_k| = sum_k e_k = 0`` for a closed polygon,
* the inverse ``beta_{k+1} = beta_k + q_k |q_k| / N`` is exact.

Orientation: "counter-clockwise" means a positive signed (shoelace) area in the coordinates given, i.e. with
the y axis pointing up. Outlines in image coordinates (y down) that look counter-clockwise on screen therefore
come out clockwise-on-screen; the choice only has to be the same for every keyframe.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ..errors import DegenerateShapeError, InvalidInputError
from ..polygon import MIN_AREA_RATIO, area_centroid, polygon_length, signed_area

#: fewest distinct vertices an outline must have
MIN_DISTINCT_POINTS = 8
#: fraction of vertices that may coincide with another, non-adjacent vertex (pinch points of traced contours)
MAX_REVISITED_FRACTION = 0.25


# ------------------------------------------------------------------ small geometric helpers (batched)
def l2_inner(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """L2 inner product ``(1/N) sum_k u_k . v_k`` of arrays of shape ``(..., N, 2)``; returns shape ``(...)``."""
    return np.einsum("...ki,...ki->...", u, v) / u.shape[-2]


def l2_norm(u: np.ndarray) -> np.ndarray:
    """L2 norm ``sqrt(<u, u>)`` of arrays of shape ``(..., N, 2)``; returns shape ``(...)``."""
    return np.sqrt(np.maximum(l2_inner(u, u), 0.0))


def rotate(x: np.ndarray, theta: ArrayLike) -> np.ndarray:
    """Rotate the 2-vectors of ``x`` (shape ``(..., N, 2)``) counter-clockwise by ``theta`` (shape ``(...)``)."""
    theta = np.asarray(theta, dtype=float)
    c = np.cos(theta)[..., None]
    s = np.sin(theta)[..., None]
    out = np.empty(np.broadcast_shapes(x.shape, theta.shape + (1, 2)))
    out[..., 0] = c * x[..., 0] - s * x[..., 1]
    out[..., 1] = s * x[..., 0] + c * x[..., 1]
    return out


def quarter_turn(x: np.ndarray) -> np.ndarray:
    """``J x``: rotate every 2-vector of ``x`` (shape ``(..., 2)``) by +90 degrees."""
    return np.stack([-x[..., 1], x[..., 0]], axis=-1)


# ------------------------------------------------------------------ outlines
def prepare_outline(xy: ArrayLike, name: str = "outline") -> np.ndarray:
    """Validate an outline and return it as a counter-clockwise closed polygon.

    Parameters
    ----------
    xy : array_like of shape (M, 2)
        Vertices of a closed outline, in order, either orientation; the closing vertex may be repeated.
    name : str
        Name of the argument, for error messages.

    Returns
    -------
    poly : ndarray of shape (M', 2)
        The vertices with consecutive duplicates (and a repeated closing vertex) removed, counter-clockwise
        (positive shoelace area), starting at the first vertex of ``xy``.

    Raises
    ------
    InvalidInputError
        ``xy`` is not an (M, 2) array of finite numbers.
    DegenerateShapeError
        Fewer than 8 distinct points, an outline that retraces itself (many repeated vertices), or zero area.
    """
    if np.iscomplexobj(xy):
        raise InvalidInputError(f"{name} must be an array of shape (M, 2) of real numbers, got complex values")
    try:
        xy = np.asarray(xy, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"{name} must be an array of shape (M, 2) of numbers: {exc}") from None
    if xy.ndim != 2 or xy.shape[1] != 2:
        raise InvalidInputError(f"{name} must have shape (M, 2), got shape {xy.shape}")
    if not np.all(np.isfinite(xy)):
        raise InvalidInputError(f"{name} contains NaN or infinite coordinates")
    n_distinct = len(np.unique(xy, axis=0))
    if n_distinct < MIN_DISTINCT_POINTS:
        raise DegenerateShapeError(
            f"{name} has {n_distinct} distinct points; a shape needs at least {MIN_DISTINCT_POINTS}"
        )
    keep = np.any(xy != np.roll(xy, -1, axis=0), axis=1)  # drop a vertex equal to the next (cyclic)
    poly = xy[keep]
    revisited = len(poly) - n_distinct
    if revisited > MAX_REVISITED_FRACTION * len(poly):
        raise DegenerateShapeError(
            f"{name} is self-overlapping: {revisited} of its {len(poly)} vertices repeat earlier ones "
            "(an outline traced more than once?)"
        )
    length = polygon_length(poly)
    area = float(signed_area(poly - poly.mean(axis=0)))  # one polygon: a scalar
    if abs(area) < MIN_AREA_RATIO * length**2:
        raise DegenerateShapeError(
            f"{name} has zero area (area {area:.3g} for length {length:.3g}); it must enclose a region"
        )
    if area < 0:
        poly = np.roll(poly[::-1], 1, axis=0)  # reverse, keep the first vertex first
    return poly


def check_int(value: Any, name: str, minimum: int, maximum: int | None = None) -> int:
    """Return ``value`` as an int after checking that it is an integer ``>= minimum`` (and ``<= maximum``).

    Raises :class:`InvalidInputError` naming ``name`` for anything else (bools, fractions, NaN, strings, None).
    """
    try:
        ok = not isinstance(value, bool) and int(value) == value and int(value) >= minimum
        ok = ok and (maximum is None or int(value) <= maximum)
    except (TypeError, ValueError, OverflowError):
        ok = False
    if not ok:
        bounds = f">= {minimum}" if maximum is None else f"in {minimum}..{maximum}"
        raise InvalidInputError(f"{name} must be an integer {bounds}, got {value!r}")
    return int(value)


#: the most samples a shape space takes (the morph's settings allow 2000): beyond it one alignment's arrays
#: and DP grid run into gigabytes
MAX_SAMPLES = 20000


def check_n_samples(n_samples: object) -> int:
    """Return ``n_samples`` as an int after checking ``8 <= n_samples <=`` :data:`MAX_SAMPLES`; raise
    :class:`InvalidInputError`."""
    return check_int(n_samples, "n_samples", MIN_DISTINCT_POINTS, MAX_SAMPLES)


# ------------------------------------------------------------------ SRV transform
def srv_from_curve(beta: np.ndarray) -> np.ndarray:
    """Edge-form SRV of closed polygons (design note, section 1).

    Parameters
    ----------
    beta : ndarray of shape (..., N, 2)
        Closed polygons (the edge from vertex N-1 back to vertex 0 is the last edge).

    Returns
    -------
    q : ndarray of shape (..., N, 2)
        ``q_k = beta'_k / sqrt(|beta'_k|)`` with ``beta'_k = N (beta_{k+1} - beta_k)``; zero for zero-length edges.
    """
    n = beta.shape[-2]
    d = n * (np.roll(beta, -1, axis=-2) - beta)
    speed = np.linalg.norm(d, axis=-1, keepdims=True)
    return d / np.sqrt(np.where(speed > 0, speed, 1.0))


def curve_from_srv(q: np.ndarray, closed: bool = True) -> np.ndarray:
    """Exact inverse of :func:`srv_from_curve`, up to translation.

    Parameters
    ----------
    q : ndarray of shape (..., N, 2)
        SRV functions.
    closed : bool
        If True, translate each polygon so that its area centroid is at the origin (needs a nonzero area);
        if False, start it at the origin (vertex 0 = (0, 0)).

    Returns
    -------
    beta : ndarray of shape (..., N, 2)
        ``beta_0 = 0`` (before centring) and ``beta_{k+1} = beta_k + q_k |q_k| / N``.
    """
    n = q.shape[-2]
    steps = q * np.linalg.norm(q, axis=-1, keepdims=True) / n
    beta = np.concatenate([np.zeros_like(steps[..., :1, :]), np.cumsum(steps[..., :-1, :], axis=-2)], axis=-2)
    if closed:
        beta = beta - area_centroid(beta)[..., None, :]
    return beta
