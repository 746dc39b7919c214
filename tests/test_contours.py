"""Tests of shapes_core.contours: reading every kind of image, finding the object, tracing it, saving it."""

from __future__ import annotations

import importlib.util
import json
import os
import sys
from pathlib import Path

import cv2
import numpy as np
import pytest
from PIL import Image

from shapes_core import contours
from shapes_core.contours import ContourInfo, extract_contour, save_contour
from shapes_core.errors import ContourError, ExportError

SAMPLES = Path(__file__).resolve().parents[1] / "app" / "sample_contours"


# --------------------------------------------------------------------------------------------------------------
# Helpers
# --------------------------------------------------------------------------------------------------------------
def raster(xy: np.ndarray, size: tuple[int, int], s: int = 4) -> np.ndarray:
    """Boolean mask of a polygon in pixel coordinates, at s x s supersampling."""
    w, h = size
    m = np.zeros((h * s, w * s), np.uint8)
    cv2.fillPoly(m, [np.round((np.asarray(xy) * s - 0.5) * 16).astype(np.int32)], 1, cv2.LINE_8, 4)
    return m.astype(bool)


def iou(a: np.ndarray, b: np.ndarray, size: tuple[int, int]) -> float:
    ra, rb = raster(a, size), raster(b, size)
    return float((ra & rb).sum() / (ra | rb).sum())


