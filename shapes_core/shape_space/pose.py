"""Pose of keyframe outlines: where a shape is, how big, which way it faces (design note, section 5).

A pose is ``(c, s, phi)``: the area centroid ``c``, the log of the length ``s`` and a rotation angle ``phi``.
Composing a unit-length shape curve ``beta`` (area centroid at the origin, e.g. ``ShapeSpace.to_curve(q)``)
with a pose gives ``c + exp(s) R(phi) beta``.

:func:`align_chain` aligns each keyframe to the previous aligned one and returns, per keyframe, the aligned
SRV ``q_i`` and a pose such that ``compose_pose(to_curve(q_i), pose_i)`` is the keyframe's sampled outline
in place (vertex ``k`` at arc-length fraction ``params[i, k]`` of the outline), with angles unwrapped so that
consecutive ones differ by less than pi.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from ..errors import InvalidInputError, TooFewPointsError
from ..polygon import (
    area_centroid,
    outline_size,
    outline_to_morph_parameter,
    polygon_length,
    sample_closed,
)
from .align import (
    Alignment,
    _rotated_onto,
    _unit_srv,
    align_to_reference,
    alignment_candidates,
    srv_of_outline,
    wrap_angle,
)
from .closed import project_to_closed
from .pins import align_through_pins, check_pin_array, pin_fractions
from .srv import check_n_samples, prepare_outline, rotate


@dataclass
class Pose:
    """Pose of one outline (or a batch: arrays with leading axes).

    Attributes
    ----------
    centroid : ndarray of shape (..., 2)
        Area centroid.
    log_length : ndarray of shape (...) or float
        ``log`` of the perimeter.
    angle : ndarray of shape (...) or float
        Counter-clockwise rotation from the shape frame to the outline, in radians.
    """

    centroid: np.ndarray
    log_length: np.ndarray | float
    angle: np.ndarray | float

    def as_vector(self) -> np.ndarray:
        """``[c_x, c_y, s, phi]``: shape ``(..., 4)``, the R^4 point the morph interpolates."""
        return np.concatenate(
            [
                np.asarray(self.centroid, float),
                np.asarray(self.log_length, float)[..., None],
                np.asarray(self.angle, float)[..., None],
            ],
            axis=-1,
        )

    @classmethod
    def from_vector(cls, x: ArrayLike) -> Pose:
        """Inverse of :meth:`as_vector` for ``x`` of shape ``(..., 4)``."""
        x = np.asarray(x, dtype=float)
        return cls(x[..., :2], x[..., 2], x[..., 3])


def outline_pose(xy: ArrayLike, angle: float = 0.0) -> Pose:
    """Pose of an outline: its area centroid and log-length (the angle is given, 0 by default).

    Parameters
    ----------
    xy : array_like of shape (M, 2)
        Closed outline (validated; either orientation).
    angle : float
        Angle to record (only :func:`align_chain` knows a meaningful one).

    Returns
    -------
    Pose
    """
    poly = prepare_outline(xy, "xy")
    return Pose(area_centroid(poly), float(np.log(polygon_length(poly))), float(angle))


def compose_pose(curve: np.ndarray, pose: Pose) -> np.ndarray:
    """Place a unit-length shape curve: ``c + exp(s) R(phi) curve``.

    Parameters
    ----------
    curve : ndarray of shape (..., N, 2)
        Shape curves (unit length, area centroid at the origin, e.g. from ``ShapeSpace.to_curve``).
    pose : Pose
        With array attributes broadcasting against the batch axes of ``curve``.

    Returns
    -------
    ndarray of shape (..., N, 2)
    """
    curve = np.asarray(curve, dtype=float)
    scale = np.exp(np.asarray(pose.log_length, dtype=float))[..., None, None]
    return np.asarray(pose.centroid, float)[..., None, :] + scale * rotate(curve, pose.angle)


def size_pose_points(pose: Pose, curves: np.ndarray, unit: float) -> np.ndarray:
    """Pose points ``[c / unit, log r, phi]`` in R^4 that the morph interpolates, for keyframes at ``pose``
    whose sampled outlines are ``curves`` (n, N, 2): ``r`` is the outline's size
    (:func:`~shapes_core.polygon.outline_size`: the geometric mean of its radius of gyration and the square
    root of its area), placed by :func:`compose_at_size`.

    The size interpolated is the extent and mass, not the perimeter: a shape between a cup and an octopus of
    the same extent has the cup's smooth outline, so at the octopus's perimeter (mostly its tentacles) it
    would be far larger than either and shrink to the octopus at the last moment (MPEG-7 cup-1 -> octopus-1:
    sqrt(area) 262 -> 289 -> 182 px by perimeter, 262 -> 182 steadily by extent). The area takes part so that
    a thin shape becoming a compact one does not swell past both (horse -> fish: 15 % by area with the radius
    of gyration alone, 7 % with the mean).
    """
    log_size = np.log(outline_size(curves))
    return np.column_stack([np.asarray(pose.centroid) / unit, log_size, pose.angle])


def compose_at_size(curve: np.ndarray, pose: Pose) -> np.ndarray:
    """Place unit-length shape curves (..., N, 2) at ``pose`` whose ``log_length`` holds the log size to give
    them (:func:`size_pose_points`): :func:`compose_pose` with the scale that takes each curve's own
    :func:`~shapes_core.polygon.outline_size` to that one. A keyframe's own size gives back its own length."""
    curve = np.asarray(curve, dtype=float)
    log_scale = np.asarray(pose.log_length, dtype=float) - np.log(outline_size(curve))
    return compose_pose(curve, Pose(pose.centroid, log_scale, pose.angle))


