"""Frames of several boundaries: which points of a frame are which boundary, and whether holes stay inside.

A frame of artwork (:class:`~shapes_core.artwork_morph.ArtworkMorph`) is its boundaries' points one after
another, ``(N_1 + ... + N_B, 2)``, so that every export streams it as it streams one outline
(:class:`~shapes_core.export.stream.FrameOutlines`); a :class:`BoundaryLayout` goes with the frames and says
where each boundary begins, whether it is an outer boundary or a hole, and which part a hole belongs to. This
module imports nothing of the morph, so the exporters and the renderer can read layouts.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import InvalidInputError


@dataclass(frozen=True)
class BoundaryLayout:
    """What the boundaries of an artwork frame are: a frame is ``(N_1 + ... + N_B, 2)``, boundary ``b`` its
    ``counts[b]`` points from ``offsets[b]``, its role ``roles[b]``.

    Attributes
    ----------
    counts : tuple of int
        Points of each boundary (N_b >= 3).
    roles : tuple of {"outer", "hole"}
    parents : tuple of int or None
        A hole's part (the index of its outer boundary); None for an outer boundary.
    """

    counts: tuple[int, ...]
    roles: tuple[str, ...]
    parents: tuple[int | None, ...]

    def __post_init__(self) -> None:
        if not (len(self.counts) == len(self.roles) == len(self.parents)) or not self.counts:
            raise InvalidInputError("a boundary layout needs one count, role and parent per boundary")
        if any(int(c) < 3 for c in self.counts):
            raise InvalidInputError(f"every boundary needs at least 3 points; got {list(self.counts)}")
        for b, (role, parent) in enumerate(zip(self.roles, self.parents)):
            if role not in ("outer", "hole"):
                raise InvalidInputError(f"boundary {b + 1} has role {role!r}, not 'outer' or 'hole'")
            if (role == "hole") != (parent is not None):
                raise InvalidInputError(f"boundary {b + 1}: a hole needs its part, an outer boundary has none")
            if parent is not None and not (0 <= parent < len(self.roles) and self.roles[parent] == "outer"):
                raise InvalidInputError(f"boundary {b + 1}'s part {parent!r} is not an outer boundary")

    @property
    def n_boundaries(self) -> int:
        """B."""
        return len(self.roles)

    @property
    def n_points(self) -> int:
        """Points of a frame, all boundaries together."""
        return int(sum(self.counts))

    @property
    def offsets(self) -> np.ndarray:
        """Where each boundary begins in a frame, shape (B + 1,) (the last is :attr:`n_points`)."""
        return np.concatenate([[0], np.cumsum(self.counts)]).astype(int)

    def split(self, frame: np.ndarray) -> list[np.ndarray]:
        """A frame ``(..., n_points, 2)`` as its boundaries ``(..., N_b, 2)``."""
        o = self.offsets
        return [frame[..., o[b] : o[b + 1], :] for b in range(self.n_boundaries)]

    def as_dict(self) -> dict:
        """The layout as JSON-ready values."""
        return {"counts": [int(c) for c in self.counts], "roles": list(self.roles), "parents": list(self.parents)}

    @classmethod
    def from_dict(cls, data: object) -> BoundaryLayout:
        """The layout :meth:`as_dict` wrote (an outlines file's), or :class:`InvalidInputError`."""
        if not isinstance(data, dict) or not {"counts", "roles", "parents"} <= set(data):
            raise InvalidInputError("a boundary layout needs 'counts', 'roles' and 'parents'")
        try:
            counts = tuple(int(c) for c in data["counts"])
            parents = tuple(None if p is None else int(p) for p in data["parents"])
            roles = tuple(str(r) for r in data["roles"])
        except (TypeError, ValueError):
            raise InvalidInputError("a boundary layout's counts and parents must be integers") from None
        return cls(counts, roles, parents)


def holes_outside(frames: np.ndarray, layout: BoundaryLayout) -> np.ndarray:
    """Per frame of ``frames`` ``(T, n_points, 2)`` (boundaries as ``layout`` says): whether a point of a hole
    lies outside its part's outer boundary (a hole shrunk to a point, absent from the frame, never does)."""
    b = layout.split(frames)
    out = np.zeros(frames.shape[0], bool)
    for i, parent in enumerate(layout.parents):
        if parent is not None:
            shown = np.ptp(b[i], axis=1).max(axis=-1) > 0
            out |= shown & ~np.all(points_inside(b[i], b[parent]), axis=1)
    return out


def points_inside(points: np.ndarray, polygons: np.ndarray) -> np.ndarray:
    """Whether each point lies inside its frame's polygon (a point on an edge may count either way).

    Parameters
    ----------
    points : ndarray (T, P, 2)
    polygons : ndarray (T, M, 2)
        Closed polygons (the last point joins the first).

    Returns
    -------
    ndarray of bool, shape (T, P)

    Notes
    -----
    One call of matplotlib's compiled point-in-polygon test per frame: for 120 frames of 600 points against
    560 edges it takes 0.24 s, where the crossing count broadcast over (frames, points, edges) in numpy takes
    3.4 s (it computes every point against every edge).
    """
    from matplotlib.path import Path as PolygonPath

    points, polygons = np.asarray(points, float), np.asarray(polygons, float)
    out = np.zeros(points.shape[:2], bool)
    for k in range(points.shape[0]):
        if np.ptp(polygons[k], axis=0).max() > 0:  # a boundary shrunk to a point contains nothing
            out[k] = PolygonPath(polygons[k]).contains_points(points[k])
    return out


__all__ = ["BoundaryLayout", "holes_outside", "points_inside"]
