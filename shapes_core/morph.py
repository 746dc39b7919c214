"""The morph engine: keyframe outlines in, a C1 path in shape space (and pose) out, outlines at any time.

Pipeline (``shared/design/architecture.md``):

1. **Align the chain** (:func:`~shapes_core.shape_space.align_chain`): each keyframe is resampled to
   ``n_samples`` points and aligned to the previous one (rotation and starting point by FFT, optionally
   elastic reparametrisation), which gives SRV points ``q_i`` of the pre-shape space C and per-keyframe poses
   (centroid, log length, rotation angle).
2. **Times**: uniform ``0, 1, ...``, by elastic distance (segment durations proportional to the shape
   distance between consecutive keyframes, rescaled to an average of 1), or explicit.
3. **Fit**: :func:`~shapes_core.bezier.fit_c1` on :class:`~shapes_core.shape_space.ShapeSpace` through the
   ``q_i``, and on the pose space R^4 at the same times. The pose is ``(c_x, c_y, s, phi)``: centroid (in
   units of the first keyframe's length, so that position, log size and angle have comparable scales in the
   bisector rule), log length, and the unwrapped angle. A loop returns to the first keyframe's angle plus
   ``2 pi k`` (the nearest one): the pose path is then quasi-periodic, ``pose(t + T) = pose(t) + (0, 0, 0,
   2 pi k)``, which is periodic as a placement.
4. **Frames**: outlines at any times: shape ``to_curve(q(t))`` placed by the pose at t. Frames are evaluated
   segment by segment in interleaved batches: the first batch of a segment is computed cold, every later
   batch is warm-started from the previous one, whose frames are one frame step away (a
   :class:`~shapes_core.shape_space.GeodesicCache` of the call, passed to the shape space through a
   :class:`~shapes_core.shape_space.WarmStartedSpace`; the morph and its ``ShapeSpace`` are not modified).

With pose "keep", the frame at a keyframe's time is that keyframe's outline, resampled, in place; with pose
"normalize" every frame is centred in the frame, at one common size, in the aligned orientation.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import ArrayLike

from . import frame_placement
from .bezier import PiecewiseBezier, check_increasing_times, fit_c1
from .cancel import ProgressFn, StopFn, check_stop
from .detail import DetailLayer, blend_weights
from .errors import InvalidInputError, TooFewPointsError
from .manifolds import Euclidean
from .options import BOUNDS
from .polygon import area_centroid, crossing_frames, polygon_length
from .settings import MorphSettings
from .shape_space import GeodesicCache, ShapeSpace, WarmStartedSpace, align_chain
from .shape_space.pins import PinError
from .shape_space.pose import ChainAlignment, Pose, carried_chain, compose_at_size, size_pose_points

#: frames evaluated together in one batched de Casteljau call
BATCH = 16
#: normalised frames: the largest keyframe fits in this fraction of the frame's smaller side
NORMALIZED_FILL = 0.8
#: local parameters at which each segment of the shape path is checked for outlines that cross themselves
TANGLE_CHECKS = np.linspace(0.0, 1.0, 12)[1:-1]
#: rounds of halving the velocities of a tangled segment before they are set to zero
TENSION_ROUNDS = 3


@dataclass
class Keyframe:
    """One keyframe: an outline (pixel coordinates), an optional time, a name, its image size, its timing, and
    its correspondence pins to the next keyframe.

    ``hold`` is how long (in morph time) the shape stays still at this keyframe; ``ease`` scales the path's
    velocity at it (1: the C1 fit's own, 0: it slows to rest there). A held keyframe is reached and left at
    rest, so the path stays C1 across the hold.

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


#: shape distances below this count as zero (identical keyframes: the alignment's own noise is ~1e-3)
SAME_SHAPE_DISTANCE = 1e-2
#: with distance timing, the shortest segment lasts at least this share of the mean segment
MIN_SEGMENT_SHARE = 0.05


def _checked_hold(keyframe: Keyframe, i: int) -> float:
    return float(BOUNDS["hold"].check(keyframe.hold, f"keyframe {i + 1}'s hold"))


def _checked_ease(keyframe: Keyframe, i: int) -> float:
    return float(BOUNDS["ease"].check(keyframe.ease, f"keyframe {i + 1}'s ease"))


def align_keyframes(
    keyframes: Sequence[Keyframe],
    settings: MorphSettings,
    reuse: tuple[ChainAlignment, int] | None = None,
    quick: bool = False,
) -> ChainAlignment:
    """The alignment chain :class:`Morph` computes for ``keyframes`` with ``settings`` (its :attr:`~Morph.chain`).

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
    """
    max_rotation = settings.rotation_limit
    pins = _chain_pins(keyframes, settings.loop)
    outlines = [k.outline for k in keyframes]
    n, elastic = settings.n_samples, settings.elastic
    if quick and reuse is not None:
        return carried_chain(reuse[0], outlines, reuse[1], n, elastic, max_rotation=max_rotation, pins=pins)
    return align_chain(outlines, n, elastic, max_rotation=max_rotation, pins=pins, reuse=reuse)


def _chain_pins(keyframes: Sequence[Keyframe], loop: bool) -> list:
    """The keyframes' pins for :func:`~shapes_core.shape_space.align_chain`; the last keyframe must have none."""
    last = keyframes[-1].pins
    if last is not None and np.size(last):
        where = "back to the first keyframe (a loop's return cannot be pinned)" if loop else "but no next keyframe"
        raise PinError(f"keyframe {len(keyframes)} has correspondence pins {where}; remove them")
    return [k.pins for k in keyframes[:-1]]


def _distance_times(distances: np.ndarray) -> np.ndarray:
    """Keyframe times 0 .. n spaced by shape distance, with a rule for keyframes that do not differ.

    Segments between (nearly) identical keyframes would last no time at all, so each lasts at least
    :data:`MIN_SEGMENT_SHARE` of the mean; when no keyframe differs from the next, the times are uniform.
    """
    n_seg = distances.size
    d = np.where(distances < SAME_SHAPE_DISTANCE, 0.0, distances)
    if not np.any(d > 0):
        return np.arange(n_seg + 1, dtype=float)
    d = np.maximum(d, MIN_SEGMENT_SHARE * float(np.mean(d)))
    return np.concatenate([[0.0], np.cumsum(d) * n_seg / np.sum(d)])


class Morph:
    """A C1 morph through keyframes (see the module docstring).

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
        Take the velocity out where the C1 fit would tangle an outline that the geodesics do not (the
        default). False skips that check (about half the fit's time): for an editor's quick preview.

    Attributes
    ----------
    chain : ChainAlignment
        The aligned keyframes (see ``alignment``).
    times : ndarray of shape (n,) or (n + 1,)
        Keyframe times (a hold moves the later ones later); with ``settings.loop`` one more value, the end of
        the period (back at keyframe 0).
    t_start, t_end : float
    space : ShapeSpace
    shape_curve : PiecewiseBezier
        The path in shape space (points are SRV arrays).
    pose_curve : PiecewiseBezier
        The path of poses in R^4.
    frame_size : tuple of int
        ``(w, h)``: the first keyframe's image size (or a box around the keyframes when unknown).
    keyframe_outlines : list of ndarray of shape (N, 2)
        The keyframe outlines as the morph reproduces them (frame coordinates).
    distances : ndarray of shape (n - 1,) or (n,)
        Shape-space distances between consecutive keyframes (and back to the first for a loop).
    timings : dict
        Seconds spent in ``alignment``, ``distances`` and ``fit`` (for benchmarks and the GUI's status).

    Notes
    -----
    Evaluation (:meth:`outlines`, :meth:`srvs`, :meth:`speed`, :meth:`control_outlines`) does not modify the
    morph: each call warm-starts its geodesics from its own :class:`~shapes_core.shape_space.GeodesicCache`,
    and the ``ShapeSpace`` holds no state. Several threads may therefore evaluate one ``Morph`` at the same
    time, with the same results as sequential calls. (The Bézier curves fill a read-only cache of stacked
    control points on first use; threads that race on it store equal arrays.) The attributes are meant to be
    read, not reassigned; a ``Morph`` under construction must not be shared.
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
    ):
        settings = MorphSettings() if settings is None else settings
        if not isinstance(settings, MorphSettings):
            raise InvalidInputError(f"settings must be a MorphSettings, got {type(settings).__name__}")
        keyframes = list(keyframes)
        if len(keyframes) < 2:
            raise TooFewPointsError(f"a morph needs at least 2 keyframes, got {len(keyframes)}")
        self.settings = settings
        self.keyframes = keyframes
        progress = progress or (lambda f: None)

        clock = time.perf_counter
        started = clock()
        self.timings = {}
        check_stop(should_stop, "cancelled while aligning keyframes")
        # the turn limit keeps keyframes in their own orientation; normalised frames show the aligned shapes,
        # where the free (best) alignment already removes every turn between consecutive keyframes
        limited = settings.rotation_limit is not None
        # with a rotation limit the geodesics must not re-optimise the rotation either (realign=False)
        self.space = ShapeSpace(n_samples=settings.n_samples, elastic=settings.elastic, realign=not limited)
        if alignment is not None and alignment.q.shape[:2] == (len(keyframes), settings.n_samples):
            self.chain = alignment  # the caller's earlier alignment of these very outlines (a time edit)
        else:
            self.chain = align_keyframes(keyframes, settings)
        self.timings["alignment"] = clock() - started
        progress(0.4)
        check_stop(should_stop, "cancelled while measuring shape distances")
        q = self.chain.q
        ends = np.roll(q, -1, axis=0) if settings.loop else q[1:]
        starts = q if settings.loop else q[:-1]
        self.distances = np.asarray(self.space.dist(starts, ends))
        self._set_times(self._keyframe_times(self.distances))
        self.timings["distances"] = clock() - started - self.timings["alignment"]
        progress(0.6)

        check_stop(should_stop, "cancelled while fitting the path")
        self.detail = (
            DetailLayer.build(self.chain.outlines, self.chain.params, self.chain.curves) if settings.detail else None
        )
        self.shape_curve: PiecewiseBezier = self._untangled_fit(q, should_stop, untangle)
        progress(0.9)
        self._unit = float(np.exp(self.chain.log_lengths[0]))
        self.pose_space = Euclidean(4)
        pose_points = size_pose_points(self.chain.pose(), self.chain.curves, self._unit)
        shift = None
        if settings.loop:  # back to the first angle + 2 pi k, the one nearest the last angle
            turns = np.round((pose_points[-1, 3] - pose_points[0, 3]) / (2 * np.pi))
            shift = np.array([0.0, 0.0, 0.0, 2 * np.pi * turns])
        self.pose_curve: PiecewiseBezier = fit_c1(
            self.pose_space,
            pose_points,
            self._path_times,
            settings.directions,
            periodic=settings.loop,
            period_shift=shift,
            velocity_scale=self._ease,
        )
        self.frame_size = self._frame_size()
        self._normal_scale, self._normal_centre = self._normalisation()
        kf_times = self._path_times[: len(q)]
        self.keyframe_outlines = list(self._dense(self._place(self.space.to_curve(q), kf_times), kf_times))
        self.timings["fit"] = clock() - started - self.timings["alignment"] - self.timings["distances"]
        progress(1.0)

    # ------------------------------------------------------------------ construction helpers
    def _untangled_fit(self, q, should_stop=None, untangle=True):
        """The C1 fit of the shape path, with the velocity taken out where it would tangle an outline.

        The Bézier segments overshoot the geodesic between their keyframes, and in shape space an overshoot
        easily makes an outline cross itself (hooves that loop) where the geodesic through the same
        keyframes does not. Each segment is checked at :data:`TANGLE_CHECKS` local parameters, against the
        geodesic at the same parameters; while some segment crosses where its geodesic does not, the
        velocities at both of its keyframes are halved (zeroed in the last round) and the path refitted.
        A zero velocity keeps the path C1 (it stops at the keyframe), and with zero velocity at both ends a
        segment is exactly that geodesic, so the loop always ends with no tangle the geodesics lack.
        ``self.velocity_scale`` records the factors (1 where nothing was changed).
        """
        settings = self.settings
        n_pts = q.shape[0]
        scale = self._ease.copy()  # the keyframes' own ease (and rest at a hold), before any untangling
        curve = fit_c1(
            self.space, q, self._path_times, settings.directions, periodic=settings.loop, velocity_scale=scale
        )
        self.velocity_scale = scale  # updated in place below
        if n_pts + settings.loop < 3 or not untangle:  # a single geodesic: nothing to overshoot
            return curve
        n_seg = curve.n_segments
        idx = np.repeat(np.arange(n_seg), TANGLE_CHECKS.size)
        s = np.tile(TANGLE_CHECKS, n_seg)
        ts = self._path_times[idx] + s * (self._path_times[idx + 1] - self._path_times[idx])
        geodesic = self.space.geodesic(q[idx], q[(idx + 1) % n_pts], s)
        geodesic_tangled = self._tangled(geodesic, ts)
        for round_ in range(TENSION_ROUNDS + 1):
            check_stop(should_stop, "cancelled while fitting the path")
            added = self._tangled(curve.evaluate_local(idx, s), ts) & ~geodesic_tangled
            bad = np.unique(idx[added])
            if bad.size == 0:
                break
            factor = 0.0 if round_ >= TENSION_ROUNDS - 1 else 0.5
            for k in bad:
                scale[k] *= factor
                scale[(k + 1) % n_pts] *= factor
            curve = fit_c1(
                self.space, q, self._path_times, settings.directions, periodic=settings.loop, velocity_scale=scale
            )
        return curve

    def _tangled(self, shapes, ts):
        """Which shape-path points ``shapes`` (SRV, (F, N, 2)) give an outline that crosses itself at ``ts``.

        With the detail layer, the dense outline (what the frames show) is checked; crossings do not depend
        on where the frame is placed, so the unit-size shapes are used.
        """
        curves = self.space.to_curve(shapes)
        return crossing_frames(self._dense(curves, ts, normalise=False))

    def _keyframe_times(self, distances):
        n_seg = len(distances)
        timing = self.settings.timing
        if timing == "uniform":
            return np.arange(n_seg + 1, dtype=float)
        if timing == "distance":
            return _distance_times(np.asarray(distances, dtype=float))
        given = [k.time for k in self.keyframes]
        if any(t is None for t in given):
            missing = [i + 1 for i, t in enumerate(given) if t is None]
            raise InvalidInputError(f"timing is 'explicit' but keyframe(s) {missing} have no time")
        times = np.asarray(given, dtype=float)
        check_increasing_times(
            times,
            lambda i, t: (
                f"keyframe times must increase: keyframe {i + 2} has time "
                f"{t[i + 1]:g}, not after keyframe {i + 1} at {t[i]:g}"
            ),
        )
        if self.settings.loop:
            # the loop returns to the first keyframe after the mean keyframe spacing
            times = np.append(times, times[-1] + np.mean(np.diff(times)))
        return times

    def _pose_at(self, ts) -> Pose:
        """The interpolated pose at path times ``ts``; ``log_length`` holds the log radius of gyration."""
        x = self.pose_curve.evaluate(ts)
        return Pose(x[:, :2] * self._unit, x[:, 2], x[:, 3])

    def _frame_size(self):
        """The union of the keyframe images' rectangles, each image at its own pixel position (0, 0).

        Keyframes without an image size count with a box around their outline (as far from the origin on
        the far side as on the near side).
        """
        w = h = 0
        for k, poly in zip(self.keyframes, self.chain.outlines):
            if k.image_size is not None:
                kw, kh = int(k.image_size[0]), int(k.image_size[1])
            else:
                lo, hi = np.min(poly, axis=0), np.max(poly, axis=0)
                kw, kh = int(np.ceil(hi[0] + max(lo[0], 0.0))), int(np.ceil(hi[1] + max(lo[1], 0.0)))
            w, h = max(w, kw), max(h, kh)
        return (max(w, 1), max(h, 1))

    def _normalisation(self):
        """Scale and centre of normalised frames: the largest keyframe shape fits in the frame."""
        shapes = self.space.to_curve(self.chain.q)
        extent = np.max(np.abs(shapes), axis=(0, 1))  # half-extents in x and y
        w, h = self.frame_size
        scale = NORMALIZED_FILL * 0.5 * min(w / max(extent[0], 1e-12), h / max(extent[1], 1e-12))
        return scale, np.array([w / 2.0, h / 2.0])

    def _dense(self, coarse, ts, normalise=True):
        """Dense outlines: the N-sample frames ``coarse`` (F, N, 2) with the keyframes' detail blended at ``ts``."""
        if self.detail is None:
            return coarse
        weights = blend_weights(self._path_times, ts, len(self.keyframes), self.settings.loop)
        dense = self.detail.apply(coarse, weights)
        if normalise and self.settings.pose == "normalize":  # centred, one size: as the N-sample frames are
            centre = area_centroid(dense)[..., None, :]
            size = polygon_length(dense)[..., None, None]
            dense = self._normal_centre + (dense - centre) * (self._normal_scale / size)
        return dense

    def _place(self, shapes, ts):
        """Place unit shapes at their poses (keep) or in the normalised frame."""
        if self.settings.pose == "normalize":
            return self._normal_centre + self._normal_scale * shapes
        return compose_at_size(shapes, self._pose_at(ts))

    # ------------------------------------------------------------------ holds: user time <-> path time
    def _set_times(self, path_times: np.ndarray) -> None:
        """Keyframe times of the path (``path_times``) and of the user (:attr:`times`: each hold adds its
        duration to every later time), and the keyframes' velocity factors (0 where a keyframe is held)."""
        n = len(self.keyframes)
        holds = np.array([_checked_hold(k, i) for i, k in enumerate(self.keyframes)])
        self._ease = np.array(
            [0.0 if h > 0 else _checked_ease(k, i) for i, (k, h) in enumerate(zip(self.keyframes, holds))]
        )
        if self.settings.timing == "explicit" and np.any(holds):
            path_times = self._explicit_path_times(path_times, holds)
        self._path_times = np.asarray(path_times, dtype=float)
        before = np.concatenate([[0.0], np.cumsum(holds)])  # hold time before keyframe k (and before the wrap)
        extra = len(self._path_times) - n  # 1 for a loop: the wrap back to the first keyframe
        self._hold_starts = self._path_times[:n] + before[:n]
        self._holds = holds
        self.times = self._path_times + np.concatenate([before[:n], np.full(extra, before[n])])

    def _explicit_path_times(self, user_times: np.ndarray, holds: np.ndarray) -> np.ndarray:
        """Path times of explicit (user) keyframe times: every hold must end before the next keyframe."""
        n = len(self.keyframes)
        gaps = np.diff(user_times)
        short = [i for i in range(min(n, len(gaps))) if holds[i] >= gaps[i]]
        if short:
            i = short[0]
            raise InvalidInputError(
                f"keyframe {i + 1}'s hold of {holds[i]:g} does not end before the next keyframe, "
                f"{gaps[i]:g} later: shorten the hold or move the next keyframe"
            )
        before = np.concatenate([[0.0], np.cumsum(holds)])
        return user_times - np.concatenate([before[:n], np.full(len(user_times) - n, before[n])])

    def path_time(self, ts: np.ndarray) -> np.ndarray:
        """The path's time at user times ``ts``: during a keyframe's hold it stays at that keyframe."""
        ts = np.asarray(ts, dtype=float)
        if not np.any(self._holds):
            return ts
        ts = self._one_period(ts)
        held = np.clip(ts[..., None] - self._hold_starts, 0.0, self._holds)
        return ts - held.sum(axis=-1)

    def _one_period(self, ts: np.ndarray) -> np.ndarray:
        """A loop's user times wrapped into its first period, where the holds are (others unchanged)."""
        if not self.settings.loop:
            return ts
        return self.t_start + np.mod(ts - self.t_start, self.t_end - self.t_start)

    def _moving(self, ts: np.ndarray) -> np.ndarray:
        """1 where the path moves at user times ``ts``, 0 inside a hold (the time map's derivative)."""
        if not np.any(self._holds):
            return np.ones(np.shape(ts))
        ts = self._one_period(ts)
        inside = (ts[..., None] > self._hold_starts) & (ts[..., None] < self._hold_starts + self._holds)
        return np.where(inside.any(axis=-1), 0.0, 1.0)

    # ------------------------------------------------------------------ evaluation
    @property
    def t_start(self) -> float:
        return float(self.times[0])

    @property
    def t_end(self) -> float:
        return float(self.times[-1])

    def frame_times(self, n_frames: int) -> np.ndarray:
        """``n_frames`` evenly spaced times: both ends included, or, for a loop, one period without the wrap.

        :meth:`default_frame_times` instead puts a frame on every keyframe whatever the timing.
        """
        if isinstance(n_frames, bool) or int(n_frames) != n_frames or n_frames < 1:
            raise InvalidInputError(f"n_frames must be a positive integer, got {n_frames!r}")
        n_frames = int(n_frames)
        if self.settings.loop:
            return self.t_start + (self.t_end - self.t_start) * np.arange(n_frames) / n_frames
        if n_frames == 1:
            return np.array([self.t_start])
        return np.linspace(self.t_start, self.t_end, n_frames)

    def default_frame_times(self) -> np.ndarray:
        """:meth:`default_frame_count` times with a frame exactly at every keyframe and at the end of every
        hold (:mod:`shapes_core.frame_placement`; with uniform timing, :meth:`frame_times` of that count)."""
        return frame_placement.frames_on_knots(self._knots(), self.default_frame_count(), self.settings.loop)

    def default_frame_count(self) -> int:
        """40 frame steps per mean keyframe segment (:func:`shapes_core.frame_placement.default_frame_count`):
        121 frames for 4 uniformly timed keyframes, every keyframe on a frame."""
        return frame_placement.default_frame_count(self._path_times, self._knots(), self.settings.loop)

    def _knots(self) -> np.ndarray:
        return frame_placement.knots(self.times, self._holds, self.t_start, self.t_end)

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
            Batched and warm-started (module docstring); :meth:`outlines` places them as frames.
        """
        path = self.path_time(np.atleast_1d(np.asarray(ts, dtype=float)))
        idx, s = self.shape_curve._local(path)
        return self._evaluate_segments(idx, s, progress, should_stop)

    def _evaluate_segments(self, idx, s, progress=None, should_stop=None) -> np.ndarray:
        """Shape path at segment ``idx``, local parameter ``s``: per segment, interleaved warm-started batches.

        The frames of a segment, sorted by ``s``, are split into interleaved batches (batch c holds frames
        c, c + m, c + 2m, ...), so every frame of batch c + 1 is one frame step from a frame of batch c, from
        whose converged geodesics it is warm-started. Batches are padded to one size so that the batched
        geodesic calls of consecutive batches line up in the cache. Every segment has a fresh cache, owned by
        this call.
        """
        out = np.empty((idx.shape[0],) + self.space.point_shape)
        order = np.lexsort((s, idx))
        done = 0
        for seg in np.unique(idx):
            members = order[idx[order] == seg]  # frames of this segment, by time
            n_chunks = -(-members.size // BATCH)
            size = -(-members.size // n_chunks)
            cache = GeodesicCache()
            curve = replace(self.shape_curve, manifold=WarmStartedSpace(self.space, cache))
            for c in range(n_chunks):
                check_stop(should_stop, "cancelled while computing frames")
                chunk = members[c::n_chunks]
                padded = np.resize(chunk, size)
                cache.next_batch()
                q = curve.evaluate_local(np.full(size, seg), s[padded])
                out[chunk] = q[: chunk.size]
                done += chunk.size
                if progress is not None:
                    progress(done / idx.shape[0])
        return out

    def outlines(self, ts: ArrayLike, progress: ProgressFn = None, should_stop: StopFn = None) -> np.ndarray:
        """Frame outlines at times ``ts``: shape ``(len(ts), N, 2)``, frame pixel coordinates (x right, y down).

        Every frame has the same number of points in corresponding order (index i follows one material point
        of the outline through the morph).
        """
        ts = np.atleast_1d(np.asarray(ts, dtype=float))
        q = self.srvs(ts, progress, should_stop)
        path = self.path_time(ts)
        return self._dense(self._place(self.space.to_curve(q), path), path)

    def keyframe_weights(self, ts: ArrayLike) -> np.ndarray:
        """Each keyframe's weight in the frames at ``ts``, shape (T, n): the C1 partition of unity the detail
        and the picture morph blend the keyframes with (one-hot at a keyframe's time)."""
        path = self.path_time(np.atleast_1d(np.asarray(ts, dtype=float)))
        return blend_weights(self._path_times, path, len(self.keyframes), self.settings.loop)

    def keyframe_image_outlines(self) -> np.ndarray:
        """Each keyframe's outline in its own image's pixels at the points of the frames: shape (n, P, 2)."""
        return self._dense(self.chain.curves, self._path_times[: len(self.keyframes)], normalise=False)

    def control_outlines(self) -> list[np.ndarray]:
        """Outlines of the intermediate Bézier control points of the shape path, placed like the frames.

        Each control shape is placed at the pose of the keyframe it belongs to (control points are not on
        the path, so they have no time of their own).
        """
        out = []
        times = self.shape_curve.times
        for k, seg in enumerate(self.shape_curve.segments):
            inner = seg[1:-1]
            if inner.shape[0] == 0:
                continue
            anchor = np.where(np.arange(inner.shape[0]) < inner.shape[0] / 2, times[k], times[k + 1])
            if inner.shape[0] == 1:  # quadratic: the keyframe it hangs off
                anchor = np.array([times[k + 1] if k == 0 else times[k]])
            out.extend(self._place(self.space.to_curve(inner), anchor))
        return out

    def speed(
        self, ts: ArrayLike, step: float = 1e-3, progress: ProgressFn = None, should_stop: StopFn = None
    ) -> np.ndarray:
        """Shape-space speed ``|q'(t)|`` at times ``ts`` (L2 central difference within each segment).

        ``step`` is in local segment parameter; the difference never straddles a keyframe, so the one-sided
        limits at a keyframe are the two segments' own, and their agreement shows the C1 property. The
        evaluations are batched and warm-started like :meth:`srvs`.
        """
        ts = np.atleast_1d(np.asarray(ts, dtype=float))
        idx, s = self.shape_curve._local(self.path_time(ts))
        h = self.shape_curve.times[idx + 1] - self.shape_curve.times[idx]
        both = self._evaluate_segments(
            np.concatenate([idx, idx]), np.concatenate([s + step, s - step]), progress, should_stop
        )
        fwd, bwd = np.split(both, 2)
        return self._moving(ts) * np.sqrt(self.space.inner(fwd, fwd - bwd, fwd - bwd)) / (2 * step * h)
