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
the unit tangent of the edge that ``u_k`` falls on. Value and gradient are one compiled pass over the samples
(:func:`_value_and_gradient`, numba), and L-BFGS-B runs without scipy's wrappers (:func:`_lbfgsb`).
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import minimize

from .dp import _jit

#: L-BFGS iterations of :func:`refine_warp` (the value gains little after about 30)
REFINE_ITERATIONS = 30


class _WarpObjective:
    """``-F`` and its gradient in the variables ``x = (u_0, w_0 .. w_{N-1})`` (module docstring); compiled
    (:func:`_value_and_gradient`)."""

    def __init__(self, q0, poly, theta):
        self.n = q0.shape[0]
        self.q0 = np.ascontiguousarray(q0, dtype=float)
        self.closed = np.ascontiguousarray(np.vstack([poly, poly[:1]]), dtype=float)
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
        x = np.asarray(x, dtype=float)
        fixed = self.theta is not None
        grad = np.empty_like(x)
        value = _value_and_gradient(
            x, self.q0, self.closed, self.seg, self.cum, fixed, float(self.theta) if fixed else 0.0, self.tiny, grad
        )
        return -value, -grad


@_jit
def _value_and_gradient(x, q0, closed, seg, cum, fixed, theta, tiny, grad):  # pragma: no cover - compiled
    """``F`` at the variables ``x``, its gradient written into ``grad``; the formulas of the module docstring,
    as loops."""
    n = q0.shape[0]
    total = cum[-1]
    # spacings g = softmax(w) and the warp u
    top = x[1]
    for k in range(2, n + 1):
        top = max(top, x[k])
    g = np.empty(n)
    for k in range(n):
        g[k] = np.exp(x[k + 1] - top)
    g /= g.sum()
    u = np.empty(n)
    u[0] = x[0]
    acc = 0.0
    for k in range(1, n):
        acc += g[k - 1]
        u[k] = x[0] + acc
    # the resampled outline and d beta / d u (complex numbers as pairs of reals)
    bx, by, tx, ty = np.empty(n), np.empty(n), np.empty(n), np.empty(n)
    last = seg.size - 1
    for k in range(n):
        target = (u[k] % 1.0) * total
        idx = min(max(np.searchsorted(cum, target, side="right") - 1, 0), last)
        length = seg[idx] if seg[idx] > 0 else 1.0
        ex, ey = closed[idx + 1, 0] - closed[idx, 0], closed[idx + 1, 1] - closed[idx, 1]
        t = (target - cum[idx]) / length
        bx[k], by[k] = closed[idx, 0] + t * ex, closed[idx, 1] + t * ey
        tx[k], ty[k] = ex / length * total, ey / length * total
    # SRV, correlation c with q0, value
    zx, zy, size = np.empty(n), np.empty(n), np.empty(n)
    cr = ci = 0.0
    total_length = 0.0
    for k in range(n):
        zx[k], zy[k] = bx[(k + 1) % n] - bx[k], by[(k + 1) % n] - by[k]
        size[k] = max(np.sqrt(zx[k] * zx[k] + zy[k] * zy[k]), tiny)
        r = 1.0 / np.sqrt(size[k])
        cr += (q0[k, 0] * zx[k] + q0[k, 1] * zy[k]) * r  # conj(z0) z / sqrt|z|
        ci += (q0[k, 0] * zy[k] - q0[k, 1] * zx[k]) * r
        total_length += size[k]
    root_n, root_length = np.sqrt(n), np.sqrt(total_length)
    cr, ci = cr / root_n, ci / root_n
    if fixed:
        er, ei = np.cos(theta), np.sin(theta)
    else:
        mod = max(np.sqrt(cr * cr + ci * ci), 1e-300)
        er, ei = cr / mod, -ci / mod
    value = (er * cr - ei * ci) / root_length
    # gradient: dF/dz_k, then dF/du_k, then through the softmax
    gx, gy = np.empty(n), np.empty(n)
    for k in range(n):
        ar = (er * q0[k, 0] + ei * q0[k, 1]) / root_n  # a = e conj(z0) / sqrt(N)
        ai = (ei * q0[k, 0] - er * q0[k, 1]) / root_n
        s = np.sqrt(size[k])
        along = (ar * zx[k] - ai * zy[k]) / (2.0 * size[k] * size[k] * s)  # Re(a z) / (2 s^5)
        shrink = value / (2.0 * total_length * size[k])
        gx[k] = (ar / s - along * zx[k]) / root_length - shrink * zx[k]
        gy[k] = (-ai / s - along * zy[k]) / root_length - shrink * zy[k]
    grad_u = np.empty(n)
    whole = 0.0
    for k in range(n):
        grad_u[k] = (gx[k - 1] - gx[k]) * tx[k] + (gy[k - 1] - gy[k]) * ty[k]
        whole += grad_u[k]
    # u_k depends on g_j for j < k: dF/dg_j = sum_{k > j} dF/du_k
    grad_g = np.empty(n)
    after = 0.0
    for j in range(n - 1, -1, -1):
        grad_g[j] = after
        after += grad_u[j]
    mean = 0.0
    for j in range(n):
        mean += g[j] * grad_g[j]
    grad[0] = whole
    for j in range(n):
        grad[j + 1] = g[j] * (grad_g[j] - mean)
    return value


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
    x, f = _lbfgsb(objective, x0, int(iterations))
    refined, _ = objective.params(x)
    return refined, -float(f)


