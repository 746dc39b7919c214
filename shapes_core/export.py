"""Morph outlines -> files: PNG sequence, GIF, MP4, SVG, JSON / NPZ outlines.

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
``outlines`` is a float array of shape ``(F, N, 2)``: F frames, each a closed polygon of N points (same
count and order in every frame) in output-pixel coordinates (``x`` right, ``y`` down, pixel ``(row i, column
j)`` covering ``[j, j + 1] x [i, i + 1]``, so the frame spans ``[0, W] x [0, H]``; see :mod:`shapes_core.render`).
That is SVG's own convention, so the SVG exports use ``viewBox="0 0 W H"`` and overlay the raster exports
exactly, and the JSON/NPZ coordinates are those of :mod:`shapes_core.contours`.
"""

from __future__ import annotations

import contextlib
import os
import dataclasses
import json
import xml.etree.ElementTree as ET
from collections.abc import Callable, Iterator
from pathlib import Path

import cv2
import numpy as np
from PIL import Image

from .atomic import atomic_dir, atomic_file
from .errors import Cancelled, ExportError, InvalidInputError, ShapeMorphError
from .render import RenderStyle, color_to_hex, iter_frames, validate_outlines, validate_size, validate_style

__all__ = [
    "FORMATS",
    "export",
    "format_for_path",
    "gif_durations",
    "load_outlines",
    "write_gif",
    "write_mp4",
    "write_outlines_json",
    "write_outlines_npz",
    "write_png_sequence",
    "write_svg",
    "write_svg_frames",
]

#: Output formats by file extension; a path without extension (or an existing folder) is a PNG sequence.
FORMATS = {".gif": "gif", ".mp4": "mp4", ".svg": "svg", ".json": "json", ".npz": "npz"}
_SUPPORTED = ".gif, .mp4, .svg, .json, .npz, or a folder (a path without extension) for a PNG sequence"

#: GIF delays are in 1/100 s and browsers slow down delays under 20 ms, so GIF cannot go faster than this.
GIF_MAX_FPS = 50.0

#: MP4 codecs found not to open in this process (probed once: 'avc1' is tried first, then 'mp4v').
_mp4_codec_failed: set[str] = set()

ProgressFn = Callable[[float], None] | None
StopFn = Callable[[], bool] | None


# ---------------------------------------------------------------------------------------------- helpers
def _check_stop(should_stop: StopFn) -> None:
    if should_stop is not None and should_stop():
        raise Cancelled("export cancelled")


def _report(progress: ProgressFn, fraction: float) -> None:
    if progress is not None:
        progress(float(min(max(fraction, 0.0), 1.0)))


def _scaled(progress: ProgressFn, lo: float, hi: float) -> ProgressFn:
    """A progress callback mapping [0, 1] onto [lo, hi] of ``progress``."""
    if progress is None:
        return None
    return lambda f: progress(lo + (hi - lo) * f)


def _fail(path: Path, exc: BaseException) -> ExportError:
    reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
    return ExportError(f"cannot write {path}: {reason}")


@contextlib.contextmanager
def _atomic_file(path: Path, should_stop: StopFn = None) -> Iterator[Path]:
    """:func:`shapes_core.atomic.atomic_file`, with ``OSError`` and ``cv2.error`` as :class:`ExportError`.

    The temporary keeps the target's suffix (OpenCV picks the container from it); ``should_stop`` is polled
    once more before the commit.
    """
    try:
        with atomic_file(path, should_stop=should_stop) as tmp:
            yield tmp
    except (OSError, cv2.error) as exc:
        raise _fail(Path(path), exc) from exc


@contextlib.contextmanager
def _atomic_dir(path: Path, pattern: str, should_stop: StopFn = None) -> Iterator[Path]:
    """:func:`shapes_core.atomic.atomic_dir` replacing the files matching ``pattern``, errors as ExportError.

    A new ``path`` is created by renaming the temporary folder. When ``path`` is an existing folder, its
    files whose names match ``pattern`` (frames of an earlier export) are swapped for the new ones; other
    files are left alone, and the old frames are restored if the swap fails.
    """
    try:
        with atomic_dir(path, replace=pattern, should_stop=should_stop) as tmp:
            yield tmp
    except (OSError, cv2.error) as exc:
        raise _fail(Path(path), exc) from exc


def _frame_names(count: int, ext: str) -> list[str]:
    """``frame-0001.<ext>`` ... (at least 4 digits, more when there are 10000 frames or more)."""
    digits = max(4, len(str(count)))
    return [f"frame-{k:0{digits}d}.{ext}" for k in range(1, count + 1)]


