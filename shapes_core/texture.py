"""The picture morph: every keyframe's image warped along the elastic correspondence and blended (``fill="image"``).

For a frame at time t with outline ``F`` (output pixels, the dense outline the frame is drawn with) and keyframe
i with outline ``S_i`` (its own image's pixels, at the same points: point k of ``F`` corresponds to point k of
``S_i``; :mod:`shapes_core.detail`):

* **Warp.** Each output pixel ``x`` inside the frame gets mean-value coordinates ``lambda_k(x)`` with respect to
  ``F`` (Floater 2003: smooth inside any simple polygon, linear on its edges, and with linear precision), and is
  sent to ``sum_k lambda_k(x) S_i[k]`` in keyframe i's image, which ``cv2.remap`` samples. The coordinates
  are computed on a coarse grid (:data:`GRID_STEP` pixels), for at most :data:`WARP_POINTS` of the outline's
  points, and interpolated bilinearly: the map is smooth inside, and where it is affine (a keyframe frame:
  the identity) the interpolation is exact.
* **Blend.** The warped images are mixed with :func:`~shapes_core.detail.blend_weights` (a C1 partition of
  unity: exactly keyframe i at its own time, no jump in rate of change at a keyframe), each premultiplied by
  its own silhouette's coverage and the mix divided by the mixed coverage, so the background of a keyframe
  image never bleeds in. The frame's own silhouette (the dense outline, antialiased) is the alpha that puts
  the picture over the background.

At a keyframe's time the frame is that keyframe's image inside its silhouette (pose "keep", output size the
image's): the map is the identity.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from typing import TYPE_CHECKING

import cv2
import numpy as np

from .raster import rasterize
from .render import RenderStyle

if TYPE_CHECKING:
    from .morph import Morph

#: spacing in output pixels of the grid on which the mean-value coordinates are computed
GRID_STEP = 8
#: at most this many of the outline's points define the warp (every k-th: the cost is grid points x these)
WARP_POINTS = 256
#: grid points whose coordinates are computed in one vectorised block (bounds the memory: points x samples)
BLOCK = 4096


def mean_value_coordinates(points: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    """Mean-value coordinates of ``points`` (K, 2) with respect to a closed ``polygon`` (N, 2): shape (K, N).

    Rows sum to one and reproduce the point: ``coords @ polygon == points`` (linear precision). A point on an
    edge gets the edge's linear interpolation, a point on a vertex that vertex's unit row (the formula is
    singular there: pixel centres do fall on the edges of traced outlines).
    """
    d = polygon[None, :, :] - points[:, None, :]  # (K, N, 2)
    r = np.hypot(d[..., 0], d[..., 1])
    d_next = np.roll(d, -1, axis=1)
    r_next = np.roll(r, -1, axis=1)
    cross = d[..., 0] * d_next[..., 1] - d[..., 1] * d_next[..., 0]
    dot = (d * d_next).sum(axis=-1)
    with np.errstate(divide="ignore", invalid="ignore"):
        tan_half = cross / (r * r_next + dot)  # tan(alpha_k / 2), alpha_k the angle at the point of edge k
        tan_half = np.where(np.isfinite(tan_half), tan_half, 0.0)
        w = (np.roll(tan_half, 1, axis=1) + tan_half) / r
    w = np.where(np.isfinite(w), w, 0.0)
    total = w.sum(axis=1, keepdims=True)
    coords = w / np.where(np.abs(total) > 1e-300, total, 1.0)
    # a point on an edge (an angle of pi: the formula divides by zero) is the edge's linear interpolation
    scale = r * r_next
    on_edge = (np.abs(cross) <= 1e-12 * np.maximum(scale, 1e-300)) & (dot < 0)
    rows, edges = np.nonzero(on_edge)
    if rows.size:
        n = polygon.shape[0]
        coords[rows] = 0.0
        t = r[rows, edges] / (r[rows, edges] + r_next[rows, edges])
        coords[rows, edges] = 1.0 - t
        coords[rows, (edges + 1) % n] = t
    on_vertex = r < 1e-9
    hit = np.flatnonzero(on_vertex.any(axis=1))
    if hit.size:
        coords[hit] = on_vertex[hit].astype(float)
    return coords


def warp_maps(
    frame_outline: np.ndarray, source_outline: np.ndarray, box: tuple, needed: np.ndarray | None = None
) -> tuple:
    """``cv2.remap`` maps over ``box`` = ``(x0, y0, x1, y1)`` (output pixels) sending ``frame_outline`` onto
    ``source_outline`` (both (N, 2), in correspondence): float32 arrays of shape (y1 - y0, x1 - x0).

    ``needed`` (bool, the box's shape): only the pixels whose map matters (inside the frame's silhouette);
    the coordinates are then computed only on the grid cells around them (elsewhere the map is left as the
    identity)."""
    x0, y0, x1, y1 = box
    gx = np.arange(x0, x1 + GRID_STEP, GRID_STEP, dtype=float)
    gy = np.arange(y0, y1 + GRID_STEP, GRID_STEP, dtype=float)
    grid = np.stack(np.meshgrid(gx + 0.5, gy + 0.5), axis=-1).reshape(-1, 2)  # pixel centres
    mapped = grid.copy()
    todo = np.arange(len(grid))
    if needed is not None:
        # a grid point matters when a needed pixel lies in one of the four cells around it
        near = cv2.dilate(needed.astype(np.uint8), np.ones((2 * GRID_STEP + 1, 2 * GRID_STEP + 1), np.uint8))
        iy = np.clip((gy - y0).astype(int), 0, near.shape[0] - 1)
        ix = np.clip((gx - x0).astype(int), 0, near.shape[1] - 1)
        todo = np.flatnonzero(near[np.ix_(iy, ix)].ravel())
    for lo in range(0, len(todo), BLOCK):
        rows = todo[lo : lo + BLOCK]
        mapped[rows] = mean_value_coordinates(grid[rows], frame_outline) @ source_outline
    coarse = (mapped - 0.5).reshape(len(gy), len(gx), 2).astype(np.float32)  # to OpenCV's pixel-centre indices
    # bilinear up-sampling of the coarse map: pixel (x, y) of the box lies at (x - x0) / GRID_STEP on the grid
    fx = (np.arange(x1 - x0, dtype=np.float32)) / GRID_STEP
    fy = (np.arange(y1 - y0, dtype=np.float32)) / GRID_STEP
    map_gx, map_gy = np.meshgrid(fx, fy)
    map_x = cv2.remap(coarse[..., 0], map_gx, map_gy, cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)
    map_y = cv2.remap(coarse[..., 1], map_gx, map_gy, cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)
    return map_x, map_y


class TexturePainter:
    """Frames of a morph filled with its keyframes' pictures (see the module docstring).

    Parameters
    ----------
    images : sequence of ndarray (H_i, W_i, 3) uint8
        The keyframe images, as the outlines were extracted from them (mirrored ones mirrored).
    sources : sequence of ndarray (P, 2)
        Each keyframe's outline in its image's pixels, at the frames' points.
    masks : sequence of ndarray (H_i, W_i) float32
        Each keyframe's silhouette coverage in its image (0..1).
    frames : ndarray (F, P, 2)
        The frames' outlines as drawn, in output pixels (their silhouettes are the picture's alpha), in
        correspondence with ``sources``.
    weights : ndarray (F, n)
        Keyframe weights per frame (:func:`~shapes_core.detail.blend_weights`).
    size : tuple of int
        Output ``(W, H)``.
    background : tuple or None
        RGBA background (None: transparent).
    """

    def __init__(
        self,
        images: Sequence[np.ndarray],
        sources: Sequence[np.ndarray],
        masks: Sequence[np.ndarray],
        frames: np.ndarray,
        weights: np.ndarray,
        size: tuple[int, int],
        background: tuple[int, int, int, int] | None,
    ):
        self.images = [np.asarray(im, np.float32) for im in images]
        self.premultiplied = [im * m[..., None] for im, m in zip(self.images, masks)]
        self.masks = [np.asarray(m, np.float32) for m in masks]
        self.sources, self.frames = sources, frames
        self.weights, self.size, self.background = weights, size, background

    def frame(self, k: int) -> np.ndarray:
        """Frame ``k`` as straight RGBA uint8 (H, W, 4)."""
        w, h = self.size
        cover_style = RenderStyle(fill="#000000", background=None)
        alpha = rasterize(self.frames[k], (w, h), cover_style)[..., 3].astype(np.float32) / 255.0
        rgb = np.zeros((h, w, 3), np.float32)
        lo = np.floor(self.frames[k].min(axis=0)).astype(int) - 2
        hi = np.ceil(self.frames[k].max(axis=0)).astype(int) + 2
        x0, y0 = max(int(lo[0]), 0), max(int(lo[1]), 0)
        x1, y1 = min(int(hi[0]), w), min(int(hi[1]), h)
        if x1 > x0 and y1 > y0:
            needed = alpha[y0:y1, x0:x1] > 0
            colour = np.zeros((y1 - y0, x1 - x0, 3), np.float32)
            cover = np.zeros((y1 - y0, x1 - x0), np.float32)
            every = max(1, int(np.ceil(self.frames.shape[1] / WARP_POINTS)))
            for i in np.flatnonzero(self.weights[k] > 1e-9).tolist():
                frame, source = self.frames[k][::every], self.sources[i][::every]
                map_x, map_y = warp_maps(frame, source, (x0, y0, x1, y1), needed)
                weight = float(self.weights[k, i])
                colour += weight * cv2.remap(self.premultiplied[i], map_x, map_y, cv2.INTER_LINEAR)
                cover += weight * cv2.remap(self.masks[i], map_x, map_y, cv2.INTER_LINEAR)
            inside = cover > 1e-4
            colour[inside] /= cover[inside][:, None]
            rgb[y0:y1, x0:x1] = colour
        return _over(rgb, alpha, self.background)

    def frames_at(self, indices: np.ndarray) -> Iterator[np.ndarray]:
        """The frames ``indices``, one at a time."""
        for k in indices:
            yield self.frame(int(k))


def _over(rgb: np.ndarray, alpha: np.ndarray, background) -> np.ndarray:
    """The picture ``rgb`` with coverage ``alpha`` over ``background`` (RGBA or None), straight RGBA uint8."""
    h, w = alpha.shape
    a = alpha[..., None]
    if background is None:
        out_rgb, out_a = rgb, a
    else:
        bg = np.asarray(background, np.float32)
        bg_a = bg[3] / 255.0
        out_a = a + bg_a * (1 - a)
        out_rgb = (rgb * a + bg[:3] * bg_a * (1 - a)) / np.maximum(out_a, 1e-6)
    out = np.empty((h, w, 4), np.uint8)
    out[..., :3] = np.clip(np.rint(out_rgb), 0, 255)
    out[..., 3] = np.clip(np.rint(out_a[..., 0] * 255), 0, 255)
    out[out[..., 3] == 0] = 0
    return out


def texture_painter(
    morph: Morph,
    images: Sequence[np.ndarray],
    times: np.ndarray,
    frames: np.ndarray,
    size: tuple[int, int],
    background: tuple[int, int, int, int] | None,
) -> TexturePainter:
    """A :class:`TexturePainter` for ``morph``'s frames at ``times``.

    ``frames`` are those frames' outlines as the export draws them (``morph.outlines(times)`` mapped to output
    pixels by :func:`shapes_core.pipeline.to_output_pixels`); ``images`` are the keyframes' images (H, W, 3)
    uint8.
    """
    cover_style = RenderStyle(fill="#000000", background=None)
    masks = [
        rasterize(outline, (im.shape[1], im.shape[0]), cover_style)[..., 3].astype(np.float32) / 255.0
        for outline, im in zip(morph.chain.outlines, images)
    ]
    sources = list(morph.keyframe_image_outlines())
    return TexturePainter(images, sources, masks, frames, morph.keyframe_weights(times), size, background)


__all__ = ["WARP_POINTS", "GRID_STEP", "TexturePainter", "mean_value_coordinates", "texture_painter", "warp_maps"]
