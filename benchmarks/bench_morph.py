"""End-to-end benchmark: the four sample keyframes (rabbit, turtle, bottle, heart) to a 120-frame GIF.

Run by hand (``make bench`` or ``.venv/bin/python benchmarks/bench_morph.py``); prints a table of the time
split. Target on the project's 2-core machine: 10 s or less in all at N = 200.
"""

from __future__ import annotations

import os

# one OpenBLAS thread, as the app runs (app/__init__.py; README, Performance): read when numpy is first imported
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from app.cli import sample_keyframe_paths  # noqa: E402
from shapes_core.contours import extract_contour, load_image  # noqa: E402
from shapes_core.export import export  # noqa: E402
from shapes_core.morph import Keyframe, Morph  # noqa: E402
from shapes_core.pipeline import to_output_pixels  # noqa: E402
from shapes_core.render import RenderStyle, render_frames  # noqa: E402
from shapes_core.settings import MorphSettings  # noqa: E402


def run(n_samples=200, n_frames=120, elastic=True, max_rotation=45.0):
    rows = {}
    t0 = time.perf_counter()
    keyframes = []
    for path in sample_keyframe_paths():
        image = load_image(path)
        keyframes.append(Keyframe(extract_contour(image), name=path.stem, image_size=image.shape[1::-1]))
    rows["extraction"] = time.perf_counter() - t0
    morph = Morph(keyframes, MorphSettings(n_samples=n_samples, elastic=elastic, max_rotation=max_rotation))
    rows["alignment"] = morph.timings["alignment"]
    rows["fit (distances + C1 fit)"] = morph.timings["distances"] + morph.timings["fit"]
    t = time.perf_counter()
    times = morph.frame_times(n_frames)
    outlines = to_output_pixels(morph, morph.outlines(times), morph.frame_size)
    rows["frame evaluation"] = time.perf_counter() - t
    t = time.perf_counter()
    morph.shape_curve.evaluate(times)  # the same frames in one cold batch, no warm starts
    rows["(frames: one cold batch)"] = time.perf_counter() - t
    t = time.perf_counter()
    for ti in times[::4]:
        morph.shape_curve.evaluate([ti])  # frame by frame, cold (30 of the 120 frames)
    rows["(frames: one by one, cold)"] = 4 * (time.perf_counter() - t)
    style = RenderStyle()
    t = time.perf_counter()
    render_frames(outlines, morph.frame_size, style)
    rows["render (alone)"] = time.perf_counter() - t
    with tempfile.TemporaryDirectory() as tmp:
        t = time.perf_counter()
        export(Path(tmp) / "morph.gif", outlines, times=times, size=morph.frame_size, fps=24, style=style)
        export_time = time.perf_counter() - t
    rows["encode (GIF export - render)"] = max(export_time - rows["render (alone)"], 0.0)
    total = (
        rows["extraction"]
        + rows["alignment"]
        + rows["fit (distances + C1 fit)"]
        + rows["frame evaluation"]
        + export_time
    )
    return rows, total


def main():
    print(f"{'setting (N=200, 120 frames)':<28} {'step':<30} {'seconds':>8}")
    for elastic, max_rotation in ((True, 45.0), (False, 45.0), (True, 180.0)):
        rows, total = run(elastic=elastic, max_rotation=max_rotation)
        label = f"elastic {'on' if elastic else 'off'}, turn <= {max_rotation:g}"
        for step, seconds in rows.items():
            print(f"{label:<28} {step:<30} {seconds:8.3f}")
            label = ""
        print(f"{'':<28} {'TOTAL images -> GIF':<30} {total:8.3f}   (target <= 10 s)")


if __name__ == "__main__":
    main()
