"""Tests of shapes_core.export: every format read back, GIF timing/loop/transparency, atomic writes."""

from __future__ import annotations

import json
import os
import xml.etree.ElementTree as ET

import cv2
import numpy as np
import pytest
from PIL import Image

from shapes_core.errors import Cancelled, ExportError, InvalidInputError
from shapes_core.export import (
    export,
    format_for_path,
    gif_durations,
    load_outlines,
    write_gif,
    write_mp4,
    write_svg,
)
from shapes_core.export import stream as stream_module
from shapes_core.render import RenderStyle, render_frame, render_frames

SIZE = (64, 48)
F = 10
SVG = "{http://www.w3.org/2000/svg}"
FILE_TARGETS = ["out.gif", "out.mp4", "out.svg", "out.json", "out.npz"]
ALL_TARGETS = [*FILE_TARGETS, "frames", "out.svg/per-frame"]


@pytest.fixture(scope="module")
def outlines() -> np.ndarray:
    """F distinct closed outlines of 60 points inside a 64 x 48 frame."""
    t = np.linspace(0, 2 * np.pi, 60, endpoint=False)
    frames = []
    for k in range(F):
        r = 13 + 5 * np.cos(3 * t + 0.6 * k)
        frames.append(np.stack([32 + 0.4 * k + r * np.cos(t), 24 + r * np.sin(t)], axis=1))
    return np.stack(frames)


def _target(tmp_path, name):
    """(path, export keyword arguments) for a target name of ALL_TARGETS."""
    if name == "out.svg/per-frame":
        return tmp_path / "out.svg", {"svg_mode": "per-frame"}
    return tmp_path / name, {}


class StopAfter:
    """A should_stop callback that answers True from call ``n + 1`` on."""

    def __init__(self, n):
        self.n = n
        self.calls = 0

    def __call__(self):
        self.calls += 1
        return self.calls > self.n


def gif_frames(path):
    with Image.open(path) as im:
        info = dict(im.info)
        frames, durations = [], []
        for k in range(im.n_frames):
            im.seek(k)
            durations.append(im.info["duration"])
            frames.append(np.asarray(im.convert("RGBA")))
        return im.n_frames, durations, info, np.stack(frames)


# ---------------------------------------------------------------------------------------------- formats
def test_format_for_path(tmp_path):
    assert format_for_path(tmp_path) == "png"
    assert format_for_path(tmp_path / "seq") == "png"
    assert format_for_path(tmp_path / "a.GIF") == "gif"
    assert format_for_path(tmp_path / "a.svg", "per-frame") == "svg-frames"
    assert format_for_path(tmp_path / "a.svg", "layered") == "svg-layers"
    assert format_for_path(tmp_path / "a.lottie") == "lottie"
    with pytest.raises(
        ExportError,
        match=r"unsupported extension '\.bmp'.*\.gif, \.apng, \.webp, \.mp4, \.webm, \.svg, \.lottie, \.json, \.npz",
    ):
        format_for_path(tmp_path / "a.bmp")
    with pytest.raises(InvalidInputError, match="svg_mode"):
        format_for_path(tmp_path / "a.svg", "frames")


def test_bad_extension_and_bad_colour(tmp_path, outlines):
    with pytest.raises(ExportError, match="supported|use"):
        export(tmp_path / "out.avi", outlines, size=SIZE)
    with pytest.raises(InvalidInputError, match="fill must be '#rrggbb'"):
        export(tmp_path / "out.gif", outlines, size=SIZE, style=RenderStyle(fill="blue"))
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"fps": 0}, "fps"),
        ({"loop": -1}, "loop"),
        ({"frames": (5, 5)}, "frames"),
        ({"frames": (0, F + 1)}, "frames"),
        ({"times": np.arange(3)}, "times"),
        ({"size": (0, 4)}, "size"),
    ],
)
def test_export_validates_arguments(tmp_path, outlines, kwargs, match):
    with pytest.raises(InvalidInputError, match=match):
        export(tmp_path / "out.gif", outlines, **{"size": SIZE, **kwargs})
    assert os.listdir(tmp_path) == []


