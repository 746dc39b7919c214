"""Draw ``docs/picture-morph-strip.png``: the picture morph (``--fill image``) of the sample keyframes, each
filled with a drawn colour pattern, as a strip of 9 frames.

Run ``.venv/bin/python docs/make_picture_strip.py``; it runs ``shapemorph batch`` as a user would.
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import numpy as np
from PIL import Image

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from app.cli import main as shapemorph  # noqa: E402
from app.cli import sample_keyframe_paths  # noqa: E402


def textured(path: Path, out: Path) -> Path:
    """The sample keyframe at ``path`` with its silhouette filled by a colour pattern (none of it near white,
    which the extraction would take for background), on white."""
    grey = np.asarray(Image.open(path).convert("L"))
    yy, xx = np.mgrid[0 : grey.shape[0], 0 : grey.shape[1]]
    pattern = np.stack([80 + 75 * np.sin(xx / 7.0), 80 + 75 * np.sin(yy / 7.0), 80 + 75 * np.sin((xx + yy) / 11.0)], -1)
    image = np.full(grey.shape + (3,), 255, np.uint8)
    image[grey < 128] = pattern[grey < 128].astype(np.uint8)
    Image.fromarray(image).save(out)
    return out


def picture_strip(keys: list[Path], out: Path, n_frames: int, *options: str) -> None:
    """``shapemorph batch KEYS --fill image --frames n_frames OPTIONS`` into a temporary folder, its frames
    side by side in ``out``."""
    with tempfile.TemporaryDirectory() as tmp:
        frames = Path(tmp) / "frames"
        args = ["batch", *map(str, keys), "-o", str(frames), "--fill", "image", "--frames", str(n_frames)]
        if shapemorph([*args, *options, "--quiet"]) != 0:
            raise SystemExit("shapemorph batch failed")
        tiles = [np.asarray(Image.open(p).convert("RGB")) for p in sorted(frames.glob("frame-*.png"))]
    Image.fromarray(np.concatenate(tiles, axis=1)).save(out)
    print(f"wrote {out}")


def main(out: Path = ROOT / "docs" / "picture-morph-strip.png", n_frames: int = 9, tile: int = 200) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        keys = [textured(p, Path(tmp) / f"key{i}.png") for i, p in enumerate(sample_keyframe_paths())]
        picture_strip(keys, out, n_frames, "--size", f"{tile}x{tile}")


if __name__ == "__main__":
    main()
