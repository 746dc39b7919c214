"""The checks of what a render takes: an output size and outlines (one, or a stack of frames).

The public entry points (:func:`~shapes_core.render.frames.render_frame`, the exporters) call these once;
the rasterisers behind them trust their inputs.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike

from ..errors import InvalidInputError


def validate_size(size: Sequence[int]) -> tuple[int, int]:
    """Check an output size ``(W, H)`` and return it as a tuple of two positive ints.

    Parameters
    ----------
    size : sequence of 2 int
        ``(width, height)`` in pixels.

    Returns
    -------
    tuple of int
        ``(W, H)``.

    Raises
    ------
    InvalidInputError
        If ``size`` is not two positive integers.
    """
    try:
        w, h = size
    except (TypeError, ValueError):
        raise InvalidInputError(f"size must be (width, height) in pixels; got {size!r}") from None
    for v in (w, h):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 1:
            raise InvalidInputError(f"size must be two positive integers (width, height); got {size!r}")
    return int(w), int(h)


def validate_outlines(outlines: ArrayLike, *, name: str = "outlines") -> np.ndarray:
    """Check a stack of outlines and return it as a float64 array of shape (F, N, 2).

    Parameters
    ----------
    outlines : array_like of shape (F, N, 2)
        F closed polygons of N >= 3 points each, finite.
    name : str, optional
        Name of the parameter, used in the error messages.

    Returns
    -------
    ndarray of shape (F, N, 2), float64

    Raises
    ------
    InvalidInputError
        On a wrong shape, fewer than 3 points, no frames, or non-finite values.
    """
    arr = np.asarray(outlines, dtype=float)
    if arr.ndim != 3 or arr.shape[2] != 2:
        raise InvalidInputError(f"{name} must have shape (F, N, 2); got {arr.shape}")
    if arr.shape[0] < 1 or arr.shape[1] < 3:
        raise InvalidInputError(f"{name} needs at least 1 frame of at least 3 points; got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InvalidInputError(f"{name} contains NaN or infinite coordinates")
    return arr


def validate_outline(outline: ArrayLike) -> np.ndarray:
    """Check one outline and return it as a float64 array of shape (N, 2).

    Parameters
    ----------
    outline : array_like of shape (N, 2)
        A closed polygon of N >= 3 finite points.

    Returns
    -------
    ndarray of shape (N, 2), float64

    Raises
    ------
    InvalidInputError
        On a wrong shape, fewer than 3 points, or non-finite values.
    """
    arr = np.asarray(outline, dtype=float)
    if arr.ndim != 2 or arr.shape[1] != 2 or arr.shape[0] < 3:
        raise InvalidInputError(f"outline must have shape (N, 2) with N >= 3; got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InvalidInputError("outline contains NaN or infinite coordinates")
    return arr


__all__ = ["validate_outline", "validate_outlines", "validate_size"]
