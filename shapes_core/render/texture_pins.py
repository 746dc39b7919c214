"""Interior pins of the picture morph: a point inside keyframe A's picture and its partner inside keyframe B's
land on the same point of every frame between them (an eye on an eye, a logo on the logo).

The outline correspondence already decides the warp of each picture (:mod:`shapes_core.render.mesh`: the mesh's
corners follow the frame's outline). A pin corrects the two warps of its pair near the pin only, by a smooth
displacement of the mesh corners that is zero on the keyframe's outline (so the outline correspondence is
kept) and moves the pinned point exactly where it must be:

* in a frame with weights ``w_a``, ``w_b`` for the pair's keyframes, the unpinned warps send A's point to
  ``p_a`` and B's to ``p_b``; both must go to ``q = (w_a p_a + w_b p_b) / (w_a + w_b)``;
* keyframe A's corners move by ``sum_j phi_j(x) c_j``, with ``phi_j`` a bump around pin j (Gaussian of width
  the pin's depth inside the silhouette, at least two mesh cells) that fades to zero at the outline (times
  ``1 - exp(-d(x) / step)``, ``d`` the distance to the outline, ``step`` the mesh's cell size), and ``c``
  solved so that each pinned point lands on its ``q`` exactly; the same for B.

At a keyframe's own time only its weight is not zero, so no pin acts there: the keyframe frame stays its
image. When the weights move from A to B, ``q`` moves continuously from where A's warp puts the point to where
B's does, and the correction of the picture that fades out goes with it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import cv2
import numpy as np
from matplotlib.path import Path as MplPath

from ..polygon import mean_value_coordinates
from ..shape_space.pins import PinError, check_pin_array


class InteriorPinError(PinError):
    """An interior pin that is not inside its keyframe's silhouette (or pins that are not (m, 2, 2) pairs)."""


@dataclass(frozen=True)
class PinnedSide:
    """One keyframe's side of a pair's interior pins: what moves its mesh."""

    point_coords: np.ndarray  # (m, M) mean-value coordinates of the pinned points (the warp's outline points)
    basis: np.ndarray  # (G, m): phi_j at the mesh corners
    gram: np.ndarray  # (m, m): phi_j at the pinned points

    def correction(self, target: np.ndarray, frame_points: np.ndarray) -> np.ndarray:
        """Corner offsets (G, 2) that move the pinned points from where the warp sends them
        (``point_coords @ frame_points``) to ``target`` (m, 2)."""
        where = self.point_coords @ frame_points
        coefficients, *_ = np.linalg.lstsq(self.gram, target - where, rcond=1e-6)
        return self.basis @ coefficients


@dataclass(frozen=True)
class PairPins:
    """The interior pins between keyframes ``a`` and ``b`` (consecutive), one :class:`PinnedSide` each."""

    a: int
    b: int
    side_a: PinnedSide
    side_b: PinnedSide

    def offsets(self, weights: np.ndarray, frame_points: np.ndarray) -> dict[int, np.ndarray]:
        """Corner offsets per keyframe for a frame with keyframe ``weights`` (n,) whose warp outline points
        are ``frame_points`` (M, 2); empty unless both keyframes of the pair are in the frame."""
        wa, wb = float(weights[self.a]), float(weights[self.b])
        if wa <= 1e-9 or wb <= 1e-9:
            return {}
        pa = self.side_a.point_coords @ frame_points
        pb = self.side_b.point_coords @ frame_points
        target = (wa * pa + wb * pb) / (wa + wb)
        return {
            self.a: self.side_a.correction(target, frame_points),
            self.b: self.side_b.correction(target, frame_points),
        }


