"""Helpers the writers share: progress and cancel checks, frame file names, millisecond frame delays (APNG and
WebP), an opaque background (the formats without transparency)."""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator
from typing import TYPE_CHECKING

import numpy as np

from .. import cancel
from ..cancel import ProgressFn, StopFn
from ..render.style import RenderStyle

if TYPE_CHECKING:
    from .checked import CheckedExport

__all__ = [
    "ProgressFn",
    "StopFn",
    "check_stop",
    "frame_durations_ms",
    "frame_names",
    "opaque_frames",
    "opaque_style",
    "report",
]


def check_stop(should_stop: StopFn) -> None:
    """:func:`shapes_core.cancel.check_stop` with the exporters' message."""
    cancel.check_stop(should_stop, "export cancelled")


def report(progress: ProgressFn, fraction: float) -> None:
    """Call ``progress`` with ``fraction`` clipped to [0, 1] (nothing when there is no callback)."""
    if progress is not None:
        progress(float(min(max(fraction, 0.0), 1.0)))


def frame_names(count: int, ext: str) -> list[str]:
    """``frame-0001.<ext>`` ... (at least 4 digits, more when there are 10000 frames or more)."""
    digits = max(4, len(str(count)))
    return [f"frame-{k:0{digits}d}.{ext}" for k in range(1, count + 1)]


def frame_durations_ms(n_frames: int, fps: float) -> list[int]:
    """Per-frame delays in whole milliseconds whose running total tracks ``k / fps`` (no drift).

    Parameters
    ----------
    n_frames : int
        Number of frames.
    fps : float
        Frames per second (> 0).

    Returns
    -------
    list of int
        ``n_frames`` delays; the first ``k`` of them add up to ``round(1000 k / fps)``.
    """
    ends = np.round(1000.0 * np.arange(1, n_frames + 1) / fps).astype(int)
    return np.diff(np.concatenate([[0], ends])).tolist()


def opaque_style(style: RenderStyle) -> RenderStyle:
    """The style with its background composited over white (for formats without transparency)."""
    if style.background is not None and style.background[3] == 255:
        return style
    r, g, b, a = style.background if style.background is not None else (255, 255, 255, 0)
    r, g, b = (round(c * a / 255 + 255 * (1 - a / 255)) for c in (r, g, b))
    return dataclasses.replace(style, background=(r, g, b, 255))


def opaque_frames(checked: CheckedExport, should_stop: StopFn = None, step: int = 1) -> Iterator[np.ndarray]:
    """``checked.frames`` for a format without transparency: rendered over the style's background made opaque
    (:func:`opaque_style`); a painter's frames are composited over it."""
    style = opaque_style(checked.style)
    assert style.background is not None
    background = np.asarray(style.background[:3], np.float32)
    for frame in dataclasses.replace(checked, style=style).frames(should_stop, step):
        if checked.painter is not None and frame[..., 3].min() < 255:
            alpha = frame[..., 3:].astype(np.float32) / 255.0
            rgb = frame[..., :3] * alpha + background * (1 - alpha)
            frame = np.concatenate([np.rint(rgb).astype(np.uint8), np.full_like(frame[..., 3:], 255)], axis=-1)
        yield frame
