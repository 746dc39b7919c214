"""The morph of artwork with parts and holes (shapes_core.artwork_morph, shapes_core.morphing.tracks)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from matplotlib.path import Path as PolygonPath
from test_topology_extraction import glyph, iou

from shapes_core.artwork_morph import ArtworkMorph
from shapes_core.boundary_layout import BoundaryLayout, holes_outside, points_inside
from shapes_core.errors import InvalidInputError, TooFewPointsError
from shapes_core.morph import Keyframe, Morph
from shapes_core.morphing.tracks import STAND_IN_SCALE
from shapes_core.polygon import area_centroid, signed_area
from shapes_core.render.raster import coverage
from shapes_core.sample_shapes import bird, fish, star
from shapes_core.settings import MorphSettings
from shapes_core.topology import Artwork, Part, extract_artwork


def glyph_morph(text: str, settings: MorphSettings | None = None) -> tuple[ArtworkMorph, list[Artwork]]:
    arts = [extract_artwork(glyph(ch)) for ch in text]
    keyframes = [Keyframe(outline=a.parts[0].outer, name=ch, image_size=a.image_size) for ch, a in zip(text, arts)]
    return ArtworkMorph(keyframes, arts, settings), arts


@pytest.fixture(scope="module")
def b8o():
    return glyph_morph("B8O")


@pytest.fixture(scope="module")
def ij_colon():
    return glyph_morph("ij:")


def _areas(morph: ArtworkMorph, ts: np.ndarray) -> np.ndarray:
    """|area| of every boundary at ``ts``: shape (T, B)."""
    return np.stack([np.abs(signed_area(b)) for b in morph.boundaries(ts)], axis=1)


@pytest.mark.parametrize("name", ["b8o", "ij_colon"])
def test_every_keyframe_frame_overlays_its_glyph_holes_and_parts_included(name, request):
    morph, arts = request.getfixturevalue(name)
    size = morph.frame_size
    for k, art in enumerate(arts):
        frame = morph.layout.split(morph.keyframe_outlines[k])
        drawn = coverage(frame, size, rule="even-odd") > 127
        assert iou(drawn, art.mask(size, rule="even-odd")) >= 0.97
        non_zero = coverage(frame, size, rule="non-zero") > 127
        assert iou(non_zero, drawn) >= 0.995  # outer boundaries positive, holes negative: both rules agree


def test_b_8_o_keeps_the_holes_that_both_keyframes_have_and_one_vanishes_into_the_ink(b8o):
    morph, arts = b8o
    assert [t.role for t in morph.tracks] == ["outer", "hole", "hole"]
    assert [bool(p) for p in morph.tracks[2].present] == [True, True, False]  # the 8's second hole: not in O
    ts = np.linspace(morph.t_start, morph.t_end, 81)
    areas = _areas(morph, ts)
    first = ts <= morph.times[1]
    assert np.all(areas[:, :2] > 0.3 * areas[0, :2].min())  # the ring and the first hole never close
    assert np.all(areas[first, 2] > 0.3 * areas[0, 2])  # the second hole lives while both keyframes have it
    assert areas[-1, 2] < 1e-9  # ... and is gone at O
    assert not morph.holes_outside(morph.outlines(ts)).any()


def test_a_boundary_vanishes_smoothly_area_to_zero_with_zero_slope(b8o):
    morph, _ = b8o
    t1, t2 = morph.times[1], morph.times[2]
    ts = np.linspace(t1, t2, 201)
    area = _areas(morph, ts)[:, 2]
    assert np.all(np.diff(area[100:]) <= 1e-6)  # shrinks, in the second half only down
    steps = np.abs(np.diff(area))
    assert steps.max() < 0.05 * area[0]  # no pop: no step of more than 5 % of its area
    # at the end it arrives at zero size with zero slope: the last 5 % of the segment hold under 1 % of it
    assert area[-11] < 0.01 * area[0]
    # its points close in on one point, which lies inside the O's ink
    last = morph.boundaries(np.array([t2]))[2][0]
    assert np.ptp(last, axis=0).max() < 1e-9
    o_ring = morph.layout.split(morph.keyframe_outlines[2])
    assert PolygonPath(o_ring[0]).contains_point(last[0]) and not PolygonPath(o_ring[1]).contains_point(last[0])


def test_the_envelope_is_c1_zero_slope_where_it_meets_a_keyframe():
    from shapes_core.morphing.tracks import Track

    track = Track("outer", ((0, None), None, None, (0, None)), (), None, (None, None, None))
    u = np.linspace(0, 1, 101)
    down, off, up = (track.envelope(np.full_like(u, s, dtype=int), u) for s in range(3))
    assert down[0] == 1 and down[-1] == 0 and up[0] == 0 and up[-1] == 1 and np.all(off == 0)
    h = u[1]
    for e in (down, up):
        assert abs(e[1] - e[0]) / h < 0.05 and abs(e[-1] - e[-2]) / h < 0.05  # slope ~ 0 at both ends
        assert np.all(np.diff(e) * np.sign(e[-1] - e[0]) >= 0)  # monotone


def test_i_j_colon_the_dot_stays_a_dot_and_the_stem_becomes_the_lower_dot(ij_colon):
    morph, arts = ij_colon
    assert len(morph.tracks) == 2 and all(t.always_present for t in morph.tracks)
    dot, stem = morph.tracks[1], morph.tracks[0]  # part 0 is the larger piece: the stem
    assert stem.members[2] == (1, None) and dot.members[2] == (0, None)  # ':' has its two dots the other way
    centre = [area_centroid(b) for b in morph.boundaries(np.linspace(morph.t_start, morph.t_end, 41))]
    assert np.all(centre[1][:, 1] < centre[0][:, 1])  # the dot stays above the stem in every frame


def test_a_dot_that_appears_grows_from_its_place_above_the_stem():
    morph, arts = glyph_morph("ıi")  # dotless i, then i: the dot appears
    assert len(morph.tracks) == 2 and [bool(p) for p in morph.tracks[1].present] == [False, True]
    ts = np.linspace(morph.t_start, morph.t_end, 101)
    area = _areas(morph, ts)[:, 1]
    assert area[0] < 1e-9 and area[-1] > 0 and np.all(np.diff(area) >= -1e-6)
    dot = morph.boundaries(ts)[1]
    stem_top = np.min(morph.boundaries(ts)[0][:, :, 1], axis=1)
    grow = area > 0
    assert np.all(area_centroid(dot[grow])[:, 1] < stem_top[grow])  # it grows above the stem, not inside it
    first = dot[0]
    assert np.ptp(first, axis=0).max() < 1e-9  # a point at the start


def test_one_outline_artwork_gives_the_same_frames_as_the_morph_of_today():
    outlines = [bird(), fish(), star()]
    keyframes = [Keyframe(outline=o) for o in outlines]
    arts = [Artwork((Part(o),), (400, 400)) for o in outlines]
    for loop in (False, True):
        settings = MorphSettings(loop=loop, n_samples=64)
        plain, art = Morph(keyframes, settings), ArtworkMorph(keyframes, arts, settings)
        ts = plain.frame_times(25)
        np.testing.assert_array_equal(art.outlines(ts), plain.outlines(ts))
        np.testing.assert_array_equal(art.times, plain.times)


def test_a_loop_joins_the_tracks_and_returns_to_the_first_keyframe():
    morph, arts = glyph_morph("B8", MorphSettings(loop=True))
    assert len(morph.tracks) == 3 and all(t.always_present for t in morph.tracks)
    first, end = morph.outlines(np.array([morph.t_start, morph.t_end]))
    np.testing.assert_allclose(first, end, atol=1e-6)


SQUARE = np.array([[0, 0], [10, 0], [10, 10], [0, 10]], float)


def test_holes_outside_finds_a_hole_that_leaves_its_part():
    square = SQUARE
    hole = np.array([[2, 2], [2, 4], [4, 4], [4, 2]], float)
    layout = BoundaryLayout((4, 4), ("outer", "hole"), (None, 0))
    inside = np.concatenate([square, hole])
    outside = np.concatenate([square, hole + [7, 0]])  # reaches x = 11
    assert holes_outside(np.stack([inside, outside, inside]), layout).tolist() == [False, True, False]
    gone = np.concatenate([np.repeat(SQUARE[:1], 4, axis=0), np.repeat(SQUARE[:1], 4, axis=0)])
    assert holes_outside(gone[None], layout).tolist() == [False]  # a part shrunk to a point with its hole


def test_points_inside_agrees_with_matplotlib():
    rng = np.random.default_rng(3)
    poly = star()[None] * 3 + 5
    pts = rng.uniform(poly.min(), poly.max(), (1, 400, 2))
    np.testing.assert_array_equal(points_inside(pts, poly)[0], PolygonPath(poly[0]).contains_points(pts[0]))


def test_layout_splits_frames_and_refuses_bad_layouts():
    layout = BoundaryLayout((3, 4), ("outer", "hole"), (None, 0))
    frame = np.arange(14.0).reshape(7, 2)
    a, b = layout.split(frame)
    assert a.shape == (3, 2) and b.shape == (4, 2) and layout.n_points == 7
    for counts, roles, parents in [((3,), ("hole",), (None,)), ((2,), ("outer",), (None,)),
                                   ((3, 3), ("outer", "hole"), (None, 1)), ((3,), ("middle",), (None,))]:  # fmt: skip
        with pytest.raises(InvalidInputError):
            BoundaryLayout(counts, roles, parents)


def test_bad_inputs_are_clear_errors():
    art = Artwork((Part(star()),), (400, 400))
    with pytest.raises(TooFewPointsError):
        ArtworkMorph([Keyframe(outline=star())], [art])
    with pytest.raises(InvalidInputError):
        ArtworkMorph([Keyframe(outline=star())] * 2, [art])


def test_stand_ins_are_the_partner_at_a_quarter_size_at_the_anchor(b8o):
    morph, arts = b8o
    track = morph.tracks[2]
    stand_in = track.outlines[2]
    source = arts[1].parts[0].holes[1]
    size = np.sqrt(abs(signed_area(stand_in)) / abs(signed_area(source)))
    assert size == pytest.approx(STAND_IN_SCALE)


def _point_on(xy: np.ndarray, k: int = 0) -> list[float]:
    return [float(v) for v in xy[k]]


def test_a_pin_on_a_hole_pins_that_hole_and_pairs_it():
    arts = [extract_artwork(glyph(c)) for c in "B8"]
    auto, _ = glyph_morph("B8")
    upper = next(t for t in auto.tracks if t.role == "hole" and t.members[0] == (0, 0))
    other = 1 - upper.members[1][1]  # the 8's hole the B's hole 0 does not become by itself
    pin = [_point_on(arts[0].parts[0].holes[0]), _point_on(arts[1].parts[0].holes[other])]
    keys = [Keyframe(outline=a.parts[0].outer, image_size=a.image_size, pins=p) for a, p in zip(arts, ([pin], None))]
    morph = ArtworkMorph(keys, arts)
    track = next(i for i, t in enumerate(morph.tracks) if t.members[0] == (0, 0))
    assert morph.tracks[track].members[1] == (0, other)  # the pin's pairing
    np.testing.assert_allclose(morph.morphs[track].keyframes[0].pins, [pin])  # its morph goes through the pin
    assert morph.morphs[0].keyframes[0].pins is None  # not the outer boundary's


def test_pins_that_cannot_hold_are_named():
    arts = [extract_artwork(glyph(c)) for c in "B8"]
    across = [_point_on(arts[0].parts[0].outer), _point_on(arts[1].parts[0].holes[0])]
    keys = [Keyframe(outline=a.parts[0].outer, image_size=a.image_size, name=n) for a, n in zip(arts, "B8")]
    with pytest.raises(InvalidInputError, match=r"keyframe 1 \(B\): pin 1 joins an outer boundary to a hole"):
        ArtworkMorph([dataclasses.replace(keys[0], pins=[across]), keys[1]], arts)
    holes = [_point_on(arts[0].parts[0].holes[0]), _point_on(arts[1].parts[0].holes[0])]
    with pytest.raises(InvalidInputError, match="pin 1 joins two boundaries that the pairing keeps apart"):
        ArtworkMorph([dataclasses.replace(keys[0], pins=[holes]), keys[1]], arts, forced=[[((0, 0), (0, 1))]])


def test_pose_normalize_centres_each_keyframe_s_artwork_at_one_size():
    morph, arts = glyph_morph("B8", MorphSettings(pose="normalize"))
    w, h = morph.frame_size
    sizes = []
    for k in range(2):
        frame = morph.layout.split(morph.keyframe_outlines[k])
        outers = [b for b, role in zip(frame, morph.layout.roles) if role == "outer"]
        area = sum(abs(float(signed_area(o))) for o in outers)
        centre = sum(abs(float(signed_area(o))) * area_centroid(o) for o in outers) / area
        np.testing.assert_allclose(centre, [w / 2, h / 2], atol=1.0)
        sizes.append(np.sqrt(area))
        assert iou(coverage(frame, (w, h), rule="even-odd") > 127, coverage(frame, (w, h)) > 127) > 0.99
    assert sizes[0] == pytest.approx(sizes[1], rel=0.02)  # one size: the ink's area
    sources, holes = morph.part_pictures(0)  # back in the images' pixels, for the picture fill
    np.testing.assert_allclose(sources[0].min(axis=0), arts[0].parts[0].outer.min(axis=0), atol=1.0)
