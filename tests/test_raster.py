"""The native (Skia) rasteriser against the exact-coverage reference: area, edge profile, thin parts, stroke,
whole frames; and the same pixels in the GUI canvas as in an export."""

import numpy as np
import pytest

from shapes_core.polygon import signed_area
from shapes_core.render import RenderStyle, render_frame
from shapes_core.sample_shapes import rabbit
from tests.reference_raster import render_frame_exact

MASK = RenderStyle(fill="#000000", background=None)


def unit_rabbit():
    o = rabbit()
    return (o - o.mean(axis=0)) / np.ptp(o, axis=0).max()


def alpha(outline, size, exact=False):
    frame = (render_frame_exact if exact else render_frame)(outline, size, MASK)
    return frame[..., 3] / 255.0


@pytest.mark.parametrize("scale", [40, 200, 800])
def test_the_alpha_sums_to_the_area_at_every_size(scale):
    outline = unit_rabbit() * scale + scale * 0.6
    size = (int(scale * 1.2), int(scale * 1.2))
    area = abs(signed_area(outline))
    assert alpha(outline, size).sum() == pytest.approx(area, rel=2e-3)


@pytest.mark.parametrize("offset", [0.0, 0.25, 0.5, 0.75])
def test_a_straight_edge_covers_its_pixel_in_proportion(offset):
    square = np.array([[10 + offset, 2], [30, 2], [30, 30], [10 + offset, 30]], float)
    a = alpha(square, (40, 40))
    assert a[15, 9] == 0.0 and a[15, 11] == 1.0
    assert a[15, 10] == pytest.approx(1 - offset, abs=2 / 255)


def test_a_thin_sliver_keeps_its_weight():
    sliver = np.array([[10.2, 2], [10.4, 2], [10.4, 30], [10.2, 30]], float)
    a = alpha(sliver, (40, 40))
    assert a[15, 10] == pytest.approx(0.2, abs=2 / 255) and a[15, 9] == 0 and a[15, 11] == 0
    assert a.sum() == pytest.approx(0.2 * 28, rel=0.02)


@pytest.mark.parametrize("size", [(400, 400), (640, 360)])
def test_whole_frames_match_the_exact_rasteriser_within_antialiasing(size):
    outline = unit_rabbit() * min(size) * 0.8 + np.array(size) / 2
    style = RenderStyle(fill="#1f4e9c", outline="#000000", outline_width=2.0, background="#ffffff")
    fast = render_frame(outline, size, style).astype(int)
    exact = render_frame_exact(outline, size, style).astype(int)
    diff = np.abs(fast - exact)
    assert diff.mean() < 0.2  # levels of 255, over the whole frame
    assert np.percentile(diff[diff > 0], 99) < 40  # a few pixels at the sharpest vertices differ more
    inside_edges = (exact[..., 0] != 255) & (exact[..., 0] != 31) & (exact[..., 0] != 0)
    assert np.abs(fast - exact)[inside_edges].mean() < 12


def test_a_transparent_background_gives_straight_alpha_like_the_reference():
    outline = unit_rabbit() * 100 + 60
    style = RenderStyle(fill=(200, 30, 60, 160), outline="#102030", background=None)
    fast, exact = render_frame(outline, (120, 120), style), render_frame_exact(outline, (120, 120), style)
    assert np.all(fast[fast[..., 3] == 0] == 0)
    solid = (fast[..., 3] == 160) & (exact[..., 3] == 160)
    np.testing.assert_allclose(fast[solid][:, :3], exact[solid][:, :3], atol=1)