def test_png_sequence(tmp_path, outlines):
    style = RenderStyle(outline="#000000")
    export(tmp_path / "seq", outlines, size=SIZE, style=style)
    names = sorted(os.listdir(tmp_path / "seq"))
    assert names == [f"frame-{k:04d}.png" for k in range(1, F + 1)]
    with Image.open(tmp_path / "seq" / "frame-0004.png") as im:
        assert im.size == SIZE and im.mode == "RGB"
        np.testing.assert_array_equal(np.asarray(im), render_frame(outlines[3], SIZE, style)[..., :3])
    assert os.listdir(tmp_path) == ["seq"]


def test_png_sequence_transparent_is_rgba(tmp_path, outlines):
    export(tmp_path / "seq", outlines, size=SIZE, style=RenderStyle(background=None))
    with Image.open(tmp_path / "seq" / "frame-0001.png") as im:
        assert im.mode == "RGBA" and im.getpixel((0, 0))[3] == 0


def test_png_sequence_into_existing_folder_replaces_only_old_frames(tmp_path, outlines):
    folder = tmp_path / "seq"
    folder.mkdir()
    (folder / "notes.txt").write_text("keep me")
    for k in range(1, 15):
        (folder / f"frame-{k:04d}.png").write_bytes(b"old")
    export(folder, outlines, size=SIZE)
    names = sorted(os.listdir(folder))
    assert names == [f"frame-{k:04d}.png" for k in range(1, F + 1)] + ["notes.txt"]
    assert (folder / "notes.txt").read_text() == "keep me"
    assert (folder / "frame-0001.png").read_bytes()[:4] == b"\x89PNG"


def test_gif_durations_spread_rounding():
    d = gif_durations(24, 24.0)
    assert all(v % 10 == 0 for v in d) and set(d) == {40, 50}
    assert d[:6] == [40, 40, 50, 40, 40, 40]
    assert sum(d) == 1000
    assert gif_durations(7, 30.0) == [30, 40, 30, 30, 40, 30, 30]  # ends at 3, 7, 10, 13, 17, 20, 23 cs
    with pytest.raises(InvalidInputError, match="50"):
        gif_durations(5, 60.0)


@pytest.mark.parametrize("fps", [24.0, 30.0, 12.5])
def test_gif_frames_and_timing(tmp_path, outlines, fps):
    path = export(tmp_path / "out.gif", outlines, size=SIZE, fps=fps)
    n, durations, _, frames = gif_frames(path)
    assert n == F and frames.shape == (F, 48, 64, 4)
    assert durations == gif_durations(F, fps)
    assert abs(sum(durations) - 1000 * F / fps) <= 10


@pytest.mark.parametrize("loop, netscape", [(0, 0), (1, None), (3, 2)])
def test_gif_loop_count(tmp_path, outlines, loop, netscape):
    path = export(tmp_path / "out.gif", outlines, size=SIZE, loop=loop)
    _, _, info, _ = gif_frames(path)
    assert info.get("loop") == netscape


def test_gif_colours_match_render(tmp_path, outlines):
    style = RenderStyle(fill="#e08020", outline="#2040a0", outline_width=2.5, background="#f0f0e0")
    path = write_gif(tmp_path / "out.gif", outlines, SIZE, 24.0, style)
    _, _, _, frames = gif_frames(path)
    ref = render_frames(outlines, SIZE, style)
    diff = np.abs(frames[..., :3].astype(int) - ref[..., :3])
    assert diff.max() <= 4  # adaptive palette, no dithering noise
    flat = np.all(ref[..., :3] == [0xE0, 0x80, 0x20], axis=-1)
    assert flat.sum() > 1000 and np.all(frames[flat][:, :3] == [0xE0, 0x80, 0x20])


