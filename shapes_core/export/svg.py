"""SVG: one SMIL-animated file, or a folder of one static file per frame (``viewBox="0 0 W H"``)."""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike

from ..errors import InvalidInputError
from ..render.style import RGBA, RenderStyle, color_to_hex
from ._atomic import export_dir, export_file
from ._common import ProgressFn, StopFn, check_stop, frame_names, report
from .checked import CheckedExport, check_writer_args

_SVG_NS = "http://www.w3.org/2000/svg"
_CALC_MODES = ("linear", "discrete")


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


def _paint(element: ET.Element, attr: str, colour: RGBA) -> None:
    element.set(attr, color_to_hex(colour))
    if colour[3] < 255:
        element.set(f"{attr}-opacity", f"{colour[3] / 255:.4g}")


def _write_xml(root: ET.Element, target: Path) -> None:
    ET.ElementTree(root).write(target, encoding="utf-8", xml_declaration=True)


# ---------------------------------------------------------------------------------------------- animated
def write_svg(
    path: os.PathLike[str] | str,
    outlines: ArrayLike,
    size: tuple[int, int],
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
    checked = check_writer_args(outlines, size, fps=fps, style=style, loop=loop)
    if calc_mode not in _CALC_MODES:
        raise InvalidInputError(f"calc_mode must be 'linear' or 'discrete'; got {calc_mode!r}")
    return write_checked_animated(Path(path), checked, progress, should_stop, calc_mode=calc_mode)


def write_checked_animated(
    path: Path,
    checked: CheckedExport,
    progress: ProgressFn = None,
    should_stop: StopFn = None,
    *,
    calc_mode: str = "linear",
) -> Path:
    """:func:`write_svg` of inputs already checked (they are not checked again, ``calc_mode`` included).

    Parameters
    ----------
    path : pathlib.Path
    checked : CheckedExport
        Uses ``outlines``, ``size``, ``style``, ``fps`` and ``loop``.
    progress, should_stop : callable, optional
    calc_mode : {'linear', 'discrete'}, optional

    Returns
    -------
    pathlib.Path
    """
    arr, n = checked.outlines, checked.outlines.shape[0]
    with export_file(path, should_stop) as tmp:
        data = []
        for k in range(n):
            check_stop(should_stop)
            data.extend(_path_data(arr[k : k + 1]))
            report(progress, 0.9 * (k + 1) / n)
        key_times = [f"{k / n:.6g}" for k in range(n)]
        if calc_mode == "linear":
            data.append(data[-1])
            key_times.append("1")
        root, shape = _svg_root(checked.size, checked.style)
        shape.set("d", data[0])
        ET.SubElement(
            shape,
            "animate",
            attributeName="d",
            dur=f"{n / checked.fps:.6g}s",
            values=";".join(data),
            keyTimes=";".join(key_times),
            calcMode=calc_mode,
            repeatCount="indefinite" if checked.loop == 0 else str(checked.loop),
            fill="freeze",
        )
        _write_xml(root, tmp)
        report(progress, 1.0)
    return path


# ---------------------------------------------------------------------------------------------- per frame
def write_svg_frames(
    folder: os.PathLike[str] | str,
    outlines: ArrayLike,
    size: tuple[int, int],
    style: RenderStyle = RenderStyle(),
    progress: ProgressFn = None,
    should_stop: StopFn = None,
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
    checked = check_writer_args(outlines, size, style=style)
    return write_checked_frames(Path(folder), checked, progress, should_stop)


def write_checked_frames(
    folder: Path, checked: CheckedExport, progress: ProgressFn = None, should_stop: StopFn = None
) -> list[Path]:
    """:func:`write_svg_frames` of inputs already checked (they are not checked again).

    Parameters
    ----------
    folder : pathlib.Path
        The folder itself (:func:`shapes_core.export.export` passes ``x`` for a target ``x.svg``).
    checked : CheckedExport
        Uses ``outlines``, ``size`` and ``style``.
    progress, should_stop : callable, optional

    Returns
    -------
    list of pathlib.Path
        The F files written.
    """
    arr = checked.outlines
    names = frame_names(arr.shape[0], "svg")
    with export_dir(folder, r"frame-\d+\.svg", should_stop) as tmp:
        for k in range(arr.shape[0]):
            check_stop(should_stop)
            root, shape = _svg_root(checked.size, checked.style)
            shape.set("d", _path_data(arr[k : k + 1])[0])
            _write_xml(root, tmp / names[k])
            report(progress, (k + 1) / len(names))
    return [folder / n for n in names]
