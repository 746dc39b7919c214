"""The GUI's long operations as plain functions (no Qt): extraction, morph fit, frames, export.

Each takes ``progress(fraction)`` and ``should_stop()`` callbacks and raises
:class:`~shapes_core.errors.Cancelled` when asked to stop (Orange3's pattern), so :mod:`app.gui.workers`
can run them on a thread pool and tests can call them directly. None of them holds mathematics: they
call :mod:`shapes_core`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from shapes_core.cancel import ProgressFn, StopFn, check_stop
from shapes_core.project import ExtractionOptions, OutputOptions

if TYPE_CHECKING:  # the shape space loads slowly: imported where used, not at start
    from shapes_core.shape_space.pose import ChainAlignment

#: Frames evaluated per call of ``Morph.outlines`` by :func:`compute_frames`.
CHUNK = 8
#: Time samples of the speed plot (``Morph.speed`` costs about 15-50 ms per sample).
SPEED_SAMPLES = 96


def _stop(should_stop: StopFn) -> None:
    check_stop(should_stop, "cancelled")


# ---------------------------------------------------------------------------------------------- extraction
@dataclass
class Extraction:
    """Result of :func:`extract_keyframe`."""

    outline: np.ndarray
    info: object
    image: np.ndarray  # (H, W, 4) uint8 straight RGBA, as displayed: flipped when ``mirrored``
    mirrored: bool = False
    artwork: object | None = None  # every part and hole (shapes_core.topology.Artwork); ``outline`` is its first


@dataclass(frozen=True)
class SvgInfo:
    """What an SVG keyframe's reading found (its ``warnings``, as a traced image's ContourInfo has them)."""

    warnings: tuple[str, ...] = ()
    n_parts: int = 1
    n_holes: int = 0


def _without_topology_notes(info):
    """``info`` (a ContourInfo) with the notes on parts and holes left out: the morph keeps them."""
    import dataclasses

    from shapes_core.contours import is_topology_note

    return dataclasses.replace(info, warnings=[w for w in info.warnings if not is_topology_note(w)])


def image_to_rgba8(img: np.ndarray) -> np.ndarray:
    """Convert :func:`shapes_core.contours.load_image`'s float array (grey, grey+alpha, RGB, RGBA) to RGBA uint8."""
    a = np.asarray(img, dtype=float)
    if a.ndim == 2:
        a = a[..., None]
    c = a.shape[2]
    if c == 1:
        rgb, alpha = np.repeat(a, 3, axis=2), np.ones(a.shape[:2] + (1,))
    elif c == 2:
        rgb, alpha = np.repeat(a[..., :1], 3, axis=2), a[..., 1:2]
    elif c == 3:
        rgb, alpha = a, np.ones(a.shape[:2] + (1,))
    else:
        rgb, alpha = a[..., :3], a[..., 3:4]
    out = np.concatenate([rgb, alpha], axis=2)
    return np.ascontiguousarray(np.clip(np.round(out * 255), 0, 255).astype(np.uint8))