def test_gif_transparency(tmp_path, outlines):
    style = RenderStyle(fill="#3060c0", background=None)
    path = export(tmp_path / "out.gif", outlines, size=SIZE, style=style)
    n, _, info, frames = gif_frames(path)
    assert n == F and "transparency" in info
    ref = render_frames(outlines, SIZE, style)
    assert np.all(frames[:, 0, 0, 3] == 0)
    np.testing.assert_array_equal(frames[..., 3] == 255, ref[..., 3] >= 128)
    np.testing.assert_array_equal(frames[:, 24, 32], np.tile([0x30, 0x60, 0xC0, 255], (F, 1)))
    with Image.open(path) as im:
        assert im.disposal_method == 2


def test_mp4_frames_and_size(tmp_path, outlines):
    style = RenderStyle(fill="#ff0000")
    path = export(tmp_path / "out.mp4", outlines, size=SIZE, fps=24.0, style=style)
    cap = cv2.VideoCapture(str(path))
    frames = []
    while True:
        ok, frame = cap.read()
        if not ok:
            break
        frames.append(frame)
    assert int(cap.get(cv2.CAP_PROP_FRAME_COUNT)) == F
    cap.release()
    assert len(frames) == F and frames[0].shape == (48, 64, 3)
    bgr = frames[0][24, 32].astype(int)
    assert np.all(np.abs(bgr - [0, 0, 255]) <= 20)  # lossy codec: red in the middle
    assert np.all(np.abs(frames[0][2, 2].astype(int) - 255) <= 20)  # white background


def test_mp4_odd_size_padded_even_and_transparent_on_white(tmp_path, outlines):
    path = write_mp4(tmp_path / "odd.mp4", outlines, (65, 49), 24.0, RenderStyle(background=None))
    assert path == tmp_path / "odd.mp4"
    same = export(tmp_path / "same.mp4", outlines, size=(65, 49), style=RenderStyle(background=None))
    assert same.read_bytes() == path.read_bytes()  # the public writer is the one export() uses
    cap = cv2.VideoCapture(str(path))
    ok, frame = cap.read()
    cap.release()
    assert ok and frame.shape == (50, 66, 3)
    assert np.all(frame[1, 1] >= 235)


def _animate(path):
    root = ET.parse(path).getroot()
    assert root.tag == f"{SVG}svg"
    shape = root.find(f"{SVG}path")
    return root, shape, shape.find(f"{SVG}animate")


def test_svg_animated_linear(tmp_path, outlines):
    style = RenderStyle(fill=(255, 0, 0, 128), outline="#000000", outline_width=1.5)
    path = export(tmp_path / "out.svg", outlines, size=SIZE, fps=20.0, style=style, loop=2)
    root, shape, anim = _animate(path)
    assert root.get("width") == "64" and root.get("height") == "48"
    assert root.find(f"{SVG}rect").get("fill") == "#ffffff"
    assert shape.get("fill") == "#ff0000" and float(shape.get("fill-opacity")) == pytest.approx(128 / 255, 1e-3)
    assert shape.get("stroke") == "#000000" and shape.get("stroke-width") == "1.5"
    values = anim.get("values").split(";")
    key_times = [float(v) for v in anim.get("keyTimes").split(";")]
    assert len(values) == F + 1 and values[-1] == values[-2]  # last frame held for 1/fps
    assert len(key_times) == F + 1 and key_times[0] == 0 and key_times[-1] == 1
    assert np.all(np.diff(key_times) > 0)
    assert {v.count("L") for v in values} == {outlines.shape[1] - 1}  # same point count: browsers interpolate
    assert anim.get("attributeName") == "d" and anim.get("calcMode") == "linear"
    assert float(anim.get("dur").rstrip("s")) == pytest.approx(F / 20.0, rel=1e-5)
    assert anim.get("repeatCount") == "2"
    first = np.array([p.split(",") for p in values[0].strip("MZ ").replace("L", "").split()], dtype=float)
    np.testing.assert_allclose(first, outlines[0], atol=0.005)


