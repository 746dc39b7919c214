"""Alignment of SRV functions: rotation and starting point (FFT) and elastic reparametrisation (DP).

Design note, section 3. For a cyclic shift ``tau`` write ``q1(. + tau)_k = q1_{k + tau}``. With the 2-vectors
read as complex numbers ``z = x + i y``,

    ``<q0, R(theta) q1(. + tau)> = Re( e^{i theta} c(tau) )``,  ``c(tau) = (1/N) sum_k conj(z0_k) z1_{k+tau}``,

so the best rotation for a shift is ``theta = -arg c(tau)`` with value ``|c(tau)|`` (the ``sqrt(a^2 + b^2)`` of
the note), and all N values ``c(tau)`` are one circular cross-correlation: three FFTs, O(N log N). Only proper
rotations are considered.

Reparametrisations act on the *curve*: a representative is stored as arc-length parameters ``u`` (shape (N,),
increasing, ``u_{N} = u_0 + 1``) at which the outline polygon is sampled, so that every representative is an
exactly closed polygon whose vertices lie on the outline. A start-point shift by ``tau`` (possibly fractional)
is ``u -> u + tau / N``; a reparametrisation ``gamma`` is ``u -> U(gamma(k / N))``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..polygon import arc_fractions, sample_closed
from .closed import CLOSURE_TOL, project_to_closed
from .dp import _jit, dp_steps, edge_costs_reference, solve_dp_reference, solve_dp_srv
from .refine import refine_warp
from .srv import l2_inner, rotate, srv_from_curve


# ------------------------------------------------------------------ rotation and starting point
def _complex(q):
    return q[..., 0] + 1j * q[..., 1]


def rotation_shift_correlation(q0: np.ndarray, q1: np.ndarray) -> np.ndarray:
    """``c(tau) = (1/N) sum_k conj(z0_k) z1_{k+tau}`` for every shift: shape ``(..., N)`` complex."""
    n = q0.shape[-2]
    f0 = np.fft.fft(_complex(q0), axis=-1)
    f1 = np.fft.fft(_complex(q1), axis=-1)
    return np.fft.ifft(np.conj(f0) * f1, axis=-1) / n


def best_rotation_shift(q0: np.ndarray, q1: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Best integer start shift and rotation of ``q1`` onto ``q0``, jointly, by FFT cross-correlation.

    Parameters
    ----------
    q0, q1 : ndarray of shape (..., N, 2)
        SRV functions (batch axes broadcast).

    Returns
    -------
    tau : ndarray of int, shape (...)
        Shift in ``0 .. N-1``: use ``np.roll(q1, -tau, axis=-2)``, i.e. ``q1(. + tau)``.
    theta : ndarray of shape (...)
        Counter-clockwise angle in ``(-pi, pi]``; ``rotate(np.roll(q1, -tau, -2), theta)`` is aligned with ``q0``.
    value : ndarray of shape (...)
        The maximised inner product ``<q0, R(theta) q1(. + tau)>``.
    """
    c = rotation_shift_correlation(q0, q1)
    tau = np.argmax(np.abs(c), axis=-1)
    best = np.take_along_axis(c, tau[..., None], axis=-1)[..., 0]
    return tau, -np.angle(best), np.abs(best)


def optimal_rotation(q0: np.ndarray, q1: np.ndarray) -> np.ndarray:
    """Angle ``theta`` (shape ``(...)``) maximising ``<q0, R(theta) q1>`` with no shift (closed form)."""
    c = np.sum(np.conj(_complex(q0)) * _complex(q1), axis=-1)
    return -np.angle(c)


def wrap_angle(angle):
    """Angle(s) wrapped into ``[-pi, pi)``."""
    return (np.asarray(angle) + np.pi) % (2.0 * np.pi) - np.pi


