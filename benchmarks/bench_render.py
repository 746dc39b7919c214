"""Rendering and export benchmark (issue 11's targets), run by hand; prints tables.

1. Render ms per frame, fill + 2 px outline, at 400x400 and 1920x1080: the exact-coverage numpy rasteriser
   (``render_frame_exact``, the old one), the Skia one (``render_frame``), and a bare OpenCV antialiased
   ``fillPoly`` + ``polylines`` on a frame of the background colour, timed in the same run.
2. Export seconds per format: the sample morph's 120 frames at 400x400 (frames computed once, then each
   format written), and ``shapemorph batch`` of the sample keyframes to a 120-frame 1080p MP4, end to end.
3. Peak resident memory of a 1080p MP4 export of 100 and of ``--long`` frames (default 10,000), each in a
   fresh process (``ru_maxrss``); the outlines (200 points a frame) are in memory in both, the frames are
   streamed. ``--quick`` skips this part.

Targets: <= 5 ms per 1080p frame and within 3x of bare OpenCV; <= 0.5 ms at 400x400; the 1080p MP4 <= 3 s end
to end; memory flat with the frame count.
"""

from __future__ import annotations

import os

# one OpenBLAS thread, as the app runs (app/__init__.py; README, Performance): read when numpy is first imported
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import cv2  # noqa: E402
import numpy as np  # noqa: E402

from shapes_core.render import RenderStyle, render_frame  # noqa: E402
from shapes_core.sample_shapes import rabbit  # noqa: E402
from tests.reference_raster import render_frame_exact  # noqa: E402

STYLE = RenderStyle(fill="#1f4e9c", outline="#000000", outline_width=2.0, background="#ffffff")


def outline_for(size, n_points=200):
    o = rabbit()
    idx = np.linspace(0, len(o), n_points, endpoint=False).astype(int)
    o = o[idx]
    o = (o - o.mean(axis=0)) / np.ptp(o, axis=0).max()
    return o * min(size) * 0.8 + np.array(size) / 2


def per_frame_ms(fn, repeats):
    fn()
    t = time.perf_counter()
    for _ in range(repeats):
        fn()
    return (time.perf_counter() - t) / repeats * 1000


def bare_opencv(outline, size):
    w, h = size
    frame = np.empty((h, w, 3), np.uint8)
    frame[:] = (255, 255, 255)
    pts = [np.round((outline - 0.5) * 256).astype(np.int32)]
    cv2.fillPoly(frame, pts, (156, 78, 31), cv2.LINE_AA, 8)
    cv2.polylines(frame, pts, True, (0, 0, 0), 2, cv2.LINE_AA, 8)
    return frame


def render_table():
    print(f"{'frame':<12} {'exact numpy (old)':>18} {'Skia (new)':>12} {'bare OpenCV':>12} {'new / OpenCV':>13}")
    for size, repeats_old in (((400, 400), 10), ((1920, 1080), 3)):
        outline = outline_for(size)
        old = per_frame_ms(lambda: render_frame_exact(outline, size, STYLE), repeats_old)
        new = per_frame_ms(lambda: render_frame(outline, size, STYLE), 50)
        bare = per_frame_ms(lambda: bare_opencv(outline, size), 50)
        name = f"{size[0]}x{size[1]}"
        print(f"{name:<12} {old:>15.2f} ms {new:>9.2f} ms {bare:>9.2f} ms {new / bare:>12.1f}x")


