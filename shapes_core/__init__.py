"""shapemorph's engine: manifolds, Riemannian Bézier curves, the C1 fit, elastic shape space, morphs."""

from __future__ import annotations

__version__ = "0.1.0"
