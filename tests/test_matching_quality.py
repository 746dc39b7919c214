"""Acceptance tests for morphs of detailed silhouettes (thin legs, antlers, tentacles): the issue's table.

The silhouettes are the procedural ones of :mod:`hard_shapes` (the project makes its own test data; the real
MPEG-7 silhouettes are only used by ``benchmarks/bench_matching.py``). Each test prints its measured values in
the assertion message.

IoU measure
-----------
A frame's outline is rasterised by pixel centres (:func:`fill_outline`: pixel (r, c) is inside when its
centre ``(c + 0.5, r + 0.5)`` is inside the polygon, even-odd) on the keyframe image's (H, W) and compared
with the silhouette mask. This is exact for the traced outline of a binary image: the traced contour of each
shape scores >= 0.99 (:func:`test_the_iou_measure_is_exact_for_the_traced_silhouettes`), so the 0.98
thresholds measure the morph and not the ruler. ``cv2.fillPoly(m, [np.round((xy - 0.5) * 16)...], 1,
cv2.LINE_8, 4)`` is *not* used: OpenCV's scan conversion rounds every edge to the nearest pixel centre and
fills inclusively, which adds up to half a pixel all round (a whole extra row and column for an axis-aligned
rectangle) -- about perimeter / 2 false pixels, so that the traced outline of the horse itself scores only
0.96 by it, below the threshold.
"""

from __future__ import annotations

import functools
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

import hard_shapes as hs  # noqa: E402
from hard_shapes import fill_outline  # noqa: E402

from shapes_core.contours import extract_contour  # noqa: E402
from shapes_core.morph import Keyframe, Morph  # noqa: E402
from shapes_core.settings import MorphSettings  # noqa: E402
from shapes_core.shape_space import ShapeSpace  # noqa: E402
from shapes_core.shape_space.srv import srv_from_curve  # noqa: E402

try:
    from shapes_core.polygon import crossing_frames
except ImportError:  # pragma: no cover - until shapes_core.polygon exists
    crossing_frames = None

N_FRAMES = 61
IOU_MIN = 0.98
CROSSING_MAX = 0.05
GEODESIC_RATIO_MAX = 1.02
PATH_LENGTH_RTOL = 0.01
SYMMETRY_RTOL = 0.01
ONE_SIDED_RTOL = 0.02


# ------------------------------------------------------------------ measuring helpers
def iou(xy, mask):
    filled = fill_outline(xy, mask.shape)
    return float((filled & mask).sum() / (filled | mask).sum())


def _segments_cross(xy):
    """Brute-force self-crossing test of one closed polygon (non-adjacent edges that properly intersect)."""
    p = np.asarray(xy, dtype=float)
    q = np.roll(p, -1, axis=0)
    m = len(p)
    i, j = np.triu_indices(m, 2)
    keep = ~((i == 0) & (j == m - 1))
    i, j = i[keep], j[keep]

    def orient(a, b, c):
        return np.sign((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]))

    a, b, c, d = p[i], q[i], p[j], q[j]
    return bool(np.any((orient(a, b, c) * orient(a, b, d) < 0) & (orient(c, d, a) * orient(c, d, b) < 0)))


def crossing(outlines):
    """Bool per frame: does its outline cross itself (``shapes_core.polygon.crossing_frames`` when present)."""
    if crossing_frames is not None:
        return np.asarray(crossing_frames(np.asarray(outlines)), dtype=bool)
    return np.array([_segments_cross(o) for o in outlines])  # pragma: no cover


# ------------------------------------------------------------------ the shapes and morphs (computed once)
@functools.cache
def image(name, *args):
    return hs.SHAPES[name](*args)


@functools.cache
def outline(name, *args):
    return extract_contour(image(name, *args))


def keyframe(name, *args):
    img = image(name, *args)
    return Keyframe(
        outline=outline(name, *args), name="-".join([name, *map(str, args)]), image_size=(img.shape[1], img.shape[0])
    )


