"""Boundary tracks: which boundary each keyframe's boundary becomes, chained along the whole morph.

:func:`~shapes_core.morphing.boundary_matching.match_boundaries` pairs the boundaries of two consecutive
keyframes. :func:`build_tracks` chains those pairs into :class:`Track` s: one boundary's way through every
keyframe, present over one run of consecutive keyframes. Where a track is absent it has a **stand-in**: its
nearest present outline at :data:`STAND_IN_SCALE` of its size, at the anchor the matching chose (where the
boundary would be in that keyframe). Every track then has an outline at every keyframe, so each is fitted as
one morph (on one timing), and the **envelope** (:meth:`Track.envelope`) scales it about its centre: 0 where
it is absent, 1 where it is present, a C1 smoothstep (zero slope at both ends) over the segment where it
appears or vanishes. The boundary grows from a point, or shrinks to one, with no pop and no kink.

A hole that appears or vanishes together with its part keeps its place in the part: its stand-in is scaled
about the part's centre, and its envelope about the part's centre too (:attr:`Track.centre_track`), so the
shrinking part still holds it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..polygon import area_centroid
from ..topology import Artwork, BoundaryRef, Role
from .boundary_matching import BoundaryPair

#: a stand-in is its nearest present outline at this share of its size (the envelope then takes it to 0)
STAND_IN_SCALE = 0.25

#: a boundary of one keyframe (:data:`shapes_core.topology.BoundaryRef`)
BoundaryId = BoundaryRef


@dataclass(frozen=True, eq=False)
class Track:
    """One boundary's way through the keyframes (see the module docstring).

    Attributes
    ----------
    role : {"outer", "hole"}
    members : tuple of BoundaryId or None
        Per keyframe, the boundary the track is there, or None where it is absent.
    outlines : tuple of ndarray (M_k, 2)
        Per keyframe, the boundary's outline, or its stand-in where it is absent (image coordinates).
    parent : int or None
        A hole's part: the index of that part's track; None for an outer boundary.
    centre_track : tuple of int or None
        Per segment, the track whose centre the envelope scales about: the track itself (None), or, for a
        hole that appears or vanishes with its part, the part's track.
    loop : bool
        The morph returns to the first keyframe (one more segment).
    """

    role: Role
    members: tuple[BoundaryId | None, ...]
    outlines: tuple[np.ndarray, ...]
    parent: int | None
    centre_track: tuple[int | None, ...]
    loop: bool = False

    @property
    def present(self) -> np.ndarray:
        """Per keyframe, whether the boundary is there."""
        return np.array([m is not None for m in self.members])

    @property
    def always_present(self) -> bool:
        """Whether the boundary is in every keyframe (its envelope is 1 throughout)."""
        return bool(np.all(self.present))

    def segment_ends(self) -> np.ndarray:
        """Per segment, the envelope at its start and end: shape (n_seg, 2), 0 or 1."""
        present = self.present.astype(float)
        ends = np.roll(present, -1) if self.loop else present[1:]
        starts = present if self.loop else present[:-1]
        return np.column_stack([starts, ends])

    def envelope(self, segment: np.ndarray, u: np.ndarray) -> np.ndarray:
        """The envelope at local parameters ``u`` in [0, 1] of segments ``segment`` (arrays of one shape):
        a smoothstep ``3u^2 - 2u^3`` between the segment's end values (C1: zero slope at both ends)."""
        ends = self.segment_ends()[np.asarray(segment, int)]
        u = np.clip(np.asarray(u, float), 0.0, 1.0)
        step = u * u * (3.0 - 2.0 * u)
        return ends[..., 0] + (ends[..., 1] - ends[..., 0]) * step


def _side_a(pair: BoundaryPair) -> BoundaryId | None:
    if pair.part_a is None or (pair.role == "hole" and pair.hole_a is None):
        return None
    return (pair.part_a, pair.hole_a)


def _side_b(pair: BoundaryPair) -> BoundaryId | None:
    if pair.part_b is None or (pair.role == "hole" and pair.hole_b is None):
        return None
    return (pair.part_b, pair.hole_b)


class _Chainer:
    """Tracks under construction: members per keyframe and the anchors of their absent keyframes."""

    def __init__(self, artworks: Sequence[Artwork]):
        self.artworks = artworks
        self.n = len(artworks)
        self.members: list[list[BoundaryId | None]] = []
        self.anchors: list[dict[int, np.ndarray]] = []
        self.track_of: dict[tuple[int, BoundaryId], int] = {}

    def new(self, k: int, bid: BoundaryId) -> int:
        self.members.append([None] * self.n)
        self.anchors.append({})
        return self.put(len(self.members) - 1, k, bid)

    def put(self, t: int, k: int, bid: BoundaryId) -> int:
        self.members[t][k] = bid
        self.track_of[(k, bid)] = t
        return t

    def segment(self, k: int, nxt: int, pairs: Sequence[BoundaryPair], closing: bool) -> None:
        """Chain the pairs of the segment from keyframe ``k`` to ``nxt`` (``closing``: a loop's return)."""
        for pair in pairs:
            a, b = _side_a(pair), _side_b(pair)
            if a is not None and b is not None:
                self._pair(k, nxt, a, b, closing)
            elif a is not None:  # vanishes after k: absent at nxt, at the anchor
                self.anchors[self.track_of[(k, a)]][nxt] = np.asarray(pair.anchor, float)
            elif b is not None:  # appears at nxt, from the anchor at k
                t = self.track_of.get((nxt, b)) if closing else None
                t = self.new(nxt, b) if t is None else t
                self.anchors[t][k] = np.asarray(pair.anchor, float)

    def _pair(self, k: int, nxt: int, a: BoundaryId, b: BoundaryId, closing: bool) -> None:
        ta = self.track_of[(k, a)]
        if not closing:
            self.put(ta, nxt, b)
            return
        tb = self.track_of[(nxt, b)]
        if ta == tb:
            return
        if all(x is None or y is None for x, y in zip(self.members[ta], self.members[tb])):
            for j, m in enumerate(self.members[tb]):  # one boundary after all: the loop joins the two tracks
                if m is not None:
                    self.put(ta, j, m)
            for j, point in self.anchors[tb].items():
                if self.members[ta][j] is None:
                    self.anchors[ta].setdefault(j, point)
            self.members[tb] = [None] * self.n
            return
        # both tracks are in some keyframe together: one vanishes where the other appears
        self.anchors[ta][nxt] = area_centroid(self.artworks[nxt].outline_of(b))
        self.anchors[tb][k] = area_centroid(self.artworks[k].outline_of(a))


