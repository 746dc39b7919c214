"""The pre-shape space C of closed, unit-length SRV functions (design note, section 2).

``C = { q : <q, q> = 1,  G(q) = (1/N) sum_k q_k |q_k| = 0 }`` with the L2 inner product
``<u, v> = (1/N) sum_k u_k . v_k``. At ``q`` the normal space is spanned by ``q`` and the two closure normals
``n_j(k) = |q_k| e_j + q_k^{(j)} q_k / |q_k|`` (the L2 gradients of the two components of ``G``).

Every function takes arrays of shape ``(..., N, 2)`` and works on all leading axes at once.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ..errors import ConvergenceError
from .srv import l2_inner, l2_norm

#: closure residual |G(q)| (gap / length of the polygon) below which a curve counts as closed
CLOSURE_TOL = 1e-11


def closure_residual(q: np.ndarray) -> np.ndarray:
    """Closure vector ``G(q) = (1/N) sum_k q_k |q_k|``: shape ``(..., 2)``; the polygon's end-to-start gap."""
    return _gap(q, _speed(q))


def _gap(q, speed):
    """``G(q)`` from ``q`` and its ``|q_k|`` (a matrix product per curve: faster than ``einsum`` here)."""
    return (np.swapaxes(q, -1, -2) @ speed[..., None])[..., 0] / q.shape[-2]


def _speed(q):
    """``|q_k|``: shape ``(..., N)`` (faster than ``np.linalg.norm`` on a last axis of length 2)."""
    x, y = q[..., 0], q[..., 1]
    return np.sqrt(x * x + y * y)


def _unit_dirs(q):
    """``q_k / |q_k|`` and ``|q_k|``, with 0 (not NaN) for zero-length edges."""
    speed = _speed(q)
    return q / np.where(speed > 0, speed, 1.0)[..., None], speed


def closure_normals(q: np.ndarray) -> np.ndarray:
    """The two closure normals ``n_1, n_2`` at ``q``: shape ``(..., 2, N, 2)`` (index -3 is j)."""
    qhat, speed = _unit_dirs(q)
    eye = np.eye(2)
    return speed[..., None, :, None] * eye[:, None, :] + np.moveaxis(q, -1, -2)[..., :, :, None] * qhat[..., None, :, :]


def _closure_gram(q):
    """``A_ij = <n_i, n_j> = (1/N) sum_k (|q_k|^2 delta_ij + 3 q_k^(i) q_k^(j))``: shape ``(..., 2, 2)``."""
    qq = (np.swapaxes(q, -1, -2) @ q) / q.shape[-2]
    return 3.0 * qq + np.trace(qq, axis1=-2, axis2=-1)[..., None, None] * np.eye(2)


def _solve2(a, b):
    """Solve batched 2x2 systems ``a x = b`` in closed form (``a``: (..., 2, 2), ``b``: (..., 2))."""
    det = a[..., 0, 0] * a[..., 1, 1] - a[..., 0, 1] * a[..., 1, 0]
    x0 = (a[..., 1, 1] * b[..., 0] - a[..., 0, 1] * b[..., 1]) / det
    x1 = (a[..., 0, 0] * b[..., 1] - a[..., 1, 0] * b[..., 0]) / det
    return np.stack([x0, x1], axis=-1)


def project_to_closed(q: np.ndarray, tol: float = CLOSURE_TOL, max_iter: int = 50, what: str = "curve") -> np.ndarray:
    """Project SRV functions onto C: Newton on the closure residual along the closure normals, renormalising.

    Parameters
    ----------
    q : ndarray of shape (..., N, 2)
        SRV functions, not all zero.
    tol : float
        Required closure residual ``|G(q)|`` (the gap of the unit-length polygon).
    max_iter : int
        Newton iterations allowed.
    what : str
        What is being projected, for the error message.

    Returns
    -------
    ndarray of shape (..., N, 2)
        Unit-norm SRV functions with ``|G| <= tol``.

    Raises
    ------
    ConvergenceError
        Some curve of the batch is zero or not finite, or did not close within ``max_iter`` iterations; the
        message gives the residual.
        An open curve is never returned.

    Notes
    -----
    The Gram matrix of the closure normals is ``|q|^2 I + 3 (1/N) sum q_k q_k^T >= I`` on the unit sphere, so the
    Newton system is always well conditioned, and zero-length edges (``|q_k| = 0``) contribute nothing rather than
    NaN. Each step is damped by halving until the residual decreases.
    """
    shape = q.shape
    q = q.reshape((-1,) + shape[-2:])
    size = l2_norm(q)
    if not np.all((size > 0) & np.isfinite(size)):
        raise ConvergenceError(f"cannot project the {what} onto closed curves: it is zero or not finite")
    q = q / size[:, None, None]
    # |q_k| and the closure vector of the current iterates, kept so that each is computed once per iterate
    speed = _speed(q)
    gap = _gap(q, speed)
    res = _speed(gap)
    for _ in range(max_iter):
        active = np.flatnonzero(res > tol)
        if active.size == 0:
            return q.reshape(shape)
        qa, ra, sa = q[active], res[active], speed[active]
        c = _solve2(_closure_gram(qa), gap[active])
        qhat = qa / np.where(sa > 0, sa, 1.0)[..., None]
        qc = (qa @ c[..., None])[..., 0]  # q_k . c
        step = np.ones(len(active))
        for _ in range(20):
            st = step[:, None]
            # qa - sum_j (step c)_j n_j(qa), without forming the normals
            cand = qa - ((sa[..., None] * (st * c)[..., None, :]) + (st * qc)[..., None] * qhat)
            cand /= l2_norm(cand)[:, None, None]
            cand_s = _speed(cand)
            cand_g = _gap(cand, cand_s)
            cand_r = _speed(cand_g)
            worse = cand_r >= ra
            if not np.any(worse):
                break
            step = np.where(worse, 0.5 * step, step)
        better = cand_r < ra
        keep = active[better]
        q[keep], speed[keep], gap[keep], res[keep] = cand[better], cand_s[better], cand_g[better], cand_r[better]
        if not np.all(better):
            break  # no descent even with a tiny step: this curve cannot be closed from here
    if np.all(res <= tol):
        return q.reshape(shape)
    raise ConvergenceError(
        f"projection of the {what} onto closed curves did not converge: closure residual "
        f"{float(np.max(res)):.3g} > {tol:g} after {max_iter} Newton iterations (the curve cannot be closed)"
    )


