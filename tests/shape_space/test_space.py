import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from shapes_core.contours import extract_contour
from shapes_core.errors import DegenerateShapeError, InvalidInputError, NotOnManifoldError
from shapes_core.manifolds import Manifold
from shapes_core.polygon import polygon_length, resample_closed, sample_closed
from shapes_core.shape_space import GeodesicCache, ShapeSpace, WarmStartedSpace
from shapes_core.shape_space.closed import closure_residual
from shapes_core.shape_space.srv import l2_inner, quarter_turn
from tests import hard_shapes as hs
from tests.shape_space.curves import blob, ellipse, smooth_warp, star

N = 100


@pytest.fixture(scope="module")
def space():
    return ShapeSpace(N, elastic=False)


@pytest.fixture(scope="module")
def elastic():
    return ShapeSpace(N, elastic=True)


@pytest.fixture(scope="module")
def points(elastic):
    """Five nearby aligned representatives (a short chain of blobs)."""
    base = elastic.from_curve(blob(1))
    out = [base]
    for s in range(2, 6):
        out.append(elastic.align(out[-1], blob(1, amp=0.15 + 0.02 * s) * 0.5 + blob(s) * 0.5).q)
    return np.stack(out)


def test_is_a_manifold_with_the_l2_inner_product(space):
    assert isinstance(space, Manifold)
    assert space.point_shape == (N, 2) and space.inner_scale == 1.0 / N and space.dim == 2 * N - 3
    q = space.from_curve(star())
    space.check_point(q)
    u = np.random.default_rng(0).normal(size=q.shape)
    np.testing.assert_allclose(space.inner(q, u, u), l2_inner(u, u), rtol=1e-14)


def test_from_curve_and_to_curve(space):
    xy = ellipse(n=333, rot=0.3, scale=5.0, shift=(10.0, 4.0))
    q = space.from_curve(xy)
    np.testing.assert_allclose(space.inner(q, q, q), 1.0, atol=1e-14)
    assert np.linalg.norm(closure_residual(q)) < 1e-11
    beta = space.to_curve(q)
    np.testing.assert_allclose(polygon_length(beta), 1.0, rtol=1e-12)
    ref = resample_closed(xy, N)
    ref = (ref - ref.mean(0)) / polygon_length(ref)
    np.testing.assert_allclose(beta - beta.mean(0), ref, atol=1e-12)


@pytest.mark.parametrize("make", [lambda **k: star(k=3, amp=0.3, **k), lambda **k: blob(4, **k)])
def test_distance_is_invariant_to_pose_start_point_and_sampling(space, elastic, make):
    xy = make(n=3000)
    moved = make(n=2711, rot=2.2, start=0.9, scale=13.0, shift=(40.0, -7.0))
    other = blob(99, n=3000)
    for s in (space, elastic):
        far = s.distance(xy, other)
        assert far > 0.05
        assert s.distance(xy, moved) < 1e-3 * far
    warped = make(n=3000, warp=smooth_warp)  # a smooth reparametrisation of the same outline
    assert elastic.distance(xy, warped) < 1e-3 * elastic.distance(xy, other)


def test_an_outline_and_its_own_uniform_sampling_are_at_distance_zero(space, elastic):
    """The N-gon that from_curve samples is the same shape: the reverse match of a reference (aligning its
    N-gon to the other outline) finds that exactly, also for a silhouette with thin parts."""
    for xy in (star(k=3, amp=0.3), extract_contour(hs.SHAPES["horse"]())):
        own = elastic.to_curve(elastic.from_curve(xy))
        assert elastic.distance(xy, own) < 1e-9
        assert elastic.distance(own, xy) < 1e-9


def test_distance_is_the_shorter_one_sided_geodesic(elastic):
    a, b = star(k=3, amp=0.3), blob(5)
    one_sided = [float(elastic.shape_geodesic(x, y)[0].length) for x, y in ((a, b), (b, a))]
    assert elastic.distance(a, b) == pytest.approx(min(one_sided), abs=1e-12)


def test_elastic_distance_is_smaller_than_rigid(space, elastic):
    a, b = star(k=3, amp=0.3), blob(5)
    assert elastic.distance(a, b) < space.distance(a, b)


@settings(max_examples=4, deadline=None)
@given(seeds=st.lists(st.integers(0, 10_000), min_size=3, max_size=3, unique=True))
def test_distance_is_symmetric_and_satisfies_the_triangle_inequality(seeds):
    s = ShapeSpace(64, elastic=True)
    a, b, c = (blob(x, n=800) for x in seeds)
    dab, dbc, dac = s.distance(a, b), s.distance(b, c), s.distance(a, c)
    assert s.distance(b, a) == dab
    assert dac <= dab + dbc + 1e-12
    assert dab <= dac + dbc + 1e-12 and dbc <= dab + dac + 1e-12


