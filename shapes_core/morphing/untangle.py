"""The C1 fit of the shape path, with its overshoot taken out where it would tangle an outline, without stopping.

The Bézier segments overshoot the geodesic between their keyframes, and in shape space an overshoot easily
makes an outline cross itself (hooves that loop) where the geodesic through the same keyframes does not.
Each segment is checked at :data:`TANGLE_CHECKS` local parameters against the geodesic at the same
parameters. Where a segment crosses and its geodesic does not, the segment is pulled towards its geodesic
(:attr:`~shapes_core.bezier.PiecewiseBezier.geodesic_pull`, strengths :data:`PULL_STEPS`): a smooth
correction that vanishes, with its time derivative, at both keyframes, so the keyframes, their velocities and
C1 are untouched and the morph keeps moving through every keyframe; at full strength the middle of the
segment is its geodesic. Only a crossing that is left next to a keyframe after that takes velocity out
there, halving it at most :data:`TENSION_ROUNDS` times (never to rest: :data:`MIN_VELOCITY_FACTOR`).
Crossings the geodesic itself has are the correspondence's (:mod:`.correspondence`), not the fit's.

:class:`SegmentFit` records, per segment, what was done and why (the morph's per-segment report).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..bezier import PULL_RAMP, PiecewiseBezier
from ..cancel import StopFn, check_stop
from ..polygon import crossing_frames
from .evaluate import with_detail
from .shape_fit import shape_preserving_fit

if TYPE_CHECKING:
    from ..keyframe_detail import DetailLayer
    from ..settings import MorphSettings
    from ..shape_space.space import ShapeSpace
    from .timing import MorphTiming

#: local parameters at which each segment of the shape path is checked for outlines that cross themselves
TANGLE_CHECKS = np.linspace(0.0, 1.0, 12)[1:-1]
#: (strength, ramp) of the pull towards the geodesic tried, in turn, on a segment that tangles where its
#: geodesic does not (:func:`~shapes_core.bezier.pull_weight`): half, then full in the middle, then full ever
#: closer to the keyframes
PULL_STEPS = ((0.5, PULL_RAMP), (1.0, PULL_RAMP), (1.0, 0.15), (1.0, 0.08))
#: rounds of halving the velocities next to a segment still tangled at full pull
TENSION_ROUNDS = 2
#: untangling never takes a keyframe's velocity below this share of what the fit gave it
MIN_VELOCITY_FACTOR = 0.5


@dataclass(frozen=True)
class SegmentFit:
    """What the fit did on one segment of the shape path (keyframe ``index`` to the next).

    Attributes
    ----------
    index : int
        0-based keyframe at the segment's start.
    geodesic_folds : float
        Share of the checked in-between shapes of the segment's geodesic that cross themselves (the
        correspondence's own folds, which no fit removes).
    path_folds : float
        The same share on the fitted path (at :data:`TANGLE_CHECKS`).
    pull : float
        Strength of the pull towards the geodesic (0: the plain Bézier segment).
    pull_ramp : float
        Its ramp: the pull is full from this local parameter to one minus it.
    velocity_factor : tuple of float
        What untangling left of the velocity at the segment's two keyframes (1: untouched).
    """

    index: int
    geodesic_folds: float
    path_folds: float
    pull: float
    pull_ramp: float
    velocity_factor: tuple[float, float]


def untangled_fit(
    space: ShapeSpace,
    q: np.ndarray,
    timing: MorphTiming,
    settings: MorphSettings,
    detail: DetailLayer | None = None,
    should_stop: StopFn = None,
    untangle: bool = True,
    tcb: np.ndarray | None = None,
) -> tuple[PiecewiseBezier, np.ndarray, list[SegmentFit]]:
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
        False: the fit with the keyframes' own velocity factors, unchecked.
    tcb : ndarray of shape (n, 3), optional
        The keyframes' tension, continuity and bias (:func:`~.shape_fit.shape_preserving_fit`).

    Returns
    -------
    curve : PiecewiseBezier
        The shape path.
    velocity_scale : ndarray of shape (n,) or (n, 2)
        The velocity factors of ``curve``'s fit: the keyframes' own, times what untangling left of them
        (:meth:`~.timing.MorphTiming.velocity_factors`: two columns, in and out, where some keyframe eases
        out differently).
    segments : list of SegmentFit
        Per segment; empty without untangling.
    """
    n_pts = q.shape[0]
    path_times = timing.path_times
    left = np.ones(n_pts)  # what untangling leaves of each keyframe's own velocity factors (ease, 0 at a hold)

    def fit(pull=None):
        curve = shape_preserving_fit(space, q, path_times, settings, timing.velocity_factors(left), tcb)
        return curve if pull is None else _with_pull(curve, pull)

    curve = fit()
    if n_pts + settings.loop < 3 or not untangle:  # a single geodesic: nothing to overshoot
        return curve, timing.velocity_factors(left), []
    n_seg = curve.n_segments
    idx = np.repeat(np.arange(n_seg), TANGLE_CHECKS.size)
    s = np.tile(TANGLE_CHECKS, n_seg)
    ts = path_times[idx] + s * (path_times[idx + 1] - path_times[idx])

    def tangled(shapes: np.ndarray) -> np.ndarray:
        # crossings do not depend on where the frame is placed: the unit-size shapes are checked
        return crossing_frames(with_detail(detail, timing, space.to_curve(shapes), ts))

    geodesic_tangled = tangled(space.geodesic(q[idx], q[(idx + 1) % n_pts], s))
    pull = np.zeros((n_seg, 2))
    pull[:, 1] = PULL_RAMP
    steps = list(PULL_STEPS) + [PULL_STEPS[-1]] * TENSION_ROUNDS
    path_tangled = tangled(curve.evaluate_local(idx, s))
    for round_, strength in enumerate(steps):
        check_stop(should_stop, "cancelled while fitting the path")
        bad = _worse_than_geodesic(path_tangled, geodesic_tangled, n_seg)
        if bad.size == 0:
            break
        if round_ >= len(PULL_STEPS):  # full pull was not enough: the crossing is next to a keyframe
            for k in bad:
                for j in (k, (k + 1) % n_pts):
                    left[j] = max(float(left[j]) * 0.5, MIN_VELOCITY_FACTOR)
        pull[bad] = strength
        curve = fit(pull)
        path_tangled = tangled(curve.evaluate_local(idx, s))
    checks = TANGLE_CHECKS.size

    report = [
        SegmentFit(
            index=k,
            geodesic_folds=float(np.mean(geodesic_tangled[k * checks : (k + 1) * checks])),
            path_folds=float(np.mean(path_tangled[k * checks : (k + 1) * checks])),
            pull=float(pull[k, 0]),
            pull_ramp=float(pull[k, 1]),
            velocity_factor=(_left(left, timing, k), _left(left, timing, (k + 1) % n_pts)),
        )
        for k in range(n_seg)
    ]
    return curve, timing.velocity_factors(left), report


def _left(left: np.ndarray, timing: MorphTiming, j: int) -> float:
    """What untangling left of keyframe ``j``'s own velocity factor (1 at a hold: nothing to take)."""
    return float(left[j]) if timing.ease[j] > 0 else 1.0


def _worse_than_geodesic(path_tangled: np.ndarray, geodesic_tangled: np.ndarray, n_seg: int) -> np.ndarray:
    """Segments whose path tangles where their geodesic does not, or more often than it."""
    path, geo = path_tangled.reshape(n_seg, -1), geodesic_tangled.reshape(n_seg, -1)
    return np.flatnonzero(np.any(path & ~geo, axis=1) | (path.sum(axis=1) > geo.sum(axis=1)))


def _with_pull(curve: PiecewiseBezier, pull: np.ndarray) -> PiecewiseBezier:
    """``curve`` with the geodesic pull ``pull`` per segment (None where every strength is 0)."""
    curve.geodesic_pull = pull.copy() if np.any(pull[:, 0] > 0) else None
    return curve


__all__ = ["MIN_VELOCITY_FACTOR", "PULL_STEPS", "TANGLE_CHECKS", "TENSION_ROUNDS", "SegmentFit", "untangled_fit"]
