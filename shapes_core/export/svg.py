"""SVG: one SMIL-animated file, a folder of one static file per frame, or one static file of one Inkscape layer
per frame (``viewBox="0 0 W H"``).

The animated and the layered SVG hold every frame (the path's ``values``; the layers), but the writers do not: the
document is laid out by ElementTree with stand-ins for what grows with the frame count, and the frames are
written between its pieces as they are computed, so the file has the bytes ElementTree would write and the memory
stays flat with the frame count.
"""

from __future__ import annotations

import io
import os
import xml.etree.ElementTree as ET
from collections.abc import Iterator
from pathlib import Path
from typing import BinaryIO

import numpy as np
from numpy.typing import ArrayLike

from ..boundary_layout import BoundaryLayout
from ..errors import InvalidInputError
from ..render.style import RGBA, RenderStyle, color_to_hex
from ._atomic import export_dir, export_file
from ._common import ProgressFn, StopFn, frame_names, report
from .checked import CheckedExport, check_writer_args

_SVG_NS = "http://www.w3.org/2000/svg"
_INKSCAPE_NS = "http://www.inkscape.org/namespaces/inkscape"
_CALC_MODES = ("linear", "discrete")


def _path_data(outlines: np.ndarray, layout: BoundaryLayout | None = None) -> list[str]:
    """SVG path data ``M x,y L x,y ... Z`` for each frame of (F, N, 2), one subpath per boundary of ``layout``;
    same commands in every frame."""
    counts = [outlines.shape[1]] if layout is None else list(layout.counts)
    template = " ".join("M%.2f,%.2f" + " L%.2f,%.2f" * (n - 1) + " Z" for n in counts)
    return [template % tuple(frame.ravel()) for frame in outlines]


def _frame_path_data(outline: np.ndarray, layout: BoundaryLayout | None = None) -> str:
    """:func:`_path_data` of one frame (N, 2)."""
    return _path_data(outline[None], layout)[0]


_SVG_FILL_RULES = {"non-zero": "nonzero", "even-odd": "evenodd"}


def _svg_root(size: tuple[int, int], style: RenderStyle) -> tuple[ET.Element, ET.Element]:
    """An ``<svg>`` element (``viewBox="0 0 W H"``, the render convention) with background and an empty path."""
    root = _svg_canvas(size, style)
    return root, _add_path(root, style)


def _svg_canvas(size: tuple[int, int], style: RenderStyle, namespaces: dict[str, str] | None = None) -> ET.Element:
    """An ``<svg>`` element (``viewBox="0 0 W H"``) with the background rectangle, if any, declaring the SVG
    namespace and ``namespaces`` (``{prefix: uri}``)."""
    w, h = size
    declared = {"xmlns": _SVG_NS, **{f"xmlns:{prefix}": uri for prefix, uri in (namespaces or {}).items()}}
    root = ET.Element("svg", declared, width=str(w), height=str(h), viewBox=f"0 0 {w} {h}")
    if style.background is not None:
        rect = ET.SubElement(root, "rect", x="0", y="0", width=str(w), height=str(h))
        _paint(rect, "fill", style.background)
    return root


def _add_path(parent: ET.Element, style: RenderStyle) -> ET.Element:
    """An empty ``<path>`` in ``parent``, painted with the style's fill, fill rule and outline."""
    shape = ET.SubElement(parent, "path", {"fill-rule": _SVG_FILL_RULES[style.fill_rule]})
    _paint(shape, "fill", style.fill)
    if style.outline is not None and style.outline_width > 0:
        _paint(shape, "stroke", style.outline)
        shape.set("stroke-width", f"{style.outline_width:g}")
        shape.set("stroke-linejoin", "round")
    else:
        shape.set("stroke", "none")
    return shape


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
    n = checked.n_frames
    with export_file(path, should_stop) as tmp, open(tmp, "wb") as out:
        frames = (_frame_path_data(outline, checked.layout) for outline in checked.outline_frames(should_stop))
        first = next(frames)
        root, shape = _svg_root(checked.size, checked.style)
        shape.set("d", first)
        ET.SubElement(
            shape,
            "animate",
            attributeName="d",
            dur=f"{n / checked.fps:.6g}s",
            values=_VALUES,
            keyTimes=_KEY_TIMES,
            calcMode=calc_mode,
            repeatCount="indefinite" if checked.loop == 0 else str(checked.loop),
            fill="freeze",
        )
        head, middle, tail = _pieces(root)
        out.write(head)
        last = _write_values(out, first, frames, n, progress)
        if calc_mode == "linear":  # the last frame once more, at key time 1
            out.write(b";" + last.encode("ascii"))
        out.write(middle)
        for lo in range(0, n, 4096):
            key_times = ";".join(f"{k / n:.6g}" for k in range(lo, min(n, lo + 4096)))
            out.write(((";" if lo else "") + key_times).encode())
        if calc_mode == "linear":
            out.write(b";1")
        out.write(tail)
        report(progress, 1.0)
    return path


#: stand-ins for the animated path's values and key times in the laid-out document (no colour or number
#: of an SVG attribute can contain them)
_VALUES, _KEY_TIMES = "@values@", "@keyTimes@"