def extract_keyframe(
    path,
    options: ExtractionOptions,
    image: np.ndarray | None = None,
    should_stop: StopFn = None,
    image_mirrored: bool = False,
) -> Extraction:
    """Read a keyframe image and extract its outline, exactly as ``shapemorph batch`` does.

    The outline is traced on the image as :func:`shapes_core.contours.load_image` reads it (full bit
    depth), so a project renders to the same frames in the GUI and in batch mode; the 8-bit RGBA copy is
    for display only.

    Parameters
    ----------
    path : path-like
        The image file (read again on every extraction: the GUI keeps only the display copy).
    options : ExtractionOptions
        Threshold (None = automatic), invert (None = automatic), smoothing, mirror (flip the image
        left-right first: the outline is then in the mirrored image's pixels, and so is the display copy,
        so that the outline still overlays it).
    image : ndarray, optional
        The RGBA uint8 display copy already made (re-extraction with new options reuses it).
    should_stop : callable, optional
        Polled between reading and tracing.
    image_mirrored : bool
        ``image`` is flipped already (it was made for a mirrored extraction); it is flipped back here, on
        the worker thread, when ``options.mirror`` changed.

    Returns
    -------
    Extraction

    Raises
    ------
    ContourError
        With a user-readable reason (unreadable file, no object, ...).
    """
    from shapes_core.contours import load_image
    from shapes_core.mirror import mirror_image
    from shapes_core.svg_input import is_svg
    from shapes_core.topology import Artwork, Part
    from shapes_core.tracing import extract_keyframe_artwork, extract_outline

    mirror = bool(options.mirror)
    if is_svg(path):
        return _extract_svg(Path(path), mirror)
    source = load_image(Path(path))
    if image is None:
        image = image_to_rgba8(source)
        image_mirrored = False
    if bool(image_mirrored) != mirror:
        image = mirror_image(image)
    _stop(should_stop)
    xy, info = extract_outline(source, options, return_info=True)
    _stop(should_stop)
    if info.n_components - info.n_specks <= 1 and not info.n_holes:  # one piece, no hole: the outline is all
        artwork = Artwork((Part(np.asarray(xy, float)),), info.image_size)
    else:
        artwork = extract_keyframe_artwork(source, options)
    return Extraction(np.asarray(xy, float), _without_topology_notes(info), image, mirror, artwork)


def _extract_svg(path: Path, mirror: bool) -> Extraction:
    """An SVG keyframe: its filled shapes read as geometry (:mod:`shapes_core.svg_input`), drawn for display."""
    from shapes_core.svg_input import read_svg_artwork, render_svg

    artwork = read_svg_artwork(path, mirror=mirror)
    rgb = render_svg(path, artwork.image_size, mirror=mirror)
    image = np.concatenate([rgb, np.full(rgb.shape[:2] + (1,), 255, np.uint8)], axis=2)
    info = SvgInfo((), len(artwork.parts), artwork.n_holes)
    return Extraction(np.asarray(artwork.parts[0].outer, float), info, image, mirror, artwork)


# ---------------------------------------------------------------------------------------------- mirror hints
def compute_mirror_hints(outlines, names, settings, progress: ProgressFn = None, should_stop: StopFn = None) -> list:
    """:func:`shapes_core.mirror.mirror_hints` of the keyframe outlines, with the morph's samples and matching.

    Parameters
    ----------
    outlines : list of ndarray (M, 2)
        The outlines of the keyframes that take part in the morph, in its order (as extracted: mirrored
        keyframes mirrored).
    names : list of str
    settings : MorphSettings
        ``n_samples``, ``elastic`` and the turn limit (``rotation_limit``) are used, so that the hints compare
        the matches the morph makes.

    Returns
    -------
    list of MirrorHint
        ``index`` is the position in ``outlines``.
    """
    from shapes_core.mirror import mirror_hints

    return mirror_hints(
        outlines,
        names,
        n_samples=settings.n_samples,
        elastic=settings.elastic,
        max_rotation=settings.rotation_limit,
        should_stop=should_stop,
        progress=progress,
    )


# ---------------------------------------------------------------------------------------------- morph
class MorphHandle:
    """A fitted morph shared by several workers (frames, export, speed plot), which may evaluate it at the same
    time: :class:`~shapes_core.morph.Morph` evaluation modifies nothing (each call owns its warm-start cache),
    so no lock is needed."""

    def __init__(self, morph):
        self.morph = morph

    def outlines(self, ts, should_stop: StopFn = None) -> np.ndarray:
        """``morph.outlines(ts)`` as a float array."""
        return np.asarray(self.morph.outlines(np.asarray(ts, float), should_stop=should_stop), float)

    def speed(self, ts) -> np.ndarray:
        """``morph.speed(ts)`` as a float array."""
        return np.asarray(self.morph.speed(np.asarray(ts, float)), float)


