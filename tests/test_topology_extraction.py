"""Extraction that keeps the topology (issue 21): every part and every hole of glyphs drawn with DejaVu Sans
(the font matplotlib ships), each a closed outline with its role; filled even-odd they give back the glyph."""

from __future__ import annotations

from pathlib import Path

import matplotlib
import numpy as np
import pytest
from PIL import Image, ImageDraw, ImageFont

from shapes_core.contours import extract_contour
from shapes_core.errors import ContourError
from shapes_core.polygon import signed_area
from shapes_core.topology import extract_artwork

FONT = Path(matplotlib.get_data_path()) / "fonts" / "ttf" / "DejaVuSans.ttf"


def glyph(text: str, size: int = 220) -> np.ndarray:
    """``text`` in black on white, antialiased, with a margin: grey levels in 0..1."""
    font = ImageFont.truetype(str(FONT), size)
    left, top, right, bottom = font.getbbox(text)
    margin = size // 5
    im = Image.new("L", (right - left + 2 * margin, bottom - top + 2 * margin), 255)
    ImageDraw.Draw(im).text((margin - left, margin - top), text, font=font, fill=0)
    return np.asarray(im, dtype=float) / 255.0


def iou(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.sum(a & b) / np.sum(a | b))


@pytest.mark.parametrize(
    ("text", "parts", "holes"),
    [("B", 1, [2]), ("8", 1, [2]), ("O", 1, [1]), ("a", 1, [1]), ("e", 1, [1]), ("g", 1, [1]), ("A", 1, [1]),
     ("R", 1, [1]), ("P", 1, [1]), ("i", 2, [0, 0]), ("j", 2, [0, 0]), (":", 2, [0, 0]), ("%", 3, [1, 1, 0])],
)  # fmt: skip
def test_every_part_and_hole_of_a_glyph_is_kept_and_fills_back_the_glyph(text, parts, holes):
    image = glyph(text)
    art = extract_artwork(image)
    assert len(art.parts) == parts
    assert sorted(len(p.holes) for p in art.parts) == sorted(holes)
    truth = image < 0.5  # a pixel is the glyph's when it is more than half covered
    for rule in ("even-odd", "non-zero"):
        assert iou(art.mask(rule=rule), truth) >= 0.97, (text, rule)
    for part in art.parts:
        assert signed_area(part.outer) > 0 and all(signed_area(h) < 0 for h in part.holes)
        for hole in part.holes:  # a hole lies inside its part's outer boundary
            assert np.all(_points_inside(hole, part.outer))


def _points_inside(points: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    from matplotlib.path import Path as MplPath

    return MplPath(polygon).contains_points(points)


def test_the_largest_part_s_outer_boundary_is_extract_contour_s_outline():
    image = glyph("i")
    art = extract_artwork(image)
    np.testing.assert_allclose(art.parts[0].outer, extract_contour(image), atol=1e-12)
    assert signed_area(art.parts[0].outer) > signed_area(art.parts[1].outer)  # largest first


def test_specks_are_dropped_and_counted_and_small_holes_too():
    image = glyph("O")
    image[5:8, 5:8] = 0.0  # a 9-pixel speck
    art = extract_artwork(image)
    assert len(art.parts) == 1 and art.n_specks == 1
    ring = np.ones((120, 120))
    ring[20:100, 20:100] = 0.0
    ring[57:63, 57:63] = 1.0  # a 36-pixel hole: 0.6 % of the part, under HOLE_FRACTION (2 %, 128 pixels)
    assert extract_artwork(ring).n_holes == 0
    assert extract_artwork(ring, min_area=10).n_holes == 0
    ring[53:67, 53:67] = 1.0  # 196 pixels: 3 %, over min_area (64)
    assert extract_artwork(ring).n_holes == 1
    ring[53:67, 53:67] = 0.0
    ring[30:36, 30:36] = ring[30:36, 70:76] = 1.0  # two of 36 pixels each: each alone counts
    assert extract_artwork(ring).n_holes == 0


def test_a_part_inside_a_hole_is_a_part_of_its_own():
    image = np.ones((200, 200))
    yy, xx = np.mgrid[:200, :200]
    r = np.hypot(xx - 100, yy - 100)
    image[(r < 80) & (r > 50)] = 0.0  # a ring
    image[r < 20] = 0.0  # a dot in its hole
    art = extract_artwork(image, smoothing=0)
    assert len(art.parts) == 2 and [len(p.holes) for p in art.parts] == [1, 0]
    assert iou(art.mask(), image < 0.5) >= 0.99


def test_a_hole_is_traced_between_pixels_as_the_outer_boundary_is():
    """An antialiased ring: outer radius 70.3 and inner 40.6 px, found within 0.1 px."""
    yy, xx = np.mgrid[:200, :200] + 0.5
    r = np.hypot(xx - 100.2, yy - 99.7)
    cover = np.clip(70.3 - r + 0.5, 0, 1) * np.clip(r - 40.6 + 0.5, 0, 1)
    art = extract_artwork(1.0 - cover, smoothing=0)
    (part,) = art.parts
    outer_r = np.hypot(*(part.outer - [100.2, 99.7]).T)
    inner_r = np.hypot(*(part.holes[0] - [100.2, 99.7]).T)
    assert abs(np.mean(outer_r) - 70.3) < 0.1 and abs(np.mean(inner_r) - 40.6) < 0.1


def test_bad_images_are_contour_errors():
    with pytest.raises(ContourError, match="constant"):
        extract_artwork(np.ones((50, 50)))
    tiny = np.ones((50, 50))
    tiny[10:14, 10:14] = 0
    with pytest.raises(ContourError, match="too small"):
        extract_artwork(tiny)
