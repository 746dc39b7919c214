"""Images to files: the end-to-end pipeline shared by ``shapemorph batch`` and the GUI's project export.

``extract_outline`` (:mod:`.tracing`) extracts one keyframe image's outline with its options (the GUI uses it, so both
trace the same outlines); ``keyframes_from_project`` extracts each keyframe's outline; ``to_output_pixels``
maps a morph's outlines into a frame of the output size; ``render_project`` does everything and writes the
file, and fills in a :class:`RenderReport`: the keyframes that face the other way
(:func:`shapes_core.mirror.mirror_hints`) and the frames whose outline crosses itself
(:func:`shapes_core.polygon.crossing_frames`), which ``crossing_summary`` puts in one line. Long steps take
``progress(fraction)`` / ``should_stop()`` and raise ``Cancelled``.

:func:`export_morph` is the one export path of a fitted morph: ``shapemorph batch`` (through
:func:`write_project`) and the desktop app's export (``app/gui/compute.py``) both call it. Its frames stream end
to end: the outlines are computed in chunks as the writer asks for them
(:class:`~shapes_core.export.stream.FrameOutlines`), checked for crossings and for reaching outside the output
frame chunk by chunk, and dropped once written, so the memory does not grow with the frame count.
"""

from __future__ import annotations

import errno
import os
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike

from .artwork_morph import AnyMorph, ArtworkMorph, fit_morph
from .atomic import check_no_symlink_loop
from .boundary_layout import BoundaryLayout, holes_outside
from .cancel import ProgressFn, StopFn, check_stop
from .contours import load_image
from .errors import Cancelled, ContourError, ExportError, ShapeMorphError
from .export import check_export_memory, export, format_entry_for_path
from .export.registry import DEFAULT_SVG_MODE
from .export.stream import CHUNK, FrameOutlines
from .forked_call import beside, can_fork
from .limits import DEFAULT_LIMITS, Limits
from .mirror import MirrorHint, mirror_hints
from .morph import Keyframe
from .morphing.segment_report import SegmentReport
from .outline_edit import apply_outline_edit
from .polygon import crossing_frames
from .project import IMAGE_FILL, KeyframeEntry, OutputOptions, Project, framed_size
from .render.artwork_texture import morph_pictures
from .render.style import DEFAULT_FILL, RenderStyle
from .svg_input import is_svg, read_svg_artwork, render_svg
from .topology import Artwork
from .tracing import extract_keyframe_artwork, extract_outline


def _noop(*_args: object) -> None:
    return None


def keyframes_from_project(
    project: Project, progress: ProgressFn = None, should_stop: StopFn = None, limits: Limits = DEFAULT_LIMITS
) -> list[Keyframe]:
    """Extract the outline of every keyframe image of ``project`` (its main part's outer boundary).

    Raises
    ------
    ContourError
        Naming the keyframe (number and file) whose image could not be used.
    """
    return _extract(project, progress, should_stop, limits, artwork=False)[0]


def extract_keyframes(
    project: Project, progress: ProgressFn = None, should_stop: StopFn = None, limits: Limits = DEFAULT_LIMITS
) -> tuple[list[Keyframe], list[Artwork] | None]:
    """Extract every keyframe of ``project``: its outline (the main part's outer boundary), and, unless the
    project's ``main_part_only``, every part and hole (:func:`~shapes_core.topology.extract_artwork`).

    Returns
    -------
    keyframes : list of Keyframe
    artworks : list of Artwork, or None
        None with ``main_part_only``.

    Raises
    ------
    ContourError
        Naming the keyframe (number and file) whose image could not be used.
    """
    return _extract(project, progress, should_stop, limits, artwork=not project.settings.main_part_only)


