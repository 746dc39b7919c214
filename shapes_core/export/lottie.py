"""Lottie: the frames as a dotLottie file (``.lottie``), an animation of path shapes for the web and mobile Lottie
players.

A dotLottie file (the dotLottie 1.0 layout) is a zip archive of ``manifest.json``, which lists the animations and
how to play them, and ``animations/<id>.json``, the Lottie animation itself: here one shape layer whose group
holds one path shape per boundary, its keyframes the frames, over a solid layer for the background.

The animation holds every frame, but the writer does not: the document is laid out by :mod:`json` with a
stand-in for each path's keyframes, the keyframes are spooled to one temporary file a path (anonymous, next to the
target) as the frames are computed, and the pieces are then copied into the archive, so the memory stays flat with
the frame count.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import tempfile
import zipfile
from collections.abc import Sequence
from pathlib import Path
from typing import BinaryIO

import numpy as np
from numpy.typing import ArrayLike

from ..boundary_layout import BoundaryLayout
from ..render.style import RGBA, RenderStyle, color_to_hex
from ._atomic import export_file
from ._common import ProgressFn, StopFn, report
from .checked import CheckedExport, check_writer_args

#: the Lottie (Bodymovin) version the animation follows
LOTTIE_VERSION = "5.7.0"
#: the animation's id in the archive (``animations/morph.json``) and in its manifest
ANIMATION_ID = "morph"
#: Lottie's fill rule (``r``) of each of :data:`shapes_core.render.style.FILL_RULES`
_LOTTIE_FILL_RULES = {"non-zero": 1, "even-odd": 2}
#: Lottie's round line cap and join (``lc``, ``lj``), as the SVG exports' ``stroke-linejoin="round"``
_ROUND = 2
#: Lottie's layer types (``ty``)
_SOLID_LAYER, _SHAPE_LAYER = 1, 4


# ---------------------------------------------------------------------------------------------- public
def write_lottie(
    path: os.PathLike[str] | str,
    outlines: ArrayLike,
    size: tuple[int, int],
    fps: float = 24.0,
    style: RenderStyle = RenderStyle(),
    loop: int = 0,
    layout: BoundaryLayout | None = None,
    progress: ProgressFn = None,
    should_stop: StopFn = None,
) -> Path:
    """Write the frames as a dotLottie animation (atomically): a path shape whose vertices change every frame.

    The animation (``animations/morph.json`` in the archive) runs from frame ``ip = 0`` to ``op = F`` at
    ``fr = fps``, ``w`` x ``h`` = ``size``. Its shape layer holds one group: a path shape (``"ty": "sh"``) per
    boundary, the fill (``"fl"``: colour, opacity, fill rule) and, with an outline, the stroke (``"st"``, above
    the fill). Each path has one keyframe per frame, at frame ``k``, of the frame's polygon (``"c": true``, zero
    tangents). A background is a solid layer (``"ty": 1``) under it; a transparent one is no layer.

    The keyframes are **hold** keyframes (``"h": 1``): frame ``k`` is shown from ``k / fps`` to ``(k + 1) / fps``
    exactly, as in every other format, and nothing but the morph's own frames is ever shown. Linear keyframes
    would make the players blend consecutive frames point by point, shapes that are not on the morph (its path
    is a geodesic of shape space, not a straight line of the points); for smoother playback export more frames.

    Parameters
    ----------
    path : str or PathLike
        Target ``.lottie`` file.
    outlines : array_like of shape (F, N, 2)
        One closed polygon per frame (or the boundaries of ``layout`` one after another), in output pixels;
        Lottie's y axis points down like the frames', so they are written as they are, to 1/100 pixel.
    size : tuple of int
        ``(W, H)``.
    fps : float, optional
        Frames per second (``fr``). Default 24.
    style : RenderStyle, optional
        Fill colour and rule, outline, background (None: transparent).
    loop : int, optional
        Number of plays, 0 = forever. Lottie stores no count: the manifest's ``loop`` is true for 0 and false
        otherwise (the player plays once); a player that is told to loop loops anyway.
    layout : BoundaryLayout, optional
        Frames of several boundaries: one path shape a boundary in the same group, so that the fill rule cuts
        the holes.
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
    checked = check_writer_args(outlines, size, fps=fps, style=style, loop=loop, layout=layout)
    return write_checked_lottie(Path(path), checked, progress, should_stop)


