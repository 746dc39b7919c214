"""The pre-shape space C of closed, unit-length SRV functions (design note, section 2).

``C = { q : <q, q> = 1,  G(q) = (1/N) sum_k q_k |q_k| = 0 }`` with the L2 inner product
``<u, v> = (1/N) sum_k u_k . v_k``. At ``q`` the normal space is spanned by ``q`` and the two closure normals
``n_j(k) = |q_k| e_j + q_k^{(j)} q_k / |q_k|`` (the L2 gradients of the two components of ``G``).

Every function takes arrays of shape ``(..., N, 2)`` and works on all leading axes at once.
"""

from __future__ import annotations

import numpy as np

from ..errors import ConvergenceError
from .srv import inner, norm

#: closure residual |G(q)| (gap / length of the polygon) below which a curve counts as closed
CLOSURE_TOL = 1e-11


def closure_residual(q):
    """Closure vector ``G(q) = (1/N) sum_k q_k |q_k|``: shape ``(..., 2)``; the polygon's end-to-start gap."""
    return np.einsum("...ki,...k->...i", q, _speed(q)) / q.shape[-2]


def _speed(q):
    """``|q_k|``: shape ``(..., N)`` (faster than ``np.linalg.norm`` on a last axis of length 2)."""
    x, y = q[..., 0], q[..., 1]
    return np.sqrt(x * x + y * y)


def _unit_dirs(q):
    """``q_k / |q_k|`` and ``|q_k|``, with 0 (not NaN) for zero-length edges."""
    speed = _speed(q)
    return q / np.where(speed > 0, speed, 1.0)[..., None], speed


def closure_normals(q):
    """The two closure normals ``n_1, n_2`` at ``q``: shape ``(..., 2, N, 2)`` (index -3 is j)."""
    qhat, speed = _unit_dirs(q)
    eye = np.eye(2)
    return (speed[..., None, :, None] * eye[:, None, :]
            + np.moveaxis(q, -1, -2)[..., :, :, None] * qhat[..., None, :, :])


def _closure_gram(q):
    """``A_ij = <n_i, n_j> = (1/N) sum_k (|q_k|^2 delta_ij + 3 q_k^(i) q_k^(j))``: shape ``(..., 2, 2)``."""
    qq = np.einsum("...ki,...kj->...ij", q, q) / q.shape[-2]
    return 3.0 * qq + np.trace(qq, axis1=-2, axis2=-1)[..., None, None] * np.eye(2)


def _solve2(a, b):
    """Solve batched 2x2 systems ``a x = b`` in closed form (``a``: (..., 2, 2), ``b``: (..., 2))."""
    det = a[..., 0, 0] * a[..., 1, 1] - a[..., 0, 1] * a[..., 1, 0]
    x0 = (a[..., 1, 1] * b[..., 0] - a[..., 0, 1] * b[..., 1]) / det
    x1 = (a[..., 0, 0] * b[..., 1] - a[..., 1, 0] * b[..., 0]) / det
    return np.stack([x0, x1], axis=-1)


def _normal_combination(q, c):
    """``sum_j c_j n_j(q)`` without forming the normals: ``|q_k| c + (q_k . c) q_k / |q_k|``."""
    qhat, speed = _unit_dirs(q)
    return speed[..., None] * c[..., None, :] + np.einsum("...ki,...i->...k", q, c)[..., None] * qhat


def project_to_closed(q, tol=CLOSURE_TOL, max_iter=50, what="curve"):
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
        Some curve of the batch is zero or not finite, or did not close within ``max_iter`` iterations; the message gives the residual.
        An open curve is never returned.

    Notes
    -----
    The Gram matrix of the closure normals is ``|q|^2 I + 3 (1/N) sum q_k q_k^T >= I`` on the unit sphere, so the
    Newton system is always well conditioned, and zero-length edges (``|q_k| = 0``) contribute nothing rather than
    NaN. Each step is damped by halving until the residual decreases.
    """
    shape = q.shape
    q = q.reshape((-1,) + shape[-2:])
    size = norm(q)
    if not np.all((size > 0) & np.isfinite(size)):
        raise ConvergenceError(f"cannot project the {what} onto closed curves: it is zero or not finite")
    q = q / size[:, None, None]
    res = _speed(closure_residual(q))
    for _ in range(max_iter):
        active = np.flatnonzero(res > tol)
        if active.size == 0:
            return q.reshape(shape)
        qa, ra = q[active], res[active]
        c = _solve2(_closure_gram(qa), closure_residual(qa))
        step = np.ones(len(active))
        for _ in range(20):
            cand = qa - _normal_combination(qa, step[:, None] * c)
            cand /= norm(cand)[:, None, None]
            cand_r = _speed(closure_residual(cand))
            worse = cand_r >= ra
            if not np.any(worse):
                break
            step = np.where(worse, 0.5 * step, step)
        better = cand_r < ra
        q[active[better]] = cand[better]
        res[active[better]] = cand_r[better]
        if not np.all(better):
            break  # no descent even with a tiny step: this curve cannot be closed from here
    if np.all(res <= tol):
        return q.reshape(shape)
    raise ConvergenceError(
        f"projection of the {what} onto closed curves did not converge: closure residual "
        f"{float(np.max(res)):.3g} > {tol:g} after {max_iter} Newton iterations (the curve cannot be closed)")


def normal_basis(q):
    """The three normal directions ``q, n_1, n_2`` of C at ``q``: shape ``(..., 3, N, 2)``."""
    return np.concatenate([q[..., None, :, :], closure_normals(q)], axis=-3)


def project_tangent(q, v):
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
    """
    q, v = np.broadcast_arrays(q, v)
    x, y = q[..., 0], q[..., 1]
    vx, vy = v[..., 0], v[..., 1]
    speed = np.sqrt(x * x + y * y)
    inv = 1.0 / np.where(speed > 0, speed, 1.0)
    qv_hat = (x * vx + y * vy) * inv                                 # q_k . v_k / |q_k|
    xx, yy, xy = (x * x).mean(-1), (y * y).mean(-1), (x * y).mean(-1)
    gram = np.empty(q.shape[:-2] + (3, 3))
    gram[..., 0, 0] = xx + yy
    gram[..., 0, 1] = gram[..., 1, 0] = 2.0 * (x * speed).mean(-1)
    gram[..., 0, 2] = gram[..., 2, 0] = 2.0 * (y * speed).mean(-1)
    gram[..., 1, 1] = 4.0 * xx + yy
    gram[..., 2, 2] = xx + 4.0 * yy
    gram[..., 1, 2] = gram[..., 2, 1] = 3.0 * xy
    rhs = np.stack([(x * vx + y * vy).mean(-1),
                    (speed * vx + x * qv_hat).mean(-1),
                    (speed * vy + y * qv_hat).mean(-1)], axis=-1)
    c = np.linalg.solve(gram, rhs[..., None])[..., 0]
    c0, c1, c2 = c[..., 0, None], c[..., 1, None], c[..., 2, None]
    qc_hat = (x * c1 + y * c2) * inv
    out = np.empty(q.shape)
    out[..., 0] = vx - c0 * x - speed * c1 - qc_hat * x
    out[..., 1] = vy - c0 * y - speed * c2 - qc_hat * y
    return out


def closure_error(q):
    """How far ``q`` is from C: ``max(|<q, q> - 1|, |G(q)|)``, shape ``(...)``."""
    return np.maximum(np.abs(inner(q, q) - 1.0), _speed(closure_residual(q)))
