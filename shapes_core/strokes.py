"""Fixing an extraction with strokes: include and exclude brush marks that refine the object's mask.

A threshold cannot tell a photo's dark rim from its dark background, or a shaded part of the object from the
shadow beside it. The user paints a few strokes on the keyframe image: *include* over what belongs to the
object, *exclude* over what does not. :func:`refine_feature` hands the thresholded mask and the strokes to
OpenCV's GrabCut (``cv2.grabCut`` with ``GC_INIT_WITH_MASK``: the threshold's object and background as
probable, the strokes as certain), which learns the colours of both and labels every pixel; where it
disagrees with the threshold, the segmentation's feature is moved across the level, so the outline is
traced exactly as before everywhere else (at sub-pixel precision where the threshold was right).

Strokes are in pixels of the image as extracted (after ``mirror``, like pins), saved with the keyframe's
extraction options in the project file, so ``shapemorph batch`` reproduces them.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .errors import ContourError

#: GrabCut's rounds of colour-model fitting (OpenCV's examples use 5)
ITERATIONS = 5
#: the largest brush radius and the most points of one stroke
MAX_RADIUS, MAX_POINTS = 500.0, 5000


@dataclass(frozen=True)
class Stroke:
    """One brush mark.

    Attributes
    ----------
    include : bool
        True: what it covers is the object; False: it is not.
    radius : float
        Brush radius in image pixels (1..:data:`MAX_RADIUS`).
    points : tuple of (x, y)
        The brush's path in image pixels (at least one point).
    """

    include: bool
    radius: float
    points: tuple[tuple[float, float], ...]

    def __post_init__(self):
        if not isinstance(self.include, (bool, np.bool_)):
            raise ContourError(f"a stroke's include must be true or false; got {self.include!r}")
        radius = self.radius
        if isinstance(radius, bool) or not isinstance(radius, (int, float, np.number)) or not 1 <= radius <= MAX_RADIUS:
            raise ContourError(f"a stroke's radius must be a number of pixels in 1..{MAX_RADIUS:g}; got {radius!r}")
        try:
            pts = np.asarray(self.points, dtype=float).reshape(-1, 2)
        except (TypeError, ValueError):
            raise ContourError("a stroke's points must be a list of [x, y] pairs of numbers") from None
        if not 1 <= len(pts) <= MAX_POINTS or not np.all(np.isfinite(pts)) or np.any(np.abs(pts) > 1e6):
            raise ContourError(f"a stroke needs 1..{MAX_POINTS} points [x, y] of finite pixel coordinates")
        object.__setattr__(self, "include", bool(self.include))
        object.__setattr__(self, "radius", float(radius))
        object.__setattr__(self, "points", tuple((float(x), float(y)) for x, y in pts))

    def to_dict(self) -> dict:
        """Plain values for a project file."""
        return {"include": self.include, "radius": self.radius, "points": [list(p) for p in self.points]}

    @classmethod
    def from_dict(cls, data: object) -> Stroke:
        """A stroke from :meth:`to_dict`'s values, or :class:`ContourError`."""
        if not isinstance(data, dict) or set(data) - {"include", "radius", "points"}:
            raise ContourError("a stroke is {'include': true|false, 'radius': pixels, 'points': [[x, y], ...]}")
        return cls(data.get("include"), data.get("radius"), data.get("points"))  # type: ignore[arg-type]


def refine_feature(image: np.ndarray, feature: np.ndarray, level: float, strokes: Sequence[Stroke]) -> np.ndarray:
    """The segmentation's ``feature`` (object where it exceeds ``level``) corrected by GrabCut and ``strokes``.

    Parameters
    ----------
    image : ndarray (H, W) or (H, W, C), floats in [0, 1]
        The image as extracted (grey, grey + alpha, RGB or RGBA).
    feature : ndarray (H, W)
    level : float
    strokes : sequence of Stroke

    Returns
    -------
    ndarray (H, W)
        ``feature`` itself without strokes; else a copy moved just across ``level`` where GrabCut's label
        differs from the threshold's.
    """
    if not strokes:
        return feature
    import cv2

    rgb = _rgb8(image)
    inside = feature > level
    mask = np.where(inside, cv2.GC_PR_FGD, cv2.GC_PR_BGD).astype(np.uint8)
    for stroke in strokes:
        value = cv2.GC_FGD if stroke.include else cv2.GC_BGD
        pts = np.round(np.asarray(stroke.points) - 0.5).astype(np.int32)  # pixel (r, c) is centred at c + 0.5
        thickness = max(1, int(round(2 * stroke.radius)))
        cv2.polylines(mask, [pts.reshape(-1, 1, 2)], False, value, thickness)
        for x, y in pts[[0, -1]]:
            cv2.circle(mask, (int(x), int(y)), max(1, int(round(stroke.radius))), value, -1)
    if not np.any((mask == cv2.GC_FGD) | (mask == cv2.GC_PR_FGD)):
        raise ContourError("the strokes exclude everything: no object is left")
    background, foreground = np.zeros((1, 65)), np.zeros((1, 65))
    no_rect = (0, 0, 0, 0)  # the mask, not a rectangle, starts it
    cv2.grabCut(rgb, mask, no_rect, background, foreground, ITERATIONS, cv2.GC_INIT_WITH_MASK)
    labelled = (mask == cv2.GC_FGD) | (mask == cv2.GC_PR_FGD)
    span = float(np.ptp(feature)) or 1.0
    out = np.array(feature, dtype=float, copy=True)
    out[labelled & ~inside] = level + 0.25 * span  # a clear edge where the strokes moved it
    out[~labelled & inside] = level - 0.25 * span
    return out


def _rgb8(image: np.ndarray) -> np.ndarray:
    a = np.asarray(image, dtype=float)
    if a.ndim == 2:
        a = np.repeat(a[..., None], 3, axis=2)
    elif a.shape[2] == 2:
        a = np.repeat(a[..., :1] * a[..., 1:] + (1 - a[..., 1:]), 3, axis=2)
    elif a.shape[2] == 4:
        a = a[..., :3] * a[..., 3:] + (1 - a[..., 3:])
    return np.ascontiguousarray(np.clip(np.round(a[..., :3] * 255), 0, 255).astype(np.uint8))


def checked_strokes(value: object) -> tuple[Stroke, ...]:
    """``value`` (Stroke objects or their dicts) as a tuple of :class:`Stroke`, or :class:`ContourError`."""
    if value is None:
        return ()
    if isinstance(value, (str, bytes, dict)) or not hasattr(value, "__iter__"):
        raise ContourError("strokes must be a list of strokes")
    out = [v if isinstance(v, Stroke) else Stroke.from_dict(v) for v in value]
    if len(out) > 1000:
        raise ContourError(f"at most 1000 strokes a keyframe; got {len(out)}")
    return tuple(out)


__all__ = ["ITERATIONS", "MAX_POINTS", "MAX_RADIUS", "Stroke", "checked_strokes", "refine_feature"]
