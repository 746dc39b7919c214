"""The memory an export needs, estimated before it starts, against :attr:`shapes_core.limits.Limits.export_bytes`.

A morph's frames are computed as outlines (``F x P`` points, float64, held a few times over: the morph's
frames, their output-pixel copy, the checked copy), and rendered one at a time; a format that
:attr:`~.registry.ExportFormat.holds_frames` keeps something of every frame until the end (GIF: Pillow's encoder
keeps each frame's palette image, one byte a pixel, to write the frames as differences), plus its palette
sample (:data:`~.gif.PALETTE_SAMPLE_PIXELS` rendered pixels).
An export over the limit is refused with one line that says what to lower, before any work is done.
"""

from __future__ import annotations

from ..errors import ExportError
from ..limits import DEFAULT_LIMITS
from .registry import ExportFormat

#: copies of the frames' outlines alive at the peak (morph frames, output pixels, checked export input)
OUTLINE_COPIES = 3
#: bytes of the rendered frames a held format samples first (GIF's palette: about 2 Mpixel of RGBA)
HELD_SAMPLE_BYTES = 4 * 2_000_000
#: frame buffers of a format that renders one frame at a time (RGBA frame, its encoder's copies)
STREAMED_BUFFERS = 4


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
    """
    width, height = size
    outlines = OUTLINE_COPIES * n_frames * n_points * 2 * 8
    if not fmt.colours:  # outlines only: no pixels
        return outlines
    if fmt.holds_frames:
        sample = HELD_SAMPLE_BYTES + 4 * width * height  # at least one whole frame is sampled
        held = fmt.held_bytes_per_pixel * n_frames * width * height
        return outlines + sample + held + STREAMED_BUFFERS * 4 * width * height
    return outlines + STREAMED_BUFFERS * 4 * width * height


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
        advice += ", or export PNG frames or MP4, which are written one frame at a time"
    raise ExportError(
        f"this {fmt.label} would need about {need / 1024**3:.1f} GiB of memory ({what}); the limit is "
        f"{limit / 1024**3:g} GiB: {advice}"
    )


__all__ = ["check_export_memory", "export_memory"]
