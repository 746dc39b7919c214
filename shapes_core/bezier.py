"""Riemannian Bézier curves and the C1 piecewise-Bézier fit of the seed paper (section II).

The fit follows the corrected equations of ``shared/design/c1-bezier.md``: quadratic end segments, cubic
interior segments, velocity directions by the bisector rule (or free optimal velocities), magnitudes from
the symmetric positive definite tridiagonal system, general increasing time instants, and a periodic
(closed-loop) variant in which every segment is cubic and the system is cyclic.

On a manifold every ``p + x`` of the Euclidean construction becomes ``Exp_p(x)``, every ``q - p`` becomes
``Log_p(q)``, and Bézier segments are evaluated by the Riemannian de Casteljau algorithm (Popiel & Noakes
2007), one batched geodesic call per level.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import ArrayLike

from .errors import CutLocusError, InvalidInputError, NonIncreasingTimesError, TooFewPointsError
from .manifolds import Euclidean, Manifold

#: a chord shorter than this fraction of the longest chord counts as zero (coincident data points)
ZERO_CHORD_RTOL = 1e-12
#: ``|v+ - v-|`` at or below this (with both chords non-zero) is a cusp: the data go straight back
CUSP_TOL = 1e-10


# ---------------------------------------------------------------------------------------------- de Casteljau
def de_casteljau(manifold: Manifold, control_points: ArrayLike, s: ArrayLike) -> np.ndarray:
    """Evaluate Riemannian Bézier curves by de Casteljau's algorithm.

    Parameters
    ----------
    manifold : Manifold
    control_points : array_like of shape (k + 1, *point_shape) or (k + 1, T, *point_shape)
        The control points ``b_0 .. b_k`` of one curve, or of one curve per time.
    s : array_like of shape (T,)
        Local parameters (``[0, 1]`` interpolates; values slightly outside extrapolate along geodesics).

    Returns
    -------
    ndarray of shape (T, *point_shape)
        ``beta_k(s; b_0, ..., b_k)``. Level j of the recursion is a single batched ``geodesic`` call over
        the ``k - j`` pairs and all T times.
    """
    s = np.atleast_1d(np.asarray(s, dtype=float))
    pts = np.asarray(control_points, dtype=float)
    k = len(manifold.point_shape)
    if pts.ndim == k + 1:
        pts = np.broadcast_to(pts[:, None], (pts.shape[0], s.shape[0]) + pts.shape[1:])
    level = pts
    while level.shape[0] > 1:
        t = np.broadcast_to(s, (level.shape[0] - 1, s.shape[0]))
        level = manifold.geodesic(level[:-1], level[1:], t)
    return level[0]


#: the default ramp of :func:`pull_weight`: the pull of :attr:`PiecewiseBezier.geodesic_pull` is full on the
#: middle of a segment, between this local parameter and one minus it, and eases in from each end
PULL_RAMP = 0.3


def pull_weight(s: ArrayLike, ramp: ArrayLike = PULL_RAMP) -> np.ndarray:
    """The shape of the geodesic pull along a segment: ``w(s) = S(min(s, 1 - s) / ramp)``, ``S`` the
    smoothstep ``3x^2 - 2x^3`` (clipped to 1), so that ``w(0) = w(1) = 0`` and ``w'(0) = w'(1) = 0``."""
    s = np.asarray(s, dtype=float)
    x = np.clip(np.minimum(s, 1.0 - s) / np.asarray(ramp, dtype=float), 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


# ---------------------------------------------------------------------------------------------- the curve
@dataclass
class PiecewiseBezier:
    """A piecewise Riemannian Bézier curve ``beta`` on ``manifold``, as returned by :func:`fit_c1`.

    Attributes
    ----------
    manifold : Manifold
    times : ndarray of shape (n + 1,)
        Knot times ``t_0 < ... < t_n``; segment k (0-based) spans ``[times[k], times[k + 1]]``.
    segments : list of ndarray
        Control points per segment, shape ``(degree + 1, *point_shape)``: 3 for quadratic end segments,
        4 for cubic ones, 2 for the single geodesic of two data points.
    alphas : ndarray of shape (n_knots,) or None
        Signed magnitudes ``alpha_i`` of the bisector fit (``None`` for ``directions="free"``).
    directions : ndarray of shape (n_knots, *point_shape) or None
        Unit directions ``v_i`` of the bisector fit.
    knot_velocities : ndarray of shape (n_knots, *point_shape)
        Velocity ``beta'(t_i) = 3 alpha_i v_i`` (real time) at every knot that has one: the interior knots
        ``t_1 .. t_{n-1}``, or every knot ``t_0 .. t_{n-1}`` of a periodic curve.
    periodic : bool
        ``True`` for a closed loop: ``beta(times[-1]) = beta(times[0])``, C1 across the wrap; ``__call__``
        and :meth:`evaluate` take times modulo the period.
    geodesic_pull : ndarray of shape (n_segments, 2) or None
        Strength ``lambda_k`` in ``[0, 1]`` and ramp ``r_k`` in ``(0, 1/2]`` of a smooth pull of segment k
        towards the geodesic between its end points (:func:`pull_weight`): the point at local parameter
        ``s`` moves from the Bézier point ``B(s)`` along the geodesic towards the geodesic's own point
        ``G(s)``, by the fraction ``lambda_k w(s; r_k)``, where ``w`` and ``w'`` vanish at both ends. The
        knots, and the velocities at them, are those of the Bézier segments, so the curve stays C1 and
        interpolating; with ``lambda_k = 1`` the middle of the segment is the geodesic. None: no pull (the
        plain Bézier curve).
    """

    manifold: Manifold
    times: np.ndarray
    segments: list[np.ndarray]
    alphas: np.ndarray | None = None
    directions: np.ndarray | None = None
    knot_velocities: np.ndarray | None = None
    periodic: bool = False
    geodesic_pull: np.ndarray | None = None
    _stacks: dict[int, tuple[np.ndarray, np.ndarray]] = field(default_factory=dict, repr=False)

    @property
    def n_segments(self) -> int:
        """Number of Bézier segments."""
        return len(self.segments)

    @property
    def data_points(self) -> np.ndarray:
        """The interpolated points ``beta(t_i)``, shape ``(n + 1, *point_shape)``."""
        return np.stack([seg[0] for seg in self.segments] + [self.segments[-1][-1]])

    # -------------------------------------------------------------- evaluation
    def _local(self, ts):
        """Segment index and local parameter of each time (validated; periodic times wrapped)."""
        ts = np.asarray(ts, dtype=float)
        if not np.all(np.isfinite(ts)):
            raise InvalidInputError("evaluation times contain NaN or infinite values")
        t0, t1 = self.times[0], self.times[-1]
        if self.periodic:
            ts = t0 + np.mod(ts - t0, t1 - t0)
        else:
            span = t1 - t0
            if np.any(ts < t0 - 1e-12 * span) or np.any(ts > t1 + 1e-12 * span):
                raise InvalidInputError(
                    f"evaluation time outside the curve's domain [{t0:g}, {t1:g}]: "
                    f"got values in [{ts.min():g}, {ts.max():g}]"
                )
            ts = np.clip(ts, t0, t1)
        idx = np.clip(np.searchsorted(self.times, ts, side="right") - 1, 0, self.n_segments - 1)
        h = self.times[idx + 1] - self.times[idx]
        return idx, (ts - self.times[idx]) / h

    def _segment_stack(self, degree):
        """Control points of every segment of one degree, shape ``(n_seg, degree + 1, *point_shape)``."""
        if degree not in self._stacks:
            ids = [k for k, seg in enumerate(self.segments) if seg.shape[0] == degree + 1]
            lookup = np.full(self.n_segments, -1)
            lookup[ids] = np.arange(len(ids))
            self._stacks[degree] = (np.stack([self.segments[k] for k in ids]), lookup)
        return self._stacks[degree]

    def evaluate_local(self, idx: ArrayLike, s: ArrayLike) -> np.ndarray:
        """Points of segments ``idx`` at local parameters ``s`` (arrays of shape (T,)); batched per degree."""
        idx = np.atleast_1d(idx)
        s = np.atleast_1d(np.asarray(s, dtype=float))
        out = np.empty((idx.shape[0],) + tuple(self.manifold.point_shape))
        degrees = np.array([seg.shape[0] - 1 for seg in self.segments])[idx]
        for degree in np.unique(degrees):
            sel = degrees == degree
            stack, lookup = self._segment_stack(int(degree))
            ctrl = np.moveaxis(stack[lookup[idx[sel]]], 1, 0)  # (degree + 1, T_sel, *point_shape)
            out[sel] = de_casteljau(self.manifold, ctrl, s[sel])
        if self.geodesic_pull is not None:
            strength = self.geodesic_pull[idx, 0] * pull_weight(s, self.geodesic_pull[idx, 1])
            pulled = strength > 0.0
            if np.any(pulled):
                ends = np.stack([self.segments[k][[0, -1]] for k in range(self.n_segments)])[idx[pulled]]
                on_geodesic = self.manifold.geodesic(ends[:, 0], ends[:, 1], s[pulled])
                out[pulled] = self.manifold.geodesic(out[pulled], on_geodesic, strength[pulled])
        return out

    def evaluate(self, ts: ArrayLike) -> np.ndarray:
        """Points ``beta(t)`` at the times ``ts``, shape ``(len(ts), *point_shape)``."""
        ts = np.atleast_1d(np.asarray(ts, dtype=float))
        idx, s = self._local(ts)
        return self.evaluate_local(idx, s)

    def __call__(self, t: float) -> np.ndarray:
        """The point ``beta(t)`` at one time ``t``, shape ``point_shape``."""
        return self.evaluate(np.array([float(t)]))[0]

    # -------------------------------------------------------------- derivatives
    def velocity(self, ts: ArrayLike, step: float = 1e-5) -> np.ndarray:
        """Velocity ``beta'(t)`` in real time, shape ``(len(ts), *point_shape)``, tangent at ``beta(t)``.

        Central difference in the tangent space at ``beta(t)`` within the segment that contains ``t``:
        ``(Log_{beta(t)} beta(s + d) - Log_{beta(t)} beta(s - d)) / (2 d h)``, with ``s +- d`` allowed to step
        slightly past the segment's ends (de Casteljau extrapolates smoothly). Accurate to ``O(step^2)``
        (exact up to rounding in R^m). At a knot the segment that starts there is used; for the exact
        one-sided knot velocities see :meth:`knot_velocity`.
        """
        return self._point_and_velocity(ts, step)[1]

    def _point_and_velocity(self, ts, step):
        """``beta(t)`` and the central-difference velocity of :meth:`velocity`, from one evaluation."""
        ts = np.atleast_1d(np.asarray(ts, dtype=float))
        idx, s = self._local(ts)
        h = self.times[idx + 1] - self.times[idx]
        pts = self.evaluate_local(np.concatenate([idx, idx, idx]), np.concatenate([s, s + step, s - step]))
        base, fwd, bwd = np.split(pts, 3)
        m = self.manifold
        diff = m.log(base, fwd) - m.log(base, bwd)
        return base, m._scale(1.0 / (2 * step * h), diff)

    def speed(self, ts: ArrayLike, step: float = 1e-5) -> np.ndarray:
        """Speed ``|beta'(t)|`` at the times ``ts`` (see :meth:`velocity`)."""
        return self.manifold.norm(*self._point_and_velocity(ts, step))

    def knot_velocity(self, knot: int, side: str) -> np.ndarray:
        """Exact one-sided velocity at knot ``knot`` (0-based index into ``times``), in real time.

        ``side="right"`` uses the segment starting at the knot, ``deg Log_{b_0}(b_1) / h``; ``side="left"``
        the segment ending there, ``-deg Log_{b_deg}(b_{deg-1}) / h`` (Popiel & Noakes, Theorem 1).
        """
        n = self.n_segments
        if side == "right":
            k = knot % n if self.periodic else knot
            seg, h = self.segments[k], self.times[k + 1] - self.times[k]
            return (seg.shape[0] - 1) * self.manifold.log(seg[0], seg[1]) / h
        if side == "left":
            k = (knot - 1) % n if self.periodic else knot - 1
            seg, h = self.segments[k], self.times[k + 1] - self.times[k]
            return -(seg.shape[0] - 1) * self.manifold.log(seg[-1], seg[-2]) / h
        raise InvalidInputError(f"side must be 'left' or 'right', got {side!r}")

    def energy(self, samples_per_segment: int = 64) -> float:
        """The paper's objective: the integral of the squared acceleration, ``int |beta''(t)|^2 dt``.

        Exact in ``R^m`` (from the control points: the second derivative of each segment is linear).
        On a manifold, a discrete estimate: ``|Log_x(beta(t+d)) + Log_x(beta(t-d))|^2 / d^4`` at
        ``samples_per_segment`` midpoints of each segment, ``d`` the sample spacing, summed with the
        midpoint rule (converges as ``O(d^2)``).
        """
        h = np.diff(self.times)
        if isinstance(self.manifold, Euclidean):
            total = 0.0
            for seg, hk in zip(self.segments, h):
                k = seg.shape[0] - 1
                if k == 1:
                    continue
                if k == 2:
                    d2 = 2.0 * (seg[2] - 2 * seg[1] + seg[0])
                    total += float(d2 @ d2) / hk**3
                else:
                    x = 6.0 * (seg[2] - 2 * seg[1] + seg[0])
                    y = 6.0 * (seg[3] - 2 * seg[2] + seg[1])
                    total += float(x @ x + x @ y + y @ y) / 3.0 / hk**3
            return total
        m = samples_per_segment
        s = (np.arange(m) + 0.5) / m
        d = 1.0 / m
        idx = np.repeat(np.arange(self.n_segments), m)
        ss = np.tile(s, self.n_segments)
        pts = self.evaluate_local(np.concatenate([idx, idx, idx]), np.concatenate([ss, ss + d, ss - d]))
        x, fwd, bwd = np.split(pts, 3)
        acc = self.manifold.log(x, fwd) + self.manifold.log(x, bwd)
        sq = self.manifold.inner(x, acc, acc) / d**4
        return float(np.sum(sq * d / h[idx] ** 3))


