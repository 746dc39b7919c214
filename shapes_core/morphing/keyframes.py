"""Keyframes and their alignment chain: the first step of a morph's fit.

Each keyframe's outline is resampled to ``n_samples`` points and aligned to the previous one (rotation and
starting point by FFT, optionally elastic reparametrisation, through the keyframes' correspondence pins):
:func:`~shapes_core.shape_space.pose.align_chain`, here with a morph's settings. With elastic matching the
correspondence is tangle-aware (:mod:`.correspondence`): where the best alignment's geodesic folds an outline,
a near-optimal one that folds less is taken.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..settings import MorphSettings
from ..shape_space.pins import PinError
from ..shape_space.pose import ChainAlignment, align_chain, carried_chain
from ..shape_space.space import ShapeSpace
from .correspondence import FoldAwareChoice


@dataclass
class Keyframe:
    """One keyframe: an outline (pixel coordinates), an optional time, a name, its image size, its timing, and
    its correspondence pins to the next keyframe.

    ``hold`` is how long (in morph time) the shape stays still at this keyframe; ``ease`` scales the path's
    velocity at it (1: the C1 fit's own, 0: it slows to rest there). A held keyframe is reached and left at
    rest, so the path stays C1 across the hold. ``ease_out`` (None: the same as ``ease``) scales the velocity
    leaving the keyframe separately, ``ease`` then being the one arriving (an animator's ease in and ease
    out): where they differ the path's direction stays continuous but its speed jumps, by request.

    ``tension``, ``continuity`` and ``bias`` (each in [-1, 1], default 0) are the animator's spline controls
    (Kochanek–Bartels) at this keyframe, applied to both the shape path and the pose path: tension > 0
    tightens the path there (1: it stops), < 0 loosens it, past the overshoot bound the fit keeps by default,
    up to twice the velocity; bias > 0 leans the path on the way in, < 0 on the way out; continuity != 0 makes
    the velocities on the two sides differ (-1: a corner), giving up C1 at this keyframe by request
    (:func:`~shapes_core.bezier.fit_c1`, ``tcb``).

    ``pins`` (shape (m, 2, 2), or None) pair points of this outline with points of the next keyframe's
    outline, in the outlines' coordinates: ``pins[k] = ((x, y) here, (x, y) on the next)``. The matching of
    the two passes through every pair (:func:`~shapes_core.shape_space.pins.align_through_pins`). The last
    keyframe has no next one (and a loop's return to the first keyframe cannot be pinned): its pins must be
    empty.
    """

    outline: np.ndarray
    time: float | None = None
    name: str = ""
    image_size: tuple[int, int] | None = None
    hold: float = 0.0
    ease: float = 1.0
    pins: ArrayLike | None = None
    tension: float = 0.0
    continuity: float = 0.0
    bias: float = 0.0
    ease_out: float | None = None


def align_keyframes(
    keyframes: Sequence[Keyframe],
    settings: MorphSettings,
    reuse: tuple[ChainAlignment, int] | None = None,
    quick: bool = False,
) -> ChainAlignment:
    """The alignment chain a morph of ``keyframes`` with ``settings`` is fitted on (its ``chain``).

    Parameters
    ----------
    keyframes : sequence of Keyframe
    settings : MorphSettings
    reuse : tuple (ChainAlignment, int), optional
        ``(chain, k)``: ``chain`` is this function's result for keyframes whose first ``k`` outlines (and
        pins) were these, with the same settings; only keyframes ``k`` and later are aligned again, with the
        same result as aligning them all (:func:`~shapes_core.shape_space.align_chain`).
    quick : bool
        With ``reuse``, keyframe ``k`` is the only one that changed: align it and the next one, and carry the
        rest over from ``chain`` (:func:`~shapes_core.shape_space.pose.carried_chain`): an approximation, for
        an editor's preview.

    Returns
    -------
    ChainAlignment

    Raises
    ------
    PinError
        The last keyframe has pins (it has no next keyframe to pin to), or the pins do not fit.
    """
    max_rotation = settings.rotation_limit
    pins = _chain_pins(keyframes, settings.loop)
    outlines = [k.outline for k in keyframes]
    n, elastic = settings.n_samples, settings.elastic
    if quick and reuse is not None:
        return carried_chain(reuse[0], outlines, reuse[1], n, elastic, max_rotation=max_rotation, pins=pins)
    choose = None
    if elastic:
        # geodesics as the fit will take them: re-optimising the rotation only without a turn limit
        space = ShapeSpace(n_samples=n, elastic=elastic, realign=max_rotation is None)
        choose = FoldAwareChoice(space)
    return align_chain(outlines, n, elastic, max_rotation=max_rotation, pins=pins, reuse=reuse, choose=choose)


def _chain_pins(keyframes: Sequence[Keyframe], loop: bool) -> list:
    """The keyframes' pins for :func:`~shapes_core.shape_space.align_chain`; the last keyframe must have none."""
    last = keyframes[-1].pins
    if last is not None and np.size(last):
        where = "back to the first keyframe (a loop's return cannot be pinned)" if loop else "but no next keyframe"
        raise PinError(f"keyframe {len(keyframes)} has correspondence pins {where}; remove them")
    return [k.pins for k in keyframes[:-1]]


__all__ = ["Keyframe", "align_keyframes"]
