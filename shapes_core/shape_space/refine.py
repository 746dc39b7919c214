"""Gradient refinement of an elastic alignment: the continuous last step after the dynamic programme.

The DP (:func:`~shapes_core.shape_space.align.reparametrize_dp`) searches warps that are piecewise linear
on the N x N grid with a few slopes, and it scores them with ``q1`` interpolated between its samples, so its
optimum is only near the best warp. This step maximises the exact objective over every increasing warp, in
the spirit of fdasrsf's RBFGS option: the outline polygon is resampled at parameters ``u`` and

    ``F(u) = <q0, R(theta) q(u)> / |q(u)|``,   ``q(u)`` the edge-form SRV of ``sample_closed(poly, u)``,

with ``theta`` the best rotation (free) or a given one. ``F`` is the cosine of the L2 angle the alignment
reaches; it is smooth in ``u`` away from the polygon's vertices, and its gradient is analytic (below). The
warp is parametrised by its start ``u_0`` and by log-spacings ``w`` (``u_{k+1} - u_k = softmax(w)_k``), so
every iterate is increasing and spans one turn; L-BFGS (scipy) takes a few dozen steps.

Gradient. With ``z_k = beta_{k+1} - beta_k`` (complex), ``s_k = |z_k|^{1/2}``, ``q_k = sqrt(N) z_k / s_k``,
``c = (1/N) sum conj(z0_k) q_k`` and the length ``L = sum |z_k|``: ``F = Re(e c) / sqrt(L)`` with
``e = conj(c) / |c|`` (free rotation) or ``e^{i theta}``; writing ``a_k = e conj(z0_k) / sqrt(N)``,
``dF/dz_k = (conj(a_k) / s_k - Re(a_k z_k) z_k / (2 s_k^5)) / sqrt(L) - F z_k / (2 L |z_k|)`` (as a
2-vector), ``dF/dbeta_k = dF/dz_{k-1} - dF/dz_k``, and ``dbeta_k/du_k`` is the polygon's perimeter times
the unit tangent of the edge that ``u_k`` falls on.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import minimize

#: L-BFGS iterations of :func:`refine_warp` (the value gains little after about 30)
REFINE_ITERATIONS = 30


class _WarpObjective:
    """``-F`` and its gradient in the variables ``x = (u_0, w_0 .. w_{N-1})`` (module docstring)."""

    def __init__(self, q0, poly, theta):
        self.n = q0.shape[0]
        self.z0 = q0[:, 0] + 1j * q0[:, 1]
        self.closed = np.vstack([poly, poly[:1]])
        self.seg = np.linalg.norm(np.diff(self.closed, axis=0), axis=1)
        self.cum = np.concatenate([[0.0], np.cumsum(self.seg)])
        self.total = self.cum[-1]
        self.theta = theta
        # floor for an edge length, so that a (numerically) repeated point cannot divide by zero
        self.tiny = 1e-12 * self.total / self.n

    def params(self, x):
        """The warp ``u`` (shape (N,)) and the spacings ``g`` of the variables ``x``."""
        w = x[1:] - np.max(x[1:])
        g = np.exp(w)
        g /= g.sum()
        return x[0] + np.concatenate([[0.0], np.cumsum(g[:-1])]), g

    def __call__(self, x):
        u, g = self.params(x)
        target = np.mod(u, 1.0) * self.total
        idx = np.clip(np.searchsorted(self.cum, target, side="right") - 1, 0, self.seg.size - 1)
        edge = self.closed[idx + 1] - self.closed[idx]
        length = np.where(self.seg[idx] > 0, self.seg[idx], 1.0)
        beta = self.closed[idx] + ((target - self.cum[idx]) / length)[:, None] * edge
        tangent = (edge[:, 0] + 1j * edge[:, 1]) / length * self.total  # d beta / d u
        b = beta[:, 0] + 1j * beta[:, 1]
        z = np.roll(b, -1) - b
        size = np.maximum(np.abs(z), self.tiny)
        s = np.sqrt(size)
        c = np.sum(np.conj(self.z0) * z / s) / np.sqrt(self.n)  # (1/N) sum conj(z0) q
        total_length = size.sum()
        if self.theta is None:
            e = np.conj(c) / max(abs(c), 1e-300)
        else:
            e = np.exp(1j * self.theta)
        value = float(np.real(e * c)) / np.sqrt(total_length)
        a = e * np.conj(self.z0) / np.sqrt(self.n)
        grad_c = np.conj(a) / s - np.real(a * z) * z / (2.0 * s**5)
        grad_z = grad_c / np.sqrt(total_length) - value / (2.0 * total_length) * z / size
        grad_u = np.real(np.conj(np.roll(grad_z, 1) - grad_z) * tangent)
        after = np.cumsum(grad_u[::-1])[::-1]  # sum over k >= j
        grad_g = np.append(after[1:], 0.0)  # u_k depends on g_j for j < k
        grad_w = g * (grad_g - np.dot(g, grad_g))
        return -value, -np.concatenate([[grad_u.sum()], grad_w])


def refine_warp(
    q0: np.ndarray, poly: np.ndarray, u: np.ndarray, theta: float | None = None, iterations: int = REFINE_ITERATIONS
) -> tuple[np.ndarray, float]:
    """Refine an elastic alignment's warp by gradient ascent on the exact alignment value.

    Parameters
    ----------
    q0 : ndarray of shape (N, 2)
        Reference SRV in C (unit length).
    poly : ndarray of shape (M, 2)
        The outline being aligned (validated, counter-clockwise).
    u : ndarray of shape (N,)
        Starting warp: increasing arc-length fractions of ``poly``, less than one turn (an alignment's ``u``).
    theta : float, optional
        Keep this rotation fixed (a limited rotation range); default: the best rotation at every step.
    iterations : int
        Most L-BFGS iterations.

    Returns
    -------
    u : ndarray of shape (N,)
        The refined warp (increasing, spanning less than one turn).
    value : float
        ``F(u)``: the cosine of the L2 angle between ``q0`` and the rotated unit SRV of the resampled outline.
    """
    objective = _WarpObjective(q0, poly, theta)
    gaps = np.diff(np.append(u, u[0] + 1.0))
    x0 = np.concatenate([[u[0]], np.log(np.maximum(gaps, 1e-300))])
    result = minimize(objective, x0, jac=True, method="L-BFGS-B", options={"maxiter": int(iterations)})
    refined, _ = objective.params(result.x)
    return refined, -float(result.fun)


__all__ = ["REFINE_ITERATIONS", "refine_warp"]