def _extract(
    project: Project, progress: ProgressFn, should_stop: StopFn, limits: Limits, artwork: bool
) -> tuple[list[Keyframe], list[Artwork] | None]:
    progress = progress or _noop
    keyframes, artworks = [], []
    for i, entry in enumerate(project.keyframes):
        check_stop(should_stop, "cancelled while reading keyframes")
        ex = entry.extraction
        try:
            if is_svg(entry.image):  # the drawing's own geometry, not a raster of it
                art = read_svg_artwork(entry.image, mirror=bool(ex.mirror), max_pixels=limits.image_pixels)
                image_size, xy = art.image_size, art.parts[0].outer
            else:
                image = load_image(entry.image, max_pixels=limits.image_pixels)
                image_size = (image.shape[1], image.shape[0])
                if artwork:
                    art = extract_keyframe_artwork(image, ex, max_pixels=limits.image_pixels)
                    xy = art.parts[0].outer
                else:
                    xy = extract_outline(image, ex, max_pixels=limits.image_pixels)
            if entry.edited_outline:  # drawn by hand: it replaces the traced main outline
                xy, edited = apply_outline_edit(xy, art if artwork else None, entry.edited_outline)
                if artwork and edited is not None:
                    art = edited
            if artwork:
                artworks.append(art)
        except ContourError as exc:
            raise ContourError(f"keyframe {i + 1} ({entry.image}): {exc}") from None
        keyframes.append(
            Keyframe(
                outline=xy,
                time=entry.time,
                name=Path(entry.image).stem,
                image_size=image_size,
                hold=entry.hold,
                ease=entry.ease,
                ease_out=entry.ease_out,
                pins=entry.pin_array(),
                tension=entry.tension,
                continuity=entry.continuity,
                bias=entry.bias,
            )
        )
        progress((i + 1) / len(project.keyframes))
    return keyframes, (artworks if artwork else None)


def keyframe_picture(entry: KeyframeEntry, limits: Limits = DEFAULT_LIMITS) -> np.ndarray:
    """A keyframe's image as RGB uint8 (H, W, 3), flipped like its outline when it is mirrored (the picture
    morph's source; an SVG keyframe drawn at its document size)."""
    if is_svg(entry.image):
        art = read_svg_artwork(entry.image, max_pixels=limits.image_pixels)
        return render_svg(entry.image, art.image_size, mirror=bool(entry.extraction.mirror))
    image = load_image(entry.image, max_pixels=limits.image_pixels)
    if image.ndim == 2:
        image = image[..., None]
    rgb = image[..., :3] if image.shape[2] >= 3 else np.repeat(image[..., :1], 3, axis=2)
    if entry.extraction.mirror:
        rgb = rgb[:, ::-1]
    return np.ascontiguousarray(np.clip(np.rint(rgb * 255), 0, 255).astype(np.uint8))


def output_size(morph: AnyMorph, size: Sequence[int] | None = None, margin: int = 0) -> tuple[int, int]:
    """The frame size: ``size`` if given, else the morph's frame (the union of the keyframe images'
    rectangles) grown by ``margin`` pixels on every side."""
    if size is not None:
        w, h = size
        return int(w), int(h)
    return framed_size(morph.frame_size, margin)


def to_output_pixels(morph: AnyMorph, outlines: ArrayLike, size: tuple[int, int], margin: int = 0) -> np.ndarray:
    """Map morph outlines into a frame of ``size``.

    The morph's coordinates are the pixels of a frame of ``morph.frame_size`` (the union of the keyframe
    images' rectangles), with the keyframes in place (pose "keep") or centred at one size (pose "normalize").
    That frame grown by ``margin`` pixels on every side (the outlines moved by ``margin`` right and down) is
    scaled uniformly and centred into ``size``, so at the morph's own frame size with no margin they are
    unchanged and an export shows what the GUI's canvas shows.
    """
    outlines = np.asarray(outlines, dtype=float)
    w0, h0 = output_size(morph, None, margin)
    w, h = size
    scale = _output_scale(morph, size, margin)
    offset = np.array([(w - scale * w0) / 2, (h - scale * h0) / 2]) + scale * margin
    return outlines * scale + offset


def _output_scale(morph: AnyMorph, size: tuple[int, int], margin: int) -> float:
    """Output pixels per morph pixel of :func:`to_output_pixels`."""
    w0, h0 = output_size(morph, None, margin)
    return min(size[0] / w0, size[1] / h0)


def frames_outside(pixels: ArrayLike, size: tuple[int, int]) -> np.ndarray:
    """How far each frame's outline reaches outside a frame of ``size``: shape (F,), pixels, 0 when inside.

    ``pixels`` (F, M, 2) are outlines in output pixels (:func:`to_output_pixels`); the largest distance of a
    point beyond any of the four edges counts.
    """
    pts = np.asarray(pixels, dtype=float)
    w, h = size
    lo, hi = pts.min(axis=1), pts.max(axis=1)
    beyond = np.stack([-lo[:, 0], -lo[:, 1], hi[:, 0] - w, hi[:, 1] - h], axis=1)
    return np.maximum(beyond.max(axis=1), 0.0)


