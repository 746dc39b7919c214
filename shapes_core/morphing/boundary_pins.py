"""Correspondence pins of artwork: each pin goes to the part or hole it lies on, and pairs them.

A pin of a keyframe pairs a point of its outline with a point of the next keyframe's
(:class:`~shapes_core.morph.Keyframe`). With several parts and holes, each end lies on one boundary: the
nearest one (:func:`pinned_boundaries`). A pin thus says which boundary becomes which: :func:`pin_pairs`
gives those pairs to the matching as pairs the user asked for
(:func:`~shapes_core.morphing.boundary_matching.match_boundaries`'s ``forced``), and :func:`route_pins` hands
each pin to the track of its boundary, whose morph passes through it.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike

from ..errors import InvalidInputError
from ..polygon import nearest_fractions
from ..topology import Artwork, BoundaryRef
from .boundary_matching import ForcedPair


def nearest_boundary(art: Artwork, points: np.ndarray) -> list[BoundaryRef]:
    """The boundary of ``art`` nearest to each of ``points`` (m, 2)."""
    refs = art.refs()
    distances = np.stack([nearest_fractions(np.asarray(xy, float), points)[1] for _, xy in refs])
    return [refs[int(i)][0] for i in np.argmin(distances, axis=0)]


def pinned_boundaries(pins: np.ndarray, a: Artwork, b: Artwork, where: str) -> list[ForcedPair]:
    """For each pin ``(m, 2, 2)`` of keyframe A to keyframe B, the boundaries its two ends lie on.

    Raises
    ------
    InvalidInputError
        A pin joins an outer boundary to a hole (``where`` names the keyframe).
    """
    pins = np.asarray(pins, float).reshape(-1, 2, 2)
    ends = list(zip(nearest_boundary(a, pins[:, 0]), nearest_boundary(b, pins[:, 1])))
    for j, (x, y) in enumerate(ends):
        if (x[1] is None) != (y[1] is None):
            raise InvalidInputError(f"{where}: pin {j + 1} joins an outer boundary to a hole")
    return list(ends)


def pin_pairs(pinned: Sequence[ForcedPair], given: Sequence[ForcedPair] = ()) -> list[ForcedPair]:
    """The pairs the pins ask for (each once), after the pairs ``given``; a pin on a boundary that ``given``
    names already adds nothing (the pairing given wins; :func:`route_pins` then reports the pin)."""
    named_a = {x for x, _ in given if x is not None}
    named_b = {y for _, y in given if y is not None}
    out = list(given)
    for x, y in pinned:
        if (x, y) not in out and x not in named_a and y not in named_b:
            out.append((x, y))
            named_a.add(x)  # type: ignore[arg-type]
            named_b.add(y)  # type: ignore[arg-type]
    return out


def route_pins(
    pins: np.ndarray, pinned: Sequence[ForcedPair], members_here: Sequence, members_next: Sequence, where: str
) -> list[np.ndarray | None]:
    """Each track's pins of this keyframe: the pins whose two ends lie on the track's boundaries here and in
    the next keyframe (``members_here[t]``, ``members_next[t]``), or None.

    Raises
    ------
    InvalidInputError
        A pin whose two boundaries do not become one another (a pairing given says otherwise).
    """
    pins = np.asarray(pins, float).reshape(-1, 2, 2)
    out: list[list[np.ndarray]] = [[] for _ in members_here]
    for j, (x, y) in enumerate(pinned):
        track = next((t for t, (m, n) in enumerate(zip(members_here, members_next)) if m == x and n == y), None)
        if track is None:
            raise InvalidInputError(f"{where}: pin {j + 1} joins two boundaries that the pairing keeps apart")
        out[track].append(pins[j])
    return [np.stack(p) if p else None for p in out]


def artwork_pins_problem(a: Artwork, b: Artwork, pins: np.ndarray) -> str | None:
    """Why ``pins`` (m, 2, 2) between two keyframes of artwork cannot be honoured, or None: an outer boundary
    pinned to a hole, one boundary pinned to two, or the pins of one pair of boundaries crossing or coinciding
    (:func:`~shapes_core.shape_space.pins.pins_problem`). What an editor asks before it accepts a pin."""
    from ..shape_space.pins import pins_problem

    pins = np.asarray(pins, float).reshape(-1, 2, 2)
    if len(pins) == 0:
        return None
    ends = list(zip(nearest_boundary(a, pins[:, 0]), nearest_boundary(b, pins[:, 1])))
    partner_of_a: dict[BoundaryRef, BoundaryRef] = {}
    partner_of_b: dict[BoundaryRef, BoundaryRef] = {}
    for j, (x, y) in enumerate(ends):
        if (x[1] is None) != (y[1] is None):
            return f"pin {j + 1} joins an outer boundary to a hole"
        if partner_of_a.setdefault(x, y) != y or partner_of_b.setdefault(y, x) != x:
            return f"pin {j + 1} pins a boundary to a second one (each part or hole becomes one other)"
    outlines_a, outlines_b = dict(a.refs()), dict(b.refs())
    for x, y in partner_of_a.items():
        group = np.array([pins[j] for j, end in enumerate(ends) if end == (x, y)])
        problem = pins_problem(outlines_a[x], outlines_b[y], group)
        if problem:
            return problem
    return None


def snap_to_boundaries(art: Artwork, point: ArrayLike) -> tuple[np.ndarray, float]:
    """The point of any boundary of ``art`` nearest ``point`` (2,), and its distance."""
    from ..shape_space.pins import snap_to_outline

    best = min((snap_to_outline(xy, point) for _, xy in art.refs()), key=lambda found: found[1])
    return best[0], best[1]


__all__ = [
    "artwork_pins_problem",
    "nearest_boundary",
    "pin_pairs",
    "pinned_boundaries",
    "route_pins",
    "snap_to_boundaries",
]
