"""Tests of shapes_core.sample_shapes: well-formed outlines that look like what they are named."""

from __future__ import annotations

import numpy as np
import pytest

from shapes_core.errors import InvalidInputError
from shapes_core.polygon import resample_closed, signed_area
from shapes_core.sample_shapes import SAMPLE_SHAPES, blob, blob_names, sample_keyframe_names

REQUIRED = ["rabbit", "turtle", "bottle", "heart", "hand", "fish", "bird", "star"]


def self_intersects(xy: np.ndarray) -> bool:
    """True when two non-adjacent edges of the closed polygon cross (vectorised over all edge pairs)."""
    a, b = xy, np.roll(xy, -1, axis=0)
    n = len(xy)

    def orient(p, q, r):
        return np.sign((q[..., 0] - p[..., 0]) * (r[..., 1] - p[..., 1])
                       - (q[..., 1] - p[..., 1]) * (r[..., 0] - p[..., 0]))  # fmt: skip

    A, B = a[:, None], b[:, None]
    C, D = a[None, :], b[None, :]
    cross = (orient(A, B, C) * orient(A, B, D) < 0) & (orient(C, D, A) * orient(C, D, B) < 0)
    i, j = np.triu_indices(n, k=2)
    keep = ~((i == 0) & (j == n - 1))  # the first and last edges share a vertex
    return bool(cross[i[keep], j[keep]].any())


def crossings(xy: np.ndarray, y: float) -> int:
    """How many times the closed outline crosses the horizontal line at height y."""
    s = np.sign(xy[:, 1] - y)
    return int(np.sum(s != np.roll(s, -1)))


def vertical_crossings(xy: np.ndarray, x: float) -> int:
    return crossings(xy[:, ::-1], x)


def test_the_catalogue():
    assert sample_keyframe_names() == ["rabbit", "turtle", "bottle", "heart"]
    assert blob_names() == [f"blob-{i}" for i in range(1, 7)]
    assert set(REQUIRED + blob_names()) <= set(SAMPLE_SHAPES)


@pytest.mark.parametrize("name", sorted(SAMPLE_SHAPES))
def test_outline_is_well_formed(name):
    xy = SAMPLE_SHAPES[name](1000)
    assert xy.shape == (1000, 2) and xy.dtype == np.float64 and np.all(np.isfinite(xy))
    assert signed_area(xy) > 0.3  # counter-clockwise (y up), and not a sliver
    assert not np.allclose(xy[0], xy[-1])
    lo, hi = xy.min(axis=0), xy.max(axis=0)
    np.testing.assert_allclose((lo + hi) / 2, 0, atol=1e-12)
    assert np.max(hi - lo) == pytest.approx(2.0)
    steps = np.linalg.norm(np.diff(np.vstack([xy, xy[:1]]), axis=0), axis=1)
    assert steps.max() / steps.min() < 1.2  # evenly spaced by arc length (chords ~ arcs at this density)
    assert not self_intersects(xy[::4])


def test_shapes_are_deterministic_and_copies():
    a = SAMPLE_SHAPES["rabbit"]()
    a[:] = 0
    b = SAMPLE_SHAPES["rabbit"]()
    assert a.shape == b.shape == (300, 2)
    assert not np.allclose(b, 0)
    np.testing.assert_array_equal(b, SAMPLE_SHAPES["rabbit"]())


def most_pieces(xy, lo, hi):
    """Largest number of separate pieces a horizontal line between heights lo and hi cuts the shape into."""
    return max(crossings(xy, y) for y in np.linspace(lo, hi, 40)) // 2


def test_rabbit_has_two_long_ears():
    xy = SAMPLE_SHAPES["rabbit"](600)
    assert most_pieces(xy, 0.6, 0.95) == 2  # two ears, above the head, in the top fifth of the shape
    assert most_pieces(xy, -0.2, 0.3) <= 2


def test_turtle_has_head_and_four_legs():
    xy = SAMPLE_SHAPES["turtle"](600)
    # across the front legs and across the back legs a line meets shell + two legs (three pieces)
    assert most_pieces(xy, 0.2, 0.7) == 3  # front legs either side of the shell
    assert most_pieces(xy, -0.8, -0.2) == 3  # back legs
    assert most_pieces(xy, 0.8, 0.99) == 1  # only the head at the very front
    assert most_pieces(xy, -0.99, -0.85) == 1  # only the tail at the back


def test_bottle_has_a_narrow_neck():
    xy = SAMPLE_SHAPES["bottle"](600)

    def width(y):
        near = np.abs(xy[:, 1] - y) < 0.02
        return np.ptp(xy[near, 0])

    assert width(0.75) < 0.4 * width(-0.5)


def test_hand_has_five_fingers():
    xy = SAMPLE_SHAPES["hand"](800)
    assert most_pieces(xy, 0.2, 0.8) == 4  # four fingers
    # the thumb sticks out to the side: a vertical line right of the palm meets only the thumb
    assert vertical_crossings(xy, xy[:, 0].max() - 0.1) == 2


def test_star_has_five_points():
    xy = SAMPLE_SHAPES["star"](500)
    r = np.hypot(*xy.T)
    peaks = (r > np.roll(r, 1)) & (r >= np.roll(r, -1)) & (r > 0.8 * r.max())
    assert peaks.sum() == 5


def test_blobs_evolve_gradually():
    blobs = [blob(i, 200) for i in range(1, 7)]
    radii = [np.hypot(*b.T) for b in blobs]
    for r in radii:
        assert r.min() > 0.3  # star-shaped about the centre, irregular but not spiky
    diffs = [np.mean(np.abs(np.sort(r1) - np.sort(r0))) for r0, r1 in zip(radii, radii[1:])]
    assert all(0 < d < 0.1 for d in diffs)
    assert not np.allclose(blobs[0], blobs[-1], atol=0.05)


def test_resample_closed_keeps_a_square():
    square = np.array([[0.0, 0], [1, 0], [1, 1], [0, 1]])
    out = resample_closed(square, 8)
    np.testing.assert_allclose(out[::2], square)
    assert signed_area(out) == pytest.approx(1.0)


@pytest.mark.parametrize("bad", [2, 0, 3.5, True, "300"])
def test_bad_n_points(bad):
    with pytest.raises(InvalidInputError, match="n_points must be an integer >= 3"):
        SAMPLE_SHAPES["star"](bad)


@pytest.mark.parametrize("bad", [0, 7, 1.0])
def test_bad_blob_index(bad):
    with pytest.raises(InvalidInputError, match=r"index must be an integer in 1\.\.6"):
        blob(bad)
