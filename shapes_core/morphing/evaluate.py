"""Outlines of a fitted morph path at any times: warm-started, batched, thread-safe.

The shape path is evaluated segment by segment in interleaved batches (:func:`shape_path_points`): the first
batch of a segment is computed cold, every later batch is warm-started from the previous one, whose frames
are one frame step away (a :class:`~shapes_core.shape_space.GeodesicCache` of the call, passed to the shape
space through a :class:`~shapes_core.shape_space.WarmStartedSpace`). A frame is the shape ``to_curve(q(t))``
placed in the frame (:class:`~shapes_core.morphing.framing.Framing`), with the keyframes' detail blended in
at its time (:mod:`shapes_core.keyframe_detail`).

Nothing here modifies the :class:`~shapes_core.morphing.fit.MorphPath` or its ``ShapeSpace``: every call owns
its warm-start caches, so several threads may evaluate one path at the same time, with the same results as
sequential calls. (The Bézier curves fill a read-only cache of stacked control points on first use; threads
that race on it store equal arrays.)
"""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from ..cancel import ProgressFn, StopFn, check_stop
from ..shape_space.warm import GeodesicCache, WarmStartedSpace

if TYPE_CHECKING:
    from ..bezier import PiecewiseBezier
    from ..keyframe_detail import DetailLayer
    from ..shape_space.space import ShapeSpace
    from .fit import MorphPath
    from .timing import MorphTiming

#: frames evaluated together in one batched de Casteljau call
BATCH = 16


