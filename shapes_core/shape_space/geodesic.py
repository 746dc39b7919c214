"""Geodesics in the pre-shape space C: path-straightening, discrete shooting (Exp) and Log (design note, s. 4).

A path is ``alpha_0 = q0, alpha_1, ..., alpha_K = q1`` (shape ``(..., K + 1, N, 2)``), every ``alpha_j`` in C.
Its discrete energy, the discretisation of the seed paper's equation (5), is

    ``E = (K / 2) sum_j |alpha_{j+1} - alpha_j|^2``                (L2 norm, ``|u|^2 = (1/N) sum_k |u_k|^2``)

and its length is ``L = sum_j 2 arcsin(|alpha_{j+1} - alpha_j| / 2)``, the sum of the great-circle arcs between
consecutive points (all of them lie on the unit sphere of L2), which is exact for a great circle.

Path-straightening (Klassen & Srivastava 2006): the L2 gradient of E at an interior point,
``-K (alpha_{j+1} - 2 alpha_j + alpha_{j-1})`` projected onto ``T_{alpha_j} C``, is turned into the gradient of the
Palais metric on path space by solving the 1-D Dirichlet Laplacian along j (a constant (K-1) x (K-1) matrix,
shared by all coordinates and all paths): with step 1 this moves a flat path straight onto the line between its
ends, so the number of iterations hardly depends on K. Each step re-projects the interior onto C and is halved
until the energy decreases. Critical points satisfy ``alpha_{j+1} - 2 alpha_j + alpha_{j-1}`` in the normal space
of C at ``alpha_j``: that is the discrete geodesic equation the shooting of :func:`exp_shoot` integrates, so Exp
and Log are exact inverses up to the convergence tolerance.

With ``optimize_rotation`` the end point is ``R(theta) q1`` and ``theta`` is optimised jointly with the path,
on the discrete energy itself: at the optimum the discrete angular momentum
``<alpha_{j+1}, J alpha_j>`` (conserved along a discrete geodesic) is zero, so the Log is exactly horizontal
(orthogonal to the rotation orbit ``J q0``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np
from numpy.typing import ArrayLike

from ..errors import ConvergenceError, CutLocusError
from .align import optimal_rotation
from .closed import (
    TangentFrame,
    closure_normals,
    closure_residual,
    normal_basis,
    project_tangent,
    project_to_closed,
)
from .srv import l2_inner, l2_norm, quarter_turn, rotate

#: default number of path segments K
N_PATH = 16


@dataclass
class GeodesicResult:
    """Output of :func:`path_straightening` for a batch of shape ``B`` (any leading axes).

    Attributes
    ----------
    path : ndarray of shape (*B, K + 1, N, 2)
        The discrete geodesic; ``path[..., 0, :, :] = q0`` and ``path[..., K, :, :] = rotate(q1, theta)``.
    theta : ndarray of shape B
        Rotation applied to ``q1`` (zero unless ``optimize_rotation``).
    length : ndarray of shape B
        Length ``L`` of the path (sum of great-circle arcs): the geodesic distance in C.
    energy : ndarray of shape B
        Final discrete energy ``E``; ``E >= (sum of chords)^2 / 2``, with equality for equally spaced points.
    iterations : ndarray of int, shape B
        Path-straightening iterations each path took.
    converged : ndarray of bool, shape B
        The step fell below ``gtol`` (or the energy stopped changing by more than ``rtol`` relative).
    gradient_norm : ndarray of shape B
        Largest L2 norm, over the interior points, of the Palais gradient step at the returned path (for a
        path that stopped because its energy no longer changed, evaluated after that last step).
    closure : ndarray of shape B
        Largest closure residual ``|G(alpha_j)|`` (gap / length) over the path.
    energy_history : ndarray of shape (n_iter + 1, *B)
        Energy before the first iteration and after every step a path took; NaN where it took none (the
        final check that finds the gradient small, or after it stopped).
    """

    path: np.ndarray
    theta: np.ndarray
    length: np.ndarray
    energy: np.ndarray
    iterations: np.ndarray
    converged: np.ndarray
    gradient_norm: np.ndarray
    closure: np.ndarray
    energy_history: np.ndarray = field(repr=False)

    def log(self) -> np.ndarray:
        """``Log_{q0}`` of the end point: shape ``(*B, N, 2)``; see :func:`log_from_path`."""
        return log_from_path(self.path, self.length)

    def at(self, t: ArrayLike) -> np.ndarray:
        """Points of the paths at parameters ``t`` (shape broadcasting with B); see :func:`evaluate_path`."""
        return evaluate_path(self.path, t)


# ------------------------------------------------------------------ path-space helpers
def path_energy(path: np.ndarray) -> np.ndarray:
    """Discrete energy ``(K / 2) sum_j |alpha_{j+1} - alpha_j|^2`` of paths ``(..., K + 1, N, 2)``: shape ``(...)``."""
    k = path.shape[-3] - 1
    d = np.diff(path, axis=-3)
    return 0.5 * k * l2_inner(d, d).sum(axis=-1)


def path_length(path: np.ndarray) -> np.ndarray:
    """Length ``sum_j 2 arcsin(|alpha_{j+1} - alpha_j| / 2)`` of paths on the unit sphere: shape ``(...)``."""
    chord = l2_norm(np.diff(path, axis=-3))
    return (2.0 * np.arcsin(np.clip(0.5 * chord, 0.0, 1.0))).sum(axis=-1)


@lru_cache(maxsize=32)
def _palais_inverse(k):
    """Inverse of the Dirichlet Laplacian ``tridiag(-1, 2, -1)`` on the K-1 interior nodes."""
    a = 2.0 * np.eye(k - 1) - np.eye(k - 1, k=1) - np.eye(k - 1, k=-1)
    inv = np.linalg.inv(a)
    inv.setflags(write=False)
    return inv


def _slerp_weights(phi, t):
    """Great-circle weights ``sin((1 - t) phi) / sin(phi)`` and ``sin(t phi) / sin(phi)`` (broadcast shapes),
    stable as ``phi -> 0`` (where they tend to ``1 - t`` and ``t``)."""
    sphi = np.sin(phi)
    small = sphi < 1e-8
    safe = np.where(small, 1.0, sphi)
    w0 = np.where(small, 1.0 - t, np.sin((1.0 - t) * phi) / safe)
    w1 = np.where(small, t, np.sin(t * phi) / safe)
    return w0, w1


def _sphere_arc(q0, q1, k):
    """Points ``j / K`` of the great circle of the L2 sphere from ``q0`` to ``q1``: shape (..., K + 1, N, 2)."""
    phi = np.arccos(np.clip(l2_inner(q0, q1), -1.0, 1.0))
    w0, w1 = _slerp_weights(phi[..., None], np.arange(k + 1) / k)
    return w0[..., None, None] * q0[..., None, :, :] + w1[..., None, None] * q1[..., None, :, :]


def _close_interior(path, q0, q1, what):
    """Project the interior points of ``path`` onto C and set its ends to ``q0`` and ``q1`` exactly (in place)."""
    path[..., 1:-1, :, :] = project_to_closed(path[..., 1:-1, :, :], what=what)
    path[..., 0, :, :] = q0
    path[..., -1, :, :] = q1
    return path


def great_circle_path(q0: np.ndarray, q1: np.ndarray, n_path: int = N_PATH) -> np.ndarray:
    """Great circle of the L2 sphere from ``q0`` to ``q1``, interior points projected onto C.

    Parameters
    ----------
    q0, q1 : ndarray of shape (..., N, 2)
        Points of C.
    n_path : int
        Number of segments K.

    Returns
    -------
    ndarray of shape (..., K + 1, N, 2)

    Raises
    ------
    CutLocusError
        ``q0`` and ``q1`` are antipodal on the sphere (the great circle is not unique).
    """
    q0, q1 = np.broadcast_arrays(q0, q1)
    if np.any(l2_inner(q0, q1) < np.cos(np.pi - 1e-6)):
        raise CutLocusError("the two curves are antipodal in C (q1 = -q0); the geodesic is not unique")
    return _close_interior(_sphere_arc(q0, q1, n_path), q0, q1, "great-circle path")


def _warm_path(init, q0, q1):
    """Warm start: the great circle between the new ends plus the old path's deviation from its own great circle.

    The deviation (what the curvature of C adds to the sphere's geodesic) changes slowly with the end points,
    so this is closer to the new geodesic than either the old path or the new great circle.
    """
    k = init.shape[-3] - 1
    path = init.copy()
    # paths whose ends did not move (beyond rounding) are kept as they are: the shift would be below 1e-12
    moved = np.maximum(l2_norm(q0 - init[..., 0, :, :]), l2_norm(q1 - init[..., -1, :, :])) > 1e-12
    if np.any(moved):
        old_gc = _sphere_arc(init[moved][..., 0, :, :], init[moved][..., -1, :, :], k)
        path[moved] += _sphere_arc(q0[moved], q1[moved], k) - old_gc
    return _close_interior(path, q0, q1, "warm-start path")


def _best_proportional_rotation(path):
    """The angle ``delta`` minimising the energy of ``path`` with ``alpha_j`` turned by ``(j / K) delta``.

    Every segment then turns by ``delta / K`` relative to its start, so (unit-norm points)
    ``E(delta) = K sum_j (1 - <R(delta / K) alpha_{j+1}, alpha_j>)``, whose minimum is closed form:
    ``delta = K atan2(sum_j <J alpha_{j+1}, alpha_j>, sum_j <alpha_{j+1}, alpha_j>)``.
    """
    k = path.shape[-3] - 1
    nxt, cur = path[..., 1:, :, :], path[..., :-1, :, :]
    a = l2_inner(nxt, cur).sum(axis=-1)
    b = l2_inner(quarter_turn(nxt), cur).sum(axis=-1)
    return k * np.arctan2(b, a)


# ------------------------------------------------------------------ path-straightening
def _palais_step(a, ainv, optimize_rotation):
    """Palais-metric gradient step ``w`` of paths ``a`` (shape (B, K + 1, N, 2)) and its norm (shape (B,)).

    The norm is the largest L2 norm over the interior points, and with ``optimize_rotation`` at least
    ``|dE/dtheta|``.
    """
    k = a.shape[1] - 1
    inner_pts = a[:, 1:-1]
    frame = TangentFrame(inner_pts)  # the point-only part of both projections, once
    grad = frame.project(-k * (a[:, 2:] - 2.0 * inner_pts + a[:, :-2]))
    w = frame.project((ainv @ grad.reshape(grad.shape[:2] + (-1,))).reshape(grad.shape) / k)
    g = np.sqrt(np.max(l2_inner(w, w), axis=-1))
    if optimize_rotation:
        # dE/dtheta = K <alpha_K - alpha_{K-1}, J alpha_K> (zero at the optimum); each candidate step is
        # turned by the exactly optimal proportional rotation, so this is ~0 after the first step
        dth = -k * l2_inner(a[:, -1] - a[:, -2], quarter_turn(a[:, -1]))
        g = np.maximum(g, np.abs(dth))
    return w, g


def _starting_path(q0, q1, n_path, init_path, optimize_rotation, theta):
    """The first iterate of :func:`path_straightening`, flattened over the batch: ``(path, theta)``.

    ``path`` has shape ``(B, K + 1, N, 2)`` and ends at ``R(theta) q1``.
    """
    batch = q0.shape[:-2]
    n = q0.shape[-1 - 1]
    q0f = q0.reshape((-1, n, 2))
    q1f = q1.reshape((-1, n, 2))
    nb = q0f.shape[0]
    if init_path is not None:
        init = np.broadcast_to(np.asarray(init_path, float), batch + np.shape(init_path)[-3:])
        init = init.reshape((nb,) + init.shape[-3:])
    if theta is None and optimize_rotation and init_path is not None:
        # the warm path ends at the discretely optimal rotation of the old pair; carry over its offset from
        # the closed-form L2 rotation (rotation equivariance: that offset is -theta_L2(old ends))
        th = optimal_rotation(q0f, q1f) - optimal_rotation(init[:, 0], init[:, -1])
    elif theta is None:
        th = optimal_rotation(q0f, q1f) if optimize_rotation else np.zeros(nb)
    else:
        th = np.broadcast_to(np.asarray(theta, float), batch).reshape(nb).copy()
    end = rotate(q1f, th)
    if init_path is not None:
        return _warm_path(init, q0f, end), th
    return great_circle_path(q0f, end, int(n_path)), th


def _line_search(path, active, a, w, e_old, eps, done, optimize_rotation, frac):
    """Backtracking along the Palais steps ``w`` of the active paths ``a = path[active]``.

    Each path not ``done`` halves its step ``eps`` (updated in place) until the energy does not rise; the
    accepted candidates are written into ``path`` at once. Returns ``(accepted, e_new, rot)``: which paths
    took a step (``done`` ones count as accepted), their new energies, and the rotation each step added.
    """
    inner_pts = a[:, 1:-1]
    accepted = done.copy()
    e_new = e_old.copy()
    todo = ~done
    rot = np.zeros(len(active))
    for _ in range(30):
        if not np.any(todo):
            break
        idx = np.flatnonzero(todo)
        sel = slice(None) if idx.size == len(active) else idx
        cand = np.empty((idx.size,) + a.shape[1:])
        cand[:, 0] = a[sel, 0]
        cand[:, -1] = a[sel, -1]
        cand[:, 1:-1] = project_to_closed(
            inner_pts[sel] - eps[sel, None, None, None] * w[sel], what="path-straightening iterate"
        )
        if optimize_rotation:
            rot[idx] = _best_proportional_rotation(cand)
            cand[:, 1:] = rotate(cand[:, 1:], rot[idx, None] * frac)
        ec = path_energy(cand)
        ok = ec <= e_old[idx]
        path[active[idx[ok]]] = cand[ok]  # ``a`` is a copy: the path can take the step at once
        e_new[idx[ok]] = ec[ok]
        accepted[idx[ok]] = True
        todo[idx[ok]] = False
        eps[idx[~ok]] *= 0.5
        if np.all(eps[todo] < 1e-10):
            break
    return accepted, e_new, rot


def path_straightening(
    q0: np.ndarray,
    q1: np.ndarray,
    n_path: int = N_PATH,
    init_path: np.ndarray | None = None,
    optimize_rotation: bool = False,
    theta: ArrayLike | None = None,
    gtol: float = 1e-9,
    rtol: float = 0.0,
    max_iter: int = 300,
) -> GeodesicResult:
    """Geodesics in C between ``q0`` and ``q1`` by path-straightening, many at once.

    Parameters
    ----------
    q0, q1 : ndarray of shape (*B, N, 2)
        End points in C (trusted; batch axes broadcast). One vectorised computation serves the whole batch.
    n_path : int
        Number of path segments K (ignored when ``init_path`` is given: its K is used).
    init_path : ndarray of shape (*B, K + 1, N, 2), optional
        Warm start, e.g. the converged path of a nearby pair (previous animation frame): the start is the
        great circle between the new end points plus the old path's deviation from its own great circle,
        projected onto C (kept as it is when the end points did not move). Without it, the great circle of
        the L2 sphere, projected onto C.
    optimize_rotation : bool
        Optimise the rotation ``theta`` of the end point ``R(theta) q1`` jointly with the path.
    theta : float or ndarray of shape B, optional
        Initial rotation when ``optimize_rotation`` (default: the closed-form L2-optimal one, corrected by the
        warm path's own offset from it when ``init_path`` is given), or the fixed rotation otherwise
        (default 0).
    gtol : float
        Stop a path when the largest L2 norm of its Palais gradient step (and, with rotation, ``|d theta|``)
        falls below ``gtol``.
    rtol : float
        Also stop when an accepted step lowers the energy by no more than ``rtol * E``; the default 0 stops
        only at ``gtol`` or when rounding leaves no step that lowers the energy.
    max_iter : int
        Iterations allowed; paths still moving then are returned with ``converged = False``.

    Returns
    -------
    GeodesicResult
        Paths, lengths, energies, iterations, convergence flags, energy history, closure residuals.

    Notes
    -----
    Converged paths are frozen while the others go on, so a batched call gives the same result as the stack
    of single calls. Every accepted step lowers the energy, so the result is never longer (in energy) than the
    initial path.
    """
    q0, q1 = np.broadcast_arrays(np.asarray(q0, float), np.asarray(q1, float))
    batch = q0.shape[:-2]
    path, th = _starting_path(q0, q1, n_path, init_path, optimize_rotation, theta)
    nb, k = path.shape[0], path.shape[1] - 1
    ainv = _palais_inverse(k)
    frac = np.arange(1, k + 1) / k  # share of a rotation step taken by alpha_1 .. alpha_K
    energy = path_energy(path)
    history = [energy.copy()]
    iterations = np.zeros(nb, dtype=int)
    converged = np.zeros(nb, dtype=bool)
    gnorm = np.full(nb, np.inf)
    step = np.ones(nb)
    active = np.arange(nb)
    for _ in range(max_iter):
        if active.size == 0:
            break
        a = path[active]
        w, g_act = _palais_step(a, ainv, optimize_rotation)
        done = g_act < gtol
        gnorm[active] = g_act
        e_old = energy[active]
        eps = step[active].copy()
        accepted, e_new, rot = _line_search(path, active, a, w, e_old, eps, done, optimize_rotation, frac)
        moved = accepted & ~done
        th[active[moved]] += rot[moved]
        energy[active] = e_new
        iterations[active[moved]] += 1
        stalled = ~accepted
        small_change = moved & (e_old - e_new <= rtol * e_old)
        stop = done | stalled | small_change
        converged[active[done | small_change]] = True
        # a step that had to be halved starts the next iteration from the halved size, grown back by 2
        step[active] = np.minimum(1.0, 2.0 * eps)
        row = np.full(nb, np.nan)
        row[active[moved]] = e_new[moved]
        history.append(row)
        # a path that stops after a step (energy no longer changing) reports the gradient where it ends
        ended = active[stop & moved]
        if ended.size:
            gnorm[ended] = _palais_step(path[ended], ainv, optimize_rotation)[1]
        active = active[~stop]
    closure = np.max(np.linalg.norm(closure_residual(path), axis=-1), axis=-1)
    length = path_length(path)
    return GeodesicResult(
        path=path.reshape(batch + path.shape[1:]),
        theta=th.reshape(batch),
        length=length.reshape(batch),
        energy=energy.reshape(batch),
        iterations=iterations.reshape(batch),
        converged=converged.reshape(batch),
        gradient_norm=gnorm.reshape(batch),
        closure=closure.reshape(batch),
        energy_history=np.array(history).reshape((len(history),) + batch),
    )


# ------------------------------------------------------------------ using a path
def log_from_path(path: np.ndarray, length: np.ndarray | None = None) -> np.ndarray:
    """``Log_{q0}(q1)`` from a discrete geodesic: ``K (alpha_1 - alpha_0)`` projected onto ``T_{q0} C``, scaled to L.

    Parameters
    ----------
    path : ndarray of shape (..., K + 1, N, 2)
        Discrete geodesics (as returned in :class:`GeodesicResult`).
    length : ndarray of shape (...), optional
        Their lengths (computed if not given).

    Returns
    -------
    ndarray of shape (..., N, 2)
        Tangent vectors at ``path[..., 0]`` of norm ``length`` (zero where the length is zero).
    """
    if length is None:
        length = path_length(path)
    d = project_tangent(path[..., 0, :, :], path[..., 1, :, :] - path[..., 0, :, :])
    nd = l2_norm(d)
    scale = np.where(nd > 0, length / np.where(nd > 0, nd, 1.0), 0.0)
    return scale[..., None, None] * d


def evaluate_path(path: np.ndarray, t: ArrayLike) -> np.ndarray:
    """Points at parameters ``t in [0, 1]`` of discrete geodesics.

    Between nodes ``j / K`` and ``(j + 1) / K`` the point is the great-circle interpolation of the two nodes,
    projected onto C; at the nodes it is the node itself (so ``t = 0`` and ``t = 1`` give the end points exactly).

    Parameters
    ----------
    path : ndarray of shape (*B, K + 1, N, 2)
    t : array_like of shape broadcasting with B
        Values outside [0, 1] are clipped.

    Returns
    -------
    ndarray of shape (*broadcast(B, t.shape), N, 2)
    """
    k = path.shape[-3] - 1
    batch = path.shape[:-3]
    t = np.asarray(t, dtype=float)
    out_shape = np.broadcast_shapes(batch, t.shape)
    idx = np.broadcast_to(np.arange(int(np.prod(batch, dtype=int))).reshape(batch), out_shape).ravel()
    tt = np.clip(np.broadcast_to(t, out_shape).ravel(), 0.0, 1.0)
    flat = path.reshape((-1,) + path.shape[-3:])
    j = np.minimum(np.floor(tt * k).astype(int), k - 1)
    f = tt * k - j
    a, b = flat[idx, j], flat[idx, j + 1]
    out = np.where((f == 0.0)[:, None, None], a, b)
    mid = np.flatnonzero((f > 0.0) & (f < 1.0))
    if mid.size:
        a, b, fm = a[mid], b[mid], f[mid]
        w0, w1 = _slerp_weights(np.arccos(np.clip(l2_inner(a, b), -1.0, 1.0)), fm)
        out[mid] = project_to_closed(w0[:, None, None] * a + w1[:, None, None] * b, what="geodesic point")
    return out.reshape(out_shape + path.shape[-2:])


# ------------------------------------------------------------------ shooting (Exp)
def _step_onto_c(y, base, guess0, tol=1e-14, max_iter=30):
    """Solve for ``x = y + c_0 base + c_1 n_1(base) + c_2 n_2(base)`` in C (3 unknowns, 3 equations)."""
    nu = normal_basis(base)  # (B, 3, N, 2)
    c = np.zeros(y.shape[:-2] + (3,))
    c[..., 0] = guess0
    for _ in range(max_iter):
        x = y + np.einsum("...j,...jki->...ki", c, nu)
        f = np.concatenate([(l2_inner(x, x) - 1.0)[..., None], closure_residual(x)], axis=-1)
        if np.all(np.abs(f) < tol):
            return x
        nx = closure_normals(x)  # (B, 2, N, 2)
        jac = np.empty(y.shape[:-2] + (3, 3))
        jac[..., 0, :] = 2.0 * l2_inner(x[..., None, :, :], nu)
        jac[..., 1:, :] = l2_inner(nx[..., :, None, :, :], nu[..., None, :, :, :])
        c = c - np.linalg.solve(jac, f[..., None])[..., 0]
    raise ConvergenceError(
        f"geodesic shooting: a step could not be put back on closed curves (residual "
        f"{float(np.max(np.abs(f))):.3g} after {max_iter} Newton iterations); the tangent vector is too long"
    )


def _shoot(q0, vhat, a, k):
    """Discrete geodesic with first step ``q0 + a vhat`` (+ normal part at q0), then the geodesic equation."""
    path = np.empty(q0.shape[:-2] + (k + 1,) + q0.shape[-2:])
    path[..., 0, :, :] = q0
    a_ = a[..., None, None]
    path[..., 1, :, :] = _step_onto_c(q0 + a_ * vhat, q0, np.sqrt(np.maximum(1.0 - a * a, 0.0)) - 1.0)
    for j in range(1, k):
        prev, cur = path[..., j - 1, :, :], path[..., j, :, :]
        path[..., j + 1, :, :] = _step_onto_c(2.0 * cur - prev, cur, 2.0 * l2_inner(cur, prev) - 2.0)
    return path


def exp_shoot(
    q0: np.ndarray, v: np.ndarray, n_path: int = N_PATH, tol: float = 1e-13, max_iter: int = 30
) -> np.ndarray:
    """``Exp_{q0}(v)`` in C by discrete geodesic shooting, consistent with :func:`log_from_path`.

    The first step is ``alpha_1 = q0 + a v / |v| + (normal part at q0)`` in C, then
    ``alpha_{j+1} = 2 alpha_j - alpha_{j-1} + (normal part at alpha_j)`` in C (a 3x3 Newton solve each: the
    discrete geodesic equation that path-straightening's critical points satisfy). The tangential size ``a`` of
    the first step is found by a secant iteration so that the path length equals ``|v|``.

    Parameters
    ----------
    q0 : ndarray of shape (*B, N, 2)
        Base points in C (trusted).
    v : ndarray of shape (*B, N, 2)
        Tangent vectors at ``q0`` (projected onto ``T_{q0} C`` first).
    n_path : int
        Number of steps K (the same K as the path-straightening whose Log this inverts).

    Returns
    -------
    path : ndarray of shape (*B, K + 1, N, 2)
        The shot path; ``path[..., K, :, :]`` is ``Exp_{q0}(v)``.

    Raises
    ------
    ConvergenceError
        A step cannot be put back on C (``|v|`` far beyond the injectivity radius) or the secant fails.
    """
    q0, v = np.broadcast_arrays(np.asarray(q0, float), np.asarray(v, float))
    batch = q0.shape[:-2]
    n = q0.shape[-2]
    q0f = q0.reshape((-1, n, 2))
    vf = project_tangent(q0f, v.reshape((-1, n, 2)))
    length = l2_norm(vf)
    k = int(n_path)
    path = np.repeat(q0f[:, None], k + 1, axis=1)
    live = np.flatnonzero(length > 0)
    if live.size:
        qa, la = q0f[live], length[live]
        vhat = vf[live] / la[:, None, None]
        a0 = np.sin(np.minimum(la / k, np.pi / 2))
        p0 = _shoot(qa, vhat, a0, k)
        f0 = path_length(p0) - la
        a1 = a0 * la / (la + f0)
        best = p0
        for _ in range(max_iter):
            p1 = _shoot(qa, vhat, a1, k)
            f1 = path_length(p1) - la
            best = p1
            if np.all(np.abs(f1) <= tol * np.maximum(1.0, la)):
                break
            den = f1 - f0
            a2 = np.where(np.abs(den) > 0, a1 - f1 * (a1 - a0) / np.where(den != 0, den, 1.0), a1)
            a0, f0, a1 = a1, f1, a2
        else:
            raise ConvergenceError(
                f"geodesic shooting: the path length did not reach |v| (off by {float(np.max(np.abs(f1))):.3g})"
            )
        path[live] = best
    return path.reshape(batch + path.shape[1:])


__all__ = [
    "GeodesicResult",
    "N_PATH",
    "evaluate_path",
    "exp_shoot",
    "great_circle_path",
    "log_from_path",
    "path_energy",
    "path_length",
    "path_straightening",
]
