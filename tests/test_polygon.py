"""shapes_core.polygon: signed area and self-intersection detection.

Checked against two independent brute-force references written here (an exact rational one for integer-grid
polygons full of degeneracies, and a vectorised float one for larger generic polygons), known answers,
adjacency and degeneracy rules, invariance under re-indexing, chunking, batching and a loose complexity check.
"""

import time
from fractions import Fraction

import numpy as np
import pytest

from shapes_core import polygon as poly
from shapes_core.errors import InvalidInputError
from shapes_core.polygon import crossing_frames, is_simple, self_intersections, signed_area


# ------------------------------------------------------------------ independent references
def _nondegenerate_edges(xy):
    """Edges (index, start, end) of nonzero length, in cyclic order (exact comparison)."""
    m = len(xy)
    return [(k, tuple(xy[k]), tuple(xy[(k + 1) % m])) for k in range(m) if tuple(xy[k]) != tuple(xy[(k + 1) % m])]


def _cross(ax, ay, bx, by):
    return ax * by - ay * bx


def _meet_exact(p, q, r, s):
    """Closed segments p q and r s share a point? Exact (Fractions), parametric form."""
    p, q, r, s = ([Fraction(c) for c in pt] for pt in (p, q, r, s))
    d1 = (q[0] - p[0], q[1] - p[1])
    d2 = (s[0] - r[0], s[1] - r[1])
    w = (r[0] - p[0], r[1] - p[1])
    den = _cross(*d1, *d2)
    if den != 0:
        t = _cross(*w, *d2) / den
        u = _cross(*w, *d1) / den
        return 0 <= t <= 1 and 0 <= u <= 1
    if _cross(*w, *d1) != 0:  # parallel, distinct lines
        return False
    # collinear: project on d1 (nonzero) and compare intervals
    dd = d1[0] * d1[0] + d1[1] * d1[1]
    a = (w[0] * d1[0] + w[1] * d1[1]) / dd
    b = ((s[0] - p[0]) * d1[0] + (s[1] - p[1]) * d1[1]) / dd
    return max(min(a, b), 0) <= min(max(a, b), 1)


def reference_exact(xy):
    """O(M^2) exact reference: pairs of non-adjacent (in the list of nonzero edges) edges that share a point."""
    edges = _nondegenerate_edges([tuple(map(float, v)) for v in np.asarray(xy)])
    n = len(edges)
    out = set()
    for a in range(n):
        for b in range(a + 1, n):
            if min(b - a, n - (b - a)) <= 1:
                continue
            (i, p, q), (j, r, s) = edges[a], edges[b]
            if _meet_exact(p, q, r, s):
                out.add((min(i, j), max(i, j)))
    return out


def reference_float(xy):
    """O(M^2) vectorised float reference for generic polygons (no zero-length edges, no exact degeneracies)."""
    xy = np.asarray(xy, float)
    m = len(xy)
    i, j = np.triu_indices(m, 2)
    keep = ~((i == 0) & (j == m - 1))
    i, j = i[keep], j[keep]
    p, d1 = xy[i], np.roll(xy, -1, axis=0)[i] - xy[i]
    r, d2 = xy[j], np.roll(xy, -1, axis=0)[j] - xy[j]
    w = r - p
    den = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (w[:, 0] * d2[:, 1] - w[:, 1] * d2[:, 0]) / den
        u = (w[:, 0] * d1[:, 1] - w[:, 1] * d1[:, 0]) / den
    hit = (den != 0) & (t >= 0) & (t <= 1) & (u >= 0) & (u <= 1)
    return set(zip(i[hit].tolist(), j[hit].tolist()))


def as_set(pairs):
    pairs = np.asarray(pairs)
    assert pairs.ndim == 2 and pairs.shape[1] == 2
    return set(map(tuple, pairs.tolist()))


# ------------------------------------------------------------------ random polygons
def random_walk(rng, m):
    return np.cumsum(rng.normal(size=(m, 2)), axis=0)


