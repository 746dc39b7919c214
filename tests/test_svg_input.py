"""SVG keyframes (shapes_core.svg_input): filled shapes sampled from their geometry, holes by the fill rule."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image
from svg_glyphs import glyph_svg, svg_file
from test_topology_extraction import iou

from app.cli import main
from shapes_core.errors import ContourError
from shapes_core.polygon import signed_area
from shapes_core.svg_input import is_svg, read_svg_artwork, render_svg

SQUARE = "M20,20 H180 V180 H20 Z"
INNER_SAME = "M60,60 H140 V140 H60 Z"  # the same way round as SQUARE
INNER_OTHER = "M60,60 V140 H140 V60 Z"  # the other way round


def drawn(path, size) -> np.ndarray:
    """The file as Skia's SVG renderer draws it: the ink (an independent reading of the same file)."""
    return render_svg(path, size).mean(axis=2) < 128


@pytest.mark.parametrize(
    ("text", "parts", "holes"),
    [("B", 1, [2]), ("8", 1, [2]), ("O", 1, [1]), ("g", 1, [1]), ("i", 2, [0, 0]), ("j", 2, [0, 0]),
     (":", 2, [0, 0]), ("%", 3, [1, 1, 0]), ("@", 1, [1])],
)  # fmt: skip
def test_a_glyph_s_parts_and_holes_come_from_its_curves(tmp_path, text, parts, holes):
    path = glyph_svg(tmp_path / "g.svg", text, size=240)
    art = read_svg_artwork(path)
    assert len(art.parts) == parts and sorted(len(p.holes) for p in art.parts) == sorted(holes)
    assert iou(art.mask(), drawn(path, art.image_size)) >= 0.97
    for part in art.parts:
        assert signed_area(part.outer) > 0 and all(signed_area(h) < 0 for h in part.holes)
        steps = np.linalg.norm(np.diff(part.outer, axis=0), axis=1)
        assert steps.max() < 1.5  # sampled about a pixel apart


def test_even_odd_makes_a_nested_subpath_a_hole_whatever_its_direction(tmp_path):
    for inner in (INNER_SAME, INNER_OTHER):
        path = svg_file(tmp_path / "e.svg", f'<path fill-rule="evenodd" d="{SQUARE} {inner}"/>')
        art = read_svg_artwork(path)
        assert art.n_holes == 1 and abs(signed_area(art.parts[0].holes[0])) == pytest.approx(6400, rel=1e-3)


def test_non_zero_makes_only_a_reversed_subpath_a_hole(tmp_path):
    same = read_svg_artwork(svg_file(tmp_path / "a.svg", f'<path d="{SQUARE} {INNER_SAME}"/>'))
    other = read_svg_artwork(svg_file(tmp_path / "b.svg", f'<path d="{SQUARE} {INNER_OTHER}"/>'))
    assert same.n_holes == 0 and len(same.parts) == 1  # winding 2 inside: filled, the inner square bounds nothing
    assert other.n_holes == 1
    assert abs(signed_area(same.parts[0].outer)) == pytest.approx(160**2, rel=1e-3)


def test_transforms_view_box_arcs_and_shapes_are_geometry(tmp_path):
    body = (
        '<g transform="translate(100,50) rotate(90)"><rect x="0" y="0" width="40" height="20"/></g>'
        '<circle cx="150" cy="150" r="30" style="fill:#f00"/>'
        '<path d="M20,150 A20,20 0 1,1 60,150 A20,20 0 1,1 20,150 Z"/>'
        '<rect x="0" y="0" width="10" height="10" fill="none" stroke="#000"/>'
    )
    art = read_svg_artwork(svg_file(tmp_path / "t.svg", body, size=(100, 100), view_box="0 0 200 200"))
    assert art.image_size == (100, 100)  # the document's pixels: the viewBox scaled by one half
    areas = sorted(abs(float(signed_area(p.outer))) for p in art.parts)
    assert len(areas) == 3  # the stroked rectangle has no fill
    assert areas[0] == pytest.approx(200, rel=1e-3)  # the rectangle, 20 x 10 after the scale
    assert areas[1] == pytest.approx(np.pi * 10**2, rel=2e-3)  # the two arcs: a circle of radius 10
    assert areas[2] == pytest.approx(np.pi * 15**2, rel=2e-3)
    rect = min(art.parts, key=lambda p: abs(float(signed_area(p.outer)))).outer
    np.testing.assert_allclose([rect.min(axis=0), rect.max(axis=0)], [[40, 25], [50, 45]], atol=0.05)


