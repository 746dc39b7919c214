"""Tests of shapes_core.render: coverage, colours, compositing, outline, fitting, progress and cancel."""

from __future__ import annotations

import numpy as np
import pytest

from shapes_core.contours import extract_contour
from shapes_core.errors import Cancelled, DegenerateShapeError, InvalidInputError
from shapes_core.render import (
    RenderStyle,
    fit_outlines_to_size,
    parse_color,
    render_frame,
    render_frames,
)

SIZE = (64, 48)


def polygon_area(xy: np.ndarray) -> float:
    x, y = xy[:, 0], xy[:, 1]
    return 0.5 * abs(float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)))


def rect(x0, y0, x1, y1) -> np.ndarray:
    return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], dtype=float)


def blob(cx=32.0, cy=24.0, r=15.0, n=120, phase=0.0) -> np.ndarray:
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    rad = r * (1 + 0.25 * np.cos(3 * t + phase))
    return np.stack([cx + rad * np.cos(t), cy + rad * np.sin(t)], axis=1)


# ---------------------------------------------------------------------------------------------- the package
def test_the_public_names_resolve_to_the_objects_of_their_modules():
    """``shapes_core.render`` imports its modules other than the style's on first use (PEP 562)."""
    import importlib

    import shapes_core.render as render

    for name in render.__all__:
        assert name in dir(render) and getattr(render, name) is not None
    assert render.render_frame is importlib.import_module("shapes_core.render.frames").render_frame
    assert render.RenderStyle is importlib.import_module("shapes_core.render.style").RenderStyle
    with pytest.raises(AttributeError, match="has no attribute 'render_frame_exact'"):
        render.render_frame_exact  # noqa: B018  (the exact reference rasteriser is tests/reference_raster.py)


# ---------------------------------------------------------------------------------------------- colours
@pytest.mark.parametrize(
    "value, expected",
    [
        ("#ff8000", (255, 128, 0, 255)),
        ("#FF800040", (255, 128, 0, 64)),
        ((1, 2, 3), (1, 2, 3, 255)),
        ([1, 2, 3, 4], (1, 2, 3, 4)),
        ((np.uint8(9), 8, 7), (9, 8, 7, 255)),
    ],
)
def test_parse_color(value, expected):
    assert parse_color(value) == expected


@pytest.mark.parametrize("bad", ["red", "#fff", "#12345", "#gg0000", (0, 0), (0, 0, 256), (0.5, 0, 0), None, 7])
def test_parse_color_rejects_bad_values(bad):
    with pytest.raises(InvalidInputError, match="fill must be '#rrggbb'"):
        parse_color(bad, name="fill")


def test_style_validates_and_normalises():
    style = RenderStyle(fill="#102030", outline=(1, 2, 3), background=None)
    assert style.fill == (16, 32, 48, 255) and style.outline == (1, 2, 3, 255) and style.transparent
    with pytest.raises(InvalidInputError, match="background must be"):
        RenderStyle(background="white")
    with pytest.raises(InvalidInputError, match="outline_width"):
        RenderStyle(outline_width=-1)
    with pytest.raises(InvalidInputError, match="supersample"):
        RenderStyle(supersample=0)


# ---------------------------------------------------------------------------------------------- coverage
@pytest.mark.parametrize(
    "corners",
    [(10.0, 10.0, 30.0, 25.0), (10.3, 7.6, 41.85, 29.2), (5.45, 3.7, 17.1, 40.55)],
)
def test_square_area_equals_sum_of_alpha(corners):
    square = rect(*corners)
    img = render_frame(square, SIZE, RenderStyle(background=None))
    area = img[..., 3].sum() / 255
    assert area == pytest.approx(polygon_area(square), rel=0.005)


def test_curved_area_and_orientation_independent():
    shape = blob()
    style = RenderStyle(background=None)
    a = render_frame(shape, SIZE, style)[..., 3].sum() / 255
    b = render_frame(shape[::-1], SIZE, style)[..., 3].sum() / 255
    assert a == pytest.approx(polygon_area(shape), rel=0.005)
    assert a == pytest.approx(b, abs=1e-9)


def test_pixel_convention():
    # SVG convention: pixel (i, j) covers [j, j + 1] x [i, i + 1]; this square covers exactly pixels 10..19
    img = render_frame(rect(10.0, 10.0, 20.0, 20.0), SIZE, RenderStyle(background=None))
    alpha = img[..., 3]
    assert np.all(alpha[10:20, 10:20] == 255)
    assert alpha.sum() == 100 * 255


