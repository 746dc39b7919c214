"""The unit sphere S^dim in R^(dim+1)."""

from __future__ import annotations

import numpy as np

from ..errors import CutLocusError
from .base import Manifold, check_dim


def _sinc(x):
    """``sin(x) / x``, exact at 0 (numpy's sinc is the normalised one)."""
    return np.sinc(np.asarray(x) / np.pi)


class Sphere(Manifold):
    """The unit sphere ``S^dim = {x in R^(dim+1) : |x| = 1}`` with the round metric.

    Points are unit vectors of shape ``(..., dim + 1)``; tangent vectors at ``p`` are the vectors orthogonal
    to ``p``. Geodesics are great circles; the injectivity radius is ``pi``.

    Cut locus: ``log(p, -p)`` has no unique answer. It raises :class:`~shapes_core.errors.CutLocusError`
    when ``|p + q| < 1e-7`` (angle within about 1e-7 of ``pi``).
    """

    cut_tolerance = 1e-7

    def __init__(self, dim: int = 2):
        dim = check_dim(dim)
        self.dim = int(dim)
        self.point_shape = (self.dim + 1,)
        self.injectivity_radius = np.pi

    def exp(self, p: np.ndarray, v: np.ndarray) -> np.ndarray:
        """``Exp_p(v) = cos|v| p + sin|v| v/|v|`` (stable at ``v = 0``), renormalised to unit length."""
        p = np.asarray(p, dtype=float)
        v = np.asarray(v, dtype=float)
        theta = np.linalg.norm(v, axis=-1, keepdims=True)
        x = np.cos(theta) * p + _sinc(theta) * v
        return x / np.linalg.norm(x, axis=-1, keepdims=True)

    def log(self, p: np.ndarray, q: np.ndarray) -> np.ndarray:
        """``Log_p(q)``: the tangent vector at ``p`` of length ``angle(p, q)`` pointing to ``q``.

        Uses ``atan2(|p x q|, p.q)`` for accuracy at small and large angles.

        Raises
        ------
        CutLocusError
            If ``q`` is (numerically) antipodal to ``p``.
        """
        p = np.asarray(p, dtype=float)
        q = np.asarray(q, dtype=float)
        c = np.sum(p * q, axis=-1, keepdims=True)
        w = q - c * p  # component of q orthogonal to p
        s = np.linalg.norm(w, axis=-1, keepdims=True)
        if np.any(np.linalg.norm(p + q, axis=-1) < self.cut_tolerance):
            raise CutLocusError("Sphere.log: antipodal points have no unique geodesic")
        theta = np.arctan2(s, c)
        return w / _sinc(theta)

    def dist(self, p: np.ndarray, q: np.ndarray) -> np.ndarray:
        """Great-circle distance ``atan2(|p x q|, p.q)`` (accurate at every angle, defined at the cut locus)."""
        p = np.asarray(p, dtype=float)
        q = np.asarray(q, dtype=float)
        c = np.sum(p * q, axis=-1)
        s = np.linalg.norm(q - c[..., None] * p, axis=-1)
        return np.arctan2(s, c)

    def check_point(self, p: np.ndarray) -> None:
        """Raise unless every ``|p| = 1`` within ``atol``."""
        err = np.abs(np.linalg.norm(p, axis=-1) - 1.0)
        if np.any(err > self.atol):
            self._fail("point (not a unit vector)", err)

    def project_tangent(self, p: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Remove the component of ``v`` along ``p``."""
        p = np.asarray(p, dtype=float)
        v = np.asarray(v, dtype=float)
        return v - np.sum(p * v, axis=-1, keepdims=True) * p

    def tangent_basis(self, p: np.ndarray) -> np.ndarray:
        """Orthonormal basis of ``p``'s orthogonal complement, shape ``(*batch, dim + 1, dim)``.

        Computed from the full QR factorisation of ``[p, I]``, so it is smooth enough and exact to rounding.
        """
        p = np.asarray(p, dtype=float)
        n = self.dim + 1
        mat = np.concatenate([p[..., :, None], np.broadcast_to(np.eye(n), p.shape[:-1] + (n, n))], axis=-1)
        qmat, _ = np.linalg.qr(mat)
        return qmat[..., :, 1:n]

    def random_point(self, rng: np.random.Generator, size: int | tuple[int, ...] = ()) -> np.ndarray:
        """Uniform random points, shape ``(*size, dim + 1)``."""
        x = rng.standard_normal(tuple(np.atleast_1d(size)) + (self.dim + 1,) if size != () else (self.dim + 1,))
        return x / np.linalg.norm(x, axis=-1, keepdims=True)

    def __repr__(self):
        return f"Sphere({self.dim})"
