"""Which boundary of one keyframe becomes which of the next: parts to parts, holes to holes.

Two keyframes with several parts and holes (:class:`~shapes_core.topology.Artwork`) are matched in two
assignments (:func:`scipy.optimize.linear_sum_assignment`): first the parts, by their outer boundaries, then,
within each matched pair of parts, their holes. The cost of a pair combines

* the **elastic shape distance** of the two boundaries (:meth:`ShapeSpace.distance`, invariant to pose),
* their **position** in their artwork: centroid relative to the artwork's centroid, over the artwork's size,
* their **size** in their artwork: log of the boundary's size over the artwork's,

so that a glyph moved or scaled as a whole is matched as it was, and the upper hole of a B goes to the upper
hole of an 8. A boundary may also stay unpaired at :data:`UNPAIRED_COST` (the assignment has a "nobody"
column and row for each): a part or hole without a partner then grows from, or shrinks to, a point
(:attr:`BoundaryPair.anchor`): where it would be in the other keyframe (at its offset from the nearest part
that has a partner, scaled as that one is), and for a hole inside its part's partner.

The user's pairing (``forced``: a project keyframe's ``boundary_pairs``) comes first: each pair given is
made (a hole pair makes its parts' pair too), each boundary given without a partner stays unpaired, and the
assignment matches the others.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment

from ..errors import InvalidInputError
from ..polygon import area_centroid, signed_area
from ..shape_space import ShapeSpace
from ..topology import Artwork, BoundaryRef, Part

#: weight of the position term (a displacement of the artwork's whole size costs this much)
POSITION_WEIGHT = 1.0
#: weight of the size term (a factor e of relative size costs this much)
SIZE_WEIGHT = 0.5
#: cost of leaving a boundary without a partner (pairs dearer than twice this are not made)
UNPAIRED_COST = 1.0
#: samples of the shape space the distances are computed in (a coarse, fast comparison)
MATCH_SAMPLES = 64
#: a cost no assignment takes
_NEVER = 1e9
#: with more boundaries than this on a side, each is compared by shape only with this many nearest partners
CANDIDATES = 4

#: a pairing the user asked for: this keyframe's boundary and the next one's (None: it vanishes / appears)
ForcedPair = tuple[BoundaryRef | None, BoundaryRef | None]


@dataclass(frozen=True)
class BoundaryPair:
    """One boundary's way from keyframe A to keyframe B.

    Attributes
    ----------
    part_a, part_b : int or None
        The part in A and in B (None: the part appears in B, or vanishes after A).
    hole_a, hole_b : int or None
        The hole within that part (None for an outer boundary, or where the hole has no partner).
    anchor : ndarray (2,) or None
        Where an unpaired boundary grows from (it is only in B) or shrinks to (only in A), in the other
        keyframe's image coordinates; None for a pair.
    cost : float
        The pair's cost, or :data:`UNPAIRED_COST`.
    """

    part_a: int | None
    part_b: int | None
    hole_a: int | None = None
    hole_b: int | None = None
    anchor: np.ndarray | None = None
    cost: float = 0.0

    @property
    def role(self) -> str:
        """``"outer"`` or ``"hole"``."""
        return "outer" if self.hole_a is None and self.hole_b is None else "hole"

    @property
    def paired(self) -> bool:
        """Whether the boundary is in both keyframes."""
        return self.anchor is None


@dataclass(frozen=True)
class _Frame:
    """An artwork's reference: centroid and size (root of the area it covers)."""

    centre: np.ndarray
    size: float

    @classmethod
    def of(cls, art: Artwork) -> _Frame:
        outers = [p.outer for p in art.parts]
        areas = np.array([_area(o) for o in outers])
        holes = sum(_area(h) for p in art.parts for h in p.holes)
        centre = np.sum([a * _centroid(o) for a, o in zip(areas, outers)], axis=0) / areas.sum()
        return cls(centre, float(np.sqrt(max(areas.sum() + holes, 1e-12))))

    def place(self, xy: np.ndarray) -> np.ndarray:
        return (np.asarray(xy, float) - self.centre) / self.size

    def unplace(self, uv: np.ndarray) -> np.ndarray:
        return np.asarray(uv, float) * self.size + self.centre


