"""Animated PNG (APNG) and animated WebP with Pillow: true alpha, millisecond timing, a loop count.

Both keep full-colour frames (no palette, unlike GIF) and their alpha channel, so antialiased edges stay
smooth against any page. WebP is written lossless (silhouettes have flat colours: lossless is small and
exact). Pillow's encoders take the frames all at once, so every rendered frame is kept until the file is
written (the memory estimate counts them: :attr:`~.registry.ExportFormat.held_bytes_per_pixel`).
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import numpy as np
from PIL import Image

from ._atomic import export_file
from ._common import ProgressFn, StopFn, report
from .checked import CheckedExport


def frame_durations_ms(n_frames: int, fps: float) -> list[int]:
    """Per-frame delays in whole milliseconds whose running total tracks ``k / fps`` (no drift)."""
    ends = np.round(1000.0 * np.arange(1, n_frames + 1) / fps).astype(int)
    return np.diff(np.concatenate([[0], ends])).tolist()


def _frames(checked: CheckedExport, progress: ProgressFn, should_stop: StopFn) -> Iterator[Image.Image]:
    opaque = checked.style.background is not None and checked.style.background[3] == 255
    n = checked.outlines.shape[0]
    for k, frame in enumerate(checked.frames(should_stop)):
        report(progress, 0.9 * (k + 1) / n)
        yield Image.fromarray(frame[..., :3] if opaque else frame)


def _write(path: Path, checked: CheckedExport, fmt: str, options: dict, progress, should_stop) -> Path:
    # Pillow's APNG writer needs the frames as a list (it reads them twice), and its WebP writer makes one
    first, *rest = _frames(checked, progress, should_stop)
    durations = frame_durations_ms(checked.outlines.shape[0], checked.fps)
    with export_file(path, should_stop) as tmp:
        first.save(tmp, format=fmt, save_all=True, append_images=rest, duration=durations, **options)
        report(progress, 1.0)
    return path


def write_checked_apng(
    path: Path, checked: CheckedExport, progress: ProgressFn = None, should_stop: StopFn = None
) -> Path:
    """An animated PNG of inputs already checked: each frame replaces the last (no blending), ``loop`` plays."""
    options = {"loop": checked.loop, "disposal": 0, "blend": 0, "default_image": False}
    return _write(path, checked, "PNG", options, progress, should_stop)


def write_checked_webp(
    path: Path, checked: CheckedExport, progress: ProgressFn = None, should_stop: StopFn = None
) -> Path:
    """A lossless animated WebP of inputs already checked, ``loop`` plays (0 = forever)."""
    options = {"loop": checked.loop, "lossless": True, "quality": 80, "method": 4}
    return _write(path, checked, "WEBP", options, progress, should_stop)


__all__ = ["frame_durations_ms", "write_checked_apng", "write_checked_webp"]
