"""Animated PNG written frame by frame: memory flat with the frame count, frames compressed on every core.

Pillow's APNG writer keeps every frame until the end (it compares each with the next); this one keeps only
the previous frame. Each frame after the first stores the rectangle of pixels that changed since the previous
one (replaced whole: blend ``SOURCE``, dispose ``NONE``), as Pillow's does, so the files are as small; an
unchanged frame stores one unchanged pixel (every frame stays a frame, with its own delay).

The rectangles are PNG-compressed by OpenCV (adaptive row filters and zlib, native code without the GIL) on
a pool of threads while the next frames are drawn; the compressed rows are its ``IDAT`` data, written here as
the frame's ``IDAT`` (first frame) or ``fdAT`` chunks (the APNG specification, version 1.0).
"""

from __future__ import annotations

import struct
import zlib
from collections.abc import Iterator
from pathlib import Path
from typing import BinaryIO

import cv2
import numpy as np

from ._atomic import export_file
from ._common import ProgressFn, StopFn, frame_durations_ms, report
from .checked import CheckedExport
from .prefetch import ordered_in_parallel

_SIGNATURE = b"\x89PNG\r\n\x1a\n"
#: zlib level of the frames, as Pillow's default
COMPRESSION = 6
_BLEND_SOURCE, _DISPOSE_NONE = 0, 0


def _chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def idat_data(pixels: np.ndarray) -> bytes:
    """The compressed image data (the ``IDAT`` payload) of an RGB or RGBA uint8 image, 8 bits a channel."""
    order = cv2.COLOR_RGBA2BGRA if pixels.shape[2] == 4 else cv2.COLOR_RGB2BGR
    ok, png = cv2.imencode(".png", cv2.cvtColor(pixels, order), [cv2.IMWRITE_PNG_COMPRESSION, COMPRESSION])
    if not ok:  # pragma: no cover - OpenCV encodes any uint8 RGB(A) image
        raise ValueError("OpenCV could not encode a frame as PNG")
    data, at = png.tobytes(), len(_SIGNATURE)
    parts = []
    while at < len(data):
        (length,) = struct.unpack(">I", data[at : at + 4])
        if data[at + 4 : at + 8] == b"IDAT":
            parts.append(data[at + 8 : at + 8 + length])
        at += 12 + length
    return b"".join(parts)


def changed_box(previous: np.ndarray, frame: np.ndarray) -> tuple[int, int, int, int]:
    """``(x, y, w, h)`` of the smallest rectangle holding every pixel that differs; one pixel if none does."""
    differs = np.any(previous != frame, axis=2)
    rows, cols = np.flatnonzero(differs.any(axis=1)), np.flatnonzero(differs.any(axis=0))
    if not len(rows):
        return 0, 0, 1, 1
    return int(cols[0]), int(rows[0]), int(cols[-1] - cols[0] + 1), int(rows[-1] - rows[0] + 1)


def _patches(frames: Iterator[np.ndarray]) -> Iterator[tuple[tuple[int, int, int, int], np.ndarray]]:
    """Each frame's changed rectangle and its pixels (the whole first frame), keeping only the last frame."""
    previous = None
    for frame in frames:
        if previous is None:
            box = (0, 0, frame.shape[1], frame.shape[0])
        else:
            box = changed_box(previous, frame)
        x, y, w, h = box
        yield box, np.ascontiguousarray(frame[y : y + h, x : x + w])
        previous = frame


def _encoded(patch: tuple[tuple[int, int, int, int], np.ndarray]) -> tuple[tuple[int, int, int, int], bytes]:
    box, pixels = patch
    return box, idat_data(pixels)


def write_checked_apng(
    path: Path, checked: CheckedExport, progress: ProgressFn = None, should_stop: StopFn = None
) -> Path:
    """An animated PNG of inputs already checked: each frame replaces the last (no blending), ``loop`` plays;
    RGB where the background is opaque, RGBA otherwise."""
    w, h = checked.size
    n = checked.n_frames
    opaque = checked.style.background is not None and checked.style.background[3] == 255
    frames = (f[..., :3] if opaque else f for f in checked.frames(should_stop))
    durations = frame_durations_ms(n, checked.fps)
    with export_file(path, should_stop) as tmp, open(tmp, "wb") as out:
        _write_header(out, (w, h), 2 if opaque else 6, n, checked.loop)
        sequence = 0
        for k, (box, data) in enumerate(ordered_in_parallel(_encoded, _patches(frames))):
            x, y, bw, bh = box
            control = struct.pack(
                ">IIIIIHHBB", sequence, bw, bh, x, y, durations[k], 1000, _DISPOSE_NONE, _BLEND_SOURCE
            )
            out.write(_chunk(b"fcTL", control))
            sequence += 1
            if k == 0:
                out.write(_chunk(b"IDAT", data))
            else:
                out.write(_chunk(b"fdAT", struct.pack(">I", sequence) + data))
                sequence += 1
            report(progress, (k + 1) / n)
        out.write(_chunk(b"IEND", b""))
    return path


def _write_header(out: BinaryIO, size: tuple[int, int], colour_type: int, n_frames: int, loop: int) -> None:
    out.write(_SIGNATURE)
    out.write(_chunk(b"IHDR", struct.pack(">IIBBBBB", size[0], size[1], 8, colour_type, 0, 0, 0)))
    out.write(_chunk(b"acTL", struct.pack(">II", n_frames, loop)))


__all__ = ["COMPRESSION", "changed_box", "idat_data", "write_checked_apng"]
