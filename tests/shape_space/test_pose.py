import numpy as np
import pytest

from shapes_core.errors import DegenerateShapeError, InvalidInputError, TooFewPointsError
from shapes_core.polygon import area_centroid, polygon_length, sample_closed
from shapes_core.shape_space import ShapeSpace, align_chain, compose_pose, outline_pose, resample_closed
from shapes_core.shape_space.pose import Pose
from shapes_core.shape_space.srv import curve_from_srv, l2_inner, prepare_outline
from tests.shape_space.curves import blob, ellipse, star

N = 120


@pytest.fixture(scope="module")
def keyframes():
    return [
        star(k=3, n=900, scale=40.0, shift=(100.0, 80.0)),
        blob(2, n=700, rot=2.5, start=1.3, scale=55.0, shift=(300.0, 90.0)),
        ellipse(n=500, rot=-2.9, scale=30.0, shift=(220.0, 260.0)),
        blob(8, n=1100, rot=0.8, scale=45.0, shift=(60.0, 240.0)),
    ]


def _rel(a, b):
    return np.max(np.abs(a - b)) / np.max(np.abs(b))


def test_rigid_chain_reproduces_each_resampled_keyframe_in_place(keyframes):
    chain = align_chain(keyframes, N, elastic=False, subsample=False)
    for i, xy in enumerate(keyframes):
        placed = compose_pose(curve_from_srv(chain.q[i]), chain.pose(i))
        resampled = resample_closed(xy, N)
        shift = int(round(chain.params[i, 0] * N)) % N
        assert _rel(placed, np.roll(resampled, -shift, axis=0)) < 1e-9
    # batched compose equals the per-keyframe one
    allp = compose_pose(curve_from_srv(chain.q), chain.pose())
    np.testing.assert_allclose(allp, chain.curves, rtol=0, atol=1e-9 * np.abs(chain.curves).max())


@pytest.mark.parametrize("elastic", [False, True])
def test_chain_reproduces_the_sampled_outlines_and_aligns_neighbours(keyframes, elastic):
    chain = align_chain(keyframes, N, elastic=elastic)
    for i, xy in enumerate(keyframes):
        placed = compose_pose(ShapeSpace(N).to_curve(chain.q[i]), chain.pose(i))
        assert _rel(placed, sample_closed(prepare_outline(xy), chain.params[i])) < 1e-9
        assert _rel(placed, chain.curves[i]) < 1e-9
        np.testing.assert_allclose(chain.centroids[i], area_centroid(chain.curves[i]), rtol=1e-12)
    assert np.all(np.abs(np.diff(chain.angles)) < np.pi)
    assert chain.angles[0] == 0.0
    for i in range(1, len(keyframes)):
        np.testing.assert_allclose(l2_inner(chain.q[i - 1], chain.q[i]), chain.values[i], rtol=1e-12)


def test_angles_are_unwrapped_across_a_full_turn():
    frames = [star(k=3, amp=0.3, n=600, rot=0.9 * i) for i in range(9)]  # rotating by 0.9 rad each
    chain = align_chain(frames, 64, elastic=False)
    steps = np.diff(chain.angles)
    # the 3-fold star may also match one third of a turn away: each step is 0.9 modulo 2 pi / 3
    np.testing.assert_allclose(np.mod(steps - 0.9 + np.pi / 3, 2 * np.pi / 3) - np.pi / 3, 0.0, atol=1e-2)
    assert np.all(np.abs(steps) < np.pi)


def test_outline_pose_and_compose():
    xy = ellipse(n=400, rot=0.4, scale=3.0, shift=(5.0, -2.0))
    pose = outline_pose(xy, angle=0.4)
    np.testing.assert_allclose(pose.centroid, [5.0, -2.0], atol=1e-12)
    np.testing.assert_allclose(np.exp(pose.log_length), polygon_length(prepare_outline(xy)), rtol=1e-14)
    vec = pose.as_vector()
    assert vec.shape == (4,)
    back = Pose.from_vector(vec)
    unit = np.array([[1.0, 0.0], [0.0, 1.0]])
    c, s, length = np.cos(0.4), np.sin(0.4), np.exp(vec[2])
    expected = np.array([5.0, -2.0]) + length * np.array([[c, s], [-s, c]])  # R(0.4) e_1, R(0.4) e_2
    np.testing.assert_allclose(compose_pose(unit, back), expected, atol=1e-12)


def test_bad_chains_are_rejected():
    with pytest.raises(TooFewPointsError, match="at least one"):
        align_chain([])
    with pytest.raises(DegenerateShapeError, match="outline 1 has 5 distinct"):
        align_chain([star(), star(n=5)])


@pytest.mark.parametrize("bad", [float("nan"), -0.1, "wide"])
def test_bad_max_rotation_is_rejected(bad):
    with pytest.raises(InvalidInputError, match="max_rotation must be None or an angle >= 0"):
        align_chain([star(), blob(1)], 32, elastic=False, max_rotation=bad)
