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
from math import gcd

import numpy as np

from .closed import project_to_closed
from .srv import inner, rotate, sample_closed, srv_from_curve


# ------------------------------------------------------------------ rotation and starting point
def _complex(q):
    return q[..., 0] + 1j * q[..., 1]


def rotation_shift_correlation(q0, q1):
    """``c(tau) = (1/N) sum_k conj(z0_k) z1_{k+tau}`` for every shift: shape ``(..., N)`` complex."""
    n = q0.shape[-2]
    f0 = np.fft.fft(_complex(q0), axis=-1)
    f1 = np.fft.fft(_complex(q1), axis=-1)
    return np.fft.ifft(np.conj(f0) * f1, axis=-1) / n


def best_rotation_shift(q0, q1):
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


def optimal_rotation(q0, q1):
    """Angle ``theta`` (shape ``(...)``) maximising ``<q0, R(theta) q1>`` with no shift (closed form)."""
    c = np.sum(np.conj(_complex(q0)) * _complex(q1), axis=-1)
    return -np.angle(c)


def wrap_angle(angle):
    """Angle(s) wrapped into ``[-pi, pi)``."""
    return (np.asarray(angle) + np.pi) % (2.0 * np.pi) - np.pi


def limited_rotation(c, rotation_range=None):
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
def _dp_steps(neighbourhood):
    return [(di, dj) for di in range(1, neighbourhood + 1) for dj in range(1, neighbourhood + 1)
            if gcd(di, dj) == 1]


def reparametrize_dp(q0, q1, neighbourhood=4):
    """Optimal reparametrisation ``gamma`` of ``q1`` onto ``q0`` by dynamic programming (Srivastava 2011, s. 3).

    Maximises ``<q0, (q1 o gamma) sqrt(gamma')>`` over piecewise-linear increasing ``gamma`` with
    ``gamma(0) = 0``, ``gamma(1) = 1`` whose pieces join grid nodes ``(i / N, j / N)`` with slopes ``dj / di``,
    ``1 <= di, dj <= neighbourhood`` (slopes from ``1 / neighbourhood`` to ``neighbourhood``).

    Parameters
    ----------
    q0, q1 : ndarray of shape (N, 2)
        SRV functions, piecewise constant on the edges ``[k / N, (k + 1) / N)``; trusted.
    neighbourhood : int
        Largest step ``di`` or ``dj`` on the grid.

    Returns
    -------
    gamma : ndarray of shape (N + 1,)
        ``gamma(k / N)`` for ``k = 0 .. N``; increasing from 0 to 1.

    Notes
    -----
    The cost of every grid edge is computed up front, one matrix product per step and sub-sample; the DP then
    loops over the N rows with a vectorised update of each whole row (no loop over the N x N cells).
    ``q1`` between edge midpoints is interpolated linearly (periodically).
    """
    n = q0.shape[0]
    steps = _dp_steps(neighbourhood)
    mid = np.arange(-1, n + 2) + 0.5                              # midpoints of q1's edges, one extra each side
    q1ext = q1[np.arange(-1, n + 2) % n]
    costs = []
    for di, dj in steps:
        m = dj / di
        j0 = np.arange(n + 1 - dj)
        cost = np.zeros((n + 1 - di, n + 1 - dj))
        for r in range(di):
            s = j0 + m * (r + 0.5)
            q1s = np.stack([np.interp(s, mid, q1ext[:, 0]), np.interp(s, mid, q1ext[:, 1])], axis=1)
            cost += q0[r:r + n + 1 - di] @ q1s.T
        costs.append(cost * (np.sqrt(m) / n))
    energy = np.full((n + 1, n + 1), -np.inf)
    energy[0, 0] = 0.0
    choice = np.zeros((n + 1, n + 1), dtype=np.intp)
    cand = np.full((len(steps), n + 1), -np.inf)
    cols = np.arange(n + 1)
    for i in range(1, n + 1):
        for s, (di, dj) in enumerate(steps):
            i0 = i - di
            if i0 >= 0:
                np.add(energy[i0, :n + 1 - dj], costs[s][i0], out=cand[s, dj:])
        arg = np.argmax(cand, axis=0)
        choice[i] = arg
        energy[i] = cand[arg, cols]
    # backtrack from (N, N): O(N) steps
    path_i, path_j = [n], [n]
    i = j = n
    while i > 0:
        di, dj = steps[choice[i, j]]
        i, j = i - di, j - dj
        path_i.append(i)
        path_j.append(j)
    return np.interp(np.arange(n + 1), path_i[::-1], path_j[::-1]) / n


