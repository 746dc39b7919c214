"""H.264 MP4 and VP9 WebM video through PyAV (FFmpeg's libraries, bundled in its wheels: no system FFmpeg).

Both are yuv420p (what every player and browser decodes), at constant quality: ``quality`` 1..100 (default
:data:`DEFAULT_QUALITY`) maps to x264's CRF 35..10 and libvpx-vp9's CRF 50..15 (:func:`crf`). Frames are
rendered (:mod:`shapes_core.render.raster`) and converted to YUV 4:2:0 with OpenCV (BT.601 limited range, as
FFmpeg's own conversion: twice as fast) on a second thread while the encoder works (:mod:`.prefetch`), and
streamed to the encoder, so memory stays flat with the frame count. x264 runs its fastest preset
(``ultrafast``): flat-coloured shapes compress well anyway, and the CRF keeps the quality. The codecs need
even dimensions: an odd width or height gets one more column or row of background on the right or bottom.
The file is checked by reading it back (frame count and size); the muxers write no random IDs or dates, so
the same morph gives the same bytes.
"""

from __future__ import annotations

import os
from fractions import Fraction
from pathlib import Path

import cv2
import numpy as np
from numpy.typing import ArrayLike

from ..errors import ExportError
from ..render.style import RenderStyle
from ._atomic import export_file
from ._common import ProgressFn, StopFn, opaque_frames, opaque_style, report
from .checked import CheckedExport, check_writer_args
from .prefetch import prefetched

#: the quality of a video export when none is given (x264 CRF 18, VP9 CRF 26)
DEFAULT_QUALITY = 70

#: container, encoder, CRF at quality 1 and at quality 100, and the encoder's fixed options
_CODECS = {
    "mp4": ("mp4", "libx264", 35.0, 10.0, {"preset": "ultrafast", "tune": "animation"}),
    "webm": ("webm", "libvpx-vp9", 50.0, 15.0, {"b": "0", "deadline": "realtime", "cpu-used": "6", "row-mt": "1"}),
}
#: muxer options: no random IDs or dates (the same morph writes the same bytes); MP4's index first (web playback)
_CONTAINER_OPTIONS = {"mp4": {"fflags": "+bitexact", "movflags": "+faststart"}, "webm": {"fflags": "+bitexact"}}


#: x264 threads at most: the bytes depend on the count (x264 records it), so machines with 4 or more cores agree
_MAX_ENCODER_THREADS = 4


def crf(kind: str, quality: int) -> int:
    """The encoder's constant-rate factor for ``quality`` 1..100 (higher is better): linear between the ends."""
    _, _, worst, best, _ = _CODECS[kind]
    return int(round(worst + (best - worst) * (quality - 1) / 99.0))


def write_mp4(
    path: os.PathLike[str] | str,
    outlines: ArrayLike,
    size: tuple[int, int],
    fps: float = 24.0,
    style: RenderStyle = RenderStyle(),
    progress: ProgressFn = None,
    should_stop: StopFn = None,
) -> Path:
    """Write an H.264 MP4 video (atomically), as :func:`shapes_core.export.export` writes a ``.mp4`` path.

    Parameters
    ----------
    path : str or PathLike
        Target ``.mp4`` file.
    outlines : array_like of shape (F, N, 2)
        One closed polygon per frame.
    size : tuple of int
        ``(W, H)``. The codec needs even dimensions: an odd width or height gets one more column or row of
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
    pathlib.Path

    Raises
    ------
    InvalidInputError
        On bad arguments.
    ExportError
        When the encoder fails, or the file read back has the wrong frame count or size.
    """
    checked = check_writer_args(outlines, size, fps=fps, style=style)
    return write_checked_h264(Path(path), checked, progress, should_stop)


def write_checked_h264(
    path: Path, checked: CheckedExport, progress: ProgressFn = None, should_stop: StopFn = None
) -> Path:
    """H.264 MP4 of inputs already checked (uses ``outlines``, ``size``, ``style``, ``fps``, ``quality``)."""
    _write(path, checked, "mp4", progress, should_stop)
    return path