# ---------------------------------------------------------------------------------------------- the fit
def _validate(
    manifold: Manifold, points: ArrayLike, times: ArrayLike | None, periodic: bool
) -> tuple[np.ndarray, np.ndarray]:
    if not isinstance(manifold, Manifold):
        raise InvalidInputError(f"manifold must be a Manifold, got {type(manifold).__name__}")
    if np.iscomplexobj(points) or (times is not None and np.iscomplexobj(times)):
        raise InvalidInputError("points and times must be real numbers, got complex values")
    points = np.asarray(points, dtype=float)
    k = len(manifold.point_shape)
    if points.ndim != k + 1:
        raise InvalidInputError(
            f"points must have shape (n_points, {', '.join(map(str, manifold.point_shape))}) for {manifold!r}, "
            f"got shape {points.shape}"
        )
    need = 2
    if points.shape[0] < need:
        raise TooFewPointsError(f"fit_c1 needs at least {need} data points, got {points.shape[0]}")
    points = manifold.as_points(points, name="points")
    n_times = points.shape[0] + (1 if periodic else 0)
    if times is None:
        times = np.arange(n_times, dtype=float)
    else:
        times = np.asarray(times, dtype=float)
        if times.shape != (n_times,):
            extra = " (a periodic fit takes one more time than points: the end of the period)" if periodic else ""
            raise InvalidInputError(f"times must have shape ({n_times},){extra}, got shape {times.shape}")
        check_increasing_times(times)
    return points, times