class Run:
    """A default-settings morph through some keyframes, evaluated at 61 frames."""

    def __init__(self, specs):
        self.specs = specs
        self.masks = [hs.mask(image(*s)) for s in specs]
        self.morph = Morph([keyframe(*s) for s in specs], MorphSettings())
        self.ts = self.morph.frame_times(N_FRAMES)
        self.frames = self.morph.outlines(self.ts)
        times = np.asarray(self.morph.times)[: len(specs)]
        self.key_index = [int(np.argmin(np.abs(self.ts - t))) for t in times]
        assert np.allclose(self.ts[self.key_index], times, atol=1e-9), (self.ts, times)

    def names(self):
        return ["-".join([s[0], *map(str, s[1:])]) for s in self.specs]

    def keyframe_ious(self):
        return [iou(self.frames[f], mk) for f, mk in zip(self.key_index, self.masks)]

    def inbetween_crossing_fraction(self):
        inner = np.ones(len(self.ts), bool)
        inner[self.key_index] = False
        cross = crossing(self.frames)
        return float(cross[inner].mean()), np.flatnonzero(cross & inner)


@functools.cache
def run(specs):
    return Run(specs)


ANIMALS = (("horse",), ("deer",), ("camel",), ("elephant",))
HORSES = tuple(("horse", p) for p in hs.HORSE_POSES)
SIZES = (("bird",), ("fish",), ("bat",))  # 240 x 200, 320 x 200, 480 x 300


def _iou_report(r):
    return ", ".join(f"{n} {v:.4f}" for n, v in zip(r.names(), r.keyframe_ious()))


# ------------------------------------------------------------------ the measure itself
def test_the_iou_measure_is_exact_for_the_traced_silhouettes():
    """The ruler: an axis-aligned rectangle's outline fills exactly its pixels; each shape's traced outline
    scores >= 0.99 against its own mask (so the 0.98 thresholds below are reachable)."""
    img = np.zeros((60, 80), np.uint8)
    img[20:40, 10:50] = 255
    rect = np.array([[10.0, 20.0], [50.0, 20.0], [50.0, 40.0], [10.0, 40.0]])
    assert np.array_equal(fill_outline(rect, img.shape), img > 0)
    assert np.array_equal(fill_outline(rect[::-1], img.shape), img > 0)
    scores = {name: iou(outline(name), hs.mask(image(name))) for name in hs.SHAPES}
    assert min(scores.values()) >= 0.99, scores


def test_hard_shapes_have_thin_parts_that_200_samples_do_not_resolve():
    """The data is what it claims: 200 uniform samples of each quadruped are further apart than its legs
    are wide (6-9 px legs, 3-4 px antlers)."""
    from shapes_core.polygon import polygon_length

    spacing = {name: polygon_length(outline(name)) / 200 for name in ("horse", "deer", "camel", "bat", "octopus")}
    assert min(spacing.values()) > 6.5, spacing
    for pose in hs.HORSE_POSES:
        for facing in ("right", "left"):
            img = hs.horse(pose, facing)
            assert 200 <= min(img.shape) and max(img.shape) <= 500
    assert np.array_equal(hs.horse(0.25, "left"), hs.horse(0.25, "right")[:, ::-1])


# ------------------------------------------------------------------ keyframe fidelity
def test_keyframes_are_reproduced_horse_deer_camel_elephant():
    r = run(ANIMALS)
    values = r.keyframe_ious()
    assert min(values) >= IOU_MIN, (
        f"keyframe IoU (min {min(values):.4f}, need >= {IOU_MIN}): {_iou_report(r)}; "
        f"{r.frames.shape[1]} points per frame"
    )


def test_keyframes_are_reproduced_four_horses():
    r = run(HORSES)
    values = r.keyframe_ious()
    assert min(values) >= IOU_MIN, (
        f"keyframe IoU (min {min(values):.4f}, need >= {IOU_MIN}): {_iou_report(r)}; "
        f"{r.frames.shape[1]} points per frame"
    )


def test_four_horses_inbetween_frames_do_not_cross_themselves():
    r = run(HORSES)
    fraction, which = r.inbetween_crossing_fraction()
    assert fraction <= CROSSING_MAX, (
        f"{100 * fraction:.1f} % of the in-between frames cross themselves (need <= "
        f"{100 * CROSSING_MAX:.0f} %): frames {which.tolist()} of {N_FRAMES}"
    )


