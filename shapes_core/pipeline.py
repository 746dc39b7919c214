"""Images to files: the end-to-end pipeline shared by ``shapemorph batch`` and the GUI's project export.

``keyframes_from_project`` extracts each keyframe's outline; ``to_output_pixels`` maps a morph's outlines
into a frame of the output size; ``render_project`` does everything and writes the file. Long steps take ``progress(fraction)`` / ``should_stop()`` and raise ``Cancelled``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .contours import extract_contour, load_image
from .errors import Cancelled, ContourError, ExportError
from .export import export
from .morph import Keyframe, Morph
from .project import Project
from .render import RenderStyle


def _noop(*_args):
    return None


def keyframes_from_project(project: Project, progress=None, should_stop=None) -> list[Keyframe]:
    """Extract the outline of every keyframe image of ``project``.

    Raises
    ------
    ContourError
        Naming the keyframe (number and file) whose image could not be used.
    """
    progress = progress or _noop
    keyframes = []
    for i, entry in enumerate(project.keyframes):
        if should_stop is not None and should_stop():
            raise Cancelled("cancelled while reading keyframes")
        ex = entry.extraction
        try:
            image = load_image(entry.image)
            xy = extract_contour(image, threshold=ex.threshold, invert=ex.invert, smoothing=ex.smoothing)
        except ContourError as exc:
            raise ContourError(f"keyframe {i + 1} ({entry.image}): {exc}") from None
        keyframes.append(Keyframe(outline=xy, time=entry.time, name=Path(entry.image).stem,
                                  image_size=(image.shape[1], image.shape[0])))
        progress((i + 1) / len(project.keyframes))
    return keyframes


def output_size(morph: Morph, size=None) -> tuple[int, int]:
    """The frame size: ``size`` if given, else the first keyframe image's size."""
    return tuple(size) if size is not None else tuple(morph.frame_size)


def to_output_pixels(morph: Morph, outlines, size) -> np.ndarray:
    """Map morph outlines into a frame of ``size``.

    The morph's coordinates are the pixels of a frame of ``morph.frame_size`` (the first keyframe image's
    size), with the keyframes in place (pose "keep") or centred at one size (pose "normalize"). They are
    scaled uniformly and centred into ``size``, so at the morph's own frame size they are unchanged and an
    export shows what the GUI's canvas shows.
    """
    outlines = np.asarray(outlines, dtype=float)
    w0, h0 = morph.frame_size
    w, h = size
    scale = min(w / w0, h / h0)
    offset = np.array([(w - scale * w0) / 2, (h - scale * h0) / 2])
    return outlines * scale + offset


def render_project(project: Project, out, stage=None, progress=None, should_stop=None) -> Path:
    """Extract, fit, evaluate, render and export ``project`` to ``out`` (format from the extension).

    ``stage(label)`` is called at the start of each step, ``progress(fraction)`` within it.
    """
    stage = stage or _noop
    progress = progress or _noop
    opts = project.output
    stage("reading keyframes")
    keyframes = keyframes_from_project(project, progress, should_stop)
    stage("fitting the path")
    morph = Morph(keyframes, project.settings, progress=progress, should_stop=should_stop)
    stage("computing frames")
    times = morph.frame_times(opts.frames)
    outlines = morph.outlines(times, progress=progress, should_stop=should_stop)
    size = output_size(morph, opts.size)
    pixels = to_output_pixels(morph, outlines, size)
    stage("rendering and writing")
    out = Path(out)
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ExportError(f"cannot create the folder {out.parent}: {exc.strerror or exc}") from None
    style = RenderStyle(fill=opts.fill, outline=opts.outline, background=opts.background)
    return export(out, pixels, times=times, size=size, fps=opts.fps, style=style, loop=opts.gif_loop,
                  ping_pong=opts.ping_pong, progress=progress, should_stop=should_stop)
