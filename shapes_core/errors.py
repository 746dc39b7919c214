"""Exceptions raised by shapemorph.

Every error a user can cause derives from :class:`ShapeMorphError`, so the command line and the GUI can
catch that one class, show its message in one line, and let real bugs surface as tracebacks.
"""

from __future__ import annotations


class ShapeMorphError(Exception):
    """Base class of every user-facing error of shapemorph."""


class InvalidInputError(ShapeMorphError, ValueError):
    """An argument has the wrong shape, type or value (NaN, too few points, ...)."""


class NotOnManifoldError(InvalidInputError):
    """A point (or tangent vector) does not lie on the manifold (or in the tangent space) it is used with."""


class NonIncreasingTimesError(InvalidInputError):
    """Time instants that are not strictly increasing."""


class TooFewPointsError(InvalidInputError):
    """Fewer data points (keyframes, outline vertices) than the operation needs."""


class CutLocusError(ShapeMorphError, ValueError):
    """``log`` asked for a point on the cut locus, where the geodesic is not unique."""


class DegenerateShapeError(InvalidInputError):
    """An outline that cannot be a shape: too few distinct points, zero area, zero length."""


class ConvergenceError(ShapeMorphError, RuntimeError):
    """An iterative method did not reach its tolerance; the message says which and how far it got."""


class ContourError(ShapeMorphError):
    """An outline could not be extracted from an image (unreadable, empty, no object, too small...)."""


class ProjectFileError(ShapeMorphError):
    """A project file is missing, corrupt, or has a bad field (the message names it)."""


class ExportError(ShapeMorphError):
    """Writing an output file failed; no partial file is left behind."""


class Cancelled(ShapeMorphError):
    """A long operation was stopped by its ``should_stop`` callback."""
