"""Frames streamed end to end: outlines computed in chunks as the writer reads them (FrameOutlines), the same bytes
as from an array for every format, the streaming writers (GIF, SVG, JSON, NPZ) byte for byte those of the
writers that held everything (Pillow, ElementTree, json, numpy), and the report made chunk by chunk."""

from __future__ import annotations

import io
import json
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from PIL import Image

from shapes_core.errors import Cancelled, InvalidInputError
from shapes_core.export import export
from shapes_core.export.gif_stream import STREAMS, write_gif_frames
from shapes_core.export.stream import FrameOutlines
from shapes_core.render import RenderStyle

SIZE = (64, 48)
F = 11


@pytest.fixture
def outlines() -> np.ndarray:
    """F distinct closed outlines of 60 points inside a 64 x 48 frame, two of them alike (frames 4 and 5)."""
    t = np.linspace(0, 2 * np.pi, 60, endpoint=False)
    frames = []
    for k in [0, 1, 2, 3, 4, 4, 5, 6, 7, 8, 9]:
        r = 13 + 5 * np.cos(3 * t + 0.6 * k)
        frames.append(np.stack([32 + 0.4 * k + r * np.cos(t), 24 + r * np.sin(t)], axis=1))
    return np.stack(frames)


def chunked(arr: np.ndarray, chunk: int = 3, calls: list | None = None) -> FrameOutlines:
    """``arr`` read through FrameOutlines in chunks of ``chunk`` frames (each call recorded in ``calls``)."""

    def compute(lo, hi):
        if calls is not None:
            calls.append((lo, hi))
        return arr[lo:hi].copy()

    return FrameOutlines(arr.shape[0], arr.shape[1], compute, chunk=chunk)


# ------------------------------------------------------------------ FrameOutlines
def test_chunks_are_computed_when_first_read_and_recent_ones_are_kept(outlines):
    calls: list = []
    stream = chunked(outlines, calls=calls)
    assert stream.shape == (F, 60, 2) and calls == []  # nothing is computed up front
    np.testing.assert_array_equal(np.stack(list(stream.iter())), outlines)
    assert calls == [(0, 3), (3, 6), (6, 9), (9, 11)]  # in order: each chunk once
    backwards = list(stream.iter(range(F - 1, -1, -1)))  # ping-pong's way back: the chunks are kept
    np.testing.assert_array_equal(np.stack(backwards), outlines[::-1])
    assert len(calls) == 4
    small = FrameOutlines(F, 60, lambda lo, hi: (calls.append((lo, hi)), outlines[lo:hi])[1], chunk=3, keep_bytes=0)
    calls.clear()
    list(small.iter([0, 1, 4, 0]))  # nothing kept: chunk 0 is computed again, with the same frames
    assert calls == [(0, 3), (3, 6), (0, 3)]


def test_a_sample_computes_only_the_sampled_frames_where_the_source_can(outlines):
    calls: list = []
    at_calls: list = []

    def compute(lo, hi):
        calls.append((lo, hi))
        return outlines[lo:hi]

    def compute_at(indices):
        at_calls.append(list(indices))
        return outlines[indices].copy()

    frames = [0, 2, 4, 6, 8, 10, 9]
    # without compute_at a sample reads the chunks its frames are in
    np.testing.assert_array_equal(
        np.stack(list(FrameOutlines(F, 60, compute, chunk=3).sample(frames))), outlines[frames]
    )
    assert calls == [(0, 3), (3, 6), (6, 9), (9, 11)]
    # every chunk kept: reading them for the sample leaves nothing to compute for the frames written
    calls.clear()
    kept = FrameOutlines(F, 60, compute, chunk=3, compute_at=compute_at)
    list(kept.sample(frames))
    list(kept.iter())
    assert calls == [(0, 3), (3, 6), (6, 9), (9, 11)] and at_calls == []
    # more chunks than are kept: those frames only, a chunk's worth a call, then the chunks for what is written
    calls.clear()
    sampled = FrameOutlines(F, 60, compute, chunk=3, keep_bytes=0, compute_at=compute_at)
    np.testing.assert_array_equal(np.stack(list(sampled.sample(frames))), outlines[frames])
    assert calls == [] and at_calls == [[0, 2, 4], [6, 8, 10], [9]]
    np.testing.assert_array_equal(np.stack(list(sampled.iter())), outlines)
    assert calls == [(0, 3), (3, 6), (6, 9), (9, 11)]
    nan = np.full((2, 60, 2), np.nan)
    bad = FrameOutlines(F, 60, compute, chunk=3, keep_bytes=0, compute_at=lambda k: nan[: len(k)])
    with pytest.raises(InvalidInputError, match=r"frames 1\.\.5 \(a sample\) contain NaN"):
        list(bad.sample([0, 4]))


