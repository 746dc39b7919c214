"""The morph of artwork with several parts and holes: one C1 path per boundary, on one timing.

Each keyframe is an :class:`~shapes_core.topology.Artwork` (its parts, each with an outer boundary and its
holes). :class:`ArtworkMorph`

1. matches the boundaries of consecutive keyframes (:func:`~shapes_core.morphing.boundary_matching.match_boundaries`,
   or the caller's pairing) and chains the pairs into tracks (:func:`~shapes_core.morphing.tracks.build_tracks`):
   one per boundary, with stand-ins where it is absent;
2. times the keyframes once, from the tracks' shape distances weighted by their size (a part or hole that
   appears or vanishes counts as :data:`APPEAR_DISTANCE`);
3. fits every track as a :class:`~shapes_core.morph.Morph` with pose "keep" on that one timing. The path is
   then the paper's C1 fit on the product of the tracks' shape and pose spaces (a product manifold's
   geodesics, exponential and logarithm are those of its factors, so its Bézier fit at shared times is the
   factors' fits);
4. evaluates each track and scales it by its envelope (:meth:`~shapes_core.morphing.tracks.Track.envelope`):
   a boundary that appears grows from its anchor, one that vanishes shrinks to it, C1 in time.

A frame is the tracks' outlines one after another, ``(N_1 + ... + N_B, 2)`` (:class:`BoundaryLayout` says
where each begins and its role); outer boundaries run with positive shoelace area and holes negative, so the
non-zero and the even-odd rule fill them alike. With pose "normalize" each keyframe's artwork as a whole is
centred in the frame at one size before the fit.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

import numpy as np
from numpy.typing import ArrayLike

from .boundary_layout import BoundaryLayout, holes_outside
from .cancel import ProgressFn, StopFn, check_stop
from .errors import InvalidInputError, TooFewPointsError
from .morph import Keyframe, Morph
from .morphing.boundary_matching import BoundaryPair, ForcedPair, match_boundaries
from .morphing.boundary_pins import pin_pairs, pinned_boundaries, route_pins
from .morphing.framing import NORMALIZED_FILL, frame_size
from .morphing.keyframes import align_keyframes
from .morphing.segment_report import SegmentReport
from .morphing.timing import MorphTiming
from .morphing.tracks import Track, build_tracks
from .polygon import area_centroid, polygon_length, signed_area
from .settings import MorphSettings
from .shape_space.pose import ChainAlignment
from .shape_space.space import ShapeSpace
from .topology import Artwork, Part

#: the shape distance a boundary's appearing or vanishing counts as in the keyframe timing
APPEAR_DISTANCE = 1.0
#: the fewest shape-space samples of a track (a part or hole much shorter than the longest one)
MIN_TRACK_SAMPLES = 48


class ArtworkMorph:
    """A C1 morph of keyframes with several parts and holes (see the module docstring).

    Parameters
    ----------
    keyframes : sequence of Keyframe
        Two or more: times, holds, ease, names, image sizes; their pins pin the main part (the first track).
        Their ``outline`` is not read (the artworks hold the boundaries).
    artworks : sequence of Artwork
        Each keyframe's boundaries, in its image's coordinates.
    settings : MorphSettings, optional
    pairs : sequence of list of BoundaryPair, optional
        The pairing of consecutive keyframes' boundaries (with ``loop`` one more, the last keyframe with the
        first); default :func:`~shapes_core.morphing.boundary_matching.match_boundaries` of each segment,
        through the pairs ``forced`` and those the pins ask for.
    forced : sequence of sequences of ForcedPair, optional
        Per keyframe, the user's pairing of its boundaries with the next keyframe's (a project keyframe's
        ``boundary_pairs``); the pins' pairs follow, the rest is matched.
    progress, should_stop : callable, optional
    untangle : bool
        As for :class:`~shapes_core.morph.Morph`.

    Attributes
    ----------
    tracks : list of Track
    morphs : list of Morph
        One per track, on one timing.
    pairs : list of list of BoundaryPair
    layout : BoundaryLayout
    flipped : list of bool
        Per track, whether its frames run backwards from its morph's points (to give outer boundaries
        positive area and holes negative).
    keyframe_outlines : list of ndarray (B * N, 2)
        The keyframe frames as the morph reproduces them (the boundaries stacked).
    """

    def __init__(
        self,
        keyframes: Sequence[Keyframe],
        artworks: Sequence[Artwork],
        settings: MorphSettings | None = None,
        *,
        pairs: Sequence[Sequence[BoundaryPair]] | None = None,
        forced: Sequence[Sequence[ForcedPair]] | None = None,
        progress: ProgressFn = None,
        should_stop: StopFn = None,
        untangle: bool = True,
    ):
        settings = MorphSettings() if settings is None else settings
        keyframes, artworks = list(keyframes), list(artworks)
        if len(keyframes) < 2:
            raise TooFewPointsError(f"a morph needs at least 2 keyframes, got {len(keyframes)}")
        if len(artworks) != len(keyframes):
            raise InvalidInputError(f"{len(keyframes)} keyframes but {len(artworks)} artworks")
        report = progress or (lambda f: None)
        self.settings = settings
        self.image_artworks = artworks
        self._places: list[tuple[np.ndarray, np.ndarray, float]] | None = None
        if settings.pose == "normalize":
            artworks, keyframes, self._places = _normalised(artworks, keyframes)
        pinned = _pinned(keyframes, artworks)
        if pairs is None:
            pairs = _matched(keyframes, artworks, pinned, forced, settings.loop)
        self.pairs = [list(p) for p in pairs]
        self.tracks: list[Track] = build_tracks(artworks, self.pairs, settings.loop)
        keep = replace(settings, pose="keep")
        routed = _routed(keyframes, pinned, self.tracks)
        per_track = [_track_keyframes(keyframes, track, routed[i]) for i, track in enumerate(self.tracks)]
        track_settings = _track_settings(self.tracks, keep)
        check_stop(should_stop, "cancelled while aligning keyframes")
        chains = [align_keyframes(kfs, s) for kfs, s in zip(per_track, track_settings)]
        report(0.2)
        timing = MorphTiming.build(keyframes, settings, self._distances(chains, track_settings))
        self.morphs: list[Morph] = []
        for i, (kfs, chain, own) in enumerate(zip(per_track, chains, track_settings)):
            check_stop(should_stop, "cancelled while fitting the path")
            self.morphs.append(Morph(kfs, own, alignment=chain, untangle=untangle, timing=timing))
            report(0.2 + 0.8 * (i + 1) / len(per_track))
        self.flipped = [_orientation_flip(track, m) for track, m in zip(self.tracks, self.morphs)]
        self.keyframes = keyframes
        n = len(keyframes)
        counts = tuple(int(m.keyframe_outlines[0].shape[0]) for m in self.morphs)
        self.layout = BoundaryLayout(counts, tuple(t.role for t in self.tracks), tuple(t.parent for t in self.tracks))
        self.keyframe_outlines: list[np.ndarray] = list(self.outlines(self.times[:n]))

    def _distances(self, chains: list, track_settings: list[MorphSettings]) -> np.ndarray:
        """The segments' shape distances for the timing: each track's, weighted by its size."""
        settings = track_settings[0]
        total, weights = 0.0, 0.0
        for track, chain, own in zip(self.tracks, chains, track_settings):
            realign = own.rotation_limit is None
            space = ShapeSpace(n_samples=own.n_samples, elastic=own.elastic, realign=realign)
            q = chain.q
            ends = np.roll(q, -1, axis=0) if settings.loop else q[1:]
            starts = q if settings.loop else q[:-1]
            d = np.asarray(space.dist(starts, ends), float)
            ends_present = track.segment_ends()
            d = np.where(ends_present[:, 0] != ends_present[:, 1], APPEAR_DISTANCE, d)
            sizes = [np.sqrt(abs(float(signed_area(o)))) for o, p in zip(track.outlines, track.present) if p]
            size = float(np.mean(sizes))
            total, weights = total + size * d, weights + size
        return np.asarray(total / weights)

    # ------------------------------------------------------------------ timing, read from the shared timing
    @property
    def timing(self) -> MorphTiming:
        """The one timing of every track."""
        return self.morphs[0].path.timing

    @property
    def times(self) -> np.ndarray:
        """Keyframe times (user time)."""
        return self.timing.times

    @property
    def t_start(self) -> float:
        """The first keyframe's time."""
        return self.timing.t_start

    @property
    def t_end(self) -> float:
        """The last keyframe's time (a loop: the end of the period)."""
        return self.timing.t_end

    @property
    def frame_size(self) -> tuple[int, int]:
        """``(w, h)`` of the frame."""
        return self.morphs[0].frame_size

    def frame_times(self, n_frames: int) -> np.ndarray:
        """As :meth:`shapes_core.morph.Morph.frame_times`."""
        return self.timing.frame_times(n_frames)

    def default_frame_times(self) -> np.ndarray:
        """As :meth:`shapes_core.morph.Morph.default_frame_times`."""
        return self.timing.default_frame_times()

    def default_frame_count(self) -> int:
        """As :meth:`shapes_core.morph.Morph.default_frame_count`."""
        return self.timing.default_frame_count()

    def path_time(self, ts: np.ndarray) -> np.ndarray:
        """The path's time at user times ``ts``."""
        return self.timing.path_time(ts)

    def keyframe_weights(self, ts: ArrayLike) -> np.ndarray:
        """Each keyframe's weight in the frames at ``ts`` (as :meth:`shapes_core.morph.Morph.keyframe_weights`)."""
        return self.morphs[0].keyframe_weights(ts)

    @property
    def chain(self) -> ChainAlignment:
        """The main part's aligned keyframes (its track's :attr:`~shapes_core.morph.Morph.chain`)."""
        return self.morphs[0].chain

    def control_outlines(self) -> list[np.ndarray]:
        """The main part's Bézier control shapes, placed like the frames
        (:meth:`~shapes_core.morph.Morph.control_outlines` of its track)."""
        return self.morphs[0].control_outlines()

    def speed(self, ts: ArrayLike, step: float = 1e-3) -> np.ndarray:
        """Speed on the product of the tracks' shape spaces at times ``ts``: the root of the sum of the tracks'
        squared speeds (:meth:`~shapes_core.morph.Morph.speed`), the product manifold's metric."""
        squares = [np.asarray(m.speed(ts, step), float) ** 2 for m in self.morphs]
        return np.sqrt(np.sum(squares, axis=0))

    @property
    def segment_report(self) -> list[SegmentReport]:
        """Per segment, the report of the track whose fit folds most there (the main part's where none does)."""
        reports = [m.segment_report for m in self.morphs]
        if not reports[0]:
            return []
        return [max((r[s] for r in reports if len(r) > s), key=lambda x: x.path_folds) for s in range(len(reports[0]))]

    # ------------------------------------------------------------------ evaluation
    def boundaries(self, ts: ArrayLike, progress: ProgressFn = None, should_stop: StopFn = None) -> list[np.ndarray]:
        """The frames' boundaries at times ``ts``: one array ``(T, N_b, 2)`` per boundary, frame pixel
        coordinates, in the order of :attr:`layout`; an absent boundary is its anchor repeated (no area)."""
        ts = np.atleast_1d(np.asarray(ts, dtype=float))
        raw = []
        for i, m in enumerate(self.morphs):
            sub = None if progress is None else (lambda f, i=i: progress((i + f) / len(self.morphs)))
            xy = m.outlines(ts, progress=sub, should_stop=should_stop)
            raw.append(xy[:, ::-1] if self.flipped[i] else xy)
        segment, u = self._segments(ts)
        centres = np.stack([area_centroid(xy) for xy in raw], axis=1)  # (T, B, 2)
        out = []
        for i, track in enumerate(self.tracks):
            if track.always_present:
                out.append(raw[i])
                continue
            env = track.envelope(segment, u)
            about = np.array([i if c is None else c for c in track.centre_track])[segment]
            centre = centres[np.arange(len(ts)), about][:, None, :]
            out.append(centre + env[:, None, None] * (raw[i] - centre))
        return out

    def outlines(self, ts: ArrayLike, progress: ProgressFn = None, should_stop: StopFn = None) -> np.ndarray:
        """:meth:`boundaries` with each frame's boundaries one after another: shape ``(T, n_points, 2)`` (the
        frames of :class:`~shapes_core.export.stream.FrameOutlines`; :meth:`BoundaryLayout.split` splits them)."""
        return np.concatenate(self.boundaries(ts, progress, should_stop), axis=1)

    def _segments(self, ts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Segment and local parameter of user times ``ts`` on the path."""
        timing = self.timing
        pt = timing.path_time(ts)
        knots = timing.path_times
        if timing.loop:
            pt = knots[0] + np.mod(pt - knots[0], knots[-1] - knots[0])
        seg = np.clip(np.searchsorted(knots, pt, side="right") - 1, 0, len(knots) - 2)
        u = (pt - knots[seg]) / (knots[seg + 1] - knots[seg])
        return seg, np.clip(u, 0.0, 1.0)

    def part_pictures(self, b: int) -> tuple[list[np.ndarray], list[list[np.ndarray]]]:
        """What the picture fill of part ``b`` (an outer boundary's track) warps: each keyframe's outline of it
        in the keyframe image's pixels at the points of its frames, and that part's holes there (none where
        the part is absent)."""
        sources = [np.asarray(xy, float) for xy in self.morphs[b].keyframe_image_outlines()]
        if self._places is not None:  # back from the normalised frame to the image
            sources = [c + (xy - mid) / scale for (mid, c, scale), xy in zip(self._places, sources)]
        holes = []
        for k, member in enumerate(self.tracks[b].members):
            holes.append([] if member is None else list(self.image_artworks[k].parts[member[0]].holes))
        return sources, holes

    def holes_outside(self, frames: ArrayLike) -> np.ndarray:
        """Per frame of ``frames`` ``(T, n_points, 2)``: whether a hole reaches outside its part's outer
        boundary."""
        return holes_outside(np.asarray(frames, float), self.layout)


def _where(k: int, keyframe: Keyframe) -> str:
    return f"keyframe {k + 1}" + (f" ({keyframe.name})" if keyframe.name else "")


def _pinned(keyframes: Sequence[Keyframe], artworks: Sequence[Artwork]) -> list[list[ForcedPair]]:
    """Per keyframe, the boundaries each of its pins joins (:func:`~.morphing.boundary_pins.pinned_boundaries`)."""
    out: list[list[ForcedPair]] = []
    for k, kf in enumerate(keyframes):
        has_pins = kf.pins is not None and np.size(kf.pins) > 0 and k + 1 < len(keyframes)
        out.append(
            pinned_boundaries(np.asarray(kf.pins), artworks[k], artworks[k + 1], _where(k, kf)) if has_pins else []
        )
    return out


def _matched(
    keyframes: Sequence[Keyframe],
    artworks: Sequence[Artwork],
    pinned: list[list[ForcedPair]],
    forced: Sequence[Sequence[ForcedPair]] | None,
    loop: bool,
) -> list[list[BoundaryPair]]:
    """Every segment's pairing: the pairs given, then the pins', then the matching of the rest."""
    n = len(artworks)
    out = []
    for k in range(n if loop else n - 1):
        given = list(forced[k]) if forced is not None and k < len(forced) and k < n - 1 else []
        try:
            out.append(match_boundaries(artworks[k], artworks[(k + 1) % n], forced=pin_pairs(pinned[k], given)))
        except InvalidInputError as exc:
            raise InvalidInputError(f"{_where(k, keyframes[k])}: boundary_pairs: {exc}") from None
    return out


def _routed(
    keyframes: Sequence[Keyframe], pinned: list[list[ForcedPair]], tracks: list[Track]
) -> list[list[np.ndarray | None]]:
    """Per track, per keyframe, the pins of that keyframe on the track's boundary (None: none)."""
    n = len(keyframes)
    out: list[list[np.ndarray | None]] = [[None] * n for _ in tracks]
    for k, kf in enumerate(keyframes):
        if pinned[k]:
            here = [t.members[k] for t in tracks]
            there = [t.members[k + 1] for t in tracks]
            for t, pins in enumerate(route_pins(np.asarray(kf.pins), pinned[k], here, there, _where(k, kf))):
                out[t][k] = pins
    return out


def _track_settings(tracks: list[Track], settings: MorphSettings) -> list[MorphSettings]:
    """Each track's settings: ``settings`` with samples in proportion to the track's length against the
    longest track's (which has ``settings.n_samples``), at least :data:`MIN_TRACK_SAMPLES`: a small dot
    needs fewer samples than the letter it dots, and the fit and frames cost in proportion to them."""
    lengths = [max(float(polygon_length(xy)) for xy, p in zip(t.outlines, t.present) if p) for t in tracks]
    longest = max(lengths)
    out = []
    for length in lengths:
        n = int(np.clip(np.ceil(settings.n_samples * length / longest), MIN_TRACK_SAMPLES, settings.n_samples))
        out.append(settings if n == settings.n_samples else replace(settings, n_samples=n))
    return out


def _track_keyframes(keyframes: Sequence[Keyframe], track: Track, pins: list[np.ndarray | None]) -> list[Keyframe]:
    """One track's keyframes: its outlines with the keyframes' times and timing, and the pins on its boundary."""
    return [replace(kf, outline=track.outlines[k], pins=pins[k]) for k, kf in enumerate(keyframes)]


def _orientation_flip(track: Track, morph: Morph) -> bool:
    """Whether the track's frames must run backwards so that outer boundaries have positive area, holes
    negative (as :class:`~shapes_core.topology.Artwork` has them)."""
    k = int(np.argmax(track.present))
    area = float(signed_area(morph.keyframe_outlines[k]))
    return (area < 0) if track.role == "outer" else (area > 0)


def _normalised(
    artworks: list[Artwork], keyframes: list[Keyframe]
) -> tuple[list[Artwork], list[Keyframe], list[tuple[np.ndarray, np.ndarray, float]]]:
    """Pose "normalize" for artwork: each keyframe's artwork centred in the (common) frame at one size, the
    largest filling :data:`NORMALIZED_FILL` of it; also each keyframe's map ``(middle, centre, scale)``: image
    point ``x`` to ``middle + (x - centre) * scale``."""
    size = frame_size(keyframes, [a.parts[0].outer for a in artworks])
    centres, scales, extents = [], [], []
    for art in artworks:
        outers = [p.outer for p in art.parts]
        areas = np.array([abs(float(signed_area(o))) for o in outers])
        centre = np.sum([a * area_centroid(o) for a, o in zip(areas, outers)], axis=0) / areas.sum()
        scale = 1.0 / np.sqrt(areas.sum())
        allxy = np.concatenate(outers)
        centres.append(centre)
        scales.append(scale)
        extents.append(np.max(np.abs(allxy - centre), axis=0) * scale)
    extent = np.max(extents, axis=0)
    fit = NORMALIZED_FILL * 0.5 * min(size[0] / max(extent[0], 1e-12), size[1] / max(extent[1], 1e-12))
    middle = np.array([size[0] / 2.0, size[1] / 2.0])
    places = [(middle, c, s * fit) for c, s in zip(centres, scales)]

    def place(xy: ArrayLike, k: int) -> np.ndarray:
        mid, c, s = places[k % len(places)]
        return mid + (np.asarray(xy, float) - c) * s

    out_art, out_kf = [], []
    for k, (art, kf) in enumerate(zip(artworks, keyframes)):
        parts = tuple(Part(place(p.outer, k), tuple(place(h, k) for h in p.holes)) for p in art.parts)
        out_art.append(Artwork(parts, size, art.n_specks))
        pins = None
        if kf.pins is not None and np.size(kf.pins):
            given = np.asarray(kf.pins, float).reshape(-1, 2, 2)
            pins = np.stack([place(given[:, 0], k), place(given[:, 1], k + 1)], axis=1)
        out_kf.append(replace(kf, image_size=size, pins=pins))
    return out_art, out_kf, places


#: a fitted morph: of one outline a keyframe, or of artwork with several parts and holes
AnyMorph = Morph | ArtworkMorph


def fit_morph(
    keyframes: Sequence[Keyframe],
    artworks: Sequence[Artwork] | None,
    settings: MorphSettings,
    progress: ProgressFn = None,
    should_stop: StopFn = None,
    boundary_pairs: Sequence[Sequence[ForcedPair]] | None = None,
    untangle: bool = True,
) -> AnyMorph:
    """The morph of extracted keyframes: an :class:`~shapes_core.artwork_morph.ArtworkMorph` where a keyframe
    has more than one part or a hole, else (and with ``artworks`` None) a :class:`~shapes_core.morph.Morph`
    of the outlines, exactly as before artwork was morphed.

    ``boundary_pairs[k]``: the user's pairing of keyframe ``k``'s boundaries with the next one's (a project
    keyframe's ``boundary_pairs``); the rest is matched automatically. ``untangle`` as for
    :class:`~shapes_core.morph.Morph` (False: an editor's quick preview).

    Raises
    ------
    InvalidInputError
        A pairing names a boundary a keyframe does not have (the keyframe named), or as the engine raises.
    """
    if artworks is None or all(len(a.parts) == 1 and not a.n_holes for a in artworks):
        return Morph(keyframes, settings, progress=progress, should_stop=should_stop, untangle=untangle)
    return ArtworkMorph(
        keyframes,
        artworks,
        settings,
        forced=boundary_pairs,
        progress=progress,
        should_stop=should_stop,
        untangle=untangle,
    )


__all__ = ["APPEAR_DISTANCE", "MIN_TRACK_SAMPLES", "AnyMorph", "ArtworkMorph", "BoundaryLayout", "fit_morph"]