def test_geodesic_curves_are_closed_unit_length(elastic):
    curves = elastic.geodesic_curves(star(), blob(3), n_steps=7)
    assert curves.shape == (7, N, 2)
    # the first curve is star(), normalised, in its own orientation: every vertex lies on that outline (where
    # the correspondence puts it: the path may have been found from blob's side and walked back)
    own = elastic.to_curve(elastic.from_curve(star()))
    dense = sample_closed(own, np.linspace(0.0, 1.0, 20000, endpoint=False))
    gap = np.min(np.linalg.norm(curves[0][:, None] - dense[None], axis=-1), axis=1)
    assert gap.max() < 1e-3 * polygon_length(own)
    # the closing edge (vertex N-1 back to vertex 0) closes the polygon: total length 1
    np.testing.assert_allclose(polygon_length(curves), 1.0, rtol=1e-10)


# ------------------------------------------------------------------ manifold semantics
@pytest.mark.parametrize("realign", [True, False])
def test_exp_log_inverse_and_dist(points, realign):
    m = ShapeSpace(N, realign=realign)
    p, q = points[:-1], points[1:]
    q = np.stack([q[0], np.roll(q[1], 0, 0), q[2], q[3]])
    if realign:
        q = q.copy()
        from shapes_core.shape_space.srv import rotate

        q = rotate(q, np.array([0.2, -0.1, 0.0, 0.05]))  # representatives not aligned in rotation
    v = m.log(p, q)
    np.testing.assert_allclose(m.project_tangent(p, v), v, atol=1e-12)
    np.testing.assert_allclose(m.exp(p, v), q, atol=1e-7)
    np.testing.assert_allclose(m.dist(p, q), m.norm(p, v), rtol=1e-9)
    np.testing.assert_allclose(m.dist(p, q), m.dist(q, p), rtol=1e-7)
    w = 0.5 * v
    np.testing.assert_allclose(m.log(p, m.exp(p, w)), w, atol=1e-8)
    np.testing.assert_allclose(m.exp(p, np.zeros_like(p)), p, atol=1e-15)


def test_log_horizontal_part_and_rotation_part(points):
    m = ShapeSpace(N, realign=True)
    from shapes_core.shape_space.srv import rotate

    p, q = points[0], rotate(points[1], 0.4)
    v = m.log(p, q)
    jp = quarter_turn(p)
    rot = m.inner(p, v, jp)
    np.testing.assert_allclose(rot, -m.geodesic_result(p, q).theta, atol=1e-12)
    assert abs(rot - 0.4) < 0.05  # log points to q: rotated by +0.4
    horizontal = v - rot * jp
    assert abs(m.inner(p, horizontal, jp)) < 1e-8 * m.norm(p, horizontal)
    # for aligned representatives log itself is horizontal
    v_al = m.log(points[0], points[1])
    assert abs(m.inner(p, v_al, jp)) < 1e-3 * m.norm(p, v_al)


def test_geodesic_endpoints_batched_equals_stacked_and_one_path_per_pair(points):
    m = ShapeSpace(N)
    p, q = points[:-1], points[1:]
    t = np.array([0.0, 0.3, 0.7, 1.0])
    g = m.geodesic(p, q, t)
    assert g.shape == (4, N, 2)
    np.testing.assert_allclose(g[0], p[0], atol=1e-15)
    np.testing.assert_allclose(g[3], q[3], atol=1e-12)
    for i in range(4):
        np.testing.assert_allclose(m.geodesic(p[i], q[i], t[i]), g[i], atol=1e-12)
    m.check_point(g)
    # de Casteljau's first level: pairs broadcast over times -> the same values
    ts = np.linspace(0, 1, 6)
    pb = np.broadcast_to(p[:, None], (4, 6, N, 2))
    qb = np.broadcast_to(q[:, None], (4, 6, N, 2))
    full = m.geodesic(pb, qb, np.broadcast_to(ts, (4, 6)))
    for i in range(4):
        np.testing.assert_allclose(full[i], m.geodesic(p[i], q[i], ts), atol=1e-12)
    # midpoint is equidistant (up to the discretisation of the path)
    mid = m.geodesic(p[0], q[0], 0.5)
    np.testing.assert_allclose(m.dist(p[0], mid), 0.5 * m.dist(p[0], q[0]), rtol=1e-4)


def test_geodesic_extrapolates_slightly_outside(points):
    m = ShapeSpace(N)
    p, q = points[0], points[1]
    g = m.geodesic(p, q, np.array([-1e-4, 0.0, 1e-4]))
    np.testing.assert_allclose(g[1], p, atol=1e-15)
    np.testing.assert_allclose(g[0] + g[2], 2 * p, atol=1e-6)


def test_warm_start_cache_gives_the_same_geodesics(points):
    m = ShapeSpace(N)
    cache = GeodesicCache()
    p, q = points[:-1], points[1:]
    rng = np.random.default_rng(1)
    frames = []
    for f in range(3):
        qf = m.exp(q, 0.003 * f * m.project_tangent(q, rng.normal(size=q.shape)))
        cache.next_batch()
        frames.append((m.geodesic(p, qf, 0.5, cache=cache), m.geodesic(p, qf, 0.5, init_path=None, cache=cache)))
        cold = ShapeSpace(N).geodesic(p, qf, 0.5)
        np.testing.assert_allclose(frames[-1][0], cold, atol=1e-8)
    assert cache.hits == 4 and cache.misses == 2


