"""Where the frames of a morph go in time by default: a frame on every keyframe, and equal frame counts for
equal segments.

The keyframe times and the ends of their holds (the *knots*) split the timeline into spans. The default frame
count gives a mean keyframe segment :data:`FRAMES_PER_SEGMENT` frame steps (holds count in proportion to
their duration); the steps are shared out among the spans in proportion to their durations (largest
remainders, at least one each) and spaced evenly within each span. With uniform timing every span gets the
same count and the frames are evenly spaced; with distance or explicit timing the step changes from one span
to the next by about one part in :data:`FRAMES_PER_SEGMENT`, while no keyframe falls between two frames.
"""

from __future__ import annotations

import numpy as np

#: frame steps per (mean) keyframe segment of the default frame count
FRAMES_PER_SEGMENT = 40


def knots(key_times: np.ndarray, holds: np.ndarray, t_start: float, t_end: float) -> np.ndarray:
    """The keyframe times (with a loop's wrap), the ends of the holds and the end, increasing and distinct.

    Parameters
    ----------
    key_times : ndarray of shape (n,) or (n + 1,)
        User times of the keyframes (a loop: and of the return to the first).
    holds : ndarray of shape (n,)
        Hold durations (the hold of keyframe k ends at ``key_times[k] + holds[k]``).
    t_start, t_end : float
    """
    n = holds.size
    points = np.unique(np.concatenate([key_times, key_times[:n] + holds, [t_start, t_end]]))
    points = points[(points >= t_start) & (points <= t_end)]
    keep = np.append(np.diff(points) > 1e-9 * max(1.0, t_end - t_start), True)
    return points[keep]


def default_frame_count(path_times: np.ndarray, knot_times: np.ndarray, loop: bool) -> int:
    """:data:`FRAMES_PER_SEGMENT` steps per mean moving segment over the whole duration (holds included):
    ``40 (n - 1) + 1`` frames for n uniformly timed keyframes, ``40 n`` for a loop.

    Parameters
    ----------
    path_times : ndarray
        Keyframe times of the moving path (holds taken out), with a loop's wrap.
    knot_times : ndarray
        :func:`knots` (their span is the whole duration).
    loop : bool
    """
    moving = (path_times[-1] - path_times[0]) / max(len(path_times) - 1, 1)
    duration = knot_times[-1] - knot_times[0]
    steps = int(round(FRAMES_PER_SEGMENT * duration / moving)) if moving > 0 else 1
    steps = max(steps, knot_times.size - 1, 1)  # at least one step per span
    return steps if loop else steps + 1


def frames_on_knots(knot_times: np.ndarray, n_frames: int, loop: bool) -> np.ndarray:
    """``n_frames`` times with a frame on every knot (see the module docstring); a loop leaves out the end.

    Needs at least one step per span (:func:`default_frame_count` ensures it).
    """
    steps = n_frames if loop else n_frames - 1
    spans = np.diff(knot_times)
    if spans.size == 0 or steps < spans.size:
        return np.linspace(knot_times[0], knot_times[-1], n_frames + (1 if loop else 0))[:n_frames]
    share = spans / spans.sum() * steps
    counts = np.maximum(np.floor(share).astype(int), 1)
    while counts.sum() > steps:  # the minimum of one step per span overshot: take from the largest
        counts[np.argmax(counts - share)] -= 1
    order = np.argsort(-(share - counts), kind="stable")
    counts[order[: steps - counts.sum()]] += 1
    span_of = np.repeat(np.arange(spans.size), counts)
    within = np.concatenate([np.arange(c) / c for c in counts])
    times = np.append(knot_times[span_of] + spans[span_of] * within, knot_times[-1])
    return times[:n_frames]


__all__ = ["FRAMES_PER_SEGMENT", "default_frame_count", "frames_on_knots", "knots"]