def outside_summary(outside: ArrayLike, scale: float = 1.0, margin: int = 0, limit: int = 10) -> str | None:
    """One line about the frames that reach outside the output frame, or None when every frame is inside.

    ``outside`` is :func:`frames_outside` (output pixels); ``scale`` is the output pixels per morph pixel and
    ``margin`` the margin already used, so that the line can name the margin that holds every frame:
    ``"31 of 61 frames reach outside the output frame, by up to 145 px: 2-18, 29-31; margin 146 holds them"``.
    Less than half a pixel does not count (antialiasing stays inside).
    """
    over = np.asarray(outside, dtype=float).reshape(-1)
    bad = np.flatnonzero(over > OUTSIDE_TOLERANCE)
    if bad.size == 0:
        return None
    worst = float(over.max())
    needed = margin + int(np.ceil(worst / scale))
    return (
        f"{bad.size} of {over.size} frames reach outside the output frame, by up to {int(np.ceil(worst))} px: "
        f"{frame_ranges(bad + 1, limit)}; margin {needed} holds them"
    )


#: pixels a frame may reach beyond the output frame's edge before it counts as outside
OUTSIDE_TOLERANCE = 0.5


@dataclass
class RenderReport:
    """What :func:`render_project` found besides the frames (filled in as it goes).

    Attributes
    ----------
    mirror_hints : list of MirrorHint
        Keyframes that match their predecessor clearly better mirrored (indices are keyframe positions).
    mirror_messages : list of str
        The user-facing sentence of each hint.
    crossing : ndarray of shape (F,), bool, or None
        Which computed frames have an outline that crosses itself (None until the frames are computed).
    outside : ndarray of shape (F,) or None
        How far each frame reaches outside the output frame, in output pixels (:func:`frames_outside`; None
        until the frames are placed); ``outside_scale`` (output pixels per morph pixel) and ``margin`` (the
        project's) let :attr:`outside_summary` name the margin that holds every frame.
    path : Path or None
        What was written.
    n_frames : int or None
        How many frames were computed (the project's count, or the morph's default one).
    segments : list of SegmentReport
        The morph's per-segment report (:attr:`~shapes_core.morph.Morph.segment_report`), after the fit.
    holes_outside : ndarray of shape (F,), bool, or None
        Artwork with holes: which computed frames have a hole reaching outside its part
        (:func:`~shapes_core.boundary_layout.holes_outside`); None for one outline a frame.
    """

    mirror_hints: list[MirrorHint] = field(default_factory=list)
    mirror_messages: list[str] = field(default_factory=list)
    crossing: np.ndarray | None = None
    path: Path | None = None
    n_frames: int | None = None
    outside: np.ndarray | None = None
    outside_scale: float = 1.0
    margin: int = 0
    segments: list[SegmentReport] = field(default_factory=list)
    holes_outside: np.ndarray | None = None

    @property
    def segment_messages(self) -> list[str]:
        """The sentence of every segment that folds or whose fit was tempered (see :attr:`segments`)."""
        return [s.message for s in self.segments if s.folds or s.tempered]

    @property
    def crossing_summary(self) -> str | None:
        """:func:`crossing_summary` of :attr:`crossing` (None before the frames were computed)."""
        return None if self.crossing is None else crossing_summary(self.crossing)

    @property
    def holes_summary(self) -> str | None:
        """One line about the frames with a hole outside its part, or None where no frame has one (or the
        frames have no holes)."""
        if self.holes_outside is None or not self.holes_outside.any():
            return None
        bad = np.flatnonzero(self.holes_outside) + 1
        n = len(self.holes_outside)
        verb = "has" if len(bad) == 1 else "have"
        return f"{len(bad)} of {n} frame{'s' if n != 1 else ''} {verb} a hole outside its part: {frame_ranges(bad)}"

    @property
    def outside_summary(self) -> str | None:
        """:func:`outside_summary` of :attr:`outside`: None before the frames were placed, or when every
        frame is inside the output frame."""
        return None if self.outside is None else outside_summary(self.outside, self.outside_scale, self.margin)


