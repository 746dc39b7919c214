"""Tests of the layered SVG export (``svg_mode="layered"``, shapes_core.export.svg.write_svg_layers): one static SVG
of one Inkscape layer per frame, each drawn as the other SVG writers draw the frame."""

from __future__ import annotations

import os
import re
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from shapes_core.boundary_layout import BoundaryLayout
from shapes_core.errors import Cancelled, InvalidInputError
from shapes_core.export import FrameOutlines, export, write_svg_frames, write_svg_layers
from shapes_core.render import RenderStyle
from tests.test_export import StopAfter

SIZE = (64, 48)
F = 6
N = 20
SVG = "{http://www.w3.org/2000/svg}"
INKSCAPE = "{http://www.inkscape.org/namespaces/inkscape}"
SQUARE = np.array([[10, 8], [40, 8], [40, 38], [10, 38]], float)
HOLE = np.array([[20, 18], [20, 28], [30, 28], [30, 18]], float)  # the other way round
LAYOUT = BoundaryLayout((4, 4), ("outer", "hole"), (None, 0))


@pytest.fixture(scope="module")
def outlines() -> np.ndarray:
    """F distinct outlines of N points, with more digits than are written."""
    t = np.linspace(0, 2 * np.pi, N, endpoint=False)
    return np.stack(
        [np.stack([30 + 0.37 * k + (12 + 4 * np.cos(2 * t + k)) * np.cos(t), 22 + 11 * np.sin(t)], 1) for k in range(F)]
    )


def _artwork(n: int = 4) -> np.ndarray:
    return np.stack([np.concatenate([SQUARE, HOLE + [k, 0.5 * k]]) for k in range(n)])


def _layers(root: ET.Element) -> list[ET.Element]:
    return [e for e in root if e.tag == f"{SVG}g"]


def _numbers(d: str) -> np.ndarray:
    return np.asarray(re.findall(r"-?\d+\.\d+", d), float).reshape(-1, 2)


# ---------------------------------------------------------------------------------------------- the document
def test_one_layer_per_frame_only_the_first_shown(tmp_path, outlines):
    path = write_svg_layers(tmp_path / "m.svg", outlines, SIZE)
    assert 'xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape"' in path.read_text()
    root = ET.parse(path).getroot()
    assert root.tag == f"{SVG}svg" and root.get("viewBox") == "0 0 64 48"
    layers = _layers(root)
    assert len(layers) == F
    for k, layer in enumerate(layers, start=1):
        assert layer.get(f"{INKSCAPE}groupmode") == "layer"
        assert layer.get(f"{INKSCAPE}label") == f"frame {k:04d}" and layer.get("id") == f"frame-{k:04d}"
        assert layer.get("style") == (None if k == 1 else "display:none")
        assert [child.tag for child in layer] == [f"{SVG}path"]


def test_every_layer_is_its_frame_as_the_per_frame_files_draw_it(tmp_path, outlines):
    style = RenderStyle(fill=(200, 10, 20, 100), outline="#00000080", outline_width=1.5)
    layers = _layers(ET.parse(write_svg_layers(tmp_path / "m.svg", outlines, SIZE, style=style)).getroot())
    files = write_svg_frames(tmp_path / "frames", outlines, SIZE, style=style)
    for k, (layer, file) in enumerate(zip(layers, files)):
        (path,) = layer
        expected = next(e for e in ET.parse(file).getroot() if e.tag == f"{SVG}path")
        assert path.attrib == expected.attrib  # the same d, numbers formatted alike, fill, fill rule, stroke
        assert path.get("fill-opacity") == f"{100 / 255:.4g}" and path.get("stroke-width") == "1.5"
        d = path.get("d")
        assert d.startswith("M") and d.endswith(" Z") and d.count("M") == 1
        np.testing.assert_allclose(_numbers(d), outlines[k], atol=0.005 + 1e-9)


@pytest.mark.parametrize("rule, svg_rule", [("non-zero", "nonzero"), ("even-odd", "evenodd")])
def test_several_boundaries_are_subpaths_filled_by_the_rule(tmp_path, rule, svg_rule):
    frames = _artwork()
    style = RenderStyle(fill_rule=rule)
    layers = _layers(ET.parse(write_svg_layers(tmp_path / "m.svg", frames, SIZE, style=style, layout=LAYOUT)).getroot())
    assert len(layers) == len(frames)
    for layer, frame in zip(layers, frames):
        (path,) = layer
        assert path.get("fill-rule") == svg_rule
        subpaths = path.get("d").split(" M")
        assert len(subpaths) == LAYOUT.n_boundaries and all(sub.endswith(" Z") for sub in subpaths)
        for sub, boundary in zip(subpaths, LAYOUT.split(frame)):
            np.testing.assert_array_equal(_numbers(sub), boundary)