# ------------------------------------------------------------------ canvas
def test_canvas_holds_every_keyframe_when_a_later_image_is_larger():
    """bird (240 x 200) -> fish (320 x 200) -> bat (480 x 300): the frame is the union of the image rectangles,
    each image at its own pixel position (top-left at the origin), and every keyframe lies inside it, in place."""
    r = run(SIZES)
    sizes = [(image(*s).shape[1], image(*s).shape[0]) for s in SIZES]
    expected = (max(w for w, _ in sizes), max(h for _, h in sizes))
    w, h = r.morph.frame_size
    outside = {}
    for name, f in zip(r.names(), r.key_index):
        xy = r.frames[f]
        lo, hi = xy.min(axis=0), xy.max(axis=0)
        if lo[0] < -1e-6 or lo[1] < -1e-6 or hi[0] > w + 1e-6 or hi[1] > h + 1e-6:
            outside[name] = (lo.round(1).tolist(), hi.round(1).tolist())
    assert (w, h) == expected and not outside, (
        f"frame_size {(w, h)}, expected {expected} (image sizes {sizes}); keyframes outside the frame "
        f"(min, max): {outside}"
    )
    # in place: each keyframe's frame has its silhouette's centroid (pixel coordinates of its own image)
    for spec, f in zip(SIZES, r.key_index):
        ys, xs = np.nonzero(hs.mask(image(*spec)))
        centre = np.array([xs.mean() + 0.5, ys.mean() + 0.5])
        filled = fill_outline(r.frames[f], (h, w))
        fy, fx = np.nonzero(filled)
        got = np.array([fx.mean() + 0.5, fy.mean() + 0.5])
        assert np.linalg.norm(got - centre) < 1.5, (spec, got, centre)


def test_canvas_of_same_size_images_keeps_their_size():
    r = run(HORSES)
    img = image(*HORSES[0])
    assert r.morph.frame_size == (img.shape[1], img.shape[0])


# ------------------------------------------------------------------ geodesics
PAIRS = [(("bird",), ("fish",)), (("horse",), ("deer",)), (("cup",), ("octopus",)), (("camel",), ("elephant",))]
PAIR_IDS = [f"{a[0]}-{b[0]}" for a, b in PAIRS]


def _open_issue(reason, failing):
    """PAIRS as pytest params, the ``failing`` ids marked as strict expected failures (still open in issue 8)."""
    return [
        pytest.param(a, b, id=i, marks=[pytest.mark.xfail(strict=True, reason=reason)] if i in failing else [])
        for (a, b), i in zip(PAIRS, PAIR_IDS)
    ]


MIDPOINT_PAIRS = _open_issue(
    "issue 8, open: at N = 200 the geodesic's warped end is 0.06-0.23 away from its own outline (the warp "
    "compresses parts of it into few samples), so distances measured afresh from the midpoint disagree with "
    "the path; the slope bound also breaks the triangle inequality (cup-octopus). "
    "benchmarks/bench_consistency.py; README, Known limitations",
    {"bird-fish", "horse-deer", "cup-octopus", "camel-elephant"},
)
ONE_SIDED_PAIRS = _open_issue(
    "issue 8, open: the two one-sided geodesics end at differently coarsened copies of the outlines (5.4 % at "
    "N = 200, 1.6 % at N = 400); benchmarks/bench_consistency.py",
    {"bird-fish"},
)


@functools.cache
def space():
    return ShapeSpace(200, elastic=True)


@functools.cache
def one_sided(a, b):
    """Geodesic length from aligning b to a: ``S.shape_geodesic(a, b)[0].length``."""
    return float(space().shape_geodesic(outline(*a), outline(*b))[0].length)


@functools.cache
def distance(a, b):
    return float(space().distance(outline(*a), outline(*b)))


def _unit_srv(curve):
    q = srv_from_curve(np.asarray(curve, dtype=float))
    return q / np.sqrt(np.sum(q * q) / q.shape[0])


@pytest.mark.slow
@pytest.mark.parametrize(("a", "b"), MIDPOINT_PAIRS)
def test_geodesic_midpoint_is_halfway(a, b):
    """mid = geodesic_curves(a, b, 9)[4]: d(a, mid) + d(mid, b) is d(a, b), within 2 % (above: the path is not
    the shortest; below: d(a, b) was not the best alignment, the triangle inequality fails)."""
    S = space()
    mid = S.geodesic_curves(outline(*a), outline(*b), 9)[4]
    d_ab = distance(a, b)
    d_am = float(S.distance(outline(*a), mid))
    d_mb = float(S.distance(mid, outline(*b)))
    ratio = (d_am + d_mb) / d_ab
    assert 2.0 - GEODESIC_RATIO_MAX <= ratio <= GEODESIC_RATIO_MAX, (
        f"(d(a, mid) + d(mid, b)) / d(a, b) = ({d_am:.4f} + {d_mb:.4f}) / {d_ab:.4f} = {ratio:.4f}, "
        f"need <= {GEODESIC_RATIO_MAX} (and >= {2.0 - GEODESIC_RATIO_MAX})"
    )