def normal_basis(q: np.ndarray) -> np.ndarray:
    """The three normal directions ``q, n_1, n_2`` of C at ``q``: shape ``(..., 3, N, 2)``."""
    return np.concatenate([q[..., None, :, :], closure_normals(q)], axis=-3)


class TangentFrame:
    """The part of the tangent projection onto ``T_q C`` that depends on the points ``q`` alone, computed once.

    Path-straightening projects two vectors per iteration at the same points (the L2 gradient and the Palais
    step); building this once and calling :meth:`project` for each does the point-only work (``|q_k|``,
    ``1/|q_k|``, the normal basis, its Gram matrix) once.

    Parameters
    ----------
    q : ndarray of shape (..., N, 2)
        Points of C (trusted).

    Notes
    -----
    Stores the normal basis ``B = (q, n_1, n_2)`` with each direction flattened to ``2 N`` numbers (shape
    ``(..., 3, 2 N)``) and ``G^{-1} / N``, the inverse of its 3x3 Gram matrix (closed form: ``<q, q>``,
    ``<q, n_j> = 2 G_j``, ``<n_i, n_j> = (1/N) sum (|q|^2 delta_ij + 3 q^i q^j)``) over N. Then
    ``P v = v - B^T (G^{-1} / N) (B v)``: two small matrix products per vector.
    """

    __slots__ = ("basis", "gram_inv", "point_shape")

    def __init__(self, q: ArrayLike):
        q = np.asarray(q, dtype=float)
        n = q.shape[-2]
        self.point_shape = q.shape[-2:]
        x = np.ascontiguousarray(q[..., 0])
        y = np.ascontiguousarray(q[..., 1])
        xx, yy, xy = x * x, y * y, x * y
        speed = np.sqrt(xx + yy)
        inv = 1.0 / np.where(speed > 0, speed, 1.0)
        basis = np.empty(q.shape[:-2] + (3, n, 2))
        basis[..., 0, :, :] = q
        xy_hat = xy * inv  # q^(1) q^(2) / |q|
        basis[..., 1, :, 0] = speed + xx * inv  # n_1 = |q| e_1 + q^(1) q / |q|
        basis[..., 1, :, 1] = xy_hat
        basis[..., 2, :, 0] = xy_hat  # n_2 = |q| e_2 + q^(2) q / |q|
        basis[..., 2, :, 1] = speed + yy * inv
        self.basis = basis.reshape(q.shape[:-2] + (3, 2 * n))
        mxx, myy, mxy = xx.mean(-1), yy.mean(-1), xy.mean(-1)
        gram = np.empty(q.shape[:-2] + (3, 3))
        gram[..., 0, 0] = mxx + myy
        gram[..., 0, 1] = gram[..., 1, 0] = 2.0 * np.einsum("...k,...k->...", x, speed) / n
        gram[..., 0, 2] = gram[..., 2, 0] = 2.0 * np.einsum("...k,...k->...", y, speed) / n
        gram[..., 1, 1] = 4.0 * mxx + myy
        gram[..., 2, 2] = mxx + 4.0 * myy
        gram[..., 1, 2] = gram[..., 2, 1] = 3.0 * mxy
        self.gram_inv = np.linalg.inv(gram) / n

    def project(self, v: ArrayLike) -> np.ndarray:
        """L2-orthogonal projection of ``v`` (shape ``(..., N, 2)``, batch axes broadcasting with the points')
        onto the tangent spaces: shape ``broadcast(...) + (N, 2)``."""
        v = np.asarray(v, dtype=float)
        vf = v.reshape(v.shape[:-2] + (-1, 1))
        c = self.gram_inv @ (self.basis @ vf)
        out = vf - np.swapaxes(self.basis, -1, -2) @ c
        return out.reshape(out.shape[:-2] + self.point_shape)


def project_tangent(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Orthogonal (L2) projection of ``v`` onto the tangent space ``T_q C``.

    Parameters
    ----------
    q : ndarray of shape (..., N, 2)
        Points of C (trusted).
    v : ndarray of shape (..., N, 2)
        Ambient vectors; batch axes broadcast against those of ``q``.

    Returns
    -------
    ndarray of shape (..., N, 2)
        ``v`` minus its components along ``q``, ``n_1``, ``n_2``, solved with their 3x3 Gram matrix, which has
        the closed form ``<q, q>``, ``<q, n_j> = 2 G_j``, ``<n_i, n_j> = (1/N) sum (|q|^2 delta_ij + 3 q^i q^j)``.
        To project several vectors at the same points, build one :class:`TangentFrame` and reuse it.
    """
    return TangentFrame(q).project(v)


def closure_error(q: np.ndarray) -> np.ndarray:
    """How far ``q`` is from C: ``max(|<q, q> - 1|, |G(q)|)``, shape ``(...)``."""
    return np.maximum(np.abs(l2_inner(q, q) - 1.0), _speed(closure_residual(q)))