def random_star(rng, m, sorted_angles=True):
    """Star-shaped about the origin (hence simple) when sorted: every angular gap is below pi."""
    t = 2 * np.pi * (np.arange(m) + rng.uniform(0, 0.9 if sorted_angles else 4.0, m)) / m
    r = rng.uniform(0.3, 1.5, m)
    return np.c_[r * np.cos(t), r * np.sin(t)]


def figure_eight(rng, m, noise=0.02):
    t = np.linspace(0, 2 * np.pi, m, endpoint=False) + rng.uniform(0, 2 * np.pi)
    xy = np.c_[np.sin(t), np.sin(t) * np.cos(t)]
    return xy + noise * rng.normal(size=xy.shape)


def fourier_curve(rng, m, k=6, amp=0.5):
    t = np.linspace(0, 2 * np.pi, m, endpoint=False)
    z = np.exp(1j * t)
    for n in range(2, k + 1):
        z = z + amp / n * (rng.normal() + 1j * rng.normal()) * np.exp(1j * n * t * rng.choice([-1, 1]))
    return np.c_[z.real, z.imag]


def wiggly_star(m, k=37, a=0.3):
    t = np.linspace(0, 2 * np.pi, m, endpoint=False)
    r = 1 + a * np.sin(k * t)
    return np.c_[r * np.cos(t), r * np.sin(t)]


def circle(m, r=1.0):
    t = np.linspace(0, 2 * np.pi, m, endpoint=False)
    return np.c_[r * np.cos(t), r * np.sin(t)]


def integer_polygon(rng, m, size=5):
    """Random polygon on a tiny integer grid: collinear overlaps, T-junctions, repeated vertices galore."""
    return rng.integers(0, size, size=(m, 2)).astype(float)


def integer_walk(rng, m):
    steps = rng.integers(-1, 2, size=(m, 2))  # includes zero steps: repeated vertices
    return np.cumsum(steps, axis=0).astype(float)


FLOAT_MAKERS = {
    "walk": random_walk,
    "star": random_star,
    "star_unsorted": lambda rng, m: random_star(rng, m, sorted_angles=False),
    "eight": figure_eight,
    "fourier": fourier_curve,
}


# ------------------------------------------------------------------ agreement with the references
@pytest.mark.parametrize("kind", sorted(FLOAT_MAKERS))
def test_matches_float_brute_force(kind):
    rng = np.random.default_rng(abs(hash(kind)) % 2**32)
    n_crossing = 0
    for _ in range(25):
        m = int(rng.integers(4, 300))
        xy = FLOAT_MAKERS[kind](rng, m)
        got = self_intersections(xy)
        ref = reference_float(xy)
        assert as_set(got) == ref, (kind, m)
        assert is_simple(xy) == (not ref)
        n_crossing += bool(ref)
    if kind == "walk":
        assert n_crossing > 20  # the references are not vacuous
    if kind == "star":
        assert n_crossing == 0  # star-shaped with sorted angles: always simple


@pytest.mark.parametrize("maker", [integer_polygon, integer_walk])
def test_matches_exact_brute_force_on_degenerate_integer_polygons(maker):
    rng = np.random.default_rng(7 if maker is integer_polygon else 8)
    n_simple = n_crossing = 0
    for _ in range(250):
        m = int(rng.integers(3, 14))
        xy = maker(rng, m)
        got = self_intersections(xy)
        ref = reference_exact(xy)
        assert as_set(got) == ref, xy.tolist()
        n_simple += not ref
        n_crossing += bool(ref)
    assert n_simple > 10 and n_crossing > 10


def test_output_format():
    rng = np.random.default_rng(3)
    xy = random_walk(rng, 120)
    got = self_intersections(xy)
    assert got.dtype.kind == "i" and got.ndim == 2 and got.shape[1] == 2
    assert np.all(got[:, 0] < got[:, 1])
    assert len(as_set(got)) == len(got)  # no duplicates
    assert np.array_equal(got, got[np.lexsort((got[:, 1], got[:, 0]))])  # sorted
    empty = self_intersections(circle(50))
    assert empty.shape == (0, 2) and empty.dtype.kind == "i"


