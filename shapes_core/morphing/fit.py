"""The fit of a morph: keyframes in, a C1 path on shape space x pose out (:func:`fit_path`).

1. **Align the chain** (:func:`~shapes_core.morphing.keyframes.align_keyframes`): SRV points ``q_i`` of the
   pre-shape space C and the keyframes' poses.
2. **Time** (:class:`~shapes_core.morphing.timing.MorphTiming`): keyframe times from the shape distances
   between consecutive keyframes (or uniform, or given), holds and ease.
3. **Fit the shape path**: :func:`~shapes_core.bezier.fit_c1` on
   :class:`~shapes_core.shape_space.ShapeSpace` through the ``q_i``, untangled
   (:func:`~shapes_core.morphing.untangle.untangled_fit`), with the keyframes' detail layer
   (:class:`~shapes_core.keyframe_detail.DetailLayer`) when ``settings.detail``.
4. **Fit the pose path and the frame** (:meth:`~shapes_core.morphing.framing.Framing.fit`), at the same times.

:mod:`shapes_core.morphing.evaluate` computes outlines of the fitted :class:`MorphPath` at any times.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..bezier import PiecewiseBezier
from ..cancel import ProgressFn, StopFn, check_stop
from ..errors import InvalidInputError, TooFewPointsError
from ..keyframe_detail import DetailLayer
from ..settings import MorphSettings
from ..shape_space.pose import ChainAlignment
from ..shape_space.space import ShapeSpace
from .framing import Framing
from .keyframes import Keyframe, align_keyframes
from .timing import MorphTiming
from .untangle import SegmentFit, untangled_fit


@dataclass(frozen=True, eq=False)
class MorphPath:
    """A morph's fitted path through its keyframes (:func:`fit_path`); read-only, shared by evaluating threads.

    Attributes
    ----------
    keyframes : list of Keyframe
    settings : MorphSettings
    space : ShapeSpace
        The shape space of :attr:`shape_curve` (stateless).
    chain : ChainAlignment
        The aligned keyframes.
    distances : ndarray of shape (n - 1,) or (n,)
        Shape-space distances between consecutive keyframes (and back to the first for a loop).
    timing : MorphTiming
        Keyframe times, holds and ease.
    detail : DetailLayer or None
        The keyframes' detail carried along the path (``settings.detail``).
    shape_curve : PiecewiseBezier
        The path in shape space (points are SRV arrays), on the path times.
    velocity_scale : ndarray of shape (n,) or (n, 2)
        The velocity factors of the shape path's fit: ease (0 at a hold) times what untangling took out.
    segment_fits : list of SegmentFit
        Per segment, its folds and what the fit did about them (:class:`~.untangle.SegmentFit`); empty when
        the fit was not checked (``untangle=False``, or a single geodesic).
    framing : Framing
        The frame's size and the pose path.
    timings : dict
        Seconds spent in ``alignment``, ``distances`` and ``fit``.
    """

    keyframes: list[Keyframe]
    settings: MorphSettings
    space: ShapeSpace
    chain: ChainAlignment
    distances: np.ndarray
    timing: MorphTiming
    detail: DetailLayer | None
    shape_curve: PiecewiseBezier
    velocity_scale: np.ndarray
    segment_fits: list[SegmentFit]
    framing: Framing
    timings: dict[str, float]


def fit_path(
    keyframes: Sequence[Keyframe],
    settings: MorphSettings | None = None,
    progress: ProgressFn = None,
    should_stop: StopFn = None,
    alignment: ChainAlignment | None = None,
    untangle: bool = True,
    timing: MorphTiming | None = None,
) -> MorphPath:
    """Fit a C1 morph path through keyframes (see the module docstring).

    Parameters
    ----------
    keyframes : sequence of Keyframe
        Two or more, in morph order.
    settings : MorphSettings, optional
    progress : callable, optional
        ``progress(fraction)`` after each step.
    should_stop : callable, optional
        Polled between steps; when it returns True, :class:`~shapes_core.errors.Cancelled` is raised.
    alignment : ChainAlignment, optional
        The :attr:`MorphPath.chain` of an earlier fit of the same outlines and pins with the same
        ``n_samples``, ``elastic``, ``max_rotation`` and ``pose``: reused instead of aligning again. Ignored
        when its shape does not fit.
    untangle : bool
        Untangle the C1 fit where it would tangle an outline that the geodesics do not (the default;
        :mod:`~.untangle`). False skips that check (about half the fit's time): for an editor's quick preview.
    timing : MorphTiming, optional
        The keyframe times to fit on, instead of those ``settings`` and the shape distances give: several
        paths fitted on one timing (the boundaries of :class:`~shapes_core.artwork_morph.ArtworkMorph`).
        Its keyframe count must be that of ``keyframes``.

    Returns
    -------
    MorphPath

    Raises
    ------
    InvalidInputError
        ``settings`` is not a MorphSettings, or bad keyframe times, holds or ease.
    TooFewPointsError
        Fewer than two keyframes.
    Cancelled
        ``should_stop()`` returned True.
    """
    settings = MorphSettings() if settings is None else settings
    if not isinstance(settings, MorphSettings):
        raise InvalidInputError(f"settings must be a MorphSettings, got {type(settings).__name__}")
    keyframes = list(keyframes)
    if len(keyframes) < 2:
        raise TooFewPointsError(f"a morph needs at least 2 keyframes, got {len(keyframes)}")
    report = progress or (lambda f: None)
    clock = time.perf_counter
    started = clock()
    timings: dict[str, float] = {}
    check_stop(should_stop, "cancelled while aligning keyframes")
    # the turn limit keeps keyframes in their own orientation; normalised frames show the aligned shapes,
    # where the free (best) alignment already removes every turn between consecutive keyframes; with a
    # rotation limit the geodesics must not re-optimise the rotation either (realign=False)
    space = ShapeSpace(n_samples=settings.n_samples, elastic=settings.elastic, realign=settings.rotation_limit is None)
    if alignment is not None and alignment.q.shape[:2] == (len(keyframes), settings.n_samples):
        chain = alignment  # the caller's earlier alignment of these very outlines (a time edit)
    else:
        chain = align_keyframes(keyframes, settings)
    timings["alignment"] = clock() - started
    report(0.4)

    check_stop(should_stop, "cancelled while measuring shape distances")
    q = chain.q
    ends = np.roll(q, -1, axis=0) if settings.loop else q[1:]
    starts = q if settings.loop else q[:-1]
    distances = np.asarray(space.dist(starts, ends))
    if timing is None:
        timing = MorphTiming.build(keyframes, settings, distances)
    elif len(timing.ease) != len(keyframes):
        raise InvalidInputError(f"the timing is for {len(timing.ease)} keyframes, not {len(keyframes)}")
    timings["distances"] = clock() - started - timings["alignment"]
    report(0.6)

    check_stop(should_stop, "cancelled while fitting the path")
    detail = DetailLayer.build(chain.outlines, chain.params, chain.curves) if settings.detail else None
    shape_curve, velocity_scale, segment_fits = untangled_fit(
        space, q, timing, settings, detail, should_stop, untangle, tcb=timing.tcb
    )
    report(0.9)
    framing = Framing.fit(keyframes, chain, space, timing, settings)
    timings["fit"] = clock() - started - timings["alignment"] - timings["distances"]
    report(1.0)
    return MorphPath(
        keyframes,
        settings,
        space,
        chain,
        distances,
        timing,
        detail,
        shape_curve,
        velocity_scale,
        segment_fits,
        framing,
        timings,
    )


__all__ = ["MorphPath", "fit_path"]