def _validate_fps(fps) -> float:
    if isinstance(fps, bool) or not isinstance(fps, (int, float, np.number)) or not (np.isfinite(fps) and fps > 0):
        raise InvalidInputError(f"fps must be a finite number > 0; got {fps!r}")
    return float(fps)


def _validate_loop(loop) -> int:
    if isinstance(loop, bool) or not isinstance(loop, (int, np.integer)) or loop < 0:
        raise InvalidInputError(f"loop must be an integer >= 0 (0 = forever); got {loop!r}")
    return int(loop)


def _validate_times(times, n_frames: int, fps: float) -> np.ndarray:
    if times is None:
        return np.arange(n_frames) / fps
    arr = np.asarray(times, dtype=float)
    if arr.shape != (n_frames,) or not np.all(np.isfinite(arr)):
        raise InvalidInputError(f"times must be {n_frames} finite numbers (one per frame); got shape {arr.shape}")
    return arr


def _opaque_style(style: RenderStyle) -> RenderStyle:
    """The style with its background composited over white (for formats without transparency)."""
    if style.background is not None and style.background[3] == 255:
        return style
    r, g, b, a = style.background if style.background is not None else (255, 255, 255, 0)
    mix = [round(c * a / 255 + 255 * (1 - a / 255)) for c in (r, g, b)]
    return dataclasses.replace(style, background=(*mix, 255))


# ---------------------------------------------------------------------------------------------- formats
def format_for_path(path, svg_mode: str = "animated") -> str:
    """The output format a path asks for.

    Parameters
    ----------
    path : str or PathLike
        Target. An existing folder, or a path without extension, means a numbered PNG sequence.
    svg_mode : {'animated', 'per-frame'}, optional
        For ``.svg``: one animated file, or one file per frame.

    Returns
    -------
    str
        One of ``'png'``, ``'gif'``, ``'mp4'``, ``'svg'``, ``'svg-frames'``, ``'json'``, ``'npz'``.

    Raises
    ------
    ExportError
        For an unsupported extension (the message lists the supported ones).
    InvalidInputError
        For an unknown ``svg_mode``.
    """
    if svg_mode not in ("animated", "per-frame"):
        raise InvalidInputError(f"svg_mode must be 'animated' or 'per-frame'; got {svg_mode!r}")
    path = Path(path)
    if path.is_dir() or path.suffix == "":
        return "png"
    fmt = FORMATS.get(path.suffix.lower())
    if fmt is None:
        raise ExportError(f"cannot export to {path}: unsupported extension {path.suffix!r}; use {_SUPPORTED}")
    if fmt == "svg" and svg_mode == "per-frame":
        return "svg-frames"
    return fmt


