"""Boundaries of consecutive keyframes matched (issue 21): parts to parts and holes to holes by shape, position
and size in their artwork; one without a partner grows from or shrinks to a point where it would be."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from matplotlib.path import Path as PolygonPath

from shapes_core.errors import InvalidInputError
from shapes_core.morphing.boundary_matching import match_boundaries
from shapes_core.topology import Artwork, Part, extract_artwork
from tests.test_topology_extraction import glyph


@pytest.fixture(scope="module")
def glyphs():
    return {t: extract_artwork(glyph(t, 160)) for t in ("B", "8", "O", "i", "j", ":", ".")}


def centroid_y(xy):
    return float(np.mean(xy[:, 1]))


def test_b_to_8_pairs_the_part_and_the_upper_and_lower_holes(glyphs):
    pairs = match_boundaries(glyphs["B"], glyphs["8"])
    assert [(p.role, p.paired) for p in pairs] == [("outer", True), ("hole", True), ("hole", True)]
    b_holes, eight_holes = glyphs["B"].parts[0].holes, glyphs["8"].parts[0].holes
    for p in pairs[1:]:
        upper_b = centroid_y(b_holes[p.hole_a]) < np.mean([centroid_y(h) for h in b_holes])
        upper_8 = centroid_y(eight_holes[p.hole_b]) < np.mean([centroid_y(h) for h in eight_holes])
        assert upper_b == upper_8


def test_i_to_j_pairs_dot_with_dot_and_stem_with_stem(glyphs):
    pairs = match_boundaries(glyphs["i"], glyphs["j"])
    assert all(p.paired and p.role == "outer" for p in pairs) and len(pairs) == 2
    i_parts, j_parts = glyphs["i"].parts, glyphs["j"].parts
    for p in pairs:  # the dot is the upper part of both
        assert (centroid_y(i_parts[p.part_a].outer) < 60) == (centroid_y(j_parts[p.part_b].outer) < 60)


def test_a_hole_without_a_partner_grows_from_a_point_inside_the_other_part(glyphs):
    pairs = match_boundaries(glyphs["O"], glyphs["B"])
    grown = [p for p in pairs if not p.paired]
    assert len(grown) == 1 and grown[0].role == "hole" and grown[0].hole_a is None
    part = glyphs["O"].parts[grown[0].part_a]
    assert PolygonPath(part.outer).contains_point(grown[0].anchor)
    assert not PolygonPath(part.holes[0]).contains_point(grown[0].anchor)  # in the ink, not in O's hole


def test_a_part_without_a_partner_shrinks_to_where_it_would_be(glyphs):
    colon, period = glyphs[":"], glyphs["."]
    pairs = match_boundaries(colon, period)
    gone = [p for p in pairs if not p.paired]
    kept = [p for p in pairs if p.paired]
    assert len(gone) == 1 and len(kept) == 1 and gone[0].part_b is None
    # the vanishing dot shrinks to a point on its own side of the dot that stays, as far as in the colon
    offset_a = centroid_y(colon.parts[gone[0].part_a].outer) - centroid_y(colon.parts[kept[0].part_a].outer)
    offset_b = gone[0].anchor[1] - centroid_y(period.parts[kept[0].part_b].outer)
    assert offset_b == pytest.approx(offset_a, rel=0.1)  # the two dots are alike: the same offset


def moved(art: Artwork, scale: float, shift) -> Artwork:
    def f(xy):
        return xy * scale + np.asarray(shift)

    parts = tuple(Part(f(p.outer), tuple(f(h) for h in p.holes)) for p in art.parts)
    return dataclasses.replace(art, parts=parts)


def key(pairs):
    return [(p.part_a, p.part_b, p.hole_a, p.hole_b) for p in pairs]


def test_the_matching_does_not_change_when_a_keyframe_moves_or_scales_as_a_whole(glyphs):
    for a, b in (("B", "8"), ("i", "j"), ("O", "B")):  # (":" -> "." is a tie: either dot may stay)
        expected = key(match_boundaries(glyphs[a], glyphs[b]))
        assert key(match_boundaries(moved(glyphs[a], 2.5, (300, -40)), glyphs[b])) == expected
        assert key(match_boundaries(glyphs[a], moved(glyphs[b], 0.5, (-10, 70)))) == expected


def boundaries_of(pairs, side: str) -> list[tuple[int, int]]:
    """``(part, hole)`` of every boundary of one side the pairs name (hole -1: the outer boundary)."""
    out = []
    for p in pairs:
        part, hole = getattr(p, f"part_{side}"), getattr(p, f"hole_{side}")
        if part is not None and (p.role == "outer" or hole is not None):
            out.append((part, -1 if hole is None else hole))
    return sorted(out)


def test_every_boundary_of_both_keyframes_appears_once(glyphs):
    for a, b in (("B", "O"), ("O", "B"), ("i", "."), (".", "i"), ("8", ":")):
        pairs = match_boundaries(glyphs[a], glyphs[b])
        for art, side in ((glyphs[a], "a"), (glyphs[b], "b")):
            expected = [(k, h) for k, part in enumerate(art.parts) for h in range(-1, len(part.holes))]
            assert boundaries_of(pairs, side) == sorted(expected), (a, b, side)


def _holes_paired(pairs):
    return sorted((p.hole_a, p.hole_b) for p in pairs if p.role == "hole" and p.paired)


def test_the_user_s_pairing_comes_first_and_the_rest_is_matched():
    b, eight = extract_artwork(glyph("B")), extract_artwork(glyph("8"))
    auto = _holes_paired(match_boundaries(b, eight))
    swapped = _holes_paired(match_boundaries(b, eight, forced=[((0, 0), (0, auto[0][1] ^ 1))]))
    assert swapped == [(0, auto[0][1] ^ 1), (1, auto[1][1] ^ 1)]  # one pair given, the other follows
    kept_apart = match_boundaries(b, eight, forced=[((0, 1), None)])
    assert _holes_paired(kept_apart) == [(0, auto[0][1])]  # hole 1 vanishes, so does one of the 8's
    assert sum(1 for p in kept_apart if p.role == "hole" and not p.paired) == 2
    i, j = extract_artwork(glyph("i")), extract_artwork(glyph("j"))
    apart = match_boundaries(i, j, forced=[((1, None), None)])  # the i's dot vanishes, the j's dot appears
    assert [(p.part_a, p.part_b) for p in apart if p.role == "outer"] == [(0, 0), (1, None), (None, 1)]


@pytest.mark.parametrize(
    ("forced", "message"),
    [([((3, None), (0, None))], "no part 3"), ([((0, 5), (0, 0))], "no hole 5"),
     ([((0, None), (0, 0))], "outer boundaries pair with outer ones"),
     ([((0, 0), (0, 0)), ((0, 0), (0, 1))], "paired twice")],
)  # fmt: skip
def test_a_pairing_that_names_what_is_not_there_is_refused(forced, message):
    b, eight = extract_artwork(glyph("B")), extract_artwork(glyph("8"))
    with pytest.raises(InvalidInputError, match=message):
        match_boundaries(b, eight, forced=forced)


def _dots(shift: float, n: int = 5) -> Artwork:
    """An n x n grid of discs of slightly different sizes, moved right by ``shift`` pixels."""
    t = np.linspace(0, 2 * np.pi, 40, endpoint=False)
    parts = []
    for k in range(n * n):
        r = 6 + 0.2 * k
        centre = np.array([40 + 40 * (k % n) + shift, 40 + 40 * (k // n)])
        parts.append(Part(centre + r * np.column_stack([np.cos(t), np.sin(t)])))
    parts.sort(key=lambda p: -abs(float(np.sum(p.outer[:, 0] * np.roll(p.outer[:, 1], -1)))))
    return Artwork(tuple(parts), (260, 260))


def test_many_parts_are_matched_to_their_neighbours_with_a_linear_number_of_shape_distances(monkeypatch):
    from shapes_core.shape_space import ShapeSpace

    calls = []
    original = ShapeSpace.distance
    monkeypatch.setattr(
        ShapeSpace, "distance", lambda self, x, y, elastic=None: calls.append(1) or original(self, x, y)
    )
    a, b = _dots(0.0), _dots(6.0)
    pairs = match_boundaries(a, b)
    for p in pairs:
        assert p.paired
        moved = b.parts[p.part_b].outer.mean(axis=0) - a.parts[p.part_a].outer.mean(axis=0)
        np.testing.assert_allclose(moved, [6.0, 0.0], atol=1e-9)  # each disc became itself, moved
    assert len(calls) <= 2 * 4 * 25  # at most CANDIDATES partners a side, not all 625 pairs
