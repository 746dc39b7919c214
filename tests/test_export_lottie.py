"""Tests of the Lottie export (shapes_core.export.lottie): the dotLottie archive read back, and loaded and rendered by
the python-lottie package."""

from __future__ import annotations

import json
import os
import re
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest
from lottie import objects
from lottie.importers.dot_lottie import import_dotlottie
from lottie.parsers.svg.builder import to_svg

from shapes_core.boundary_layout import BoundaryLayout
from shapes_core.errors import Cancelled, ExportError, InvalidInputError
from shapes_core.export import FrameOutlines, export, write_lottie
from shapes_core.export import stream as stream_module
from shapes_core.render import RenderStyle
from tests.test_export import StopAfter

SIZE = (64, 48)
F = 7
N = 24
SVG = "{http://www.w3.org/2000/svg}"
SQUARE = np.array([[10, 8], [40, 8], [40, 38], [10, 38]], float)
HOLE = np.array([[20, 18], [20, 28], [30, 28], [30, 18]], float)  # the other way round
LAYOUT = BoundaryLayout((4, 4), ("outer", "hole"), (None, 0))


@pytest.fixture(scope="module")
def outlines() -> np.ndarray:
    """F distinct outlines of N points with coordinates of more digits than are written (and one negative)."""
    t = np.linspace(0, 2 * np.pi, N, endpoint=False)
    frames = []
    for k in range(F):
        r = 13 + 5 * np.cos(3 * t + 0.7 * k)
        frames.append(np.stack([30 + 0.37 * k + r * np.cos(t), 22 + r * np.sin(t)], axis=1))
    out = np.stack(frames)
    out[3, 5] = [-1.23456, 0.004999]
    return out


def _artwork(n: int = 4) -> np.ndarray:
    """A square with a square hole, the hole moving right a pixel a frame."""
    return np.stack([np.concatenate([SQUARE, HOLE + [k, 0.5 * k]]) for k in range(n)])


def _read(path):
    """(manifest, animation) of a dotLottie file."""
    with zipfile.ZipFile(path) as archive:
        manifest = json.loads(archive.read("manifest.json"))
        animation = json.loads(archive.read(f"animations/{manifest['animations'][0]['id']}.json"))
    return manifest, animation


def _items(animation):
    """The items of the shape layer's one group."""
    (group,) = animation["layers"][0]["shapes"]
    assert group["ty"] == "gr"
    return group["it"]


def _written(x: np.ndarray) -> np.ndarray:
    """Coordinates as written, to 1/100 pixel."""
    return np.vectorize(lambda v: float(f"{v:.2f}"))(x)


# ---------------------------------------------------------------------------------------------- the archive
@pytest.mark.parametrize("loop, looped", [(0, True), (1, False), (3, False)])
def test_the_archive_is_a_manifest_and_the_animation_it_lists(tmp_path, outlines, loop, looped):
    path = write_lottie(tmp_path / "m.lottie", outlines, SIZE, loop=loop)
    with zipfile.ZipFile(path) as archive:
        assert archive.testzip() is None
        names = archive.namelist()
        assert all(info.compress_type == zipfile.ZIP_DEFLATED for info in archive.infolist())
    manifest, _ = _read(path)
    assert manifest["version"] == "1" and manifest["generator"] == "shapemorph"
    (entry,) = manifest["animations"]
    assert names == ["manifest.json", f"animations/{entry['id']}.json"]
    assert entry["loop"] is looped and entry["autoplay"] is True and entry["speed"] == 1


@pytest.mark.parametrize("fps", [24.0, 12.5])
def test_frame_rate_duration_and_size(tmp_path, outlines, fps):
    _, animation = _read(write_lottie(tmp_path / "m.lottie", outlines, SIZE, fps=fps))
    assert animation["v"] == "5.7.0" and animation["fr"] == fps
    assert (animation["ip"], animation["op"], animation["w"], animation["h"]) == (0, F, *SIZE)
    assert all((layer["ip"], layer["op"], layer["st"]) == (0, F, 0) for layer in animation["layers"])
    assert animation["layers"][0]["ty"] == 4


