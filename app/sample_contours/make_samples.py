"""Write the sample keyframe images (PNG silhouettes) and the outlines they were drawn from.

Run from the repository root: ``python app/sample_contours/make_samples.py``. The output is deterministic.

Each image is one shape of :data:`shapes_core.sample_shapes.SAMPLE_SHAPES`, scaled, turned and placed on its own
canvas (see :data:`SPECS`), drawn antialiased (8 x 8 supersampling, area average), black on white or white on
black, 8-bit grey PNG. ``outlines.json`` holds the exact polygon each image was drawn from, in image pixel
coordinates (x right, y down, the image spans [0, W] x [0, H]) with positive shoelace area on (x, y) as given,
the convention of :func:`shapes_core.contours.extract_contour`.

The module is importable (tests load it by path): :func:`outline_pixels` and :func:`render` rebuild any image.
"""

from __future__ import annotations

import json
import sys
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np
from PIL import Image

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[1]))  # the repository root, for shapes_core

from shapes_core.polygon import signed_area  # noqa: E402
from shapes_core.sample_shapes import SAMPLE_SHAPES  # noqa: E402

N_POINTS = 400
SUPERSAMPLE = 8


@dataclass(frozen=True)
class Spec:
    """How one sample image is drawn.

    Attributes
    ----------
    name : str
        Key of ``SAMPLE_SHAPES``; the image is ``<name>.png``.
    size : tuple of int
        Canvas ``(width, height)`` in pixels.
    centre : tuple of float
        Where the shape's bounding-box centre goes, in pixels.
    radius : float
        Half-extent of the shape in pixels (before turning).
    angle : float
        Turn in degrees, counter-clockwise as seen on screen.
    white_on_black : bool
        Polarity: False draws a black object on white.
    """

    name: str
    size: tuple[int, int]
    centre: tuple[float, float]
    radius: float
    angle: float = 0.0
    white_on_black: bool = False


SPECS: tuple[Spec, ...] = (
    # The seed paper's Fig. 6 keyframes share one 400 x 400 canvas (a morph's frames take the first one's size).
    Spec("rabbit", (400, 400), (200, 205), 165, 0),
    Spec("turtle", (400, 400), (210, 195), 150, -20),
    Spec("bottle", (400, 400), (195, 200), 170, 8),
    Spec("heart", (400, 400), (215, 190), 135, 0),
    # Fig. 7's tissue-like sequence: one canvas, drifting slowly.
    *(Spec(f"blob-{i}", (360, 300), (170 + 4 * i, 148 + 2 * i), 105 + 3 * i, 6 * i) for i in range(1, 7)),
    Spec("hand", (300, 420), (150, 215), 185, -10),
    Spec("fish", (480, 300), (250, 150), 200, 12),
    Spec("bird", (350, 350), (170, 180), 140, 0, white_on_black=True),
    Spec("star", (256, 256), (124, 132), 100, 15, white_on_black=True),
)


def outline_pixels(spec: Spec, n_points: int = N_POINTS) -> np.ndarray:
    """The polygon image ``spec`` is drawn from.

    Parameters
    ----------
    spec : Spec
        Which image.
    n_points : int, default 400
        Number of vertices.

    Returns
    -------
    ndarray of shape (n_points, 2)
        ``(x, y)`` in pixels (x right, y down), positive shoelace area on the numbers as given.
    """
    xy = SAMPLE_SHAPES[spec.name](n_points)
    a = np.deg2rad(spec.angle)
    rot = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    turned = xy @ rot.T * spec.radius
    px = np.column_stack([spec.centre[0] + turned[:, 0], spec.centre[1] - turned[:, 1]])  # y flips
    return px if signed_area(px) > 0 else px[::-1].copy()


def render(spec: Spec) -> np.ndarray:
    """Draw the antialiased silhouette of ``spec``.

    Parameters
    ----------
    spec : Spec
        Which image.

    Returns
    -------
    ndarray of shape (height, width), uint8
        The grey image.
    """
    w, h = spec.size
    s = SUPERSAMPLE
    big = np.zeros((h * s, w * s), np.uint8)
    # Pixel (r, c) of the big canvas covers [c, c+1] x [r, r+1] / s; cv2 puts pixel centres at integers.
    pts = np.round((outline_pixels(spec) * s - 0.5) * 16).astype(np.int32)
    cv2.fillPoly(big, [pts], 255, lineType=cv2.LINE_8, shift=4)
    cover = cv2.resize(big, (w, h), interpolation=cv2.INTER_AREA)
    return cover if spec.white_on_black else 255 - cover


def main(out_dir: Path = HERE) -> None:
    """Write every ``<name>.png`` and ``outlines.json`` into ``out_dir``."""
    outlines = {}
    for spec in SPECS:
        Image.fromarray(render(spec), "L").save(out_dir / f"{spec.name}.png", optimize=True)
        outlines[spec.name] = {
            "image": f"{spec.name}.png",
            "image_size": list(spec.size),
            "white_on_black": spec.white_on_black,
            "points": np.round(outline_pixels(spec), 4).tolist(),
        }
    doc = {"format": "shapemorph-sample-outlines", "version": 1, "outlines": outlines}
    (out_dir / "outlines.json").write_text(json.dumps(doc, separators=(",", ":")) + "\n", encoding="utf-8")
    print(f"wrote {len(SPECS)} images and outlines.json to {out_dir}")


if __name__ == "__main__":
    main()
