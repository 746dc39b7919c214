"""Resource limits and hostile inputs (issue 12): non-regular files, exotic decoders, oversized or deeply nested
project files, too many keyframes, an output folder named like a file, identical keyframes; and property-based
fuzzing of the image and project loaders (arbitrary bytes and JSON, huge integers, and symlink loops, dangling
links and names too long as paths raise only the project's own errors)."""

from __future__ import annotations

import io
import json
import os
import time

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from PIL import Image

from app.cli import SAMPLE_DIR, main
from shapes_core.contours import load_image
from shapes_core.errors import ContourError, ProjectFileError
from shapes_core.limits import DEFAULT_LIMITS, IMAGE_FORMATS
from shapes_core.morph import Keyframe, Morph
from shapes_core.project import load_project
from shapes_core.sample_shapes import SAMPLE_SHAPES
from shapes_core.settings import MorphSettings

RABBIT, HEART = SAMPLE_DIR / "rabbit.png", SAMPLE_DIR / "heart.png"


@pytest.fixture
def fifo(tmp_path):
    path = tmp_path / "pipe.png"
    os.mkfifo(path)
    return path


def test_a_fifo_is_refused_at_once_as_an_image_and_as_a_project(fifo):
    started = time.monotonic()
    with pytest.raises(ContourError, match="pipe, socket or device"):
        load_image(fifo)
    with pytest.raises(ProjectFileError, match="pipe, socket or device"):
        load_project(fifo)
    assert time.monotonic() - started < 5  # nothing waited for a writer


def test_dev_zero_is_not_read_into_memory():
    with pytest.raises(ProjectFileError, match="pipe, socket or device"):
        load_project("/dev/zero")
    with pytest.raises(ContourError, match="pipe, socket or device"):
        load_image("/dev/zero")


def test_the_cli_refuses_a_fifo_keyframe_in_one_line(fifo, tmp_path, capsys):
    assert main(["batch", str(fifo), str(HEART), "-o", str(tmp_path / "m.npz")]) == 1
    err = capsys.readouterr().err
    assert "pipe, socket or device" in err and "Traceback" not in err


@pytest.mark.parametrize("magic", [b"\x00\x00\x00\x0cjP  \r\n\x87\n", b"\xff\x4f\xff\x51", b"DDS |\x00\x00\x00"])
def test_formats_outside_the_readme_list_are_refused_by_content(tmp_path, magic):
    """JPEG 2000 (both signatures) and DDS are never handed to their decoders, whatever the file's name."""
    path = tmp_path / "innocent.png"
    path.write_bytes(magic + bytes(2048))
    with pytest.raises(ContourError, match="not an image file shapemorph can read"):
        load_image(path)


@pytest.mark.parametrize("fmt", IMAGE_FORMATS)
def test_every_listed_format_still_loads(tmp_path, fmt):
    path = tmp_path / f"k.{fmt.lower()}"
    Image.open(HEART).convert("RGB").save(path, format=fmt)
    assert load_image(path).shape[:2] == (400, 400)


def test_a_deeply_nested_project_is_one_error(tmp_path):
    path = tmp_path / "deep.json"
    path.write_text("[" * 200_000 + "]" * 200_000)
    with pytest.raises(ProjectFileError, match="nested too deeply"):
        load_project(path)


def test_an_oversized_project_file_is_refused_without_reading_it_all(tmp_path):
    path = tmp_path / "big.json"
    with open(path, "wb") as fh:
        fh.truncate(DEFAULT_LIMITS.project_bytes + 1)
    with pytest.raises(ProjectFileError, match=r"larger than a project file may be \(4,194,304 bytes, 4 MiB\)"):
        load_project(path)


def test_too_many_keyframes_are_refused_up_front(tmp_path, capsys):
    n = DEFAULT_LIMITS.keyframes + 1
    path = tmp_path / "many.json"
    path.write_text(json.dumps({"format": "shapemorph-project", "version": 1, "keyframes": [{"image": "k.png"}] * n}))
    with pytest.raises(ProjectFileError, match=f"has {n} keyframes; a morph may have at most"):
        load_project(path)
    assert main(["batch", *[str(HEART)] * n, "-o", str(tmp_path / "m.npz")]) == 2
    assert "at most 1000" in capsys.readouterr().err