def test_svg_discrete_transparent_forever(tmp_path, outlines):
    path = write_svg(tmp_path / "out.svg", outlines, SIZE, 24.0, RenderStyle(background=None), 0, "discrete")
    root, _, anim = _animate(path)
    assert root.find(f"{SVG}rect") is None
    assert len(anim.get("values").split(";")) == F and len(anim.get("keyTimes").split(";")) == F
    assert anim.get("repeatCount") == "indefinite" and anim.get("calcMode") == "discrete"


def test_svg_per_frame(tmp_path, outlines):
    written = export(tmp_path / "morph.svg", outlines, size=SIZE, svg_mode="per-frame")
    assert written == tmp_path / "morph"
    names = sorted(os.listdir(written))
    assert names == [f"frame-{k:04d}.svg" for k in range(1, F + 1)]
    root = ET.parse(written / "frame-0003.svg").getroot()
    d = root.find(f"{SVG}path").get("d")
    assert d.count("L") == outlines.shape[1] - 1 and root.find(f"{SVG}path/{SVG}animate") is None


def test_json_round_trip(tmp_path, outlines):
    times = np.linspace(0.0, 2.0, F) ** 2
    path = export(tmp_path / "out.json", outlines, size=SIZE, fps=12.0, times=times)
    doc = json.loads(path.read_text())
    assert doc["format"] == "shapemorph-outlines" and doc["version"] == 1
    assert doc["fps"] == 12.0 and doc["size"] == [64, 48] and doc["times"] == times.tolist()
    np.testing.assert_array_equal(np.array(doc["frames"]), outlines)
    back = load_outlines(path)
    np.testing.assert_array_equal(back["outlines"], outlines)
    np.testing.assert_array_equal(back["times"], times)


def test_npz_round_trip(tmp_path, outlines):
    path = export(tmp_path / "out.npz", outlines, size=SIZE, fps=30.0)
    with np.load(path) as data:
        np.testing.assert_array_equal(data["outlines"], outlines)
        np.testing.assert_array_equal(data["times"], np.arange(F) / 30.0)
        assert float(data["fps"]) == 30.0 and data["size"].tolist() == [64, 48]
    assert load_outlines(path)["size"] == SIZE


def test_load_outlines_rejects_other_json(tmp_path):
    (tmp_path / "x.json").write_text('{"format": "other"}')
    with pytest.raises(ExportError, match="not a shapemorph-outlines file"):
        load_outlines(tmp_path / "x.json")


@pytest.mark.parametrize(
    "change, match",
    [({"times": [0.0, 1.0]}, "times must be"), ({"fps": -1}, "fps must be"), ({"fps": 0}, "fps must be")],
)
def test_load_outlines_rejects_inconsistent_times_and_fps(tmp_path, outlines, change, match):
    path = export(tmp_path / "out.json", outlines, size=SIZE)
    doc = json.loads(path.read_text())
    doc.update(change)
    path.write_text(json.dumps(doc))
    with pytest.raises(ExportError, match=match):
        load_outlines(path)


def test_ping_pong_and_frame_range(tmp_path, outlines):
    times = np.arange(F, dtype=float)
    export(tmp_path / "pp.npz", outlines, size=SIZE, times=times, ping_pong=True)
    back = load_outlines(tmp_path / "pp.npz")
    assert back["outlines"].shape[0] == 2 * F - 2
    np.testing.assert_array_equal(back["times"], [*range(F), *range(F - 2, 0, -1)])
    np.testing.assert_array_equal(back["outlines"][F], outlines[F - 2])
    export(tmp_path / "part.gif", outlines, size=SIZE, frames=(2, 7), ping_pong=True)
    n, _, _, frames = gif_frames(tmp_path / "part.gif")
    assert n == 8  # 2 3 4 5 6 5 4 3
    np.testing.assert_array_equal(frames[5], frames[3])


@pytest.mark.parametrize("name", ALL_TARGETS)
def test_progress_reaches_one(tmp_path, outlines, name):
    path, kwargs = _target(tmp_path, name)
    seen = []
    export(path, outlines, size=SIZE, progress=seen.append, **kwargs)
    assert seen and seen[-1] == 1.0 and np.all(np.diff(seen) >= 0) and 0 <= seen[0]