@dataclass
class ChainAlignment:
    """Keyframes aligned along the chain (output of :func:`align_chain`), n keyframes of N samples.

    Attributes
    ----------
    q : ndarray of shape (n, N, 2)
        Aligned SRV functions in C; ``q[i]`` is aligned to ``q[i - 1]``.
    angles : ndarray of shape (n,)
        Unwrapped pose angles ``phi_i`` (``phi_0 = 0``, ``|phi_i - phi_{i-1}| < pi``): the rotation from the
        aligned frame back to keyframe i's own orientation.
    centroids : ndarray of shape (n, 2)
        Area centroids of the sampled outlines.
    log_lengths : ndarray of shape (n,)
        Log of the lengths of the sampled outlines.
    params : ndarray of shape (n, N)
        Arc-length fractions along each outline of the sampled vertices (start shift, reparametrisation).
    curves : ndarray of shape (n, N, 2)
        The sampled outlines in place: ``sample_closed(outline_i, params[i])``.
    values : ndarray of shape (n,)
        ``<q[i-1], q[i]>`` after alignment (1 for the first).
    outlines : list of ndarray of shape (M_i, 2)
        The keyframe outlines as validated (counter-clockwise, no repeated vertex): ``params`` are arc-length
        fractions along these.
    folds : ndarray of shape (n, 3)
        For keyframe ``i >= 1`` aligned by a ``choose`` of :func:`align_chain`: how many checked in-between
        shapes of the geodesic from keyframe ``i - 1`` fold (cross themselves) with the best alignment, with
        the one chosen, and how many candidates were compared (0 when only the best was looked at). -1
        where nothing was checked (no ``choose``, pins, rigid matching; row 0).
    """

    q: np.ndarray
    angles: np.ndarray
    centroids: np.ndarray
    log_lengths: np.ndarray
    params: np.ndarray
    curves: np.ndarray
    values: np.ndarray
    outlines: list[np.ndarray]
    folds: np.ndarray = field(default_factory=lambda: np.full((0, 3), -1))

    def pose(self, i: int | None = None) -> Pose:
        """Pose of keyframe ``i`` (all keyframes, batched, if ``i`` is None)."""
        if i is None:
            return Pose(self.centroids, self.log_lengths, self.angles)
        return Pose(self.centroids[i], self.log_lengths[i], self.angles[i])