def test_shape_is_clipped_to_the_frame():
    img = render_frame(rect(-20.0, -9.5, 100.0, 21.0), SIZE, RenderStyle(background=None))
    # visible part: x in [0, 64], y in [0, 21] (pixel rows 0..20)
    assert img[..., 3].sum() / 255 == pytest.approx(64 * 21, rel=1e-6)


def test_colours_inside_outside_and_background():
    style = RenderStyle(fill="#ff0000", background="#00ff00")
    img = render_frame(rect(10.3, 10.3, 30.7, 30.7), SIZE, style)
    assert img.shape == (48, 64, 4) and img.dtype == np.uint8
    np.testing.assert_array_equal(img[20, 20], [255, 0, 0, 255])
    np.testing.assert_array_equal(img[40, 50], [0, 255, 0, 255])
    np.testing.assert_array_equal(img[0, 0], [0, 255, 0, 255])
    assert np.all(img[..., 3] == 255)


def test_transparent_background_is_straight_alpha():
    style = RenderStyle(fill="#204060", background=None)
    img = render_frame(rect(10.25, 10.0, 30.0, 30.0), SIZE, style)
    assert img[0, 0, 3] == 0 and np.all(img[0, 0] == 0)
    np.testing.assert_array_equal(img[20, 20], [32, 64, 96, 255])
    edge = img[20, 10]  # pixel 10 spans [10, 11]: three quarters covered
    assert edge[3] == round(0.75 * 255)
    np.testing.assert_array_equal(edge[:3], [32, 64, 96])  # straight alpha: colour unchanged at the edge


def test_translucent_fill_is_composited_over_background():
    style = RenderStyle(fill=(255, 0, 0, 128), background="#0000ff")
    img = render_frame(rect(10.0, 10.0, 30.0, 30.0), SIZE, style)
    a = 128 / 255
    np.testing.assert_array_equal(img[20, 20], [round(255 * a), 0, round(255 * (1 - a)), 255])


def test_antialiasing_gives_intermediate_edge_values():
    img = render_frame(blob(), SIZE, RenderStyle(background=None))
    alpha = img[..., 3]
    partial = (alpha > 0) & (alpha < 255)
    assert partial.sum() > 40  # the whole boundary, not a few pixels
    assert len(np.unique(alpha[partial])) > 20


def test_outline_is_drawn_when_asked():
    square = rect(10.0, 10.0, 40.0, 30.0)
    plain = render_frame(square, SIZE, RenderStyle(fill="#ffffff", background="#ffffff"))
    assert np.all(plain == 255)
    style = RenderStyle(fill="#ffffff", outline="#000000", outline_width=2.0, background="#ffffff")
    img = render_frame(square, SIZE, style)
    np.testing.assert_array_equal(img[20, 9:12, 0], [0, 0, 255])  # 2 px centred on x = 10 cover [9, 11]: pixels 9, 10
    np.testing.assert_array_equal(img[20, 20], [255, 255, 255, 255])  # inside stays the fill
    darkness = (255 - img[..., 0].astype(float)).sum() / 255
    assert darkness == pytest.approx(2.0 * 2 * (30 + 20), rel=0.02)  # stroke area = width * perimeter


def test_render_frames_stack_equals_single_frames_and_reports_progress():
    outlines = np.stack([blob(phase=k) for k in range(4)])
    seen = []
    frames = render_frames(outlines, SIZE, RenderStyle(), progress=seen.append)
    assert frames.shape == (4, 48, 64, 4)
    for k in range(4):
        np.testing.assert_array_equal(frames[k], render_frame(outlines[k], SIZE, RenderStyle()))
    assert seen == [0.25, 0.5, 0.75, 1.0]


def test_render_frames_cancel():
    outlines = np.stack([blob(phase=k) for k in range(6)])
    calls = []

    def should_stop():
        calls.append(1)
        return len(calls) > 2

    with pytest.raises(Cancelled):
        render_frames(outlines, SIZE, should_stop=should_stop)
    assert len(calls) == 3


@pytest.mark.parametrize(
    "outline, match",
    [(np.zeros((2, 2)), "N >= 3"), (np.zeros((5, 3)), r"shape \(N, 2\)"), (np.full((4, 2), np.nan), "NaN")],
)
def test_render_frame_rejects_bad_outline(outline, match):
    with pytest.raises(InvalidInputError, match=match):
        render_frame(outline, SIZE)