def project_mirror_hints(
    project: Project, keyframes: Sequence[Keyframe], should_stop: StopFn = None, progress: ProgressFn = None
) -> tuple[list[MirrorHint], list[str]]:
    """:func:`~shapes_core.mirror.mirror_hints` of a project's extracted keyframes, with their messages.

    Uses the project's ``n_samples``, ``elastic`` and turn limit (``rotation_limit``); the messages say when
    the keyframe is mirrored already. An outline the comparison cannot use gives no hint (the fit reports it).
    """
    try:
        hints = mirror_hints(
            [k.outline for k in keyframes],
            [k.name for k in keyframes],
            n_samples=project.settings.n_samples,
            elastic=project.settings.elastic,
            max_rotation=project.settings.rotation_limit,
            should_stop=should_stop,
            progress=progress,
        )
    except Cancelled:
        raise
    except ShapeMorphError:
        return [], []
    messages = [h.message(mirrored=project.keyframes[h.index].extraction.mirror) for h in hints]
    return hints, messages


def _report_mirror_hints(
    report: RenderReport, found: tuple[list[MirrorHint], list[str]], warn: Callable[[str], None] | None
) -> None:
    report.mirror_hints, report.mirror_messages = found
    for message in report.mirror_messages:
        (warn or _noop)(message)


def frame_ranges(frames: Iterable[int], limit: int = 10) -> str:
    """1-based frame numbers as compressed ranges: ``[17, 18, 19, 20, 25]`` -> ``"17-20, 25"``.

    At most ``limit`` items (a range counts as one) are listed, then ``", ..."``.
    """
    numbers = sorted({int(f) for f in frames})
    items = []
    i = 0
    while i < len(numbers):
        j = i
        while j + 1 < len(numbers) and numbers[j + 1] == numbers[j] + 1:
            j += 1
        items.append(str(numbers[i]) if i == j else f"{numbers[i]}-{numbers[j]}")
        i = j + 1
    if len(items) > limit:
        items = items[:limit] + ["..."]
    return ", ".join(items)


def crossing_summary(crossing: ArrayLike, limit: int = 10) -> str:
    """One line about the frames whose outline crosses itself.

    ``crossing`` is the (F,) bool array of :func:`shapes_core.polygon.crossing_frames`; frames are numbered
    from 1 in the line, as in the interface: ``"2 of 61 frames have an outline that crosses itself: 17, 18"``,
    or ``"no frame's outline crosses itself"``.
    """
    flags = np.asarray(crossing, bool).reshape(-1)
    bad = np.flatnonzero(flags) + 1
    if not len(bad):
        return "no frame's outline crosses itself"
    verb = "has" if len(bad) == 1 else "have"
    return (
        f"{len(bad)} of {len(flags)} frame{'s' if len(flags) != 1 else ''} {verb} an outline that crosses "
        f"itself: {frame_ranges(bad, limit)}"
    )


def render_project(
    project: Project,
    out: os.PathLike[str] | str,
    stage: Callable[[str], None] | None = None,
    progress: ProgressFn = None,
    should_stop: StopFn = None,
    *,
    report: RenderReport | None = None,
    warn: Callable[[str], None] | None = None,
    limits: Limits = DEFAULT_LIMITS,
    compare_beside: bool = False,
    svg_mode: str = DEFAULT_SVG_MODE,
) -> Path:
    """Extract, fit, evaluate, render and export ``project`` to ``out`` (format from the extension; an SVG in
    ``svg_mode``: animated, per-frame or layered).

    ``stage(label)`` is called at the start of each step, ``progress(fraction)`` within it.

    Parameters
    ----------
    report : RenderReport, optional
        Filled in as the steps run: the mirror hints after extraction, the crossing frames after the frames
        are computed, the path at the end (so what was found survives a later failure).
    warn : callable, optional
        ``warn(message)`` once per mirror hint, right after extraction (before the long steps).
    limits : Limits, optional
        Resource limits (:mod:`shapes_core.limits`): image pixels, export memory.
    compare_beside : bool, optional
        Compare the keyframes with their mirror images in a forked process while the path is fitted (the
        hints then come after the fit); for a caller that has a core to spare. See :func:`fit_project`.

    Returns
    -------
    Path
        What was written.
    """
    stage = stage or _noop
    progress = progress or _noop
    report = RenderReport() if report is None else report
    morph, times = fit_project(
        project,
        out,
        stage,
        progress,
        should_stop,
        report=report,
        warn=warn,
        limits=limits,
        compare_beside=compare_beside,
    )
    stage("computing frames")  # and writing them: the frames stream to the file as they are computed
    return write_project(
        project, morph, times, None, out, progress, should_stop, report=report, limits=limits, svg_mode=svg_mode
    )


