"""Correspondence pins: user-chosen point pairs that the elastic matching of two keyframes must pass through.

A pin pairs a point on keyframe A's outline with a point on the next keyframe B's outline. The matching of
B onto A (:func:`align_through_pins`) then maps each of A's pinned points to its partner on B:

* each pin of A is moved to A's nearest sample (A's samples are fixed by the chain before B is aligned), so
  a pin is honoured to within one sample spacing of A, and exactly on B;
* the pins split both outlines into arcs, in the same cyclic order on both (a pin pair that would make the
  correspondence run backwards, crossing another, is refused with :class:`PinError`);
* between consecutive pins the reparametrisation is the dynamic-programming optimum of that arc alone
  (:func:`~.align.reparametrize_dp` on the open pieces), alternated with the best rotation of the whole
  outline, which the pins do not fix. Without elastic matching the arcs are matched uniformly by arc length.

The start point is the first pin's, so no start-point search is needed; the warp's slope bound and the
gradient refinement of the unpinned matching are not applied (they would move the pinned samples).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ..errors import InvalidInputError
from ..polygon import nearest_fractions, sample_closed
from .align import Alignment, _rotated_onto, _unit_srv, _unroll, reparametrize_dp
from .closed import project_to_closed
from .srv import prepare_outline, rotate

#: DP / rotation rounds of a pinned matching (the value stops improving after two or three)
PIN_ROUNDS = 3


class PinError(InvalidInputError):
    """Correspondence pins that cannot be honoured (malformed, crossing, or closer than a sample)."""


def check_pin_array(pins: ArrayLike, where: str) -> np.ndarray:
    """``pins`` as an array of shape (m, 2, 2) of finite numbers (``pins[k] = (point on A, point on B)``).

    Raises
    ------
    PinError
        Anything else; the message starts with ``where``.
    """
    try:
        arr = np.asarray(pins, dtype=float)
    except (TypeError, ValueError):
        raise PinError(f"{where}: pins must be pairs of points [[x, y], [x, y]] of numbers") from None
    if arr.size == 0:
        return np.zeros((0, 2, 2))
    if arr.ndim != 3 or arr.shape[1:] != (2, 2):
        raise PinError(f"{where}: pins must be pairs of points [[x, y], [x, y]], got an array of shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise PinError(f"{where}: a pin has a NaN or infinite coordinate")
    return arr


def pin_order_problem(fractions_a: np.ndarray, fractions_b: np.ndarray) -> str | None:
    """Why pins at arc-length ``fractions_a`` on A and ``fractions_b`` on B cannot all be honoured, or None.

    An orientation-preserving correspondence keeps the cyclic order of points: visiting A's pins around A
    must visit their partners around B in the same order, each once. Pins are numbered from 1 in the message.
    """
    fa = np.mod(np.asarray(fractions_a, float), 1.0)
    fb = np.mod(np.asarray(fractions_b, float), 1.0)
    m = fa.size
    if m < 2:
        return None
    for f, name in ((fa, "A"), (fb, "B")):
        order = np.argsort(f)
        same = np.flatnonzero(np.diff(f[order]) <= 1e-9)
        if same.size:
            i, j = sorted(order[same[0] : same[0] + 2] + 1)
            return f"pins {i} and {j} are at the same point of keyframe {name}"
    order = np.argsort(fa)
    steps = np.mod(np.diff(fb[np.append(order, order[0])]), 1.0)  # B's turn from each pin to the next on A
    if np.sum(steps) > 1.0 + 1e-9:
        k = int(np.argmax(steps))
        i, j = sorted((order[k] + 1, order[(k + 1) % m] + 1))
        return (
            f"pins {i} and {j} cross: they follow each other in one order around keyframe A and in the other "
            "order around keyframe B, and a matching cannot run backwards"
        )
    return None


def pin_fractions(poly_a: np.ndarray, poly_b: np.ndarray, pins: np.ndarray, where: str) -> tuple:
    """Arc-length fractions on A and B of the outline points nearest each pin's two points, checked.

    Raises
    ------
    PinError
        The pins cross or coincide (:func:`pin_order_problem`); the message starts with ``where``.
    """
    fa, _ = nearest_fractions(poly_a, pins[:, 0])
    fb, _ = nearest_fractions(poly_b, pins[:, 1])
    problem = pin_order_problem(fa, fb)
    if problem:
        raise PinError(f"{where}: {problem}")
    return fa, fb


def pins_problem(outline_a: ArrayLike, outline_b: ArrayLike, pins: ArrayLike) -> str | None:
    """Why ``pins`` between two keyframe outlines cannot be honoured (they cross or coincide), or None.

    What an editor asks before it accepts a pin; the morph itself refuses the same pins with
    :class:`PinError`. (Two pins falling on one sample is only known once the chain is aligned.)
    """
    pa, pb = prepare_outline(outline_a, "outline A"), prepare_outline(outline_b, "outline B")
    arr = check_pin_array(pins, "pins")
    if len(arr) == 0:
        return None
    fa, _ = nearest_fractions(pa, arr[:, 0])
    fb, _ = nearest_fractions(pb, arr[:, 1])
    return pin_order_problem(fa, fb)


def snap_to_outline(outline: ArrayLike, point: ArrayLike) -> tuple[np.ndarray, float]:
    """The point of a closed outline nearest ``point`` (shape (2,)), and its distance."""
    poly = np.asarray(outline, dtype=float)
    fraction, distance = nearest_fractions(poly, np.asarray(point, float).reshape(1, 2))
    return sample_closed(poly, fraction)[0], float(distance[0])


def _pinned_samples(sample_positions: np.ndarray, n: int, where: str) -> np.ndarray:
    """A's nearest sample to each pin (``sample_positions``: fractional sample indices), all different."""
    samples = np.rint(sample_positions).astype(int) % n
    order = np.argsort(samples)
    same = np.flatnonzero(np.diff(samples[order]) == 0)
    if same.size:
        i, j = sorted(order[same[0] : same[0] + 2] + 1)
        raise PinError(
            f"{where}: pins {i} and {j} fall on the same one of the {n} samples of the first keyframe; "
            "move them apart or use more samples"
        )
    return samples


