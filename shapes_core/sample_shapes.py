"""Outlines that shapemorph draws itself: the seed paper's keyframes and a few more.

Every shape is a function ``name(n_points=300)`` returning a closed polygon as an ndarray of shape
``(n_points, 2)``: float64 ``(x, y)`` in *math* coordinates (y up), **counter-clockwise** (positive shoelace
area), vertices evenly spaced by arc length, the first vertex not repeated at the end. Each outline is centred
on the middle of its bounding box and scaled so that its larger half-extent is 1, i.e. it fits in
``[-1, 1] x [-1, 1]`` and touches that square on two opposite sides.

Most shapes are built as a signed distance field (negative inside) from smooth primitives (ellipses, capsules,
rounded polygons) joined by a smooth minimum, sampled on a fine grid; the zero level set is traced with
:func:`skimage.measure.find_contours` and resampled. The union of primitives is a single simply connected
region by construction, so the outline is simple (does not cross itself). The tissue-like blobs of the seed
paper's Fig. 7 are star-shaped radial Fourier curves whose coefficients drift from one observation to the next.

:data:`SAMPLE_SHAPES` maps each name to its function; :func:`sample_keyframe_names` gives the paper's Fig. 6
order (rabbit, turtle, bottle, heart).
"""

from __future__ import annotations

from collections.abc import Callable
from functools import lru_cache

import cv2
import numpy as np
from skimage.measure import find_contours

from shapes_core.errors import InvalidInputError

from .polygon import resample_closed, signed_area

__all__ = [
    "SAMPLE_SHAPES",
    "sample_keyframe_names",
    "blob_names",
    "rabbit",
    "turtle",
    "bottle",
    "heart",
    "hand",
    "fish",
    "bird",
    "star",
    "blob",
]

_GRID = 700  # samples per side of the distance-field grid
_EXTENT = 1.3  # the grid covers [-_EXTENT, _EXTENT]^2 in the primitives' coordinates
_N_BLOBS = 6


def _normalise(xy: np.ndarray, n_points: int) -> np.ndarray:
    """Make ``xy`` counter-clockwise, centred on its bounding box, half-extent 1, evenly resampled."""
    if signed_area(xy) < 0:
        xy = xy[::-1]
    xy = resample_closed(xy, n_points)
    lo, hi = xy.min(axis=0), xy.max(axis=0)
    return (xy - (lo + hi) / 2) / (np.max(hi - lo) / 2)


def _check_n_points(n_points: int) -> int:
    if isinstance(n_points, bool) or not isinstance(n_points, (int, np.integer)) or n_points < 3:
        raise InvalidInputError(f"n_points must be an integer >= 3; got {n_points!r}")
    return int(n_points)


# --------------------------------------------------------------------------------------------------------------
# Signed distance primitives, evaluated on the grid points P of shape (H, W, 2)
# --------------------------------------------------------------------------------------------------------------
@lru_cache(maxsize=1)
def _grid() -> np.ndarray:
    u = np.linspace(-_EXTENT, _EXTENT, _GRID)
    xx, yy = np.meshgrid(u, u[::-1])  # row 0 is the top (largest y)
    return np.stack([xx, yy], axis=-1)


def _rot(p: np.ndarray, centre, angle_deg: float) -> np.ndarray:
    """Coordinates of points ``p`` in a frame centred at ``centre`` and turned by ``angle_deg``."""
    a = np.deg2rad(angle_deg)
    d = p - np.asarray(centre, float)
    c, s = np.cos(a), np.sin(a)
    return np.stack([c * d[..., 0] + s * d[..., 1], -s * d[..., 0] + c * d[..., 1]], axis=-1)


def _ellipse(p, centre, a, b, angle=0.0):
    """Approximate signed distance to an ellipse with semi-axes ``a`` (along ``angle``) and ``b``."""
    q = _rot(p, centre, angle)
    k = np.hypot(q[..., 0] / a, q[..., 1] / b)
    return (k - 1.0) * min(a, b)


def _capsule(p, p0, p1, r0, r1=None):
    """Signed distance (approximate when tapered) to a segment ``p0``-``p1`` thickened by radius r0 -> r1."""
    r1 = r0 if r1 is None else r1
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    d = p1 - p0
    t = np.clip(((p - p0) @ d) / (d @ d), 0.0, 1.0)
    dist = np.linalg.norm(p - (p0 + t[..., None] * d), axis=-1)
    return dist - (r0 + (r1 - r0) * t)