def fit_project(
    project: Project,
    out: os.PathLike[str] | str,
    stage: Callable[[str], None] | None = None,
    progress: ProgressFn = None,
    should_stop: StopFn = None,
    *,
    report: RenderReport | None = None,
    warn: Callable[[str], None] | None = None,
    limits: Limits = DEFAULT_LIMITS,
    compare_beside: bool = False,
) -> tuple[AnyMorph, np.ndarray]:
    """The first steps of :func:`render_project`: extract, check for mirrored keyframes, fit, and check that
    the export to ``out`` fits in memory. Returns the morph and the times of its frames.

    With ``compare_beside`` the mirror check runs in a forked process while the path is fitted
    (:mod:`shapes_core.forked_call`; where no process can be forked, before the fit as without it), and its
    warnings come after the fit.

    With :func:`write_project`, and the frames evaluated in between (in chunks, possibly elsewhere:
    ``morph.outlines(times[a:b])``; a :class:`~shapes_core.morph.Morph` pickles), this is
    :func:`render_project` split for a distributed run; without the frames, :func:`write_project` computes
    them itself as they are written.
    """
    stage = stage or _noop
    report = RenderReport() if report is None else report
    opts = project.output
    stage("reading keyframes")
    keyframes, artworks = extract_keyframes(project, progress, should_stop, limits)
    pairs = [entry.boundary_pairs for entry in project.keyframes]
    compare = len(keyframes) >= 2
    in_parallel = compare and compare_beside and can_fork()
    if compare and not in_parallel:
        stage("comparing keyframes")
        _report_mirror_hints(report, project_mirror_hints(project, keyframes, should_stop, progress), warn)
    stage("fitting the path")
    with beside(project_mirror_hints, project, keyframes, enabled=in_parallel) as hints:
        morph = fit_morph(keyframes, artworks, project.settings, progress, should_stop, pairs)
        report.segments = morph.segment_report
        if in_parallel:
            _report_mirror_hints(report, hints.result(), warn)
    times = opts.frame_times(morph)
    n_frames = report.n_frames = len(times)
    n_written = n_frames + max(0, n_frames - 2) if opts.ping_pong and n_frames > 2 else n_frames
    check_export_memory(
        format_entry_for_path(out),
        n_written,
        output_size(morph, opts.size, opts.margin),
        len(morph.keyframe_outlines[0]),
        limits.export_bytes,
    )  # before the frames are computed
    return morph, times


def write_project(
    project: Project,
    morph: AnyMorph,
    times: np.ndarray,
    outlines: ArrayLike | None,
    out: os.PathLike[str] | str,
    progress: ProgressFn = None,
    should_stop: StopFn = None,
    *,
    report: RenderReport | None = None,
    limits: Limits = DEFAULT_LIMITS,
    svg_mode: str = DEFAULT_SVG_MODE,
) -> Path:
    """The last step of :func:`render_project`: :func:`export_morph` of the project's output options, its
    keyframes' pictures for a picture fill. Returns what was written.

    ``outlines`` are the frames at ``times`` already computed (``(F, P, 2)``, e.g. in chunks on a cluster), or
    None: then they are computed in chunks as they are written.
    """
    opts = project.output
    pictures, inner = None, []
    if opts.fill == IMAGE_FILL:
        pictures = [keyframe_picture(entry, limits) for entry in project.keyframes]
        inner = [(i, np.array(e.interior_pins, float)) for i, e in enumerate(project.keyframes) if e.interior_pins]
    given = None if outlines is None else np.asarray(outlines, dtype=float)
    return export_morph(
        morph,
        times,
        opts,
        out,
        frames=None if given is None else (lambda lo, hi: given[lo:hi]),
        pictures=pictures,
        interior_pins=inner,
        svg_mode=svg_mode,
        progress=progress,
        should_stop=should_stop,
        report=report,
        limits=limits,
    )


