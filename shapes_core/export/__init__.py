"""Morph outlines -> files: GIF, animated PNG, animated WebP, PNG sequence, MP4 (H.264), WebM (VP9), SVG
(animated, one file per frame, or one layer per frame), Lottie (dotLottie), JSON / NPZ outlines.

The formats are declared once, in :data:`EXPORT_FORMATS` (:mod:`.registry`); :func:`export` picks one from
the path, checks its arguments once (:mod:`.checked`) and its memory (:mod:`.memory`), and calls that format's
writer, which trusts them. The public ``write_*`` functions check their own arguments and call the same
writers.

Modules: :mod:`.dispatch` (:func:`export`), :mod:`.registry` (the format table, :func:`format_for_path`),
:mod:`.compat` (what a format can hold of what the options ask for: the one place that decides it),
:mod:`.checked` (argument checks, :class:`CheckedExport`), :mod:`.stream` (the outlines, computed in chunks as
the writer reads them: :class:`FrameOutlines`), :mod:`.memory` (the memory an export needs), one module per
format (:mod:`.gif` with :mod:`.gif_palette` and :mod:`.gif_stream`, :mod:`.apng`, :mod:`.webp`, :mod:`.png`,
:mod:`.video` for MP4 and WebM, :mod:`.svg`, :mod:`.lottie`, :mod:`.outlines`), :mod:`.prefetch` (frames
rendered ahead of the encoder), and the helpers they share (:mod:`._common`, :mod:`._atomic`).

Every writer streams: it reads the outlines one frame at a time (computed in chunks when they are a
:class:`FrameOutlines`), draws and writes each, and keeps nothing of it but what the format needs of the previous
frame, so the memory does not grow with the frame count (WebP aside: libwebp keeps the compressed frames).

Every writer is **atomic** (through :mod:`shapes_core.atomic`): it writes a temporary file (or folder) next
to the target, named ``.<target name>.<random>.part...``, and moves it into place with :func:`os.replace` only
when everything succeeded. On any error, or when ``should_stop()`` asks to cancel
(:class:`~shapes_core.errors.Cancelled`), the temporary is removed, nothing partial is left and an existing
target is untouched. Operating-system and codec failures become :class:`~shapes_core.errors.ExportError` with a
message naming the path.

Frames play at a constant ``fps``; frame ``k`` is shown from ``k / fps`` to ``(k + 1) / fps``, so ``F``
frames last ``F / fps`` seconds in every format.

Input
-----
``outlines`` is a float array of shape ``(F, N, 2)``, or a :class:`FrameOutlines` of that shape: F frames, each
a closed polygon of N points (same count and order in every frame) in output-pixel coordinates (``x`` right,
``y`` down, pixel ``(row i, column j)`` covering ``[j, j + 1] x [i, i + 1]``, so the frame spans
``[0, W] x [0, H]``; see :mod:`shapes_core.render.frames`).
That is SVG's own convention, so the SVG exports use ``viewBox="0 0 W H"`` and overlay the raster exports
exactly, and the JSON/NPZ coordinates are those of :mod:`shapes_core.contours`.
"""

from __future__ import annotations

from .checked import CheckedExport
from .dispatch import export
from .gif import GIF_MAX_FPS, gif_durations, write_gif
from .lottie import write_lottie
from .memory import check_export_memory, export_memory
from .outlines import load_outlines, write_outlines_json, write_outlines_npz
from .png import write_png_sequence
from .registry import (
    EXPORT_FORMATS,
    ExportFormat,
    describe_targets,
    export_format,
    file_extensions,
    format_entry_for_path,
    format_for_path,
    path_formats,
)
from .stream import FrameOutlines
from .svg import write_svg, write_svg_frames, write_svg_layers
from .video import write_mp4

__all__ = [
    "EXPORT_FORMATS",
    "GIF_MAX_FPS",
    "CheckedExport",
    "ExportFormat",
    "FrameOutlines",
    "check_export_memory",
    "describe_targets",
    "export",
    "export_memory",
    "export_format",
    "file_extensions",
    "format_entry_for_path",
    "format_for_path",
    "gif_durations",
    "load_outlines",
    "path_formats",
    "write_gif",
    "write_lottie",
    "write_mp4",
    "write_outlines_json",
    "write_outlines_npz",
    "write_png_sequence",
    "write_svg",
    "write_svg_frames",
    "write_svg_layers",
]