@pytest.mark.parametrize(
    "background, opacity", [("#336699", None), ((51, 102, 153, 128), f"{128 / 255:.4g}")], ids=["opaque", "translucent"]
)
def test_the_background_is_drawn_once_under_the_layers(tmp_path, outlines, background, opacity):
    root = ET.parse(write_svg_layers(tmp_path / "m.svg", outlines, SIZE, style=RenderStyle(background=background)))
    children = list(root.getroot())
    assert [c.tag for c in children] == [f"{SVG}rect"] + [f"{SVG}g"] * F
    rect = children[0]
    assert (rect.get("width"), rect.get("height"), rect.get("fill")) == ("64", "48", "#336699")
    assert rect.get("fill-opacity") == opacity


def test_a_transparent_background_is_no_rectangle(tmp_path, outlines):
    path = write_svg_layers(tmp_path / "m.svg", outlines, SIZE, style=RenderStyle(background=None))
    assert [c.tag for c in ET.parse(path).getroot()] == [f"{SVG}g"] * F


def test_layers_are_numbered_like_the_frame_files_past_9999(tmp_path):
    n = 10_000
    frames = np.broadcast_to(SQUARE[:3], (n, 3, 2))
    layers = _layers(ET.parse(write_svg_layers(tmp_path / "m.svg", frames, SIZE)).getroot())
    assert len(layers) == n
    assert layers[0].get("id") == "frame-00001" and layers[-1].get(f"{INKSCAPE}label") == "frame 10000"


def test_the_array_and_the_chunks_give_the_same_bytes(tmp_path):
    frames = _artwork(5)
    stream = FrameOutlines(5, 8, lambda lo, hi: frames[lo:hi].copy(), chunk=2, layout=LAYOUT)
    a = write_svg_layers(tmp_path / "a.svg", frames, SIZE, layout=LAYOUT)
    b = export(tmp_path / "b.svg", stream, size=SIZE, svg_mode="layered")
    assert a.read_bytes() == b.read_bytes()


# ---------------------------------------------------------------------------------------------- export()
@pytest.mark.parametrize("artwork", [False, True], ids=["one outline", "layout"])
def test_export_writes_it_for_svg_mode_layered(tmp_path, outlines, artwork):
    frames, layout = (_artwork(), LAYOUT) if artwork else (outlines, None)
    style = RenderStyle(fill_rule="even-odd", background=None)
    out = export(tmp_path / "x.svg", frames, size=SIZE, svg_mode="layered", style=style, layout=layout)
    assert out == tmp_path / "x.svg" and out.is_file()
    direct = write_svg_layers(tmp_path / "y.svg", frames, SIZE, style=style, layout=layout)
    assert out.read_bytes() == direct.read_bytes()
    ranged = export(tmp_path / "r.svg", frames, size=SIZE, svg_mode="layered", frames=(1, 3), ping_pong=True)
    assert len(_layers(ET.parse(ranged).getroot())) == 2


def test_progress_rises_to_one(tmp_path, outlines):
    seen: list[float] = []
    write_svg_layers(tmp_path / "m.svg", outlines, SIZE, progress=seen.append)
    assert seen == sorted(seen) and seen[-1] == 1.0 and len(seen) >= F


@pytest.mark.parametrize("stop_after", [0, 2, F])  # F: the poll before the commit
def test_cancel_leaves_nothing_and_keeps_an_existing_file(tmp_path, outlines, stop_after):
    with pytest.raises(Cancelled):
        export(tmp_path / "m.svg", outlines, size=SIZE, svg_mode="layered", should_stop=StopAfter(stop_after))
    assert os.listdir(tmp_path) == []
    (tmp_path / "m.svg").write_bytes(b"previous export")
    with pytest.raises(Cancelled):
        write_svg_layers(tmp_path / "m.svg", outlines, SIZE, should_stop=StopAfter(stop_after))
    assert os.listdir(tmp_path) == ["m.svg"] and (tmp_path / "m.svg").read_bytes() == b"previous export"


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"size": (0, 4)}, "size"),
        ({"style": "red"}, "style"),
        ({"outlines": np.zeros((F, 2, 2))}, "at least 3 points"),
        ({"outlines": np.full((F, N, 2), np.inf)}, "inf|finite"),
        ({"layout": LAYOUT}, "layout"),
    ],
)
def test_bad_arguments_are_invalid_input(tmp_path, outlines, kwargs, match):
    args = {"outlines": outlines, "size": SIZE, **kwargs}
    with pytest.raises(InvalidInputError, match=match):
        write_svg_layers(tmp_path / "m.svg", **args)
    with pytest.raises(InvalidInputError, match=match):
        export(tmp_path / "m.svg", svg_mode="layered", **args)
    assert os.listdir(tmp_path) == []


def test_an_unknown_svg_mode_names_the_known_ones(tmp_path, outlines):
    with pytest.raises(InvalidInputError, match="svg_mode must be one of 'animated', 'per-frame', 'layered'"):
        export(tmp_path / "m.svg", outlines, size=SIZE, svg_mode="layers")
    assert os.listdir(tmp_path) == []