def match_boundaries(
    a: Artwork, b: Artwork, space: ShapeSpace | None = None, forced: Sequence[ForcedPair] = ()
) -> list[BoundaryPair]:
    """Match the parts and holes of two consecutive keyframes (see the module docstring).

    Parameters
    ----------
    a, b : Artwork
        The keyframes' boundaries, in their images' coordinates.
    space : ShapeSpace, optional
        Where the shape distances are computed; default an elastic space of :data:`MATCH_SAMPLES` samples.
    forced : sequence of ForcedPair, optional
        Pairs the user asked for, ``((part, hole) in A or None, (part, hole) in B or None)``.

    Returns
    -------
    list of BoundaryPair
        Every part of A and of B once (paired, or unpaired with its anchor), each part followed by its holes'
        pairs; in the order of A's parts, then the parts that only B has.

    Raises
    ------
    InvalidInputError
        A forced pair names a boundary the keyframe does not have, an outer boundary with a hole, a boundary
        twice, or a hole pair whose parts are kept apart.
    """
    space = space or ShapeSpace(n_samples=MATCH_SAMPLES)
    frame_a, frame_b = _Frame.of(a), _Frame.of(b)
    outers_a, outers_b = [p.outer for p in a.parts], [p.outer for p in b.parts]
    rules = _forced_rules(a, b, forced)
    part_pairs = _assign(outers_a, outers_b, frame_a, frame_b, space, rules.parts)
    matched = [(i, j) for i, j, _ in part_pairs if i is not None and j is not None]
    out: list[BoundaryPair] = []
    for i, j, cost in sorted(part_pairs, key=lambda p: (p[0] is None, p[0] or 0, p[1] or 0)):
        if i is not None and j is not None:
            out.append(BoundaryPair(i, j, cost=cost))
            out.extend(_match_holes(i, j, a.parts[i], b.parts[j], frame_a, frame_b, space, rules.holes(i, j)))
        elif i is not None:  # vanishes: shrinks to where it would be in B, with its holes
            anchor = _carried(outers_a[i], outers_a, outers_b, matched, frame_a, frame_b)
            out.append(BoundaryPair(i, None, anchor=anchor, cost=UNPAIRED_COST))
            out.extend(BoundaryPair(i, None, h, None, anchor, UNPAIRED_COST) for h in range(len(a.parts[i].holes)))
        elif j is not None:  # appears: grows from where it would have been in A
            back = [(jj, ii) for ii, jj in matched]
            anchor = _carried(outers_b[j], outers_b, outers_a, back, frame_b, frame_a)
            out.append(BoundaryPair(None, j, anchor=anchor, cost=UNPAIRED_COST))
            out.extend(BoundaryPair(None, j, None, h, anchor, UNPAIRED_COST) for h in range(len(b.parts[j].holes)))
    if rules.hole_pairs:  # a part pair that was asked for is always made: this cannot be left, but say so
        i, j = next(iter(rules.hole_pairs))
        raise InvalidInputError(f"holes of parts {i} and {j} were paired, but those parts are not")
    return out


#: what the user fixed of one assignment: pairs ``(i, j)``, the rows and the columns that stay unpaired
_Rule = tuple[list[tuple[int, int]], set[int], set[int]]


@dataclass
class _Forced:
    """The user's pairs as rules: of the part assignment, and per pair of parts of its holes' assignment."""

    parts: _Rule
    hole_pairs: dict[tuple[int, int], list[tuple[int, int]]]
    lonely_holes_a: dict[int, set[int]]
    lonely_holes_b: dict[int, set[int]]

    def holes(self, i: int, j: int) -> _Rule:
        """The rule of the holes of parts ``i`` (A) and ``j`` (B), paired."""
        return self.hole_pairs.pop((i, j), []), self.lonely_holes_a.get(i, set()), self.lonely_holes_b.get(j, set())


def _forced_rules(a: Artwork, b: Artwork, forced: Sequence[ForcedPair]) -> _Forced:
    """The forced pairs as rules (see :class:`_Forced`), checked against the two artworks."""
    rules = _Forced(([], set(), set()), {}, {}, {})
    seen: set[tuple[str, BoundaryRef]] = set()
    for x, y in forced:
        for side, ref, art in (("this keyframe", x, a), ("the next keyframe", y, b)):
            if ref is not None:
                _check_ref(ref, art, side)
                if (side, ref) in seen:
                    raise InvalidInputError(f"{_name(ref)} of {side} is paired twice")
                seen.add((side, ref))
        if x is not None and y is not None:
            if (x[1] is None) != (y[1] is None):
                raise InvalidInputError(
                    f"{_name(x)} and {_name(y)}: outer boundaries pair with outer ones, holes with holes"
                )
            if (x[0], y[0]) not in rules.parts[0]:
                rules.parts[0].append((x[0], y[0]))  # a hole pair makes its parts' pair too
            if x[1] is not None and y[1] is not None:
                rules.hole_pairs.setdefault((x[0], y[0]), []).append((x[1], y[1]))
        elif x is not None:
            (rules.parts[1] if x[1] is None else rules.lonely_holes_a.setdefault(x[0], set())).add(
                x[0] if x[1] is None else x[1]
            )
        elif y is not None:
            (rules.parts[2] if y[1] is None else rules.lonely_holes_b.setdefault(y[0], set())).add(
                y[0] if y[1] is None else y[1]
            )
    return rules