def check_increasing_times(times: np.ndarray, describe: Callable[[int, np.ndarray], str] | None = None) -> None:
    """Raise unless ``times`` are finite and strictly increasing.

    ``describe(i, times)`` words the complaint about ``times[i + 1] <= times[i]`` (default: by index).

    Raises
    ------
    InvalidInputError
        NaN or infinite times.
    NonIncreasingTimesError
        The first pair that does not increase, described.
    """
    if not np.all(np.isfinite(times)):
        raise InvalidInputError("times contain NaN or infinite values")
    bad = np.flatnonzero(np.diff(times) <= 0)
    if bad.size:
        i = int(bad[0])
        if describe is None:
            message = (
                f"times must be strictly increasing, but times[{i + 1}] = {times[i + 1]:g} <= times[{i}] = {times[i]:g}"
            )
        else:
            message = describe(i, times)
        raise NonIncreasingTimesError(message)


def _unit(manifold, base, x):
    """Unit vectors ``x / |x|`` with zero for (relatively) zero chords; also returns the norms."""
    nrm = manifold.norm(base, x)
    scale = np.max(nrm) if nrm.size else 0.0
    ok = nrm > ZERO_CHORD_RTOL * scale
    safe = np.where(ok, nrm, 1.0)
    return manifold._scale(np.where(ok, 1.0 / safe, 0.0), x), ok


