"""The memory an export needs, estimated before it starts, against :attr:`shapes_core.limits.Limits.export_bytes`.

Every export streams: the outlines are computed in chunks as the writer reads them (:mod:`.stream`: one chunk of
:data:`~.stream.CHUNK` frames in use, a few copies of it while it is computed and placed, and at most
:data:`~.stream.KEEP_BYTES` of chunks kept for a second read), and the frames are drawn and written one at a
time. What grows with the frame count is a few numbers a frame (times, weights, the crossing and outside
reports) and what a format's encoder keeps of every frame (WebP's compressed frames); the rest is its working
set, which grows with the frame size (:class:`~.registry.Footprint`: the frames in flight, the encoder's
buffers and tables, measured).

An export over the limit is refused with one line that says what to lower, before any work is done.
"""

from __future__ import annotations

import os

from ..errors import ExportError
from ..limits import DEFAULT_LIMITS
from .registry import ExportFormat
from .stream import CHUNK, KEEP_BYTES

#: copies of a chunk's outlines alive while it is computed and placed (the morph's shape-space points and
#: curves, the placed outlines with their detail, the output-pixel copy, the crossing check's)
CHUNK_COPIES = 6
#: bytes a frame of bookkeeping (frame times and their ping-pong copy, keyframe weights, indices, the crossing
#: and outside reports)
PER_FRAME_BYTES = 96


def outline_memory(n_frames: int, n_points: int) -> int:
    """Estimated peak bytes of the outlines of an export of ``n_frames`` frames of ``n_points`` points: a chunk
    in use, the chunks kept, the per-frame numbers (independent of the frame count but for those)."""
    frame = n_points * 2 * 8
    chunk = min(CHUNK, n_frames) * frame
    kept = min(KEEP_BYTES, n_frames * frame)
    return CHUNK_COPIES * chunk + kept + PER_FRAME_BYTES * n_frames


def export_memory(fmt: ExportFormat, n_frames: int, size: tuple[int, int], n_points: int) -> int:
    """Estimated peak bytes of exporting ``n_frames`` frames of ``size`` with ``n_points`` points each.

    Parameters
    ----------
    fmt : ExportFormat
        The format (from :func:`~.registry.format_entry_for_path`).
    n_frames : int
        Frames written (ping-pong included).
    size : tuple of int
        ``(width, height)`` in pixels.
    n_points : int
        Points per frame outline.

    Returns
    -------
    int
        :func:`outline_memory` plus the format's :class:`~.registry.Footprint` at this frame size (its pool
        one thread a core) and what it holds of every frame.
    """
    width, height = size
    pixels = width * height
    use = fmt.footprint
    workers = os.cpu_count() or 1
    working = use.fixed + pixels * (use.per_pixel + workers * use.per_worker_pixel)
    held = use.held_per_pixel * n_frames * pixels
    return int(outline_memory(n_frames, n_points) + working + held)


def check_export_memory(
    fmt: ExportFormat, n_frames: int, size: tuple[int, int], n_points: int, limit: int = DEFAULT_LIMITS.export_bytes
) -> None:
    """Refuse an export whose :func:`export_memory` exceeds ``limit`` bytes (:class:`ExportError`, one line)."""
    need = export_memory(fmt, n_frames, size, n_points)
    if need <= limit:
        return
    width, height = size
    if fmt.colours:
        what, advice = f"{n_frames} frames of {width}x{height}", "lower the frame count or the frame size"
    else:
        what, advice = f"{n_frames} frames of {n_points} points", "lower the frame count"
    if fmt.holds_frames:
        advice += ", or export PNG frames or MP4, which keep nothing of a frame once it is written"
    elif fmt.colours:
        advice = "lower the frame size"
    raise ExportError(
        f"this {fmt.label} would need about {need / 1024**3:.1f} GiB of memory ({what}); the limit is "
        f"{limit / 1024**3:g} GiB: {advice}"
    )


__all__ = ["CHUNK_COPIES", "PER_FRAME_BYTES", "check_export_memory", "export_memory", "outline_memory"]
