"""Morph settings: the knobs of a morph, validated once, shared by the engine, the CLI, the GUI and project files."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields, replace
from typing import Any

from .errors import InvalidOptionError
from .options import BOUNDS, check_bool, check_choice

POSE_MODES = ("keep", "normalize")
DIRECTIONS = ("bisector", "free")
TIMINGS = ("uniform", "distance", "explicit")


@dataclass(frozen=True)
class MorphSettings:
    """How a morph is computed.

    Attributes
    ----------
    n_samples : int
        Points per outline in shape space (32..2000, default 200).
    elastic : bool
        Elastic reparametrisation (dynamic programming) in the alignment, so that features correspond
        (ears go to ears). Off: rotation and starting point only.
    pose : {"keep", "normalize"}
        ``"keep"``: each keyframe sits where it was in its image (centroid, size and orientation are
        interpolated with the same C1 method). ``"normalize"``: every frame centred, same size, aligned.
    directions : {"bisector", "free"}
        Velocity directions of the C1 fit: the paper's bisector rule or the optimal free velocities.
    timing : {"uniform", "distance", "explicit"}
        Keyframe times: 0, 1, 2, ...; spaced by elastic shape distance (constant speed between keyframes
        on average); or the times given with the keyframes.
    loop : bool
        Closed loop: the path returns to the first keyframe, C1 across the wrap.
    max_rotation : float
        Largest turn, in degrees, of the shape's orientation between consecutive keyframes (1..180, default
        45). The alignment picks the best-matching rotation within that range of the keyframes' own
        orientations, so upright keyframes stay roughly upright instead of spinning round when two dissimilar
        shapes happen to match best turned over. 180: any rotation, the best match, as in the paper (use it
        for keyframes that are deliberately turned a lot from one to the next). Used with pose "keep" only:
        normalised frames show the aligned shapes, where the best alignment leaves no turn to limit.
    detail : bool
        Carry every keyframe's own outline at full detail (:mod:`shapes_core.keyframe_detail`): the frame at a
        keyframe's time is that keyframe's outline, thin parts included, and in-between frames blend the
        keyframes' detail over the ``n_samples``-point path. Off: frames have exactly ``n_samples`` points.
    main_part_only : bool
        Morph only each keyframe's main part (its largest piece's outer boundary), as before artwork with
        several parts and holes was morphed (:mod:`shapes_core.artwork_morph`). Off (the default): every
        part and hole of the keyframes is morphed. Read by the pipeline, not by :class:`Morph` itself.
    """

    n_samples: int = 200
    elastic: bool = True
    pose: str = "keep"
    directions: str = "bisector"
    timing: str = "uniform"
    loop: bool = False
    max_rotation: float = 45.0
    detail: bool = True
    main_part_only: bool = False

    def __post_init__(self):
        object.__setattr__(self, "n_samples", BOUNDS["n_samples"].check(self.n_samples))
        object.__setattr__(self, "max_rotation", BOUNDS["max_rotation"].check(self.max_rotation))
        for name in ("elastic", "loop", "detail", "main_part_only"):
            check_bool(getattr(self, name), name)
        for name, allowed in (("pose", POSE_MODES), ("directions", DIRECTIONS), ("timing", TIMINGS)):
            check_choice(getattr(self, name), name, allowed)

    @property
    def rotation_limit(self) -> float | None:
        """The turn limit the keyframe alignment uses, in radians: :attr:`max_rotation` with pose "keep" below
        180 degrees, else None (any rotation)."""
        if self.max_rotation < 180.0 and self.pose == "keep":
            return math.radians(self.max_rotation)
        return None

    def to_dict(self) -> dict:
        """Plain dict (for JSON project files)."""
        return asdict(self)

    @classmethod
    def from_dict(cls, data: dict) -> MorphSettings:
        """Build from a dict, rejecting unknown keys by name."""
        known = [f.name for f in fields(cls)]
        unknown = sorted(set(data) - set(known))
        if unknown:
            raise InvalidOptionError(unknown[0], problem=f"is not a known setting (known: {', '.join(known)})")
        return cls(**data)

    def with_(self, **changes: Any) -> MorphSettings:
        """A copy with some fields changed (validated)."""
        return replace(self, **changes)