def bisector_directions(manifold: Manifold, base: np.ndarray, log_prev: np.ndarray, log_next: np.ndarray) -> np.ndarray:
    """Unit bisector directions ``v_i`` with the degenerate-data policy of ``c1-bezier.md`` section 5.

    ``v_i = (v+ - v-) / |v+ - v-|`` with ``v+- = Log_{p_i}(p_{i+-1}) / |.|``. A zero chord contributes a zero
    unit vector (so the other side decides); both chords zero gives ``v_i = 0``; a cusp (``v+ = v-``) gives
    the data line ``v_i = v+``.
    """
    vm, ok_m = _unit(manifold, base, log_prev)
    vp, ok_p = _unit(manifold, base, log_next)
    d = vp - vm
    dn = manifold.norm(base, d)
    cusp = ok_m & ok_p & (dn <= CUSP_TOL)
    v = manifold._scale(np.where(dn > CUSP_TOL, 1.0 / np.where(dn > CUSP_TOL, dn, 1.0), 0.0), d)
    return np.where(manifold._scale(cusp, np.ones_like(v)) > 0, vp, v)


def fit_c1(
    manifold: Manifold,
    points: ArrayLike,
    times: ArrayLike | None = None,
    directions: str = "bisector",
    periodic: bool = False,
    period_shift: ArrayLike | None = None,
    velocity_scale: ArrayLike | None = None,
    handle_bound: float | None = None,
    monotone: bool | ArrayLike = False,
    tcb: ArrayLike | None = None,
) -> PiecewiseBezier:
    """C1 piecewise-Bézier interpolation of data points on a manifold (seed paper, section II, corrected).

    Parameters
    ----------
    manifold : Manifold
    points : array_like of shape (n + 1, *point_shape)
        Data points ``p_0 .. p_n`` (n >= 1). For ``periodic=True`` the points of one period, without
        repeating the first at the end.
    times : array_like of shape (n + 1,), optional
        Strictly increasing time instants (default ``0, 1, ..., n``). For ``periodic=True`` one more time than
        points: ``times[-1]`` is when the loop returns to ``points[0]``.
    directions : {"bisector", "free"}
        ``"bisector"``: the paper's rule, ``v_i`` along the bisector of the chords, magnitudes ``alpha_i``
        optimal for the mean squared acceleration (``c1-bezier.md`` sections 1 and 3).
        ``"free"``: optimal velocity vectors (section 4): the exact block system with an orthonormal tangent
        basis where the manifold provides one, otherwise the scalar solve on ambient right-hand sides
        followed by projection onto each tangent space.
    periodic : bool
        Closed loop: every segment is cubic, including the one from ``p_n`` back to ``p_0``; the system is
        cyclic tridiagonal and the curve is C1 across the wrap.
    period_shift : array_like of shape point_shape, optional
        Quasi-periodic loop in R^m: the path returns to ``points[0] + period_shift``.
    velocity_scale : array_like of shape (n + 1,) or (n + 1, 2) (or (n,), (n, 2) for ``periodic``), optional
        Factor in ``[0, 1]`` applied to each data point's optimal velocity after the solve (the values at the
        two end points of an open curve, which have no velocity, are ignored). 1 is the fit above; 0 puts the
        point's control points on it (zero velocity: the curve stops there, still C1), and with 0 at both ends
        of a segment that segment is the geodesic between its data points. Used to take the tension out of a
        fit that overshoots (:mod:`shapes_core.morphing.untangle` does, where the fit would tangle a shape).
        With two columns, the factors of the incoming and of the outgoing velocity (an animator's ease in and
        ease out): the larger one scales the velocity before ``handle_bound``, ``monotone`` and ``tcb``, and
        the smaller side is then shortened by their ratio, so where they differ the direction stays continuous
        but the speed jumps (the curve is G1 there, no longer C1).
    handle_bound : float, optional
        Shape-preserving bound (the corridor): each control-point handle at most this share of the geodesic
        distance from its data point to the neighbour on that side, ``h |u_i| <= kappa d(p_i, p_{i +- 1})``
        (with the 3/2 of the quadratic end segments). A longer velocity is shortened, its direction kept, so
        the fit stays C1. In R^1 with ``kappa = 1`` this is the box of Fritsch and Carlson (1980), inside
        which a cubic never overshoots monotone data.
    monotone : bool or array_like of shape point_shape
        Euclidean spaces only: Fritsch–Carlson per coordinate. Every coordinate whose data is monotone at a
        knot (the chords on its two sides have one sign) is limited to ``h |u| <= |chord|`` on both sides
        (``(3/2) h |u|`` next to a quadratic end), so the curve's coordinate is monotone wherever its data
        is. Where the data has a local extremum at the knot, Fritsch and Carlson set the velocity to 0;
        here it is limited to a share of the same bound instead (True: :data:`EXTREMUM_HANDLE` for every
        coordinate; an array: a share in [0, 1] per coordinate, 0 being Fritsch–Carlson's rest), so that a
        path whose coordinates turn back at one keyframe keeps moving through it, with an overshoot past
        the extremum of a small share of the shorter chord.
    tcb : array_like of shape (n + 1, 3) (or (n, 3) for ``periodic``), optional
        Kochanek–Bartels tension, continuity and bias per data point, each in ``[-1, 1]`` (end points of an
        open curve ignored), applied last. With the chord velocities ``A = -Log_{p_i} p_{i-1} / h_i`` and
        ``B = Log_{p_i} p_{i+1} / h_{i+1}`` the incoming and outgoing velocities are
        ``u_in = (1 - T)(u + D_in / 3)`` and ``u_out = (1 - T)(u + D_out / 3)`` with
        ``D_in = [(B - C - BC) A + (C - B - BC) B] / 2`` and ``D_out = [(B + C + BC) A + (BC - B - C) B] / 2``
        (bias B, continuity C, tension T): the classic spline's tangents taken relative to Catmull–Rom's, so
        zeros keep the fit above. Tension > 0 tightens (1: the knot stops), < 0 loosens up to twice the
        velocity; bias > 0 leans on the incoming chord; continuity != 0 gives different velocities on the
        two sides (a corner at -1): the curve is then no longer C1 there, by request.

    Returns
    -------
    PiecewiseBezier

    Raises
    ------
    TooFewPointsError, NonIncreasingTimesError, NotOnManifoldError, InvalidInputError
        Fewer than two points, bad times, points off the manifold, NaN, bad ``directions``.
    CutLocusError
        A control-point handle reaches the injectivity radius (outside the method's assumptions).

    Notes
    -----
    With ``u_i = alpha_i v_i`` the control points are (``h_k = t_k - t_{k-1}``)
    ``b_i^- = Exp_{p_i}(-h_i u_i)``, ``b_i^+ = Exp_{p_i}(h_{i+1} u_i)`` and, next to the quadratic end segments,
    ``b_1^- = Exp_{p_1}(-(3/2) h_1 u_1)``, ``b_{n-1}^+ = Exp_{p_{n-1}}((3/2) h_n u_{n-1})``; then
    ``beta'(t_i) = 3 u_i`` from both sides. The magnitudes solve ``M alpha = r`` with
    ``M_ii = 2 (1/h_i + 1/h_{i+1})``, ``M_{i,i+1} = <v_i, v_{i+1}> / h_{i+1}`` and
    ``r_i = w_{i+1} <Log_{p_i} p_{i+1}, v_i> / h_{i+1}^2 - w_i <Log_{p_i} p_{i-1}, v_i> / h_i^2``, where
    ``w = 2/3`` for the quadratic end segments and 1 otherwise. The seed prints the last right-hand side with
    the wrong sign; this is the corrected system. In the periodic case every ``w`` is 1 and the indices wrap.
    """
    if directions not in ("bisector", "free"):
        raise InvalidInputError(f"directions must be 'bisector' or 'free', got {directions!r}")
    points, times = _validate(manifold, points, times, periodic)
    m = manifold
    h = np.diff(times)
    n_pts = points.shape[0]

    shift = None
    if period_shift is not None:
        if not (periodic and isinstance(m, Euclidean)):
            raise InvalidInputError("period_shift needs periodic=True on a Euclidean space")
        shift = np.asarray(period_shift, dtype=float)
        if shift.shape != tuple(m.point_shape) or not np.all(np.isfinite(shift)):
            raise InvalidInputError(f"period_shift must be a finite array of shape {m.point_shape}, got {shift!r}")
    if periodic:
        if n_pts < 2:
            raise TooFewPointsError("a periodic fit needs at least 2 points")
        knots = np.arange(n_pts)  # every point has a velocity
        prev_pts, next_pts = np.roll(points, 1, axis=0), np.roll(points, -1, axis=0)
        if shift is not None:  # neighbours across the wrap, lifted
            prev_pts[0] -= shift
            next_pts[-1] += shift
        h_left, h_right = np.roll(h, 1), h  # h_left[j] = h of the segment ending at knot j
        w_left = w_right = np.ones(n_pts)
    else:
        n = n_pts - 1
        if n == 1:
            m.log(points[0], points[1])  # raises CutLocusError where the geodesic is not unique
            return PiecewiseBezier(
                m,
                times,
                [points.copy()],
                alphas=np.zeros(0),
                directions=np.zeros((0,) + m.point_shape),
                knot_velocities=np.zeros((0,) + m.point_shape),
            )
        knots = np.arange(1, n)
        prev_pts, next_pts = points[:-2], points[2:]
        h_left, h_right = h[:-1], h[1:]
        w_left = np.where(knots == 1, 2.0 / 3.0, 1.0)
        w_right = np.where(knots == n - 1, 2.0 / 3.0, 1.0)
    base = points[knots]
    log_prev = m.log(base, prev_pts)
    log_next = m.log(base, next_pts)
    n_k = knots.shape[0]
    diag = 2.0 * (1.0 / h_left + 1.0 / h_right)
    # off-diagonal couples knot j and knot j+1 (wrapping when periodic) through the segment between them
    n_off = n_k if (periodic and n_k > 1) else n_k - 1
    off_h = h_right[:n_off]
    rhs_vec = m._scale(w_right / h_right**2, log_next) - m._scale(w_left / h_left**2, log_prev)

    if directions == "bisector":
        v = bisector_directions(m, base, log_prev, log_next)
        nxt = np.roll(v, -1, axis=0)[:n_off]
        coupling = m.inner(base[:n_off], v[:n_off], nxt) / off_h
        rhs = m.inner(base, rhs_vec, v)
        alphas = _solve_cyclic_tridiagonal(diag, coupling, rhs[:, None], periodic)[:, 0]
        u = m._scale(alphas, v)
    else:
        alphas, v = None, None
        u = _solve_free(m, base, diag, off_h, rhs_vec, periodic, n_off)

    steps_minus, steps_plus = _handle_steps(h, knots, periodic)
    knot_data = (base, log_prev, log_next, h_left, h_right, steps_minus, steps_plus, knots, n_pts)
    u_in, u_out, alphas = _shaped_velocities(m, knot_data, u, alphas, velocity_scale, handle_bound, monotone, tcb)

    segments = _control_points(m, points, steps_minus, steps_plus, knots, u_in, u_out, periodic)
    if shift is not None:  # the last segment ends at the lifted first point
        segments[-1] = segments[-1].copy()
        segments[-1][2:] += shift
    return PiecewiseBezier(
        m, times, segments, alphas=alphas, directions=v, knot_velocities=3.0 * u_out, periodic=periodic
    )


