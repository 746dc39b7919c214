"""Exceptions raised by shapemorph.

Every error a user can cause derives from :class:`ShapeMorphError`, so the command line and the GUI can
catch that one class, show its message in one line, and let real bugs surface as tracebacks.
"""

from __future__ import annotations


class ShapeMorphError(Exception):
    """Base class of every user-facing error of shapemorph."""


class InvalidInputError(ShapeMorphError, ValueError):
    """An argument has the wrong shape, type or value (NaN, too few points, ...)."""


class InvalidOptionError(InvalidInputError):
    """An option value outside its range (:mod:`shapes_core.options`), or an unknown option.

    Attributes
    ----------
    field : str
        The option's name (a project file loader puts the field's path in front of it).
    expected : str or None
        What the value must be, e.g. ``"an integer in 1..100000"`` (None for an unknown option).
    value : object
        The refused value.
    problem : str
        The message after the name, e.g. ``"must be an integer in 1..100000, got 0"``.
    """

    def __init__(self, field: str, expected: str | None = None, value: object = None, problem: str | None = None):
        self.field, self.expected, self.value = field, expected, value
        self.problem = problem if problem is not None else f"must be {expected}, got {shown(value)}"
        super().__init__(f"{field} {self.problem}")


def shown(value: object, limit: int = 40) -> str:
    """``repr(value)`` for a message, cut to ``limit`` characters (a huge number or string stays one line)."""
    try:
        text = repr(value)
    except ValueError:  # an int beyond Python's digit limit for str()
        text = "<an integer with thousands of digits>"
    return text if len(text) <= limit else text[: limit - 3] + "..."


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