def export(
    path,
    outlines,
    *,
    times=None,
    size,
    fps: float = 24.0,
    style: RenderStyle = RenderStyle(),
    loop: int = 0,
    ping_pong: bool = False,
    frames: tuple[int, int] | None = None,
    svg_mode: str = "animated",
    progress: ProgressFn = None,
    should_stop: StopFn = None,
) -> Path:
    """Export a morph, in the format the path's extension picks.

    Parameters
    ----------
    path : str or PathLike
        ``.gif``, ``.mp4``, ``.svg``, ``.json``, ``.npz``, or a folder (an existing one, or a path without
        extension) for a PNG sequence ``frame-0001.png``, ... With ``svg_mode='per-frame'``, ``x.svg`` writes
        the folder ``x`` with ``frame-0001.svg``, ...
    outlines : array_like of shape (F, N, 2)
        One closed polygon per frame, output-pixel coordinates.
    times : array_like of shape (F,), optional
        Morph time of each frame, stored by JSON/NPZ. Default ``arange(F) / fps``.
    size : tuple of int
        Output ``(W, H)`` in pixels.
    fps : float, optional
        Frames per second. Default 24.
    style : RenderStyle, optional
        Colours, outline, background (None = transparent where the format allows it).
    loop : int, optional
        Number of times the animation plays, 0 = forever (GIF and animated SVG). Default 0.
    ping_pong : bool, optional
        Append the frames in reverse without repeating the ends (0 1 2 3 -> 0 1 2 3 2 1), so that a loop goes
        back and forth. Applied after ``frames``.
    frames : tuple of int, optional
        ``(start, stop)``: export frames ``start <= k < stop`` only (Python slice convention).
    svg_mode : {'animated', 'per-frame'}, optional
        One SMIL-animated SVG, or a folder of one SVG per frame.
    progress : callable (float) -> None, optional
        Called with the fraction done.
    should_stop : callable () -> bool, optional
        Polled during the export; returning True raises :class:`Cancelled` and leaves nothing behind.

    Returns
    -------
    pathlib.Path
        What was written (a file, or the folder of a sequence).

    Raises
    ------
    InvalidInputError
        On bad arguments.
    ExportError
        On an unsupported extension or a failed write (an existing target is then left untouched).
    Cancelled
        When ``should_stop()`` returns True.
    """
    fmt = format_for_path(path, svg_mode)
    path = Path(path)
    arr = validate_outlines(outlines)
    fps = _validate_fps(fps)
    size = validate_size(size)
    style = validate_style(style)
    loop = _validate_loop(loop)
    all_times = _validate_times(times, arr.shape[0], fps)
    if frames is not None:
        try:
            start, stop = (int(v) for v in frames)
        except (TypeError, ValueError):
            raise InvalidInputError(f"frames must be (start, stop); got {frames!r}") from None
        if not 0 <= start < stop <= arr.shape[0]:
            raise InvalidInputError(
                f"frames must satisfy 0 <= start < stop <= {arr.shape[0]} (the frame count); got {frames!r}"
            )
        arr, all_times = arr[start:stop], all_times[start:stop]
    if ping_pong and arr.shape[0] > 2:
        arr = np.concatenate([arr, arr[-2:0:-1]])
        all_times = np.concatenate([all_times, all_times[-2:0:-1]])
    common = dict(progress=progress, should_stop=should_stop)
    if fmt == "png":
        write_png_sequence(path, arr, size, style, **common)
    elif fmt == "gif":
        write_gif(path, arr, size, fps, style, loop, **common)
    elif fmt == "mp4":
        write_mp4(path, arr, size, fps, style, **common)
    elif fmt == "svg":
        write_svg(path, arr, size, fps, style, loop, **common)
    elif fmt == "svg-frames":
        path = path.with_suffix("")
        write_svg_frames(path, arr, size, style, **common)
    elif fmt == "json":
        write_outlines_json(path, arr, size, fps, all_times, **common)
    else:
        write_outlines_npz(path, arr, size, fps, all_times, **common)
    return path


# ---------------------------------------------------------------------------------------------- PNG
def write_png_sequence(
    folder, outlines, size, style: RenderStyle = RenderStyle(), progress: ProgressFn = None, should_stop: StopFn = None
) -> list[Path]:
    """Write one PNG per frame, ``frame-0001.png``, ..., into a folder (atomically).

    Frames are RGB when the background is opaque and RGBA otherwise. If ``folder`` exists, its earlier
    ``frame-*.png`` files are replaced by the new ones on success and other files are left alone.

    Parameters
    ----------
    folder : str or PathLike
        Target folder (created).
    outlines : array_like of shape (F, N, 2)
        One closed polygon per frame.
    size : tuple of int
        ``(W, H)``.
    style : RenderStyle, optional
    progress : callable (float) -> None, optional
    should_stop : callable () -> bool, optional
        Polled before every frame; True raises :class:`Cancelled`.

    Returns
    -------
    list of pathlib.Path
        The F files written.
    """
    folder = Path(folder)
    arr = validate_outlines(outlines)
    size = validate_size(size)
    style = validate_style(style)
    names = _frame_names(arr.shape[0], "png")
    opaque = style.background is not None and style.background[3] == 255
    with _atomic_dir(folder, r"frame-\d+\.png", should_stop) as tmp:
        for k, frame in enumerate(iter_frames(arr, size, style, should_stop)):
            Image.fromarray(frame[..., :3] if opaque else frame).save(tmp / names[k], format="PNG")
            _report(progress, (k + 1) / len(names))
    return [folder / n for n in names]


# ---------------------------------------------------------------------------------------------- GIF
def gif_durations(n_frames: int, fps: float) -> list[int]:
    """Per-frame GIF delays in milliseconds (multiples of 10) whose running total tracks ``k / fps``.

    GIF stores delays in hundredths of a second. Frame ``k`` ends at ``round(100 (k + 1) / fps)`` cs, so the
    rounding is spread over the frames and never accumulates: at 24 fps the delays are 40, 40, 40, 50, ...
    (4.17 cs on average) and ``n`` frames last ``n / fps`` seconds to within 5 ms.

    Parameters
    ----------
    n_frames : int
        Number of frames F.
    fps : float
        Frames per second, at most ``GIF_MAX_FPS`` (50).

    Returns
    -------
    list of int
        F delays in ms.
    """
    fps = _validate_fps(fps)
    if fps > GIF_MAX_FPS:
        raise InvalidInputError(
            f"GIF cannot play at {fps:g} fps: its delays are in 1/100 s and browsers slow down delays under "
            f"20 ms; use fps <= {GIF_MAX_FPS:g}, or MP4"
        )
    ends = np.floor(100.0 * np.arange(1, n_frames + 1) / fps + 0.5).astype(np.int64)
    return (np.diff(ends, prepend=0) * 10).tolist()


