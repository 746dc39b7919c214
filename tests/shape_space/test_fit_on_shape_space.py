"""The C1 fit of the lead's ``shapes_core.bezier.fit_c1`` runs unchanged on ``ShapeSpace``."""

import numpy as np
import pytest

from shapes_core.bezier import fit_c1
from shapes_core.shape_space import ShapeSpace, align_chain
from tests.shape_space.curves import blob, ellipse, star

N = 64


@pytest.fixture(scope="module")
def fitted():
    m = ShapeSpace(N, elastic=True)
    frames = [star(k=3, amp=0.25, n=600), blob(3, n=600), ellipse(a=1.6, b=1.0, n=600), blob(6, n=600)]
    chain = align_chain(frames, N, elastic=True)
    return m, chain.q, fit_c1(m, chain.q, times=[0.0, 1.0, 2.5, 3.0])


def test_interpolates_the_keyframe_shapes(fitted):
    m, q, curve = fitted
    pts = curve.evaluate(curve.times)
    np.testing.assert_allclose(pts, q, atol=1e-9)
    mid = curve.evaluate(np.array([0.5, 1.7, 2.8]))
    m.check_point(mid)
    # the intermediate shapes are genuinely between the keyframes, not copies of them
    assert np.all(m.dist(mid[1], q[1:3]) > 1e-3)


def test_is_c1_at_the_knots(fitted):
    m, q, curve = fitted
    for knot in (1, 2):
        left = curve.knot_velocity(knot, "left")
        right = curve.knot_velocity(knot, "right")
        scale = m.norm(q[knot], right)
        assert scale > 1e-3
        assert m.norm(q[knot], left - right) < 1e-6 * scale
        # and the numerical velocity just before / after the knot approaches it from both sides
        t = curve.times[knot]
        before = curve.velocity(np.array([t - 1e-3]))[0]
        after = curve.velocity(np.array([t + 1e-3]))[0]
        assert m.norm(q[knot], before - after) < 0.02 * scale
