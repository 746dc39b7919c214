"""A morph's timing: keyframe times, holds and ease, the map from user time to path time, and frame times.

Keyframe times are uniform ``0, 1, ...``, spaced by elastic shape distance (segment durations proportional
to the distance between consecutive keyframes, rescaled to an average of 1), or given with the keyframes.
The fitted path runs on *path times*; a hold keeps the shape still at its keyframe for that long, so every
later *user time* (what :attr:`MorphTiming.times` and the frame times count in) is later by the hold.
:meth:`MorphTiming.path_time` maps user times to path times (constant during a hold).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from .. import frame_placement
from ..bezier import check_increasing_times
from ..errors import InvalidInputError
from ..keyframe_detail import blend_weights
from ..options import BOUNDS
from ..settings import MorphSettings

if TYPE_CHECKING:
    from .keyframes import Keyframe

#: shape distances below this count as zero (identical keyframes: the alignment's own noise is ~1e-3)
SAME_SHAPE_DISTANCE = 1e-2
#: with distance timing, the shortest segment lasts at least this share of the mean segment
MIN_SEGMENT_SHARE = 0.05


def distance_times(distances: np.ndarray) -> np.ndarray:
    """Keyframe times 0 .. n spaced by shape distance, with a rule for keyframes that do not differ.

    Segments between (nearly) identical keyframes would last no time at all, so each lasts at least
    :data:`MIN_SEGMENT_SHARE` of the mean; when no keyframe differs from the next, the times are uniform.

    Parameters
    ----------
    distances : ndarray of shape (n,)
        Shape distances of the n segments.

    Returns
    -------
    ndarray of shape (n + 1,)
        Increasing times from 0 to n.
    """
    n_seg = distances.size
    d = np.where(distances < SAME_SHAPE_DISTANCE, 0.0, distances)
    if not np.any(d > 0):
        return np.arange(n_seg + 1, dtype=float)
    d = np.maximum(d, MIN_SEGMENT_SHARE * float(np.mean(d)))
    return np.concatenate([[0.0], np.cumsum(d) * n_seg / np.sum(d)])


def keyframe_times(keyframes: Sequence[Keyframe], settings: MorphSettings, distances: ArrayLike) -> np.ndarray:
    """The keyframe times that ``settings.timing`` asks for, before holds are added.

    Parameters
    ----------
    keyframes : sequence of Keyframe
        With ``timing="explicit"``, each must have a ``time``, increasing.
    settings : MorphSettings
    distances : array_like of shape (n_seg,)
        Shape distances between consecutive keyframes (and back to the first for a loop).

    Returns
    -------
    ndarray of shape (n_seg + 1,)
        With ``loop``, the last value is the return to the first keyframe (explicit times: after the mean
        spacing of the given times).

    Raises
    ------
    InvalidInputError
        Explicit timing with a keyframe without a time, or times that do not increase.
    """
    segment_distances = np.asarray(distances, dtype=float)
    if settings.timing == "uniform":
        return np.arange(segment_distances.size + 1, dtype=float)
    if settings.timing == "distance":
        return distance_times(segment_distances)
    given = [k.time for k in keyframes]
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
    if settings.loop:
        # the loop returns to the first keyframe after the mean keyframe spacing
        times = np.append(times, times[-1] + np.mean(np.diff(times)))
    return times


@dataclass(frozen=True, eq=False)
class MorphTiming:
    """When a morph is at each keyframe, in user time and in path time (see the module docstring).

    Attributes
    ----------
    times : ndarray of shape (n,) or (n + 1,)
        User keyframe times (a hold moves the later ones later); with ``loop`` one more value, the end of the
        period (back at keyframe 0).
    path_times : ndarray of shape (n,) or (n + 1,)
        The same keyframes' times on the fitted path (holds taken out).
    holds : ndarray of shape (n,)
        Hold durations per keyframe.
    hold_starts : ndarray of shape (n,)
        User time at which each keyframe's hold starts (its own time).
    ease : ndarray of shape (n,)
        Velocity factor of the fit at each keyframe: its ease, or 0 where it is held (arriving at it, and
        leaving it too unless ``ease_out`` differs).
    loop : bool
    tcb : ndarray of shape (n, 3) or None
        The keyframes' tension, continuity and bias (:class:`Keyframe`); None where all are 0.
    ease_out : ndarray of shape (n,) or None
        Velocity factor leaving each keyframe (its ``ease_out``, else its ease; 0 where held); None where it
        equals ``ease`` everywhere.
    """

    times: np.ndarray
    path_times: np.ndarray
    holds: np.ndarray
    hold_starts: np.ndarray
    ease: np.ndarray
    loop: bool
    tcb: np.ndarray | None = None
    ease_out: np.ndarray | None = None

    @classmethod
    def build(cls, keyframes: Sequence[Keyframe], settings: MorphSettings, distances: ArrayLike) -> MorphTiming:
        """The timing of ``keyframes`` (their times, holds and ease) under ``settings``.

        Parameters
        ----------
        keyframes : sequence of Keyframe
        settings : MorphSettings
        distances : array_like of shape (n_seg,)
            Shape distances between consecutive keyframes (used by ``timing="distance"``).

        Returns
        -------
        MorphTiming

        Raises
        ------
        InvalidInputError
            Bad explicit times (:func:`keyframe_times`), a hold or ease out of bounds, or an explicit time
            before the end of the previous keyframe's hold.
        """
        path_times = keyframe_times(keyframes, settings, distances)
        n = len(keyframes)
        holds = np.array([_checked_hold(k, i) for i, k in enumerate(keyframes)])
        ease = np.array([0.0 if h > 0 else _checked_ease(k, i) for i, (k, h) in enumerate(zip(keyframes, holds))])
        ease_out = np.array(
            [0.0 if h > 0 else _checked_ease(k, i, "ease_out") for i, (k, h) in enumerate(zip(keyframes, holds))]
        )
        if settings.timing == "explicit" and np.any(holds):
            path_times = _explicit_path_times(path_times, holds)
        path_times = np.asarray(path_times, dtype=float)
        before = np.concatenate([[0.0], np.cumsum(holds)])  # hold time before keyframe k (and before the wrap)
        extra = len(path_times) - n  # 1 for a loop: the wrap back to the first keyframe
        return cls(
            times=path_times + np.concatenate([before[:n], np.full(extra, before[n])]),
            path_times=path_times,
            holds=holds,
            hold_starts=path_times[:n] + before[:n],
            ease=ease,
            loop=settings.loop,
            tcb=_checked_tcb(keyframes),
            ease_out=None if np.array_equal(ease_out, ease) else ease_out,
        )

    def velocity_factors(self, multiplier: np.ndarray | None = None) -> np.ndarray:
        """The fit's velocity factors (:func:`~shapes_core.bezier.fit_c1`'s ``velocity_scale``): ``ease``,
        shape (n,), or, where some keyframe eases out differently, ``(ease, ease_out)`` of shape (n, 2);
        times ``multiplier`` (n,) where given (what untangling leaves of them)."""
        factors = self.ease if self.ease_out is None else np.column_stack([self.ease, self.ease_out])
        if multiplier is None:
            return factors.copy()
        m = np.asarray(multiplier, dtype=float)
        return factors * (m if factors.ndim == 1 else m[:, None])

    @property
    def t_start(self) -> float:
        """The first keyframe's user time."""
        return float(self.times[0])

    @property
    def t_end(self) -> float:
        """The last keyframe's user time (a loop: the end of the period)."""
        return float(self.times[-1])

    def path_time(self, ts: ArrayLike) -> np.ndarray:
        """The path's time at user times ``ts``: during a keyframe's hold it stays at that keyframe."""
        ts = np.asarray(ts, dtype=float)
        if not np.any(self.holds):
            return ts
        ts = self._one_period(ts)
        held = np.clip(ts[..., None] - self.hold_starts, 0.0, self.holds)
        return ts - held.sum(axis=-1)

    def moving(self, ts: np.ndarray) -> np.ndarray:
        """1 where the path moves at user times ``ts``, 0 inside a hold (the time map's derivative)."""
        if not np.any(self.holds):
            return np.ones(np.shape(ts))
        ts = self._one_period(ts)
        inside = (ts[..., None] > self.hold_starts) & (ts[..., None] < self.hold_starts + self.holds)
        return np.where(inside.any(axis=-1), 0.0, 1.0)

    def _one_period(self, ts: np.ndarray) -> np.ndarray:
        """A loop's user times wrapped into its first period, where the holds are (others unchanged)."""
        if not self.loop:
            return ts
        return self.t_start + np.mod(ts - self.t_start, self.t_end - self.t_start)

    def blend_weights(self, path_ts: np.ndarray) -> np.ndarray:
        """Each keyframe's weight at path times ``path_ts``, shape (T, n): the C1 partition of unity of
        :func:`shapes_core.keyframe_detail.blend_weights` (one-hot at a keyframe's time)."""
        return blend_weights(self.path_times, path_ts, self.holds.size, self.loop)

    def frame_times(self, n_frames: int) -> np.ndarray:
        """``n_frames`` evenly spaced user times: both ends included, or, for a loop, one period without the wrap.

        Raises
        ------
        InvalidInputError
            ``n_frames`` is not a positive integer.
        """
        try:
            ok = not isinstance(n_frames, bool) and int(n_frames) == n_frames and n_frames >= 1
        except (TypeError, ValueError, OverflowError):  # NaN, infinity, a string, None
            ok = False
        if not ok:
            raise InvalidInputError(f"n_frames must be a positive integer, got {n_frames!r}")
        n_frames = int(n_frames)
        if self.loop:
            return self.t_start + (self.t_end - self.t_start) * np.arange(n_frames) / n_frames
        if n_frames == 1:
            return np.array([self.t_start])
        return np.linspace(self.t_start, self.t_end, n_frames)

    def default_frame_times(self) -> np.ndarray:
        """:meth:`default_frame_count` times with a frame exactly at every keyframe and at the end of every
        hold (:mod:`shapes_core.frame_placement`; with uniform timing, :meth:`frame_times` of that count)."""
        return frame_placement.frames_on_knots(self.knots(), self.default_frame_count(), self.loop)

    def default_frame_count(self) -> int:
        """40 frame steps per mean keyframe segment (:func:`shapes_core.frame_placement.default_frame_count`)."""
        return frame_placement.default_frame_count(self.path_times, self.knots(), self.loop)

    def knots(self) -> np.ndarray:
        """The keyframe times and the ends of the holds (:func:`shapes_core.frame_placement.knots`)."""
        return frame_placement.knots(self.times, self.holds, self.t_start, self.t_end)


def _checked_hold(keyframe: Keyframe, i: int) -> float:
    return float(BOUNDS["hold"].check(keyframe.hold, f"keyframe {i + 1}'s hold"))


def _checked_tcb(keyframes: Sequence[Keyframe]) -> np.ndarray | None:
    names = ("tension", "continuity", "bias")
    tcb = np.array(
        [[BOUNDS[n].check(getattr(k, n), f"keyframe {i + 1}'s {n}") for n in names] for i, k in enumerate(keyframes)],
        dtype=float,
    )
    return tcb if np.any(tcb) else None


def _checked_ease(keyframe: Keyframe, i: int, side: str = "ease") -> float:
    value = keyframe.ease if side == "ease" or keyframe.ease_out is None else keyframe.ease_out
    return float(BOUNDS["ease"].check(value, f"keyframe {i + 1}'s {side}"))


def _explicit_path_times(user_times: np.ndarray, holds: np.ndarray) -> np.ndarray:
    """Path times of explicit (user) keyframe times: every hold must end before the next keyframe."""
    n = len(holds)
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


__all__ = [
    "MIN_SEGMENT_SHARE",
    "SAME_SHAPE_DISTANCE",
    "MorphTiming",
    "distance_times",
    "keyframe_times",
]