def test_every_keyframe_is_its_frame_to_the_precision_written(tmp_path, outlines):
    _, animation = _read(write_lottie(tmp_path / "m.lottie", outlines, SIZE))
    (path,) = [item for item in _items(animation) if item["ty"] == "sh"]
    keyframes = path["ks"]["k"]
    assert path["ks"]["a"] == 1 and len(keyframes) == F
    for k, keyframe in enumerate(keyframes):
        assert keyframe["t"] == k and keyframe["h"] == 1  # hold: frame k from k / fps to (k + 1) / fps
        (shape,) = keyframe["s"]
        assert shape["c"] is True
        vertices = np.asarray(shape["v"], float)
        np.testing.assert_array_equal(vertices, _written(outlines[k]))
        assert np.abs(vertices - outlines[k]).max() <= 0.005 + 1e-9
        assert np.asarray(shape["i"]).shape == np.asarray(shape["o"]).shape == (N, 2)
        assert not np.any(shape["i"]) and not np.any(shape["o"])  # a polygon: no tangents


@pytest.mark.parametrize("rule, lottie_rule", [("non-zero", 1), ("even-odd", 2)])
def test_fill_colour_opacity_and_rule(tmp_path, outlines, rule, lottie_rule):
    style = RenderStyle(fill=(255, 51, 0, 128), fill_rule=rule)
    _, animation = _read(write_lottie(tmp_path / "m.lottie", outlines, SIZE, style=style))
    items = _items(animation)
    assert [item["ty"] for item in items] == ["sh", "fl", "tr"]  # no outline: no stroke
    fill = items[1]
    assert fill["c"]["k"] == pytest.approx([1.0, 0.2, 0.0, 1.0])
    assert fill["o"]["k"] == pytest.approx(100 * 128 / 255, abs=1e-3)
    assert fill["r"] == lottie_rule


def test_an_outline_is_a_stroke_above_the_fill(tmp_path, outlines):
    style = RenderStyle(outline="#00ff0080", outline_width=3.5)
    _, animation = _read(write_lottie(tmp_path / "m.lottie", outlines, SIZE, style=style))
    items = _items(animation)
    assert [item["ty"] for item in items] == ["sh", "st", "fl", "tr"]  # the first item is drawn on top
    stroke = items[1]
    assert stroke["c"]["k"] == pytest.approx([0.0, 1.0, 0.0, 1.0])
    assert stroke["o"]["k"] == pytest.approx(100 * 128 / 255, abs=1e-3)
    assert stroke["w"]["k"] == 3.5
    _, plain = _read(
        write_lottie(tmp_path / "z.lottie", outlines, SIZE, style=RenderStyle(outline="#000000", outline_width=0))
    )
    assert "st" not in [item["ty"] for item in _items(plain)]  # no width, no stroke (as in the SVG exports)


@pytest.mark.parametrize(
    "background, opacity", [("#336699", 100.0), ((51, 102, 153, 128), 100 * 128 / 255)], ids=["opaque", "translucent"]
)
def test_a_background_is_a_solid_layer_under_the_shapes(tmp_path, outlines, background, opacity):
    style = RenderStyle(background=background)
    _, animation = _read(write_lottie(tmp_path / "m.lottie", outlines, SIZE, style=style))
    shapes, solid = animation["layers"]  # the first layer is drawn on top
    assert shapes["ty"] == 4 and solid["ty"] == 1
    assert solid["sc"] == "#336699" and (solid["sw"], solid["sh"]) == SIZE
    assert solid["ks"]["o"]["k"] == pytest.approx(opacity, abs=1e-3)


def test_a_transparent_background_is_no_layer(tmp_path, outlines):
    _, animation = _read(write_lottie(tmp_path / "m.lottie", outlines, SIZE, style=RenderStyle(background=None)))
    assert [layer["ty"] for layer in animation["layers"]] == [4]