def limited_rotation(
    c: np.ndarray | complex, rotation_range: tuple[float, float] | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Best rotation and its value for correlations ``c`` (complex), optionally with the angle limited.

    ``<q0, R(theta) q1> = Re(e^{i theta} c)`` is maximised over ``theta`` in ``[centre - half, centre + half]``
    (``rotation_range = (centre, half)``; ``None``: every angle, value ``|c|``). The objective
    ``|c| cos(theta + arg c)`` is unimodal on the circle, so the limited optimum is the free one clipped to
    the range.

    Returns
    -------
    theta, value : ndarray of the shape of ``c``
    """
    free = -np.angle(c)
    if rotation_range is None:
        return free, np.abs(c)
    centre, half = rotation_range
    theta = centre + np.clip(wrap_angle(free - centre), -half, half)
    return theta, np.real(np.exp(1j * theta) * c)


def _subsample_peak(values, tau):
    """Fractional shift near the integer peak ``tau``: vertex of the parabola through ``values`` at ``tau - 1, tau,
    tau + 1`` (``values``: the best inner product for each shift, ``|c|`` without a rotation limit).

    (A Brent search on the resampled curve itself was tried: it changes the aligned distance by less than the
    O(h^2) resampling floor, at several times the cost.)
    """
    n = values.shape[-1]
    a = values
    ym, y0, yp = a[(tau - 1) % n], a[tau], a[(tau + 1) % n]
    den = ym - 2.0 * y0 + yp
    return tau + (float(np.clip(0.5 * (ym - yp) / den, -0.5, 0.5)) if den < 0 else 0.0)


# ------------------------------------------------------------------ elastic reparametrisation
def reparametrize_dp(
    q0: np.ndarray, q1: np.ndarray, neighbourhood: int = 4, closed: bool = True, band: int | None = None
) -> np.ndarray:
    """Optimal reparametrisation ``gamma`` of ``q1`` onto ``q0`` by dynamic programming (Srivastava 2011, s. 3).

    Maximises ``<q0, (q1 o gamma) sqrt(gamma')>`` over piecewise-linear increasing ``gamma`` with
    ``gamma(0) = 0``, ``gamma(1) = 1`` whose pieces join grid nodes ``(i / N, j / N)`` with slopes ``dj / di``,
    ``1 <= di, dj <= neighbourhood``, ``gcd(di, dj) = 1`` (slopes from ``1 / neighbourhood`` to
    ``neighbourhood``).

    Parameters
    ----------
    q0 : ndarray of shape (N, 2)
        Reference SRV function, piecewise constant on the edges ``[k / N, (k + 1) / N)``; trusted.
    q1 : ndarray of shape (N, 2) or (B, N, 2)
        The SRV function(s) to reparametrise; a batch is solved in one call.
    neighbourhood : int
        Largest step ``di`` or ``dj`` on the grid.
    closed : bool
        ``q1`` is periodic (a closed curve). With False (a piece of a curve) it is held constant beyond its
        first and last edge midpoints instead of wrapping around.
    band : int, optional
        For a ``q1`` already close to aligned, whose best warp is near the identity: search first only the
        warps within ``band`` columns of the diagonal (:func:`.dp.solve_dp_srv`'s ``width``, a fraction of the work),
        and the whole grid where the best of them runs along the band's edge. The result is the whole grid's
        wherever its best warp lies inside the band (the same warp, to the last bit).

    Returns
    -------
    gamma : ndarray of shape (N + 1,) or (B, N + 1)
        ``gamma(k / N)`` for ``k = 0 .. N``; increasing from 0 to 1.

    Notes
    -----
    The DP of :func:`.dp.edge_costs` and :func:`.dp.solve_dp`, one curve at a time, with each row's step costs
    computed as the recursion reaches it (:func:`.dp.solve_dp_srv`, compiled with numba: the same warp).
    ``q1`` between edge midpoints is interpolated linearly (periodically).
    """
    steps = dp_steps(neighbourhood)
    n = q0.shape[-2]

    def solve(q):
        if band is not None and band < n:
            gamma, _, inside = solve_dp_srv(q0, q, steps, closed, band)
            if inside:
                return gamma
        return solve_dp_srv(q0, q, steps, closed)[0]

    gammas = [solve(q) for q in q1.reshape(-1, *q1.shape[-2:])]
    return gammas[0] if q1.ndim == 2 else np.stack(gammas)


def reparametrize_dp_reference(
    q0: np.ndarray, q1: np.ndarray, neighbourhood: int = 4, closed: bool = True, band: int | None = None
) -> np.ndarray:
    """:func:`reparametrize_dp` in numpy, the whole batch in one row loop: the code before numba (with the cost
    products written out elementwise rather than as matrix products, so that they round alike).

    :func:`.dp.edge_costs_reference` and :func:`.dp.solve_dp_reference`; exactly the result of
    :func:`reparametrize_dp` (``band`` is accepted and the whole grid searched: the banded search returns
    the same warp wherever the band holds it). For the tests and the benchmark.
    """
    steps = dp_steps(neighbourhood)
    gammas, _ = solve_dp_reference(edge_costs_reference(q0, q1.reshape(-1, *q1.shape[-2:]), steps, closed), steps)
    return gammas[0] if q1.ndim == 2 else gammas


# ------------------------------------------------------------------ aligning an outline to a reference
#: largest ratio between the arc length an elastic alignment gives one sample and the uniform spacing (and the
#: inverse smallest ratio): the warp never lets N samples bunch so that a part of the outline gets too few
MAX_SLOPE = 8.0
#: rotation / start-point seeds (peaks of the FFT correlation) an elastic alignment starts from
N_SEEDS = 3
#: half-width of the band around the identity (a fraction of N, at least DP_BAND_MIN columns) that the DP
#: searches first in the rounds after the first (:func:`reparametrize_dp`'s ``band``; the whole grid where the
#: best warp in the band runs along its edge). At N = 200 (33 columns) on 16 MPEG-7 and test-silhouette pairs,
#: the whole grid's warps of those rounds kept within 25 columns of the identity (95 % within 14), those of
#: the first round up to 58: that round searches the whole grid.
DP_BAND = 1.0 / 6.0
DP_BAND_MIN = 8


@dataclass
class Alignment:
    """A representative of an outline's shape aligned to a reference SRV.

    Attributes
    ----------
    q : ndarray of shape (N, 2)
        Aligned SRV in C: ``rotate(unit SRV of sample_closed(poly, u), theta)``.
    theta : float
        Counter-clockwise rotation applied to the outline.
    u : ndarray of shape (N,)
        Increasing arc-length fractions of the outline's vertices (``u[0]`` is the start point).
    scale : float
        Length of the sampled polygon ``sample_closed(poly, u)`` (the SRV is divided by its square root).
    value : float
        ``<q0, q>``, the cosine of the L2 angle to the reference.
    """

    q: np.ndarray
    theta: float
    u: np.ndarray
    scale: float
    value: float


def _unit_srv(poly, u):
    q = srv_from_curve(sample_closed(poly, u))
    length = l2_inner(q, q)
    return project_to_closed(q), float(length)


class _Sampler:
    """:func:`_unit_srv` of one outline at many parameters: its edge lengths and their running sum computed
    once (an alignment resamples the same outline a dozen times or more), the rest compiled
    (:func:`_sampled_srv`); the points of :func:`~shapes_core.polygon.sample_closed`, the SRV of
    :func:`~.srv.srv_from_curve`, and :func:`~.closed.project_to_closed` where the normalised SRV is not closed
    to its tolerance."""

    def __init__(self, poly):
        self.closed = np.ascontiguousarray(np.vstack([poly, poly[:1]]), dtype=float)
        self.seg = np.linalg.norm(np.diff(self.closed, axis=0), axis=1)
        self.cum = np.concatenate([[0.0], np.cumsum(self.seg)])

    def unit_srv(self, u):
        """``(q, length)`` as :func:`_unit_srv` returns them for the parameters ``u`` (shape (N,))."""
        q = np.empty((len(u), 2))
        length, residual = _sampled_srv(self.closed, self.seg, self.cum, np.ascontiguousarray(u, dtype=float), q)
        if not residual <= CLOSURE_TOL:  # not closed to the tolerance after normalising (or zero)
            q = project_to_closed(q)
        return q, length


@_jit
def _sampled_srv(closed, seg, cum, u, q):  # pragma: no cover - compiled
    """The unit SRV of the outline (``closed``: its vertices, the first repeated; ``seg``, ``cum``: edge lengths
    and their running sum) sampled at the arc-length fractions ``u``, written into ``q`` (shape (N, 2)).

    Returns the length ``<q, q>`` of the sampled polygon and the closure residual ``|G(q)|`` of the normalised
    SRV (:func:`~.closed.closure_residual`)."""
    n = u.size
    total, last = cum[-1], seg.size - 1
    beta = np.empty((n, 2))
    for k in range(n):
        target = (u[k] % 1.0) * total
        idx = min(max(np.searchsorted(cum, target, side="right") - 1, 0), last)
        frac = (target - cum[idx]) / seg[idx] if seg[idx] > 0 else 0.0
        beta[k, 0] = closed[idx, 0] + frac * (closed[idx + 1, 0] - closed[idx, 0])
        beta[k, 1] = closed[idx, 1] + frac * (closed[idx + 1, 1] - closed[idx, 1])
    length = 0.0
    for k in range(n):
        dx, dy = n * (beta[(k + 1) % n, 0] - beta[k, 0]), n * (beta[(k + 1) % n, 1] - beta[k, 1])
        speed = np.sqrt(dx * dx + dy * dy)
        root = np.sqrt(speed) if speed > 0 else 1.0
        q[k, 0], q[k, 1] = dx / root, dy / root
        length += q[k, 0] * q[k, 0] + q[k, 1] * q[k, 1]
    length /= n
    if length <= 0.0:
        return length, np.inf
    size = np.sqrt(length)
    gx = gy = 0.0
    for k in range(n):
        q[k, 0] /= size
        q[k, 1] /= size
        speed = np.sqrt(q[k, 0] * q[k, 0] + q[k, 1] * q[k, 1])
        gx += q[k, 0] * speed
        gy += q[k, 1] * speed
    return length, np.sqrt(gx * gx + gy * gy) / n


@_jit
def _correlate(q0, q1):  # pragma: no cover - compiled
    """``sum_k conj(z0_k) z1_k`` for SRVs of shape (N, 2) read as complex numbers."""
    re = im = 0.0
    for k in range(q0.shape[0]):
        re += q0[k, 0] * q1[k, 0] + q0[k, 1] * q1[k, 1]
        im += q0[k, 0] * q1[k, 1] - q0[k, 1] * q1[k, 0]
    return complex(re, im)


@_jit
def _rotate_onto(q0, q1, theta, q):  # pragma: no cover - compiled
    """``q = R(theta) q1`` (written into ``q``) and ``<q0, q>``."""
    c, s = np.cos(theta), np.sin(theta)
    value = 0.0
    for k in range(q1.shape[0]):
        q[k, 0] = c * q1[k, 0] - s * q1[k, 1]
        q[k, 1] = s * q1[k, 0] + c * q1[k, 1]
        value += q0[k, 0] * q[k, 0] + q0[k, 1] * q[k, 1]
    return value / q1.shape[0]


def _reparametrize_params(u, gamma):
    """Parameters of the composed reparametrisation: ``U(gamma(k / N))`` for ``k = 0 .. N-1``.

    ``U`` is the piecewise-linear map ``k / N -> u_k`` extended by ``U(t + 1) = U(t) + 1``; ``gamma`` may be
    any increasing values (a start shift by ``tau`` samples is ``gamma(t) = t + tau / N``).
    """
    n = len(u)
    grid = np.arange(n + 1) / n
    whole = np.floor(gamma[:n])
    return np.interp(gamma[:n] - whole, grid, np.append(u, u[0] + 1.0)) + whole


def limit_slope(u: np.ndarray, max_slope: float = MAX_SLOPE) -> np.ndarray:
    """Arc-length parameters ``u`` (shape (N,), increasing, span < 1) with every spacing within a factor
    ``max_slope`` of the uniform one ``1 / N``.

    Spacings outside ``[1 / (N max_slope), max_slope / N]`` are clipped and the others rescaled so that they
    still add up to one turn; the start point ``u[0]`` is kept. A few passes reach a fixed point.
    """
    n = len(u)
    gaps = np.diff(np.append(u, u[0] + 1.0)) * n
    lo, hi = 1.0 / max_slope, max_slope
    if gaps.min() >= lo and gaps.max() <= hi:
        return u
    for _ in range(50):
        gaps = np.clip(gaps, lo, hi)
        free = (gaps > lo) & (gaps < hi)
        excess = gaps.sum() - n
        if abs(excess) < 1e-12 * n or not free.any():
            break
        gaps[free] -= excess * gaps[free] / gaps[free].sum()
    gaps *= n / gaps.sum()
    return u[0] + np.concatenate([[0.0], np.cumsum(gaps[:-1])]) / n


def _correlation_peaks(value, count):
    """Indices of the ``count`` highest circular local maxima of ``value`` (shape (N,)), best first."""
    peaks = np.flatnonzero((value >= np.roll(value, 1)) & (value > np.roll(value, -1)))
    if peaks.size == 0:
        peaks = np.array([int(np.argmax(value))])
    return peaks[np.argsort(value[peaks])[::-1][:count]]


def _roll_params(u, anchor):
    """Parameters ``u`` (increasing, less than a turn) renumbered to start at sample ``anchor``."""
    if anchor == 0:
        return u
    return np.concatenate([u[anchor:], u[:anchor] + 1.0])


def _unroll(u, anchor):
    """Inverse of :func:`_roll_params`."""
    if anchor == 0:
        return u
    n = len(u)
    return np.concatenate([u[n - anchor :] - 1.0, u[: n - anchor]])


def _rotated_onto(q0, rotation_range, u, q1, length):
    """The best rotation (within ``rotation_range``) of the unit SRV ``q1``, sampled at ``u``, onto ``q0``."""
    q0, q1 = np.ascontiguousarray(q0, dtype=float), np.ascontiguousarray(q1, dtype=float)
    theta = float(limited_rotation(_correlate(q0, q1), rotation_range)[0])
    q = np.empty_like(q1)
    value = _rotate_onto(q0, q1, theta, q)
    return Alignment(q, theta, u, length, float(value))


class _Aligner:
    """Rotation, start point and elastic matching of one outline onto a reference SRV ``q0``."""

    def __init__(self, q0, poly, subsample, rotation_range, neighbourhood, max_slope):
        self.q0, self.poly, self.n = q0, poly, q0.shape[0]
        self.sampler = _Sampler(poly)
        self.f0 = np.conj(np.fft.fft(_complex(q0)))  # for the correlations of rotation_shift_correlation
        self.subsample, self.rotation_range = subsample, rotation_range
        self.neighbourhood, self.max_slope = neighbourhood, max_slope

    def rotate_to(self, u, q1, length):
        """The best rotation of the unit SRV ``q1`` (sampled at ``u``) onto ``q0``: an :class:`Alignment`."""
        return _rotated_onto(self.q0, self.rotation_range, u, q1, length)

    def correlation(self, q1):
        """:func:`rotation_shift_correlation` of ``q0`` and ``q1``, with the transform of ``q0`` kept."""
        return np.fft.ifft(self.f0 * np.fft.fft(_complex(q1))) / self.n

    def peak_shift(self, value, tau):
        """Start shift in samples at the correlation peak ``tau`` (fractional with ``subsample``), in
        ``(-N/2, N/2]``."""
        shift = _subsample_peak(value, int(tau)) if self.subsample else float(tau)
        return shift - self.n if shift > self.n / 2 else shift

    def shifted(self, u, shift):
        """Start point moved by ``shift`` samples, then the best rotation.

        A shift of a piecewise-linear warp interpolates it, so every new spacing lies between two old ones
        and the warp's slope bound still holds.
        """
        if shift != 0.0:
            u = _reparametrize_params(u, (np.arange(self.n) + shift) / self.n)
        return self.rotate_to(u, *self.sampler.unit_srv(u))

    def seeds(self, count):
        """Rigid alignments (rotation and start point) at the ``count`` best peaks of the FFT correlation."""
        u = np.arange(self.n) / self.n
        q1, _ = self.sampler.unit_srv(u)
        _, value = limited_rotation(self.correlation(q1), self.rotation_range)
        return [self.shifted(u, self.peak_shift(value, tau)) for tau in _correlation_peaks(value, count)]

    def restart(self, al):
        """Rotation and start point re-optimised for an elastic alignment ``al`` (a fractional start shift)."""
        q1 = rotate(al.q, -al.theta)
        _, value = limited_rotation(self.correlation(q1), self.rotation_range)
        shift = self.peak_shift(value, np.argmax(value))
        return al if abs(shift) < 1e-9 else self.shifted(al.u, shift)

    def elastic(self, starts, rounds):
        """Alternate DP reparametrisation and rotation / start point from every start; the best result.

        The DP keeps the correspondence of the anchor sample fixed (``gamma(0) = 0``), so a start point that
        the rigid seed got slightly wrong would stay wrong: the rounds alternate the anchor between sample 0
        and sample N/2, so each round frees the point the previous one held.
        """
        active = list(starts)
        best = max(starts, key=lambda a: a.value)
        for round_ in range(rounds):
            if not active:
                break
            anchor = (round_ % 2) * (self.n // 2)
            q_ref = np.roll(self.q0, -anchor, axis=0)
            # after the first round the warp that is left to find is close to the identity
            band = None if round_ == 0 else max(DP_BAND_MIN, int(DP_BAND * self.n))
            gammas = reparametrize_dp(
                q_ref, np.stack([np.roll(a.q, -anchor, axis=0) for a in active]), self.neighbourhood, band=band
            )
            improved = []
            for al, gamma in zip(active, gammas):
                u = limit_slope(
                    _unroll(_reparametrize_params(_roll_params(al.u, anchor), gamma), anchor), self.max_slope
                )
                cand = self.rotate_to(u, *self.sampler.unit_srv(u))
                cand = max(cand, self.restart(cand), key=lambda a: a.value)
                if cand.value > al.value + 1e-9:
                    improved.append(cand)
                    if cand.value > best.value:
                        best = cand
            # after the first round the seeds have shown which branch they are on: follow the best only
            active = [max(improved, key=lambda a: a.value)] if improved else []
        return self.refined(best)

    def refined(self, al):
        """``al`` with its warp refined by gradient ascent on the exact value (:func:`.refine.refine_warp`),
        the slope bound applied again; ``al`` itself if that is no better."""
        theta = None if self.rotation_range is None else al.theta
        u, _ = refine_warp(self.q0, self.poly, al.u, theta)
        u = limit_slope(u, self.max_slope)
        cand = self.rotate_to(u, *self.sampler.unit_srv(u))
        return cand if cand.value > al.value else al


def align_outline(
    q0: np.ndarray,
    poly: np.ndarray,
    elastic: bool = False,
    subsample: bool = True,
    rounds: int = 4,
    neighbourhood: int = 4,
    rotation_range: tuple[float, float] | None = None,
    seeds: int = N_SEEDS,
    max_slope: float = MAX_SLOPE,
) -> Alignment:
    """Align an outline to a reference SRV: rotation and start point, optionally elastic reparametrisation.

    Parameters
    ----------
    q0 : ndarray of shape (N, 2)
        Reference SRV in C.
    poly : ndarray of shape (M, 2)
        The outline to align, as returned by :func:`~shapes_core.shape_space.srv.prepare_outline` (trusted).
    elastic : bool
        Also optimise the reparametrisation by dynamic programming, alternated with the rotation and start point
        step, at most ``rounds`` times or until ``<q0, q>`` stops increasing, then refine the warp by
        gradient ascent on the exact value (:func:`~shapes_core.shape_space.refine.refine_warp`). The search
        starts from the ``seeds`` best peaks of the rotation / start-point correlation (one peak can lock the
        DP onto the wrong branch) and keeps the best result.
    subsample : bool
        Refine the start point to a fraction of a sample (parabolic peak of the FFT correlation), so that a
        copy of an outline resampled from another start point aligns to rounding error rather than O(1/N).
        With False, shifts are whole samples and the vertices are exactly those of the uniform resampling.
    rounds : int
        Most DP / rotation rounds when ``elastic``.
    neighbourhood : int
        DP step neighbourhood (slopes from 1/neighbourhood to neighbourhood in one round).
    rotation_range : tuple of float, optional
        ``(centre, half_width)`` in radians: only rotations within ``half_width`` of ``centre`` are considered
        (:func:`limited_rotation`), and the start point is the best one for such a rotation. Default: any.
    seeds : int
        Number of correlation peaks the elastic search starts from.
    max_slope : float
        Bound on the composed warp (:func:`limit_slope`): each sample covers between ``1 / max_slope`` and
        ``max_slope`` times the uniform arc length.

    Returns
    -------
    Alignment
    """
    aligner = _Aligner(q0, poly, subsample, rotation_range, neighbourhood, max_slope)
    starts = aligner.seeds(seeds if elastic else 1)
    best = aligner.elastic(starts, rounds) if elastic else starts[0]
    best.q = project_to_closed(best.q)
    return best


def _invert_params(u_back, ref_fractions):
    """Parameters on an outline that match a reference's vertices, from the reverse alignment.

    ``u_back`` (shape (N,)) puts the reference's arc-length fraction ``u_back[k]`` against the outline's
    uniform sample ``k / N``; the result puts the outline's fraction against each reference vertex (at arc
    fractions ``ref_fractions``), i.e. the inverse map, increasing, spanning less than one turn.
    """
    n = len(u_back)
    grid = np.arange(n + 1) / n
    ext = np.append(u_back, u_back[0] + 1.0)
    x = ref_fractions + np.where(ref_fractions < u_back[0] - np.floor(u_back[0]), 1.0, 0.0) + np.floor(u_back[0])
    t = np.interp(x, ext, grid)
    wrap = np.flatnonzero(np.diff(t) < 0)
    if wrap.size:  # vertices before the start point of the reverse match
        t[: wrap[0] + 1] -= 1.0
    return t


def align_to_reference(
    q0: np.ndarray,
    ref_curve: np.ndarray,
    poly: np.ndarray,
    elastic: bool = False,
    subsample: bool = True,
    rotation_range: tuple[float, float] | None = None,
    ref_theta: float = 0.0,
    both_sides: bool = True,
    **options: Any,
) -> Alignment:
    """Align an outline to a reference from both sides and keep the better match.

    The elastic matching is a discrete search that depends on which curve is reparametrised: aligning the
    outline to the reference and aligning the reference to the outline (then inverting the correspondence)
    can differ by several percent. Both are tried and the one with the higher ``<q0, q>`` is returned, in
    the reference's parametrisation (vertex ``k`` of the result matches vertex ``k`` of ``ref_curve``).

    Each match gets its gradient refinement (:func:`~shapes_core.shape_space.refine.refine_warp`) in its own
    frame before the two are compared. Refining only the better of the two (unrefined) matches, or the
    inverted reverse match against ``q0`` instead, was tried for speed: the refinement gains up to 0.03 in
    value and reorders close candidates (one in ten on the test and MPEG-7 pairs), and the geodesic figures
    of ``benchmarks/bench_consistency.py`` moved by several percent.

    Parameters
    ----------
    q0 : ndarray of shape (N, 2)
        Reference SRV: the unit SRV of ``ref_curve`` rotated by ``ref_theta``.
    ref_curve : ndarray of shape (N, 2)
        The reference's sampled polygon (in its own, unrotated frame).
    poly : ndarray of shape (M, 2)
        The outline to align (trusted, :func:`~shapes_core.shape_space.srv.prepare_outline`).
    elastic, subsample, rotation_range, **options
        As in :func:`align_outline`.
    ref_theta : float
        The rotation that takes ``ref_curve`` to ``q0``'s frame.
    both_sides : bool
        With False, only the direct alignment (:func:`align_outline`). Rigid alignments are symmetric and
        always use only the direct one.

    Returns
    -------
    Alignment
    """
    forward = align_outline(q0, poly, elastic, subsample, rotation_range=rotation_range, **options)
    if not (elastic and both_sides):
        return forward
    n = q0.shape[0]
    q_poly = srv_of_outline(poly, n)
    back_range = None if rotation_range is None else (ref_theta - rotation_range[0], rotation_range[1])
    back = align_outline(q_poly, ref_curve, elastic, subsample, rotation_range=back_range, **options)
    u = _invert_params(back.u, arc_fractions(ref_curve))
    u = limit_slope(u, options.get("max_slope", MAX_SLOPE))
    reverse = _rotated_onto(q0, rotation_range, u, *_Sampler(poly).unit_srv(u))
    if reverse.value <= forward.value:
        return forward  # align_outline has projected it onto C already
    reverse.q = project_to_closed(reverse.q)
    return reverse


#: the gentler warp bound of the alternative alignments (:func:`alignment_candidates`): a warp that may not
#: squeeze parts of an outline as hard folds less often on the way
GENTLE_SLOPES = (3.0, 2.0)
#: rotation / start-point seeds whose elastic matches are alternatives of their own
CANDIDATE_SEEDS = 6
#: widths (standard deviation, share of the perimeter) of the smoothing under which both outlines are matched
#: again for an alternative: without the thin parts (legs, tentacles, fins) the warp does not squeeze them into
#: a few samples, and its geodesic often does not fold where the exact match's does (procedural horse -> fish:
#: at 2 % of the perimeter 0 of 19 in-between shapes fold, 7 % longer, where every exact match folds 9-14)
CANDIDATE_SMOOTHING = (0.005, 0.01, 0.02, 0.04)
#: the smoothed outlines are resampled to this many points per sample of the shape space
_SMOOTH_RESAMPLE = 4


def alignment_candidates(
    q0: np.ndarray,
    ref_curve: np.ndarray,
    poly: np.ndarray,
    subsample: bool = True,
    rotation_range: tuple[float, float] | None = None,
    ref_theta: float = 0.0,
    best: Alignment | None = None,
) -> list[Alignment]:
    """Near-optimal elastic alignments of an outline to a reference, best first: the alternatives a morph
    may prefer when the best one's geodesic folds an outline.

    The candidates are the two-sided best match (:func:`align_to_reference`, always first), the direct and
    the reverse match each on its own, the same under the gentler warp bounds :data:`GENTLE_SLOPES`, and the
    direct match started from each of the other :data:`CANDIDATE_SEEDS` rotation / start-point seeds alone
    (the best match follows only the most promising one), and the warps that match both outlines smoothed at
    the widths :data:`CANDIDATE_SMOOTHING` (:func:`_smoothed_warp`), applied to the outline itself.
    Duplicates (the same warp to 1e-6) are dropped.

    Parameters
    ----------
    q0, ref_curve, poly, subsample, rotation_range, ref_theta
        As for :func:`align_to_reference` (elastic matching is implied).
    best : Alignment, optional
        :func:`align_to_reference`'s result for these arguments, when the caller has it: it is returned first
        as it is (the same alignment, computed again, otherwise).

    Returns
    -------
    list of Alignment
        The first is what :func:`align_to_reference` returns; the rest by decreasing ``value``.
    """
    n = q0.shape[0]
    back_range = None if rotation_range is None else (ref_theta - rotation_range[0], rotation_range[1])
    q_poly = srv_of_outline(poly, n)
    sampler = _Sampler(poly)
    ref_fractions = arc_fractions(ref_curve)

    def reverse(slope):
        back = align_outline(q_poly, ref_curve, True, subsample, rotation_range=back_range, max_slope=slope)
        u = limit_slope(_invert_params(back.u, ref_fractions), slope)
        return _rotated_onto(q0, rotation_range, u, *sampler.unit_srv(u))

    found = []
    for slope in (MAX_SLOPE, *GENTLE_SLOPES):
        found.append(align_outline(q0, poly, True, subsample, rotation_range=rotation_range, max_slope=slope))
        found.append(reverse(slope))
    aligner = _Aligner(q0, poly, subsample, rotation_range, 4, MAX_SLOPE)
    for seed in aligner.seeds(CANDIDATE_SEEDS)[1:]:
        found.append(aligner.elastic([seed], 4))
    for width in CANDIDATE_SMOOTHING:
        u = _smoothed_warp(ref_curve, ref_theta, poly, width, subsample, rotation_range)
        found.append(_rotated_onto(q0, rotation_range, u, *sampler.unit_srv(u)))
    for al in found:
        al.q = project_to_closed(al.q)
    first = max(found[:2], key=lambda a: a.value)  # align_to_reference's choice
    rest = sorted((a for a in found if a is not first), key=lambda a: -a.value)
    best = first if best is None else best
    out = [best]
    for al in rest:
        if all(np.max(np.abs(np.mod(al.u - o.u + 0.5, 1.0) - 0.5)) > 1e-6 for o in out):
            out.append(al)
    return out


def _smoothed_warp(ref_curve, ref_theta, poly, width, subsample, rotation_range) -> np.ndarray:
    """The warp (arc fractions of ``poly``, one per sample of ``ref_curve``) of the elastic match of the two
    outlines both smoothed by a circular Gaussian of ``width`` times their sample count."""
    from scipy.ndimage import gaussian_filter1d

    n = ref_curve.shape[0]
    ref_smooth = gaussian_filter1d(ref_curve, width * n, axis=0, mode="wrap")
    q_ref = srv_from_curve(ref_smooth)
    q_ref = project_to_closed(rotate(q_ref / np.sqrt(l2_inner(q_ref, q_ref)), ref_theta))
    m = _SMOOTH_RESAMPLE * n
    poly_smooth = gaussian_filter1d(sample_closed(poly, np.arange(m) / m), width * m, axis=0, mode="wrap")
    al = align_outline(q_ref, poly_smooth, True, subsample, rotation_range=rotation_range)
    # arc fractions of the smoothed outline -> its vertex, which sits at arc fraction index / m of ``poly``
    fractions = np.append(arc_fractions(poly_smooth), 1.0)
    turns = np.floor(al.u)
    return turns + np.interp(al.u - turns, fractions, np.arange(m + 1)) / m


def srv_of_outline(poly: np.ndarray, n_samples: int) -> np.ndarray:
    """Unit-length SRV in C of an outline sampled uniformly from its first vertex: shape ``(n_samples, 2)``."""
    return _unit_srv(poly, np.arange(n_samples) / n_samples)[0]


__all__ = [
    "Alignment",
    "CANDIDATE_SMOOTHING",
    "GENTLE_SLOPES",
    "MAX_SLOPE",
    "align_outline",
    "align_to_reference",
    "alignment_candidates",
    "best_rotation_shift",
    "limit_slope",
    "limited_rotation",
    "optimal_rotation",
    "reparametrize_dp",
    "rotation_shift_correlation",
    "srv_of_outline",
]