@dataclass
class FitResult:
    """Result of :func:`fit_morph`: the morph, its overlays and the names of the keyframes it went through."""

    handle: MorphHandle
    keyframe_outlines: list
    control_outlines: list
    names: list

    @property
    def morph(self):
        """The :class:`~shapes_core.morph.Morph`."""
        return self.handle.morph


def fit_morph(
    keyframes: list[dict],
    settings,
    progress: ProgressFn = None,
    should_stop: StopFn = None,
    morph_factory=None,
    alignment=None,
) -> FitResult:
    """Fit the morph through the keyframes.

    Parameters
    ----------
    keyframes : list of dict
        ``outline``, ``time`` (None unless timing is explicit), ``name``, ``image_size`` per keyframe, and
        optionally ``hold``, ``ease``, ``ease_out``, ``pins``, ``tension``, ``continuity``, ``bias``
        (:class:`shapes_core.morph.Keyframe`'s defaults when left out).
    settings : MorphSettings
    progress, should_stop : callable, optional
    morph_factory : callable, optional
        ``(keyframes, settings, progress, should_stop) -> Morph``; default builds a
        :class:`shapes_core.morph.Morph` from :class:`shapes_core.morph.Keyframe` objects.
    alignment : ChainAlignment or ChainReuse, optional
        An earlier morph's alignment of the same outlines, reused by the default factory (no re-alignment),
        or the part of one to reuse (:class:`ChainReuse`).

    Returns
    -------
    FitResult

    Raises
    ------
    ShapeMorphError
        From the engine (too few keyframes, non-increasing times, ...); Cancelled when stopped.
    """
    if morph_factory is None:
        morph = _default_morph_factory(keyframes, settings, progress, should_stop, alignment)
    else:
        morph = morph_factory(keyframes, settings, progress, should_stop)
    _stop(should_stop)
    result = FitResult(
        MorphHandle(morph),
        [np.asarray(o, float) for o in morph.keyframe_outlines],
        [np.asarray(o, float) for o in morph.control_outlines()],
        [k["name"] for k in keyframes],
    )
    if progress is not None:
        progress(1.0)
    return result


def compute_speed(
    handle: MorphHandle,
    times,
    partial: Callable[[np.ndarray, np.ndarray], None],
    chunk: int = 8,
    should_stop: StopFn = None,
) -> np.ndarray:
    """Sample the shape-space speed at ``times`` in chunks; ``partial(ts_so_far, speed_so_far)`` after each.

    Returns
    -------
    ndarray of shape (len(times),)
    """
    times = np.asarray(times, float)
    out = np.empty(len(times))
    for lo in range(0, len(times), chunk):
        _stop(should_stop)
        out[lo : lo + chunk] = handle.speed(times[lo : lo + chunk])
        partial(times[: lo + chunk].copy(), out[: lo + chunk].copy())
    return out


@dataclass(frozen=True)
class ChainReuse:
    """Align again only from keyframe ``changed`` on, reusing ``chain`` before it
    (:func:`shapes_core.morph.align_keyframes`); ``quick``: the preview's approximation, without untangling."""

    chain: ChainAlignment
    changed: int
    quick: bool = False


