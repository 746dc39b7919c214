"""Resource limits, in one place (like ImageMagick's ``policy.xml``), and the checks that apply them.

Every input shapemorph reads and every output it writes is bounded before the work starts, so that a hostile
or mistaken input is refused with one line instead of exhausting memory or hanging:

=====================  =====================  ====================================================================
limit                  default                what it bounds
=====================  =====================  ====================================================================
``image_pixels``       50,000,000             width x height of a keyframe image (checked from the header)
``project_bytes``      4 MiB                  size of a project file
``keyframes``          1,000                  keyframes of a morph (a project, or images on the command line)
``export_bytes``       2 GiB                  memory an export needs, estimated before it starts
                                              (:mod:`shapes_core.export.memory`): every format streams its
                                              frames, so it is the writer's working set at the frame size
                                              (frames in flight, encoder buffers, a GIF's palette sample), a
                                              chunk of outlines, a few bytes a frame, and what an encoder keeps
                                              of every frame (WebP's compressed frames); 100,000 frames of
                                              1080p MP4 need about 0.2 GiB
=====================  =====================  ====================================================================

Frame sizes and frame counts are bounded by the option table (:data:`shapes_core.options.BOUNDS`). Only the
image formats the README lists are decoded (:data:`IMAGE_FORMATS`), recognised by their content, so Pillow's
other decoders (JPEG 2000, DDS, ...) are never reached; only regular files are read (a FIFO or a device would
block or never end).
"""

from __future__ import annotations

import os
import stat
from dataclasses import dataclass
from pathlib import Path

from .errors import InvalidInputError


@dataclass(frozen=True)
class Limits:
    """The resource limits (module docstring); power users override them from the command line."""

    image_pixels: int = 50_000_000
    project_bytes: int = 4 * 1024 * 1024
    keyframes: int = 1000
    export_bytes: int = 2 * 1024**3


#: the limits in force unless a caller passes others
DEFAULT_LIMITS = Limits()

#: Pillow format names of the image formats shapemorph decodes (PNG, JPEG, BMP, TIFF, GIF, WebP)
IMAGE_FORMATS = ("PNG", "JPEG", "BMP", "TIFF", "GIF", "WEBP")


def check_regular_file(path: str | os.PathLike[str], what: str) -> Path:
    """``path`` if it names an existing regular file, else :class:`~shapes_core.errors.InvalidInputError`.

    A FIFO, a socket or a device (``/dev/zero``) is refused before it is opened: reading one blocks until
    something writes, or never ends.

    Parameters
    ----------
    path : str or PathLike
    what : str
        What the file is for, in the message (``"image file"``, ``"project file"``).
    """
    path = Path(path)
    a_what = f"{'an' if what[:1] in 'aeiou' else 'a'} {what}"
    try:
        mode = path.stat().st_mode
    except FileNotFoundError:
        raise InvalidInputError(f"{what} not found: {path}") from None
    except OSError as exc:
        raise InvalidInputError(f"cannot read {path}: {exc.strerror or exc}") from None
    if stat.S_ISDIR(mode):
        raise InvalidInputError(f"expected {a_what}, got a folder: {path}")
    if not stat.S_ISREG(mode):
        raise InvalidInputError(f"expected {a_what}, got a pipe, socket or device: {path}")
    return path


def read_bounded(path: Path, limit: int, what: str) -> bytes:
    """The bytes of a regular file of at most ``limit`` bytes; a larger file is refused without reading it all.

    Raises
    ------
    InvalidInputError
        The file is larger than ``limit`` (the message names the limit).
    OSError
        The file cannot be read.
    """
    with open(path, "rb") as fh:
        data = fh.read(limit + 1)
    if len(data) > limit:
        raise InvalidInputError(f"{path} is larger than a {what} may be ({limit:,} bytes, {limit / 1024**2:.3g} MiB)")
    return data


__all__ = ["DEFAULT_LIMITS", "IMAGE_FORMATS", "Limits", "check_regular_file", "read_bounded"]
