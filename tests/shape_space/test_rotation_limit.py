"""Alignment with a limited rotation: the constrained optimum, the chain's turn bound, and the morph default."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from shapes_core.shape_space import align_chain
from shapes_core.shape_space.align import limited_rotation, rotation_shift_correlation
from shapes_core.shape_space.srv import l2_inner, rotate
from tests.shape_space.curves import blob, star


@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 100_000), centre=st.floats(-3.0, 3.0), half=st.floats(0.05, 1.5))
def test_limited_rotation_is_the_constrained_optimum(seed, centre, half):
    rng = np.random.default_rng(seed)
    q0, q1 = rng.normal(size=(2, 12, 2))
    c = rotation_shift_correlation(q0, q1)
    theta, value = limited_rotation(c, (centre, half))
    grid = centre + np.linspace(-half, half, 4001)
    for tau in range(12):
        shifted = np.roll(q1, -tau, axis=0)
        vals = l2_inner(q0[None], rotate(np.broadcast_to(shifted, (grid.size,) + shifted.shape), grid))
        assert vals.max() <= value[tau] + 1e-12  # nothing in the range does better
        assert abs(np.angle(np.exp(1j * (theta[tau] - centre)))) <= half + 1e-12
        np.testing.assert_allclose(l2_inner(q0, rotate(shifted, theta[tau])), value[tau], rtol=1e-10, atol=1e-12)
    free_theta, free_value = limited_rotation(c)
    np.testing.assert_allclose(free_value, np.abs(c))
    assert np.all(value <= free_value + 1e-12)


def test_chain_turns_at_most_the_limit_and_finds_small_turns_exactly():
    shapes = [star(3, 0.3), blob(4), star(5, 0.25, rot=2.0), blob(9, rot=-1.0)]
    free = align_chain(shapes, n_samples=100, elastic=False)
    limited = align_chain(shapes, n_samples=100, elastic=False, max_rotation=np.radians(30))
    assert np.max(np.abs(np.diff(limited.angles))) <= np.radians(30) + 1e-12
    assert np.max(np.abs(np.diff(free.angles))) > np.radians(30)  # the limit matters for these
    # for one pair the limited match is the best within the range, so no better than the free one
    pair_free = align_chain([blob(4), blob(9, rot=-1.0)], n_samples=100, elastic=False)
    pair_limited = align_chain([blob(4), blob(9, rot=-1.0)], n_samples=100, elastic=False, max_rotation=np.radians(30))
    assert abs(pair_free.angles[1]) > np.radians(30) and abs(pair_limited.angles[1]) <= np.radians(30) + 1e-12
    assert pair_limited.values[1] < pair_free.values[1]
    # a keyframe that is the previous one turned by 20 degrees: within the limit, the exact turn is found
    turned = align_chain(
        [blob(3), blob(3, rot=np.radians(20))], n_samples=100, elastic=False, max_rotation=np.radians(30)
    )
    assert np.degrees(turned.angles[1]) == pytest.approx(20.0, abs=0.05)
    assert turned.values[1] == pytest.approx(1.0, abs=1e-4)


def test_limited_chain_still_reproduces_every_keyframe_in_place():
    from shapes_core.shape_space import compose_pose, curve_from_srv

    shapes = [star(3, 0.3, scale=40, shift=(100, 80)), blob(4, scale=30, rot=1.0), star(4, 0.2, scale=50)]
    chain = align_chain(shapes, n_samples=80, elastic=True, max_rotation=np.radians(45))
    for i in range(3):
        np.testing.assert_allclose(
            compose_pose(curve_from_srv(chain.q[i]), chain.pose(i)),
            chain.curves[i],
            atol=1e-9 * np.ptp(chain.curves[i]),
        )
