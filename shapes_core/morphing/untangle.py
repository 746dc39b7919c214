"""The C1 fit of the shape path, with the velocity taken out where it would tangle an outline.

The Bézier segments overshoot the geodesic between their keyframes, and in shape space an overshoot easily
makes an outline cross itself (hooves that loop) where the geodesic through the same keyframes does not.
Each segment is checked at :data:`TANGLE_CHECKS` local parameters, against the geodesic at the same
parameters; while some segment crosses where its geodesic does not, the velocities at both of its keyframes
are halved (zeroed in the last round, after :data:`TENSION_ROUNDS`) and the path refitted. A zero velocity
keeps the path C1 (it stops at the keyframe), and with zero velocity at both ends a segment is exactly that
geodesic, so the loop always ends with no tangle the geodesics lack.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..bezier import PiecewiseBezier, fit_c1
from ..cancel import StopFn, check_stop
from ..polygon import crossing_frames
from .evaluate import with_detail

if TYPE_CHECKING:
    from ..keyframe_detail import DetailLayer
    from ..settings import MorphSettings
    from ..shape_space.space import ShapeSpace
    from .timing import MorphTiming

#: local parameters at which each segment of the shape path is checked for outlines that cross themselves
TANGLE_CHECKS = np.linspace(0.0, 1.0, 12)[1:-1]
#: rounds of halving the velocities of a tangled segment before they are set to zero
TENSION_ROUNDS = 3


def untangled_fit(
    space: ShapeSpace,
    q: np.ndarray,
    timing: MorphTiming,
    settings: MorphSettings,
    detail: DetailLayer | None = None,
    should_stop: StopFn = None,
    untangle: bool = True,
) -> tuple[PiecewiseBezier, np.ndarray]:
    """The C1 fit of the shape path through ``q``, untangled (see the module docstring).

    Parameters
    ----------
    space : ShapeSpace
    q : ndarray of shape (n, N, 2)
        The aligned keyframes' SRV points.
    timing : MorphTiming
        Their path times, and their velocity factors (ease, 0 at a hold) before any untangling.
    settings : MorphSettings
        ``directions`` and ``loop`` of the fit.
    detail : DetailLayer, optional
        With it, the dense outlines (what the frames show) are checked for crossings.
    should_stop : callable, optional
        Polled before every round; raises :class:`~shapes_core.errors.Cancelled`.
    untangle : bool
        False: the plain C1 fit with the keyframes' own velocity factors, unchecked.

    Returns
    -------
    curve : PiecewiseBezier
        The shape path.
    velocity_scale : ndarray of shape (n,)
        The velocity factors of ``curve``'s fit: the keyframes' own, times what untangling took out.
    """
    n_pts = q.shape[0]
    path_times = timing.path_times
    scale = timing.ease.copy()  # the keyframes' own ease (and rest at a hold), before any untangling
    curve = fit_c1(space, q, path_times, settings.directions, periodic=settings.loop, velocity_scale=scale)
    if n_pts + settings.loop < 3 or not untangle:  # a single geodesic: nothing to overshoot
        return curve, scale
    n_seg = curve.n_segments
    idx = np.repeat(np.arange(n_seg), TANGLE_CHECKS.size)
    s = np.tile(TANGLE_CHECKS, n_seg)
    ts = path_times[idx] + s * (path_times[idx + 1] - path_times[idx])

    def tangled(shapes: np.ndarray) -> np.ndarray:
        # crossings do not depend on where the frame is placed: the unit-size shapes are checked
        return crossing_frames(with_detail(detail, timing, space.to_curve(shapes), ts))

    geodesic_tangled = tangled(space.geodesic(q[idx], q[(idx + 1) % n_pts], s))
    for round_ in range(TENSION_ROUNDS + 1):
        check_stop(should_stop, "cancelled while fitting the path")
        added = tangled(curve.evaluate_local(idx, s)) & ~geodesic_tangled
        bad = np.unique(idx[added])
        if bad.size == 0:
            break
        factor = 0.0 if round_ >= TENSION_ROUNDS - 1 else 0.5
        for k in bad:
            scale[k] *= factor
            scale[(k + 1) % n_pts] *= factor
        curve = fit_c1(space, q, path_times, settings.directions, periodic=settings.loop, velocity_scale=scale)
    return curve, scale


__all__ = ["TANGLE_CHECKS", "TENSION_ROUNDS", "untangled_fit"]