#: ``frames(lo, hi)``: the morph's outlines (frame coordinates) of frames ``lo <= k < hi`` of an export's times
MorphFrames = Callable[[int, int], np.ndarray]


def export_morph(
    morph: AnyMorph,
    times: ArrayLike,
    output: OutputOptions,
    out: os.PathLike[str] | str,
    *,
    frames: MorphFrames | None = None,
    frame_range: tuple[int, int] | None = None,
    pictures: Sequence[np.ndarray] | None = None,
    interior_pins: Sequence[tuple[int, np.ndarray]] = (),
    svg_mode: str = DEFAULT_SVG_MODE,
    progress: ProgressFn = None,
    should_stop: StopFn = None,
    report: RenderReport | None = None,
    limits: Limits = DEFAULT_LIMITS,
) -> Path:
    """Export the frames of ``morph`` at ``times`` as ``output`` says, to ``out`` (atomically; the format from
    the extension): the one export path of ``shapemorph batch`` and the desktop app.

    The outlines are computed in chunks of :data:`~shapes_core.export.stream.CHUNK` frames (chunk ``c`` is frames
    ``c * CHUNK`` up to ``(c + 1) * CHUNK`` of ``times``, whatever the range) as the writer asks for them;
    each chunk is checked for outlines that cross themselves (:func:`~shapes_core.polygon.crossing_frames`),
    placed in the output frame (:func:`to_output_pixels`) and measured for how far it reaches outside it
    (:func:`frames_outside`), into ``report``.

    Parameters
    ----------
    morph : Morph
    times : array_like of shape (F,)
        The morph times of the frames.
    output : OutputOptions
        Size (None: the morph's frame grown by the margin), margin, fps, colours, fill (``"image"``: the
        keyframes' pictures, ``pictures``), GIF loop count, ping-pong, video quality. ``frames`` is not read
        (``times`` are the frames).
    out : path-like
        The target; missing folders above it are created.
    frames : callable ``(lo, hi) -> ndarray (hi - lo, P, 2)``, optional
        The morph's outlines of frames ``lo <= k < hi``, where they are known already (the desktop app's frame
        cache); default ``morph.outlines(times[lo:hi])``.
    frame_range : tuple of int, optional
        ``(start, stop)``: export frames ``start <= k < stop`` only (the chunks stay those of all ``times``).
    pictures : sequence of ndarray (H_i, W_i, 3) uint8, optional
        The keyframes' images in the morph's order, for ``output.fill == "image"``.
    interior_pins : sequence of (int, ndarray (m, 2, 2)), optional
        The picture fill's interior pins (:class:`~shapes_core.render.texture.KeyframePictures`).
    svg_mode : {'animated', 'per-frame', 'layered'}, optional
    progress, should_stop : callable, optional
    report : RenderReport, optional
        Filled in when the frames are written: ``crossing`` and ``outside`` of the frames exported, the scale
        and margin, the path.
    limits : Limits, optional
        The export's memory limit (:func:`shapes_core.export.export`).

    Returns
    -------
    Path
        What was written.

    Raises
    ------
    ExportError, InvalidInputError, Cancelled
        As :func:`shapes_core.export.export` raises them (a picture fill in a format of outlines is an
        ExportError; so is a picture fill without ``pictures``).
    """
    times = np.asarray(times, dtype=float)
    report = RenderReport() if report is None else report
    size = output_size(morph, output.size, output.margin)
    placed = _PlacedFrames(morph, times, size, output.margin, frames, should_stop)
    picture = output.fill == IMAGE_FILL
    style = RenderStyle(
        fill=DEFAULT_FILL if picture else output.fill,
        outline=output.outline,
        background=output.background,
        fill_rule=output.fill_rule,  # type: ignore[arg-type]  # checked by OutputOptions
    )
    painter = None
    if picture:
        if pictures is None:
            raise ExportError("the picture fill needs the keyframes' images")
        painter = _picture_painter(morph, pictures, interior_pins, times, size, style.background)
    out = Path(out)
    try:
        check_no_symlink_loop(out)
        out.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        if exc.errno == errno.ELOOP:
            raise ExportError(f"cannot write {out}: {exc.strerror}") from None
        raise ExportError(f"cannot create the folder {out.parent}: {exc.strerror or exc}") from None
    report.path = export(
        out,
        placed.stream,
        times=times,
        size=size,
        fps=output.fps,
        style=style,
        loop=output.gif_loop,
        quality=output.quality,
        ping_pong=output.ping_pong,
        frames=frame_range,
        svg_mode=svg_mode,
        painter=painter,
        progress=progress,
        should_stop=should_stop,
        memory_limit=limits.export_bytes,
    )
    start, stop = frame_range or (0, len(times))
    report.crossing, report.outside = placed.crossing[start:stop], placed.outside[start:stop]
    report.holes_outside = None if placed.holes is None else placed.holes[start:stop]
    report.outside_scale, report.margin = _output_scale(morph, size, output.margin), output.margin
    return report.path