def test_the_gui_canvas_shows_the_exported_pixels_within_antialiasing(qtbot):
    pytest.importorskip("PySide6")
    from app.gui.canvas import MorphCanvas

    canvas = MorphCanvas()
    qtbot.addWidget(canvas)
    canvas.resize(500, 500)
    canvas.set_frame_size((400, 400))
    canvas.set_style("#1f4e9c", "#000000", "#ffffff")
    outline = unit_rabbit() * 300 + 200
    canvas.set_frame(outline)
    canvas.actual_size()  # one frame pixel per screen pixel
    tr = canvas.frame_transform()
    assert tr.m11() == 1.0 and float(tr.dx()).is_integer() and float(tr.dy()).is_integer()
    grabbed = canvas.grab().toImage()
    image = grabbed.convertToFormat(grabbed.Format.Format_RGB888)
    shown = np.frombuffer(image.constBits(), np.uint8).reshape(image.height(), image.bytesPerLine())
    shown = shown[:, : 3 * image.width()].reshape(image.height(), image.width(), 3).astype(int)
    x0, y0 = int(tr.dx()), int(tr.dy())
    shown = shown[y0 + 4 : y0 + 396, x0 + 4 : x0 + 396]  # inside the frame box
    exported = render_frame(outline, (400, 400), RenderStyle(fill="#1f4e9c", outline="#000000", background="#ffffff"))
    exported = exported[4:396, 4:396, :3].astype(int)
    diff = np.abs(shown - exported)
    assert diff.mean() < 0.3 and np.percentile(diff, 99.5) < 20  # the same picture; edge pixels differ a little
    assert np.mean(diff.max(axis=2) == 0) > 0.95  # (measured: 98 % of the pixels identical, mean 0.09 levels)


def test_the_path_built_from_bytes_is_the_polygon():
    """The fast path build (Skia's serialisation written by numpy) holds on this Skia and gives the same path,
    point for point, as the list-of-points build, at every length (the verb bytes' padding changes with it)."""
    from shapes_core.render import raster

    assert raster._path is raster._path_from_bytes
    rng = np.random.default_rng(3)
    for n in (3, 4, 5, 6, 200, 2501):
        outline = rng.uniform(-50, 450, (n, 2))
        fast, slow = raster._path_from_bytes(outline), raster._path_from_points(outline)
        assert fast.countPoints() == n and fast.countVerbs() == n + 1
        assert bytes(fast.serialize()) == bytes(slow.serialize())


# ---------------------------------------------------------------- several boundaries (issue 21)
def _square(x0, y0, side, clockwise=False):
    sq = np.array([[x0, y0], [x0 + side, y0], [x0 + side, y0 + side], [x0, y0 + side]], float)
    return sq[::-1] if clockwise else sq


def test_a_hole_is_left_empty_by_both_rules_when_it_turns_the_other_way():
    from shapes_core.render.raster import coverage

    outer, hole = _square(10.3, 10.6, 60), _square(30.2, 25.7, 20, clockwise=True)
    expected = 60 * 60 - 20 * 20
    for rule in ("even-odd", "non-zero"):
        assert coverage([outer, hole], (90, 90), rule).sum() / 255 == pytest.approx(expected, rel=1e-3)
    same_way = _square(30.2, 25.7, 20)
    assert coverage([outer, same_way], (90, 90), "even-odd").sum() / 255 == pytest.approx(expected, rel=1e-3)
    assert coverage([outer, same_way], (90, 90), "non-zero").sum() / 255 == pytest.approx(3600, rel=1e-3)


def test_one_boundary_in_a_list_renders_as_the_array_itself():
    from shapes_core.render.raster import coverage, rasterize
    from shapes_core.render.style import RenderStyle

    outline = _square(5.5, 7.25, 30)
    style = RenderStyle(outline="#000000")
    np.testing.assert_array_equal(rasterize([outline], (50, 50), style), rasterize(outline, (50, 50), style))
    np.testing.assert_array_equal(coverage([outline], (50, 50)), coverage(outline, (50, 50)))


def test_a_glyph_s_parts_and_holes_fill_as_the_extraction_s_mask():
    from shapes_core.render.raster import coverage
    from shapes_core.topology import extract_artwork
    from tests.test_topology_extraction import glyph, iou

    art = extract_artwork(glyph("%8", 120))
    drawn = coverage([b for b, _, _ in art.boundaries()], art.image_size, "even-odd") >= 128
    assert iou(drawn, art.mask()) >= 0.99