def test_warm_started_view_matches_explicit_cache_calls(points):
    """``WarmStartedSpace(S, cache).geodesic`` is ``S.geodesic(..., cache=cache)``, bit for bit."""
    m = ShapeSpace(N)
    p, q = points[:-1], points[1:]
    explicit, viewed = GeodesicCache(), GeodesicCache()
    view = WarmStartedSpace(m, viewed)
    for f in range(2):
        qf = m.exp(q, 0.002 * f * quarter_turn(q))
        explicit.next_batch()
        viewed.next_batch()
        np.testing.assert_array_equal(view.geodesic(p, qf, 0.3), m.geodesic(p, qf, 0.3, cache=explicit))
        np.testing.assert_array_equal(view.log(p, qf), m.log(p, qf, cache=explicit))
    assert (viewed.hits, viewed.misses) == (explicit.hits, explicit.misses) == (2, 2)
    assert view.point_shape == m.point_shape and view.inner_scale == m.inner_scale


def test_warm_starts_leave_the_space_unchanged(points):
    """Warm starts live in the caller's cache: the space has no attribute that a computation changes."""
    m = ShapeSpace(N)
    before = dict(vars(m))
    cache = GeodesicCache()
    for _ in range(2):
        cache.next_batch()
        m.geodesic(points[:-1], points[1:], 0.5, cache=cache)
        WarmStartedSpace(m, cache).dist(points[:-1], points[1:])
    assert cache.hits == 2
    assert vars(m).keys() == before.keys()
    assert all(vars(m)[k] is before[k] for k in before)


# ------------------------------------------------------------------ bad input
def test_bad_points_and_outlines_are_rejected(space):
    q = space.from_curve(star())
    with pytest.raises(NotOnManifoldError, match="not on"):
        space.check_point(2 * q)
    with pytest.raises(InvalidInputError, match="shape"):
        space.log(q[:50], q[:50])
    with pytest.raises(InvalidInputError, match="NaN"):
        space.exp(np.full_like(q, np.nan), q)
    with pytest.raises(DegenerateShapeError, match="distinct points"):
        space.distance(star(n=7), star())
    with pytest.raises(InvalidInputError, match="n_samples"):
        ShapeSpace(3)
    with pytest.raises(InvalidInputError, match="n_steps"):
        space.geodesic_curves(star(), blob(1), n_steps=1)
    with pytest.raises(InvalidInputError, match="GeodesicCache"):
        space.geodesic(q, q, 0.5, cache={})
    with pytest.raises(InvalidInputError, match="GeodesicCache"):
        WarmStartedSpace(space, None)


@pytest.mark.parametrize("bad", ["abc", None, float("nan"), float("inf"), 2.5, True])
def test_integer_settings_reject_non_integers_with_a_named_error(space, bad):
    with pytest.raises(InvalidInputError, match=r"n_samples must be an integer in 8\.\.20000"):
        ShapeSpace(bad)
    with pytest.raises(InvalidInputError, match="n_path must be an integer >= 2"):
        ShapeSpace(N, n_path=bad)
    with pytest.raises(InvalidInputError, match=r"n_steps must be an integer in 2\.\.100000"):
        space.geodesic_curves(star(), blob(1), n_steps=bad)


def test_exp_and_geodesic_reject_bad_vectors_and_shapes(space):
    q = space.from_curve(star())
    with pytest.raises(InvalidInputError, match="v contains NaN"):
        space.exp(q, np.full_like(q, np.nan))
    with pytest.raises(InvalidInputError, match=r"v must have shape \(\.\.\., 100, 2\)"):
        space.exp(q, np.zeros((N, 3)))
    with pytest.raises(InvalidInputError, match="q must have shape"):
        space.geodesic(q, q[:50], 0.5)
    with pytest.raises(InvalidInputError, match="do not broadcast"):
        space.log(np.stack([q, q]), np.stack([q, q, q]))


def test_geodesic_of_a_broadcast_pair_at_one_time_keeps_the_batch_shape(space):
    p = space.from_curve(star())
    q = space.align(p, blob(1)).q
    pb, qb = np.broadcast_to(p, (3, N, 2)), np.broadcast_to(q, (3, N, 2))
    out = space.geodesic(pb, qb, 0.5)
    assert out.shape == (3, N, 2)
    np.testing.assert_allclose(out, np.broadcast_to(space.geodesic(p, q, 0.5), (3, N, 2)), atol=1e-12)


def test_bad_outline_errors_name_the_outline(space):
    with pytest.raises(DegenerateShapeError, match="xy_b has 7 distinct points"):
        space.distance(star(), star(n=7))
    with pytest.raises(InvalidInputError, match="xy_a contains NaN"):
        space.geodesic_curves(np.full((20, 2), np.nan), star())
    with pytest.raises(DegenerateShapeError, match="xy_b has zero area"):
        space.shape_geodesic(star(), np.stack([np.arange(20.0), np.zeros(20)], axis=1))
