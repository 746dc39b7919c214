"""Random points and tangent vectors for every manifold under test (used by the conformance suite)."""

import numpy as np

from shapes_core.manifolds import SO3, Euclidean, Product, Sphere
from shapes_core.manifolds.so3 import rotation_vector_to_matrix
from shapes_core.shape_space import ShapeSpace


def random_blob(rng, n=300):
    """A smooth random star-shaped closed curve (a few Fourier modes of the radius)."""
    theta = np.linspace(0, 2 * np.pi, n, endpoint=False)
    r = 1 + sum(rng.normal() * 0.15 / k * np.cos(k * theta + rng.uniform(0, 2 * np.pi)) for k in range(2, 6))
    return np.column_stack([r * np.cos(theta), r * np.sin(theta)])


def random_point(m, rng, n):
    """``n`` random points of ``m``, shape ``(n, *point_shape)``."""
    if isinstance(m, Euclidean):
        return rng.normal(size=(n, m.dim))
    if isinstance(m, Sphere):
        x = rng.normal(size=(n, m.dim + 1))
        return x / np.linalg.norm(x, axis=-1, keepdims=True)
    if isinstance(m, SO3):
        return rotation_vector_to_matrix(rng.normal(size=(n, 3)))
    if isinstance(m, Product):
        return m.join(*(random_point(f, rng, n) for f in m.factors))
    if isinstance(m, ShapeSpace):
        return np.stack([m.from_curve(random_blob(rng)) for _ in range(n)])
    raise TypeError(m)


def random_tangent(m, p, rng, max_norm=None):
    """A random tangent vector at each point of ``p``; norms below ``max_norm`` when given."""
    v = m.project_tangent(p, rng.normal(size=p.shape))
    if max_norm is not None:
        nrm = m.norm(p, v)
        target = rng.uniform(0.05, 1.0, size=nrm.shape) * max_norm
        v = m._scale(target / nrm, v)
    return v


MANIFOLDS = {
    "R3": Euclidean(3),
    "S2": Sphere(2),
    "S4": Sphere(4),
    "SO3": SO3(),
    "SE3": Product(SO3(), Euclidean(3)),
    "SO3xS2": Product(SO3(), Sphere(2)),
    "Shape": ShapeSpace(n_samples=64),
}

#: ShapeSpace's exp/log/geodesic are iterative (path-straightening to a gradient tolerance of 1e-9, shooting
#: to 1e-13, geodesics interpolated between K = 16 path nodes): its conformance tolerances are scaled by this
TOLERANCE_SCALE = {"Shape": 1e5}


def tol(m, atol):
    """Absolute tolerance ``atol`` scaled for manifolds whose operations are iterative."""
    name = next(k for k, v in MANIFOLDS.items() if v is m)
    return atol * TOLERANCE_SCALE.get(name, 1.0)


def safe_radius(m):
    """A radius well inside the injectivity radius (and a sensible scale for flat factors)."""
    r = m.injectivity_radius
    return 0.9 * r if np.isfinite(r) else 3.0