def _shaped_velocities(m, knot_data, u, alphas, velocity_scale, handle_bound, monotone, tcb):
    """The knots' incoming and outgoing velocities after ``velocity_scale``, ``handle_bound``, ``monotone`` and
    ``tcb`` (see :func:`fit_c1`), and the magnitudes ``alphas`` where they are still multiples of the
    directions (None otherwise)."""
    base, log_prev, log_next, h_left, h_right, steps_minus, steps_plus, knots, n_pts = knot_data
    sides = None  # the in and out factors relative to the common one, where they differ
    if velocity_scale is not None:
        scale = np.asarray(velocity_scale, dtype=float)
        if scale.shape not in ((n_pts,), (n_pts, 2)) or not np.all((scale >= 0.0) & (scale <= 1.0)):
            raise InvalidInputError(
                f"velocity_scale must have shape ({n_pts},) or ({n_pts}, 2) with values in [0, 1], "
                f"got {velocity_scale!r}"
            )
        if scale.ndim == 2:
            common = scale.max(axis=1)
            if not np.array_equal(scale[:, 0], scale[:, 1]):
                sides = scale / np.where(common > 0, common, 1.0)[:, None]
            scale = common
        u = m._scale(scale[knots], u)
        if alphas is not None:
            alphas = alphas * scale[knots]

    if handle_bound is not None:
        if not (isinstance(handle_bound, (int, float)) and 0 < handle_bound < np.inf):
            raise InvalidInputError(f"handle_bound must be a finite number > 0, got {handle_bound!r}")
        shrink = _corridor_factors(m, base, u, log_prev, log_next, steps_minus, steps_plus, float(handle_bound))
        u = m._scale(shrink, u)
        if alphas is not None:
            alphas = alphas * shrink
    if monotone is not False:
        if not isinstance(m, Euclidean):
            raise InvalidInputError("monotone needs a Euclidean space")
        share = np.broadcast_to(EXTREMUM_HANDLE if monotone is True else np.asarray(monotone, float), m.point_shape)
        if not np.all((share >= 0.0) & (share <= 1.0)):
            raise InvalidInputError(f"monotone shares must be in [0, 1], got {monotone!r}")
        u = _monotone_velocities(u, log_prev, log_next, steps_minus, steps_plus, share)
        alphas = None  # limited per coordinate: no longer a multiple of the directions
    u_in = u_out = u
    if tcb is not None:
        u_in, u_out = _kochanek_bartels(m, u, log_prev, log_next, h_left, h_right, _validate_tcb(tcb, n_pts)[knots])
        if alphas is not None and not np.array_equal(u_in, u):
            alphas = None
    if sides is not None:
        u_in, u_out = m._scale(sides[knots, 0], u_in), m._scale(sides[knots, 1], u_out)
        alphas = None

    return u_in, u_out, alphas


