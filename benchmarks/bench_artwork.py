"""What the topology costs (issue 21), run by hand; prints a table.

Four glyph keyframes (DejaVu Sans B, 8, O, g drawn with Pillow, 220 px), 120 frames, GIF and MP4 at the
keyframes' size, end to end through the project pipeline (``render_project``: extraction, fit, frames,
export), three ways: every part and hole (the default; B and 8 have two holes, O and g one), the main part
only (``main_part_only``: one outline a keyframe, what the morph did before), and the same from SVG keyframes
(the glyphs as SVG paths: no tracing). Each run in this process, best of ``--repeat``.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # as the app runs (README, Performance)

import argparse  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

import numpy as np  # noqa: E402
from PIL import Image  # noqa: E402
from svg_glyphs import glyph_svg  # noqa: E402
from test_topology_extraction import glyph  # noqa: E402

from shapes_core.pipeline import RenderReport, render_project  # noqa: E402
from shapes_core.project import KeyframeEntry, OutputOptions, Project  # noqa: E402
from shapes_core.settings import MorphSettings  # noqa: E402

TEXT = "B8Og"
N_FRAMES = 120


def _project(paths: list[Path], main_part_only: bool) -> Project:
    return Project(
        [KeyframeEntry(p) for p in paths],
        MorphSettings(main_part_only=main_part_only),
        OutputOptions(frames=N_FRAMES),
    )


def _timed(project: Project, out: Path, repeat: int) -> tuple[float, dict]:
    best, stages = float("inf"), {}
    for _ in range(repeat):
        marks: list[tuple[str, float]] = []
        started = time.perf_counter()
        render_project(project, out, stage=lambda s: marks.append((s, time.perf_counter())), report=RenderReport())
        total = time.perf_counter() - started
        if total < best:
            ends = [t for _, t in marks[1:]] + [started + total]
            best, stages = total, {s: e - t for (s, t), e in zip(marks, ends)}
    return best, stages


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=2)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        pngs, svgs = [], []
        for i, ch in enumerate(TEXT):
            pngs.append(folder / f"{i}.png")
            Image.fromarray((glyph(ch) * 255).astype(np.uint8)).save(pngs[-1])
            svgs.append(glyph_svg(folder / f"{i}.svg", ch, size=200))
        rows = []
        for label, paths, main_only in (
            ("every part and hole (PNG)", pngs, False),
            ("main part only (PNG)", pngs, True),
            ("every part and hole (SVG)", svgs, False),
        ):
            for fmt in ("gif", "mp4"):
                total, stages = _timed(_project(paths, main_only), folder / f"out.{fmt}", args.repeat)
                rows.append((label, fmt, total, stages))
    print(f"{len(TEXT)} keyframes ({' '.join(TEXT)}), {N_FRAMES} frames, best of {args.repeat} (s)")
    print(f"{'keyframes':28} {'format':6} {'total':>7} {'read':>7} {'fit':>7} {'frames+export':>14}")
    for label, fmt, total, st in rows:
        read, fit = st.get("reading keyframes", 0.0), st.get("fitting the path", 0.0)
        frames = st.get("computing frames", 0.0)
        print(f"{label:28} {fmt:6} {total:7.2f} {read:7.2f} {fit:7.2f} {frames:14.2f}")


if __name__ == "__main__":
    main()
