"""PNG sequence: one PNG per frame, ``frame-0001.png``, ..., in a folder."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike
from PIL import Image

from ..render.style import RenderStyle
from ._atomic import export_dir
from ._common import ProgressFn, StopFn, frame_names, report
from .checked import CheckedExport, check_writer_args
from .prefetch import ordered_in_parallel


def write_png_sequence(
    folder: os.PathLike[str] | str,
    outlines: ArrayLike,
    size: tuple[int, int],
    style: RenderStyle = RenderStyle(),
    progress: ProgressFn = None,
    should_stop: StopFn = None,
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
    checked = check_writer_args(outlines, size, style=style)
    return write_checked(Path(folder), checked, progress, should_stop)


def write_checked(
    folder: Path, checked: CheckedExport, progress: ProgressFn = None, should_stop: StopFn = None
) -> list[Path]:
    """:func:`write_png_sequence` of inputs already checked (they are not checked again).

    Parameters
    ----------
    folder : pathlib.Path
    checked : CheckedExport
        Uses ``outlines``, ``size`` and ``style`` (and ``painter``).
    progress, should_stop : callable, optional

    Returns
    -------
    list of pathlib.Path
        The F files written.
    """
    style = checked.style
    names = frame_names(checked.n_frames, "png")
    opaque = style.background is not None and style.background[3] == 255

    def save(item: tuple[np.ndarray, str]) -> None:
        frame, name = item
        Image.fromarray(frame[..., :3] if opaque else frame).save(name, format="PNG")

    with export_dir(folder, r"frame-\d+\.png", should_stop) as tmp:
        # zlib compresses without the GIL: the frames are compressed on every core while the next are drawn
        named = ((frame, str(tmp / names[k])) for k, frame in enumerate(checked.frames(should_stop)))
        for k, _ in enumerate(ordered_in_parallel(save, named)):
            report(progress, (k + 1) / len(names))
    return [folder / n for n in names]