def _pack(rgb: np.ndarray) -> np.ndarray:
    rgb = rgb.astype(np.uint32)
    return (rgb[..., 0] << 16) | (rgb[..., 1] << 8) | rgb[..., 2]


def _unpack(packed: np.ndarray) -> np.ndarray:
    return np.stack([(packed >> 16) & 255, (packed >> 8) & 255, packed & 255], axis=-1).astype(np.uint8)


def _gif_palette(sample: np.ndarray, max_colours: int) -> np.ndarray:
    """An adaptive palette of at most ``max_colours`` for opaque pixels ``sample`` of shape (M, 3) uint8.

    When the frames hold few enough distinct colours the palette is exact. Otherwise it keeps the 16 most
    frequent colours exactly (the flat fill, outline and background) and adds a median-cut palette of the
    rest (the antialiased blends), so flat areas never change colour.
    """
    uniq, counts = np.unique(_pack(sample), return_counts=True)
    if len(uniq) <= max_colours:
        return _unpack(uniq)
    keys = uniq[np.argsort(counts)[::-1][:16]]
    side = int(np.ceil(np.sqrt(len(sample))))
    img = np.zeros((side * side, 3), np.uint8)
    img[: len(sample)] = sample
    img[len(sample) :] = sample[0]
    quant = Image.fromarray(img.reshape(side, side, 3)).quantize(
        colors=max_colours - len(keys), method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE
    )
    used = sorted(c for _, c in quant.getcolors(max_colours))
    blends = np.asarray(quant.getpalette()[: 3 * (max(used) + 1)], np.uint8).reshape(-1, 3)[used]
    packed = np.concatenate([keys, _pack(blends)])
    _, first = np.unique(packed, return_index=True)
    return _unpack(packed[np.sort(first)])


def _nearest_colours(colours: np.ndarray, palette: np.ndarray) -> np.ndarray:
    """Index of the nearest palette colour (Euclidean RGB) for each of ``colours`` (M, 3); no dither."""
    colours = colours.astype(np.int32)
    pal = palette.astype(np.int32)
    best = np.empty(len(colours), np.int64)
    for lo in range(0, len(colours), 4096):  # bounded memory: chunks of colours
        d = np.sum((colours[lo : lo + 4096, None, :] - pal[None, :, :]) ** 2, axis=-1)
        best[lo : lo + 4096] = np.argmin(d, axis=1)
    return best


class _PaletteIndex:
    """Maps packed RGB pixels to ``offset +`` the index of their nearest palette colour.

    Each distinct colour is matched once, the first time it appears, and remembered in a table over all
    2**24 colours (32 MiB), so later frames cost one table look-up per pixel.
    """

    def __init__(self, palette: np.ndarray, offset: int = 0):
        self._palette = palette
        self._offset = offset
        self._table = np.full(1 << 24, -1, np.int16)

    def __call__(self, packed: np.ndarray) -> np.ndarray:
        index = self._table[packed]
        missing = index < 0
        if missing.any():
            new = np.unique(packed[missing])
            self._table[new] = _nearest_colours(_unpack(new), self._palette) + self._offset
            index = self._table[packed]
        return index