def _handle_steps(h, knots, periodic):
    """The time steps of each knot's two handles, ``(h_i, h_{i+1})``, with 3/2 next to a quadratic end."""
    if periodic:
        return np.roll(h, 1), h.copy()
    n = h.shape[0]
    return np.where(knots == 1, 1.5, 1.0) * h[knots - 1], np.where(knots == n - 1, 1.5, 1.0) * h[knots]


def _corridor_factors(m, base, u, log_prev, log_next, steps_minus, steps_plus, kappa):
    """Factors in (0, 1] that bring each handle within ``kappa`` times the distance to that side's neighbour."""
    speed = m.norm(base, u)
    room = np.minimum(
        kappa * m.norm(base, log_prev) / np.maximum(steps_minus, 1e-300),
        kappa * m.norm(base, log_next) / np.maximum(steps_plus, 1e-300),
    )
    return np.where(speed > room, room / np.maximum(speed, 1e-300), 1.0)


#: with ``monotone``, at a knot where a coordinate's data has a local extremum its velocity is limited to this
#: share of the monotone bound instead of Fritsch–Carlson's 0, so the path keeps moving through the keyframe
#: (a zero in every coordinate is a visible stop) while the overshoot past the extremum stays a small fraction
#: of the shorter chord
EXTREMUM_HANDLE = 0.5