def pinned_side(
    points: np.ndarray,
    corners: np.ndarray,
    warp_outline: np.ndarray,
    mask: np.ndarray,
    step: float,
    where: str,
) -> PinnedSide:
    """The :class:`PinnedSide` of a keyframe's pinned points (see the module docstring).

    Parameters
    ----------
    points : ndarray of shape (m, 2)
        The pinned points, in the keyframe image's pixels.
    corners : ndarray of shape (G, 2)
        The keyframe's mesh corners.
    warp_outline : ndarray of shape (M, 2)
        The outline points the warp uses.
    mask : ndarray of shape (H, W)
        The keyframe's silhouette coverage, 0..1.
    step : float
        The mesh's cell size in pixels.
    where : str
        The keyframe, as the errors name it.

    Returns
    -------
    PinnedSide

    Raises
    ------
    InteriorPinError
        A point outside the keyframe's silhouette.
    """
    inside = MplPath(warp_outline).contains_points(points)
    if not inside.all():
        k = int(np.flatnonzero(~inside)[0])
        x, y = points[k]
        raise InteriorPinError(f"{where}: interior pin {k + 1} at ({x:.1f}, {y:.1f}) is not inside the silhouette")
    depth = cv2.distanceTransform((np.asarray(mask) > 0.5).astype(np.uint8), cv2.DIST_L2, 5)
    at_corners, at_points = _sample(depth, corners), _sample(depth, points)
    fade_corners = 1.0 - np.exp(-at_corners / step)
    fade_points = 1.0 - np.exp(-at_points / step)
    width = np.maximum(at_points, 2.0 * step)  # (m,)

    def bumps(x, fade):
        d2 = ((x[:, None, :] - points[None, :, :]) ** 2).sum(axis=2)
        return np.exp(-d2 / (2 * width**2)) * fade[:, None] / np.maximum(fade_points, 1e-6)[None, :]

    coords = mean_value_coordinates(points, warp_outline)
    return PinnedSide(coords, bumps(corners, fade_corners), bumps(points, fade_points))


def _sample(image: np.ndarray, points: np.ndarray) -> np.ndarray:
    """``image`` at the pixels under ``points`` (x, y), clipped to the image."""
    h, w = image.shape
    ix = np.clip(np.floor(points[:, 0]).astype(int), 0, w - 1)
    iy = np.clip(np.floor(points[:, 1]).astype(int), 0, h - 1)
    return image[iy, ix].astype(float)


def pair_pins(
    pairs: Sequence[tuple[int, np.ndarray]],
    corners: Sequence[np.ndarray],
    warp_outlines: Sequence[np.ndarray],
    masks: Sequence[np.ndarray],
    steps: Sequence[float],
    names: Sequence[str] | None = None,
) -> list[PairPins]:
    """The :class:`PairPins` of the interior pins of consecutive keyframes.

    Parameters
    ----------
    pairs : sequence of (int, ndarray of shape (m, 2, 2))
        ``(a, pins)``: pins from keyframe ``a`` (``pins[:, 0]``) to keyframe ``a + 1`` (``pins[:, 1]``).
    corners, warp_outlines, masks, steps : sequence
        Per keyframe: its mesh corners (G, 2), the outline points its warp uses (M, 2), its silhouette coverage
        (H, W, 0..1) and its mesh step.
    names : sequence of str, optional
        The keyframes' names, for the errors.

    Returns
    -------
    list of PairPins
        One per pair with at least one pin.

    Raises
    ------
    InteriorPinError
        Pins that are not (m, 2, 2) finite pairs, a pin outside its keyframe's silhouette, or pins of the last
        keyframe.
    """

    def label(k: int) -> str:
        return f"keyframe {k + 1}" + (f" ({names[k]})" if names and names[k] else "")

    out = []
    for a, pins in pairs:
        try:
            pins = check_pin_array(pins, f"keyframe {a + 1}: interior pins")
        except PinError as exc:
            raise InteriorPinError(str(exc)) from None
        if not len(pins):
            continue
        b = a + 1
        if b >= len(corners):
            raise InteriorPinError(f"keyframe {a + 1} is the last: its interior pins have no next keyframe")
        side_a = pinned_side(pins[:, 0], corners[a], warp_outlines[a], masks[a], steps[a], label(a))
        side_b = pinned_side(pins[:, 1], corners[b], warp_outlines[b], masks[b], steps[b], label(b))
        out.append(PairPins(a, b, side_a, side_b))
    return out


__all__ = ["InteriorPinError", "PairPins", "PinnedSide", "pair_pins", "pinned_side"]
