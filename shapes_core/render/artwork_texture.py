"""The picture fill of artwork with several parts and holes: each part's own warped keyframe pictures.

A part of an :class:`~shapes_core.artwork_morph.ArtworkMorph` has its own correspondence (its track's morph),
so it warps the keyframes' pictures along it: :class:`ArtworkPictures` holds one
:class:`~shapes_core.render.texture.KeyframePictures` per part (the holes cut out of the pictures, so no
keyframe's background shows through the ink in between) and paints a frame's parts with
:func:`~shapes_core.render.texture.paint_parts`, its holes cut out of the frame. :func:`morph_pictures` gives
the pictures of either kind of morph, both painted by ``paint(frame, weights, size, background)``.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from .texture import KeyframePictures, keyframe_pictures, paint_parts

if TYPE_CHECKING:
    from ..artwork_morph import ArtworkMorph
    from ..morph import Morph


class ArtworkPictures:
    """The keyframes' pictures of every part of an artwork morph (module docstring).

    Parameters
    ----------
    morph : ArtworkMorph
    images : sequence of ndarray (H_i, W_i, 3) uint8
        The keyframes' images in the morph's order (mirrored keyframes' images mirrored).
    interior_pins : sequence of (int, ndarray (m, 2, 2)), optional
        The picture's interior pins (:class:`~shapes_core.render.texture.KeyframePictures`); they go with
        the main part.
    max_side : int, optional
        As for :func:`~shapes_core.render.texture.keyframe_pictures`.
    """

    def __init__(
        self,
        morph: ArtworkMorph,
        images: Sequence[np.ndarray],
        interior_pins: Sequence[tuple[int, np.ndarray]] = (),
        max_side: int | None = None,
    ):
        self.layout, self.flipped = morph.layout, list(morph.flipped)
        self.outers = [b for b, role in enumerate(self.layout.roles) if role == "outer"]
        self.parts: dict[int, KeyframePictures] = {}
        for b in self.outers:
            sources, holes = morph.part_pictures(b)
            pins = interior_pins if b == 0 else ()
            self.parts[b] = keyframe_pictures(morph.morphs[b], images, pins, max_side, sources=sources, holes=holes)

    def paint(
        self,
        frame: np.ndarray,
        weights: np.ndarray,
        size: tuple[int, int],
        background: tuple[int, int, int, int] | None,
    ) -> np.ndarray:
        """Frame ``frame`` (its boundaries one after another, in pixels of a ``size`` frame) filled with its parts'
        pictures mixed by ``weights``, its holes cut out, over ``background``: straight RGBA uint8 (H, W, 4)."""
        boundaries = self.layout.split(np.asarray(frame, float))
        parts = [
            (
                self.parts[b],
                # a part's pictures follow its own morph's points: in its order, not the one the layout turned
                boundaries[b][::-1] if self.flipped[b] else boundaries[b],
                [boundaries[h] for h, parent in enumerate(self.layout.parents) if parent == b],
            )
            for b in self.outers
        ]
        return paint_parts(parts, weights, size, background)


def morph_pictures(
    morph: Morph | ArtworkMorph,
    images: Sequence[np.ndarray],
    interior_pins: Sequence[tuple[int, np.ndarray]] = (),
    max_side: int | None = None,
) -> KeyframePictures | ArtworkPictures:
    """The keyframes' pictures of a morph of one outline (:func:`~shapes_core.render.texture.keyframe_pictures`)
    or of artwork (:class:`ArtworkPictures`); either paints a frame with ``paint(frame, weights, size,
    background)``.

    Raises
    ------
    InteriorPinError
        An interior pin outside its keyframe's silhouette, or of a keyframe that has no next one.
    """
    from ..artwork_morph import ArtworkMorph

    if isinstance(morph, ArtworkMorph):
        return ArtworkPictures(morph, images, interior_pins, max_side)
    return keyframe_pictures(morph, images, interior_pins, max_side)


__all__ = ["ArtworkPictures", "morph_pictures"]