def test_a_long_gif_computes_each_outline_once_and_its_palette_sample_besides(tmp_path, monkeypatch):
    """Before, the palette's every k-th frame computed the whole chunk it was in, and with more chunks than are
    kept the frames written computed them again: a long GIF computed every outline twice. A short one (every
    chunk kept) still computes each frame once, the sample included."""
    from app.samples import SAMPLE_DIR
    from shapes_core.export.gif import PALETTE_SAMPLE_PIXELS
    from shapes_core.export.stream import CHUNK, KEEP_BYTES
    from shapes_core.morph import Morph
    from shapes_core.pipeline import render_project
    from shapes_core.project import KeyframeEntry, OutputOptions, Project
    from shapes_core.settings import MorphSettings

    computed: list[int] = []
    points: list[int] = []
    outlines = Morph.outlines

    def counting(self, ts, *args, **kwargs):
        out = outlines(self, ts, *args, **kwargs)
        computed.append(len(out))
        points.append(out.shape[1])
        return out

    monkeypatch.setattr(Morph, "outlines", counting)
    keys = [KeyframeEntry(SAMPLE_DIR / "rabbit.png"), KeyframeEntry(SAMPLE_DIR / "heart.png")]
    settings = MorphSettings(n_samples=40, elastic=False)
    for n, size in ((1500, (64, 48)), (300, (160, 120))):
        computed.clear()
        render_project(Project(keys, settings, OutputOptions(frames=n, size=size)), tmp_path / f"m{n}.gif")
        step = int(np.ceil(n * size[0] * size[1] / PALETTE_SAMPLE_PIXELS))
        kept = KEEP_BYTES // (CHUNK * points[0] * 16)
        assert step > 1 and len(set(points)) == 1
        if -(-n // CHUNK) > kept:  # more chunks than are kept: the sample alone, then every frame once
            assert sum(computed) == n + len(range(0, n, step)), (n, kept)
        else:  # every chunk kept: each frame once
            assert sum(computed) == n, (n, kept)
        with Image.open(tmp_path / f"m{n}.gif") as im:
            assert im.n_frames == n
    assert -(-1500 // CHUNK) > KEEP_BYTES // (CHUNK * points[0] * 16) >= -(-300 // CHUNK)  # both cases ran


def test_what_a_chunk_function_returns_is_checked(outlines):
    bad = outlines.copy()
    bad[4, 2] = np.nan
    with pytest.raises(InvalidInputError, match="frames 4-6 contain NaN"):
        list(chunked(bad).iter())
    wrong = FrameOutlines(F, 59, lambda lo, hi: outlines[lo:hi], chunk=4)
    with pytest.raises(InvalidInputError, match=r"frames 1-4 must have shape \(4, 59, 2\)"):
        next(wrong.iter())
    with pytest.raises(InvalidInputError, match="at least 1 frame"):
        FrameOutlines(0, 60, lambda lo, hi: outlines[lo:hi])


# ------------------------------------------------------------------ every format: the bytes of the array
TARGETS = [
    ("m.gif", {}),
    ("m.gif", {"style": RenderStyle(background=None)}),
    ("m.apng", {}),
    ("m.webp", {}),
    ("frames", {}),
    ("m.mp4", {}),
    ("m.webm", {}),
    ("m.svg", {}),
    ("m.svg", {"svg_mode": "per-frame"}),
    ("m.json", {}),
    ("m.npz", {}),
]


def _files(path):
    if path.is_dir():
        return {p.name: p.read_bytes() for p in sorted(path.iterdir())}
    return {path.name: path.read_bytes()}


@pytest.mark.parametrize("name, kwargs", TARGETS, ids=[f"{n}-{'-'.join(map(str, k.values()))}" for n, k in TARGETS])
def test_every_format_writes_the_same_bytes_from_chunks_as_from_the_array(tmp_path, outlines, name, kwargs):
    ranged = {"ping_pong": True, "frames": (1, 10)}
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    for extra in ({}, ranged):
        a = export(tmp_path / "a" / name, outlines, size=SIZE, **kwargs, **extra)
        b = export(tmp_path / "b" / name, chunked(outlines), size=SIZE, **kwargs, **extra)
        assert _files(a) == _files(b), (name, extra)


def test_a_cancel_while_the_chunks_stream_leaves_nothing(tmp_path, outlines):
    calls: list = []
    asked = iter(range(1000))
    with pytest.raises(Cancelled):
        export(tmp_path / "m.mp4", chunked(outlines, calls=calls), size=SIZE, should_stop=lambda: next(asked) > 4)
    assert list(tmp_path.iterdir()) == [] and len(calls) < 4  # stopped before every chunk was computed


# ------------------------------------------------------------------ the streaming writers: the reference bytes
def _palette_frames(n=9, transparent=False, seed=0):
    """Palette images of 40 x 30 sharing one palette: a moving box, some frames repeated, one all background."""
    rng = np.random.default_rng(seed)
    palette = rng.integers(0, 256, (256, 3)).astype(np.uint8)
    palette[0] = 0
    frames = []
    for k in [0, 1, 1, 2, 3, 3, 3, 4, 5][:n]:
        index = np.zeros((30, 40), np.uint8) if transparent else np.full((30, 40), 7, np.uint8)
        if k != 4:
            index[3 + k : 14 + k, 5 + 2 * k : 20 + 2 * k] = 10 + k
            index[20, 30:35] = 200
        im = Image.frombytes("P", (40, 30), index.tobytes())
        im.putpalette(palette.ravel().tolist())
        frames.append(im)
    return frames


def _pillow_gif(frames, durations, options):
    out = io.BytesIO()
    frames[0].save(
        out, format="GIF", save_all=True, append_images=frames[1:], duration=durations, optimize=False, **options
    )
    return out.getvalue()


@pytest.mark.skipif(not STREAMS, reason="this Pillow lacks the GIF writer's functions")
@pytest.mark.parametrize(
    "n, transparent, options",
    [
        (9, False, {"loop": 0, "disposal": 1}),
        (9, True, {"loop": 0, "transparency": 0, "disposal": 2}),
        (9, True, {"transparency": 0, "disposal": 2}),  # played once: no loop block
        (5, False, {"loop": 2, "disposal": 1}),
        (1, False, {"loop": 0, "disposal": 1}),  # one frame
        (3, False, {"loop": 0, "disposal": 1}),  # the first three: two different frames, one repeated
    ],
)
def test_the_streamed_gif_is_the_gif_pillow_writes(n, transparent, options):
    frames = _palette_frames(n, transparent)
    durations = [40, 40, 50, 40, 40, 50, 40, 40, 50][:n]
    streamed = io.BytesIO()
    write_gif_frames(streamed, iter(frames), durations, options)
    assert streamed.getvalue() == _pillow_gif(_palette_frames(n, transparent), durations, options)
    alike = [_palette_frames(1, transparent)[0] for _ in range(3)]  # every frame alike: one frame of 120 ms
    streamed = io.BytesIO()
    write_gif_frames(streamed, iter(alike), [40, 40, 40], options)
    assert streamed.getvalue() == _pillow_gif([_palette_frames(1, transparent)[0]] * 3, [40, 40, 40], options)


def _svg_reference(arr, size, style, fps, loop, calc_mode):
    """The animated SVG as the writer built it before it streamed: every frame's data in one ElementTree."""
    from shapes_core.export import svg

    n = arr.shape[0]
    data = svg._path_data(arr)
    key_times = [f"{k / n:.6g}" for k in range(n)]
    if calc_mode == "linear":
        data.append(data[-1])
        key_times.append("1")
    root, shape = svg._svg_root(size, style)
    shape.set("d", data[0])
    ET.SubElement(
        shape,
        "animate",
        attributeName="d",
        dur=f"{n / fps:.6g}s",
        values=";".join(data),
        keyTimes=";".join(key_times),
        calcMode=calc_mode,
        repeatCount="indefinite" if loop == 0 else str(loop),
        fill="freeze",
    )
    out = io.BytesIO()
    ET.ElementTree(root).write(out, encoding="utf-8", xml_declaration=True)
    return out.getvalue()


@pytest.mark.parametrize("calc_mode, loop", [("linear", 0), ("discrete", 3)])
def test_the_streamed_svg_is_the_document_elementtree_writes(tmp_path, outlines, calc_mode, loop):
    from shapes_core.export import svg
    from shapes_core.export.checked import check_writer_args

    style = RenderStyle(outline=(0, 0, 0, 255), background=(250, 240, 230, 128))
    checked = check_writer_args(chunked(outlines), SIZE, fps=12.5, style=style, loop=loop)
    svg.write_checked_animated(tmp_path / "m.svg", checked, calc_mode=calc_mode)
    assert (tmp_path / "m.svg").read_bytes() == _svg_reference(outlines, SIZE, style, 12.5, loop, calc_mode)


def test_the_streamed_json_and_npz_are_the_files_json_and_numpy_write(tmp_path, outlines):
    times = np.linspace(0.0, 3.0, F)
    export(tmp_path / "m.json", chunked(outlines), size=SIZE, fps=30, times=times)
    doc = {"format": "shapemorph-outlines", "version": 1, "fps": 30.0, "times": times.tolist()}
    reference = io.StringIO()
    json.dump({**doc, "size": list(SIZE), "frames": [o.tolist() for o in outlines]}, reference)
    assert (tmp_path / "m.json").read_text(encoding="utf-8") == reference.getvalue()
    export(tmp_path / "m.npz", chunked(outlines), size=SIZE, fps=30, times=times)
    reference_npz = io.BytesIO()
    np.savez_compressed(
        reference_npz, outlines=outlines, times=times, fps=np.float64(30), size=np.asarray(SIZE, np.int64)
    )
    assert (tmp_path / "m.npz").read_bytes() == reference_npz.getvalue()


# ------------------------------------------------------------------ the morph's frames: the report by chunks
def test_the_report_made_chunk_by_chunk_is_the_report_of_every_frame_at_once(tmp_path, monkeypatch):
    """Crossings and the reach outside the output frame, measured as each chunk streams past, are those of all
    frames measured together; the frames written are the morph's at the export's times."""
    from app.cli import SAMPLE_DIR
    from shapes_core import pipeline
    from shapes_core.export import load_outlines
    from shapes_core.polygon import crossing_frames
    from shapes_core.project import KeyframeEntry, Project
    from shapes_core.settings import MorphSettings

    monkeypatch.setattr(pipeline, "CHUNK", 4)
    project = Project([KeyframeEntry(SAMPLE_DIR / n) for n in ("rabbit.png", "heart.png")], MorphSettings(n_samples=40))
    project.output = project.output.with_(frames=10, margin=0, size=(120, 90))
    report = pipeline.RenderReport()
    pipeline.render_project(project, tmp_path / "m.npz", report=report)
    morph, times = pipeline.fit_project(project, tmp_path / "m.npz")
    whole = np.concatenate([morph.outlines(times[lo : lo + 4]) for lo in range(0, 10, 4)])
    pixels = pipeline.to_output_pixels(morph, whole, (120, 90))
    np.testing.assert_array_equal(load_outlines(tmp_path / "m.npz")["outlines"], pixels)
    np.testing.assert_array_equal(report.crossing, crossing_frames(whole))
    np.testing.assert_array_equal(report.outside, pipeline.frames_outside(pixels, (120, 90)))
