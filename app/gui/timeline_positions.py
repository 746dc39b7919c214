"""Where the fitted morph's frames and keyframes sit on the timeline (frame positions and morph times).

The ruler is linear in frames. With an explicit frame count the frames are evenly spaced in time; with the
default ("auto") count every keyframe is on a frame (:meth:`shapes_core.morph.Morph.default_frame_times`) and
the spacing may change slightly from one keyframe segment to the next, so positions and times are mapped
through the frame times themselves, not by a proportion.
"""

from __future__ import annotations

import numpy as np

from shapes_core import frame_placement


def frame_count(morph, frames: int | None, n_keyframes: int, loop: bool) -> int:
    """Frames in the timeline: ``frames``, or with None (auto) the morph's default count (without a morph:
    what uniform timing gives ``n_keyframes``)."""
    if frames is not None:
        return int(frames)
    default = getattr(morph, "default_frame_count", None)
    if callable(default):
        return int(default())
    uniform = np.arange(max(n_keyframes - (0 if loop else 1), 1) + 1, dtype=float)  # uniform timing's knots
    return frame_placement.default_frame_count(uniform, uniform, loop)


def frame_times(morph, frames: int | None, n_frames: int) -> np.ndarray:
    """The morph times of the timeline's frames (see the module docstring)."""
    if frames is None and hasattr(morph, "default_frame_times"):
        return np.asarray(morph.default_frame_times(), float)
    return np.asarray(morph.frame_times(n_frames), float)


def _timeline(morph, times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Frame positions and their times, with a loop's wrap as one more position."""
    if morph.settings.loop:
        times = np.append(times, morph.t_end)
    return np.arange(len(times), dtype=float), times


def keyframe_positions(morph, times: np.ndarray) -> list[float]:
    """The keyframes' positions in (fractional) frames, for frames at ``times``."""
    positions, at = _timeline(morph, times)
    key_times = np.asarray(morph.times, float)
    key_times = key_times[:-1] if morph.settings.loop else key_times
    if at[-1] <= at[0]:
        return [0.0] * len(key_times)
    return list(np.interp(key_times, at, positions))


def time_at(morph, times: np.ndarray, position: float) -> float:
    """The morph time at a (fractional) position: the inverse of :func:`keyframe_positions`."""
    positions, at = _timeline(morph, times)
    return float(np.interp(position, positions, at))
