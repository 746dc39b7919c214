"""Tracing a keyframe image with its extraction options: the main outline (:func:`extract_outline`) or every
part and hole (:func:`extract_keyframe_artwork`).

Batch (:mod:`shapes_core.pipeline`, which re-exports both) and the app's extraction workers call these, so a
keyframe traces to the same outline in both. This module loads only the contour and topology code, not the
morph engine: the app's first extraction does not wait for the shape space to load.
"""

from __future__ import annotations

from typing import Literal, overload

import numpy as np

from .contours import ContourInfo, extract_contour
from .limits import DEFAULT_LIMITS
from .project import ExtractionOptions
from .topology import Artwork, extract_artwork


@overload
def extract_outline(
    image: np.ndarray, options: ExtractionOptions, return_info: Literal[False] = False, max_pixels: int = ...
) -> np.ndarray: ...


@overload
def extract_outline(
    image: np.ndarray, options: ExtractionOptions, return_info: Literal[True], max_pixels: int = ...
) -> tuple[np.ndarray, ContourInfo]: ...


@overload
def extract_outline(
    image: np.ndarray, options: ExtractionOptions, return_info: bool = False, max_pixels: int = ...
) -> np.ndarray | tuple[np.ndarray, ContourInfo]: ...


def extract_outline(
    image: np.ndarray,
    options: ExtractionOptions,
    return_info: bool = False,
    max_pixels: int = DEFAULT_LIMITS.image_pixels,
) -> np.ndarray | tuple[np.ndarray, ContourInfo]:
    """The outline of a keyframe image (an array from :func:`~shapes_core.contours.load_image`) with its options.

    With ``options.mirror`` the image is flipped left-right first, so the outline is in the mirrored image's
    pixel coordinates: with pose "keep" the keyframe's frame overlays the mirrored image. ``max_pixels`` is
    the limit the image was loaded with (:class:`~shapes_core.limits.Limits`).

    Returns
    -------
    ndarray (M, 2), or (ndarray, ContourInfo) with ``return_info``
    """
    return extract_contour(image, return_info=return_info, max_pixels=max_pixels, **tracing(options))


def tracing(options: ExtractionOptions) -> dict:
    """The keyword arguments of ``extract_contour`` and ``extract_artwork`` that a keyframe's options give."""
    return {
        "threshold": options.threshold,
        "invert": options.invert,
        "smoothing": options.smoothing,
        "mirror": bool(options.mirror),
        "strokes": options.strokes,
    }


def extract_keyframe_artwork(
    image: np.ndarray, options: ExtractionOptions, max_pixels: int = DEFAULT_LIMITS.image_pixels
) -> Artwork:
    """Every part and hole of a keyframe image with its options (as :func:`extract_outline` traces the main
    part's outer boundary: the same outline is the artwork's first)."""
    return extract_artwork(image, max_pixels=max_pixels, **tracing(options))


__all__ = ["extract_keyframe_artwork", "extract_outline", "tracing"]
