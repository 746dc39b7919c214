"""Artwork with parts and holes through the exports and the command line: every format keeps the holes."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest
from PIL import Image
from scipy import ndimage
from test_topology_extraction import glyph, iou

from app.cli import main
from shapes_core.boundary_layout import BoundaryLayout
from shapes_core.errors import ExportError, InvalidInputError, InvalidOptionError
from shapes_core.export import export, load_outlines, write_outlines_json
from shapes_core.pipeline import RenderReport
from shapes_core.project import OutputOptions
from shapes_core.render.raster import rasterize
from shapes_core.render.style import RenderStyle
from shapes_core.topology import extract_artwork

SQUARE = np.array([[4, 4], [36, 4], [36, 36], [4, 36]], float)
HOLE = np.array([[14, 14], [14, 26], [26, 26], [26, 14]], float)  # the other way round
LAYOUT = BoundaryLayout((4, 4), ("outer", "hole"), (None, 0))


def _frames(n: int = 3) -> np.ndarray:
    """A square with a square hole, moving right one pixel a frame."""
    return np.stack([np.concatenate([SQUARE, HOLE]) + [k, 0] for k in range(n)])


@pytest.fixture(scope="module")
def glyph_files(tmp_path_factory):
    folder = tmp_path_factory.mktemp("glyphs")
    paths = {}
    for ch, name in (("B", "B"), ("8", "eight"), ("O", "O"), ("i", "i"), ("j", "j"), (":", "colon")):
        path = folder / f"{name}.png"
        Image.fromarray((glyph(ch) * 255).astype(np.uint8)).save(path)
        paths[ch] = path
    return paths


@pytest.mark.parametrize("name", ["x.gif", "x.apng", "x.webp", "frames"])
def test_raster_formats_cut_the_holes(tmp_path, name):
    out = export(tmp_path / name, _frames(), size=(48, 40), fps=10, layout=LAYOUT)
    with Image.open(sorted(out.iterdir())[0] if out.is_dir() else out) as im:
        first = np.asarray(im.convert("RGB"))
    assert first[20, 20].tolist() == [255, 255, 255]  # the hole: background
    assert first[8, 8].tolist() != [255, 255, 255]  # the ink
    expected = rasterize(LAYOUT.split(_frames()[0]), (48, 40), RenderStyle())[..., :3]
    assert np.abs(first.astype(int) - expected).max() <= 8  # GIF/WebP palettes round a little


def test_video_frames_cut_the_holes(tmp_path):
    import av

    out = export(tmp_path / "x.mp4", _frames(4), size=(48, 40), fps=10, layout=LAYOUT)
    with av.open(str(out)) as container:
        frame = next(container.decode(video=0)).to_ndarray(format="rgb24")
    assert frame[20, 20].min() > 200 and frame[8, 8].max() < 200


@pytest.mark.parametrize("rule, svg_rule", [("non-zero", "nonzero"), ("even-odd", "evenodd")])
def test_svg_is_one_path_with_a_subpath_per_boundary(tmp_path, rule, svg_rule):
    out = export(tmp_path / "x.svg", _frames(), size=(48, 40), style=RenderStyle(fill_rule=rule), layout=LAYOUT)
    path = next(e for e in ET.parse(out).getroot() if e.tag.endswith("path"))
    assert path.get("fill-rule") == svg_rule
    assert path.get("d").count("M") == 2 and path.get("d").count("Z") == 2
    values = next(iter(path)).get("values").split(";")
    assert all(v.count("M") == 2 for v in values)  # the same commands in every frame: browsers interpolate
    frames = export(tmp_path / "y.svg", _frames(), size=(48, 40), svg_mode="per-frame", layout=LAYOUT)
    for f in sorted(frames.iterdir()):
        d = next(e for e in ET.parse(f).getroot() if e.tag.endswith("path")).get("d")
        assert d.count("M") == 2


@pytest.mark.parametrize("suffix", [".json", ".npz"])
def test_outline_files_of_artwork_are_layout_version_2_and_read_back(tmp_path, suffix):
    out = export(tmp_path / f"x{suffix}", _frames(), size=(48, 40), layout=LAYOUT, style=RenderStyle())
    loaded = load_outlines(out)
    assert loaded["layout"] == LAYOUT
    np.testing.assert_array_equal(loaded["outlines"], _frames())
    if suffix == ".json":
        doc = json.loads(out.read_text())
        assert doc["version"] == 2 and doc["fill_rule"] == "non-zero"
        assert doc["boundaries"] == [{"role": "outer", "part": None}, {"role": "hole", "part": 0}]
        assert np.asarray(doc["frames"][1][1]).tolist() == (HOLE + [1, 0]).tolist()  # frame 2, the hole
    else:
        with zipfile.ZipFile(out) as zf:
            assert {"boundary_counts.npy", "boundary_roles.npy", "boundary_parents.npy"} <= set(zf.namelist())


def test_one_outline_files_stay_version_1_and_old_files_read(tmp_path):
    out = write_outlines_json(tmp_path / "one.json", _frames()[:, :4], size=(48, 40))
    doc = json.loads(out.read_text())
    assert doc["version"] == 1 and "boundaries" not in doc
    assert load_outlines(out)["layout"] is None


def test_bad_layouts_and_layout_files_are_clear_errors(tmp_path):
    with pytest.raises(InvalidInputError, match="layout has 12 points"):
        export(
            tmp_path / "x.gif", _frames(), size=(48, 40), layout=BoundaryLayout((4, 8), ("outer", "hole"), (None, 0))
        )
    out = export(tmp_path / "x.json", _frames(), size=(48, 40), layout=LAYOUT)
    doc = json.loads(out.read_text())
    doc["frames"][1] = doc["frames"][1][:1]  # a frame that lost its hole
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(doc))
    with pytest.raises(ExportError, match="same boundaries"):
        load_outlines(bad)
    doc = json.loads(out.read_text())
    doc["boundaries"][1]["part"] = 1  # a hole whose part is itself
    bad.write_text(json.dumps(doc))
    with pytest.raises(ExportError):
        load_outlines(bad)
    with pytest.raises(InvalidOptionError):
        OutputOptions(fill_rule="odd")
    with pytest.raises(InvalidInputError):
        RenderStyle(fill_rule="winding")  # type: ignore[arg-type]


#: half-way between the white background and the default fill's mean level: half-covered pixels
INK_LEVEL = (255 + np.mean([0x1F, 0x4E, 0x9C])) / 2


def _frames_of_gif(path):
    with Image.open(path) as im:
        out = []
        for k in range(im.n_frames):
            im.seek(k)
            out.append(np.asarray(im.convert("RGB")))
    return out


def test_batch_of_glyphs_keeps_every_hole_and_part(tmp_path, glyph_files, capsys):
    for text in ("B8O", "ij:"):
        out = tmp_path / f"{text.replace(':', 'c')}.gif"
        code = main(["batch", *[str(glyph_files[c]) for c in text], "-o", str(out), "--frames", "41"])
        assert code == 0, capsys.readouterr().err
        frames = _frames_of_gif(out)
        for k, ch in enumerate(text):
            art = extract_artwork(glyph(ch))
            w, h = art.image_size
            ink = frames[k * 20][:h, :w].mean(axis=2) < INK_LEVEL
            assert iou(ink, art.mask()) >= 0.97, (text, ch)
    err = capsys.readouterr().err
    assert "hole outside" not in err


def test_main_part_only_morphs_the_largest_part_alone_holes_filled(tmp_path, glyph_files, capsys):
    out = tmp_path / "b.gif"
    args = ["batch", str(glyph_files["B"]), str(glyph_files["i"]), "-o", str(out), "--frames", "3"]
    assert main([*args, "--main-part-only"]) == 0
    first, last = _frames_of_gif(out)[0], _frames_of_gif(out)[-1]
    art_b, art_i = extract_artwork(glyph("B")), extract_artwork(glyph("i"))
    filled = art_b.mask(rule="non-zero") | art_b.mask()
    hole = art_b.parts[0].holes[0].mean(axis=0).round().astype(int)
    assert first[hole[1], hole[0]].mean() < 128  # the B's hole is ink: only its outer boundary is kept
    dot = art_i.parts[1].outer.mean(axis=0).round().astype(int)
    assert last[dot[1], dot[0]].mean() > 200  # the i has no dot
    assert filled.any()


def cup_image(path, body_width: int, handle: int, shade: int) -> np.ndarray:
    """A textured cup with a closed handle (its hole shows the white background), saved to ``path``; returns
    the object mask."""
    from PIL import ImageDraw

    im = Image.new("L", (320, 260), 255)
    draw = ImageDraw.Draw(im)
    left = 40
    draw.rounded_rectangle([left, 40, left + body_width, 220], radius=30, fill=0)
    cx = left + body_width
    draw.ellipse([cx - handle, 130 - handle - 25, cx + handle + 25, 130 + handle + 25], fill=0)
    draw.ellipse([cx - handle + 25, 130 - handle, cx + handle, 130 + handle], fill=255)
    mask = np.asarray(im) < 128
    yy, xx = np.mgrid[0 : mask.shape[0], 0 : mask.shape[1]]
    texture = np.stack([60 + 40 * np.sin(xx / 7.0), 40 + 30 * np.sin(yy / 5.0), np.full_like(xx, shade)], -1)
    out = np.full(mask.shape + (3,), 255, np.uint8)
    out[mask] = texture[mask].astype(np.uint8)
    Image.fromarray(out).save(path)
    return mask


def test_the_picture_fill_of_a_cup_cuts_its_handle_hole(tmp_path, capsys):
    masks = [cup_image(tmp_path / "a.png", 150, 45, 90), cup_image(tmp_path / "b.png", 120, 60, 140)]
    art = extract_artwork(tmp_path / "a.png")
    assert len(art.parts) == 1 and art.n_holes == 1
    out = tmp_path / "frames"
    code = main(["batch", str(tmp_path / "a.png"), str(tmp_path / "b.png"), "-o", str(out), "--fill", "image",
                 "--frames", "5", "--quiet"])  # fmt: skip
    assert code == 0, capsys.readouterr().err
    for number, name, mask in ((1, "a.png", masks[0]), (5, "b.png", masks[1])):
        frame = np.asarray(Image.open(out / f"frame-{number:04d}.png").convert("RGB")).astype(int)
        image = np.asarray(Image.open(tmp_path / name).convert("RGB")).astype(int)
        inside = ndimage.binary_erosion(mask, iterations=2)
        assert np.abs(frame[inside] - image[inside]).mean() < 6  # the cup is its picture
        hole_mask = ndimage.binary_fill_holes(mask) & ~mask
        hole_mask = ndimage.binary_erosion(hole_mask, iterations=2)
        assert hole_mask.sum() > 300
        assert frame[hole_mask].min() >= 250  # the hole is the output's white background
    middle = np.asarray(Image.open(out / "frame-0003.png").convert("RGB")).astype(int)
    assert middle.std() > 30  # a picture in between
    # and no keyframe's background shows through its ink: light pixels only along the edges (538 measured;
    # 2,239 when the pictures kept the white of the handle's hole)
    light = (middle.mean(axis=2) > 150) & (middle.mean(axis=2) < 245)
    assert light.sum() < 1000


def test_holes_summary_names_the_frames():
    report = RenderReport(holes_outside=np.array([False, True, True, False, True]))
    assert report.holes_summary == "3 of 5 frames have a hole outside its part: 2-3, 5"
    assert RenderReport(holes_outside=np.zeros(4, bool)).holes_summary is None
    assert RenderReport().holes_summary is None


def test_a_project_s_boundary_pairs_override_the_matching_and_round_trip(tmp_path, glyph_files, capsys):
    from shapes_core.project import KeyframeEntry, Project, load_project, save_project

    project = Project(
        [KeyframeEntry(glyph_files["i"], boundary_pairs=[[[1, None], None]]), KeyframeEntry(glyph_files["j"])]
    )
    path = tmp_path / "p.smproj"
    save_project(project, path)
    assert load_project(path).keyframes[0].boundary_pairs == (((1, None), None),)
    out = tmp_path / "o.json"
    assert main(["batch", "--project", str(path), "-o", str(out), "--frames", "5", "--quiet"]) == 0
    layout = load_outlines(out)["layout"]
    assert layout.roles == ("outer", "outer", "outer")  # the stem, the i's dot (vanishes), the j's (appears)
    doc = json.loads(path.read_text())
    doc["keyframes"][0]["boundary_pairs"] = [[[4, None], [0, None]]]
    path.write_text(json.dumps(doc))
    assert main(["batch", "--project", str(path), "-o", str(out), "--frames", "5", "--quiet"]) == 1
    err = capsys.readouterr().err
    assert "keyframe 1" in err and "no part 4" in err and "Traceback" not in err


@pytest.mark.parametrize(
    "bad", [[[0, None]], [[None, None]], [[[0, -1], None]], [[["a", None], None]], "x", [[[0, None, 1], None]]]
)
def test_bad_boundary_pairs_in_a_project_file_are_named(tmp_path, bad):
    from shapes_core.errors import ProjectFileError
    from shapes_core.project import load_project

    path = tmp_path / "p.smproj"
    doc = {"format": "shapemorph-project", "version": 1, "keyframes": [{"image": "a.png", "boundary_pairs": bad}]}
    path.write_text(json.dumps(doc))
    with pytest.raises(ProjectFileError, match="boundary_pairs"):
        load_project(path)


def test_contour_lists_and_draws_every_part_and_hole(tmp_path, glyph_files, capsys):
    out = tmp_path / "b.json"
    assert main(["contour", str(glyph_files["B"]), "-o", str(out)]) == 0
    printed = capsys.readouterr()
    assert "hole 0 of part 0" in printed.out and "hole 1 of part 0" in printed.out
    assert "ignored" not in printed.err  # the holes are kept, not ignored
    doc = json.loads(out.read_text())
    art = extract_artwork(glyph("B"))
    assert [b["name"] for b in doc["boundaries"]] == ["hole 0 of part 0", "hole 1 of part 0"]
    np.testing.assert_allclose(doc["boundaries"][1]["points"], art.parts[0].holes[1])
    assert main(["contour", str(glyph_files["B"]), "-o", str(out), "--main-part-only"]) == 0
    printed = capsys.readouterr()
    assert "2 holes ignored" in printed.err and "boundaries" not in json.loads(out.read_text())
    svg_out = tmp_path / "b.svg"
    assert main(["contour", str(glyph_files[":"]), "-o", str(svg_out)]) == 0
    assert svg_out.read_text().count("<path") == 2


def test_svg_mode_layered_from_the_command_line(tmp_path, glyph_files, capsys):
    from shapes_core.export.registry import SVG_MODES

    out = tmp_path / "l.svg"
    args = ["batch", str(glyph_files["B"]), str(glyph_files["O"]), "-o", str(out), "--frames", "4", "--quiet"]
    assert main([*args, "--svg-mode", "layered"]) == 0
    root = ET.parse(out).getroot()
    layers = [g for g in root if g.tag.endswith("g")]
    assert len(layers) == 4 and all(next(iter(g)).get("d").count("M") == 3 for g in layers[:1])
    assert main([*args[:4], str(tmp_path / "l.gif"), *args[5:], "--svg-mode", "layered"]) == 2
    assert "--svg-mode layered is for an .svg output" in capsys.readouterr().err
    from app.cli.parser import build_parser

    action = next(
        a for a in build_parser()._subparsers._group_actions[0].choices["batch"]._actions if a.dest == "svg_mode"
    )
    assert tuple(action.choices) == SVG_MODES


def test_one_outline_keyframes_give_the_frames_of_before_byte_for_byte(tmp_path):
    from app.cli import sample_keyframe_paths

    samples = [str(p) for p in sample_keyframe_paths()]
    assert all(extract_artwork(p).n_holes == 0 and len(extract_artwork(p).parts) == 1 for p in samples)
    out_all, out_main = tmp_path / "all.npz", tmp_path / "main.npz"
    fast = ["--frames", "9", "--samples", "64", "--quiet"]
    assert main(["batch", *samples, "-o", str(out_all), *fast]) == 0
    assert main(["batch", *samples, "-o", str(out_main), *fast, "--main-part-only"]) == 0
    every, only_main = load_outlines(out_all), load_outlines(out_main)
    assert every["layout"] is None  # one outline a frame: layout version 1, as before
    np.testing.assert_array_equal(every["outlines"], only_main["outlines"])
