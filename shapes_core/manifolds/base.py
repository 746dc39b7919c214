"""The :class:`Manifold` protocol: a few primitives, everything else derived from them.

Conventions (shared by every manifold of the package)
-----------------------------------------------------
* **Base point first**: ``exp(p, v)``, ``log(p, q)``, ``inner(p, u, v)``.
* Points and tangent vectors are numpy arrays in an *ambient* Euclidean space ``E``: a point has shape
  ``point_shape`` (``(3,)`` for ``Sphere(2)``, ``(3, 3)`` for ``SO3``...), and tangent vectors have the same
  shape. Any number of **leading batch axes** broadcast: ``exp(p, v)`` with ``p`` of shape ``(5, 3)`` and ``v``
  of shape ``(7, 5, 3)`` returns shape ``(7, 5, 3)``. No method loops over points in Python.
* The inner product is the ambient one restricted to the tangent space (scaled by ``inner_scale``), as the
  seed paper prescribes for the C1 fit.

Subclasses implement ``exp``, ``log``, ``check_point``, ``project_tangent`` and, where the manifold is small,
``tangent_basis``. ``inner``, ``norm``, ``dist`` and ``geodesic`` have defaults derived from them; a manifold
overrides a default only where it has a closed form.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ..errors import InvalidInputError, NotOnManifoldError


def check_dim(dim: object) -> int:
    """``dim`` as an int if it is a positive integer (not a bool), else :class:`InvalidInputError`."""
    try:
        ok = not isinstance(dim, bool) and int(dim) == dim and int(dim) >= 1  # type: ignore[call-overload]
    except (TypeError, ValueError, OverflowError):
        ok = False
    if not ok:
        raise InvalidInputError(f"dim must be a positive integer, got {dim!r}")
    return int(dim)  # type: ignore[call-overload]


class Manifold:
    """A Riemannian manifold embedded in a Euclidean space (abstract base class).

    Attributes
    ----------
    point_shape : tuple of int
        Shape of one point (and of one tangent vector) in the ambient space.
    dim : int
        Intrinsic dimension.
    injectivity_radius : float
        Radius below which ``exp`` and ``log`` are inverse (``inf`` for flat spaces).
    inner_scale : float
        The inner product is ``inner_scale * sum(u * v)`` over the point axes.
    """

    point_shape: tuple[int, ...] = ()
    dim: int = 0
    injectivity_radius: float = np.inf
    inner_scale: float = 1.0
    #: absolute tolerance used by ``check_point``
    atol: float = 1e-8

    # ------------------------------------------------------------------ primitives
    def exp(self, p: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Riemannian exponential ``Exp_p(v)``; base point first; batch axes broadcast."""
        raise NotImplementedError

    def log(self, p: np.ndarray, q: np.ndarray) -> np.ndarray:
        """Riemannian logarithm ``Log_p(q)``, the inverse of ``exp`` inside the injectivity radius."""
        raise NotImplementedError

    def check_point(self, p: np.ndarray) -> None:
        """Raise :class:`NotOnManifoldError` unless every point of the batch ``p`` lies on the manifold."""
        raise NotImplementedError

    def project_tangent(self, p: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Orthogonal projection of the ambient vector ``v`` onto the tangent space at ``p``."""
        raise NotImplementedError

    def tangent_basis(self, p: np.ndarray) -> np.ndarray | None:
        """Orthonormal basis of ``T_p M``: array of shape ``(*batch, *point_shape, dim)``.

        Small manifolds implement it (the free-direction C1 fit then solves the exact block system);
        large ones (shape space) return ``None`` and the fit uses the projected scalar solve instead.
        """
        return None

    # ------------------------------------------------------------------ derived
    @property
    def _axes(self):
        return tuple(range(-len(self.point_shape), 0))

    def inner(self, p: np.ndarray, u: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Inner product ``<u, v>_p`` of tangent vectors at ``p`` (batched over leading axes)."""
        u = np.asarray(u, dtype=float)
        v = np.asarray(v, dtype=float)
        return self.inner_scale * np.sum(u * v, axis=self._axes)

    def norm(self, p: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Norm ``|v|_p`` of a tangent vector at ``p``."""
        return np.sqrt(np.maximum(self.inner(p, v, v), 0.0))

    def dist(self, p: np.ndarray, q: np.ndarray) -> np.ndarray:
        """Geodesic distance ``|Log_p(q)|_p``."""
        return self.norm(p, self.log(p, q))

    def geodesic(self, p: np.ndarray, q: np.ndarray, t: ArrayLike) -> np.ndarray:
        """Point at parameter ``t`` on the geodesic from ``p`` (``t = 0``) to ``q`` (``t = 1``).

        ``t`` is a scalar or an array that broadcasts against the batch axes of ``p`` and ``q``.
        """
        t = np.asarray(t, dtype=float)
        v = self.log(p, q)
        return self.exp(p, self._scale(t, v))

    def within_injectivity_radius(self, p: np.ndarray, v: np.ndarray) -> np.ndarray:
        """True where ``|v| < injectivity_radius``: ``exp(p, v)`` is then inverted by ``log``.

        Products check each factor on its own (a long step in a flat factor is harmless).
        """
        return self.norm(p, v) < self.injectivity_radius

    def _scale(self, t, v):
        """Multiply tangent vectors ``v`` by scalars ``t`` that broadcast against the batch axes."""
        t = np.asarray(t, dtype=float)
        return t.reshape(t.shape + (1,) * len(self.point_shape)) * v

    # ------------------------------------------------------------------ validation helpers
    def as_points(self, p: ArrayLike, name: str = "point") -> np.ndarray:
        """Return ``p`` as a float array of points, validated (shape, finiteness, on the manifold)."""
        p = np.asarray(p, dtype=float)
        k = len(self.point_shape)
        if p.ndim < k or p.shape[p.ndim - k :] != tuple(self.point_shape):
            raise InvalidInputError(
                f"{name} must have shape (..., {', '.join(map(str, self.point_shape))}) for {self!r}, "
                f"got shape {p.shape}"
            )
        if not np.all(np.isfinite(p)):
            raise InvalidInputError(f"{name} contains NaN or infinite values")
        self.check_point(p)
        return p

    def _fail(self, what, err):
        raise NotOnManifoldError(f"{what} is not on {self!r} (error {float(np.max(err)):.3g} > {self.atol:g})")

    def __repr__(self):
        return f"{type(self).__name__}()"
