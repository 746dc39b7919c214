"""Animated WebP with Pillow (true alpha, millisecond timing, a loop count), frame by frame.

WebP keeps full-colour frames (no palette, unlike GIF) and their alpha channel, so antialiased edges stay
smooth against any page. It is written lossless (silhouettes have flat colours: lossless is small and exact).

Pillow's WebP writer takes the frames as a list of images, but adds every frame of a multi-frame image to
libwebp's encoder one after the other (``n_frames`` and ``seek``): the frames after the first are handed to it
as one such image, :class:`_FrameStream`, which draws each frame when Pillow seeks it. So only the frame being
added is in memory (and libwebp's compressed frames), not every rendered frame.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

from PIL import Image

from ._atomic import export_file
from ._common import ProgressFn, StopFn, frame_durations_ms, report
from .checked import CheckedExport


class _FrameStream(Image.Image):
    """``n_frames`` images drawn one by one as they are sought, in order (a forward-only multi-frame image)."""

    def __init__(self, images: Iterator[Image.Image], n_frames: int):
        super().__init__()
        self._images, self.n_frames, self._index = images, n_frames, -1
        self.seek(0)

    def seek(self, frame: int) -> None:
        if frame == self._index:
            return
        if frame != self._index + 1 or frame >= self.n_frames:
            raise EOFError(f"frame {frame} of a stream at frame {self._index} (it only goes forward)")
        image = next(self._images)
        self.im, self._mode, self._size = image.im, image.mode, image.size
        self._index = frame

    def tell(self) -> int:
        return self._index


def _images(checked: CheckedExport, progress: ProgressFn, should_stop: StopFn) -> Iterator[Image.Image]:
    opaque = checked.style.background is not None and checked.style.background[3] == 255
    n = checked.n_frames
    for k, frame in enumerate(checked.frames(should_stop)):
        yield Image.fromarray(frame[..., :3] if opaque else frame)
        report(progress, 0.95 * (k + 1) / n)


def write_checked_webp(
    path: Path, checked: CheckedExport, progress: ProgressFn = None, should_stop: StopFn = None
) -> Path:
    """A lossless animated WebP of inputs already checked, ``loop`` plays (0 = forever)."""
    n = checked.n_frames
    images = _images(checked, progress, should_stop)
    first = next(images)
    rest = [_FrameStream(images, n - 1)] if n > 1 else []
    options = {"loop": checked.loop, "lossless": True, "quality": 80, "method": 4}
    with export_file(path, should_stop) as tmp:
        first.save(
            tmp,
            format="WEBP",
            save_all=True,
            append_images=rest,
            duration=frame_durations_ms(n, checked.fps),
            **options,
        )
        report(progress, 1.0)
    return path


__all__ = ["write_checked_webp"]