def test_small_chunks_and_batches_give_the_same_answer(monkeypatch):
    rng = np.random.default_rng(11)
    cases = [random_walk(rng, 200), figure_eight(rng, 150), wiggly_star(400), integer_polygon(rng, 40)]
    frames = [random_walk(rng, 30) for _ in range(5)] + [circle(30), integer_walk(rng, 25)]
    expected = [as_set(self_intersections(xy)) for xy in cases]
    frames_expected = crossing_frames(frames)
    assert 0 < frames_expected.sum() < len(frames)
    for chunk in (1, 3, 17, 1000):
        monkeypatch.setattr(poly, "PAIR_CHUNK", chunk)
        assert [as_set(self_intersections(xy)) for xy in cases] == expected
        assert np.array_equal(crossing_frames(frames), frames_expected)
    for batch in (1, 40, 70, 10**6):  # frames per sweep: one, a few, all
        monkeypatch.setattr(poly, "BATCH_EDGES", batch)
        assert np.array_equal(crossing_frames(frames), frames_expected)


# ------------------------------------------------------------------ known answers
def test_square_and_convex_polygons_are_simple():
    square = [[0, 0], [1, 0], [1, 1], [0, 1]]
    assert self_intersections(square).shape == (0, 2)
    assert is_simple(square)
    assert is_simple(circle(1000))
    assert is_simple(wiggly_star(5000))


def test_bow_tie_has_exactly_edges_0_and_2():
    bow_tie = [[0, 0], [1, 1], [1, 0], [0, 1]]
    assert self_intersections(bow_tie).tolist() == [[0, 2]]
    assert not is_simple(bow_tie)