def _checked_pins(pins, n: int) -> list[np.ndarray]:
    """One (m, 2, 2) array per consecutive pair (empty without pins)."""
    if pins is None:
        pins = []
    pins = list(pins)
    if len(pins) > max(n - 1, 0):
        raise InvalidInputError(f"pins are given for {len(pins)} keyframe pairs; {n} keyframes have {n - 1} pairs")
    out = [
        np.zeros((0, 2, 2)) if p is None else check_pin_array(p, f"pins between keyframes {i + 1} and {i + 2}")
        for i, p in enumerate(pins)
    ]
    return out + [np.zeros((0, 2, 2))] * (max(n - 1, 0) - len(out))


def align_chain(
    outlines: Sequence[ArrayLike],
    n_samples: int = 200,
    elastic: bool = True,
    subsample: bool = True,
    max_rotation: float | None = None,
    pins: Sequence[ArrayLike | None] | None = None,
    reuse: tuple[ChainAlignment, int] | None = None,
    choose: AlignmentChoice | None = None,
) -> ChainAlignment:
    """Align each keyframe outline to the previous aligned one and record its pose.

    Parameters
    ----------
    outlines : sequence of array_like of shape (M_i, 2)
        Keyframe outlines (any point counts), at least one.
    n_samples : int
        Number N of samples per curve.
    elastic : bool
        Also align by elastic reparametrisation (dynamic programming).
    subsample : bool
        Allow start shifts by a fraction of a sample. With ``subsample=False`` and ``elastic=False`` the
        sampled vertices of keyframe i are exactly its uniform resampling, cyclically shifted.
    max_rotation : float, optional
        Largest turn (radians) of the *displayed* orientation between consecutive keyframes:
        ``|angles[i] - angles[i-1]| <= max_rotation``. The alignment of keyframe i is then the best one among
        rotations within that range of keeping its image orientation (the start point and the elastic
        matching adapt). Default: any rotation, the best match (the keyframes may then appear to spin when
        dissimilar shapes match best turned around).
    pins : sequence of array_like of shape (m, 2, 2) or None, optional
        Correspondence pins between consecutive keyframes: ``pins[i][k] = (point near outline i, point near
        outline i + 1)``, in the outlines' coordinates (each point is moved to its outline's nearest point).
        Keyframe i + 1 is then aligned through them (:func:`~.pins.align_through_pins`): sample
        ``j`` of keyframe i nearest the first point corresponds exactly to the second point. At most
        ``len(outlines) - 1`` entries; None or empty: no pins for that pair.
    reuse : tuple (ChainAlignment, int), optional
        ``(chain, k)``: the first ``k`` keyframes are taken from ``chain``, an alignment of the same first
        ``k`` outlines (and pins between them) with the same settings, and only the later ones are aligned:
        the result is the same as aligning them all (each keyframe depends only on the ones before it). An
        editor passes its last chain and the first keyframe that changed.
    choose : callable, optional
        ``choose(i, q_prev, best, candidates) -> (alignment, folds_best, folds_chosen, compared)``: with
        elastic matching and no pins, keyframe ``i`` is aligned by the alignment this returns: ``best`` (the
        alignment :func:`align_chain` makes without it) or one of ``candidates()`` (which computes
        :func:`~.align.alignment_candidates`, near-optimal alternatives, ``best`` first, only when called);
        the three counts go to :attr:`ChainAlignment.folds`. A morph passes one that prefers alignments
        whose geodesic does not fold an outline (:mod:`shapes_core.morphing.correspondence`). Default: the
        best alignment.

    Returns
    -------
    ChainAlignment
        ``compose_pose(curve_from_srv(q[i]), pose(i))`` equals ``curves[i]`` to rounding error.

    Raises
    ------
    TooFewPointsError
        No outlines.
    InvalidInputError, DegenerateShapeError
        A bad outline (the message names its index), or a negative or NaN ``max_rotation``.
    PinError
        Pins that cannot be honoured (they cross, or two fall on one sample); the message names the keyframes.
    """
    n_samples = check_n_samples(n_samples)
    max_rotation = _checked_max_rotation(max_rotation)
    if len(outlines) == 0:
        raise TooFewPointsError("align_chain needs at least one keyframe outline, got none")
    polys = [prepare_outline(xy, f"outline {i}") for i, xy in enumerate(outlines)]
    pin_arrays = _checked_pins(pins, len(polys))
    chain = _Chain(polys, n_samples)
    keep = 0
    if reuse is not None and reuse[0].q.shape[1] == n_samples:
        keep = max(0, min(int(reuse[1]), len(polys), reuse[0].q.shape[0]))
        chain.copy_from(reuse[0], keep)
    for i in range(max(keep, 1), len(polys)):
        chain.align(i, pin_arrays[i - 1], elastic, subsample, max_rotation, choose)
    return chain.result()


