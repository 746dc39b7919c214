"""Draw ``docs/glyph-morph-strip.png``: morphs of artwork with holes and several parts, every part and hole
kept: B -> 8 -> O and i -> j -> : (DejaVu Sans glyphs drawn with Pillow), and a cup whose closed handle
becomes a wider one (drawn here); keyframes in black, in-between frames in blue.

Run ``.venv/bin/python docs/make_glyph_strip.py``.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

ROOT = Path(__file__).resolve().parent.parent
N_FRAMES = 11
TILE = 96


def cup(body: int, handle: int) -> np.ndarray:
    """A black cup with a closed ring handle on white, grey levels 0..1."""
    im = Image.new("L", (320, 260), 255)
    draw = ImageDraw.Draw(im)
    draw.rounded_rectangle([40, 40, 40 + body, 220], radius=30, fill=0)
    x = 40 + body
    draw.ellipse([x - handle, 105 - handle, x + handle + 25, 155 + handle], fill=0)
    draw.ellipse([x - handle + 25, 130 - handle, x + handle, 130 + handle], fill=255)
    return np.asarray(im, float) / 255.0


def row(images: list[np.ndarray], names: list[str]) -> np.ndarray:
    """One strip: the morph of ``images`` (grey arrays), keyframes black: (H, W, 3) uint8."""
    from shapes_core.artwork_morph import ArtworkMorph
    from shapes_core.morph import Keyframe
    from shapes_core.pipeline import to_output_pixels
    from shapes_core.render.raster import rasterize
    from shapes_core.render.style import RenderStyle
    from shapes_core.topology import extract_artwork

    arts = [extract_artwork(im) for im in images]
    keys = [Keyframe(outline=a.parts[0].outer, name=n, image_size=a.image_size) for a, n in zip(arts, names)]
    morph = ArtworkMorph(keys, arts)
    times = morph.frame_times(N_FRAMES)
    placed = to_output_pixels(morph, morph.outlines(times), (TILE, TILE))
    keyframe = np.isclose(times[:, None], morph.times[None, :]).any(axis=1)
    tiles = []
    for frame, key in zip(placed, keyframe):
        style = RenderStyle(fill="#222222" if key else "#1f4e9c")
        tile = rasterize(morph.layout.split(frame), (TILE, TILE), style)[..., :3]
        tiles.append(np.pad(tile, ((4, 4), (2, 2), (0, 0)), constant_values=255))
    return np.concatenate(tiles, axis=1)


def main() -> None:
    sys.path.insert(1, str(ROOT / "tests"))
    from test_topology_extraction import glyph

    rows = [
        row([glyph(c) for c in "B8O"], list("B8O")),
        row([glyph(c) for c in "ij:"], ["i", "j", "colon"]),
        row([cup(150, 45), cup(120, 62)], ["cup", "mug"]),
    ]
    out = ROOT / "docs" / "glyph-morph-strip.png"
    Image.fromarray(np.concatenate(rows, axis=0)).save(out)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