def shape_path_points(
    space: ShapeSpace,
    curve: PiecewiseBezier,
    idx: np.ndarray,
    s: np.ndarray,
    progress: ProgressFn = None,
    should_stop: StopFn = None,
) -> np.ndarray:
    """Points of the shape path ``curve`` at segments ``idx``, local parameters ``s``: warm-started batches.

    The frames of a segment, sorted by ``s``, are split into interleaved batches (batch c holds frames
    c, c + m, c + 2m, ...), so every frame of batch c + 1 is one frame step from a frame of batch c, from
    whose converged geodesics it is warm-started. Batches are padded to one size so that the batched
    geodesic calls of consecutive batches line up in the cache. Every segment has a fresh cache, owned by
    this call.

    Parameters
    ----------
    space : ShapeSpace
        The manifold of ``curve`` (its geodesics are warm-started through a view; ``space`` is not modified).
    curve : PiecewiseBezier
        The shape path.
    idx : ndarray of int, shape (T,)
        Segment of each point.
    s : ndarray of shape (T,)
        Local parameter in [0, 1] of each point.
    progress, should_stop : callable, optional
        ``progress(fraction done)`` after every batch; ``should_stop()`` polled before every batch.

    Returns
    -------
    ndarray of shape (T, N, 2)
        SRV points, in the order of ``idx``.

    Raises
    ------
    Cancelled
        ``should_stop()`` returned True.
    """
    out = np.empty((idx.shape[0],) + space.point_shape)
    order = np.lexsort((s, idx))
    done = 0
    for seg in np.unique(idx):
        members = order[idx[order] == seg]  # frames of this segment, by time
        n_chunks = -(-members.size // BATCH)
        size = -(-members.size // n_chunks)
        cache = GeodesicCache()
        warm_curve = replace(curve, manifold=WarmStartedSpace(space, cache))
        for c in range(n_chunks):
            check_stop(should_stop, "cancelled while computing frames")
            chunk = members[c::n_chunks]
            padded = np.resize(chunk, size)
            cache.next_batch()
            q = warm_curve.evaluate_local(np.full(size, seg), s[padded])
            out[chunk] = q[: chunk.size]
            done += chunk.size
            if progress is not None:
                progress(done / idx.shape[0])
    return out


def with_detail(detail: DetailLayer | None, timing: MorphTiming, coarse: np.ndarray, path_ts: np.ndarray) -> np.ndarray:
    """N-sample outlines ``coarse`` (F, N, 2) at path times ``path_ts`` (F,) with the keyframes' detail blended
    in (:meth:`~shapes_core.keyframe_detail.DetailLayer.apply`): shape (F, P, 2); ``coarse`` itself without
    ``detail``."""
    if detail is None:
        return coarse
    return detail.apply(coarse, timing.blend_weights(path_ts))


def srvs(path: MorphPath, ts: ArrayLike, progress: ProgressFn = None, should_stop: StopFn = None) -> np.ndarray:
    """SRV points ``q(t)`` of the shape path at user times ``ts`` (points of the shape space, not outlines).

    Parameters
    ----------
    path : MorphPath
    ts : float or array_like of shape (T,)
        Times in the morph's domain (a loop's times wrap around the period).
    progress, should_stop : callable, optional
        As for :func:`shape_path_points`.

    Returns
    -------
    ndarray of shape (T, N, 2)
    """
    path_ts = path.timing.path_time(np.atleast_1d(np.asarray(ts, dtype=float)))
    idx, s = path.shape_curve._local(path_ts)
    return shape_path_points(path.space, path.shape_curve, idx, s, progress, should_stop)


def outlines(path: MorphPath, ts: ArrayLike, progress: ProgressFn = None, should_stop: StopFn = None) -> np.ndarray:
    """Frame outlines at user times ``ts``: shape ``(T, P, 2)``, frame pixel coordinates (x right, y down).

    Every frame has the same number of points in corresponding order (index i follows one material point
    of the outline through the morph). ``progress`` and ``should_stop`` as for :func:`shape_path_points`.
    """
    ts = np.atleast_1d(np.asarray(ts, dtype=float))
    q = srvs(path, ts, progress, should_stop)
    path_ts = path.timing.path_time(ts)
    return _framed(path, path.framing.place(path.space.to_curve(q), path_ts), path_ts)


def speed(
    path: MorphPath,
    ts: ArrayLike,
    step: float = 1e-3,
    progress: ProgressFn = None,
    should_stop: StopFn = None,
) -> np.ndarray:
    """Shape-space speed ``|q'(t)|`` at user times ``ts`` (L2 central difference within each segment).

    ``step`` is in local segment parameter; the difference never straddles a keyframe, so the one-sided
    limits at a keyframe are the two segments' own, and their agreement shows the C1 property. The
    evaluations are batched and warm-started like :func:`srvs`; the speed is 0 during a hold.
    """
    ts = np.atleast_1d(np.asarray(ts, dtype=float))
    curve = path.shape_curve
    idx, s = curve._local(path.timing.path_time(ts))
    h = curve.times[idx + 1] - curve.times[idx]
    both = shape_path_points(
        path.space, curve, np.concatenate([idx, idx]), np.concatenate([s + step, s - step]), progress, should_stop
    )
    fwd, bwd = np.split(both, 2)
    return path.timing.moving(ts) * np.sqrt(path.space.inner(fwd, fwd - bwd, fwd - bwd)) / (2 * step * h)


def keyframe_outlines(path: MorphPath) -> list[np.ndarray]:
    """The frames at the keyframes' times, from the keyframes' own SRV points: each keyframe's outline as the
    morph reproduces it (frame coordinates)."""
    q = path.chain.q
    key_times = path.timing.path_times[: len(q)]
    return list(_framed(path, path.framing.place(path.space.to_curve(q), key_times), key_times))


def keyframe_image_outlines(path: MorphPath) -> np.ndarray:
    """Each keyframe's outline in its own image's pixels at the points of the frames: shape (n, P, 2)."""
    key_times = path.timing.path_times[: len(path.keyframes)]
    return with_detail(path.detail, path.timing, path.chain.curves, key_times)


def keyframe_weights(path: MorphPath, ts: ArrayLike) -> np.ndarray:
    """Each keyframe's weight in the frames at user times ``ts``, shape (T, n): the C1 partition of unity the
    detail and the picture morph blend the keyframes with (one-hot at a keyframe's time)."""
    return path.timing.blend_weights(path.timing.path_time(np.atleast_1d(np.asarray(ts, dtype=float))))


def control_outlines(path: MorphPath) -> list[np.ndarray]:
    """Outlines of the intermediate Bézier control points of the shape path, placed like the frames.

    Each control shape is placed at the pose of the keyframe it belongs to (control points are not on
    the path, so they have no time of their own).
    """
    out: list[np.ndarray] = []
    times = path.shape_curve.times
    for k, seg in enumerate(path.shape_curve.segments):
        inner = seg[1:-1]
        if inner.shape[0] == 0:
            continue
        anchor = np.where(np.arange(inner.shape[0]) < inner.shape[0] / 2, times[k], times[k + 1])
        if inner.shape[0] == 1:  # quadratic: the keyframe it hangs off
            anchor = np.array([times[k + 1] if k == 0 else times[k]])
        out.extend(path.framing.place(path.space.to_curve(inner), anchor))
    return out


def _framed(path: MorphPath, placed: np.ndarray, path_ts: np.ndarray) -> np.ndarray:
    """What the frames show of placed N-sample outlines at path times ``path_ts``: with the keyframes' detail
    blended in, and, in normalised frames, the dense outlines centred at one size as the N-sample ones are."""
    if path.detail is None:
        return placed
    dense = with_detail(path.detail, path.timing, placed, path_ts)
    return path.framing.normalised(dense) if path.framing.normalize else dense


__all__ = [
    "BATCH",
    "control_outlines",
    "keyframe_image_outlines",
    "keyframe_outlines",
    "keyframe_weights",
    "outlines",
    "shape_path_points",
    "speed",
    "srvs",
    "with_detail",
]