class _PinnedMatcher:
    """Matching of ``poly`` (B) onto the reference SRV ``q0`` (A) through pins, see the module docstring."""

    def __init__(self, q0, poly, samples, fractions, rotation_range, neighbourhood):
        order = np.argsort(samples)
        self.q0, self.poly, self.n = q0, poly, q0.shape[0]
        self.samples = samples[order]  # A's pinned samples, increasing
        self.starts = fractions[order]  # their partners on B
        # B's arc from each pin to the next, in turns (the last one wraps to the first pin)
        self.turns = np.mod(np.diff(np.append(self.starts, self.starts[0])), 1.0)
        self.turns[self.turns <= 0.0] = 1.0  # a single pin: its arc is the whole outline
        self.lengths = np.diff(np.append(self.samples, self.samples[0] + self.n))
        self.rotation_range, self.neighbourhood = rotation_range, neighbourhood

    def params(self, local):
        """B's parameters for A's samples from ``local`` (one array per arc: positions in [0, 1) along it)."""
        unwrapped = self.starts[0] + np.concatenate([[0.0], np.cumsum(self.turns[:-1])])  # increasing
        v = np.concatenate([b + t * g for b, t, g in zip(unwrapped, self.turns, local)])
        first = int(self.samples[0])
        return _unroll(v, first) if first else v  # v starts at A's sample ``samples[0]``

    def uniform(self):
        """Each arc matched uniformly by arc length: the start of the elastic rounds."""
        return self.params([np.arange(m) / m for m in self.lengths])

    def aligned(self, u):
        return _rotated_onto(self.q0, self.rotation_range, u, *_unit_srv(self.poly, u))

    def elastic_step(self, al: Alignment) -> np.ndarray:
        """B's parameters from the DP optimum of every arc, with B rotated by ``al.theta``."""
        local = []
        for first, m, b, t in zip(self.samples, self.lengths, self.starts, self.turns):
            ref = self.q0[(first + np.arange(m)) % self.n]
            piece = rotate(sample_closed(self.poly, b + t * np.arange(m + 1) / m), al.theta)
            d = np.diff(piece, axis=0) * m
            q1 = d / np.sqrt(np.maximum(np.linalg.norm(d, axis=1), 1e-300))[:, None]
            gamma = reparametrize_dp(ref, q1, self.neighbourhood, closed=False) if m > 1 else np.array([0.0, 1.0])
            local.append(gamma[:m])
        return self.params(local)


def align_through_pins(
    q0: np.ndarray,
    poly: np.ndarray,
    sample_positions: np.ndarray,
    fractions: np.ndarray,
    elastic: bool = True,
    rotation_range: tuple[float, float] | None = None,
    neighbourhood: int = 4,
    rounds: int = PIN_ROUNDS,
    where: str = "pins",
) -> Alignment:
    """Align an outline to a reference SRV so that the correspondence passes through pins.

    Parameters
    ----------
    q0 : ndarray of shape (N, 2)
        Reference SRV in C (keyframe A as sampled).
    poly : ndarray of shape (M, 2)
        The outline to align (keyframe B, trusted, from :func:`~.srv.prepare_outline`).
    sample_positions : ndarray of shape (m,)
        Where A's pinned points lie among A's samples (fractional indices in ``[0, N)``).
    fractions : ndarray of shape (m,)
        Arc-length fractions on ``poly`` of their partners, in the same cyclic order (see
        :func:`pin_fractions`).
    elastic : bool
        Optimise the matching between pins by dynamic programming; otherwise uniform by arc length.
    rotation_range : tuple of float, optional
        As in :func:`~.align.align_outline`.
    neighbourhood, rounds : int
        DP step neighbourhood; most DP / rotation rounds.
    where : str
        Start of error messages (which keyframes).

    Returns
    -------
    Alignment
        Sample ``round(sample_positions[k])`` of the result lies at ``fractions[k]`` on ``poly``.

    Raises
    ------
    PinError
        Two pins fall on one sample of A.
    """
    samples = _pinned_samples(np.asarray(sample_positions, float), q0.shape[0], where)
    fractions = np.mod(np.asarray(fractions, float), 1.0)
    matcher = _PinnedMatcher(q0, poly, samples, fractions, rotation_range, neighbourhood)
    best = matcher.aligned(matcher.uniform())
    for _ in range(rounds if elastic else 0):
        cand = matcher.aligned(matcher.elastic_step(best))
        if cand.value <= best.value + 1e-9:
            break
        best = cand
    best.q = project_to_closed(best.q)
    return best


__all__ = [
    "PIN_ROUNDS",
    "PinError",
    "align_through_pins",
    "check_pin_array",
    "pin_fractions",
    "pin_order_problem",
    "pins_problem",
    "snap_to_outline",
]