@pytest.mark.parametrize(("a", "b"), PAIRS, ids=PAIR_IDS)
def test_distance_is_the_length_of_the_returned_geodesic(a, b):
    """S.distance(a, b) equals the length of the path geodesic_curves(a, b) returns: the sum of the L2 distances
    between the unit SRVs of consecutive curves (SRVs taken without resampling, so that the point
    correspondence of the path is kept)."""
    curves = space().geodesic_curves(outline(*a), outline(*b), 9)
    q = np.stack([_unit_srv(c) for c in curves])
    steps = np.sqrt(np.sum((q[1:] - q[:-1]) ** 2, axis=(1, 2)) / q.shape[1])
    length = float(steps.sum())
    d = distance(a, b)
    assert abs(length - d) <= PATH_LENGTH_RTOL * d, (
        f"distance {d:.4f}, geodesic_curves path length {length:.4f} (relative difference "
        f"{abs(length - d) / d:.4f}, need <= {PATH_LENGTH_RTOL}); one-sided lengths a->b {one_sided(a, b):.4f}, "
        f"b->a {one_sided(b, a):.4f}"
    )


@pytest.mark.parametrize(("a", "b"), PAIRS, ids=PAIR_IDS)
def test_distance_is_symmetric(a, b):
    d_ab, d_ba = distance(a, b), distance(b, a)
    assert abs(d_ab - d_ba) <= SYMMETRY_RTOL * min(d_ab, d_ba), (d_ab, d_ba)


@pytest.mark.parametrize(("a", "b"), ONE_SIDED_PAIRS)
def test_one_sided_alignment_finds_the_same_geodesic_both_ways(a, b):
    """Aligning b to a and aligning a to b find geodesics of the same length, within 2 %."""
    ab, ba = one_sided(a, b), one_sided(b, a)
    rel = abs(ab - ba) / min(ab, ba)
    assert rel <= ONE_SIDED_RTOL, (
        f"shape_geodesic(a, b).length {ab:.4f}, shape_geodesic(b, a).length {ba:.4f}: "
        f"relative difference {rel:.4f}, need <= {ONE_SIDED_RTOL}"
    )


# ------------------------------------------------------------------ mirrored keyframes
def test_a_keyframe_facing_the_other_way_gets_a_mirror_hint():
    mirror = pytest.importorskip("shapes_core.mirror")
    left, right = outline("horse", 0.0, "left"), outline("horse", 0.0, "right")
    hints = mirror.mirror_hints([left, right])
    assert [h.index for h in hints] == [1], hints
    assert mirror.mirror_hints([right, outline("horse", 0.25, "right")]) == []


# ------------------------------------------------------------------ size in between
@pytest.mark.parametrize("pair", [("cup", "octopus"), ("elephant", "octopus"), ("bird", "bat")])
def test_inbetween_frames_keep_a_size_between_the_keyframes(pair):
    """The apparent size (square root of the filled area) of every frame of a two-keyframe morph stays
    within 3 % of the range the two keyframes span. An octopus's perimeter is mostly tentacles: scaling the
    in-between shapes, smoother than it, to the interpolated perimeter made them up to 50 % larger than the
    cup and the octopus (202 -> 304 -> 177 px); the extent is what is interpolated now."""
    morph = Morph([keyframe(name) for name in pair], MorphSettings())
    frames = morph.outlines(morph.frame_times(21))
    x, y = frames[..., 0], frames[..., 1]
    size = np.sqrt(0.5 * np.abs(np.sum(x * np.roll(y, -1, axis=-1) - np.roll(x, -1, axis=-1) * y, axis=-1)))
    lo, hi = min(size[0], size[-1]), max(size[0], size[-1])
    assert 0.97 * lo <= size.min() and size.max() <= 1.03 * hi, size.round(1).tolist()