def _polygon(p, vertices, rounding=0.0):
    """Signed distance to a polygon (rasterised on the grid), its convex corners rounded by ``rounding``."""
    v = np.asarray(vertices, float)
    h, w = p.shape[:2]
    scale = (w - 1) / (2 * _EXTENT)
    cols = (v[:, 0] + _EXTENT) * scale
    rows = (_EXTENT - v[:, 1]) * scale
    pts = np.round(np.column_stack([cols, rows]) * 16).astype(np.int32)
    mask = np.zeros((h, w), np.uint8)
    cv2.fillPoly(mask, [pts], 1, lineType=cv2.LINE_8, shift=4)
    sdf = _mask_sdf(mask) / scale
    if rounding > 0:
        sdf = _mask_sdf((sdf < -rounding).astype(np.uint8)) / scale - rounding
    return sdf


def _mask_sdf(mask: np.ndarray) -> np.ndarray:
    """Signed distance in grid pixels to the boundary of a binary mask (negative inside)."""
    outside = cv2.distanceTransform((mask == 0).astype(np.uint8), cv2.DIST_L2, 5)
    inside = cv2.distanceTransform((mask != 0).astype(np.uint8), cv2.DIST_L2, 5)
    return outside - inside


def _smin(a, b, k):
    """Smooth minimum (polynomial), blending two distance fields over a width ``k``."""
    h = np.clip(0.5 + 0.5 * (b - a) / k, 0.0, 1.0)
    return b * (1 - h) + a * h - k * h * (1 - h)


def _union(fields, k=0.04):
    out = fields[0]
    for f in fields[1:]:
        out = _smin(out, f, k)
    return out


def _trace(sdf: np.ndarray, n_points: int) -> np.ndarray:
    """The outer zero level line of a distance field on the grid, as a normalised outline."""
    contours = find_contours(np.pad(sdf, 1, constant_values=sdf.max()), 0.0)
    if len(contours) != 1:  # a primitive that does not overlap the rest, or a hole: a bug in the builder
        raise RuntimeError(f"sample shape is not one simply connected region ({len(contours)} boundaries)")
    rc = contours[0][:-1] - 1.0
    scale = (_GRID - 1) / (2 * _EXTENT)
    xy = np.column_stack([rc[:, 1] / scale - _EXTENT, _EXTENT - rc[:, 0] / scale])
    return _normalise(xy, n_points)


def _cached(builder: Callable[[np.ndarray], np.ndarray]) -> Callable[..., np.ndarray]:
    """Turn a distance-field builder into a public ``shape(n_points=300)`` with a cache."""

    @lru_cache(maxsize=8)
    def cached(n_points: int) -> np.ndarray:
        return _trace(builder(_grid()), n_points)

    def shape(n_points: int = 300) -> np.ndarray:
        return cached(_check_n_points(n_points)).copy()

    shape.__name__ = builder.__name__.lstrip("_")
    shape.__qualname__ = shape.__name__
    shape.__doc__ = (builder.__doc__ or "") + _SHAPE_DOC  # every builder has its docstring
    return shape


_SHAPE_DOC = """
    Parameters
    ----------
    n_points : int, default 300
        Number of vertices, evenly spaced by arc length.

    Returns
    -------
    ndarray of shape (n_points, 2)
        Closed outline in math coordinates (y up), counter-clockwise, centred, half-extent 1.
    """


# --------------------------------------------------------------------------------------------------------------
# The shapes
# --------------------------------------------------------------------------------------------------------------
def _rabbit(p):
    """A sitting rabbit seen from the side, facing right: two long ears, head, body, hind leg, paw, tail."""
    return _union(
        [
            _ellipse(p, (-0.15, -0.30), 0.62, 0.46, 10),  # body
            _ellipse(p, (-0.38, -0.50), 0.40, 0.30, 0),  # hind leg
            _ellipse(p, (-0.18, -0.80), 0.38, 0.09, 0),  # hind foot
            _ellipse(p, (0.38, 0.12), 0.32, 0.26, -15),  # head
            _ellipse(p, (0.20, 0.64), 0.44, 0.10, 100),  # back ear
            _ellipse(p, (0.44, 0.68), 0.42, 0.095, 78),  # front ear
            _capsule(p, (0.30, -0.40), (0.36, -0.78), 0.075),  # front leg
            _ellipse(p, (0.44, -0.80), 0.13, 0.065, 0),  # front paw
            _ellipse(p, (-0.80, -0.18), 0.14, 0.13, 0),  # tail
        ],
        k=0.06,
    )


