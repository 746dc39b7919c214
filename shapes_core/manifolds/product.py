"""Products of manifolds, e.g. SE(3) = SO3 x R^3 and SO3 x S^2 from the seed's section III.C."""

from __future__ import annotations

from typing import cast

import numpy as np
from numpy.typing import ArrayLike

from .base import Manifold


class Product(Manifold):
    """The Riemannian product ``M_1 x ... x M_k``.

    A point is the **concatenation** of the flattened ambient coordinates of its factors, shape
    ``(..., sum_i size(M_i))``; :meth:`split` and :meth:`join` convert to and from the factors' own shapes.
    For ``Product(SO3(), Euclidean(3))`` a point is a 12-vector: the 9 entries of the rotation matrix (row
    major), then the translation. Tangent vectors use the same layout; the inner product is the sum of the
    factors' inner products, so the distance is ``sqrt(sum_i d_i^2)``.

    Examples
    --------
    >>> se3 = Product(SO3(), Euclidean(3))
    >>> p = se3.join(np.eye(3), np.zeros(3))
    """

    def __init__(self, *factors: Manifold):
        if len(factors) < 1 or not all(isinstance(f, Manifold) for f in factors):
            raise ValueError("Product needs one or more Manifold factors")
        self.factors = tuple(factors)
        self._sizes = [int(np.prod(f.point_shape)) for f in self.factors]
        self._offsets = np.cumsum([0] + self._sizes)
        self.dim = sum(f.dim for f in self.factors)
        self.point_shape = (int(self._offsets[-1]),)
        self.injectivity_radius = min(f.injectivity_radius for f in self.factors)

    def split(self, x: ArrayLike) -> list[np.ndarray]:
        """The factor components of ``x`` (points or tangent vectors), each in its factor's own shape."""
        x = np.asarray(x, dtype=float)
        batch = x.shape[:-1]
        return [
            x[..., a:b].reshape(batch + f.point_shape)
            for f, a, b in zip(self.factors, self._offsets[:-1], self._offsets[1:])
        ]

    def join(self, *parts: ArrayLike) -> np.ndarray:
        """Inverse of :meth:`split`: concatenate factor components into product arrays."""
        flat = []
        for f, part in zip(self.factors, parts):
            part = np.asarray(part, dtype=float)
            flat.append(part.reshape(part.shape[: part.ndim - len(f.point_shape)] + (-1,)))
        batch = np.broadcast_shapes(*(a.shape[:-1] for a in flat))
        return np.concatenate([np.broadcast_to(a, batch + a.shape[-1:]) for a in flat], axis=-1)

    def _each(self, method, *arrays):
        parts = [self.split(a) for a in arrays]
        return [getattr(f, method)(*(p[i] for p in parts)) for i, f in enumerate(self.factors)]

    def exp(self, p: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Factor-wise exponential."""
        return self.join(*self._each("exp", p, v))

    def log(self, p: np.ndarray, q: np.ndarray) -> np.ndarray:
        """Factor-wise logarithm."""
        return self.join(*self._each("log", p, q))

    def inner(self, p: np.ndarray, u: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Sum of the factors' inner products."""
        return np.sum(self._each("inner", p, u, v), axis=0)

    def dist(self, p: np.ndarray, q: np.ndarray) -> np.ndarray:
        """``sqrt(sum_i dist_i^2)``."""
        return np.sqrt(sum(d**2 for d in self._each("dist", p, q)))

    def within_injectivity_radius(self, p: np.ndarray, v: np.ndarray) -> np.ndarray:
        """True where every factor's component of ``v`` is within that factor's injectivity radius."""
        return np.logical_and.reduce(self._each("within_injectivity_radius", p, v))

    def check_point(self, p: np.ndarray) -> None:
        """Check every factor."""
        for f, part in zip(self.factors, self.split(p)):
            f.check_point(part)

    def project_tangent(self, p: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Factor-wise projection."""
        return self.join(*self._each("project_tangent", p, v))

    def tangent_basis(self, p: np.ndarray) -> np.ndarray | None:
        """Block-diagonal orthonormal basis, shape ``(..., size, dim)``, or ``None`` if a factor has none."""
        p = np.asarray(p, dtype=float)
        bases = [f.tangent_basis(part) for f, part in zip(self.factors, self.split(p))]
        if any(b is None for b in bases):
            return None
        out = np.zeros(p.shape + (self.dim,))
        col = 0
        for f, b, a, s in zip(self.factors, cast("list[np.ndarray]", bases), self._offsets[:-1], self._sizes):
            out[..., a : a + s, col : col + f.dim] = b.reshape(p.shape[:-1] + (s, f.dim))
            col += f.dim
        return out

    def __repr__(self):
        return "Product(" + ", ".join(map(repr, self.factors)) + ")"
