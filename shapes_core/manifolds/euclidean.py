"""The flat space R^dim."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from .base import Manifold, check_dim


class Euclidean(Manifold):
    """The Euclidean space ``R^dim`` with the standard inner product.

    Points and tangent vectors are arrays of shape ``(..., dim)``. ``exp(p, v) = p + v``,
    ``log(p, q) = q - p``; every point is on the manifold and there is no cut locus.
    """

    def __init__(self, dim: int):
        dim = check_dim(dim)
        self.dim = int(dim)
        self.point_shape = (self.dim,)
        self.injectivity_radius = np.inf

    def exp(self, p: np.ndarray, v: np.ndarray) -> np.ndarray:
        """``Exp_p(v) = p + v``."""
        return np.asarray(p, dtype=float) + np.asarray(v, dtype=float)

    def log(self, p: np.ndarray, q: np.ndarray) -> np.ndarray:
        """``Log_p(q) = q - p``."""
        return np.asarray(q, dtype=float) - np.asarray(p, dtype=float)

    def geodesic(self, p: np.ndarray, q: np.ndarray, t: ArrayLike) -> np.ndarray:
        """Straight line ``(1 - t) p + t q``."""
        p = np.asarray(p, dtype=float)
        return p + self._scale(t, np.asarray(q, dtype=float) - p)

    def check_point(self, p: np.ndarray) -> None:
        """Every finite array of the right shape is a point of ``R^dim``."""

    def project_tangent(self, p: np.ndarray, v: np.ndarray) -> np.ndarray:
        """The tangent space is all of ``R^dim``."""
        return np.broadcast_to(np.asarray(v, dtype=float), np.broadcast_shapes(np.shape(p), np.shape(v))).copy()

    def tangent_basis(self, p: np.ndarray) -> np.ndarray:
        """The standard basis, shape ``(*batch, dim, dim)``."""
        p = np.asarray(p, dtype=float)
        return np.broadcast_to(np.eye(self.dim), p.shape + (self.dim,)).copy()

    def __repr__(self):
        return f"Euclidean({self.dim})"
