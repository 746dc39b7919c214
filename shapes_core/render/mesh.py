"""The warp of a keyframe's picture: a triangle mesh over its silhouette, whose corners follow a frame's outline.

A mesh covers keyframe i's silhouette: the corners of a grid of :data:`GRID_STEP`-pixel cells (larger for large
images: :data:`MESH_CELLS` along the longer side) within a cell of the silhouette, two triangles a cell. Each
corner ``g`` has mean-value coordinates ``lambda_k(g)`` with respect to the keyframe's outline ``S_i``
(:func:`shapes_core.polygon.mean_value_coordinates`: smooth inside any simple polygon, linear on its edges, with
linear precision), computed once per keyframe for at most :data:`WARP_POINTS` of the outline's points. In a
frame whose outline ``F`` corresponds to ``S_i`` point for point, the corner goes to ``sum_k lambda_k(g) F[k]``
(a matrix product, :meth:`SourceMesh.corners_in`). Where the map is affine (a keyframe frame: the identity)
the mesh reproduces it exactly.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from ..polygon import mean_value_coordinates
from .raster import coverage

#: spacing in keyframe-image pixels of the mesh's grid (at least)
GRID_STEP = 8
#: a large image's mesh has this many cells along its longer side (the cost grows with the cells, not pixels)
MESH_CELLS = 128
#: mesh corners whose coordinates are computed in one vectorised block (bounds the memory: corners x points)
BLOCK = 4096
#: at most this many of the outline's points define the warp (every k-th: the cost is mesh corners x these)
WARP_POINTS = 256


@dataclass(frozen=True)
class SourceMesh:
    """A keyframe's mesh (see the module docstring): corners in its image's pixels, their mean-value
    coordinates with respect to its (thinned) outline, and the triangles as corner indices."""

    corners: np.ndarray  # (G, 2) float64
    coords: np.ndarray  # (G, M) float32, rows sum to one
    triangles: np.ndarray  # (T * 3,) int32
    every: int  # the outline's every-th point defines the warp
    step: int  # the grid's cell size in image pixels

    def corners_in(self, frame_outline: np.ndarray) -> np.ndarray:
        """Where the corners go in a frame whose outline (P, 2) corresponds to the keyframe's: (G, 2)."""
        return self.coords @ np.asarray(frame_outline[:: self.every], np.float32)


def source_mesh(outline: np.ndarray, shape: tuple[int, int], step: int | None = None) -> SourceMesh:
    """The mesh of a keyframe: every grid cell within one cell of the outline's silhouette.

    Parameters
    ----------
    outline : ndarray of shape (P, 2)
        The keyframe's outline in its image's pixels, at the frames' points.
    shape : tuple of int
        The image's ``(H, W)``.
    step : int, optional
        The grid's cell size in pixels. Default :data:`GRID_STEP`, or a :data:`MESH_CELLS`-th of the image's
        longer side for large images.

    Returns
    -------
    SourceMesh
    """
    h, w = shape
    if step is None:
        step = max(GRID_STEP, int(np.ceil(max(h, w) / MESH_CELLS)))
    every = max(1, int(np.ceil(len(outline) / WARP_POINTS)))
    nx, ny = int(np.ceil(w / step)) + 1, int(np.ceil(h / step)) + 1
    inside = coverage(np.asarray(outline, float), (w, h)) > 0
    touched = np.zeros((ny - 1, nx - 1), np.uint8)
    ys, xs = np.nonzero(inside)
    touched[ys // step, xs // step] = 1
    cy, cx = np.nonzero(cv2.dilate(touched, np.ones((3, 3), np.uint8)))
    a = cy * nx + cx
    quads = np.stack([a, a + 1, a + nx + 1, a, a + nx + 1, a + nx], axis=1).reshape(-1)
    used, triangles = np.unique(quads, return_inverse=True)
    corners = np.stack([used % nx, used // nx], axis=1).astype(float) * step
    warp_outline = np.asarray(outline, float)[::every]
    coords = np.empty((len(corners), len(warp_outline)), np.float32)
    for lo in range(0, len(corners), BLOCK):  # blocks bound the temporaries (corners x outline points)
        coords[lo : lo + BLOCK] = mean_value_coordinates(corners[lo : lo + BLOCK], warp_outline)
    return SourceMesh(corners, coords, triangles.astype(np.int32), every, step)


__all__ = ["GRID_STEP", "MESH_CELLS", "WARP_POINTS", "SourceMesh", "source_mesh"]