def test_several_boundaries_are_several_paths_of_one_group(tmp_path):
    frames = _artwork()
    _, animation = _read(write_lottie(tmp_path / "m.lottie", frames, SIZE, layout=LAYOUT))
    paths = [item for item in _items(animation) if item["ty"] == "sh"]
    assert len(paths) == LAYOUT.n_boundaries
    for k, frame in enumerate(frames):
        for path, boundary in zip(paths, LAYOUT.split(frame)):
            keyframe = path["ks"]["k"][k]
            assert keyframe["t"] == k
            np.testing.assert_array_equal(keyframe["s"][0]["v"], boundary)


def test_the_array_and_the_chunks_give_the_same_bytes(tmp_path):
    frames = _artwork(5)
    stream = FrameOutlines(5, 8, lambda lo, hi: frames[lo:hi].copy(), chunk=2, layout=LAYOUT)
    a = write_lottie(tmp_path / "a.lottie", frames, SIZE, layout=LAYOUT)
    b = export(tmp_path / "b.lottie", stream, size=SIZE)
    assert a.read_bytes() == b.read_bytes()


# ---------------------------------------------------------------------------------------------- export()
@pytest.mark.parametrize("artwork", [False, True], ids=["one outline", "layout"])
def test_export_picks_lottie_from_the_extension(tmp_path, outlines, artwork):
    frames, layout = (_artwork(), LAYOUT) if artwork else (outlines, None)
    kwargs = {"fps": 10.0, "loop": 2, "style": RenderStyle(fill_rule="even-odd"), "layout": layout}
    out = export(tmp_path / "x.lottie", frames, size=SIZE, **kwargs)
    assert out == tmp_path / "x.lottie"
    direct = write_lottie(tmp_path / "y.lottie", frames, SIZE, **kwargs)
    assert out.read_bytes() == direct.read_bytes()
    ranged = export(tmp_path / "r.lottie", frames, size=SIZE, frames=(1, 3), ping_pong=True, layout=layout)
    _, animation = _read(ranged)
    assert animation["op"] == 2


def test_progress_rises_to_one(tmp_path, outlines):
    seen: list[float] = []
    write_lottie(tmp_path / "m.lottie", outlines, SIZE, progress=seen.append)
    assert seen == sorted(seen) and seen[-1] == 1.0 and len(seen) >= F


@pytest.mark.parametrize("stop_after", [0, 1, 3, F])  # F: the poll before the commit
def test_cancel_leaves_nothing(tmp_path, outlines, stop_after):
    stop = StopAfter(stop_after)
    with pytest.raises(Cancelled):
        export(tmp_path / "m.lottie", outlines, size=SIZE, should_stop=stop)
    assert os.listdir(tmp_path) == []  # nor the archive's temporary, nor the keyframes spooled
    (tmp_path / "m.lottie").write_bytes(b"previous export")
    with pytest.raises(Cancelled):
        write_lottie(tmp_path / "m.lottie", outlines, SIZE, should_stop=StopAfter(stop_after))
    assert os.listdir(tmp_path) == ["m.lottie"] and (tmp_path / "m.lottie").read_bytes() == b"previous export"


def test_a_failed_write_keeps_the_existing_file(tmp_path, outlines, monkeypatch):
    target = tmp_path / "m.lottie"
    target.write_bytes(b"previous export")
    real = stream_module.FrameOutlines.iter

    def failing(*args, **kwargs):
        for k, outline in enumerate(real(*args, **kwargs)):
            if k == 2:
                raise OSError(28, "No space left on device")
            yield outline

    monkeypatch.setattr(stream_module.FrameOutlines, "iter", failing)
    with pytest.raises(ExportError, match=r"cannot write .*m\.lottie.*No space left on device"):
        export(target, outlines, size=SIZE)
    assert os.listdir(tmp_path) == ["m.lottie"] and target.read_bytes() == b"previous export"


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"fps": 0}, "fps"),
        ({"fps": float("nan")}, "fps"),
        ({"loop": -1}, "loop"),
        ({"size": (0, 4)}, "size"),
        ({"style": "red"}, "style"),
        ({"outlines": np.zeros((F, 2, 2))}, "at least 3 points"),
        ({"outlines": np.full((F, N, 2), np.nan)}, "NaN"),
        ({"layout": LAYOUT}, "layout"),
    ],
)
def test_bad_arguments_are_invalid_input(tmp_path, outlines, kwargs, match):
    args = {"outlines": outlines, "size": SIZE, **kwargs}
    with pytest.raises(InvalidInputError, match=match):
        write_lottie(tmp_path / "m.lottie", **args)
    with pytest.raises(InvalidInputError, match=match):
        export(tmp_path / "m.lottie", **args)
    assert os.listdir(tmp_path) == []