# ------------------------------------------------------------------ aligning an outline to a reference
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
    length = inner(q, q)
    return project_to_closed(q), float(length)


def _reparametrize_params(u, gamma):
    """Parameters of the composed reparametrisation: ``U(gamma(k / N))`` for ``k = 0 .. N-1``.

    ``U`` is the piecewise-linear map ``k / N -> u_k`` extended by ``U(t + 1) = U(t) + 1``; ``gamma`` may be
    any increasing values (a start shift by ``tau`` samples is ``gamma(t) = t + tau / N``).
    """
    n = len(u)
    grid = np.arange(n + 1) / n
    whole = np.floor(gamma[:n])
    return np.interp(gamma[:n] - whole, grid, np.append(u, u[0] + 1.0)) + whole


def align_outline(q0, poly, elastic=False, subsample=True, rounds=3, neighbourhood=4, rotation_range=None):
    """Align an outline to a reference SRV: rotation and start point, optionally elastic reparametrisation.

    Parameters
    ----------
    q0 : ndarray of shape (N, 2)
        Reference SRV in C.
    poly : ndarray of shape (M, 2)
        The outline to align, as returned by :func:`~shapes_core.shape_space.srv.prepare_outline` (trusted).
    elastic : bool
        Also optimise the reparametrisation by dynamic programming, alternated with the rotation and start point
        step, at most ``rounds`` times or until ``<q0, q>`` stops increasing.
    subsample : bool
        Refine the start point to a fraction of a sample (parabolic peak of the FFT correlation), so that a
        copy of an outline resampled from another start point aligns to rounding error rather than O(1/N).
        With False, shifts are whole samples and the vertices are exactly those of the uniform resampling.
    rounds : int
        Most DP / rotation rounds when ``elastic``.
    neighbourhood : int
        DP step neighbourhood (slopes from 1/neighbourhood to neighbourhood).
    rotation_range : tuple of float, optional
        ``(centre, half_width)`` in radians: only rotations within ``half_width`` of ``centre`` are considered
        (:func:`limited_rotation`), and the start point is the best one for such a rotation. Default: any.

    Returns
    -------
    Alignment
    """
    n = q0.shape[0]
    u = np.arange(n) / n
    q1, length = _unit_srv(poly, u)

    def rotation_and_start(u, q1, length):
        _, value = limited_rotation(rotation_shift_correlation(q0, q1), rotation_range)
        tau = int(np.argmax(value))
        shift = _subsample_peak(value, tau) if subsample else float(tau)
        if shift > n / 2:
            shift -= n
        if shift != 0.0:
            u = _reparametrize_params(u, (np.arange(n) + shift) / n)
            q1, length = _unit_srv(poly, u)
        theta = float(limited_rotation(np.sum(np.conj(_complex(q0)) * _complex(q1)), rotation_range)[0])
        q = rotate(q1, theta)
        return u, q1, length, theta, q

    u, q1, length, theta, q = rotation_and_start(u, q1, length)
    best = Alignment(q, theta, u, length, float(inner(q0, q)))
    if elastic:
        for _ in range(rounds):
            gamma = reparametrize_dp(q0, best.q, neighbourhood)
            u2 = _reparametrize_params(best.u, gamma)
            q1, length = _unit_srv(poly, u2)
            u2, q1, length, theta, q = rotation_and_start(u2, q1, length)
            value = float(inner(q0, q))
            if value <= best.value + 1e-12:
                break
            best = Alignment(q, theta, u2, length, value)
    best.q = project_to_closed(best.q)
    return best


def srv_of_outline(poly, n_samples):
    """Unit-length SRV in C of an outline sampled uniformly from its first vertex: shape ``(n_samples, 2)``."""
    return _unit_srv(poly, np.arange(n_samples) / n_samples)[0]


__all__ = ["Alignment", "align_outline", "best_rotation_shift", "limited_rotation", "optimal_rotation",
           "reparametrize_dp", "rotation_shift_correlation", "srv_of_outline"]