def _monotone_velocities(u, log_prev, log_next, steps_minus, steps_plus, extremum_share):
    """Fritsch–Carlson per coordinate (see :func:`fit_c1`, ``monotone``)."""
    before, after = -log_prev, log_next  # the chords into and out of each knot
    expand = (slice(None),) + (None,) * (u.ndim - 1)
    limit = np.minimum(np.abs(before) / steps_minus[expand], np.abs(after) / steps_plus[expand])
    limit = np.where(before * after > 0.0, limit, extremum_share * limit)
    return np.clip(u, -limit, limit)


def _validate_tcb(tcb, n_pts):
    values = np.asarray(tcb, dtype=float)
    if values.shape != (n_pts, 3) or not np.all(np.isfinite(values)) or np.any(np.abs(values) > 1.0):
        raise InvalidInputError(f"tcb must have shape ({n_pts}, 3) with values in [-1, 1], got {tcb!r}")
    return values


def _kochanek_bartels(m, u, log_prev, log_next, h_left, h_right, tcb):
    """Incoming and outgoing velocities with Kochanek–Bartels tension, continuity and bias (see :func:`fit_c1`)."""
    tension, cont, bias = tcb[:, 0], tcb[:, 1], tcb[:, 2]
    before = m._scale(-1.0 / h_left, log_prev)
    after = m._scale(1.0 / h_right, log_next)
    bc = bias * cont

    def side(a_coef, b_coef):
        delta = m._scale(a_coef / 6.0, before) + m._scale(b_coef / 6.0, after)
        return m._scale(1.0 - tension, u + delta)  # the chords are tangent at the knot: so is the sum

    return side(bias - cont - bc, cont - bias - bc), side(bias + cont + bc, bc - bias - cont)


def _solve_cyclic_tridiagonal(diag, off, rhs, periodic):
    """Solve the symmetric (cyclic) tridiagonal system with ``diag``, ``off`` and rhs ``(n, r)``.

    ``off[j]`` couples unknowns j and j+1 (and, when ``len(off) == n``, the last with the first).
    The matrix is strictly diagonally dominant, hence SPD, for any data (``c1-bezier.md`` section 1).
    """
    return _solve_block_system(diag, off[:, None, None], rhs, 1)