def write_gif(
    path,
    outlines,
    size,
    fps: float = 24.0,
    style: RenderStyle = RenderStyle(),
    loop: int = 0,
    progress: ProgressFn = None,
    should_stop: StopFn = None,
) -> Path:
    """Write an animated GIF (atomically) with Pillow.

    Parameters
    ----------
    path : str or PathLike
        Target ``.gif`` file.
    outlines : array_like of shape (F, N, 2)
        One closed polygon per frame.
    size : tuple of int
        ``(W, H)``.
    fps : float, optional
        Frames per second, at most 50 (see :func:`gif_durations` for the exact timing). Default 24.
    style : RenderStyle, optional
        With ``background=None`` the GIF is transparent: pixels with alpha < 50 % use a transparent palette
        index (GIF has 1-bit transparency, so antialiased edges are thresholded) and frames use disposal 2.
    loop : int, optional
        Number of times the animation plays; 0 = forever. Written as the NETSCAPE repeat count ``loop - 1``
        (Pillow's ``loop``; 0 means forever there too), and omitted for ``loop=1`` (play once). Default 0.
    progress, should_stop : callable, optional
        Progress in [0, 1]; cancellation, polled before every frame.

    Returns
    -------
    pathlib.Path

    Notes
    -----
    One adaptive palette (exact when the frames have at most 255 colours, else the 16 most frequent colours
    exactly plus a median cut of the blends) is shared by all frames and applied without dithering, so flat
    fills are noise-free and colours do not flicker between frames. All frames are rendered in memory first.
    Pillow merges a frame identical to the previous one into it (adding their delays), so such frames are
    not counted twice by readers; the total duration is unchanged.
    """
    path = Path(path)
    arr = validate_outlines(outlines)
    size = validate_size(size)
    style = validate_style(style)
    loop = _validate_loop(loop)
    durations = gif_durations(arr.shape[0], fps)
    transparent = style.background is None
    if not transparent:
        style = _opaque_style(style)  # GIF has no partial transparency: a translucent background is made opaque
    with _atomic_file(path, should_stop) as tmp:
        stack = np.empty((arr.shape[0], size[1], size[0], 4), np.uint8)
        for k, frame in enumerate(iter_frames(arr, size, style, should_stop)):
            stack[k] = frame
            _report(progress, 0.8 * (k + 1) / len(durations))
        step = max(1, int(np.ceil(stack[..., 0].size / 2_000_000)))  # palette from <= ~2 Mpixel of frames
        sampled = stack[::step]
        if transparent:
            sample = sampled[..., :3][sampled[..., 3] >= 128]
        else:  # every pixel is opaque
            sample = sampled[..., :3].reshape(-1, 3)
        if sample.size == 0:
            sample = np.zeros((1, 3), np.uint8)
        palette = _gif_palette(sample, 255 if transparent else 256)
        if transparent:
            palette = np.concatenate([np.zeros((1, 3), np.uint8), palette])  # index 0 is transparent
        flat_palette = np.zeros((256, 3), np.uint8)
        flat_palette[: len(palette)] = palette
        nearest = _PaletteIndex(palette[1:], offset=1) if transparent else _PaletteIndex(palette)
        images = []
        for frame in stack:
            _check_stop(should_stop)
            index = nearest(_pack(frame[..., :3]))
            if transparent:
                index = np.where(frame[..., 3] >= 128, index, 0)
            im = Image.frombytes("P", size, index.astype(np.uint8).tobytes())
            im.putpalette(flat_palette.ravel().tolist())
            images.append(im)
        options = dict(save_all=True, append_images=images[1:], duration=durations, optimize=False)
        if loop != 1:
            options["loop"] = 0 if loop == 0 else loop - 1
        if transparent:
            options.update(transparency=0, disposal=2)
        else:
            options.update(disposal=1)
        images[0].save(tmp, format="GIF", **options)
        _report(progress, 1.0)
    return path


# ---------------------------------------------------------------------------------------------- MP4
@contextlib.contextmanager
def _quiet_native_stderr():
    """Silence what native code (FFmpeg, OpenCV) writes to file descriptor 2 inside the block.

    Probing for an H.264 encoder makes OpenCV's FFmpeg print several lines of errors when none exists,
    which is the normal case for the PyPI wheel; the outcome is reported by ``isOpened()`` instead.
    Falls back to doing nothing where fd 2 cannot be duplicated.
    """
    try:
        saved = os.dup(2)
        devnull = os.open(os.devnull, os.O_WRONLY)
    except OSError:
        yield
        return
    try:
        os.dup2(devnull, 2)
        yield
    finally:
        os.dup2(saved, 2)
        os.close(saved)
        os.close(devnull)


def _open_video(tmp: Path, fps: float, size: tuple[int, int]) -> tuple[cv2.VideoWriter, str]:
    """Open a VideoWriter, H.264 ('avc1') when OpenCV's FFmpeg can encode it, else MPEG-4 ('mp4v')."""
    for codec in ("avc1", "mp4v"):
        if codec in _mp4_codec_failed:
            continue
        with _quiet_native_stderr():        # FFmpeg prints its failed H.264 probes straight to fd 2
            writer = cv2.VideoWriter(str(tmp), cv2.VideoWriter_fourcc(*codec), fps, size)
        if writer.isOpened():
            if codec == "mp4v":
                _mp4_codec_failed.add("avc1")  # the path works, so it was the codec: do not probe it again
            return writer, codec
        writer.release()
    raise ExportError(f"cannot write {tmp.name}: OpenCV could not open an MP4 encoder (tried avc1, mp4v)")