def signed_area(xy: np.ndarray) -> float:
    x, y = xy[:, 0], xy[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def coverage(xy: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    """Antialiased coverage in [0, 1] of a polygon (8 x 8 supersampling), shape (h, w)."""
    w, h = size
    big = raster(xy, size, 8).astype(np.float32)
    return cv2.resize(big, (w, h), interpolation=cv2.INTER_AREA).astype(np.float64)


def ellipse_xy(cx, cy, a, b, n=400, angle=0.0):
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    c, s = np.cos(angle), np.sin(angle)
    x, y = a * np.cos(t), b * np.sin(t)
    return np.column_stack([cx + c * x - s * y, cy + s * x + c * y])


# A wobbly blob, 160 x 120 canvas: the shape most tests draw.
SIZE = (160, 120)
t_ = np.linspace(0, 2 * np.pi, 400, endpoint=False)
r_ = 40 * (1 + 0.15 * np.cos(3 * t_) + 0.08 * np.sin(5 * t_))
BLOB = np.column_stack([80 + 1.2 * r_ * np.cos(t_), 60 + r_ * np.sin(t_)])


def black_on_white(xy=BLOB, size=SIZE) -> np.ndarray:
    return np.round(255 * (1 - coverage(xy, size))).astype(np.uint8)


@pytest.fixture(scope="module")
def make_samples():
    spec = importlib.util.spec_from_file_location("make_samples", SAMPLES / "make_samples.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules["make_samples"] = mod  # dataclasses look their module up there
    try:
        spec.loader.exec_module(mod)
        yield mod
    finally:
        sys.modules.pop("make_samples", None)


# --------------------------------------------------------------------------------------------------------------
# The sample keyframe images
# --------------------------------------------------------------------------------------------------------------
OUTLINES = json.loads((SAMPLES / "outlines.json").read_text(encoding="utf-8"))["outlines"]


@pytest.mark.parametrize("name", sorted(OUTLINES))
def test_sample_image_gives_the_outline_that_drew_it(name):
    entry = OUTLINES[name]
    xy, info = extract_contour(SAMPLES / entry["image"], return_info=True)
    truth = np.array(entry["points"])
    assert iou(xy, truth, tuple(entry["image_size"])) > 0.98
    assert info.inverted == entry["white_on_black"]
    assert info.warnings == []


def test_committed_sample_images_are_what_the_script_draws(make_samples):
    for spec in make_samples.SPECS[::3]:
        committed = np.asarray(Image.open(SAMPLES / f"{spec.name}.png"))
        np.testing.assert_array_equal(committed, make_samples.render(spec))


def test_paper_keyframes_share_one_canvas(make_samples):
    sizes = {s.size for s in make_samples.SPECS if s.name in ("rabbit", "turtle", "bottle", "heart")}
    assert sizes == {(400, 400)}


# --------------------------------------------------------------------------------------------------------------
# Outline conventions and accuracy
# --------------------------------------------------------------------------------------------------------------
def test_outline_is_closed_positive_and_in_pixel_coordinates():
    xy = extract_contour(black_on_white())
    assert xy.ndim == 2 and xy.shape[1] == 2 and xy.dtype == np.float64
    assert signed_area(xy) > 0  # positive shoelace area on (x, y) as given
    assert not np.allclose(xy[0], xy[-1])  # no repeated closing vertex
    assert np.all(np.linalg.norm(np.diff(xy, axis=0), axis=1) > 0)
    assert iou(xy, BLOB, SIZE) > 0.98
    # x is the column, y the row: the blob is wider than tall, as drawn
    ext = xy.max(axis=0) - xy.min(axis=0)
    assert ext[0] > ext[1] * 1.1


def test_rectangle_edges_land_on_pixel_boundaries():
    img = np.ones((60, 80))
    img[20:40, 10:50] = 0  # rows 20..39, columns 10..49
    xy = extract_contour(img, smoothing=0)
    np.testing.assert_allclose(xy.min(axis=0), [10, 20], atol=1e-9)
    np.testing.assert_allclose(xy.max(axis=0), [50, 40], atol=1e-9)


def test_polarity_black_on_white_equals_white_on_black():
    img = black_on_white()
    a, ia = extract_contour(img, return_info=True)
    b, ib = extract_contour(255 - img, return_info=True)
    assert (ia.inverted, ib.inverted) == (False, True)
    assert iou(a, b, SIZE) > 0.995


def test_manual_threshold_and_invert_agree_with_auto():
    img = 255 - black_on_white()  # white on black
    auto = extract_contour(img)
    manual, info = extract_contour(img, threshold=0.5, invert=True, return_info=True)
    assert info.feature == "grey" and info.inverted
    assert iou(auto, manual, SIZE) > 0.99
    # the wrong polarity makes the background the object: it touches the border
    _, wrong = extract_contour(img, threshold=0.5, invert=False, return_info=True)
    assert wrong.touches_border


def test_array_dtypes_are_accepted():
    img = black_on_white()
    ref = extract_contour(img)
    for arr in (img.astype(np.uint16) * 257, img / 255.0, img.astype(np.float32) / 255, img[..., None]):
        assert iou(extract_contour(arr), ref, SIZE) > 0.999


# --------------------------------------------------------------------------------------------------------------
# File formats
# --------------------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("ext", ["png", "bmp", "tif", "jpg", "gif"])
def test_grey_formats(tmp_path, ext):
    path = tmp_path / f"shape.{ext}"
    im = Image.fromarray(black_on_white(), "L")
    (im.convert("P") if ext == "gif" else im).save(path)
    assert iou(extract_contour(path), BLOB, SIZE) > 0.98


def test_palette_gif_written_by_pillow_decodes(tmp_path):
    rgb = np.stack([black_on_white()] * 3, axis=-1)
    rgb[..., 0] = np.maximum(rgb[..., 0], 40)  # a few distinct colours, so the palette is real
    path = tmp_path / "palette.gif"
    Image.fromarray(rgb, "RGB").quantize(colors=16).save(path)
    with Image.open(path) as im:
        assert im.mode == "P"
    assert iou(extract_contour(path), BLOB, SIZE) > 0.98


@pytest.mark.parametrize("ext", ["png", "tif"])
def test_16_bit_grey(tmp_path, ext):
    img16 = (65535 - np.round(65535 * coverage(BLOB, SIZE))).astype(np.uint16)
    path = tmp_path / f"deep.{ext}"
    Image.fromarray(img16).save(path)
    with Image.open(path) as im:
        assert im.mode.startswith("I")
    assert iou(extract_contour(path), BLOB, SIZE) > 0.98


def test_rgba_alpha_is_the_mask(tmp_path):
    h, w = SIZE[1], SIZE[0]
    rgba = np.zeros((h, w, 4), np.uint8)
    rgba[..., :3] = np.random.default_rng(0).integers(0, 256, (h, w, 3))  # colour says nothing
    rgba[..., 3] = np.round(255 * coverage(BLOB, SIZE))
    path = tmp_path / "alpha.png"
    Image.fromarray(rgba, "RGBA").save(path)
    xy, info = extract_contour(path, return_info=True)
    assert info.feature == "alpha"
    assert iou(xy, BLOB, SIZE) > 0.98


def test_constant_alpha_falls_back_to_colour():
    rgba = np.stack([black_on_white()] * 3 + [np.full(SIZE[::-1], 255, np.uint8)], axis=-1)
    xy, info = extract_contour(rgba, return_info=True)
    assert info.feature == "colour-distance"
    assert iou(xy, BLOB, SIZE) > 0.98


def test_unicode_file_name(tmp_path):
    folder = tmp_path / "Kéyframes ✓"
    folder.mkdir()
    path = folder / "лошадь-馬.png"
    Image.fromarray(black_on_white(), "L").save(path)
    assert iou(extract_contour(path), BLOB, SIZE) > 0.98
    assert iou(extract_contour(str(path)), BLOB, SIZE) > 0.98


def test_jpeg_photo_of_a_shaded_coloured_object(tmp_path):
    """A textured, shaded red-brown object on a noisy, slightly graded grey-blue background."""
    w, h = 320, 240
    rng = np.random.default_rng(3)
    yy, xx = np.mgrid[0:h, 0:w].astype(float)
    truth = ellipse_xy(165, 118, 95, 70, angle=0.3)
    truth = truth + 6 * np.sin(5 * np.linspace(0, 2 * np.pi, len(truth), endpoint=False))[:, None]
    cover = coverage(truth, (w, h))[..., None]
    background = np.array([150, 165, 185]) + 25 * (xx / w - 0.5)[..., None] + 15 * (yy / h)[..., None]
    shade = 0.55 + 0.45 * np.clip(1 - np.hypot(xx - 130, yy - 90) / 160, 0, 1)  # light from the top left
    texture = 18 * np.sin(xx / 3.0) * np.cos(yy / 4.0)
    obj = np.array([190, 90, 50]) * shade[..., None] + texture[..., None]
    img = cover * obj + (1 - cover) * background + rng.normal(0, 6, (h, w, 3))
    path = tmp_path / "photo.jpg"
    Image.fromarray(np.clip(img, 0, 255).astype(np.uint8), "RGB").save(path, quality=85)
    xy, info = extract_contour(path, return_info=True)
    assert iou(xy, truth, (w, h)) > 0.97
    assert info.n_components - info.n_specks == 1


# --------------------------------------------------------------------------------------------------------------
# What the extraction finds and reports
# --------------------------------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "big",
    [ellipse_xy(140, 60, 60, 45), ellipse_xy(135, 95, 60, 45)],  # over the right edge; over a corner
    ids=["edge", "corner"],
)
def test_shape_touching_the_border_is_closed_and_reported(big):
    xy, info = extract_contour(black_on_white(big), return_info=True)
    assert info.touches_border
    assert any("touches the image border" in w for w in info.warnings)
    assert not np.allclose(xy[0], xy[-1])
    visible = raster(big, SIZE).sum() / 16
    assert abs(signed_area(xy) - visible) / visible < 0.01  # closed along the edge, not open
    assert xy[:, 0].max() == pytest.approx(160, abs=0.6)


def test_speck_is_dropped():
    speckled = np.minimum(black_on_white(), black_on_white(ellipse_xy(12, 12, 2.5, 2.5)))
    xy, info = extract_contour(speckled, return_info=True)
    assert info.n_components == 2 and info.n_specks == 1
    assert iou(xy, BLOB, SIZE) > 0.98
    assert not any("pieces" in w for w in info.warnings)


def test_second_piece_gives_a_warning_and_the_largest_is_kept():
    two = np.minimum(black_on_white(), black_on_white(ellipse_xy(150, 105, 9, 9)))
    xy, info = extract_contour(two, return_info=True)
    assert any("2 separate pieces found; kept the largest" in w for w in info.warnings)
    assert iou(xy, BLOB, SIZE) > 0.98


def test_hole_is_ignored_and_reported():
    img = black_on_white()
    hole = coverage(ellipse_xy(80, 60, 12, 9), SIZE)
    img = np.maximum(img, np.round(255 * hole)).astype(np.uint8)
    xy, info = extract_contour(img, return_info=True)
    assert info.n_holes == 1
    assert "1 hole ignored (only the outer boundary is kept)" in info.warnings
    assert iou(xy, BLOB, SIZE) > 0.98


def test_info_fields():
    _, info = extract_contour(black_on_white(), return_info=True)
    assert isinstance(info, ContourInfo)
    assert info.image_size == SIZE
    assert 0 < info.threshold < 1
    assert (info.n_components, info.n_specks, info.n_holes, info.touches_border) == (1, 0, 0, False)


# --------------------------------------------------------------------------------------------------------------
# Gaps, smoothing along the outline, mirroring
# --------------------------------------------------------------------------------------------------------------
def render(inside, size, s=1):
    """Dark object on white of the point set ``inside(x, y)``: binary (s=1) or antialiased (s x s samples)."""
    w, h = size
    yy, xx = (np.mgrid[0 : h * s, 0 : w * s] + 0.5) / s
    cover = inside(xx, yy).reshape(h, s, w, s).mean(axis=(1, 3))
    return np.round(255 * (1 - cover)).astype(np.uint8)


def inside_polygon(xy: np.ndarray, point) -> bool:
    return cv2.pointPolygonTest(np.asarray(xy, np.float32).reshape(-1, 1, 2), point, False) > 0


def curve_distance(a: np.ndarray, b: np.ndarray) -> float:
    """Largest distance from a vertex of either closed polyline to the other polyline (symmetric Hausdorff)."""

    def one_way(p, q):
        q32 = np.asarray(q, np.float32).reshape(-1, 1, 2)
        return max(abs(cv2.pointPolygonTest(q32, (float(x), float(y)), True)) for x, y in p)

    return max(one_way(a, b), one_way(b, a))


CUP_SIZE = (200, 160)
HANDLE_HOLE = (130.0, 70.0)  # inside the loop of the handle, away from the slit


def across_slit(x, y, diagonal: bool):
    """Coordinate across the slit that cuts the cup's handle: the slit is where it lies in [0, width)."""
    return (x - y) - 60 if diagonal else y - 80


def in_handle(x, y):
    r = np.hypot(x - 130, y - 80)
    return (r > 14) & (r < 26) & (x > 100)


def cup(slit: float, diagonal: bool = False):
    """A cup seen from the side: a round body and a ring-shaped handle, whose loop a slit ``slit`` px wide cuts
    open on the lower right, level (rows 80 to 80 + slit) or at 45 degrees (``slit`` px across each row, so
    ``slit / sqrt(2)`` px wide). No slit: a closed loop, a true hole."""

    def inside(x, y):
        body = np.hypot(x - 80, y - 80) < 40
        u = across_slit(x, y, diagonal)
        return (body | in_handle(x, y)) & ~((u >= 0) & (u < slit) & (x > 135) & (y > 75))

    return inside


@pytest.mark.parametrize("s", [1, 8], ids=["binary", "antialiased"])
@pytest.mark.parametrize(("slit", "diagonal"), [(1, False), (2, False), (2, True)], ids=["1px", "2px", "2px-diagonal"])
def test_slit_that_opens_the_handle_is_kept(slit, diagonal, s):
    img = render(cup(slit, diagonal), CUP_SIZE, s)
    xy, info = extract_contour(img, return_info=True)
    object_area = (255 - img.astype(float)).sum() / 255  # covered pixels
    assert signed_area(xy) == pytest.approx(object_area, rel=0.003)  # the loop (9 % more) is not filled in
    assert not inside_polygon(xy, HANDLE_HOLE)
    # the outline runs down both walls of the slit, through the middle of the ring
    x, y = xy.T
    u = across_slit(x, y, diagonal)
    mid_ring = in_handle(x, y) & (np.abs(np.hypot(x - 130, y - 80) - 20) < 4)
    assert np.sum(mid_ring & (u > -1) & (u < slit / 2)) >= 6  # walls 8 px long, vertices 1 px apart
    assert np.sum(mid_ring & (u > slit / 2) & (u < slit + 1)) >= 6
    assert info.n_holes == 0
    assert not any("hole" in w for w in info.warnings)


def test_handle_closed_by_a_true_loop_is_a_hole():
    xy, info = extract_contour(render(cup(0), CUP_SIZE, 8), return_info=True)
    assert info.n_holes == 1
    assert "1 hole ignored (only the outer boundary is kept)" in info.warnings
    assert inside_polygon(xy, HANDLE_HOLE)  # only the outer boundary: the hole is inside it


@pytest.mark.parametrize("gap", [1, 2])
def test_legs_a_pixel_or_two_apart_stay_separate(gap):
    """Two 4 px legs below a body, ``gap`` px apart (antialiased, the gap centred on a pixel boundary)."""

    def inside(x, y):
        body = (y > 20) & (y < 50) & (x > 20) & (x < 80)
        left = (x > 50 - gap / 2 - 4) & (x < 50 - gap / 2) & (y < 100)
        right = (x > 50 + gap / 2) & (x < 50 + gap / 2 + 4) & (y < 100)
        return body | left | right

    img = render(inside, (100, 120), 8)
    xy = extract_contour(img)
    assert not inside_polygon(xy, (50.0, 80.0))
    assert not inside_polygon(xy, (50.0, 52.0))  # the gap stays open up to the body (2 px from it)
    object_area = (255 - img.astype(float)).sum() / 255
    assert signed_area(xy) == pytest.approx(object_area, rel=0.005)


def test_a_piece_one_pixel_away_is_not_merged():
    img = np.full((100, 120), 255, np.uint8)
    img[20:80, 20:60] = 0  # the object, 2400 pixels
    img[30:70, 61:64] = 0  # a bar one background column to its right: a separate piece
    xy, info = extract_contour(img, smoothing=0, return_info=True)
    assert xy[:, 0].max() == pytest.approx(60, abs=1e-9)
    assert signed_area(xy) == pytest.approx(2400, abs=1)  # only the chamfered corners differ
    assert any("2 separate pieces found; kept the largest (2400 pixels)" in w for w in info.warnings)


def disc_radial_error(smoothing: float) -> np.ndarray:
    """Distance to the circle of the outline of a binary disc of radius 40 (the centre off the pixel grid)."""
    cx, cy = 100.3, 99.8
    img = render(lambda x, y: np.hypot(x - cx, y - cy) < 40, (200, 200))
    xy = extract_contour(img, smoothing=smoothing)
    return np.hypot(xy[:, 0] - cx, xy[:, 1] - cy) - 40


def test_smoothing_removes_the_pixel_staircase():
    raw, smooth = disc_radial_error(0), disc_radial_error(1.0)
    rms = lambda e: float(np.sqrt(np.mean(e**2)))  # noqa: E731
    assert np.abs(raw).max() > 0.45  # the staircase of the pixel grid
    # what is left is the binary disc's own departure from the circle, over runs of several pixels
    assert np.abs(smooth).max() < 0.4 and rms(smooth) < 0.16
    assert rms(smooth) < 0.7 * rms(raw)


def test_smoothed_outline_has_evenly_spaced_vertices_about_a_pixel_apart():
    xy = extract_contour(black_on_white())
    step = np.linalg.norm(np.diff(xy, axis=0, append=xy[:1]), axis=1)
    assert 0.85 < step.min() and step.max() < 1.05
    assert signed_area(xy) > 0 and iou(xy, BLOB, SIZE) > 0.98


def test_no_smoothing_is_the_raw_trace():
    img = np.ones((60, 80))
    img[20:40, 10:50] = 0
    xy = extract_contour(img, smoothing=0)
    assert len(xy) == 2 * (40 + 20)  # a vertex at every pixel edge crossed; corners cut by half a pixel
    assert signed_area(xy) == pytest.approx(800 - 4 * 0.125)


def test_too_much_smoothing_for_a_small_object_is_refused():
    img = np.ones((60, 60))
    img[25:35, 25:35] = 0
    with pytest.raises(ContourError, match="smoothing of 30 px is too strong .* use less smoothing"):
        extract_contour(img, smoothing=30)


@pytest.mark.parametrize("smoothing", [0, 1.0])
def test_mirror_flips_the_image_left_right(smoothing):
    img = black_on_white(BLOB + [12.0, 0.0])  # off centre, so the flip moves it
    plain = extract_contour(img, smoothing=smoothing)
    mirrored, info = extract_contour(img, smoothing=smoothing, mirror=True, return_info=True)
    assert signed_area(mirrored) > 0
    assert info.image_size == SIZE
    flipped = np.column_stack([SIZE[0] - plain[:, 0], plain[:, 1]])[::-1]
    assert curve_distance(mirrored, flipped) < 0.02  # the same curve (vertices may be placed differently)
    assert signed_area(mirrored) == pytest.approx(signed_area(flipped), rel=1e-4)
    assert iou(mirrored, flipped, SIZE) > 0.995  # not 1: raster() fills right and bottom edges, not left and top
    assert iou(mirrored, plain, SIZE) < 0.9
    if smoothing == 0:  # the raw traces are mirror images vertex for vertex
        assert {tuple(p) for p in np.round(mirrored, 9)} == {tuple(p) for p in np.round(flipped, 9)}


def test_mirror_of_a_file(tmp_path):
    path = tmp_path / "blob.png"
    Image.fromarray(black_on_white(), "L").save(path)
    expected = np.column_stack([SIZE[0] - BLOB[:, 0], BLOB[:, 1]])[::-1]
    assert iou(extract_contour(path, mirror=True), expected, SIZE) > 0.98


# --------------------------------------------------------------------------------------------------------------
# Errors
# --------------------------------------------------------------------------------------------------------------
def test_missing_file(tmp_path):
    with pytest.raises(ContourError, match="image file not found"):
        extract_contour(tmp_path / "nope.png")


def test_folder_instead_of_file(tmp_path):
    with pytest.raises(ContourError, match="got a folder"):
        extract_contour(tmp_path)


def test_not_an_image(tmp_path):
    path = tmp_path / "notes.png"
    path.write_text("this is not a picture", encoding="utf-8")
    with pytest.raises(ContourError, match="not an image file"):
        extract_contour(path)


def test_truncated_image(tmp_path):
    path = tmp_path / "cut.png"
    Image.fromarray(black_on_white(), "L").save(path)
    path.write_bytes(path.read_bytes()[:200])
    with pytest.raises(ContourError, match="could not read the image cut.png"):
        extract_contour(path)


def test_wrong_input_type():
    with pytest.raises(ContourError, match="expected an image file path or a numpy array; got list"):
        extract_contour([[0, 1], [1, 0]])


def test_empty_image():
    with pytest.raises(ContourError, match="empty"):
        extract_contour(np.zeros((0, 10), np.uint8))


def test_bad_array_shape():
    with pytest.raises(ContourError, match=r"got shape \(4, 4, 5\)"):
        extract_contour(np.zeros((4, 4, 5)))


def test_constant_image(tmp_path):
    path = tmp_path / "grey.png"
    Image.fromarray(np.full((50, 50), 200, np.uint8)).save(path)
    with pytest.raises(ContourError, match="constant"):
        extract_contour(path)


def test_no_object_when_nothing_passes_the_threshold():
    img = np.full((40, 40), 0.6)
    img[10:20, 10:20] = 0.5
    with pytest.raises(ContourError, match="no object found: nothing stands out"):
        extract_contour(img, threshold=0.2, invert=False)


def test_no_object_when_everything_passes_the_threshold():
    img = np.full((40, 40), 0.2)
    img[10:20, 10:20] = 0.3
    with pytest.raises(ContourError, match="no object found: the whole image is foreground"):
        extract_contour(img, threshold=0.9, invert=False)


def test_object_too_small():
    img = np.ones((100, 100))
    img[40:45, 40:46] = 0  # 30 pixels
    with pytest.raises(ContourError, match=r"too small: 30 pixels, at least 64 needed \(min_area\)"):
        extract_contour(img)
    assert extract_contour(img, min_area=20).shape[1] == 2


def test_pixel_limit(tmp_path):
    path = tmp_path / "big.png"
    Image.fromarray(black_on_white(), "L").save(path)
    with pytest.raises(ContourError, match=r"160 x 120 = 19,200 pixels, over the limit of 10,000"):
        extract_contour(path, max_pixels=10_000)
    with pytest.raises(ContourError, match="over the limit"):
        extract_contour(black_on_white(), max_pixels=10_000)


def test_pillow_decompression_bomb_error_becomes_contour_error(tmp_path, monkeypatch):
    path = tmp_path / "bomb.png"
    Image.fromarray(black_on_white(), "L").save(path)
    monkeypatch.setattr(Image, "MAX_IMAGE_PIXELS", 5_000)  # 19,200 > 2 x 5,000: Pillow raises in open
    with pytest.raises(ContourError, match="refusing to decode bomb.png"):
        extract_contour(path, max_pixels=3_000)  # (a limit of ours above Pillow's raises Pillow's with it)


def test_pillow_decompression_bomb_warning_does_not_escape(tmp_path, monkeypatch):
    path = tmp_path / "large.png"
    Image.fromarray(black_on_white(), "L").save(path)
    monkeypatch.setattr(Image, "MAX_IMAGE_PIXELS", 15_000)  # between 1x and 2x: Pillow only warns
    assert iou(extract_contour(path), BLOB, SIZE) > 0.98  # warnings are errors under pytest -W error


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"threshold": 128}, r"threshold must be in \(0, 1\).*got 128"),
        ({"threshold": "half"}, "threshold must be a number"),
        ({"invert": "yes"}, "invert must be True, False or None; got 'yes'"),
        ({"smoothing": -1}, "smoothing must be between 0 and 50 pixels; got -1"),
        ({"min_area": 0}, "min_area must be a positive integer"),
        ({"mirror": "yes"}, "mirror must be True or False; got 'yes'"),
        ({"mirror": 1}, "mirror must be True or False; got 1"),
        ({"mirror": None}, "mirror must be True or False; got None"),
        ({"max_pixels": 0}, "max_pixels must be a positive integer"),
    ],
)
def test_bad_parameters(kwargs, message):
    with pytest.raises(ContourError, match=message):
        extract_contour(black_on_white(), **kwargs)