@pytest.mark.parametrize("m", [40, 200, 1000])
def test_figure_eight_crosses_once_through_the_closing_edge(m):
    # vertices at t = 2 pi (k + 1/2) / m: the closing edge m - 1 and edge m/2 - 1 cross at the origin
    t = 2 * np.pi * (np.arange(m) + 0.5) / m
    xy = np.c_[np.sin(t), np.sin(t) * np.cos(t)]
    assert self_intersections(xy).tolist() == [[m // 2 - 1, m - 1]]


def test_small_twist_makes_one_loop():
    m, k = 300, 123
    xy = circle(m)
    xy[[k, k + 1]] = xy[[k + 1, k]]  # swap two neighbours: a tiny loop
    assert self_intersections(xy).tolist() == [[k - 1, k + 1]]


def test_pentagram_every_non_adjacent_pair():
    t = 2 * np.pi * 2 * np.arange(5) / 5
    xy = np.c_[np.cos(t), np.sin(t)]
    assert self_intersections(xy).tolist() == [[0, 2], [0, 3], [1, 3], [1, 4], [2, 4]]


def test_vertex_touching_an_edge():
    # vertex 3 = (1, 0) lies in the middle of edge 0, so edges 2 and 3 touch it; nothing else meets
    xy = [[0, 0], [2, 0], [2, 2], [1, 0], [0, 2]]
    assert self_intersections(xy).tolist() == [[0, 2], [0, 3]]


def test_repeated_non_consecutive_vertex_is_a_touch():
    # two loops sharing the vertex (0, 0) (vertices 0 and 3): the non-adjacent edges around it touch there
    xy = [[0, 0], [1, 1], [1, -1], [0, 0], [-1, -1], [-1, 1]]
    assert as_set(self_intersections(xy)) == {(0, 2), (0, 3), (2, 5), (3, 5)}


# ------------------------------------------------------------------ adjacency and degeneracies
def test_closing_pair_is_adjacent_even_when_overlapping():
    # edges 3 = (1,0)->(0,0) and 0 = (0,0)->(2,0) fold onto each other but are adjacent (share vertex 0);
    # vertex 3 = (1,0) touches edge 0 through edge 2 -> only (0, 2)
    xy = [[0, 0], [2, 0], [1, 1], [1, 0]]
    assert self_intersections(xy).tolist() == [[0, 2]]


def test_triangles_and_tiny_inputs():
    assert self_intersections([[0, 0], [1, 0], [0, 1]]).shape == (0, 2)
    assert self_intersections([[0, 0], [1, 0], [2, 0]]).shape == (0, 2)  # flat triangle: all adjacent
    assert self_intersections(np.zeros((0, 2))).shape == (0, 2)
    assert self_intersections([[0, 0], [1, 1]]).shape == (0, 2)
    assert self_intersections(np.ones((6, 2))).shape == (0, 2)  # all one point
    assert is_simple([[0, 0], [1, 0], [0, 1]])


def test_zero_length_edges_do_not_touch_their_neighbours():
    square = [[0, 0], [0, 0], [1, 0], [1, 0], [1, 0], [1, 1], [0, 1], [0, 0]]  # repeats, also across the wrap
    assert self_intersections(square).shape == (0, 2)
    assert is_simple(square)
    xy = circle(500)
    xy = np.repeat(xy, np.random.default_rng(0).integers(1, 4, len(xy)), axis=0)
    assert self_intersections(xy).shape == (0, 2)
    # near-duplicates (rounding-level offsets) behave the same
    xy = circle(200)
    xy = np.insert(xy, [10, 50, 199], xy[[9, 49, 198]] * (1 + 1e-15), axis=0)
    assert self_intersections(xy).shape == (0, 2)


def test_zero_length_edges_keep_original_edge_indices():
    bow_tie = [[0, 0], [1, 1], [1, 1], [1, 0], [0, 1], [0, 1]]
    # edges: 0 (0,0)-(1,1), 1 zero, 2 (1,1)-(1,0), 3 (1,0)-(0,1), 4 zero, 5 (0,1)-(0,0)
    assert self_intersections(bow_tie).tolist() == [[0, 3]]


def test_collinear_overlap_counts_but_collinear_disjoint_does_not():
    # edges 4 = (3,0)->(1,0) overlaps edge 0 = (0,0)->(4,0); edges 3 and 5 end on edge 0
    xy = [[0, 0], [4, 0], [4, 2], [3, 2], [3, 0], [1, 0], [1, 2], [0, 2]]
    assert self_intersections(xy).tolist() == [[0, 3], [0, 4], [0, 5]]
    # edges 0 = [0,1] and 4 = [2,3] on the line y = 0, disjoint: a simple notched rectangle
    notch = [[0, 0], [1, 0], [1, -1], [2, -1], [2, 0], [3, 0], [3, 1], [0, 1]]
    assert self_intersections(notch).shape == (0, 2)
    # purely collinear overlap of two long edges in a thin "Z"
    z = [[0, 0], [10, 0], [10, 1], [5, 0.0], [2, 0], [2, -1]]
    assert as_set(self_intersections(z)) == reference_exact(z)
    assert (0, 3) in as_set(self_intersections(z))


def test_vertex_rounded_onto_an_edge_counts_as_touching():
    """A vertex computed as ``a + t (b - a)`` is off the edge by a rounding error, on either side: the
    relative zero band of the orientation test must call it touching every time (it never misses a touch)."""
    rng = np.random.default_rng(13)
    for _ in range(200):
        a = rng.normal(size=2) * rng.choice([1e-3, 1.0, 1e3])
        d = rng.normal(size=2)
        b = a + d
        v = a + rng.uniform(0.1, 0.9) * (b - a)
        n = np.array([-d[1], d[0]])
        xy = np.array([a, b, b + n, v, a + n])  # edges 2 and 3 come down to touch edge 0 at v
        assert self_intersections(xy).tolist() == [[0, 2], [0, 3]]


def test_far_from_origin_and_large_scale():
    rng = np.random.default_rng(5)
    for _ in range(10):
        xy = figure_eight(rng, 120)
        ref = as_set(self_intersections(xy))
        assert as_set(self_intersections(xy * 1e3 + 1e6)) == ref
        assert as_set(self_intersections(xy * 1e-6)) == ref


# ------------------------------------------------------------------ invariances
def _shift_pairs(pairs, s, m):
    return {tuple(sorted(((i - s) % m, (j - s) % m))) for i, j in pairs}


def _reverse_pairs(pairs, m):
    return {tuple(sorted(((m - 2 - i) % m, (m - 2 - j) % m))) for i, j in pairs}


@pytest.mark.parametrize("maker", [random_walk, figure_eight, integer_polygon, integer_walk])
def test_cyclic_shift_and_reversal(maker):
    rng = np.random.default_rng(21)
    for _ in range(20):
        m = int(rng.integers(5, 150))
        xy = maker(rng, m)
        base = as_set(self_intersections(xy))
        s = int(rng.integers(1, m))
        assert as_set(self_intersections(np.roll(xy, -s, axis=0))) == _shift_pairs(base, s, m)
        assert as_set(self_intersections(xy[::-1])) == _reverse_pairs(base, m)
        assert as_set(self_intersections(xy[:, ::-1])) == base  # swapping x and y
        assert as_set(self_intersections(-xy)) == base


# ------------------------------------------------------------------ batches
def test_crossing_frames_batch():
    square = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    bow_tie = np.array([[0, 0], [1, 1], [1, 0], [0, 1]], float)
    frames = np.stack([square, square + 0.5, bow_tie, square[::-1], bow_tie + 0.25])  # frames overlap in space
    got = crossing_frames(frames)
    assert got.dtype == bool and got.shape == (5,)
    assert got.tolist() == [False, False, True, False, True]


def test_crossing_frames_morph_like_sequence_matches_per_frame():
    m, n_frames = 240, 60
    a = circle(m)
    b = figure_eight(np.random.default_rng(2), m, noise=0.0)
    s = np.linspace(0, 1, n_frames)[:, None, None]
    frames = (1 - s) * a + s * b
    got = crossing_frames(frames)
    expected = np.array([bool(reference_float(f)) for f in frames])
    assert np.array_equal(got, expected)
    assert 0 < got.sum() < n_frames  # the sequence passes from simple to crossing
    assert np.array_equal(got, [not is_simple(f) for f in frames])


def test_crossing_frames_ragged_and_random():
    rng = np.random.default_rng(9)
    outlines = [FLOAT_MAKERS[k](rng, int(rng.integers(4, 200))) for k in sorted(FLOAT_MAKERS) for _ in range(8)]
    outlines += [integer_polygon(rng, 9) for _ in range(20)] + [np.zeros((0, 2)), np.ones((3, 2))]
    got = crossing_frames(outlines)
    expected = [bool(len(self_intersections(xy))) for xy in outlines]
    assert got.tolist() == expected
    assert 0 < sum(expected) < len(expected)
    assert crossing_frames(np.zeros((0, 10, 2))).shape == (0,)


def test_input_validation():
    with pytest.raises(InvalidInputError):
        self_intersections(np.zeros((5, 3)))
    with pytest.raises(InvalidInputError):
        self_intersections([[0, 0], [1, np.nan], [1, 1], [0, 1]])
    with pytest.raises(InvalidInputError):
        crossing_frames(np.zeros((4, 2)))
    with pytest.raises(InvalidInputError):
        signed_area(np.zeros((4, 3)))


def test_is_not_quadratic():
    """A 40 000-vertex smooth outline: brute force would need 8e8 pair tests (tens of seconds)."""
    xy = wiggly_star(40000)
    self_intersections(xy[:100])
    t = time.perf_counter()
    assert is_simple(xy)
    assert time.perf_counter() - t < 3.0


# ------------------------------------------------------------------ signed area
def test_signed_area_known_values_and_sign():
    square = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)  # counter-clockwise (y up)
    assert signed_area(square) == pytest.approx(1.0)
    assert signed_area(square[::-1]) == pytest.approx(-1.0)
    assert signed_area([[0, 0], [4, 0], [0, 3]]) == pytest.approx(6.0)
    assert signed_area([[0, 0], [0, 3], [4, 0]]) == pytest.approx(-6.0)
    assert signed_area(circle(4000, r=2.0)) == pytest.approx(4 * np.pi, rel=1e-5)
    assert signed_area([[0, 0], [1, 1], [1, 0], [0, 1]]) == pytest.approx(0.0)  # bow-tie lobes cancel
    # an L shape: 2x2 square minus a 1x1 corner
    assert signed_area([[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]]) == pytest.approx(3.0)
    assert signed_area(square + 1e8) == pytest.approx(1.0, rel=1e-9)  # far from the origin
    assert isinstance(signed_area(square), float)


def test_signed_area_batched_equals_stacked():
    rng = np.random.default_rng(4)
    xy = rng.normal(size=(3, 5, 17, 2))
    got = signed_area(xy)
    assert got.shape == (3, 5)
    stacked = np.array([[signed_area(xy[i, j]) for j in range(5)] for i in range(3)])
    assert np.allclose(got, stacked, rtol=1e-12, atol=1e-12)
    # and against the plain shoelace sum
    x, y = xy[..., 0], xy[..., 1]
    direct = 0.5 * np.sum(x * np.roll(y, -1, -1) - np.roll(x, -1, -1) * y, axis=-1)
    assert np.allclose(got, direct, rtol=1e-10, atol=1e-12)


def test_radius_of_gyration_known_values_and_invariances():
    from shapes_core.polygon import radius_of_gyration

    t = np.linspace(0.0, 2 * np.pi, 4000, endpoint=False)
    circle = np.c_[np.cos(t), np.sin(t)] * 7.0
    assert radius_of_gyration(circle) == pytest.approx(7.0, rel=1e-6)
    square = np.array([[0.0, 0.0], [6.0, 0.0], [6.0, 6.0], [0.0, 6.0]])
    assert radius_of_gyration(square) == pytest.approx(6.0 / np.sqrt(3.0), rel=1e-12)
    # the same polygon with extra vertices on one side (denser there): the same value, by arc length
    dense = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [3.0, 0.0], [6.0, 0.0], [6.0, 6.0], [0.0, 6.0]])
    assert radius_of_gyration(dense) == pytest.approx(radius_of_gyration(square), rel=1e-12)
    moved = (square - 3.0) @ np.array([[0.6, 0.8], [-0.8, 0.6]]) * 2.5 + [40.0, -9.0]
    assert radius_of_gyration(moved) == pytest.approx(2.5 * radius_of_gyration(square), rel=1e-12)
    batch = np.stack([square, moved[::-1]])
    np.testing.assert_allclose(radius_of_gyration(batch), [radius_of_gyration(square), radius_of_gyration(moved)])


def test_outline_size_is_the_geometric_mean_of_extent_and_root_area_floored_for_folded_outlines():
    from shapes_core.polygon import MIN_AREA_SHARE, outline_size, radius_of_gyration

    t = np.linspace(0, 2 * np.pi, 4000, endpoint=False)
    circle = 7.0 * np.column_stack([np.cos(t), np.sin(t)])
    assert outline_size(circle) == pytest.approx(7.0 * np.pi**0.25, rel=1e-5)  # sqrt(r * sqrt(pi) r)
    moved = 2.5 * circle[:, ::-1] + [3.0, -4.0]  # scaled, reflected, moved
    assert outline_size(moved) == pytest.approx(2.5 * outline_size(circle), rel=1e-12)
    eight = np.column_stack([np.sin(t), np.sin(t) * np.cos(t)])  # a figure of eight: its signed area cancels
    assert outline_size(eight) == pytest.approx(np.sqrt(MIN_AREA_SHARE) * radius_of_gyration(eight), rel=1e-9)