def _check_ref(ref: BoundaryRef, art: Artwork, side: str) -> None:
    part, hole = ref
    if not 0 <= part < len(art.parts):
        raise InvalidInputError(f"{side} has no part {part} (it has {len(art.parts)}, numbered from 0)")
    if hole is not None and not 0 <= hole < len(art.parts[part].holes):
        raise InvalidInputError(f"part {part} of {side} has no hole {hole}")


def _name(ref: BoundaryRef) -> str:
    return f"part {ref[0]}" if ref[1] is None else f"hole {ref[1]} of part {ref[0]}"


def _carried(
    outline: np.ndarray,
    here: list[np.ndarray],
    there: list[np.ndarray],
    matched: list[tuple[int, int]],
    frame_here: _Frame,
    frame_there: _Frame,
) -> np.ndarray:
    """Where the centroid of ``outline`` (a part of this keyframe without a partner) would be in the other:
    kept at its offset from the nearest part that has a partner, scaled as that part is (the i's dot above
    its stem, wherever the stem went); with no matched part, mapped by the two artworks' centroids and sizes."""
    centre = _centroid(outline)
    if not matched:
        return frame_there.unplace(frame_here.place(centre))
    near, far = min(matched, key=lambda m: float(np.linalg.norm(_centroid(here[m[0]]) - centre)))
    scale = np.sqrt(_area(there[far]) / max(_area(here[near]), 1e-12))
    return _centroid(there[far]) + (centre - _centroid(here[near])) * scale


def _match_holes(
    i: int,
    j: int,
    part_a: Part,
    part_b: Part,
    frame_a: _Frame,
    frame_b: _Frame,
    space: ShapeSpace,
    rule: _Rule = ([], set(), set()),
) -> list[BoundaryPair]:
    """The holes of two matched parts, matched by the same costs (and the user's ``rule``); an unpaired hole's
    anchor lies inside the other keyframe's part."""
    out = []
    for ha, hb, cost in _assign(list(part_a.holes), list(part_b.holes), frame_a, frame_b, space, rule):
        if ha is not None and hb is not None:
            out.append(BoundaryPair(i, j, ha, hb, cost=cost))
        elif ha is not None:
            target = frame_b.unplace(frame_a.place(_centroid(part_a.holes[ha])))
            out.append(BoundaryPair(i, j, ha, None, _inside_point(target, part_b), UNPAIRED_COST))
        elif hb is not None:
            target = frame_a.unplace(frame_b.place(_centroid(part_b.holes[hb])))
            out.append(BoundaryPair(i, j, None, hb, _inside_point(target, part_a), UNPAIRED_COST))
    return out


def _assign(
    xs: list[np.ndarray],
    ys: list[np.ndarray],
    frame_x: _Frame,
    frame_y: _Frame,
    space: ShapeSpace,
    rule: _Rule = ([], set(), set()),
) -> list[tuple[int | None, int | None, float]]:
    """Pairs ``(i, j, cost)`` of the cheapest matching of ``xs`` with ``ys``, where each may stay unpaired
    (``None`` on the other side) at :data:`UNPAIRED_COST`; ``rule``: pairs that must be made, rows and columns
    that must stay unpaired."""
    n, m = len(xs), len(ys)
    if n == 0 or m == 0:
        return [(i, None, UNPAIRED_COST) for i in range(n)] + [(None, j, UNPAIRED_COST) for j in range(m)]
    pair = _pair_costs(xs, ys, frame_x, frame_y, space, rule[0])
    big = _NEVER  # no pair of two "nobody"s is worth anything; an unpaired boundary costs UNPAIRED_COST
    made, lonely_rows, lonely_cols = rule
    allowed = np.ones((n, m), bool)
    for i, j in made:
        allowed[i, :], allowed[:, j] = False, False
        allowed[i, j] = True
    allowed[sorted(lonely_rows), :] = False
    allowed[:, sorted(lonely_cols)] = False
    cost = np.full((n + m, m + n), big)
    cost[:n, :m] = np.where(allowed & np.isfinite(pair), pair, big)
    for i, j in made:
        cost[i, j] = -big  # taken whatever the rest costs
    cost[:n, m:] = np.where(np.eye(n, dtype=bool), UNPAIRED_COST, big)
    cost[n:, :m] = np.where(np.eye(m, dtype=bool), UNPAIRED_COST, big)
    for i, _ in made:
        cost[i, m:] = big  # a pair that must be made is not left unpaired either
    cost[n:, m:] = 0.0
    rows, cols = linear_sum_assignment(cost)
    out: list[tuple[int | None, int | None, float]] = []
    for r, c in zip(rows, cols):
        if r < n and c < m:
            out.append((int(r), int(c), float(pair[r, c])))
        elif r < n:
            out.append((int(r), None, UNPAIRED_COST))
        elif c < m:
            out.append((None, int(c), UNPAIRED_COST))
    return out