def write_checked_webm(
    path: Path, checked: CheckedExport, progress: ProgressFn = None, should_stop: StopFn = None
) -> Path:
    """VP9 WebM of inputs already checked (uses ``outlines``, ``size``, ``style``, ``fps``, ``quality``)."""
    _write(path, checked, "webm", progress, should_stop)
    return path


def _write(path: Path, checked: CheckedExport, kind: str, progress: ProgressFn, should_stop: StopFn) -> None:
    import av  # FFmpeg's libraries take 0.2 s to load: only when a video is written

    container_format, encoder, _, _, options = _CODECS[kind]
    n, (w, h) = checked.n_frames, checked.size
    style = opaque_style(checked.style)
    assert style.background is not None  # opaque_style always sets an opaque background
    even = (w + w % 2, h + h % 2)
    with export_file(path, should_stop) as tmp:
        try:
            container = av.open(str(tmp), mode="w", format=container_format, options=_CONTAINER_OPTIONS[kind])
        except (av.FFmpegError, OSError) as exc:
            raise ExportError(f"cannot write {path}: {exc}") from None
        try:
            stream = container.add_stream(encoder, rate=Fraction(checked.fps).limit_denominator(1001))
            assert isinstance(stream, av.video.stream.VideoStream)  # the encoders of _CODECS are video encoders
            stream.width, stream.height = even
            stream.pix_fmt = "yuv420p"
            stream.options = {**options, "crf": str(crf(kind, checked.quality))}
            if kind == "mp4":  # x264's frame threads: 120 frames at 1080p 0.58 -> 0.32-0.49 s on 2 cores
                stream.codec_context.thread_type = "FRAME"
                stream.codec_context.thread_count = min(os.cpu_count() or 1, _MAX_ENCODER_THREADS)
            frames = _yuv_frames(opaque_frames(checked, should_stop), (w, h), even, style.background)
            for k, yuv in enumerate(prefetched(frames)):
                for packet in stream.encode(av.VideoFrame.from_ndarray(yuv, format="yuv420p")):
                    container.mux(packet)
                report(progress, 0.95 * (k + 1) / n)
            for packet in stream.encode():
                container.mux(packet)
        except av.FFmpegError as exc:
            raise ExportError(f"cannot write {path}: the {encoder} encoder failed: {exc}") from None
        finally:
            container.close()
        _verify(av, tmp, path, n, even)
        report(progress, 1.0)


def _yuv_frames(frames, size, even, background):
    """The frames converted to YUV 4:2:0 (a new array each: they are queued), padded to ``even``."""
    w, h = size
    canvas = np.empty((even[1], even[0], 4), np.uint8)
    canvas[:] = np.asarray(background, np.uint8)
    for frame in frames:
        canvas[:h, :w] = frame
        yield cv2.cvtColor(canvas, cv2.COLOR_RGBA2YUV_I420)


def _verify(av, tmp: Path, path: Path, n_frames: int, size: tuple[int, int]) -> None:
    """The file read back: ``n_frames`` video packets, the first of them a frame of ``size``."""
    try:
        with av.open(str(tmp)) as container:
            stream = container.streams.video[0]
            count, first = 0, None
            for packet in container.demux(stream):
                count += packet.size > 0
                if first is None:  # the decoder may hold the first frames back (B-frames) until more arrive
                    decoded = packet.decode()
                    first = decoded[0] if decoded else None
    except (av.FFmpegError, IndexError) as exc:
        raise ExportError(f"cannot write {path}: the video does not read back ({exc})") from None
    got = None if first is None else (first.width, first.height)
    if count != n_frames or got != size:
        raise ExportError(
            f"cannot write {path}: the video read back has {count} frames of {got}, "
            f"expected {n_frames} frames of {size[0]}x{size[1]}"
        )


__all__ = ["DEFAULT_QUALITY", "crf", "write_checked_h264", "write_checked_webm", "write_mp4"]