def build_tracks(
    artworks: Sequence[Artwork], pairs: Sequence[Sequence[BoundaryPair]], loop: bool = False
) -> list[Track]:
    """Chain the pairs of consecutive keyframes into tracks (see the module docstring).

    Parameters
    ----------
    artworks : sequence of Artwork
        The keyframes' boundaries, in morph order.
    pairs : sequence of list of BoundaryPair
        ``pairs[k]``: :func:`~.boundary_matching.match_boundaries` of keyframes ``k`` and ``k + 1`` (with
        ``loop``, one more: the last keyframe and the first).
    loop : bool

    Returns
    -------
    list of Track
        The tracks of keyframe 0's boundaries in its order (its main part's outer boundary first), then the
        tracks of boundaries that appear later.
    """
    n = len(artworks)
    expected = n if loop else n - 1
    if len(pairs) != expected:
        raise ValueError(f"{n} keyframes need {expected} segments of pairs, got {len(pairs)}")
    chainer = _Chainer(artworks)
    for bid, _ in artworks[0].refs():
        chainer.new(0, bid)
    for k in range(n - 1):
        chainer.segment(k, k + 1, pairs[k], closing=False)
    if loop:
        chainer.segment(n - 1, 0, pairs[n - 1], closing=True)
    live = [t for t, m in enumerate(chainer.members) if any(x is not None for x in m)]
    renumber = {t: i for i, t in enumerate(live)}
    parents = _parents(chainer, live, renumber)
    tracks = []
    for t in live:
        members = tuple(chainer.members[t])
        role: Role = "outer" if next(m for m in members if m is not None)[1] is None else "hole"
        tracks.append(Track(role, members, (), parents[renumber[t]], (), loop))
    return [_with_stand_ins(tr, i, tracks, chainer.anchors[live[i]], artworks) for i, tr in enumerate(tracks)]


def _parents(chainer: _Chainer, live: list[int], renumber: dict[int, int]) -> list[int | None]:
    out: list[int | None] = []
    for t in live:
        parent = None
        for k, m in enumerate(chainer.members[t]):
            if m is not None and m[1] is not None:
                parent = renumber[chainer.track_of[(k, (m[0], None))]]
                break
        out.append(parent)
    return out


def _nearest_present(present: np.ndarray, k: int, loop: bool) -> tuple[int, int]:
    """The present keyframe nearest to absent keyframe ``k``, and the absent keyframe next to it on the way
    (whose anchor the stand-in takes)."""
    n = len(present)
    best: tuple[int, int, int] | None = None
    for step in (1, -1):
        j = k
        for dist in range(1, n + 1):
            nxt = (j + step) % n if loop else j + step
            if not 0 <= nxt < n:
                break
            if present[nxt]:
                if best is None or dist < best[0]:
                    best = (dist, nxt, j)
                break
            j = nxt
    if best is None:
        raise ValueError("a track present in no keyframe")
    return best[1], best[2]


def _member(track: Track, k: int) -> BoundaryId:
    bid = track.members[k]
    if bid is None:
        raise ValueError(f"the track is not in keyframe {k + 1}")
    return bid


def _with_stand_ins(
    track: Track, index: int, tracks: list[Track], anchors: dict[int, np.ndarray], artworks: Sequence[Artwork]
) -> Track:
    present = track.present
    n = len(present)
    outlines: list[np.ndarray] = []
    for k in range(n):
        bid = track.members[k]
        if bid is not None:
            outlines.append(np.asarray(artworks[k].outline_of(bid), float))
            continue
        source, beside = _nearest_present(present, k, track.loop)
        shape = np.asarray(artworks[source].outline_of(_member(track, source)), float)
        centre = area_centroid(shape)
        parent = tracks[track.parent] if track.parent is not None else None
        if parent is not None and not parent.present[beside] and parent.present[source]:
            centre = area_centroid(np.asarray(artworks[source].outline_of(_member(parent, source)), float))
        anchor = anchors.get(beside, centre)
        outlines.append(anchor + STAND_IN_SCALE * (shape - centre))
    ends = track.segment_ends()
    centre_track: list[int | None] = []
    for s in range(len(ends)):
        parent = tracks[track.parent] if track.parent is not None else None
        moving_with_parent = (
            parent is not None and ends[s, 0] != ends[s, 1] and np.array_equal(parent.segment_ends()[s], ends[s])
        )
        centre_track.append(track.parent if moving_with_parent else None)
    return Track(track.role, track.members, tuple(outlines), track.parent, tuple(centre_track), track.loop)


__all__ = ["STAND_IN_SCALE", "BoundaryId", "Track", "build_tracks"]
