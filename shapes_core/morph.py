"""The morph engine: keyframe outlines in, a C1 path in shape space (and pose) out, outlines at any time.

:class:`Morph` is the facade: constructing one fits the path (:func:`~shapes_core.morphing.fit.fit_path`), and
its methods evaluate it. The pieces, in :mod:`shapes_core.morphing`, one job each:

* :mod:`~shapes_core.morphing.keyframes`: :class:`Keyframe` and :func:`align_keyframes`, the alignment chain
  (SRV points of the pre-shape space C and the keyframes' poses);
* :mod:`~shapes_core.morphing.timing`: :class:`~shapes_core.morphing.timing.MorphTiming`, keyframe times
  (uniform, by elastic distance, or explicit), holds and ease, user time to path time, frame times;
* :mod:`~shapes_core.morphing.untangle`: the C1 fit of the shape path, velocity taken out where it would
  tangle an outline;
* :mod:`~shapes_core.morphing.framing`: the frame's size, the pose path (R^4, at the same times) and the
  normalised frame;
* :mod:`~shapes_core.morphing.fit`: :func:`~shapes_core.morphing.fit.fit_path`, keyframes to a fitted
  :class:`~shapes_core.morphing.fit.MorphPath`;
* :mod:`~shapes_core.morphing.evaluate`: outlines of a path at any times, warm-started, batched, thread-safe.

With pose "keep", the frame at a keyframe's time is that keyframe's outline, resampled, in place; with pose
"normalize" every frame is centred in the frame, at one common size, in the aligned orientation.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from .cancel import ProgressFn, StopFn
from .morphing import evaluate
from .morphing.evaluate import BATCH
from .morphing.fit import MorphPath, fit_path
from .morphing.framing import NORMALIZED_FILL
from .morphing.keyframes import Keyframe, align_keyframes
from .morphing.segment_report import SegmentReport, segment_reports
from .morphing.timing import MIN_SEGMENT_SHARE, SAME_SHAPE_DISTANCE, MorphTiming
from .morphing.untangle import TANGLE_CHECKS, TENSION_ROUNDS
from .settings import MorphSettings

if TYPE_CHECKING:
    from .bezier import PiecewiseBezier
    from .keyframe_detail import DetailLayer
    from .manifolds.base import Manifold
    from .shape_space.pose import ChainAlignment, Pose
    from .shape_space.space import ShapeSpace


class Morph:
    """A C1 morph through keyframes (see the module docstring): the fit on construction, evaluation on request.

    Parameters
    ----------
    keyframes : sequence of Keyframe
        Two or more, in morph order.
    settings : MorphSettings, optional
    progress : callable, optional
        ``progress(fraction)`` during the fit.
    should_stop : callable, optional
        Polled between steps; when it returns True, :class:`~shapes_core.errors.Cancelled` is raised.
    alignment : ChainAlignment, optional
        The :attr:`chain` of an earlier morph of the same outlines and pins with the same ``n_samples``,
        ``elastic``, ``max_rotation`` and ``pose``: reused instead of aligning again (an editor refits after a
        time, hold or ease change without re-aligning). Ignored when its shape does not fit.
    untangle : bool
        Untangle the C1 fit where it would tangle an outline that the geodesics do not: a smooth pull towards
        the geodesic (:mod:`~shapes_core.morphing.untangle`; the default). False skips that check (about half
        the fit's time): for an editor's quick preview.
    timing : MorphTiming, optional
        Fit on these keyframe times instead of building them from ``settings`` (:func:`fit_path`): one timing
        shared by several morphs.

    Attributes
    ----------
    path : MorphPath
        The fitted path (:func:`~shapes_core.morphing.fit.fit_path`); the attributes below read it.
    keyframes : list of Keyframe
    settings : MorphSettings
    chain : ChainAlignment
        The aligned keyframes (see ``alignment``).
    times : ndarray of shape (n,) or (n + 1,)
        Keyframe times (a hold moves the later ones later); with ``settings.loop`` one more value, the end of
        the period (back at keyframe 0).
    t_start, t_end : float
    space : ShapeSpace
    shape_curve : PiecewiseBezier
        The path in shape space (points are SRV arrays).
    velocity_scale : ndarray of shape (n,) or (n, 2)
        The velocity factors of the shape path's fit (ease, 0 at a hold, and what untangling took out).
    segment_report : list of SegmentReport
        Per segment: which fold, how much the fit was tempered, and why (one sentence each: ``message``).
    pose_curve : PiecewiseBezier
        The path of poses in R^4.
    detail : DetailLayer or None
        The keyframes' detail carried along the morph (``settings.detail``).
    frame_size : tuple of int
        ``(w, h)``: the union of the keyframe images' rectangles (a box around a keyframe without a size).
    keyframe_outlines : list of ndarray of shape (N, 2)
        The keyframe outlines as the morph reproduces them (frame coordinates).
    distances : ndarray of shape (n - 1,) or (n,)
        Shape-space distances between consecutive keyframes (and back to the first for a loop).
    timings : dict
        Seconds spent in ``alignment``, ``distances`` and ``fit`` (for benchmarks and the GUI's status).

    Notes
    -----
    Evaluation (:meth:`outlines`, :meth:`srvs`, :meth:`speed`, :meth:`control_outlines`) does not modify the
    morph (:mod:`shapes_core.morphing.evaluate`): each call warm-starts its geodesics from its own
    :class:`~shapes_core.shape_space.GeodesicCache`, and the ``ShapeSpace`` holds no state. Several threads
    may therefore evaluate one ``Morph`` at the same time, with the same results as sequential calls. The
    attributes are meant to be read, not reassigned; a ``Morph`` under construction must not be shared.
    With ``timing="explicit"`` and ``loop``, the loop returns to the first keyframe after the mean spacing
    of the given times.
    """

    def __init__(
        self,
        keyframes: Sequence[Keyframe],
        settings: MorphSettings | None = None,
        progress: ProgressFn = None,
        should_stop: StopFn = None,
        alignment: ChainAlignment | None = None,
        untangle: bool = True,
        timing: MorphTiming | None = None,
    ):
        self.path: MorphPath = fit_path(keyframes, settings, progress, should_stop, alignment, untangle, timing)
        self.keyframe_outlines: list[np.ndarray] = evaluate.keyframe_outlines(self.path)

    # ------------------------------------------------------------------ the fitted path, read-only
    @property
    def keyframes(self) -> list[Keyframe]:
        """The keyframes, in morph order."""
        return self.path.keyframes

    @property
    def settings(self) -> MorphSettings:
        """The settings of the fit."""
        return self.path.settings

    @property
    def chain(self) -> ChainAlignment:
        """The aligned keyframes."""
        return self.path.chain

    @property
    def space(self) -> ShapeSpace:
        """The shape space of :attr:`shape_curve`."""
        return self.path.space

    @property
    def shape_curve(self) -> PiecewiseBezier:
        """The path in shape space, on the path times."""
        return self.path.shape_curve

    @property
    def velocity_scale(self) -> np.ndarray:
        """The velocity factors of the shape path's fit."""
        return self.path.velocity_scale

    @property
    def segment_report(self) -> list[SegmentReport]:
        """Per segment: which fold, by how much the fit was tempered, and why
        (:class:`~shapes_core.morphing.segment_report.SegmentReport`; empty for an unchecked quick fit)."""
        return segment_reports([k.name for k in self.keyframes], self.chain.folds, self.path.segment_fits)

    @property
    def pose_curve(self) -> PiecewiseBezier:
        """The path of poses in R^4, on the path times."""
        return self.path.framing.pose_curve

    @property
    def pose_space(self) -> Manifold:
        """R^4, the manifold of :attr:`pose_curve`."""
        return self.pose_curve.manifold

    @property
    def detail(self) -> DetailLayer | None:
        """The keyframes' detail layer, or None."""
        return self.path.detail

    @property
    def frame_size(self) -> tuple[int, int]:
        """``(w, h)`` of the frame."""
        return self.path.framing.size

    @property
    def distances(self) -> np.ndarray:
        """Shape-space distances between consecutive keyframes."""
        return self.path.distances

    @property
    def timings(self) -> dict[str, float]:
        """Seconds spent in the steps of the fit."""
        return self.path.timings

    @property
    def times(self) -> np.ndarray:
        """Keyframe times (user time: holds included)."""
        return self.path.timing.times

    @property
    def t_start(self) -> float:
        """The first keyframe's time."""
        return self.path.timing.t_start

    @property
    def t_end(self) -> float:
        """The last keyframe's time (a loop: the end of the period)."""
        return self.path.timing.t_end

    @property
    def _unit(self) -> float:
        return self.path.framing.unit

    # ------------------------------------------------------------------ timing
    def path_time(self, ts: np.ndarray) -> np.ndarray:
        """The path's time at user times ``ts``: during a keyframe's hold it stays at that keyframe."""
        return self.path.timing.path_time(ts)

    def frame_times(self, n_frames: int) -> np.ndarray:
        """``n_frames`` evenly spaced times: both ends included, or, for a loop, one period without the wrap.

        :meth:`default_frame_times` instead puts a frame on every keyframe whatever the timing.
        """
        return self.path.timing.frame_times(n_frames)

    def default_frame_times(self) -> np.ndarray:
        """:meth:`default_frame_count` times with a frame exactly at every keyframe and at the end of every
        hold (:mod:`shapes_core.frame_placement`; with uniform timing, :meth:`frame_times` of that count)."""
        return self.path.timing.default_frame_times()

    def default_frame_count(self) -> int:
        """40 frame steps per mean keyframe segment (:func:`shapes_core.frame_placement.default_frame_count`):
        121 frames for 4 uniformly timed keyframes, every keyframe on a frame."""
        return self.path.timing.default_frame_count()

    # ------------------------------------------------------------------ evaluation
    def srvs(self, ts: ArrayLike, progress: ProgressFn = None, should_stop: StopFn = None) -> np.ndarray:
        """SRV points ``q(t)`` of the shape path (points of the shape space, not outlines).

        Parameters
        ----------
        ts : float or array_like of shape (T,)
            Times in the morph's domain (a loop's times wrap around the period).
        progress, should_stop : callable, optional
            As for :meth:`outlines`.

        Returns
        -------
        ndarray of shape (T, N, 2)
            Batched and warm-started (:func:`shapes_core.morphing.evaluate.srvs`); :meth:`outlines` places
            them as frames.
        """
        return evaluate.srvs(self.path, ts, progress, should_stop)

    def outlines(self, ts: ArrayLike, progress: ProgressFn = None, should_stop: StopFn = None) -> np.ndarray:
        """Frame outlines at times ``ts``: shape ``(len(ts), N, 2)``, frame pixel coordinates (x right, y down).

        Every frame has the same number of points in corresponding order (index i follows one material point
        of the outline through the morph).
        """
        return evaluate.outlines(self.path, ts, progress, should_stop)

    def keyframe_weights(self, ts: ArrayLike) -> np.ndarray:
        """Each keyframe's weight in the frames at ``ts``, shape (T, n): the C1 partition of unity the detail
        and the picture morph blend the keyframes with (one-hot at a keyframe's time)."""
        return evaluate.keyframe_weights(self.path, ts)

    def keyframe_image_outlines(self) -> np.ndarray:
        """Each keyframe's outline in its own image's pixels at the points of the frames: shape (n, P, 2)."""
        return evaluate.keyframe_image_outlines(self.path)

    def control_outlines(self) -> list[np.ndarray]:
        """Outlines of the intermediate Bézier control points of the shape path, placed like the frames.

        Each control shape is placed at the pose of the keyframe it belongs to (control points are not on
        the path, so they have no time of their own).
        """
        return evaluate.control_outlines(self.path)

    def speed(
        self, ts: ArrayLike, step: float = 1e-3, progress: ProgressFn = None, should_stop: StopFn = None
    ) -> np.ndarray:
        """Shape-space speed ``|q'(t)|`` at times ``ts`` (L2 central difference within each segment).

        ``step`` is in local segment parameter; the difference never straddles a keyframe, so the one-sided
        limits at a keyframe are the two segments' own, and their agreement shows the C1 property. The
        evaluations are batched and warm-started like :meth:`srvs`.
        """
        return evaluate.speed(self.path, ts, step, progress, should_stop)

    def _pose_at(self, path_ts: np.ndarray) -> Pose:
        return self.path.framing.pose_at(path_ts)

    def _place(self, shapes: np.ndarray, path_ts: np.ndarray) -> np.ndarray:
        return self.path.framing.place(shapes, path_ts)


__all__ = [
    "BATCH",
    "MIN_SEGMENT_SHARE",
    "NORMALIZED_FILL",
    "SAME_SHAPE_DISTANCE",
    "TANGLE_CHECKS",
    "TENSION_ROUNDS",
    "Keyframe",
    "Morph",
    "MorphPath",
    "MorphSettings",
    "MorphTiming",
    "SegmentReport",
    "align_keyframes",
    "fit_path",
]