# --------------------------------------------------------------------------------------------------------------
# Saving
# --------------------------------------------------------------------------------------------------------------
def test_save_json_round_trip(tmp_path):
    img = black_on_white()
    xy = extract_contour(img)
    out = save_contour(xy, tmp_path / "o.json", image=img)
    doc = json.loads(out.read_text(encoding="utf-8"))
    assert doc["format"] == "shapemorph-outline" and doc["version"] == 1
    assert doc["image_size"] == list(SIZE)
    np.testing.assert_allclose(doc["points"], xy)


def test_save_svg(tmp_path):
    path = tmp_path / "sample.png"
    Image.fromarray(black_on_white(), "L").save(path)
    xy = extract_contour(path)
    text = save_contour(xy, tmp_path / "o.svg", image=path).read_text(encoding="utf-8")
    assert 'viewBox="0 0 160 120"' in text
    assert text.count(" L ") == len(xy) - 1 and " Z" in text


def test_save_png_overlay(tmp_path):
    img = black_on_white()
    xy = extract_contour(img)
    out = save_contour(xy, tmp_path / "o.png", image=img)
    with Image.open(out) as im:
        rgb = np.asarray(im.convert("RGB")).astype(int)
    assert rgb.shape == (SIZE[1], SIZE[0], 3)
    pink = (rgb[..., 0] > 200) & (rgb[..., 1] < 80) & (rgb[..., 2] > 60)
    # The pixel under each vertex is drawn over. A 1 px antialiased line is fully pink only where it passes
    # near a pixel centre, so "drawn over" is a large change from the image, not pure pink.
    tint = np.abs(rgb - img[..., None].astype(int)).sum(axis=-1)
    on_outline = tint[np.clip(np.round(xy[:, 1] - 0.5).astype(int), 0, SIZE[1] - 1),
                      np.clip(np.round(xy[:, 0] - 0.5).astype(int), 0, SIZE[0] - 1)]  # fmt: skip
    assert (on_outline > 150).mean() > 0.9
    assert 0.01 < pink.mean() < 0.2


