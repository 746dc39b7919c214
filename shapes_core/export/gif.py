"""Animated GIF: exact frame timing, one shared adaptive palette, 1-bit transparency, written frame by frame.

Pillow's GIF writer keeps every frame until the end (it compares each with the previous one, and merges a
frame identical to the previous one into it); :mod:`.gif_stream` writes the same bytes keeping only the
previous frame.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike
from PIL import Image

from ..errors import InvalidInputError
from ..render.style import RenderStyle
from ._atomic import export_file
from ._common import ProgressFn, StopFn, check_stop, opaque_frames, report
from .checked import CheckedExport, check_writer_args, validate_fps
from .compat import fps_conflict
from .gif_palette import PaletteIndex, gif_palette, pack
from .gif_stream import write_gif_frames

#: GIF delays are in 1/100 s and browsers slow down delays under 20 ms, so GIF cannot go faster than this.
GIF_MAX_FPS = 50.0
#: why (the messages of :mod:`.compat`)
GIF_FPS_REASON = "its delays are in 1/100 s and browsers slow down delays under 20 ms"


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

    Raises
    ------
    InvalidInputError
        If ``fps`` is not a finite number in (0, 50].
    """
    return _durations(n_frames, validate_fps(fps))


def _durations(n_frames: int, fps: float) -> list[int]:
    """:func:`gif_durations` of a checked ``fps``; only GIF's own speed limit is checked here."""
    too_fast = fps_conflict("GIF", fps, GIF_MAX_FPS, GIF_FPS_REASON)
    if too_fast is not None:
        raise InvalidInputError(too_fast.error)
    ends = np.floor(100.0 * np.arange(1, n_frames + 1) / fps + 0.5).astype(np.int64)
    return (np.diff(ends, prepend=0) * 10).tolist()


def write_gif(
    path: os.PathLike[str] | str,
    outlines: ArrayLike,
    size: tuple[int, int],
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
    fills are noise-free and colours do not flicker between frames. The palette comes from a rendered sample of
    the frames; then each frame is rendered, quantised and written, holding only the previous frame
    (:func:`~shapes_core.export.gif_stream.write_gif_frames`, the bytes of Pillow's writer).
    A frame identical to the previous one is merged into it (adding their delays), as Pillow does, so such
    frames are not counted twice by readers; the total duration is unchanged.
    """
    checked = check_writer_args(outlines, size, fps=fps, style=style, loop=loop)
    return write_checked(Path(path), checked, progress, should_stop)


def write_checked(path: Path, checked: CheckedExport, progress: ProgressFn = None, should_stop: StopFn = None) -> Path:
    """:func:`write_gif` of inputs already checked (they are not checked again, only GIF's fps limit).

    Parameters
    ----------
    path : pathlib.Path
    checked : CheckedExport
        Uses ``outlines``, ``size``, ``style``, ``fps`` and ``loop``.
    progress, should_stop : callable, optional

    Returns
    -------
    pathlib.Path
    """
    n, size, style = checked.n_frames, checked.size, checked.style
    durations = _durations(n, checked.fps)
    transparent = style.background is None

    def frames(step=1):  # GIF has no partial transparency: a translucent background is made opaque
        return checked.frames(should_stop, step) if transparent else opaque_frames(checked, should_stop, step)

    with export_file(path, should_stop) as tmp:
        palette = _sample_palette(frames, n, size, transparent)
        report(progress, 0.1)
        images = _indexed_frames(frames(), n, size, transparent, palette, should_stop, progress)
        options: dict[str, int] = {}
        if checked.loop != 1:
            options["loop"] = 0 if checked.loop == 0 else checked.loop - 1
        if transparent:
            options.update(transparency=0, disposal=2)
        else:
            options.update(disposal=1)
        with open(tmp, "wb") as fp:
            write_gif_frames(fp, images, durations, options)
        report(progress, 1.0)
    return path


#: the shared palette is computed from at most about this many pixels of evenly spaced frames
PALETTE_SAMPLE_PIXELS = 2_000_000


def _sample_palette(frames, n_frames: int, size: tuple[int, int], transparent: bool) -> np.ndarray:
    """The shared palette (index 0 transparent when ``transparent``) of every ``step``-th frame
    (``frames(step)`` yields them)."""
    width, height = size
    step = max(1, int(np.ceil(n_frames * width * height / PALETTE_SAMPLE_PIXELS)))
    sampled = np.empty((len(range(0, n_frames, step)), height, width, 4), np.uint8)
    for k, frame in enumerate(frames(step)):
        sampled[k] = frame
    if transparent:
        sample = sampled[..., :3][sampled[..., 3] >= 128]
    else:  # every pixel is opaque
        sample = sampled[..., :3].reshape(-1, 3)
    if sample.size == 0:
        sample = np.zeros((1, 3), np.uint8)
    palette = gif_palette(sample, 255 if transparent else 256)
    if transparent:
        palette = np.concatenate([np.zeros((1, 3), np.uint8), palette])  # index 0 is transparent
    return palette


def _indexed_frames(
    frames: Iterator[np.ndarray],
    n_frames: int,
    size: tuple[int, int],
    transparent: bool,
    palette: np.ndarray,
    should_stop: StopFn,
    progress: ProgressFn,
) -> Iterator[Image.Image]:
    """The frames as palette images sharing ``palette``, rendered and quantised one at a time as the encoder
    asks for them (no stack of RGBA frames is held)."""
    flat_palette = np.zeros((256, 3), np.uint8)
    flat_palette[: len(palette)] = palette
    nearest = PaletteIndex(palette[1:], offset=1) if transparent else PaletteIndex(palette)
    for k, frame in enumerate(frames):
        check_stop(should_stop)
        index = nearest(pack(frame[..., :3]))
        if transparent:
            index = np.where(frame[..., 3] >= 128, index, 0)
        im = Image.frombytes("P", size, index.astype(np.uint8).tobytes())
        im.putpalette(flat_palette.ravel().tolist())
        report(progress, 0.1 + 0.85 * (k + 1) / n_frames)
        yield im
