"""Draw ``docs/dissimilar-morph-strip.png``: a cross-class morph (horse -> deer -> camel, the project's own
shapes from ``tests/hard_shapes.py``) before and after the dissimilar-shapes work, frames whose outline crosses
itself in red, keyframes in black.

Run ``.venv/bin/python docs/make_dissimilar_strip.py --before DIR`` with ``DIR`` a checkout of the earlier
revision (``git worktree add /tmp/before 602581f``): the top row is drawn with that checkout's ``shapes_core``
(in a subprocess), the bottom row with this one's. Without ``--before`` only this checkout's row is drawn.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
SEQUENCE = ("horse", "deer", "camel")
N_FRAMES = 13
TILE = 110


def row(n_frames=N_FRAMES, tile=TILE) -> np.ndarray:
    """The strip of the morph with whichever ``shapes_core`` is first on the path: (H, W, 3) uint8."""
    sys.path.insert(1, str(ROOT / "tests"))
    import hard_shapes
    import morph_quality

    from shapes_core.morph import Morph
    from shapes_core.pipeline import to_output_pixels
    from shapes_core.polygon import crossing_frames
    from shapes_core.render import RenderStyle, render_frames
    from shapes_core.settings import MorphSettings

    keys = [morph_quality.image_keyframe(hard_shapes.SHAPES[n](), n) for n in SEQUENCE]
    morph = Morph(keys, MorphSettings())
    times = morph.frame_times(n_frames)
    outlines = morph.outlines(times)
    crossing = crossing_frames(outlines)
    placed = to_output_pixels(morph, outlines, (tile, tile))
    keyframe = np.isclose(times[:, None], morph.times[None, :]).any(axis=1)
    tiles = []
    for i in range(len(times)):
        fill = "#222222" if keyframe[i] else ("#c62828" if crossing[i] else "#1f4e9c")
        frame = render_frames(placed[i : i + 1], (tile, tile), RenderStyle(fill=fill))[0]
        tiles.append(np.pad(frame, ((6, 6), (3, 3), (0, 0)), constant_values=255))
    return np.concatenate(tiles, axis=1)[..., :3]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--before", type=Path, help="a checkout of the earlier revision")
    parser.add_argument("--row-out", type=Path, help=argparse.SUPPRESS)  # the subprocess's own row
    parser.add_argument("-o", "--out", type=Path, default=ROOT / "docs" / "dissimilar-morph-strip.png")
    args = parser.parse_args()
    if args.row_out is not None:
        np.save(args.row_out, row())
        return
    from PIL import Image

    rows = []
    if args.before is not None:
        with tempfile.TemporaryDirectory() as tmp:
            out = Path(tmp) / "before.npy"
            env = dict(os.environ, PYTHONPATH=str(args.before.resolve()))
            subprocess.run([sys.executable, __file__, "--row-out", str(out)], check=True, env=env)
            rows.append(np.load(out))
        rows.append(np.full((4, rows[0].shape[1], 3), 180, np.uint8))
    sys.path.insert(0, str(ROOT))
    rows.append(row())
    Image.fromarray(np.concatenate(rows, axis=0)).save(args.out)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