# ---------------------------------------------------------------------------------------------- atomicity
@pytest.mark.parametrize("name", ALL_TARGETS)
def test_cancel_leaves_nothing(tmp_path, outlines, name):
    path, kwargs = _target(tmp_path, name)
    stop = StopAfter(1 if name == "out.npz" else 3)
    with pytest.raises(Cancelled):
        export(path, outlines, size=SIZE, should_stop=stop, **kwargs)
    assert stop.calls == stop.n + 1
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize("name", FILE_TARGETS)
def test_cancel_keeps_existing_file(tmp_path, outlines, name):
    path = tmp_path / name
    path.write_bytes(b"previous export")
    with pytest.raises(Cancelled):
        export(path, outlines, size=SIZE, should_stop=StopAfter(1))
    assert path.read_bytes() == b"previous export"
    assert os.listdir(tmp_path) == [name]


def test_cancel_keeps_existing_png_sequence(tmp_path, outlines):
    folder = tmp_path / "seq"
    export(folder, outlines[:3], size=SIZE)
    before = {p.name: p.read_bytes() for p in folder.iterdir()}
    with pytest.raises(Cancelled):
        export(folder, outlines, size=SIZE, should_stop=StopAfter(4))
    assert {p.name: p.read_bytes() for p in folder.iterdir()} == before
    assert os.listdir(tmp_path) == ["seq"]


def _disk_full(*args, **kwargs):
    raise OSError(28, "No space left on device")


def _fail_after_two_frames(monkeypatch):
    real = stream_module.FrameOutlines.iter

    def failing(*args, **kwargs):
        for k, outline in enumerate(real(*args, **kwargs)):
            if k == 2:
                _disk_full()
            yield outline

    monkeypatch.setattr(stream_module.FrameOutlines, "iter", failing)  # where every writer reads its frames


@pytest.mark.parametrize("name", ALL_TARGETS)
def test_failed_export_keeps_existing_target(tmp_path, outlines, monkeypatch, name):
    path, kwargs = _target(tmp_path, name)
    if name == "frames":
        path.mkdir()
        (path / "frame-0001.png").write_bytes(b"old frame")
        existing = path / "frame-0001.png"
    elif name == "out.svg/per-frame":
        (tmp_path / "out").mkdir()
        existing = tmp_path / "out" / "frame-0001.svg"
        existing.write_bytes(b"old frame")
    else:
        path.write_bytes(b"previous export")
        existing = path
    before_listing = sorted(os.listdir(tmp_path))
    _fail_after_two_frames(monkeypatch)  # the disk fills up with two frames written
    with pytest.raises(ExportError, match=r"cannot write .*No space left on device") as info:
        export(path, outlines, size=SIZE, **kwargs)
    assert str(tmp_path) in str(info.value)
    assert existing.read_bytes() in (b"previous export", b"old frame")
    assert sorted(os.listdir(tmp_path)) == before_listing  # no temporary file or folder left
    if existing.parent != tmp_path:  # the existing sequence folder holds no temporary either
        assert os.listdir(existing.parent) == [existing.name]


def test_unwritable_folder_is_export_error(tmp_path, outlines):
    target = tmp_path / "missing" / "out.gif"
    with pytest.raises(ExportError, match=r"cannot write .*missing.*out\.gif"):
        export(target, outlines, size=SIZE)
    with pytest.raises(ExportError, match="missing"):
        export(tmp_path / "missing" / "deeper" / "seq", outlines, size=SIZE)
    assert os.listdir(tmp_path) == []


def test_file_format_onto_folder_is_export_error(tmp_path, outlines):
    (tmp_path / "x.gif").mkdir()
    with pytest.raises(ExportError, match="is a folder"):
        write_gif(tmp_path / "x.gif", outlines, SIZE)
    assert os.listdir(tmp_path) == ["x.gif"] and os.listdir(tmp_path / "x.gif") == []
