"""MP4 video with OpenCV: H.264 when OpenCV's FFmpeg can encode it, else MPEG-4; checked by reading it back."""

from __future__ import annotations

import contextlib
import os
from collections.abc import Iterator
from pathlib import Path

import cv2
import numpy as np
from numpy.typing import ArrayLike

from ..errors import ExportError
from ..render import (
    RenderStyle,
)
from ._atomic import export_file
from ._common import ProgressFn, StopFn, opaque_frames, opaque_style, report
from .checked import CheckedExport, check_writer_args

#: MP4 codecs found not to open in this process (probed once: 'avc1' is tried first, then 'mp4v').
_mp4_codec_failed: set[str] = set()


@contextlib.contextmanager
def _quiet_native_stderr() -> Iterator[None]:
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
        with _quiet_native_stderr():  # FFmpeg prints its failed H.264 probes straight to fd 2
            writer = cv2.VideoWriter(str(tmp), cv2.VideoWriter.fourcc(*codec), fps, size)
        if writer.isOpened():
            if codec == "mp4v":
                _mp4_codec_failed.add("avc1")  # the path works, so it was the codec: do not probe it again
            return writer, codec
        writer.release()
    raise ExportError(f"cannot write {tmp.name}: OpenCV could not open an MP4 encoder (tried avc1, mp4v)")


def write_mp4(
    path: os.PathLike[str] | str,
    outlines: ArrayLike,
    size: tuple[int, int],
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
    return _write(Path(path), check_writer_args(outlines, size, fps=fps, style=style), progress, should_stop)


def write_checked(path: Path, checked: CheckedExport, progress: ProgressFn = None, should_stop: StopFn = None) -> Path:
    """:func:`write_mp4` of inputs already checked (they are not checked again).

    Parameters
    ----------
    path : pathlib.Path
    checked : CheckedExport
        Uses ``outlines``, ``size``, ``style`` and ``fps``.
    progress, should_stop : callable, optional

    Returns
    -------
    pathlib.Path
    """
    _write(path, checked, progress, should_stop)
    return path


def _write(path: Path, checked: CheckedExport, progress: ProgressFn, should_stop: StopFn) -> str:
    """Write the video; returns the codec used."""
    arr, (w, h) = checked.outlines, checked.size
    style = opaque_style(checked.style)
    assert style.background is not None  # opaque_style always sets an opaque background
    even = (w + w % 2, h + h % 2)
    background = np.asarray(style.background[:3], np.uint8)[::-1]  # BGR
    with export_file(path, should_stop) as tmp:
        writer, codec = _open_video(tmp, checked.fps, even)
        try:
            canvas = np.empty((even[1], even[0], 3), np.uint8)
            canvas[:] = background
            for k, frame in enumerate(opaque_frames(checked, should_stop)):
                canvas[:h, :w] = frame[..., 2::-1]  # RGB -> BGR
                writer.write(canvas)
                report(progress, 0.95 * (k + 1) / arr.shape[0])
        finally:
            writer.release()
        _verify_video(tmp, path, arr.shape[0], even)
        report(progress, 1.0)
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
        raise ExportError(
            f"cannot write {path}: the video read back has {got}, expected {n_frames} frames of {size[0]}x{size[1]}"
        )