def _solve_block_system(diag, blocks, rhs, d):
    """Solve the symmetric block (cyclic) tridiagonal system ``K x = g`` with blocks of size ``d``.

    ``K_jj = diag[j] I_d``, ``K_{j,j+1} = blocks[j]`` (``(d, d)``), ``K_{j+1,j} = blocks[j]^T``, indices mod n;
    ``rhs`` has shape ``(n * d, r)`` or ``(n, r)`` when ``d = 1``. Returns shape ``(n, r)`` / ``(n * d,)``-like.
    """
    n = diag.shape[0]
    rhs = np.asarray(rhs, dtype=float)
    if n == 1:
        return rhs / diag[0]
    eye = np.arange(d)
    r, c = np.meshgrid(eye, eye, indexing="ij")
    j = np.arange(blocks.shape[0])[:, None, None]
    jn = (j + 1) % n
    rows = np.concatenate([(np.arange(n)[:, None] * d + eye).ravel(), (j * d + r).ravel(), (jn * d + c).ravel()])
    cols = np.concatenate([(np.arange(n)[:, None] * d + eye).ravel(), (jn * d + c).ravel(), (j * d + r).ravel()])
    vals = np.concatenate([np.repeat(diag, d), blocks.ravel(), blocks.ravel()])
    mat = sp.csc_matrix((vals, (rows, cols)), shape=(n * d, n * d))  # duplicates (n = 2 cyclic) are summed
    return np.asarray(spla.spsolve(mat, rhs)).reshape(rhs.shape)


def _solve_free(m, base, diag, off_h, rhs_vec, periodic, n_off):
    """Optimal free velocities ``u_i`` (``c1-bezier.md`` section 4)."""
    n_k = base.shape[0]
    basis = m.tangent_basis(base)
    shape = m.point_shape
    if basis is None:
        flat = rhs_vec.reshape(n_k, -1)
        u = _solve_cyclic_tridiagonal(diag, 1.0 / off_h, flat, periodic).reshape((n_k,) + shape)
        return m.project_tangent(base, u)
    d = basis.shape[-1]
    cols = np.moveaxis(basis, -1, 1)  # (n_k, d, *point_shape)
    b_here = cols[:n_off, :, None]  # (n_off, d, 1, *point_shape)
    b_next = np.roll(cols, -1, axis=0)[:n_off, None, :]  # (n_off, 1, d, *point_shape)
    at = base[:n_off].reshape((n_off, 1, 1) + shape)
    # K_{j,j+1}[a, b] = <B_j[a], B_{j+1}[b]> / h_{j+1}, in the (ambient) inner product of the manifold
    blocks = m.inner(at, b_here, b_next) / off_h[:, None, None]
    g = m.inner(base.reshape((n_k, 1) + shape), cols, rhs_vec[:, None])  # (n_k, d)
    x = _solve_block_system(diag, blocks, g.reshape(-1, 1), d).reshape(n_k, d)
    return np.einsum("k...d,kd->k...", basis, x)


def _control_points(m, points, steps_minus, steps_plus, knots, u_in, u_out, periodic):
    """Control points of every segment from the knot velocities (``c1-bezier.md`` section 3): ``u_in`` sets
    the handle ``b_i^-`` that ends the segment into knot i, ``u_out`` the handle ``b_i^+`` that starts the next
    (the same for a C1 fit); ``steps_*`` from :func:`_handle_steps`."""
    n_seg = len(knots) if periodic else len(knots) + 1
    if periodic:
        n_pts = points.shape[0]  # b_j^+ starts segment j, b_j^- ends the one before
        base = points
    else:
        n = n_seg
        base = points[knots]  # knot i (1..n-1) <-> row i-1 of u
    handle_plus, handle_minus = m._scale(steps_plus, u_out), m._scale(-steps_minus, u_in)
    ok = m.within_injectivity_radius(base, handle_plus) & m.within_injectivity_radius(base, handle_minus)
    if not np.all(ok):
        longest = float(np.max(np.maximum(m.norm(base, handle_plus), m.norm(base, handle_minus))))
        raise CutLocusError(
            f"a control-point handle (length up to {longest:.3g}) reaches the injectivity radius "
            f"{m.injectivity_radius:.3g} of {m!r}: the data points are too far apart for a C1 Bézier fit"
        )
    plus, minus = m.exp(base, handle_plus), m.exp(base, handle_minus)
    if periodic:
        segs = [np.stack([points[k], plus[k], minus[(k + 1) % n_pts], points[(k + 1) % n_pts]]) for k in range(n_seg)]
    else:
        segs = [np.stack([points[0], minus[0], points[1]])]
        segs += [np.stack([points[k - 1], plus[k - 2], minus[k - 1], points[k]]) for k in range(2, n)]
        segs.append(np.stack([points[n - 1], plus[-1], points[n]]))
    return segs
