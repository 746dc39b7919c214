"""The table of export formats, :data:`EXPORT_FORMATS`: the one place a format is declared.

Each :class:`ExportFormat` says how a path selects it, what it supports and which writer writes it.
:func:`format_for_path`, :func:`shapes_core.export.export`, the ``shapemorph batch`` help and the GUI's
export dialog all read this table, so a new format is added here and nowhere else.

The frame range and ping-pong of :func:`~shapes_core.export.export` apply to every format (the frames are
selected before the writer runs), so they are not per-format entries.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from ..errors import ExportError, InvalidInputError
from . import apng, gif, lottie, outlines, png, svg, video, webp
from ._common import ProgressFn, StopFn
from .checked import CheckedExport

SVG_MODES = ("animated", "per-frame", "layered")
_MIB = 1024**2
DEFAULT_SVG_MODE = SVG_MODES[0]

#: ``writer(path, checked, progress, should_stop)``: writes inputs already checked, returns nothing useful.
Writer = Callable[[Path, CheckedExport, ProgressFn, StopFn], object]


@dataclass(frozen=True)
class Footprint:
    """The memory a format's writer needs besides the outlines (:mod:`.memory`), measured on 1080p frames
    (peak RSS against the same export at 64x48, on 2 cores) and rounded up.

    Attributes
    ----------
    fixed : int
        Bytes whatever the frame size: encoder tables (GIF's colour look-up table, 32 MiB, and its palette
        sample of up to 2 megapixels), the codec's own start-up.
    per_pixel : float
        Bytes per pixel of the frame size that the writer has in use at once: the frame drawn, its copies and
        conversions, the frames queued ahead of the encoder, the encoder's buffers.
    per_worker_pixel : float
        Bytes per pixel for each thread of the pool that compresses the frames (PNG sequence, APNG: one a
        core; two frames in flight each).
    held_per_pixel : float
        Bytes per pixel of every frame that stay in memory until the end: 0 where nothing of a frame is kept
        once it is written; WebP's encoder (libwebp's animation encoder) keeps every compressed frame until it
        assembles the file (about 0.05 bytes a pixel for flat-coloured frames; more for photographs).
    """

    fixed: int = 0
    per_pixel: float = 0.0
    per_worker_pixel: float = 0.0
    held_per_pixel: float = 0.0


@dataclass(frozen=True)
class ExportFormat:
    """One output format.

    Attributes
    ----------
    key : str
        What :func:`format_for_path` returns, e.g. ``'gif'``.
    label : str
        Its name for people, e.g. ``'GIF animation'``.
    extensions : tuple of str
        Lower-case suffixes that select it, e.g. ``('.gif',)``; empty for the format a folder selects (an
        existing folder, or a path without extension).
    folder : bool
        It writes a folder of numbered files: the path itself, or the path less its extension when an
        extension selected the format.
    transparency : bool
        A transparent background (``background=None``) stays transparent.
    partial_alpha : bool
        Translucent colours keep their alpha (GIF's transparency is 1-bit; MP4 has none).
    loops : bool
        It stores a number of plays (``loop``).
    fps : bool
        It stores the frame rate (playback speed, or the ``fps`` of an outlines file).
    colours : bool
        It draws the style's colours (the outlines formats store geometry only).
    times : bool
        It stores each frame's morph time.
    max_fps : float or None
        The fastest frame rate it can play, if it has a limit.
    max_fps_reason : str
        Why (for the messages of :mod:`.compat`).
    footprint : Footprint
        The memory its writer needs besides the outlines (:mod:`.memory`). Every writer takes the frames one
        at a time, and GIF and APNG keep only the previous one; only WebP's encoder keeps something of every
        frame.
    svg_mode : str or None
        The ``svg_mode`` that selects it among the formats sharing its extension (None: the only one).
    quality : bool
        It takes a quality setting (``quality``: the video encoders).
    raster : bool
        It writes pixels (so it can show the picture fill, ``painter``); False for SVG and the outlines.
    writer : callable
        ``writer(path, checked, progress, should_stop)`` (:data:`Writer`); it trusts ``checked``.
    """

    key: str
    label: str
    extensions: tuple[str, ...]
    folder: bool
    transparency: bool
    partial_alpha: bool
    loops: bool
    fps: bool
    colours: bool
    times: bool
    writer: Writer
    max_fps: float | None = None
    max_fps_reason: str = ""
    svg_mode: str | None = None
    footprint: Footprint = Footprint()
    quality: bool = False
    raster: bool = True

    @property
    def held_bytes_per_pixel(self) -> float:
        """Bytes per pixel of every frame kept until the end (:attr:`Footprint.held_per_pixel`)."""
        return self.footprint.held_per_pixel

    @property
    def holds_frames(self) -> bool:
        """Whether the encoder keeps something of every frame until the end (:attr:`held_bytes_per_pixel`)."""
        return self.held_bytes_per_pixel > 0

    @property
    def suffix(self) -> str:
        """The extension a path gets for this format (``''`` when a folder selects it)."""
        return self.extensions[0] if self.extensions else ""

    @property
    def by_path(self) -> bool:
        """True when a path alone selects it (with the default ``svg_mode``)."""
        return self.svg_mode in (None, DEFAULT_SVG_MODE)

    def target(self, path: Path) -> Path:
        """What is written for the requested ``path``: a file, or the folder of a sequence."""
        return path.with_suffix("") if self.folder and self.extensions else path


#: Every output format, in the order the export dialog lists them.
EXPORT_FORMATS: tuple[ExportFormat, ...] = (
    ExportFormat(
        "gif",
        "GIF animation",
        (".gif",),
        folder=False,
        transparency=True,
        partial_alpha=False,
        loops=True,
        fps=True,
        colours=True,
        times=False,
        writer=gif.write_checked,
        max_fps=gif.GIF_MAX_FPS,
        max_fps_reason=gif.GIF_FPS_REASON,
        footprint=Footprint(fixed=56 * _MIB, per_pixel=24),
    ),
    ExportFormat(
        "apng",
        "Animated PNG",
        (".apng",),
        folder=False,
        transparency=True,
        partial_alpha=True,
        loops=True,
        fps=True,
        colours=True,
        times=False,
        writer=apng.write_checked_apng,
        footprint=Footprint(per_pixel=8, per_worker_pixel=4),
    ),
    ExportFormat(
        "webp",
        "Animated WebP",
        (".webp",),
        folder=False,
        transparency=True,
        partial_alpha=True,
        loops=True,
        fps=True,
        colours=True,
        times=False,
        writer=webp.write_checked_webp,
        footprint=Footprint(per_pixel=48, held_per_pixel=0.1),
    ),
    ExportFormat(
        "png",
        "PNG sequence",
        (),
        folder=True,
        transparency=True,
        partial_alpha=True,
        loops=False,
        fps=False,
        colours=True,
        times=False,
        writer=png.write_checked,
        footprint=Footprint(per_pixel=16, per_worker_pixel=8),
    ),
    ExportFormat(
        "mp4",
        "MP4 video (H.264)",
        (".mp4",),
        folder=False,
        transparency=False,
        partial_alpha=False,
        loops=False,
        fps=True,
        colours=True,
        times=False,
        writer=video.write_checked_h264,
        quality=True,
        footprint=Footprint(fixed=32 * _MIB, per_pixel=68),
    ),
    ExportFormat(
        "webm",
        "WebM video (VP9)",
        (".webm",),
        folder=False,
        transparency=False,
        partial_alpha=False,
        loops=False,
        fps=True,
        colours=True,
        times=False,
        writer=video.write_checked_webm,
        quality=True,
        footprint=Footprint(fixed=40 * _MIB, per_pixel=150),
    ),
    ExportFormat(
        "svg",
        "SVG (animated)",
        (".svg",),
        folder=False,
        transparency=True,
        partial_alpha=True,
        loops=True,
        fps=True,
        colours=True,
        times=False,
        writer=svg.write_checked_animated,
        raster=False,
        svg_mode="animated",
    ),
    ExportFormat(
        "svg-frames",
        "SVG frames",
        (".svg",),
        folder=True,
        transparency=True,
        partial_alpha=True,
        loops=False,
        fps=False,
        colours=True,
        times=False,
        writer=svg.write_checked_frames,
        raster=False,
        svg_mode="per-frame",
    ),
    ExportFormat(
        "svg-layers",
        "SVG layers",
        (".svg",),
        folder=False,
        transparency=True,
        partial_alpha=True,
        loops=False,
        fps=False,
        colours=True,
        times=False,
        writer=svg.write_checked_layered,
        raster=False,
        svg_mode="layered",
        footprint=Footprint(fixed=_MIB),
    ),
    ExportFormat(
        "lottie",
        "Lottie animation",
        (".lottie",),
        folder=False,
        transparency=True,
        partial_alpha=True,
        loops=True,
        fps=True,
        colours=True,
        times=False,
        writer=lottie.write_checked_lottie,
        raster=False,
        footprint=Footprint(fixed=_MIB),
    ),
    ExportFormat(
        "json",
        "JSON outlines",
        (".json",),
        folder=False,
        transparency=False,
        partial_alpha=False,
        loops=False,
        fps=True,
        colours=False,
        times=True,
        writer=outlines.write_checked_json,
        raster=False,
    ),
    ExportFormat(
        "npz",
        "NPZ outlines (NumPy)",
        (".npz",),
        folder=False,
        transparency=False,
        partial_alpha=False,
        loops=False,
        fps=True,
        colours=False,
        times=True,
        writer=outlines.write_checked_npz,
        raster=False,
    ),
)
_BY_KEY = {f.key: f for f in EXPORT_FORMATS}


def export_format(key: str) -> ExportFormat:
    """The registry entry of format ``key``.

    Raises
    ------
    InvalidInputError
        For a key that is not in :data:`EXPORT_FORMATS`.
    """
    try:
        return _BY_KEY[key]
    except KeyError:
        raise InvalidInputError(f"unknown export format {key!r}; known: {', '.join(_BY_KEY)}") from None


def path_formats() -> tuple[ExportFormat, ...]:
    """The formats a path selects on its own (default ``svg_mode``), in registry order.

    These are what the command line and the export dialog offer.
    """
    return tuple(f for f in EXPORT_FORMATS if f.by_path)


def file_extensions() -> tuple[str, ...]:
    """Every extension that selects a format, in registry order, each once."""
    return tuple(dict.fromkeys(ext for f in EXPORT_FORMATS for ext in f.extensions))


def describe_targets(separator: str = ", ") -> str:
    """The supported targets in words, e.g. ``'.gif, .mp4, ..., or a folder (...) for a PNG sequence'``.

    Parameters
    ----------
    separator : str, optional
        Put between the extensions.
    """
    folders = " or ".join(f"a {f.label}" for f in path_formats() if not f.extensions)
    return f"{separator.join(file_extensions())}, or a folder (a path without extension) for {folders}"


def format_for_path(path: os.PathLike[str] | str, svg_mode: str = "animated") -> str:
    """The output format a path asks for.

    Parameters
    ----------
    path : str or PathLike
        Target. An existing folder, or a path without extension, means a numbered PNG sequence.
    svg_mode : {'animated', 'per-frame', 'layered'}, optional
        For ``.svg``: one animated file, one file per frame, or one file of one layer per frame.

    Returns
    -------
    str
        The ``key`` of an entry of :data:`EXPORT_FORMATS`: ``'gif'``, ``'apng'``, ``'webp'``, ``'png'``,
        ``'mp4'``, ``'webm'``, ``'svg'``, ``'svg-frames'``, ``'svg-layers'``, ``'lottie'``, ``'json'`` or
        ``'npz'``.

    Raises
    ------
    ExportError
        For an unsupported extension (the message lists the supported ones), or an existing folder whose
        name ends in a file format's extension (``out.gif/``).
    InvalidInputError
        For an unknown ``svg_mode``.
    """
    return format_entry_for_path(path, svg_mode).key


def format_entry_for_path(path: os.PathLike[str] | str, svg_mode: str = "animated") -> ExportFormat:
    """:func:`format_for_path`, returning the registry entry itself."""
    if svg_mode not in SVG_MODES:
        raise InvalidInputError(f"svg_mode must be one of {', '.join(map(repr, SVG_MODES))}; got {svg_mode!r}")
    path = Path(path)
    suffix = path.suffix.lower()
    by_extension = [f for f in EXPORT_FORMATS if suffix and suffix in f.extensions]
    if by_extension and path.is_dir():
        # the extension names a file format: writing frames into the folder would not be what was asked
        raise ExportError(
            f"cannot export to {path}: it is an existing folder, but {path.suffix!r} names a file "
            "format; remove the folder or choose another name"
        )
    if path.is_dir() or path.suffix == "":
        candidates = [f for f in EXPORT_FORMATS if not f.extensions]
    else:
        candidates = by_extension
        if not candidates:
            raise ExportError(
                f"cannot export to {path}: unsupported extension {path.suffix!r}; use {describe_targets()}"
            )
    return next(f for f in candidates if f.svg_mode in (None, svg_mode))