def carried_chain(
    chain: ChainAlignment,
    outlines: Sequence[ArrayLike],
    changed: int,
    n_samples: int = 200,
    elastic: bool = True,
    subsample: bool = True,
    max_rotation: float | None = None,
    pins: Sequence[ArrayLike | None] | None = None,
) -> ChainAlignment:
    """A quick approximation of :func:`align_chain` after one outline changed: for an editor's preview.

    Keyframes before ``changed`` are taken from ``chain`` (exactly what :func:`align_chain` gives), keyframes
    ``changed`` and ``changed + 1`` are aligned as :func:`align_chain` does, and every later keyframe keeps
    the correspondence ``chain`` had with the keyframe before it, carried over to that keyframe's new samples
    (and the best rotation for it). The result is close to the full alignment but depends on ``chain``: use
    it to show something at once, then the exact alignment.

    Parameters
    ----------
    chain : ChainAlignment
        The alignment before the change (same number of keyframes and samples).
    outlines : sequence of array_like
        All keyframe outlines, the changed one included.
    changed : int
        Index of the keyframe whose outline changed.
    n_samples, elastic, subsample, max_rotation, pins
        As for :func:`align_chain`.
    """
    n_samples = check_n_samples(n_samples)
    max_rotation = _checked_max_rotation(max_rotation)
    polys = [prepare_outline(xy, f"outline {i}") for i, xy in enumerate(outlines)]
    if chain.q.shape[:2] != (len(polys), n_samples) or not 0 <= changed < len(polys):
        raise InvalidInputError("carried_chain needs the chain of the same keyframes and samples, and a keyframe index")
    pin_arrays = _checked_pins(pins, len(polys))
    out = _Chain(polys, n_samples)
    out.copy_from(chain, changed)
    for i in range(1, len(polys)):
        if i < changed:
            continue
        if i <= changed + 1:
            out.align(i, pin_arrays[i - 1], elastic, subsample, max_rotation)
        else:
            out.carry(i, chain, max_rotation)
    return out.result()


def _rotated(q0, poly, u, limit):
    """``(q, u, theta, value)``: the outline sampled at ``u``, best rotated onto ``q0`` (within ``limit``)."""
    al = _rotated_onto(q0, limit, u, *_unit_srv(poly, u))
    return project_to_closed(al.q), u, al.theta, al.value


def _checked_max_rotation(max_rotation):
    if max_rotation is None:
        return None
    try:
        ok = float(max_rotation) >= 0.0  # False for NaN
    except (TypeError, ValueError):
        ok = False
    if not ok:
        raise InvalidInputError(f"max_rotation must be None or an angle >= 0 in radians, got {max_rotation!r}")
    return float(max_rotation)


#: ``choose(i, q_prev, best, candidates) -> (alignment, folds of the best, folds of the chosen, compared)``
AlignmentChoice = Callable[[int, np.ndarray, Alignment, Callable[[], list[Alignment]]], tuple[Alignment, int, int, int]]