def _default_morph_factory(keyframes, settings, progress, should_stop, alignment=None):
    from shapes_core.artwork_morph import fit_morph as fit_artwork
    from shapes_core.morph import Keyframe, Morph, align_keyframes

    kfs = [
        Keyframe(
            outline=k["outline"],
            time=k["time"],
            name=k["name"],
            image_size=k["image_size"],
            hold=k.get("hold", 0.0),
            ease=k.get("ease", 1.0),
            ease_out=k.get("ease_out"),
            pins=k.get("pins"),
            tension=k.get("tension", 0.0),
            continuity=k.get("continuity", 0.0),
            bias=k.get("bias", 0.0),
        )
        for k in keyframes
    ]
    untangle = not (isinstance(alignment, ChainReuse) and alignment.quick)
    artworks = [k.get("artwork") for k in keyframes]
    if _morphs_artwork(artworks, settings):  # every part and hole, each on its own track (no alignment reused)
        pairs = [k.get("boundary_pairs") or () for k in keyframes]
        return fit_artwork(kfs, artworks, settings, progress, should_stop, pairs, untangle=untangle)
    if isinstance(alignment, ChainReuse):
        untangle = not alignment.quick
        alignment = align_keyframes(kfs, settings, (alignment.chain, alignment.changed), alignment.quick)
    return Morph(kfs, settings, progress=progress, should_stop=should_stop, alignment=alignment, untangle=untangle)


def _morphs_artwork(artworks: list, settings) -> bool:
    """Whether the keyframes are morphed as artwork: every one extracted with its parts and holes, one with
    more than an outline, and the settings not asking for the main part only (as
    :func:`shapes_core.artwork_morph.fit_morph` decides)."""
    if settings.main_part_only or any(a is None for a in artworks):
        return False
    return any(len(a.parts) > 1 or a.n_holes for a in artworks)


def preview_frame(
    keyframes: list[dict], settings, reuse: ChainReuse, frame: int, frames, should_stop: StopFn = None
) -> np.ndarray:
    """The outline of timeline frame ``frame`` of a quick morph (``reuse`` with ``quick``: the edited keyframe
    and the next aligned, the rest carried over, no untangling): what an editor shows at once after an
    outline edit, before the exact morph is fitted. ``frames`` is the output's frame count (None: auto)."""
    from .timeline_positions import frame_count, frame_times

    morph = _default_morph_factory(keyframes, settings, None, should_stop, reuse)
    times = frame_times(morph, frames, frame_count(morph, frames, len(keyframes), settings.loop))
    return np.asarray(morph.outlines(times[min(max(frame, 0), len(times) - 1) :][:1]), float)[0]


def compute_frames(
    handle: MorphHandle,
    times,
    order,
    partial: Callable[..., None],
    chunk: int = CHUNK,
    progress: ProgressFn = None,
    should_stop: StopFn = None,
    crossing: bool = False,
    first: int | None = None,
) -> int:
    """Evaluate frames in chunks and hand each chunk to ``partial(indices, outlines)``.

    With ``first`` the first chunk is only ``order``'s first ``first`` frames (the playhead's frame, which is
    on the screen: it comes before the rest, and one frame costs about a third of a chunk of eight).

    With ``crossing`` each chunk is also checked for outlines that cross themselves
    (:func:`shapes_core.polygon.crossing_frames`, here on the worker thread) and handed over as
    ``partial(indices, outlines, crossing)`` with ``crossing`` a (K,) bool array.

    Parameters
    ----------
    handle : MorphHandle
    times : array_like of shape (F,)
        Morph time of every frame.
    order : array_like of int
        Which frames to compute, in this order (e.g. from the playhead on).
    partial : callable
        Receives each chunk as it is done (called on the worker thread).
    chunk : int, optional
    progress, should_stop : callable, optional
    crossing : bool, optional
        Also report which frames' outlines cross themselves.
    first : int, optional
        Frames of the first chunk (default ``chunk``).

    Returns
    -------
    int
        Number of frames computed.
    """
    times = np.asarray(times, float)
    order = np.asarray(order, int)
    if crossing:
        from shapes_core.polygon import crossing_frames
    head = chunk if first is None else min(max(1, int(first)), chunk)
    for start in (0, *range(head, len(order), chunk)) if len(order) else ():
        _stop(should_stop)
        idx = order[start : start + (head if start == 0 else chunk)]
        outlines = handle.outlines(times[idx], should_stop=should_stop)
        if crossing:
            partial(idx, outlines, crossing_frames(outlines))
        else:
            partial(idx, outlines)
        if progress is not None:
            progress(min(1.0, (start + len(idx)) / max(1, len(order))))
    return len(order)