def _turtle(p):
    """A turtle seen from above, heading up: oval shell, head, four flippers, pointed tail."""
    legs = [
        _ellipse(p, (0.50, 0.40), 0.28, 0.12, 35),
        _ellipse(p, (-0.50, 0.40), 0.28, 0.12, 145),
        _ellipse(p, (0.45, -0.48), 0.26, 0.11, -35),
        _ellipse(p, (-0.45, -0.48), 0.26, 0.11, -145),
    ]
    return _union(
        [
            _ellipse(p, (0.0, 0.0), 0.52, 0.68, 0),  # shell
            _capsule(p, (0.0, 0.55), (0.0, 0.80), 0.10),  # neck
            _ellipse(p, (0.0, 0.88), 0.16, 0.19, 0),  # head
            _capsule(p, (0.0, -0.60), (0.0, -0.90), 0.09, 0.02),  # tail
            *legs,
        ],
        k=0.05,
    )


def _bottle(p):
    """A wine bottle standing upright: body, rounded shoulders, long neck and a lip at the top."""
    half = [
        (0.0, -1.0), (0.36, -1.0), (0.38, -0.95), (0.38, 0.10), (0.33, 0.30), (0.20, 0.45),
        (0.13, 0.55), (0.12, 0.88), (0.15, 0.90), (0.15, 1.0), (0.0, 1.0),
    ]  # fmt: skip
    right = np.array(half)
    left = right[::-1] * [-1, 1]
    return _polygon(p, np.vstack([right, left[1:-1]]), rounding=0.03)


@lru_cache(maxsize=8)
def _heart_cached(n_points: int) -> np.ndarray:
    t = np.linspace(0, 2 * np.pi, 4000, endpoint=False)
    x = 16 * np.sin(t) ** 3
    y = 13 * np.cos(t) - 5 * np.cos(2 * t) - 2 * np.cos(3 * t) - np.cos(4 * t)
    return _normalise(np.column_stack([x, y]), n_points)


def heart(n_points: int = 300) -> np.ndarray:
    return _heart_cached(_check_n_points(n_points)).copy()


heart.__doc__ = "The classic heart curve x = 16 sin^3 t, y = 13 cos t - 5 cos 2t - 2 cos 3t - cos 4t.\n" + _SHAPE_DOC


def _hand(p):
    """An open right hand, palm facing the viewer: palm, four fingers and a thumb out to the side."""
    fingers = [  # base, tip, radius
        ((-0.34, 0.05), (-0.58, 0.55), 0.075),  # little finger
        ((-0.12, 0.12), (-0.24, 0.88), 0.082),  # ring
        ((0.10, 0.14), (0.10, 0.98), 0.085),  # middle
        ((0.31, 0.10), (0.44, 0.84), 0.080),  # index
    ]
    return _union(
        [
            _polygon(p, [(-0.46, 0.16), (0.42, 0.16), (0.36, -0.55), (-0.36, -0.55)], rounding=0.12),  # palm
            _capsule(p, (0.0, -0.50), (0.0, -1.0), 0.24),  # wrist
            *[_capsule(p, b, t, r) for b, t, r in fingers],
            _capsule(p, (0.30, -0.32), (0.82, 0.05), 0.11, 0.09),  # thumb
        ],
        k=0.03,
    )


def _fish(p):
    """A fish swimming to the right: body, forked tail, dorsal fin and a pectoral fin."""
    return _union(
        [
            _ellipse(p, (0.05, 0.0), 0.75, 0.36, 0),  # body
            _polygon(p, [(-0.55, 0.0), (-1.0, 0.40), (-0.86, 0.0), (-1.0, -0.40)], rounding=0.04),  # tail
            _polygon(p, [(-0.25, 0.25), (0.05, 0.58), (0.25, 0.30)], rounding=0.04),  # dorsal fin
            _polygon(p, [(-0.10, -0.28), (-0.28, -0.50), (0.10, -0.30)], rounding=0.03),  # ventral fin
        ],
        k=0.05,
    )


def _bird(p):
    """A perched songbird facing right: round head with a beak, body, long tail, two short legs."""
    return _union(
        [
            _ellipse(p, (-0.05, 0.0), 0.55, 0.36, -20),  # body
            _ellipse(p, (0.42, 0.34), 0.21, 0.20, 0),  # head
            _polygon(p, [(0.56, 0.42), (0.84, 0.32), (0.58, 0.25)], rounding=0.015),  # beak
            _polygon(p, [(-0.40, 0.12), (-1.0, -0.30), (-0.94, -0.44), (-0.36, -0.18)], rounding=0.03),  # tail
            _capsule(p, (-0.04, -0.30), (-0.10, -0.72), 0.035),  # leg
            _capsule(p, (-0.22, -0.74), (-0.02, -0.74), 0.035),  # foot
            _capsule(p, (0.22, -0.26), (0.26, -0.72), 0.035),  # leg
            _capsule(p, (0.16, -0.74), (0.38, -0.74), 0.035),  # foot
        ],
        k=0.04,
    )