def test_an_existing_folder_named_like_a_file_is_not_filled_with_frames(tmp_path, capsys):
    target = tmp_path / "out.gif"
    target.mkdir()
    assert main(["batch", str(RABBIT), str(HEART), "-o", str(target), "--frames", "3"]) == 1
    assert "existing folder" in capsys.readouterr().err
    assert list(target.iterdir()) == []


def test_identical_keyframes_with_distance_timing_split_the_time_evenly(recwarn):
    xy = SAMPLE_SHAPES["heart"]()
    m = Morph([Keyframe(xy), Keyframe(xy), Keyframe(xy)], MorphSettings(timing="distance"))
    np.testing.assert_array_equal(m.times, [0.0, 1.0, 2.0])
    assert np.all(np.isfinite(m.outlines(m.frame_times(5))))
    # one pair identical, one not: the identical pair still gets a short, positive duration
    m2 = Morph([Keyframe(xy), Keyframe(xy), Keyframe(SAMPLE_SHAPES["rabbit"]())], MorphSettings(timing="distance"))
    assert 0 < m2.times[1] - m2.times[0] < 0.1 * (m2.times[2] - m2.times[1])
    assert not [w for w in recwarn if issubclass(w.category, RuntimeWarning)]


# ------------------------------------------------------------------ fuzzing (time-boxed)
def _no_new_files(folder, before):
    assert sorted(os.listdir(folder)) == before


@settings(max_examples=150, deadline=2000, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    data=st.one_of(
        st.binary(max_size=4096),
        st.sampled_from(
            [b"\x89PNG\r\n\x1a\n", b"GIF89a", b"BM", b"II*\x00", b"RIFF\x00\x00\x00\x00WEBP", b"\xff\xd8\xff"]
        ).flatmap(lambda head: st.binary(max_size=2048).map(lambda tail: head + tail)),
    )
)
def test_arbitrary_bytes_as_an_image_raise_only_contour_errors(tmp_path, data):
    path = tmp_path / "fuzz.img"
    path.write_bytes(data)
    before = sorted(os.listdir(tmp_path))
    try:
        load_image(path)
    except ContourError:
        pass
    _no_new_files(tmp_path, before)


JSON = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats(allow_nan=False) | st.text(max_size=20),
    lambda inner: st.lists(inner, max_size=5) | st.dictionaries(st.text(max_size=12), inner, max_size=5),
    max_leaves=30,
)
KEYS = [
    "format",
    "version",
    "keyframes",
    "settings",
    "output",
    "image",
    "time",
    "extraction",
    "frames",
    "fps",
    "size",
    "fill",
    "smoothing",
    "threshold",
    "n_samples",
    "pose",
    "timing",
    "mirror",
    "gif_loop",
]


@st.composite
def projects(draw):
    """Project-shaped JSON: the right header most of the time, fields drawn from the real names."""
    data = {
        "format": draw(st.sampled_from(["shapemorph-project", "x", None])),
        "version": draw(st.sampled_from([1, 0, 2, "1", None])),
    }
    for key in draw(st.lists(st.sampled_from(KEYS), max_size=6)):
        data[key] = draw(st.dictionaries(st.sampled_from(KEYS), JSON, max_size=4) | JSON)
    return data


@settings(max_examples=300, deadline=2000, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=projects() | JSON)
def test_arbitrary_json_as_a_project_raises_only_project_errors(tmp_path, data):
    path = tmp_path / "fuzz.json"
    path.write_text(json.dumps(data))
    before = sorted(os.listdir(tmp_path))
    try:
        load_project(path)
    except ProjectFileError:
        pass
    _no_new_files(tmp_path, before)


