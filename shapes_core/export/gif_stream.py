"""A GIF's frames written as they come: the bytes of Pillow's GIF writer, holding only the previous frame.

Pillow's ``save(save_all=True)`` keeps every frame until the end: it writes each after the previous one as the
rectangle that changed (or, after a frame disposed to the background, the rectangle that differs from the
background), and merges a frame identical to the previous one into it (adding their delays), so a frame can
only be written once the next different one is known. :func:`write_gif_frames` does the same with one frame
pending: a frame is written when the next different frame arrives, with Pillow's own functions for the
headers and the frame data (``PIL.GifImagePlugin``), so the file is byte for byte the one Pillow writes
(tested against it). Where those functions are not there (another Pillow), the frames are handed to Pillow's
writer, which then keeps them all.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import IO, Any

from PIL import GifImagePlugin, Image

_HELPERS = ("_normalize_mode", "_normalize_palette", "_getbbox", "_get_background", "_get_global_header")
#: Pillow has the functions its GIF writer is made of (else the frames go to Pillow's own writer)
STREAMS = all(hasattr(GifImagePlugin, name) for name in (*_HELPERS, "_write_frame_data"))


def write_gif_frames(
    fp: IO[bytes], images: Iterable[Image.Image], durations: list[int], options: dict[str, Any]
) -> None:
    """Write the palette images ``images`` as an animated GIF to ``fp``, as Pillow's
    ``first.save(fp, format="GIF", save_all=True, append_images=rest, duration=durations, optimize=False,
    **options)`` writes them.

    Parameters
    ----------
    fp : binary file
    images : iterable of PIL.Image.Image
        "P" images of one size sharing one palette, read one at a time.
    durations : list of int
        Each frame's delay in ms.
    options : dict
        ``loop``, ``transparency``, ``disposal`` (one value for every frame), as Pillow takes them.
    """
    frames = iter(images)
    first = next(frames)
    if not STREAMS:  # pragma: no cover - an older or newer Pillow without these functions
        first.save(fp, format="GIF", save_all=True, append_images=frames, duration=durations, optimize=False, **options)
        return
    gif: Any = GifImagePlugin  # its private functions, called as its writer calls them
    info = {"duration": durations, "optimize": False, **options}
    colour = options.get("transparency")
    pending: tuple[Image.Image, tuple[int, int, int, int] | None, dict[str, Any]] | None = None
    previous: Image.Image | None = None
    background: Image.Image | None = None
    first_palette: Any = None  # the first frame's (an ImagePalette), which a background frame takes
    written = 0
    for k, image in enumerate(_chain(first, frames)):
        frame = gif._normalize_mode(image.copy())
        encoderinfo = {**info, "duration": durations[k]}
        frame = gif._normalize_palette(frame, None, encoderinfo)
        bbox = None
        if pending is not None and previous is not None:
            bbox = gif._getbbox(previous, frame)[1]
            if not bbox:  # the same as the previous frame: its delay is added to the pending one
                if encoderinfo.get("duration"):
                    pending[2]["duration"] = pending[2].get("duration", 0) + encoderinfo["duration"]
                continue
            if pending[2].get("disposal") == 2:
                if colour is not None:
                    if background is None:
                        background = Image.new("P", frame.size, gif._get_background(frame, colour))
                        background.putpalette(first_palette, first_palette.mode)
                    bbox = gif._getbbox(background, frame)[1]
                else:
                    bbox = (0, 0, *frame.size)
        if pending is not None:
            _write(gif, fp, *pending)
            written += 1
        else:
            first_palette = frame.palette
        previous = frame
        pending = (frame, bbox, encoderinfo)
    assert pending is not None  # there was a first frame
    if written == 0:  # one frame (or frames all alike): Pillow writes a single-frame file of the summed delay
        first.save(fp, format="GIF", save_all=True, duration=[pending[2]["duration"]], optimize=False, **options)
        return
    _write(gif, fp, *pending)
    fp.write(b";")
    fp.flush()


def _chain(first: Image.Image, rest: Iterable[Image.Image]) -> Iterable[Image.Image]:
    yield first
    yield from rest


def _write(
    gif: Any, fp: IO[bytes], frame: Image.Image, bbox: tuple[int, int, int, int] | None, encoderinfo: dict
) -> None:
    """One frame, as Pillow's writer writes it: a whole frame with the global header, or the changed rectangle
    with its own colour table."""
    if not bbox:
        for chunk in gif._get_global_header(frame, encoderinfo):
            fp.write(chunk)
        offset = (0, 0)
    else:
        encoderinfo["include_color_table"] = True
        if bbox != (0, 0, *frame.size):
            frame = frame.crop(bbox)
        offset = bbox[:2]
    gif._write_frame_data(fp, frame, offset, encoderinfo)


__all__ = ["STREAMS", "write_gif_frames"]