class _PlacedFrames:
    """The frames of an export as :class:`~shapes_core.export.stream.FrameOutlines` in output pixels, each chunk
    checked for crossings and measured against the output frame the first time it is computed."""

    def __init__(
        self,
        morph: AnyMorph,
        times: np.ndarray,
        size: tuple[int, int],
        margin: int,
        frames: MorphFrames | None,
        should_stop: StopFn,
    ):
        self.morph, self.times, self.size, self.margin = morph, times, size, margin
        self.frames, self.should_stop = frames, should_stop
        n = len(times)
        self.crossing, self.outside, self._seen = np.zeros(n, bool), np.zeros(n), np.zeros(n, bool)
        self.layout: BoundaryLayout | None = morph.layout if isinstance(morph, ArtworkMorph) else None
        self.holes = None if self.layout is None or "hole" not in self.layout.roles else np.zeros(n, bool)
        points = len(morph.keyframe_outlines[0])
        at = self._sampled if frames is None else None  # frames made already: read whole chunks of them
        self.stream = FrameOutlines(n, points, self._chunk, chunk=CHUNK, layout=self.layout, compute_at=at)

    def _sampled(self, indices: np.ndarray) -> np.ndarray:
        """Frames ``indices`` alone, for a sample (a GIF's palette); the report is made from the written ones."""
        raw = self.morph.outlines(self.times[indices], should_stop=self.should_stop)
        return to_output_pixels(self.morph, np.asarray(raw, dtype=float), self.size, self.margin)

    def _chunk(self, lo: int, hi: int) -> np.ndarray:
        if self.frames is None:
            raw = self.morph.outlines(self.times[lo:hi], should_stop=self.should_stop)
        else:
            raw = self.frames(lo, hi)
        raw = np.asarray(raw, dtype=float)
        pixels = to_output_pixels(self.morph, raw, self.size, self.margin)
        if not self._seen[lo]:  # a chunk computed again (read twice) has the same frames
            self.crossing[lo:hi] = self._crossing(raw)
            if self.holes is not None and self.layout is not None:
                self.holes[lo:hi] = holes_outside(raw, self.layout)
            self.outside[lo:hi] = frames_outside(pixels, self.size)
            self._seen[lo:hi] = True
        return pixels

    def _crossing(self, raw: np.ndarray) -> np.ndarray:
        """Frames where a boundary crosses itself (each boundary checked on its own)."""
        if self.layout is None:
            return crossing_frames(raw)
        return np.any([crossing_frames(b) for b in self.layout.split(raw)], axis=0)


def _picture_painter(
    morph: AnyMorph,
    images: Sequence[np.ndarray],
    interior_pins: Sequence[tuple[int, np.ndarray]],
    times: np.ndarray,
    size: tuple[int, int],
    background: tuple[int, int, int, int] | None,
) -> Callable[[int, np.ndarray], np.ndarray]:
    """The picture fill's painter: frame ``k`` of outline ``outline`` (output pixels) filled with the keyframes'
    pictures mixed by its weights (:func:`~shapes_core.render.artwork_texture.morph_pictures`: artwork warps
    them part by part, its holes cut out)."""
    pictures = morph_pictures(morph, images, interior_pins)
    weights = morph.keyframe_weights(times)

    def paint(k: int, outline: np.ndarray) -> np.ndarray:
        return pictures.paint(outline, weights[k], size, background)

    return paint
