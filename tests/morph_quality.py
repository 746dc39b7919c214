"""Measures of a morph between dissimilar shapes (issue 20): does it tangle, balloon, or stop at keyframes?

Frames are outlines with the same number of points in corresponding order, an array of shape ``(F, P, 2)`` in
pixel coordinates (what :meth:`shapes_core.morph.Morph.outlines` returns); ``keyframe_frames`` are the indices
of the frames that show the keyframes (the first and the last frame among them), and ``segment_of_frame[f]``
is the segment ``k`` (between keyframes ``k`` and ``k + 1``) that frame ``f`` lies in. Every measure is
vectorised over frames and points.

* :func:`crossing_share`: the share of in-between frames whose outline crosses itself.
* :func:`keyframe_speeds` and :func:`resting_keyframes`: the outline's speed just before and just after every
  interior keyframe, relative to the morph's median speed; a keyframe where it falls below
  :data:`REST_RATIO` "rests" (the morph visibly stops there).
* :func:`overshoot`: how far each frame's size and bounding box go beyond its two keyframes'.
* The morphs to compare with: :func:`naive_linear_frames` (what a user gets by interpolating the points of
  two resampled outlines linearly) and :func:`c0_geodesic_morph` / :func:`c0_geodesic_frames` (the piecewise
  geodesic through the same keyframes, C0 at the keyframes).
* :func:`sequence_row` / :func:`sequence_table`: the issue's table, one dict per keyframe sequence, and
  :func:`table_totals`.

Importable from the tests (``sys.path`` holding ``tests/``: ``import morph_quality``) and from the benchmarks.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Mapping
from math import comb
from typing import NamedTuple

import numpy as np

from shapes_core.contours import extract_contour
from shapes_core.morph import Keyframe, Morph
from shapes_core.polygon import crossing_frames
from shapes_core.settings import MorphSettings

__all__ = [
    "CROSSING_MAX",
    "EXTENT_EXCESS_MAX",
    "NAIVE_OVERSHOOT_SLACK",
    "REST_RATIO",
    "SIZE_EXCESS_MAX",
    "FrameSet",
    "Overshoot",
    "best_cyclic_shift",
    "c0_geodesic_frames",
    "c0_geodesic_morph",
    "crossing_share",
    "frame_speeds",
    "image_keyframe",
    "inbetween",
    "keyframe_speeds",
    "morph_frames",
    "naive_linear_frames",
    "naive_looks_better",
    "outline_sizes",
    "overshoot",
    "resample_by_arc_length",
    "resting_keyframes",
    "segments_of_frames",
    "sequence_row",
    "sequence_table",
    "table_totals",
]

#: a keyframe rests when the outline's speed next to it is below this fraction of the morph's median speed.
#: A keyframe whose velocity is zeroed (ease 0, or untangling's last round) measures 0.02-0.1 at 30 frames a
#: segment, one whose velocity is quartered about 0.25, halved about 0.5; the issue's visible stop was
#: 0.18 / 1.06 = 0.17. The full-velocity (C1) keyframes of the sequences measured here are above 0.5
#: (``benchmarks/bench_dissimilar.py``), so 0.35 separates a slowing that keeps moving from a stop.
REST_RATIO = 0.35
#: targets of the issue: in-between frames that cross themselves, size and extent beyond the two keyframes'
CROSSING_MAX = 0.10
SIZE_EXCESS_MAX = 0.10
EXTENT_EXCESS_MAX = 0.10
#: the naive morph "looks better" only if its overshoot is no more than the default's plus this (absolute)
NAIVE_OVERSHOOT_SLACK = 0.01


class FrameSet(NamedTuple):
    """The frames of a morph with the bookkeeping the measures need.

    Attributes
    ----------
    frames : ndarray of shape (F, P, 2)
        Outlines in pixel coordinates, points in corresponding order.
    keyframe_frames : ndarray of int, shape (n,)
        Index of the frame that shows each keyframe (for a :class:`Morph`: the frame nearest its time).
    segment : ndarray of int, shape (F,)
        Segment of every frame (:func:`segments_of_frames`).
    """

    frames: np.ndarray
    keyframe_frames: np.ndarray
    segment: np.ndarray


class Overshoot(NamedTuple):
    """Per-frame overshoot (:func:`overshoot`) and its maxima."""

    size_excess: np.ndarray
    extent_excess: np.ndarray
    max_size_excess: float
    max_extent_excess: float


# ------------------------------------------------------------------ bookkeeping
def inbetween(n_frames, keyframe_frames):
    """Boolean mask of shape ``(n_frames,)``: True for the frames that show no keyframe.

    Parameters
    ----------
    n_frames : int
    keyframe_frames : array_like of int

    Returns
    -------
    ndarray of bool
    """
    mask = np.ones(int(n_frames), bool)
    mask[np.asarray(keyframe_frames, dtype=np.intp)] = False
    return mask


def segments_of_frames(n_frames, keyframe_frames):
    """The segment of every frame: ``k`` for the frames from keyframe ``k``'s frame up to (not including)
    keyframe ``k + 1``'s, the last keyframe's frame in the last segment.

    Parameters
    ----------
    n_frames : int
    keyframe_frames : array_like of int, shape (n,)
        Increasing frame indices of the keyframes (n >= 2).

    Returns
    -------
    ndarray of int, shape (n_frames,)
        Values in ``0 .. n - 2``.
    """
    key = np.asarray(keyframe_frames, dtype=np.intp)
    seg = np.searchsorted(key, np.arange(int(n_frames)), side="right") - 1
    return np.clip(seg, 0, key.size - 2)


# ------------------------------------------------------------------ crossings
def crossing_share(frames, keyframe_frames):
    """Share of the in-between frames whose outline crosses itself.

    Parameters
    ----------
    frames : array_like of shape (F, P, 2)
    keyframe_frames : array_like of int
        Frames that show keyframes: excluded (a keyframe's outline is the user's, crossing or not).

    Returns
    -------
    float
        In [0, 1]; 0 when there is no in-between frame. A frame crosses itself when
        :func:`shapes_core.polygon.crossing_frames` says so (two non-adjacent edges meet).
    """
    frames = np.asarray(frames, dtype=float)
    inner = inbetween(frames.shape[0], keyframe_frames)
    if not inner.any():
        return 0.0
    return float(np.mean(crossing_frames(frames[inner])))


# ------------------------------------------------------------------ speed at the keyframes
def frame_speeds(frames):
    """Outline speed between consecutive frames: the mean displacement of the points, in px per frame.

    Parameters
    ----------
    frames : array_like of shape (F, P, 2)

    Returns
    -------
    ndarray of shape (F - 1,)
        Entry ``i`` is the step from frame ``i`` to frame ``i + 1``.
    """
    frames = np.asarray(frames, dtype=float)
    return np.mean(np.linalg.norm(np.diff(frames, axis=0), axis=-1), axis=-1)


def keyframe_speeds(frames, keyframe_frames):
    """Speed just before and just after every interior keyframe, relative to the median speed of the morph.

    Parameters
    ----------
    frames : array_like of shape (F, P, 2)
    keyframe_frames : array_like of int, shape (n,)
        Frames of the keyframes; the first and the last have no speed on one side and are left out.

    Returns
    -------
    ndarray of shape (n - 2, 2)
        Row ``j`` is interior keyframe ``j + 1``: the step into its frame and the step out of it
        (:func:`frame_speeds`), each divided by the median of all steps. 1 is the morph's typical speed, 0 a
        stop. A morph that does not move at all gives NaN.
    """
    steps = frame_speeds(frames)
    key = np.asarray(keyframe_frames, dtype=np.intp)[1:-1]
    median = float(np.median(steps)) if steps.size else 0.0
    if median <= 0.0:
        return np.full((key.size, 2), np.nan)
    return np.column_stack([steps[key - 1], steps[key]]) / median


def resting_keyframes(speed_ratios, threshold=REST_RATIO):
    """Which interior keyframes rest: the speed on either side of them is below ``threshold``.

    Parameters
    ----------
    speed_ratios : array_like of shape (m, 2)
        :func:`keyframe_speeds`.
    threshold : float
        :data:`REST_RATIO` by default (its comment says how it was chosen).

    Returns
    -------
    ndarray of bool, shape (m,)
    """
    ratios = np.asarray(speed_ratios, dtype=float).reshape(-1, 2)
    return np.min(ratios, axis=1) < threshold


# ------------------------------------------------------------------ overshoot
def outline_sizes(outlines):
    """Size of outlines: the square root of the absolute shoelace area, in px.

    The square root makes the size linear in scale: an outline scaled by 1.3 is 1.3 times as large.

    Parameters
    ----------
    outlines : array_like of shape (F, P, 2), or a sequence of arrays of shape (M_f, 2)

    Returns
    -------
    ndarray of shape (F,)
    """
    if isinstance(outlines, np.ndarray) and outlines.ndim == 3:
        return _sizes(outlines)
    return np.array([float(_sizes(np.asarray(xy, dtype=float)[None])[0]) for xy in outlines])


def _sizes(batch):
    x, y = batch[..., 0] - batch[..., 0].mean(axis=-1, keepdims=True), batch[..., 1]
    area = 0.5 * np.sum(x * np.roll(y, -1, axis=-1) - np.roll(x, -1, axis=-1) * y, axis=-1)
    return np.sqrt(np.abs(area))


def overshoot(frames, segment_of_frame, keyframe_outlines):
    """How far every frame's size and bounding box go beyond those of its segment's two keyframes.

    Parameters
    ----------
    frames : array_like of shape (F, P, 2)
    segment_of_frame : array_like of int, shape (F,)
        Segment ``k`` of each frame: it lies between keyframes ``k`` and ``k + 1``.
    keyframe_outlines : sequence of array_like of shape (M_i, 2)
        The keyframes' outlines, in the frames' coordinates (any number of points each).

    Returns
    -------
    Overshoot
        ``size_excess[f]``: with ``s`` the frame's size (:func:`outline_sizes`, the square root of its
        |area|) and ``[lo, hi]`` the range of its two keyframes' sizes, ``s / hi - 1`` above the range,
        ``1 - s / lo`` below it, 0 inside (a circle scaled by 1.3 between two copies of itself: 0.3).
        ``extent_excess[f]``: how far the frame's bounding box reaches beyond the union of the two
        keyframes' bounding boxes (the largest of the four sides, 0 inside), divided by the larger of the two
        keyframes' box diagonals. The maxima are over all frames (a keyframe's own frame measures about 0).
    """
    frames = np.asarray(frames, dtype=float)
    seg = np.asarray(segment_of_frame, dtype=np.intp)
    key_size = outline_sizes(keyframe_outlines)
    key_lo = np.array([np.min(np.asarray(xy, dtype=float), axis=0) for xy in keyframe_outlines])
    key_hi = np.array([np.max(np.asarray(xy, dtype=float), axis=0) for xy in keyframe_outlines])
    key_diag = np.linalg.norm(key_hi - key_lo, axis=1)

    size = _sizes(frames)
    lo = np.minimum(key_size[seg], key_size[seg + 1])
    hi = np.maximum(key_size[seg], key_size[seg + 1])
    size_excess = np.maximum.reduce([size / hi - 1.0, 1.0 - size / lo, np.zeros_like(size)])

    box_lo = np.minimum(key_lo[seg], key_lo[seg + 1])
    box_hi = np.maximum(key_hi[seg], key_hi[seg + 1])
    beyond = np.maximum(box_lo - frames.min(axis=1), frames.max(axis=1) - box_hi).max(axis=1)
    extent_excess = np.maximum(beyond, 0.0) / np.maximum(key_diag[seg], key_diag[seg + 1])
    return Overshoot(size_excess, extent_excess, float(size_excess.max()), float(extent_excess.max()))


# ------------------------------------------------------------------ the naive linear morph
def resample_by_arc_length(outline, n_points):
    """A closed outline resampled to ``n_points`` points evenly spaced by arc length, from its first point.

    Parameters
    ----------
    outline : array_like of shape (M, 2)
        Closed polygon, the first point not repeated.
    n_points : int

    Returns
    -------
    ndarray of shape (n_points, 2)
    """
    xy = np.asarray(outline, dtype=float)
    closed = np.vstack([xy, xy[:1]])
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(closed, axis=0), axis=1))])
    at = np.arange(int(n_points)) * (arc[-1] / int(n_points))
    return np.column_stack([np.interp(at, arc, closed[:, 0]), np.interp(at, arc, closed[:, 1])])


def best_cyclic_shift(reference, outline):
    """The cyclic shift ``s`` of ``outline``'s points that best matches ``reference``'s, by least squares after
    centring both: ``s`` minimises ``sum_i |(outline[(i + s) % P] - c_o) - (reference[i] - c_r)|^2``.

    Parameters
    ----------
    reference, outline : array_like of shape (P, 2)

    Returns
    -------
    int
        Use ``np.roll(outline, -s, axis=0)``. Found for all P shifts at once by FFT cross-correlation.
    """
    a = np.asarray(reference, dtype=float)
    b = np.asarray(outline, dtype=float)
    a = a - a.mean(axis=0)
    b = b - b.mean(axis=0)
    # the squared distance is |a|^2 + |b|^2 - 2 corr(s): the best shift maximises the correlation
    corr = np.fft.ifft(np.conj(np.fft.fft(a, axis=0)) * np.fft.fft(b, axis=0), axis=0).real.sum(axis=1)
    return int(np.argmax(corr))


def naive_linear_frames(outlines, n_per_segment, n_points=500):
    """The naive morph a user compares with: points interpolated linearly in pixels between keyframes.

    Each keyframe outline is resampled by arc length to ``n_points`` points, oriented with a positive
    shoelace area on ``(x, y)`` as given (counter-clockwise in math orientation, clockwise on screen with y
    down: the orientation of :func:`shapes_core.contours.extract_contour`), and cyclically shifted to best
    match the previous keyframe (:func:`best_cyclic_shift`); consecutive keyframes are then interpolated
    linearly, point by point, with ``n_per_segment`` frame steps per segment.

    Parameters
    ----------
    outlines : sequence of array_like of shape (M_i, 2)
        The keyframe outlines (two or more), in pixel coordinates.
    n_per_segment : int
        Frame steps per segment: ``(n - 1) * n_per_segment + 1`` frames in all.
    n_points : int
        Points per frame.

    Returns
    -------
    FrameSet
        Keyframe ``k`` is frame ``k * n_per_segment``.
    """
    keys = []
    for xy in outlines:
        pts = resample_by_arc_length(xy, n_points)
        if _sizes(pts[None])[0] > 0 and _signed_area(pts) < 0:
            pts = resample_by_arc_length(np.asarray(xy, dtype=float)[::-1], n_points)
        if keys:
            pts = np.roll(pts, -best_cyclic_shift(keys[-1], pts), axis=0)
        keys.append(pts)
    keys = np.stack(keys)
    n_seg, steps = keys.shape[0] - 1, int(n_per_segment)
    u = np.arange(steps) / steps
    inner = (1.0 - u)[None, :, None, None] * keys[:-1, None] + u[None, :, None, None] * keys[1:, None]
    frames = np.concatenate([inner.reshape(n_seg * steps, n_points, 2), keys[-1:]])
    key_frames = np.arange(n_seg + 1) * steps
    return FrameSet(frames, key_frames, segments_of_frames(len(frames), key_frames))


def _signed_area(xy):
    x, y = xy[:, 0] - xy[:, 0].mean(), xy[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


# ------------------------------------------------------------------ frames of a Morph
def morph_frames(morph, n_frames):
    """The frames of a :class:`~shapes_core.morph.Morph` at ``morph.frame_times(n_frames)``.

    Parameters
    ----------
    morph : Morph
    n_frames : int

    Returns
    -------
    FrameSet
        ``keyframe_frames``: the frame nearest each keyframe's time (on it when the frame count puts a frame
        on every keyframe, e.g. 61 frames for 2-6 uniformly timed keyframes).
    """
    return _frames_at(morph, np.asarray(morph.frame_times(n_frames), dtype=float))


def _frames_at(morph, ts):
    frames = np.asarray(morph.outlines(ts))
    key_times = np.asarray(morph.times)[: len(morph.keyframes)]
    key = np.argmin(np.abs(ts[None, :] - key_times[:, None]), axis=1)
    return FrameSet(frames, key, segments_of_frames(len(frames), key))


# ------------------------------------------------------------------ the C0 piecewise geodesic
def c0_geodesic_morph(keyframes, settings=None):
    """The C0 piecewise geodesic through the keyframes: a :class:`Morph` of them with every ease 0.

    An ease of 0 makes a keyframe's velocity 0 (:class:`~shapes_core.morphing.keyframes.Keyframe`), and with 0
    at both ends a Bézier segment of the fit is the geodesic between its keyframes
    (:func:`shapes_core.bezier.fit_c1`, ``velocity_scale``), for the pose path as for the shape path. The
    segments are then traversed with eased timing (slow at the keyframes); :func:`c0_geodesic_frames`
    samples them at constant speed. Untangling is skipped: it compares the path with these very geodesics.

    Parameters
    ----------
    keyframes : sequence of Keyframe
        Without holds (:func:`c0_geodesic_frames` maps frame times to path times directly).
    settings : MorphSettings, optional

    Returns
    -------
    Morph
    """
    if any(k.hold for k in keyframes):
        raise ValueError("c0_geodesic_morph: keyframes with a hold are not supported")
    eased = [dataclasses.replace(k, ease=0.0) for k in keyframes]
    try:
        return Morph(eased, settings, untangle=False)
    except TypeError:  # an older Morph without the untangle switch (benchmarks/bench_dissimilar.py --before)
        return Morph(eased, settings)


def c0_geodesic_frames(morph, n_frames):
    """Frames of :func:`c0_geodesic_morph`'s morph at constant speed along each geodesic segment.

    The frame times ``morph.frame_times(n_frames)`` are taken as uniform geodesic parameters ``u`` within each
    segment and mapped to the segment's local Bézier parameter ``s``: a segment whose control points all sit
    on its two end points (``j`` on the first, the rest on the last) is the geodesic at parameter
    ``u(s) = sum_{i >= j} B_{i,d}(s)`` (Bernstein polynomials), inverted here on a fine grid. A segment of
    another form (the fit changed) keeps the plain frame times.

    Parameters
    ----------
    morph : Morph
        From :func:`c0_geodesic_morph`.
    n_frames : int

    Returns
    -------
    FrameSet
    """
    ts = np.asarray(morph.frame_times(n_frames), dtype=float)
    knots = np.asarray(morph.shape_curve.times, dtype=float)
    seg = np.clip(np.searchsorted(knots, ts, side="right") - 1, 0, len(knots) - 2)
    h = knots[seg + 1] - knots[seg]
    u = (ts - knots[seg]) / h
    s = u.copy()
    for k, control in enumerate(morph.shape_curve.segments):
        on_end = _end_point_pattern(np.asarray(control))
        if on_end is not None:
            s[seg == k] = _invert_bernstein(on_end, u[seg == k])
    return _frames_at(morph, knots[seg] + s * h)


def _end_point_pattern(control):
    """0/1 per control point (on the first / last end point), or None when one is on neither."""
    flat = control.reshape(control.shape[0], -1)
    scale = max(float(np.abs(flat).max()), 1e-12)
    on_first = np.all(np.abs(flat - flat[0]) <= 1e-9 * scale, axis=1)
    on_last = np.all(np.abs(flat - flat[-1]) <= 1e-9 * scale, axis=1)
    if not np.all(on_first | on_last):
        return None
    return np.where(on_first, 0.0, 1.0)


def _invert_bernstein(coefficients, u, grid=4001):
    """``s`` with ``sum_i c_i B_{i,d}(s) = u`` for 0/1 coefficients ``c`` (an increasing polynomial)."""
    d = coefficients.size - 1
    s_grid = np.linspace(0.0, 1.0, grid)
    i = np.arange(d + 1)
    basis = np.array([comb(d, k) for k in i]) * s_grid[:, None] ** i * (1.0 - s_grid[:, None]) ** (d - i)
    u_grid = basis @ coefficients
    return np.interp(u, u_grid, s_grid)


# ------------------------------------------------------------------ the table
def naive_looks_better(row):
    """Whether the naive linear morph looks better than the default one, from a :func:`sequence_row` row.

    It does when it has strictly fewer crossing in-between frames *and* no more overshoot: its largest size
    excess and its largest extent excess (:func:`overshoot`) are each at most the default morph's plus
    :data:`NAIVE_OVERSHOOT_SLACK` (1 percentage point).

    Parameters
    ----------
    row : dict

    Returns
    -------
    bool
    """
    fewer_crossings = row["crossings_naive"] < row["crossings_default"]
    slack = NAIVE_OVERSHOOT_SLACK
    no_more_size = row["naive_size_excess"] <= row["size_excess"] + slack
    no_more_extent = row["naive_extent_excess"] <= row["extent_excess"] + slack
    return bool(fewer_crossings and no_more_size and no_more_extent)


def sequence_row(name, keyframes, n_frames=61, settings=None):
    """Measure one keyframe sequence: the default morph against the naive linear one and the C0 geodesic.

    Parameters
    ----------
    name : str
    keyframes : sequence of Keyframe
        Two or more, without holds.
    n_frames : int
        Frames of each morph; ``n_frames - 1`` must be a multiple of the number of segments (61 and 121 are,
        for 2 to 6 keyframes), so that every keyframe is on a frame, the naive morph's too.
    settings : MorphSettings, optional
        For the default morph and the C0 geodesic (default ``MorphSettings()``).

    Returns
    -------
    dict
        ``name``, ``keyframes`` (their names), ``points`` (per frame);
        ``crossings_default``, ``crossings_naive``, ``crossings_c0``: :func:`crossing_share` of each morph;
        ``crossing_frames``: the default morph's in-between frames that cross;
        ``speed_ratios`` (:func:`keyframe_speeds`), ``resting`` (count, :func:`resting_keyframes`),
        ``min_speed_ratio`` (NaN with no interior keyframe);
        ``size_excess``, ``extent_excess``: the default morph's largest :func:`overshoot`, and
        ``naive_size_excess``, ``naive_extent_excess`` the naive one's;
        ``velocity_scale``: the default fit's velocity factors per keyframe (what untangling left of the C1
        velocity: 1 untouched, 0 stopped); ``naive_better`` (:func:`naive_looks_better`); ``time``: seconds
        to fit the default morph and compute its frames; ``total_time``: for the whole row.
    """
    settings = MorphSettings() if settings is None else settings
    keyframes = list(keyframes)
    n_seg = len(keyframes) - 1
    if (n_frames - 1) % n_seg:
        raise ValueError(f"{name}: {n_frames} frames do not put a frame on each of {len(keyframes)} keyframes")
    started = time.perf_counter()
    morph = Morph(keyframes, settings)
    default = morph_frames(morph, n_frames)
    fitted = time.perf_counter() - started
    c0 = c0_geodesic_frames(c0_geodesic_morph(keyframes, settings), n_frames)
    naive = naive_linear_frames([k.outline for k in keyframes], (n_frames - 1) // n_seg, default.frames.shape[1])

    ratios = keyframe_speeds(default.frames, default.keyframe_frames)
    over = overshoot(default.frames, default.segment, morph.keyframe_outlines)
    naive_over = overshoot(naive.frames, naive.segment, list(naive.frames[naive.keyframe_frames]))
    crossing = crossing_frames(default.frames) & inbetween(len(default.frames), default.keyframe_frames)
    row = dict(
        name=name,
        keyframes=[k.name for k in keyframes],
        points=int(default.frames.shape[1]),
        crossings_default=crossing_share(default.frames, default.keyframe_frames),
        crossings_naive=crossing_share(naive.frames, naive.keyframe_frames),
        crossings_c0=crossing_share(c0.frames, c0.keyframe_frames),
        crossing_frames=np.flatnonzero(crossing).tolist(),
        speed_ratios=ratios,
        resting=int(resting_keyframes(ratios).sum()),
        min_speed_ratio=float(ratios.min()) if ratios.size else float("nan"),
        size_excess=over.max_size_excess,
        extent_excess=over.max_extent_excess,
        naive_size_excess=naive_over.max_size_excess,
        naive_extent_excess=naive_over.max_extent_excess,
        velocity_scale=np.asarray(morph.velocity_scale, dtype=float).tolist(),
        time=fitted,
    )
    row["naive_better"] = naive_looks_better(row)
    row["total_time"] = time.perf_counter() - started
    return row


def sequence_table(sequences, n_frames=61, settings=None):
    """:func:`sequence_row` for every sequence of a mapping ``name -> keyframes``, in order.

    Parameters
    ----------
    sequences : mapping of str to sequence of Keyframe
    n_frames : int
    settings : MorphSettings, optional

    Returns
    -------
    list of dict
    """
    return [sequence_row(name, keys, n_frames, settings) for name, keys in _items(sequences)]


def _items(sequences):
    return sequences.items() if isinstance(sequences, Mapping) else list(sequences)


def table_totals(rows):
    """How many sequences meet each of the issue's targets.

    Parameters
    ----------
    rows : sequence of dict
        :func:`sequence_row` rows.

    Returns
    -------
    dict
        ``sequences``: the count; ``crossings_ok``: in-between frames crossing <= :data:`CROSSING_MAX`;
        ``not_worse``: the default morph crosses in no more frames than the naive one or the C0 geodesic
        (both); ``no_rest``: no resting keyframe; ``overshoot_ok``: size excess <= :data:`SIZE_EXCESS_MAX`
        and extent excess <= :data:`EXTENT_EXCESS_MAX`; ``all_ok``: all four.
    """
    ok = {
        "crossings_ok": [r["crossings_default"] <= CROSSING_MAX for r in rows],
        "not_worse": [r["crossings_default"] <= min(r["crossings_naive"], r["crossings_c0"]) for r in rows],
        "no_rest": [r["resting"] == 0 for r in rows],
        "overshoot_ok": [r["size_excess"] <= SIZE_EXCESS_MAX and r["extent_excess"] <= EXTENT_EXCESS_MAX for r in rows],
    }
    totals = {"sequences": len(rows)} | {key: int(np.sum(v)) for key, v in ok.items()}
    totals["all_ok"] = int(np.sum(np.all(np.array(list(ok.values()), dtype=bool).reshape(4, -1), axis=0)))
    return totals


def image_keyframe(image, name=""):
    """A :class:`Keyframe` of an image: its outline (:func:`shapes_core.contours.extract_contour`) and its size.

    Parameters
    ----------
    image : ndarray of shape (H, W) or (H, W, 3)
        A silhouette or a photo (:mod:`hard_shapes`), or an image read by
        :func:`shapes_core.contours.load_image`.
    name : str

    Returns
    -------
    Keyframe
    """
    img = np.asarray(image)
    return Keyframe(outline=extract_contour(img), name=name, image_size=(img.shape[1], img.shape[0]))
