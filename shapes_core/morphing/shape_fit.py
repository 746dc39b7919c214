"""The shape-preserving C1 fit of a morph's shape path: the paper's fit, kept inside each segment's corridor.

The C1 fit (:func:`~shapes_core.bezier.fit_c1`) chooses each keyframe's velocity for the smallest mean squared
acceleration; between dissimilar shapes that velocity can be long, and a long Bézier handle in shape space is
an in-between shape that goes far past both keyframes (an apple's stem that balloons into a lobe). As
Fritsch and Carlson bound a cubic's tangents so that it never overshoots monotone data, every handle here is
kept within :data:`CORRIDOR` times the geodesic distance from its keyframe to the neighbour on that side
(``handle_bound``): the control points stay in the corridor between the keyframes, the direction of each
velocity (hence C1) is kept. A keyframe's tension < 0 asks for more (:class:`~.keyframes.Keyframe`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..bezier import PiecewiseBezier, fit_c1

if TYPE_CHECKING:
    from ..settings import MorphSettings
    from ..shape_space.space import ShapeSpace

#: each Bézier handle of the shape path is at most this share of the geodesic distance to that side's keyframe
CORRIDOR = 0.4


def shape_preserving_fit(
    space: ShapeSpace,
    q: np.ndarray,
    path_times: np.ndarray,
    settings: MorphSettings,
    velocity_scale: np.ndarray,
    tcb: np.ndarray | None = None,
) -> PiecewiseBezier:
    """The C1 fit of the shape path through ``q`` within the corridor (see the module docstring).

    Parameters
    ----------
    space : ShapeSpace
    q : ndarray of shape (n, N, 2)
        The aligned keyframes' SRV points.
    path_times : ndarray of shape (n,) or (n + 1,)
        Their times on the path (one more for a loop).
    settings : MorphSettings
        ``directions`` and ``loop``.
    velocity_scale : ndarray of shape (n,) or (n, 2)
        Velocity factors in [0, 1] per keyframe (ease, 0 at a hold, what untangling took out); two columns, in
        and out, where a keyframe eases out differently.
    tcb : ndarray of shape (n, 3), optional
        Tension, continuity and bias per keyframe.

    Returns
    -------
    PiecewiseBezier
    """
    return fit_c1(
        space,
        q,
        path_times,
        settings.directions,
        periodic=settings.loop,
        velocity_scale=velocity_scale,
        handle_bound=CORRIDOR,
        tcb=tcb,
    )


__all__ = ["CORRIDOR", "shape_preserving_fit"]