def _lbfgsb(objective, x0, iterations):
    """``(x, f)``: the minimum of ``objective`` (``f`` and its gradient) by scipy's L-BFGS-B without bounds,
    at most ``iterations`` iterations, default tolerances.

    The loop of ``scipy.optimize.minimize(method="L-BFGS-B")`` around its compiled step ``setulb``, without
    the layers of bookkeeping around the objective that took most of the time of a refinement (60 % at
    N = 200): the same calls in the same order, so the same iterates to the last bit (a test compares the
    two). ``setulb`` is scipy's private interface: where it is missing or differs, ``minimize`` itself runs.
    """
    try:
        return _lbfgsb_loop(objective, x0, iterations)
    except (AttributeError, ImportError, TypeError, ValueError):  # another scipy's private setulb
        result = minimize(objective, x0, jac=True, method="L-BFGS-B", options={"maxiter": iterations})
        return result.x, float(result.fun)


#: ``minimize``'s default tolerance on the relative decrease, as ``setulb`` takes it
_FACTR = 2.220446049250313e-09 / np.finfo(float).eps


def _lbfgsb_loop(objective, x0, iterations, memory=10, factr=_FACTR, pgtol=1e-5, max_line_search=20):
    """The driver loop of scipy's ``_minimize_lbfgsb`` (scipy >= 1.15) with its defaults, unbounded, no
    callback."""
    from scipy.optimize import _lbfgsb

    n = x0.size
    x = np.array(x0, dtype=np.float64)
    f: float | np.ndarray = np.array(0.0, dtype=np.float64)
    g = np.zeros(n, dtype=np.float64)
    lower, upper, bounded = np.zeros(n), np.zeros(n), np.zeros(n, dtype=np.int32)
    wa = np.zeros(2 * memory * n + 5 * n + 11 * memory * memory + 8 * memory)
    iwa = np.zeros(3 * n, dtype=np.int32)
    task, ln_task = np.zeros(2, dtype=np.int32), np.zeros(2, dtype=np.int32)
    lsave, isave, dsave = np.zeros(4, dtype=np.int32), np.zeros(44, dtype=np.int32), np.zeros(29)
    done = 0
    while True:
        g = g.astype(np.float64)
        _lbfgsb.setulb(
            memory, x, lower, upper, bounded, f, g, factr, pgtol, wa, iwa, task, lsave, isave, dsave,
            max_line_search, ln_task,
        )  # fmt: skip
        if task[0] == 3:  # evaluate f and g at x
            f, g = objective(x)
        elif task[0] == 1:  # a new iterate
            done += 1
            if done >= iterations:
                task[0], task[1] = 5, 504  # stop: iteration limit
        else:
            break
    return x, float(f)


__all__ = ["REFINE_ITERATIONS", "refine_warp"]