def _pair_costs(
    xs: list[np.ndarray],
    ys: list[np.ndarray],
    frame_x: _Frame,
    frame_y: _Frame,
    space: ShapeSpace,
    made: list[tuple[int, int]],
) -> np.ndarray:
    """Costs (n, m) of making boundary ``xs[i]`` the boundary ``ys[j]``: elastic shape distance + position and
    size in their artworks (see the module docstring); ``inf`` for a pair that no optimal assignment makes.

    The position and size terms are cheap, the shape distance is not (a geodesic each): it is computed only
    for the pairs whose cheap terms stay under the cost of leaving both unpaired (a dearer pair is never
    optimal), and, with many boundaries, only for each one's :data:`CANDIDATES` cheapest partners (and the
    pairs ``made`` by the user), so that artwork of dozens of parts is matched in about linear time."""
    place_x = np.array([frame_x.place(_centroid(x)) for x in xs])
    place_y = np.array([frame_y.place(_centroid(y)) for y in ys])
    size_x = np.log(np.sqrt([_area(x) for x in xs]) / frame_x.size)
    size_y = np.log(np.sqrt([_area(y) for y in ys]) / frame_y.size)
    position = np.linalg.norm(place_x[:, None] - place_y[None], axis=-1)
    cheap = POSITION_WEIGHT * position + SIZE_WEIGHT * np.abs(size_x[:, None] - size_y[None])
    wanted = cheap < 2 * UNPAIRED_COST
    if len(xs) > CANDIDATES or len(ys) > CANDIDATES:
        near = np.zeros_like(wanted)
        rows = np.argsort(cheap, axis=1)[:, :CANDIDATES]
        near[np.arange(len(xs))[:, None], rows] = True
        cols = np.argsort(cheap, axis=0)[:CANDIDATES]
        near[cols, np.arange(len(ys))[None]] = True
        wanted &= near
    for i, j in made:
        wanted[i, j] = True
    out = np.full(cheap.shape, np.inf)
    for i, j in zip(*np.nonzero(wanted)):
        out[i, j] = cheap[i, j] + space.distance(xs[i], ys[j])
    return out


def _area(xy: np.ndarray) -> float:
    return abs(float(signed_area(xy)))


def _centroid(xy: np.ndarray) -> np.ndarray:
    return area_centroid(np.asarray(xy, float))


def _inside_point(target: np.ndarray, part: Part, resolution: int = 120) -> np.ndarray:
    """``target`` if it lies inside ``part`` (inside its outer boundary, outside its holes); else the point of
    the part nearest to it on a grid of about ``resolution`` steps across the part."""
    from matplotlib.path import Path as PolygonPath

    def inside(points: np.ndarray) -> np.ndarray:
        hit = PolygonPath(part.outer).contains_points(points)
        for hole in part.holes:
            hit &= ~PolygonPath(hole).contains_points(points)
        return hit

    target = np.asarray(target, float)
    if inside(target[None])[0]:
        return target
    lo, hi = part.outer.min(axis=0), part.outer.max(axis=0)
    step = float(np.max(hi - lo)) / resolution
    xx, yy = np.meshgrid(np.arange(lo[0], hi[0] + step, step), np.arange(lo[1], hi[1] + step, step))
    grid = np.column_stack([xx.ravel(), yy.ravel()])
    grid = grid[inside(grid)]
    if len(grid) == 0:
        return _centroid(part.outer)
    return grid[int(np.argmin(np.linalg.norm(grid - target, axis=1)))]


__all__ = [
    "CANDIDATES",
    "MATCH_SAMPLES",
    "POSITION_WEIGHT",
    "SIZE_WEIGHT",
    "UNPAIRED_COST",
    "BoundaryPair",
    "BoundaryRef",
    "ForcedPair",
    "match_boundaries",
]