def test_save_without_image_uses_the_bounding_box(tmp_path):
    doc = json.loads(save_contour(BLOB, tmp_path / "o.json").read_text(encoding="utf-8"))
    assert doc["image_size"] is None
    with Image.open(save_contour(BLOB, tmp_path / "o.png")) as im:
        assert im.size == tuple(int(v) for v in np.ceil(BLOB.max(axis=0)))


def test_save_unknown_extension(tmp_path):
    with pytest.raises(ContourError, match=r"'\.pdf'.*supported: \.svg, \.json, \.png"):
        save_contour(BLOB, tmp_path / "o.pdf")
    assert list(tmp_path.iterdir()) == []


def test_save_bad_points(tmp_path):
    with pytest.raises(ContourError, match=r"shape \(M, 2\) with M >= 3; got shape \(2, 2\)"):
        save_contour(BLOB[:2], tmp_path / "o.json")


def test_save_is_atomic(tmp_path, monkeypatch):
    out = tmp_path / "o.json"
    out.write_text("old", encoding="utf-8")

    def fail(*args, **kwargs):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(contours.os, "replace", fail)
    with pytest.raises(ExportError, match="could not write .*No space left on device"):
        save_contour(BLOB, out)
    assert out.read_text(encoding="utf-8") == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["o.json"]  # no temporary file left


def test_save_into_missing_folder(tmp_path):
    with pytest.raises(ExportError, match="could not write"):
        save_contour(BLOB, tmp_path / "missing" / "o.svg")
    assert not (tmp_path / "missing").exists()
    assert os.listdir(tmp_path) == []