@settings(max_examples=100, deadline=2000, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(text=st.text(max_size=300))
def test_arbitrary_text_as_a_project_raises_only_project_errors(tmp_path, text):
    path = tmp_path / "fuzz.json"
    path.write_bytes(text.encode("utf-8", "surrogatepass"))
    try:
        load_project(path)
    except ProjectFileError:
        pass


#: a JSON number of this many digits or more is beyond Python's int-from-text limit (4,300 digits)
HUGE = st.integers(4290, 6000).map(lambda digits: "9" * digits) | st.integers(4290, 6000).map(lambda d: "-1" + "0" * d)


@settings(max_examples=60, deadline=4000, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=projects(), key=st.sampled_from(KEYS), number=HUGE)
def test_a_project_with_a_huge_integer_anywhere_raises_only_project_errors(tmp_path, data, key, number):
    data = dict(data)
    if isinstance(data.get(key), dict):
        data[key] = {**data[key], "time": "@HUGE@"}
    else:
        data[key] = "@HUGE@"
    path = tmp_path / "fuzz.json"
    path.write_text(json.dumps(data).replace('"@HUGE@"', number))  # json.dumps cannot write such a number
    try:
        load_project(path)
    except ProjectFileError:
        pass


def _path_of_kind(folder, kind: str, content: bytes):
    """A path to ``content`` (or to nothing) the way a hostile user names it."""
    real = folder / "real.bin"
    real.write_bytes(content)
    limit = os.pathconf(folder, "PC_NAME_MAX")
    if kind == "loop":
        (folder / "loop").symlink_to("loop")
        return folder / "loop"
    if kind == "loop-pair":
        (folder / "a").symlink_to("b")
        (folder / "b").symlink_to("a")
        return folder / "a"
    if kind == "through-loop":
        (folder / "loop").symlink_to("loop")
        return folder / "loop" / "x.png"
    if kind == "dangling":
        (folder / "dangling").symlink_to("nowhere.png")
        return folder / "dangling"
    if kind == "chain":
        (folder / "l1").symlink_to("real.bin")
        (folder / "l2").symlink_to("l1")
        return folder / "l2"
    if kind == "to-folder":
        (folder / "sub").mkdir()
        (folder / "to-folder").symlink_to("sub")
        return folder / "to-folder"
    if kind == "name-too-long":
        return folder / ("n" * (limit + 1))
    if kind == "folder-name-too-long":
        return folder / ("d" * (limit + 1)) / "x.png"
    if kind == "path-too-long":
        return folder.joinpath(*["p" * 200] * 25, "x.png")
    if kind == "longest-name":
        longest = folder / ("m" * limit)
        os.symlink("real.bin", longest)
        return longest
    return real


PATH_KINDS = [
    "plain",
    "loop",
    "loop-pair",
    "through-loop",
    "dangling",
    "chain",
    "to-folder",
    "name-too-long",
    "folder-name-too-long",
    "path-too-long",
    "longest-name",
]
CONTENTS = st.sampled_from([b"", b"\x89PNG\r\n\x1a\n", RABBIT.read_bytes(), b'{"format": "shapemorph-project"}'])


@settings(max_examples=80, deadline=4000, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(kind=st.sampled_from(PATH_KINDS), content=CONTENTS)
def test_hostile_paths_to_the_loaders_raise_only_their_errors(tmp_path_factory, kind, content):
    folder = tmp_path_factory.mktemp("paths")
    path = _path_of_kind(folder, kind, content)
    try:
        image = load_image(path)
        assert kind in ("plain", "chain", "longest-name") and image.size > 0
    except ContourError:
        pass
    try:
        load_project(path)
    except ProjectFileError:
        pass


def test_a_png_with_a_lying_header_is_refused_before_decoding(tmp_path):
    """A header announcing a huge image is refused from the header alone (no pixel buffer allocated)."""
    buf = io.BytesIO()
    Image.new("L", (10, 10)).save(buf, format="PNG")
    raw = bytearray(buf.getvalue())
    raw[16:24] = (60000).to_bytes(4, "big") + (60000).to_bytes(4, "big")  # IHDR width and height
    path = tmp_path / "bomb.png"
    path.write_bytes(bytes(raw))
    with pytest.raises(ContourError):
        load_image(path)


# ------------------------------------------------------------------ the memory an export needs
def test_an_export_that_would_exhaust_memory_is_refused_before_any_frame_is_computed(tmp_path, capsys):
    started = time.monotonic()
    out = tmp_path / "big.webm"
    assert main(["batch", str(RABBIT), str(HEART), "-o", str(out), "--frames", "3", "--size", "16000x16000"]) == 1
    err = capsys.readouterr().err
    assert "would need about 3" in err and "lower the frame size" in err and "computing frames" not in err
    assert not out.exists() and time.monotonic() - started < 60
    # a format that keeps something of every frame (WebP's compressed frames): the frame count matters too
    webp = ["-o", str(tmp_path / "m.webp"), "--frames", "100000", "--size", "1000x1000"]
    assert main(["batch", str(RABBIT), str(HEART), *webp]) == 1
    assert "PNG frames or MP4" in capsys.readouterr().err


def test_the_memory_estimate_is_flat_in_the_frame_count_but_for_held_frames():
    from shapes_core.errors import ExportError
    from shapes_core.export import check_export_memory, export_format, export_memory
    from shapes_core.export.memory import PER_FRAME_BYTES, outline_memory
    from shapes_core.export.stream import CHUNK, KEEP_BYTES

    frame = 200 * 16  # bytes of a frame's outline of 200 points
    assert outline_memory(10, 200) == 6 * 10 * frame + 10 * frame + PER_FRAME_BYTES * 10
    assert outline_memory(100_000, 200) == 6 * CHUNK * frame + KEEP_BYTES + PER_FRAME_BYTES * 100_000
    for key in ("gif", "apng", "png", "mp4", "webm", "svg", "json", "npz"):  # streamed: a few bytes a frame
        fmt = export_format(key)
        grows = export_memory(fmt, 100_000, (640, 360), 1000) - export_memory(fmt, 5_000, (640, 360), 1000)
        assert grows == PER_FRAME_BYTES * 95_000, key
    webp = export_format("webp")  # libwebp keeps every compressed frame
    assert export_memory(webp, 2000, (640, 360), 1000) - export_memory(webp, 1000, (640, 360), 1000) > 1000 * 20_000
    gif, png = export_format("gif"), export_format("png")
    use = gif.footprint
    assert export_memory(gif, 10, (100, 50), 200) == outline_memory(10, 200) + use.fixed + int(use.per_pixel * 5000)
    check_export_memory(png, 100_000, (4000, 4000), 10)  # PNG frames stream: fine
    check_export_memory(export_format("mp4"), 100_000, (1920, 1080), 1000)  # 100,000 frames of 1080p MP4: fine
    with pytest.raises(ExportError, match="GIF animation would need .*lower the frame size"):
        check_export_memory(gif, 300, (16000, 16000), 2000)
    with pytest.raises(ExportError, match="WebP would need .*or export PNG frames or MP4"):
        check_export_memory(webp, 100_000, (640, 360), 1000)
    check_export_memory(gif, 120, (1000, 1000), 2000)  # 0.1 GiB: fine


def test_power_users_raise_or_lower_the_limits_from_the_command_line(tmp_path, capsys):
    out = tmp_path / "m.npz"
    assert main(["batch", str(RABBIT), str(HEART), "-o", str(out), "--frames", "3", "--max-image-pixels", "1000"]) == 1
    assert "over the limit of 1,000" in capsys.readouterr().err and not out.exists()
    assert main(["batch", str(RABBIT), str(HEART), str(RABBIT), "-o", str(out), "--max-keyframes", "2"]) == 2
    assert "at most 2 (--max-keyframes)" in capsys.readouterr().err
    gif = tmp_path / "big.gif"
    args = ["batch", str(RABBIT), str(HEART), "-o", str(gif), "--frames", "40", "--size", "600x600"]
    assert main([*args, "--max-export-gib", "0.01"]) == 1  # the palette's tables and sample, 600 x 600 frames
    assert "limit is 0.01 GiB" in capsys.readouterr().err
    assert main([*args, "--quiet"]) == 0 and gif.exists()
    project = tmp_path / "p.json"
    project.write_text(
        json.dumps(
            {"format": "shapemorph-project", "version": 1, "keyframes": [{"image": str(RABBIT)}, {"image": str(HEART)}]}
        )
        + " " * 2000
    )
    assert main(["batch", "--project", str(project), "-o", str(out), "--max-project-mib", "0.001"]) == 1
    assert "larger than a project file may be (1,048 bytes" in capsys.readouterr().err
    assert main(["batch", "--max-keyframes", "0", str(RABBIT), "-o", str(out)]) == 2