class _Chain:
    """The arrays of a chain alignment being built, keyframe by keyframe."""

    def __init__(self, polys, n_samples):
        n = len(polys)
        self.polys = polys
        self.q = np.empty((n, n_samples, 2))
        self.params = np.empty((n, n_samples))
        self.thetas = np.zeros(n)
        self.values = np.ones(n)
        self.angles = np.zeros(n)
        self.folds = np.full((n, 3), -1)
        self.params[0] = np.arange(n_samples) / n_samples
        self.q[0] = srv_of_outline(polys[0], n_samples)

    def copy_from(self, chain: ChainAlignment, count: int) -> None:
        """Keyframes ``0 .. count - 1`` as in ``chain`` (of the same outlines and settings)."""
        self.q[:count], self.params[:count] = chain.q[:count], chain.params[:count]
        self.values[:count], self.angles[:count] = chain.values[:count], chain.angles[:count]
        self.thetas[:count] = -chain.angles[:count]
        if chain.folds.shape[0] >= count:
            self.folds[:count] = chain.folds[:count]

    def _limit(self, i, max_rotation):
        # pose angle phi_i = -theta_i; limiting |phi_i - phi_{i-1}| means theta_i near -phi_{i-1}
        return None if max_rotation is None else (-self.angles[i - 1], max_rotation)

    def align(self, i, pins, elastic, subsample, max_rotation, choose=None) -> None:
        """Keyframe ``i`` aligned to keyframe ``i - 1`` (through ``pins`` when there are any; by ``choose``
        among the near-optimal candidates when it is given, elastic, without pins)."""
        limit = self._limit(i, max_rotation)
        polys, params = self.polys, self.params
        if len(pins):
            where = f"pins between keyframes {i} and {i + 1}"
            fa, fb = pin_fractions(polys[i - 1], polys[i], pins, where)
            positions = outline_to_morph_parameter(fa, params[i - 1])
            al = align_through_pins(self.q[i - 1], polys[i], positions, fb, elastic, limit, where=where)
        else:
            ref = sample_closed(polys[i - 1], params[i - 1])
            al = align_to_reference(
                self.q[i - 1],
                ref,
                polys[i],
                elastic=elastic,
                subsample=subsample,
                rotation_range=limit,
                ref_theta=self.thetas[i - 1],
            )
            if choose is not None and elastic:
                q_prev, theta_prev = self.q[i - 1], self.thetas[i - 1]

                def candidates() -> list[Alignment]:
                    return alignment_candidates(q_prev, ref, polys[i], subsample, limit, theta_prev, best=al)

                al, *counts = choose(i, q_prev, al, candidates)
                self.folds[i] = counts
        self.set(i, al.q, al.u, al.theta, al.value)

    def carry(self, i, old: ChainAlignment, max_rotation) -> None:
        """Keyframe ``i`` matched to keyframe ``i - 1`` as in ``old`` (the correspondence between the two
        outlines carried over to ``i - 1``'s new samples), with the best rotation for it."""
        prev_old = np.append(old.params[i - 1], old.params[i - 1][0] + 1.0)
        this_old = np.append(old.params[i], old.params[i][0] + 1.0)
        x = np.mod(self.params[i - 1] - prev_old[0], 1.0) + prev_old[0]  # new samples of i - 1, in old's turn
        u = np.interp(x, prev_old, this_old)
        wrap = np.flatnonzero(np.diff(x) < 0)
        if wrap.size:  # the samples after the old start point are one turn on
            u[wrap[0] + 1 :] += 1.0
        self.set(i, *_rotated(self.q[i - 1], self.polys[i], u, self._limit(i, max_rotation)))

    def set(self, i, q, u, theta, value) -> None:
        self.q[i], self.params[i], self.thetas[i], self.values[i] = q, u, theta, value
        self.angles[i] = self.angles[i - 1] + wrap_angle(-theta - self.angles[i - 1])

    def result(self) -> ChainAlignment:
        curves = np.stack([sample_closed(p, u) for p, u in zip(self.polys, self.params)])
        return ChainAlignment(
            q=self.q,
            angles=self.angles,
            centroids=area_centroid(curves),
            log_lengths=np.log(polygon_length(curves)),
            params=self.params,
            curves=curves,
            values=self.values,
            outlines=self.polys,
            folds=self.folds,
        )


__all__ = [
    "ChainAlignment",
    "Pose",
    "align_chain",
    "carried_chain",
    "compose_at_size",
    "compose_pose",
    "outline_pose",
    "size_pose_points",
]