def write_mp4(
    path,
    outlines,
    size,
    fps: float = 24.0,
    style: RenderStyle = RenderStyle(),
    progress: ProgressFn = None,
    should_stop: StopFn = None,
) -> str:
    """Write an MP4 video (atomically) with OpenCV, and check it by reading it back.

    Parameters
    ----------
    path : str or PathLike
        Target ``.mp4`` file.
    outlines : array_like of shape (F, N, 2)
        One closed polygon per frame.
    size : tuple of int
        ``(W, H)``. The codecs need even dimensions: an odd width or height gets one more column or row of
        background on the right or bottom.
    fps : float, optional
        Default 24.
    style : RenderStyle, optional
        Video has no alpha: a transparent (None) background becomes white, and a translucent one is
        composited over white.
    progress, should_stop : callable, optional
        Progress in [0, 1]; cancellation, polled before every frame.

    Returns
    -------
    str
        The codec used: ``'avc1'`` (H.264) when OpenCV's FFmpeg has an H.264 encoder, else ``'mp4v'``
        (MPEG-4 Part 2, which the pip wheels of OpenCV ship).

    Raises
    ------
    ExportError
        When no encoder opens, or the file read back has the wrong frame count or size.
    """
    path = Path(path)
    arr = validate_outlines(outlines)
    w, h = validate_size(size)
    fps = _validate_fps(fps)
    style = _opaque_style(validate_style(style))
    even = (w + w % 2, h + h % 2)
    background = np.asarray(style.background[:3], np.uint8)[::-1]  # BGR
    with _atomic_file(path, should_stop) as tmp:
        writer, codec = _open_video(tmp, fps, even)
        try:
            canvas = np.empty((even[1], even[0], 3), np.uint8)
            canvas[:] = background
            for k, frame in enumerate(iter_frames(arr, (w, h), style, should_stop)):
                canvas[:h, :w] = frame[..., 2::-1]  # RGB -> BGR
                writer.write(canvas)
                _report(progress, 0.95 * (k + 1) / arr.shape[0])
        finally:
            writer.release()
        _verify_video(tmp, path, arr.shape[0], even)
        _report(progress, 1.0)
    return codec


def _verify_video(tmp: Path, path: Path, n_frames: int, size: tuple[int, int]) -> None:
    cap = cv2.VideoCapture(str(tmp))
    try:
        ok, first = cap.read()
        count = int(cap.get(cv2.CAP_PROP_FRAME_COUNT))
    finally:
        cap.release()
    if not ok or count != n_frames or first.shape[1::-1] != size:
        got = "nothing readable" if not ok else f"{count} frames of {first.shape[1]}x{first.shape[0]}"
        raise ExportError(f"cannot write {path}: the video read back has {got}, expected {n_frames} frames of "
                          f"{size[0]}x{size[1]}")


# ---------------------------------------------------------------------------------------------- SVG
_SVG_NS = "http://www.w3.org/2000/svg"


def _path_data(outlines: np.ndarray) -> list[str]:
    """SVG path data ``M x,y L x,y ... Z`` for each frame of (F, N, 2); same commands in every frame."""
    n = outlines.shape[1]
    template = "M%.2f,%.2f" + " L%.2f,%.2f" * (n - 1) + " Z"
    return [template % tuple(frame.ravel()) for frame in outlines]


def _svg_root(size: tuple[int, int], style: RenderStyle) -> tuple[ET.Element, ET.Element]:
    """An ``<svg>`` element (``viewBox="0 0 W H"``, the render convention) with background and an empty path."""
    w, h = size
    root = ET.Element("svg", xmlns=_SVG_NS, width=str(w), height=str(h), viewBox=f"0 0 {w} {h}")
    if style.background is not None:
        rect = ET.SubElement(root, "rect", x="0", y="0", width=str(w), height=str(h))
        _paint(rect, "fill", style.background)
    shape = ET.SubElement(root, "path", {"fill-rule": "nonzero"})
    _paint(shape, "fill", style.fill)
    if style.outline is not None and style.outline_width > 0:
        _paint(shape, "stroke", style.outline)
        shape.set("stroke-width", f"{style.outline_width:g}")
        shape.set("stroke-linejoin", "round")
    else:
        shape.set("stroke", "none")
    return root, shape


def _paint(element: ET.Element, attr: str, colour) -> None:
    element.set(attr, color_to_hex(colour))
    if colour[3] < 255:
        element.set(f"{attr}-opacity", f"{colour[3] / 255:.4g}")


