"""Riemannian manifolds with batched exp/log (base point first). See :mod:`.base` for the conventions."""

from __future__ import annotations

from .base import Manifold
from .euclidean import Euclidean
from .product import Product
from .so3 import SO3
from .sphere import Sphere

__all__ = ["Manifold", "Euclidean", "Sphere", "SO3", "Product"]