def test_mirror_flips_within_the_document(tmp_path):
    path = svg_file(tmp_path / "m.svg", '<rect x="10" y="20" width="30" height="40"/>')
    xy = read_svg_artwork(path, mirror=True).parts[0].outer
    np.testing.assert_allclose([xy.min(axis=0), xy.max(axis=0)], [[160, 20], [190, 60]], atol=0.05)
    assert signed_area(xy) > 0


@pytest.mark.parametrize(
    ("content", "message"),
    [
        ('<svg xmlns="http://www.w3.org/2000/svg" width="10" height="10">'
         '<rect width="5" height="5" fill="none" stroke="#000"/></svg>', "no filled shape"),
        ('<svg xmlns="http://www.w3.org/2000/svg" width="10" height="10"><text>hi</text></svg>', "no filled shape"),
        ("<svg xmlns='http://www.w3.org/2000/svg'><rect width='5' height='5'/></svg>", "no size"),
        ("this is not xml", "not an SVG file"),
        ('<svg xmlns="http://www.w3.org/2000/svg" width="10" height="10"><rect width="5" height="5"', "not an SVG"),
        ("", "not an SVG"),
    ],
)  # fmt: skip
def test_bad_svg_files_are_contour_errors(tmp_path, content, message):
    path = tmp_path / "bad.svg"
    path.write_text(content)
    with pytest.raises(ContourError, match=message):
        read_svg_artwork(path)


def test_missing_and_huge_files_are_contour_errors(tmp_path):
    with pytest.raises(ContourError):
        read_svg_artwork(tmp_path / "none.svg")
    huge = svg_file(tmp_path / "h.svg", '<rect width="5" height="5"/>', size=(100000, 100000))
    with pytest.raises(ContourError, match="over the limit"):
        read_svg_artwork(huge)
    assert is_svg("a.SVG") and not is_svg("a.png")


def test_batch_morphs_svg_keyframes_holes_included(tmp_path, capsys):
    paths = [glyph_svg(tmp_path / f"{n}.svg", ch) for n, ch in (("b", "B"), ("eight", "8"), ("o", "O"))]
    out = tmp_path / "frames"
    assert main(["batch", *map(str, paths), "-o", str(out), "--frames", "5", "--quiet"]) == 0, capsys.readouterr()
    level = (255 + np.mean([0x1F, 0x4E, 0x9C])) / 2
    for number, path in ((1, paths[0]), (3, paths[1]), (5, paths[2])):
        frame = np.asarray(Image.open(out / f"frame-{number:04d}.png").convert("RGB")).mean(axis=2)
        art = read_svg_artwork(path)
        w, h = art.image_size
        assert iou(frame[:h, :w] < level, drawn(path, art.image_size)) >= 0.97


def test_the_picture_fill_of_svg_keyframes_is_the_drawing(tmp_path, capsys):
    paths = [glyph_svg(tmp_path / f"{n}.svg", ch) for n, ch in (("a", "a"), ("e", "e"))]
    out = tmp_path / "p"
    args = ["batch", *map(str, paths), "-o", str(out), "--frames", "3", "--fill", "image", "--quiet"]
    assert main(args) == 0, capsys.readouterr()
    art = read_svg_artwork(paths[0])
    frame = np.asarray(Image.open(out / "frame-0001.png").convert("RGB")).astype(int)
    w, h = art.image_size
    picture = render_svg(paths[0], art.image_size).astype(int)
    assert np.abs(frame[:h, :w] - picture).mean() < 3
