"""Animated PNG and animated WebP exports, decoded back: frame count, size, timing, loop, alpha, and every
frame equal to the PNG-sequence export of the same frames (both are lossless)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from shapes_core.export import export, export_format, path_formats
from shapes_core.export._common import frame_durations_ms
from shapes_core.render import RenderStyle


def outlines(n=9):
    t = np.linspace(0, 2 * np.pi, 60, endpoint=False)
    r = 40 + 15 * np.cos(3 * t)[None] * np.linspace(0, 1, n)[:, None]
    return np.stack([60 + r * np.cos(t), 50 + r * np.sin(t)], axis=-1)


def decoded(path):
    with Image.open(path) as im:
        frames, durations = [], []
        for k in range(im.n_frames):
            im.seek(k)
            im.load()
            frames.append(np.asarray(im.convert("RGBA")))
            durations.append(int(im.info.get("duration", 0)))
        return im.size, im.info.get("loop"), np.stack(frames), durations


@pytest.mark.parametrize("suffix", [".apng", ".webp"])
@pytest.mark.parametrize("background", ["#ffffff", None])
def test_animated_png_and_webp_decode_to_the_png_sequence_frames(tmp_path, suffix, background):
    style = RenderStyle(fill="#1f4e9c", outline="#000000", background=background)
    arr = outlines()
    path = export(tmp_path / f"m{suffix}", arr, size=(120, 100), fps=12.0, style=style, loop=3)
    folder = export(tmp_path / "frames", arr, size=(120, 100), style=style)
    size, loop, frames, durations = decoded(path)
    assert size == (120, 100) and len(frames) == 9
    assert sum(durations) == 750 and durations == frame_durations_ms(9, 12.0)  # 9 frames at 12 fps
    assert loop == 3
    for k, f in enumerate(sorted(folder.iterdir())):
        with Image.open(f) as png:
            want = np.asarray(png.convert("RGBA"))
        # what is visible is identical: the alpha everywhere, the colour wherever alpha > 0 (WebP drops the
        # colour under fully transparent pixels)
        np.testing.assert_array_equal(frames[k][..., 3], want[..., 3], err_msg=f.name)
        seen = want[..., 3] > 0
        np.testing.assert_array_equal(frames[k][seen], want[seen], err_msg=f.name)
    if background is None:  # true alpha: antialiased edges keep partial alpha
        alpha = frames[..., 3]
        assert alpha.min() == 0 and alpha.max() == 255 and np.any((alpha > 0) & (alpha < 255))


def test_the_new_formats_are_in_the_registry_the_cli_and_the_dialog():
    from app.cli import build_parser
    from app.gui.export_settings import FORMAT_BY_KEY

    keys = [f.key for f in path_formats()]
    assert {"apng", "webp"} <= set(keys) and {"apng", "webp"} <= set(FORMAT_BY_KEY)
    help_text = build_parser().format_help() + " ".join(
        a.description or "" for a in build_parser()._subparsers._group_actions[0].choices.values()
    )
    assert ".apng" in help_text and ".webp" in help_text
    # every writer takes its frames one at a time; of every frame only WebP's encoder keeps something (the
    # compressed frame, until it assembles the file), GIF and APNG nothing (only the previous frame)
    assert export_format("gif").held_bytes_per_pixel == export_format("apng").held_bytes_per_pixel == 0
    assert 0 < export_format("webp").held_bytes_per_pixel < 1


def test_millisecond_durations_never_drift():
    d = frame_durations_ms(240, 24.0)
    assert sum(d) == 10_000 and set(d) <= {41, 42}


PEAK_RSS_SCRIPT = """
import resource, sys
from pathlib import Path

import numpy as np
from shapes_core.export import export
from shapes_core.sample_shapes import rabbit
n, path = int(sys.argv[1]), sys.argv[2]
o = rabbit()
o = (o - o.mean(axis=0)) / np.ptp(o, axis=0).max() * 600 + 400
shift = np.linspace(-150, 150, n)[:, None, None] * np.array([1.0, 0.0])
export(path, o[None] + shift, size=(800, 800), fps=24)
print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
"""


@pytest.mark.slow
@pytest.mark.parametrize("ext", [".apng", ".webp"])
def test_memory_stays_flat_with_the_frame_count(tmp_path, ext):
    """Peak RSS of an 800x800 export of 10 and of 150 frames (each in a fresh process): holding every frame
    would add 140 x 2.5 MB = 350 MB; streaming adds only the outlines and the compressed file."""
    import subprocess
    import sys

    root = Path(__file__).resolve().parent.parent

    def peak_mb(n):
        out = subprocess.run(
            [sys.executable, "-c", PEAK_RSS_SCRIPT, str(n), str(tmp_path / f"m{n}{ext}")],
            capture_output=True,
            text=True,
            cwd=root,
            timeout=300,
            check=True,
        )
        return int(out.stdout.split()[-1]) / 1024

    few, many = peak_mb(10), peak_mb(150)
    assert many - few < 60, (few, many)
    with Image.open(tmp_path / f"m150{ext}") as im:
        assert im.n_frames == 150