def write_checked_lottie(
    path: Path, checked: CheckedExport, progress: ProgressFn = None, should_stop: StopFn = None
) -> Path:
    """:func:`write_lottie` of inputs already checked (they are not checked again).

    Parameters
    ----------
    path : pathlib.Path
    checked : CheckedExport
        Uses ``outlines``, ``size``, ``style``, ``fps``, ``loop`` and ``layout``.
    progress, should_stop : callable, optional

    Returns
    -------
    pathlib.Path
    """
    counts = [checked.n_points] if checked.layout is None else [int(c) for c in checked.layout.counts]
    pieces = _animation_pieces(checked, len(counts))
    with export_file(path, should_stop) as tmp, contextlib.ExitStack() as stack:
        spools = [
            stack.enter_context(tempfile.TemporaryFile(dir=tmp.parent, prefix=f".{path.name}.", suffix=".part"))
            for _ in counts
        ]
        sizes = _spool_keyframes(spools, counts, checked, progress, should_stop)
        with zipfile.ZipFile(tmp, "w") as archive:
            archive.writestr(_entry("manifest.json"), json.dumps(_manifest(checked.loop), indent=2))
            _write_animation(archive, pieces, spools, sizes)
    report(progress, 1.0)
    return path


def _manifest(loop: int) -> dict:
    """The dotLottie 1.0 ``manifest.json`` of the one animation :data:`ANIMATION_ID`, played at once, at normal
    speed, forwards, in a loop when ``loop`` is 0 (forever)."""
    animation = {"id": ANIMATION_ID, "autoplay": True, "loop": loop == 0, "speed": 1, "direction": 1}
    return {"version": "1", "generator": "shapemorph", "animations": [animation]}


# ---------------------------------------------------------------------------------------------- the document
def _stand_in(b: int) -> str:
    """What stands for the keyframes of path ``b`` in the laid-out document (no other string of it is alike)."""
    return f"@keyframes-{b}@"


def _animation_pieces(checked: CheckedExport, n_paths: int) -> list[bytes]:
    """The animation's JSON, cut where the keyframes of each of the ``n_paths`` paths go (``n_paths + 1``)."""
    text = json.dumps(_animation(checked, n_paths), separators=(",", ":"))
    pieces = []
    for b in range(n_paths):
        piece, text = text.split(json.dumps(_stand_in(b)), 1)
        pieces.append(piece.encode("utf-8"))
    return [*pieces, text.encode("utf-8")]


def _animation(checked: CheckedExport, n_paths: int) -> dict:
    """The Lottie animation with stand-ins for the paths' keyframes (:func:`_stand_in`)."""
    (w, h), n = checked.size, checked.n_frames
    layers = [_shape_layer(checked.style, n_paths, n)]
    if checked.style.background is not None:
        layers.append(_solid_layer(checked.style.background, (w, h), n))
    header = {"v": LOTTIE_VERSION, "nm": "shapemorph", "fr": checked.fps, "ip": 0, "op": n, "w": w, "h": h}
    return {**header, "ddd": 0, "assets": [], "layers": layers}


def _static(value: object) -> dict:
    return {"a": 0, "k": value}


def _percent(colour: RGBA) -> float:
    """The alpha of ``colour`` as a Lottie opacity, 0..100."""
    return round(colour[3] * 100 / 255, 4)


def _colour(colour: RGBA) -> dict:
    """``colour`` as Lottie's RGBA in 0..1 (alpha 1: its alpha is the opacity, :func:`_percent`)."""
    return _static([c / 255 for c in colour[:3]] + [1])


def _layer(index: int, kind: int, name: str, n_frames: int, opacity: float = 100.0) -> dict:
    """What every layer has: index ``index``, type ``kind``, frames 0..``n_frames``, no transform."""
    transform = {
        "o": _static(opacity),
        "r": _static(0),
        "p": _static([0, 0, 0]),
        "a": _static([0, 0, 0]),
        "s": _static([100, 100, 100]),
    }
    return {
        "ddd": 0,
        "ind": index,
        "ty": kind,
        "nm": name,
        "sr": 1,
        "ks": transform,
        "ao": 0,
        "ip": 0,
        "op": n_frames,
        "st": 0,
        "bm": 0,
    }


