"""Draw ``docs/photo-morph-strip.png``: the picture morph of three photo-like keyframes of one object.

The object is a toy fish "photographed" as the COIL image sets are: lit from the upper left, shaded as a
smooth dome, with stripes and an eye, on a dark background with sensor noise; the poses turn it and swing
its tail (each pose is the same photo warped, so its shading and paint go with the object). Run
``.venv/bin/python docs/make_photo_strip.py``; it runs ``shapemorph batch`` with ``--fill image``, as a user
would, and puts the three keyframes and the in-between frames in one strip.
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import cv2
import numpy as np
from PIL import Image

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

sys.path.insert(0, str(ROOT / "docs"))

from make_picture_strip import picture_strip  # noqa: E402

SIZE = 320


def fish_mask() -> np.ndarray:
    """The fish's silhouette (bool, SIZE x SIZE): an elliptic body, a forked tail and a dorsal fin."""
    yy, xx = np.mgrid[0:SIZE, 0:SIZE] + 0.5
    body = ((xx - 170) / 95) ** 2 + ((yy - 160) / 55) ** 2 <= 1
    tail = (xx > 55) & (xx < 95) & (np.abs(yy - 160) < (95 - xx) * 1.1 + 8) & (np.abs(yy - 160) > (xx - 55) * 0.6 - 6)
    fin = (yy < 120) & (yy > 85) & (xx > 140) & (xx < 200) & (yy > 120 - (200 - xx) * 0.6)
    return body | tail | fin


def photo(rng: np.random.Generator) -> np.ndarray:
    """The object lit and painted, on a dark noisy background: RGB uint8."""
    mask = fish_mask()
    depth = cv2.distanceTransform(mask.astype(np.uint8), cv2.DIST_L2, 5)
    height = np.sqrt(np.clip(depth * (60 - np.minimum(depth, 30)), 0, None))
    gy, gx = np.gradient(cv2.GaussianBlur(height, (0, 0), 2.0))
    normal = np.dstack([-gx, -gy, np.ones_like(gx)])
    normal /= np.linalg.norm(normal, axis=2, keepdims=True)
    light = np.array([-0.5, -0.6, 0.62]) / np.linalg.norm([-0.5, -0.6, 0.62])
    lambert = np.clip(normal @ light, 0, 1)
    specular = np.clip(normal @ (light + [0, 0, 1]) / np.linalg.norm(light + [0, 0, 1]), 0, 1) ** 40
    yy, xx = np.mgrid[0:SIZE, 0:SIZE]
    paint = np.empty((SIZE, SIZE, 3))
    paint[:] = (235, 120, 30)  # orange
    stripes = (np.sin((xx + 0.35 * yy) / 9.0) > 0.55) & (xx > 110)
    paint[stripes] = (245, 235, 220)
    eye = (xx - 235) ** 2 + (yy - 148) ** 2
    paint[eye <= 130] = (250, 250, 250)
    paint[eye <= 40] = (15, 15, 20)
    shaded = paint * (0.25 + 0.75 * lambert[..., None]) + 255 * 0.5 * specular[..., None]
    background = 18 + 6 * rng.standard_normal((SIZE, SIZE, 3))
    out = np.where(mask[..., None], shaded + 3 * rng.standard_normal((SIZE, SIZE, 3)), background)
    return np.clip(out, 0, 255).astype(np.uint8)


def posed(image: np.ndarray, angle: float, scale: float, swing: float) -> np.ndarray:
    """``image`` turned by ``angle`` degrees and scaled about its centre, its tail swung by ``swing`` px."""
    yy, xx = np.mgrid[0:SIZE, 0:SIZE].astype(np.float32)
    turn = cv2.getRotationMatrix2D((SIZE / 2, SIZE / 2), angle, scale)
    inverse = cv2.invertAffineTransform(turn)
    sx = inverse[0, 0] * xx + inverse[0, 1] * yy + inverse[0, 2]
    sy = inverse[1, 0] * xx + inverse[1, 1] * yy + inverse[1, 2]
    sy = sy - swing * np.clip((150 - sx) / 100, 0, None) ** 2  # the nearer the tail, the more it swings
    return cv2.remap(
        image, sx.astype(np.float32), sy.astype(np.float32), cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE
    )


def main(out: Path = ROOT / "docs" / "photo-morph-strip.png", n_frames: int = 9) -> None:
    rng = np.random.default_rng(7)
    base = photo(rng)
    poses = [posed(base, 0, 1.0, 0), posed(base, 28, 0.92, 30), posed(base, -12, 1.05, -35)]
    with tempfile.TemporaryDirectory() as tmp:
        keys = []
        for i, image in enumerate(poses):
            keys.append(Path(tmp) / f"fish-{i + 1}.png")
            Image.fromarray(image).save(keys[-1])
        picture_strip(keys, out, n_frames, "--background", "#121212")


if __name__ == "__main__":
    main()