def _write_xml(root: ET.Element, target: Path) -> None:
    ET.ElementTree(root).write(target, encoding="utf-8", xml_declaration=True)


def write_svg(
    path,
    outlines,
    size,
    fps: float = 24.0,
    style: RenderStyle = RenderStyle(),
    loop: int = 0,
    calc_mode: str = "linear",
    progress: ProgressFn = None,
    should_stop: StopFn = None,
) -> Path:
    """Write one SMIL-animated SVG (atomically): a path whose ``d`` attribute is animated.

    Every frame has the same commands and point count, so browsers can interpolate between frames.

    Parameters
    ----------
    path : str or PathLike
        Target ``.svg`` file.
    outlines : array_like of shape (F, N, 2)
        One closed polygon per frame.
    size : tuple of int
        ``(W, H)``; the viewBox is ``0 0 W H``, the coordinates of the raster formats.
    fps : float, optional
        Frame ``k`` is reached at ``k / fps``; the animation lasts ``F / fps`` s. Default 24.
    style : RenderStyle, optional
        Colours and opacities; no background rectangle when ``background`` is None (transparent).
    loop : int, optional
        Number of plays (``repeatCount``), 0 = indefinite; after the last play the last frame stays.
    calc_mode : {'linear', 'discrete'}, optional
        ``'linear'`` (default): ``values`` holds the F frames at ``keyTimes`` k / F and the last frame once
        more at 1 (it holds for 1/fps, as in the raster formats); the browser morphs smoothly in between.
        ``'discrete'``: F values shown for 1/fps each, exactly like the GIF.
    progress, should_stop : callable, optional
        Progress in [0, 1]; cancellation, polled before every frame.

    Returns
    -------
    pathlib.Path
    """
    path = Path(path)
    arr = validate_outlines(outlines)
    size = validate_size(size)
    fps = _validate_fps(fps)
    style = validate_style(style)
    loop = _validate_loop(loop)
    if calc_mode not in ("linear", "discrete"):
        raise InvalidInputError(f"calc_mode must be 'linear' or 'discrete'; got {calc_mode!r}")
    n = arr.shape[0]
    with _atomic_file(path, should_stop) as tmp:
        data = []
        for k in range(n):
            _check_stop(should_stop)
            data.extend(_path_data(arr[k : k + 1]))
            _report(progress, 0.9 * (k + 1) / n)
        key_times = [f"{k / n:.6g}" for k in range(n)]
        if calc_mode == "linear":
            data.append(data[-1])
            key_times.append("1")
        root, shape = _svg_root(size, style)
        shape.set("d", data[0])
        ET.SubElement(
            shape,
            "animate",
            attributeName="d",
            dur=f"{n / fps:.6g}s",
            values=";".join(data),
            keyTimes=";".join(key_times),
            calcMode=calc_mode,
            repeatCount="indefinite" if loop == 0 else str(loop),
            fill="freeze",
        )
        _write_xml(root, tmp)
        _report(progress, 1.0)
    return path


def write_svg_frames(
    folder, outlines, size, style: RenderStyle = RenderStyle(), progress: ProgressFn = None, should_stop: StopFn = None
) -> list[Path]:
    """Write one static SVG per frame, ``frame-0001.svg``, ..., into a folder (atomically).

    Parameters
    ----------
    folder : str or PathLike
        Target folder (created; earlier ``frame-*.svg`` files in it are replaced on success).
    outlines : array_like of shape (F, N, 2)
        One closed polygon per frame.
    size : tuple of int
        ``(W, H)``.
    style : RenderStyle, optional
    progress, should_stop : callable, optional
        Progress in [0, 1]; cancellation, polled before every frame.

    Returns
    -------
    list of pathlib.Path
        The F files written.
    """
    folder = Path(folder)
    arr = validate_outlines(outlines)
    size = validate_size(size)
    style = validate_style(style)
    names = _frame_names(arr.shape[0], "svg")
    with _atomic_dir(folder, r"frame-\d+\.svg", should_stop) as tmp:
        for k in range(arr.shape[0]):
            _check_stop(should_stop)
            root, shape = _svg_root(size, style)
            shape.set("d", _path_data(arr[k : k + 1])[0])
            _write_xml(root, tmp / names[k])
            _report(progress, (k + 1) / len(names))
    return [folder / n for n in names]