def _shape_layer(style: RenderStyle, n_paths: int, n_frames: int) -> dict:
    """The shape layer: one group of the paths (keyframes :func:`_stand_in`), the stroke and the fill."""
    items: list[dict] = [
        {"ty": "sh", "nm": f"boundary {b + 1}", "ks": {"a": 1, "k": _stand_in(b)}} for b in range(n_paths)
    ]
    if style.outline is not None and style.outline_width > 0:
        items.append(
            {
                "ty": "st",
                "nm": "outline",
                "c": _colour(style.outline),
                "o": _static(_percent(style.outline)),
                "w": _static(style.outline_width),
                "lc": _ROUND,
                "lj": _ROUND,
            }
        )
    items.append(
        {
            "ty": "fl",
            "nm": "fill",
            "c": _colour(style.fill),
            "o": _static(_percent(style.fill)),
            "r": _LOTTIE_FILL_RULES[style.fill_rule],
        }
    )
    items.append(
        {
            "ty": "tr",
            "p": _static([0, 0]),
            "a": _static([0, 0]),
            "s": _static([100, 100]),
            "r": _static(0),
            "o": _static(100),
            "sk": _static(0),
            "sa": _static(0),
        }
    )
    group = {"ty": "gr", "nm": "morph", "it": items}
    return {**_layer(1, _SHAPE_LAYER, "morph", n_frames), "shapes": [group]}


def _solid_layer(background: RGBA, size: tuple[int, int], n_frames: int) -> dict:
    """The background: a solid layer of the frame's size, its alpha the layer's opacity."""
    layer = _layer(2, _SOLID_LAYER, "background", n_frames, opacity=_percent(background))
    return {**layer, "sc": color_to_hex(background), "sw": size[0], "sh": size[1]}


# ---------------------------------------------------------------------------------------------- the keyframes
def _keyframe_template(n_points: int) -> str:
    """``template % (k, x_1, y_1, ...)``: the hold keyframe at frame ``k`` of a closed polygon of ``n_points``
    vertices written to 1/100 pixel, as the SVG exports write them."""
    zeros = "[" + ",".join(["[0,0]"] * n_points) + "]"
    vertices = "[" + ",".join(["[%.2f,%.2f]"] * n_points) + "]"
    return '{"t":%d,"s":[{"c":true,"v":' + vertices + ',"i":' + zeros + ',"o":' + zeros + '}],"h":1}'


def _spool_keyframes(
    spools: Sequence[BinaryIO], counts: list[int], checked: CheckedExport, progress: ProgressFn, should_stop: StopFn
) -> list[int]:
    """Write the keyframes of path ``b`` (boundary ``b`` of each frame), a JSON array, to ``spools[b]``; returns
    the bytes of each, the spools rewound."""
    templates = [_keyframe_template(count) for count in counts]
    n = checked.n_frames
    for k, outline in enumerate(checked.outline_frames(should_stop)):
        boundaries = [outline] if checked.layout is None else checked.layout.split(outline)
        for spool, template, boundary in zip(spools, templates, boundaries):
            data = template % (k, *np.asarray(boundary).ravel())
            spool.write((b"," if k else b"[") + data.encode("ascii"))
        report(progress, 0.9 * (k + 1) / n)
    sizes = []
    for spool in spools:
        spool.write(b"]")
        sizes.append(spool.tell())
        spool.seek(0)
    return sizes


def _entry(name: str) -> zipfile.ZipInfo:
    """A deflated archive member ``name`` (fixed date, so that the same frames give the same bytes)."""
    info = zipfile.ZipInfo(name)
    info.compress_type = zipfile.ZIP_DEFLATED
    info.external_attr = 0o644 << 16
    return info


def _write_animation(
    archive: zipfile.ZipFile, pieces: list[bytes], spools: Sequence[BinaryIO], sizes: list[int]
) -> None:
    """Copy the animation into ``archive``: the pieces of the document with the spooled keyframes between them."""
    info = _entry(f"animations/{ANIMATION_ID}.json")
    info.file_size = sum(map(len, pieces)) + sum(sizes)  # zipfile decides on ZIP64 from it
    with archive.open(info, "w") as out:
        out.write(pieces[0])
        for spool, piece in zip(spools, pieces[1:]):
            shutil.copyfileobj(spool, out)
            out.write(piece)
