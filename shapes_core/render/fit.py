"""Outlines in any coordinates mapped into an output frame, with one transform for the whole animation."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ..errors import DegenerateShapeError, InvalidInputError
from .validate import validate_outlines, validate_size


def fit_outlines_to_size(outlines: ArrayLike, size: tuple[int, int], margin: float = 0.05) -> np.ndarray:
    """Map outlines into a ``W x H`` frame, keeping the aspect ratio, with one transform for all frames.

    The bounding box of *all* frames together is scaled uniformly and centred so that it fits inside the
    frame less a margin; using one transform for the whole animation keeps it from jittering.

    Parameters
    ----------
    outlines : array_like of shape (F, N, 2)
        Outlines in arbitrary coordinates (for example pose-normalised shapes), ``y`` down.
    size : tuple of int
        Output ``(W, H)`` in pixels.
    margin : float, optional
        Empty border on each side, as a fraction of the smaller frame side, in ``[0, 0.5)``. Default 0.05.

    Returns
    -------
    ndarray of shape (F, N, 2)
        The outlines in output-pixel coordinates (the frame spans ``[0, W] x [0, H]``), centred on
        ``(W / 2, H / 2)``.

    Raises
    ------
    InvalidInputError
        On bad outlines, size or margin.
    DegenerateShapeError
        If all points coincide.
    """
    arr = validate_outlines(outlines)
    w, h = validate_size(size)
    if isinstance(margin, bool) or not isinstance(margin, (int, float, np.number)) or not 0 <= margin < 0.5:
        raise InvalidInputError(f"margin must be a fraction in [0, 0.5); got {margin!r}")
    lo = arr.reshape(-1, 2).min(axis=0)
    hi = arr.reshape(-1, 2).max(axis=0)
    extent = hi - lo
    if not np.any(extent > 0):
        raise DegenerateShapeError("cannot fit outlines whose points all coincide")
    pad = margin * min(w, h)
    # the drawable area is [0, W] x [0, H] (pixel (i, j) covers [j, j + 1] x [i, i + 1])
    avail = np.array([w - 2 * pad, h - 2 * pad])
    with np.errstate(divide="ignore"):
        scale = np.min(np.where(extent > 0, avail / extent, np.inf))
    centre_src = (lo + hi) / 2
    centre_dst = np.array([w, h]) / 2
    return (arr - centre_src) * scale + centre_dst


__all__ = ["fit_outlines_to_size"]