def _star(p):
    """A five-pointed star, one point up, its corners slightly rounded."""
    k = np.arange(10)
    r = np.where(k % 2 == 0, 1.0, 0.42)
    a = np.pi / 2 + k * np.pi / 5
    return _polygon(p, np.column_stack([r * np.cos(a), r * np.sin(a)]), rounding=0.04)


rabbit = _cached(_rabbit)
turtle = _cached(_turtle)
bottle = _cached(_bottle)
hand = _cached(_hand)
fish = _cached(_fish)
bird = _cached(_bird)
star = _cached(_star)


# --------------------------------------------------------------------------------------------------------------
# Tissue-like blobs (the seed paper's Fig. 7)
# --------------------------------------------------------------------------------------------------------------
def _blob_coefficients() -> tuple[np.ndarray, np.ndarray]:
    """Fourier coefficients (cos, sin) of r(theta) for each blob, drifting smoothly from blob to blob."""
    rng = np.random.default_rng(7)
    k = np.arange(2, 8)
    amp = 0.16 / k**0.9
    keys = rng.normal(size=(3, 2, k.size)) * amp  # three key states; the blobs move between them
    s = np.linspace(0.0, 2.0, _N_BLOBS)
    i = np.minimum(s.astype(int), 1)
    w = (s - i)[:, None, None]
    coef = keys[i] * (1 - w) + keys[i + 1] * w
    return coef[:, 0], coef[:, 1]


def blob_names() -> list[str]:
    """Names of the tissue-like blob sequence, in order: ``["blob-1", ..., "blob-6"]``."""
    return [f"blob-{i}" for i in range(1, _N_BLOBS + 1)]


def blob(index: int, n_points: int = 300) -> np.ndarray:
    """One of the irregular tissue-like blobs of the seed paper's Fig. 7, each a deformation of the previous.

    The outline is the star-shaped curve ``r(theta) = 1 + sum_k a_k cos(k theta) + b_k sin(k theta)``,
    ``k = 2..7``, with coefficients that move linearly through three random key states, so consecutive blobs
    differ by a small, smooth deformation. Because ``sum |a_k| + |b_k| < 1``, r stays positive and the curve
    is simple.

    Parameters
    ----------
    index : int
        Which blob, 1 to 6.
    n_points : int, default 300
        Number of vertices, evenly spaced by arc length.

    Returns
    -------
    ndarray of shape (n_points, 2)
        Closed outline in math coordinates (y up), counter-clockwise, centred, half-extent 1.

    Raises
    ------
    InvalidInputError
        If ``index`` is not in 1..6 or ``n_points`` < 3.
    """
    if isinstance(index, bool) or not isinstance(index, (int, np.integer)) or not 1 <= index <= _N_BLOBS:
        raise InvalidInputError(f"index must be an integer in 1..{_N_BLOBS}; got {index!r}")
    n_points = _check_n_points(n_points)
    a, b = _blob_coefficients()
    theta = np.linspace(0.0, 2 * np.pi, 2048, endpoint=False)
    k = np.arange(2, 2 + a.shape[1])
    r = 1.0 + np.cos(np.outer(theta, k)) @ a[index - 1] + np.sin(np.outer(theta, k)) @ b[index - 1]
    xy = np.column_stack([r * np.cos(theta), r * np.sin(theta)])
    return _normalise(xy, n_points)


def _blob_fn(index: int) -> Callable[..., np.ndarray]:
    def shape(n_points: int = 300) -> np.ndarray:
        return blob(index, n_points)

    shape.__name__ = f"blob_{index}"
    shape.__doc__ = f"Blob {index} of the tissue-like sequence; see :func:`blob`."
    return shape


SAMPLE_SHAPES: dict[str, Callable[..., np.ndarray]] = {
    "rabbit": rabbit,
    "turtle": turtle,
    "bottle": bottle,
    "heart": heart,
    **{name: _blob_fn(i) for i, name in enumerate(blob_names(), start=1)},
    "hand": hand,
    "fish": fish,
    "bird": bird,
    "star": star,
}
"""Every sample shape by name; each value is a function ``f(n_points=300) -> ndarray of shape (n_points, 2)``."""


def sample_keyframe_names() -> list[str]:
    """The seed paper's Fig. 6 keyframes, in its order: ``["rabbit", "turtle", "bottle", "heart"]``."""
    return ["rabbit", "turtle", "bottle", "heart"]
