"""Warm starts for sequences of batched geodesic computations (consecutive animation frames).

A :class:`~shapes_core.shape_space.ShapeSpace` holds no state of its own: warm starting is an explicit object,
a :class:`GeodesicCache`, that the caller owns and passes in, either to the space's methods
(``S.geodesic(p, q, t, cache=cache)``) or, for code that only calls ``M.geodesic`` (de Casteljau), through a
:class:`WarmStartedSpace` view: ::

    cache = GeodesicCache()
    curve = dataclasses.replace(curve, manifold=WarmStartedSpace(S, cache))
    for t in frame_times:
        cache.next_batch()
        frame = curve(t)

The k-th path-straightening call of a batch is warm-started from the k-th call of the previous batch when the
batch shapes agree and the end points are within ``cache.max_jump`` (L2). One ``ShapeSpace`` can serve any
number of caches at once; a cache belongs to one sequence of batches and so to one thread at a time.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from ..errors import InvalidInputError
from ..manifolds.base import Manifold
from .srv import l2_inner

if TYPE_CHECKING:
    from .geodesic import GeodesicResult
    from .space import ShapeSpace


class GeodesicCache:
    """Converged paths of the previous batch of geodesic calls, to warm-start the next batch.

    Parameters
    ----------
    max_jump : float
        A stored path is used only if both end points moved by less than this L2 distance.

    Attributes
    ----------
    max_jump : float
    hits, misses : int
        How many path-straightening calls were / were not warm-started (diagnostics).

    Notes
    -----
    A cache is mutable: use each one from one thread at a time (one cache per sequence of frames).
    """

    def __init__(self, max_jump: float = 0.5):
        self.max_jump = float(max_jump)
        self._previous: list[tuple[np.ndarray, np.ndarray]] = []
        self._current: list[tuple[np.ndarray, np.ndarray]] = []
        self.hits = 0
        self.misses = 0

    def next_batch(self) -> None:
        """Start a new batch: the calls stored since the last ``next_batch`` become the warm starts.

        A batch in which nothing was stored keeps the warm starts of the one before.
        """
        if self._current:
            self._previous = self._current
        self._current = []

    def lookup(self, p: np.ndarray, q: np.ndarray) -> np.ndarray | None:
        """The stored path for the next call of this batch, or None if it does not fit.

        Parameters
        ----------
        p, q : ndarray of shape (*B, N, 2)
            The end points of the next path-straightening call (``q`` before any rotation).

        Returns
        -------
        ndarray of shape (*B, K + 1, N, 2) or None
            The converged path of the call at the same position in the previous batch, if its batch shape
            is ``B`` and both its end points are within ``max_jump`` of ``p`` and ``q``.
        """
        slot = len(self._current)
        if slot < len(self._previous):
            path, q_old = self._previous[slot]
            if path.shape[:-3] == p.shape[:-2] and path.shape[-2:] == p.shape[-2:]:
                jump0 = np.sqrt(np.max(l2_inner(path[..., 0, :, :] - p, path[..., 0, :, :] - p), initial=0.0))
                jump1 = np.sqrt(np.max(l2_inner(q_old - q, q_old - q), initial=0.0))
                if jump0 < self.max_jump and jump1 < self.max_jump:
                    self.hits += 1
                    return path
        self.misses += 1
        return None

    def store(self, result: GeodesicResult, q: np.ndarray) -> None:
        """Record the converged ``result`` (a :class:`GeodesicResult`) of the call to ``q`` in this batch."""
        self._current.append((result.path, q))

    def clear(self) -> None:
        """Forget every stored path."""
        self._previous, self._current = [], []


class WarmStartedSpace(Manifold):
    """A shape space whose geodesic computations are warm-started from a :class:`GeodesicCache`.

    The same manifold as ``space`` (the :class:`Manifold` methods delegate to it); ``geodesic``, ``log`` and
    ``dist`` pass ``cache`` along, so the results are those of ``space`` called with ``cache=cache``. For code
    that only sees a :class:`Manifold`, such as the evaluation of a :class:`~shapes_core.bezier.PiecewiseBezier`
    on the shape space. Only the cache changes; create one view (and one cache) per sequence of frames.

    Parameters
    ----------
    space : ShapeSpace
    cache : GeodesicCache
    """

    def __init__(self, space: ShapeSpace, cache: GeodesicCache):
        if not isinstance(cache, GeodesicCache):
            raise InvalidInputError(f"cache must be a GeodesicCache, got {type(cache).__name__}")
        self.space = space
        self.cache = cache
        self.point_shape = space.point_shape
        self.dim = space.dim
        self.inner_scale = space.inner_scale
        self.injectivity_radius = space.injectivity_radius
        self.atol = space.atol

    def __repr__(self):
        return f"WarmStartedSpace({self.space!r})"

    def check_point(self, p: np.ndarray) -> None:
        """``space.check_point(p)``."""
        self.space.check_point(p)

    def project_tangent(self, p: np.ndarray, v: np.ndarray) -> np.ndarray:
        """``space.project_tangent(p, v)``."""
        return self.space.project_tangent(p, v)

    def inner(self, p: np.ndarray, u: np.ndarray, v: np.ndarray) -> np.ndarray:
        """``space.inner(p, u, v)``."""
        return self.space.inner(p, u, v)

    def exp(self, p: np.ndarray, v: np.ndarray) -> np.ndarray:
        """``space.exp(p, v)`` (shooting needs no warm start)."""
        return self.space.exp(p, v)

    def log(self, p: np.ndarray, q: np.ndarray) -> np.ndarray:
        """``space.log(p, q)``, warm-started from the cache."""
        return self.space.log(p, q, cache=self.cache)

    def dist(self, p: np.ndarray, q: np.ndarray) -> np.ndarray:
        """``space.dist(p, q)``, warm-started from the cache."""
        return self.space.dist(p, q, cache=self.cache)

    def geodesic(self, p: np.ndarray, q: np.ndarray, t: ArrayLike) -> np.ndarray:
        """``space.geodesic(p, q, t)``, warm-started from the cache."""
        return self.space.geodesic(p, q, t, cache=self.cache)


__all__ = ["GeodesicCache", "WarmStartedSpace"]
