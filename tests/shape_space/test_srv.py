import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from shapes_core.errors import DegenerateShapeError, InvalidInputError
from shapes_core.polygon import area_centroid, polygon_length, resample_closed, signed_area
from shapes_core.shape_space.closed import closure_residual
from shapes_core.shape_space.srv import curve_from_srv, l2_inner, prepare_outline, srv_from_curve
from tests.shape_space.curves import blob, ellipse, star


def test_resample_square_is_uniform_and_exact():
    sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    sq = np.vstack([np.linspace(sq[i], sq[(i + 1) % 4], 3, endpoint=False) for i in range(4)])  # 12 points
    beta = resample_closed(sq, 40)
    assert beta.shape == (40, 2)
    edges = np.linalg.norm(np.roll(beta, -1, 0) - beta, axis=1)
    np.testing.assert_allclose(edges, 0.1, atol=1e-14)
    np.testing.assert_allclose(beta[0], [0, 0], atol=0)
    np.testing.assert_allclose(beta[10], [1, 0], atol=1e-14)


def test_clockwise_input_becomes_counter_clockwise_keeping_first_vertex():
    xy = ellipse(n=300)[::-1]
    assert signed_area(xy) < 0
    poly = prepare_outline(xy)
    assert signed_area(poly) > 0
    np.testing.assert_array_equal(poly[0], xy[0])
    assert signed_area(resample_closed(poly, 64)) > 0


def test_repeated_closing_vertex_and_duplicates_are_dropped():
    xy = star(n=100)
    poly = prepare_outline(np.vstack([xy[:10], xy[9:10], xy[10:], xy[:1]]))
    np.testing.assert_array_equal(poly, xy)


@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 10_000), n=st.integers(8, 300))
def test_srv_inverse_is_exact(seed, n):
    beta = resample_closed(blob(seed, n=500), n) * 3.7 + [2.0, -1.0]
    q = srv_from_curve(beta)
    np.testing.assert_allclose(l2_inner(q, q), polygon_length(beta), rtol=1e-13)
    assert np.linalg.norm(closure_residual(q)) < 1e-13 * polygon_length(beta)
    back = curve_from_srv(q, closed=False) + beta[0]
    np.testing.assert_allclose(back, beta, atol=1e-13 * np.abs(beta).max())
    centred = curve_from_srv(q)
    np.testing.assert_allclose(area_centroid(centred), 0.0, atol=1e-13)
    np.testing.assert_allclose(centred, beta - area_centroid(beta), atol=1e-13 * np.abs(beta).max())


def test_srv_of_zero_length_edge_is_zero_not_nan():
    beta = resample_closed(ellipse(n=100), 32)
    beta = np.insert(beta, 5, beta[5], axis=0)
    q = srv_from_curve(beta)
    assert np.all(np.isfinite(q))
    np.testing.assert_array_equal(q[5], 0.0)
    np.testing.assert_allclose(curve_from_srv(q, closed=False) + beta[0], beta, atol=1e-14)


# ------------------------------------------------------------------ bad outlines
def test_nan_and_inf_are_rejected():
    xy = ellipse(n=50)
    xy[3, 0] = np.nan
    with pytest.raises(InvalidInputError, match="NaN or infinite"):
        prepare_outline(xy)
    xy[3, 0] = np.inf
    with pytest.raises(InvalidInputError, match="NaN or infinite"):
        prepare_outline(xy)


def test_wrong_shape_is_rejected():
    with pytest.raises(InvalidInputError, match=r"shape \(M, 2\)"):
        prepare_outline(np.zeros((10, 3)))
    with pytest.raises(InvalidInputError, match="n_points"):
        resample_closed(ellipse(n=50), 2)


def test_too_few_distinct_points():
    xy = np.repeat(ellipse(n=7), 5, axis=0)  # 35 points, 7 distinct
    with pytest.raises(DegenerateShapeError, match="7 distinct points.*at least 8"):
        prepare_outline(xy)


def test_zero_area_is_rejected():
    out = np.arange(20.0)
    back = np.arange(19.5, 0.0, -1.0)  # same line, interleaved points: no repeats
    x = np.concatenate([out, back])
    back_and_forth = np.stack([x, 2.0 * x], axis=1)
    with pytest.raises(DegenerateShapeError, match="zero area"):
        prepare_outline(back_and_forth)


def test_outline_traced_twice_is_rejected():
    xy = star(n=60)
    with pytest.raises(DegenerateShapeError, match="self-overlapping"):
        prepare_outline(np.vstack([xy, xy]))


def test_area_centroid_of_a_zero_area_figure_eight_is_finite():
    from shapes_core.polygon import area_centroid

    t = np.linspace(0, 2 * np.pi, 200, endpoint=False)
    eight = np.column_stack([np.sin(t), np.sin(t) * np.cos(t)]) + [3.0, -1.0]  # lobes of opposite sign
    np.testing.assert_allclose(area_centroid(eight), eight.mean(axis=0), atol=1e-12)
    square = np.array([[0.0, 0], [2, 0], [2, 2], [0, 2]])
    np.testing.assert_allclose(area_centroid(square), [1.0, 1.0], atol=1e-15)
