"""Interior pins of the picture morph: pinned points land together in between, nowhere else moves much, the
keyframe frames stay their images, and bad pins are refused by name."""

import numpy as np
import pytest
from scipy import ndimage

from shapes_core.polygon import mean_value_coordinates
from shapes_core.render import InteriorPinError, KeyframePictures
from shapes_core.render.raster import coverage
from shapes_core.sample_shapes import rabbit

SIZE = (400, 400)


def body():
    o = rabbit()
    idx = np.linspace(0, len(o), 300, endpoint=False).astype(int)
    o = o[idx]
    return (o - o.mean(axis=0)) / np.ptp(o, axis=0).max() * 260 + 200


def picture(outline, dot):
    """Grey inside ``outline``, white outside, a red dot of radius 5 at ``dot``."""
    h, w = SIZE[1], SIZE[0]
    inside = coverage(outline, SIZE) > 127
    image = np.full((h, w, 3), 255, np.uint8)
    image[inside] = (120, 120, 120)
    yy, xx = np.mgrid[0:h, 0:w] + 0.5
    image[(xx - dot[0]) ** 2 + (yy - dot[1]) ** 2 <= 25] = (230, 20, 20)
    return image, coverage(outline, SIZE).astype(np.float32) / 255.0


def red_blobs(frame):
    red = (frame[..., 0].astype(int) - frame[..., 1]) > 40
    labels, n = ndimage.label(red)
    return [np.array(ndimage.center_of_mass(red, labels, k + 1))[::-1] + 0.5 for k in range(n)]


@pytest.fixture
def pair():
    a = body()
    b = a + np.stack([15 * np.sin(a[:, 1] / 60.0), 10 * np.cos(a[:, 0] / 80.0)], axis=1)  # a smooth bend
    dot_a, dot_b = np.array([135.0, 158.0]), np.array([180.0, 133.0])  # not where the warps put each other
    (im_a, m_a), (im_b, m_b) = picture(a, dot_a), picture(b, dot_b)
    return a, b, dot_a, dot_b, [im_a, im_b], [m_a, m_b]


def where(points, source, frame):
    return mean_value_coordinates(np.atleast_2d(points), source) @ frame


def test_pinned_points_land_on_one_point_in_between(pair):
    a, b, dot_a, dot_b, images, masks = pair
    frame, weights = (a + b) / 2, np.array([0.5, 0.5])
    free = KeyframePictures(images, [a, b], masks).paint(frame, weights, SIZE, None)
    blobs = red_blobs(free)
    assert len(blobs) == 2  # each picture's dot where its own warp sends it: two half-red dots
    pins = np.array([[dot_a, dot_b]])
    pinned = KeyframePictures(images, [a, b], masks, [(0, pins)]).paint(frame, weights, SIZE, None)
    blobs = red_blobs(pinned)
    q = 0.5 * (where(dot_a, a, frame) + where(dot_b, b, frame))[0]
    assert len(blobs) == 1 and np.hypot(*(blobs[0] - q)) < 1.0, (blobs, q)
    # away from the pin (and on the outline) nothing moved: the pictures agree but for the dots' places
    differs = np.any(np.abs(free.astype(int) - pinned) > 8, axis=2)
    yy, xx = np.mgrid[0 : SIZE[1], 0 : SIZE[0]] + 0.5
    far = np.hypot(xx - q[0], yy - q[1]) > 80
    assert differs[far].mean() < 0.002


def test_the_keyframe_frames_stay_their_images_with_pins(pair):
    a, b, dot_a, dot_b, images, masks = pair
    pictures = KeyframePictures(images, [a, b], masks, [(0, np.array([[dot_a, dot_b]]))])
    for outline, weights, image, mask in ((a, [1.0, 0.0], images[0], masks[0]), (b, [0.0, 1.0], images[1], masks[1])):
        frame = pictures.paint(outline, np.array(weights), SIZE, (255, 255, 255, 255))
        solid = mask >= 0.999
        assert np.abs(frame[..., :3].astype(int) - image)[solid].max() <= 1


def test_bad_interior_pins_are_refused_by_name(pair):
    a, b, dot_a, dot_b, images, masks = pair
    with pytest.raises(InteriorPinError, match=r"keyframe 2 \(bee\): interior pin 1 at \(5\.0, 5\.0\) is not inside"):
        KeyframePictures(images, [a, b], masks, [(0, np.array([[dot_a, [5.0, 5.0]]]))], names=["ant", "bee"])
    with pytest.raises(InteriorPinError, match="no next keyframe"):
        KeyframePictures(images, [a, b], masks, [(1, np.array([[dot_b, dot_a]]))])
    with pytest.raises(InteriorPinError, match="keyframe 1: interior pins: a pin has a NaN"):
        KeyframePictures(images, [a, b], masks, [(0, np.array([[dot_a, [np.nan, 1.0]]]))])


def test_pictures_prepared_from_smaller_images_paint_nearly_the_same_frames(pair):
    """``keyframe_pictures(max_side=)``: images, outlines and interior pins scaled down together; the frame is in
    the same frame coordinates (the dot lands where it did) and close to the full-size picture."""
    from types import SimpleNamespace

    from shapes_core.render import keyframe_pictures

    a, b, dot_a, dot_b, images, masks = pair
    morph = SimpleNamespace(
        keyframe_image_outlines=lambda: np.stack([a, b]),
        keyframes=[SimpleNamespace(name="a"), SimpleNamespace(name="b")],
    )
    pins = [(0, np.array([[dot_a, dot_b]]))]
    frame, weights = (a + b) / 2, np.array([0.5, 0.5])
    full = keyframe_pictures(morph, images, pins).paint(frame, weights, SIZE, (255, 255, 255, 255))
    small = keyframe_pictures(morph, images, pins, max_side=200).paint(frame, weights, SIZE, (255, 255, 255, 255))
    (q_full,), (q_small,) = red_blobs(full), red_blobs(small)
    assert np.hypot(*(q_full - q_small)) < 1.5, (q_full, q_small)
    assert np.abs(full.astype(int) - small).mean() < 2.0