def picture_table():
    """The picture morph (fill "image"): ms per frame at 400x400 and 800x600, four textured sample keyframes."""
    from PIL import Image

    from app.cli import sample_keyframe_paths
    from shapes_core.contours import load_image
    from shapes_core.pipeline import fit_project, keyframe_picture, to_output_pixels
    from shapes_core.project import KeyframeEntry, Project
    from shapes_core.render import texture_painter

    with tempfile.TemporaryDirectory() as tmp:
        entries = []
        for i, path in enumerate(sample_keyframe_paths()):
            grey = load_image(path)
            mask = (grey if grey.ndim == 2 else grey[..., 0]) < 0.5
            yy, xx = np.mgrid[0 : mask.shape[0], 0 : mask.shape[1]]
            tex = np.stack([127 + 120 * np.sin(xx / 9.0), 127 + 120 * np.sin(yy / 13.0 + i), (xx // 20) % 2 * 200], -1)
            out = np.full(mask.shape + (3,), 255, np.uint8)
            out[mask] = tex[mask].astype(np.uint8)
            Image.fromarray(out).save(Path(tmp) / f"k{i}.png")
            entries.append(KeyframeEntry(Path(tmp) / f"k{i}.png"))
        project = Project(entries)
        morph, times = fit_project(project, Path(tmp) / "x.gif")
        images = [keyframe_picture(e) for e in entries]
    print(f"\n{'picture morph (4 keyframes)':<32} {'ms/frame':>9}")
    for size in ((400, 400), (800, 600)):
        frames = to_output_pixels(morph, morph.outlines(times[50:56]), size)
        painter = texture_painter(morph, images, times[50:56], frames, size, None)
        ms = per_frame_ms(lambda: painter.frame(0), 5)
        print(f"{f'{size[0]}x{size[1]}':<32} {ms:>6.1f} ms")


def export_table():
    from app.cli import sample_keyframe_paths
    from shapes_core.export import export
    from shapes_core.export.registry import path_formats
    from shapes_core.morph import Morph
    from shapes_core.pipeline import keyframes_from_project, to_output_pixels
    from shapes_core.project import KeyframeEntry, Project
    from shapes_core.settings import MorphSettings

    project = Project([KeyframeEntry(p) for p in sample_keyframe_paths()], MorphSettings())
    morph = Morph(keyframes_from_project(project), project.settings)
    times = morph.frame_times(120)
    frames = to_output_pixels(morph, morph.outlines(times), morph.frame_size)
    print(f"\n{'format (120 frames, 400x400)':<32} {'seconds':>8} {'size':>10}")
    with tempfile.TemporaryDirectory() as tmp:
        for fmt in path_formats():
            target = Path(tmp) / (f"out{fmt.suffix}" if fmt.suffix else "seq")
            t = time.perf_counter()
            written = export(target, frames, times=times, size=morph.frame_size, fps=24.0, style=STYLE)
            seconds = time.perf_counter() - t
            size = sum(p.stat().st_size for p in written.iterdir()) if written.is_dir() else written.stat().st_size
            print(f"{fmt.label:<32} {seconds:>8.2f} {size / 1024:>8.0f} KiB")
        out = Path(tmp) / "hd.mp4"
        t = time.perf_counter()
        subprocess.run(
            [sys.executable, "-m", "app.cli", "batch", "--sample-keyframes", "-o", str(out), "--frames", "120"]
            + ["--size", "1920x1080", "--outline", "#000000", "--quiet"],
            cwd=ROOT,
            check=True,
        )
        seconds, kib = time.perf_counter() - t, out.stat().st_size / 1024
        print(f"{'batch: sample morph, 1080p MP4':<32} {seconds:>8.2f} {kib:>8.0f} KiB")


RSS = r"""
import resource, sys, tempfile, numpy as np
from pathlib import Path
sys.path.insert(0, sys.argv[2])
from benchmarks.bench_render import outline_for, STYLE
from shapes_core.export import export
n = int(sys.argv[1]); base = outline_for((1920, 1080))
frames = np.stack([base + [np.sin(k / 20) * 100, 0] for k in range(n)])
with tempfile.TemporaryDirectory() as tmp:
    export(Path(tmp) / "m.mp4", frames, size=(1920, 1080), fps=24.0, style=STYLE, memory_limit=1 << 40)
print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)
"""


def rss_table(long: int):
    print(f"\n{'1080p MP4 export':<24} {'peak RSS':>10} {'seconds':>8}")
    for n in (100, long):
        t = time.perf_counter()
        out = subprocess.run(
            [sys.executable, "-c", RSS, str(n), str(ROOT)], capture_output=True, text=True, check=True, env=os.environ
        )
        print(f"{n:>7} frames {'':<9} {float(out.stdout.split()[-1]):>7.0f} MB {time.perf_counter() - t:>8.1f}")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="skip the memory measurement")
    parser.add_argument("--long", type=int, default=10000, help="frames of the long memory run")
    args = parser.parse_args()
    render_table()
    picture_table()
    export_table()
    if not args.quick:
        rss_table(args.long)
    return 0


if __name__ == "__main__":
    sys.exit(main())