# ---------------------------------------------------------------------------------------------- outlines
def write_outlines_json(
    path, outlines, size, fps: float = 24.0, times=None, progress: ProgressFn = None, should_stop: StopFn = None
) -> Path:
    """Write the outlines as JSON (atomically); floats round-trip exactly.

    The document is ``{"format": "shapemorph-outlines", "version": 1, "fps": fps, "times": [...],
    "size": [w, h], "frames": [[[x, y], ...], ...]}``, with the same point count and order in every frame.

    Parameters
    ----------
    path : str or PathLike
        Target ``.json`` file.
    outlines : array_like of shape (F, N, 2)
    size : tuple of int
        ``(W, H)`` of the frame the coordinates refer to.
    fps : float, optional
    times : array_like of shape (F,), optional
        Morph time of each frame; default ``arange(F) / fps``.
    progress, should_stop : callable, optional
        Progress in [0, 1]; cancellation, polled before every frame.

    Returns
    -------
    pathlib.Path
    """
    path = Path(path)
    arr = validate_outlines(outlines)
    size = validate_size(size)
    fps = _validate_fps(fps)
    times = _validate_times(times, arr.shape[0], fps)
    with _atomic_file(path, should_stop) as tmp:
        frames = []
        for k in range(arr.shape[0]):
            _check_stop(should_stop)
            frames.append(arr[k].tolist())
            _report(progress, 0.9 * (k + 1) / arr.shape[0])
        doc = {"format": "shapemorph-outlines", "version": 1, "fps": fps, "times": times.tolist(),
               "size": list(size), "frames": frames}
        with open(tmp, "w", encoding="utf-8") as fh:
            json.dump(doc, fh)
        _report(progress, 1.0)
    return path


def write_outlines_npz(
    path, outlines, size, fps: float = 24.0, times=None, progress: ProgressFn = None, should_stop: StopFn = None
) -> Path:
    """Write the outlines as a compressed NumPy ``.npz`` (atomically).

    Arrays: ``outlines`` float64 (F, N, 2), ``times`` float64 (F,), ``fps`` float64 scalar, ``size`` int64
    (2,) as ``(W, H)``.

    Parameters
    ----------
    path : str or PathLike
        Target ``.npz`` file.
    outlines : array_like of shape (F, N, 2)
    size : tuple of int
    fps : float, optional
    times : array_like of shape (F,), optional
        Default ``arange(F) / fps``.
    progress, should_stop : callable, optional
        Polled before writing and once more before the file is moved into place.

    Returns
    -------
    pathlib.Path
    """
    path = Path(path)
    arr = validate_outlines(outlines)
    size = validate_size(size)
    fps = _validate_fps(fps)
    times = _validate_times(times, arr.shape[0], fps)
    with _atomic_file(path, should_stop) as tmp:
        _check_stop(should_stop)
        with open(tmp, "wb") as fh:
            np.savez_compressed(fh, outlines=arr, times=times, fps=np.float64(fps), size=np.asarray(size, np.int64))
        _report(progress, 1.0)
    return path


def load_outlines(path) -> dict:
    """Read outlines written by :func:`write_outlines_json` or :func:`write_outlines_npz`.

    Parameters
    ----------
    path : str or PathLike
        A ``.json`` or ``.npz`` file.

    Returns
    -------
    dict
        ``outlines`` ndarray (F, N, 2), ``times`` ndarray (F,), ``fps`` float, ``size`` tuple (W, H).

    Raises
    ------
    ExportError
        If the file cannot be read or is not a shapemorph outlines file.
    """
    path = Path(path)
    try:
        if path.suffix.lower() == ".npz":
            with np.load(path) as data:
                out = {k: data[k] for k in ("outlines", "times", "fps", "size")}
        else:
            with open(path, encoding="utf-8") as fh:
                doc = json.load(fh)
            if doc.get("format") != "shapemorph-outlines" or doc.get("version") != 1:
                raise ExportError(f"{path} is not a shapemorph-outlines file (version 1)")
            out = {"outlines": doc["frames"], "times": doc["times"], "fps": doc["fps"], "size": doc["size"]}
        arr = validate_outlines(out["outlines"])
        fps = _validate_fps(float(out["fps"]))
        result = {
            "outlines": arr,
            "times": _validate_times(out["times"], arr.shape[0], fps),
            "fps": fps,
            "size": validate_size(tuple(int(v) for v in np.asarray(out["size"]).tolist())),
        }
    except ShapeMorphError as exc:
        if isinstance(exc, ExportError):
            raise
        raise ExportError(f"{path}: {exc}") from exc
    except (OSError, ValueError, KeyError, TypeError, AttributeError) as exc:
        raise ExportError(f"cannot read outlines from {path}: {exc}") from exc
    return result