def _pieces(root: ET.Element) -> tuple[bytes, bytes, bytes]:
    """The document as ElementTree writes it, cut at the stand-ins: before the values, between the values and
    the key times, after the key times."""
    buffer = io.BytesIO()
    ET.ElementTree(root).write(buffer, encoding="utf-8", xml_declaration=True)
    head, rest = buffer.getvalue().split(_VALUES.encode(), 1)
    middle, tail = rest.split(_KEY_TIMES.encode(), 1)
    return head, middle, tail


def _write_values(out: BinaryIO, first: str, frames: Iterator[str], n: int, progress: ProgressFn) -> str:
    """Write the frames' path data joined by ``;`` (``first``, then ``frames``); returns the last."""
    last = first
    out.write(first.encode("ascii"))
    report(progress, 0.9 / n)
    for k, data in enumerate(frames, start=2):
        out.write(b";" + data.encode("ascii"))
        last = data
        report(progress, 0.9 * k / n)
    return last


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
    names = frame_names(checked.n_frames, "svg")
    with export_dir(folder, r"frame-\d+\.svg", should_stop) as tmp:
        for k, outline in enumerate(checked.outline_frames(should_stop)):
            root, shape = _svg_root(checked.size, checked.style)
            shape.set("d", _frame_path_data(outline, checked.layout))
            _write_xml(root, tmp / names[k])
            report(progress, (k + 1) / len(names))
    return [folder / n for n in names]


# ---------------------------------------------------------------------------------------------- layered
def write_svg_layers(
    path: os.PathLike[str] | str,
    outlines: ArrayLike,
    size: tuple[int, int],
    style: RenderStyle = RenderStyle(),
    layout: BoundaryLayout | None = None,
    progress: ProgressFn = None,
    should_stop: StopFn = None,
) -> Path:
    """Write one static SVG whose every frame is an Inkscape layer (atomically), for editing the frames.

    Layer ``k`` is ``<g inkscape:groupmode="layer" inkscape:label="frame 0001" id="frame-0001">`` (4 digits, more
    from 10000 frames on, as the per-frame files are numbered) holding the frame's path, drawn as
    :func:`write_svg_frames` draws it; only the first layer is shown (the others have ``style="display:none"``).
    The background rectangle, if any, is drawn once, under the layers. Inkscape shows the layers as layers; an
    editor that knows no Inkscape layers sees one group a frame.

    Parameters
    ----------
    path : str or PathLike
        Target ``.svg`` file.
    outlines : array_like of shape (F, N, 2)
        One closed polygon per frame (or the boundaries of ``layout`` one after another).
    size : tuple of int
        ``(W, H)``; the viewBox is ``0 0 W H``, the coordinates of the raster formats.
    style : RenderStyle, optional
        Colours, fill rule and outline; no background rectangle when ``background`` is None (transparent).
    layout : BoundaryLayout, optional
        Frames of several boundaries: each frame's path has one subpath per boundary, filled by
        ``style.fill_rule``.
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
        When the file cannot be written (an existing one is then left untouched).
    Cancelled
        When ``should_stop()`` returns True (nothing is left behind).
    """
    checked = check_writer_args(outlines, size, style=style, layout=layout)
    return write_checked_layered(Path(path), checked, progress, should_stop)


def write_checked_layered(
    path: Path, checked: CheckedExport, progress: ProgressFn = None, should_stop: StopFn = None
) -> Path:
    """:func:`write_svg_layers` of inputs already checked (they are not checked again).

    Parameters
    ----------
    path : pathlib.Path
    checked : CheckedExport
        Uses ``outlines``, ``size``, ``style`` and ``layout``.
    progress, should_stop : callable, optional

    Returns
    -------
    pathlib.Path
    """
    n = checked.n_frames
    ids = [name.removesuffix(".svg") for name in frame_names(n, "svg")]
    head, tail = _layered_pieces(checked.size, checked.style)
    with export_file(path, should_stop) as tmp, open(tmp, "wb") as out:
        out.write(head)
        for k, outline in enumerate(checked.outline_frames(should_stop)):
            layer = _layer(ids[k], visible=k == 0, style=checked.style)
            layer[0].set("d", _frame_path_data(outline, checked.layout))
            out.write(ET.tostring(layer, encoding="unicode").encode("utf-8"))
            report(progress, 0.99 * (k + 1) / n)
        out.write(tail)
    report(progress, 1.0)
    return path


def _layered_pieces(size: tuple[int, int], style: RenderStyle) -> tuple[bytes, bytes]:
    """The layered document as ElementTree writes it, without its layers: before them, after them."""
    root = _svg_canvas(size, style, {"inkscape": _INKSCAPE_NS})
    stand_in = ET.SubElement(root, "layers")  # where the layers go: after the background
    buffer = io.BytesIO()
    ET.ElementTree(root).write(buffer, encoding="utf-8", xml_declaration=True)
    head, tail = buffer.getvalue().split(ET.tostring(stand_in), 1)
    return head, tail


def _layer(layer_id: str, *, visible: bool, style: RenderStyle) -> ET.Element:
    """An Inkscape layer ``layer_id`` (``frame-0001``: labelled ``frame 0001``) holding an empty styled path."""
    label = layer_id.replace("-", " ")
    layer = ET.Element("g", {"inkscape:groupmode": "layer", "inkscape:label": label, "id": layer_id})
    if not visible:
        layer.set("style", "display:none")
    _add_path(layer, style)
    return layer