# ---------------------------------------------------------------------------------------------- export
@dataclass
class ExportJob:
    """Everything an export needs, decided on the GUI thread."""

    path: Path
    times: np.ndarray  # (F,) frame times of the whole timeline
    output: OutputOptions  # what the frames look like: size, margin, fps, colours, loop, ping-pong, quality
    frames: tuple  # (start, stop), Python slice convention
    svg_mode: str = "animated"
    pictures: list | None = None  # the keyframe images (RGB uint8, morph order): the picture fill
    interior_pins: list | None = None  # (k, pins (m, 2, 2)) of the picture fill

    @classmethod
    def from_settings(cls, settings, times, pictures=None, interior_pins=None) -> ExportJob:
        """The export the dialog's :class:`~app.gui.export_settings.ExportSettings` ask for.

        Parameters
        ----------
        settings : ExportSettings
        times : array_like of shape (F,)
            Frame times of the whole timeline (copied).
        pictures : list of ndarray, optional
            The keyframe images (H, W, 3) uint8 in the morph's order, needed when ``settings.picture``.
        interior_pins : list, optional
            The picture fill's interior pins, ``(k, pins (m, 2, 2))`` in the morph's keyframe order.

        Raises
        ------
        ShapeMorphError
            When the settings make no :class:`~shapes_core.project.OutputOptions` (bad colours).
        """
        s = settings
        return cls(
            path=Path(s.path),
            times=np.array(times, float),
            output=s.output_options(),
            frames=(s.start, s.stop),
            pictures=list(pictures) if s.picture else None,
            interior_pins=list(interior_pins or []) if s.picture else None,
        )


def run_export(
    job: ExportJob,
    handle: MorphHandle,
    cached: np.ndarray | None,
    ready: np.ndarray | None,
    progress: ProgressFn = None,
    should_stop: StopFn = None,
) -> Path:
    """Export the frames of the range: :func:`shapes_core.pipeline.export_morph`, the function
    ``shapemorph batch`` exports with, so the GUI and the batch command write the same files.

    The frames are streamed to the file in chunks: those in the frame cache are taken from it, the others are
    computed as the writer reaches them.

    Parameters
    ----------
    job : ExportJob
    handle : MorphHandle
    cached, ready : ndarray, optional
        Copies of the frame cache's outlines (F, N, 2) and ready mask (F,); frames not ready are computed.
    progress, should_stop : callable, optional

    Returns
    -------
    pathlib.Path
        What was written.

    Raises
    ------
    ExportError, InvalidInputError, Cancelled
    """
    from shapes_core.pipeline import export_morph

    times = np.asarray(job.times, float)
    frames = None if cached is None or ready is None else _cached_frames(handle, times, cached, ready, should_stop)
    return export_morph(
        handle.morph,
        times,
        job.output,
        job.path,
        frames=frames,
        frame_range=tuple(job.frames),
        pictures=job.pictures,
        interior_pins=job.interior_pins or [],
        svg_mode=job.svg_mode,
        progress=progress,
        should_stop=should_stop,
    )


def _cached_frames(handle: MorphHandle, times: np.ndarray, cached: np.ndarray, ready: np.ndarray, should_stop: StopFn):
    """``frames(lo, hi)`` of :func:`~shapes_core.pipeline.export_morph`: the frame cache's outlines where they are
    ready, the others computed (a chunk with none ready as one call, as ``shapemorph batch`` computes it)."""

    def frames(lo: int, hi: int) -> np.ndarray:
        todo = np.flatnonzero(~ready[lo:hi]) + lo
        if len(todo) == hi - lo:
            return handle.outlines(times[lo:hi], should_stop=should_stop)
        out = np.array(cached[lo:hi], float)
        if len(todo):
            out[todo - lo] = handle.outlines(times[todo], should_stop=should_stop)
        return out

    return frames