@pytest.mark.parametrize("size", [(0, 10), (10,), (10.5, 10), "64x48"])
def test_render_frame_rejects_bad_size(size):
    with pytest.raises(InvalidInputError, match="size must be"):
        render_frame(rect(1, 1, 5, 5), size)


# ---------------------------------------------------------------------------------------------- fitting
def test_fit_outlines_keeps_aspect_and_uses_one_transform():
    a = rect(0.0, 0.0, 2.0, 1.0)
    b = a * 0.5 + 0.25  # smaller, inside a
    fitted = fit_outlines_to_size(np.stack([a, b]), (100, 60), margin=0.1)
    # the union bbox (a's) fills the width less 2 * 6 px of margin: scale 44; centred in [0, 100] x [0, 60]
    np.testing.assert_allclose(fitted[0].min(axis=0), [6, 30 - 22])
    np.testing.assert_allclose(fitted[0].max(axis=0), [94, 30 + 22])
    # b went through the same similarity transform
    np.testing.assert_allclose(fitted[1], (b - [1.0, 0.5]) * 44 + [50, 30])


def test_fit_outlines_errors():
    with pytest.raises(DegenerateShapeError):
        fit_outlines_to_size(np.ones((1, 4, 2)), SIZE)
    with pytest.raises(InvalidInputError, match="margin"):
        fit_outlines_to_size(rect(0, 0, 1, 1)[None], SIZE, margin=0.5)


# ---------------------------------------------------------------------------------------------- round trip
def _signed_area(xy: np.ndarray) -> float:
    x, y = xy[:, 0], xy[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def _centroid(xy: np.ndarray) -> np.ndarray:
    x, y = xy[:, 0], xy[:, 1]
    cross = x * np.roll(y, -1) - np.roll(x, -1) * y
    return np.array([np.sum((x + np.roll(x, -1)) * cross), np.sum((y + np.roll(y, -1)) * cross)]) / (
        6 * _signed_area(xy)
    )


def _clip_by_convex(subject: np.ndarray, clip: np.ndarray) -> np.ndarray:
    """Sutherland-Hodgman: the part of polygon ``subject`` inside the convex polygon ``clip`` (positive area)."""
    out = subject
    for a, b in zip(clip, np.roll(clip, -1, axis=0)):
        if len(out) == 0:
            break
        edge = b - a
        side = edge[0] * (out[:, 1] - a[1]) - edge[1] * (out[:, 0] - a[0])  # >= 0: inside (positive orientation)
        nxt, side_nxt = np.roll(out, -1, axis=0), np.roll(side, -1)
        pts = []
        for p, q, sp, sq in zip(out, nxt, side, side_nxt):
            if sp >= 0:
                pts.append(p)
            if (sp >= 0) != (sq >= 0):
                pts.append(p + sp / (sp - sq) * (q - p))
        out = np.array(pts).reshape(-1, 2)
    return out


def _distance_to_polygon(points: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    """Distance of each point to the closed polygon's boundary."""
    a = polygon[None, :, :]
    d = np.roll(polygon, -1, axis=0)[None, :, :] - a
    t = np.clip(np.sum((points[:, None, :] - a) * d, axis=2) / np.sum(d * d, axis=2), 0.0, 1.0)
    nearest = a + t[..., None] * d
    return np.min(np.hypot(*(points[:, None, :] - nearest).transpose(2, 0, 1)), axis=1)


@pytest.mark.parametrize("smoothing", [0.0, 1.0])
def test_extracted_outline_overlays_the_rendered_one(smoothing):
    # Render and extraction share one pixel convention, so a rendered keyframe traced back gives the outline
    # that was rendered: a half-pixel mismatch would move the centroid by 0.7 px.
    t = np.linspace(0, 2 * np.pi, 256, endpoint=False)
    ellipse = np.stack([97.3 + 70 * np.cos(t), 83.6 + 50 * np.sin(t)], axis=1)  # positive shoelace area
    frame = render_frame(ellipse, (200, 160), RenderStyle(fill="#000000", background=None))
    traced = extract_contour(frame, smoothing=smoothing)
    assert np.mean(_distance_to_polygon(traced, ellipse)) < 0.1
    np.testing.assert_allclose(_centroid(traced), _centroid(ellipse), atol=0.05)
    inter = _signed_area(_clip_by_convex(traced, ellipse))
    union = _signed_area(traced) + _signed_area(ellipse) - inter
    assert inter / union > 0.995
