"""Draw ``docs/sample-morph.png``: the sample morph (rabbit, turtle, bottle, heart) as a strip of frames.

Run ``.venv/bin/python docs/make_morph_strip.py``; it uses the same engine as ``shapemorph batch``.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
from PIL import Image

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from app.cli import sample_keyframe_paths  # noqa: E402
from shapes_core.morph import Morph  # noqa: E402
from shapes_core.pipeline import keyframes_from_project, to_output_pixels  # noqa: E402
from shapes_core.project import KeyframeEntry, Project  # noqa: E402
from shapes_core.render import RenderStyle, render_frames  # noqa: E402


def main(out=ROOT / "docs" / "sample-morph.png", n_frames=13, tile=120):
    project = Project([KeyframeEntry(p) for p in sample_keyframe_paths()])
    morph = Morph(keyframes_from_project(project), project.settings)
    times = morph.frame_times(n_frames)
    outlines = to_output_pixels(morph, morph.outlines(times), (tile, tile))
    keyframe = np.isclose(times[:, None], morph.times[None, :]).any(axis=1)
    frames = [
        render_frames(outlines[i : i + 1], (tile, tile), RenderStyle(fill="#222222" if key else "#1f4e9c"))[0]
        for i, key in enumerate(keyframe)
    ]
    pad = [np.pad(f, ((8, 8), (4, 4), (0, 0)), constant_values=255) for f in frames]
    strip = np.concatenate(pad, axis=1)
    Image.fromarray(strip).convert("RGB").save(out)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