# ---------------------------------------------------------------------------------------------- python-lottie
def _rendered_paths(animation: objects.Animation, time: float) -> list[ET.Element]:
    """The ``<path>`` elements of python-lottie's SVG of ``animation`` at frame ``time``."""
    return [e for e in to_svg(animation, time).getroot().iter() if e.tag in ("path", f"{SVG}path")]


def _subpaths(d: str) -> list[np.ndarray]:
    """The vertices of each subpath of python-lottie's path data (``M v0 C h h v1 ... C h h v0 Z``)."""
    out = []
    for sub in d.split("M")[1:]:
        points = np.asarray(re.findall(r"-?\d+(?:\.\d+)?(?:e-?\d+)?", sub), float).reshape(-1, 2)
        np.testing.assert_array_equal(points[-1], points[0])  # closed: back to the first vertex
        out.append(points[:-1:3])
    return out


def test_python_lottie_loads_the_layers_and_the_keyframes(tmp_path, outlines):
    path = write_lottie(tmp_path / "m.lottie", outlines, SIZE, fps=12.0, style=RenderStyle(outline="#000000"))
    animation = import_dotlottie(str(path))
    assert isinstance(animation, objects.Animation)
    assert (animation.frame_rate, animation.in_point, animation.out_point) == (12.0, 0, F)
    assert (animation.width, animation.height) == SIZE
    shapes, solid = animation.layers
    assert isinstance(shapes, objects.ShapeLayer) and isinstance(solid, objects.SolidColorLayer)
    (group,) = shapes.shapes
    assert [type(item) for item in group.shapes] == [objects.Path, objects.Stroke, objects.Fill, objects.TransformShape]
    keyframes = group.shapes[0].shape.keyframes
    assert len(keyframes) == F and all(kf.hold for kf in keyframes)
    for k, keyframe in enumerate(keyframes):
        bezier = keyframe.start  # python-lottie reads the one path of the keyframe's "s"
        assert keyframe.time == k
        vertices = np.asarray([v.components for v in bezier.vertices])
        np.testing.assert_array_equal(vertices, _written(outlines[k]))
        assert bezier.closed


def test_python_lottie_renders_a_middle_frame_as_the_outline(tmp_path, outlines):
    style = RenderStyle(fill="#ff8000", fill_rule="even-odd", background=None)
    animation = import_dotlottie(str(write_lottie(tmp_path / "m.lottie", outlines, SIZE, style=style)))
    for k in (F // 2, F - 1):  # the middle one has a coordinate < 0
        (path,) = _rendered_paths(animation, k + 0.5)  # hold: frame k all the way to k + 1
        (vertices,) = _subpaths(path.get("d"))
        np.testing.assert_array_equal(vertices, _written(outlines[k]))
        assert np.abs(vertices - outlines[k]).max() <= 0.005 + 1e-9
        assert "fill:rgb(255, 128, 0)" in path.get("style") and "fill-rule:evenodd" in path.get("style")


def test_python_lottie_renders_the_boundaries_as_one_path_of_subpaths(tmp_path):
    frames = _artwork()
    path = write_lottie(tmp_path / "m.lottie", frames, SIZE, layout=LAYOUT, style=RenderStyle(fill_rule="even-odd"))
    animation = import_dotlottie(str(path))
    for k in range(len(frames)):
        (rendered,) = _rendered_paths(animation, k + 0.5)
        subpaths = _subpaths(rendered.get("d"))
        assert len(subpaths) == LAYOUT.n_boundaries
        for got, boundary in zip(subpaths, LAYOUT.split(frames[k])):
            np.testing.assert_array_equal(got, boundary)
