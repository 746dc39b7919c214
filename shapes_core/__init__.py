"""shapemorph's engine: manifolds, Riemannian Bézier curves, the C1 fit, elastic shape space, morphs."""

__version__ = "0.1.0"
