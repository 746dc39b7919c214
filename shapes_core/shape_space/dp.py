"""The dynamic programme of the elastic reparametrisation (:func:`.align.reparametrize_dp`), compiled with numba.

A warp is a path of grid nodes ``(i, j)`` from ``(0, 0)`` to ``(N, N)`` made of the steps ``(di, dj)`` of
:func:`dp_steps` (the slope bound); a step from node ``(i, j)`` earns ``costs[s, b, i, j]``, the grid
:func:`edge_costs` builds from two SRV functions. :func:`solve_dp` finds the path of the largest total for
every batch item ``b``: a row recursion over the nodes, then a backtrack from ``(N, N)``. Of several equally
good steps into a node it keeps the first in the order of :func:`dp_steps` (as ``np.argmax`` does).

:func:`solve_dp_srv` is the same for one curve without the cost grid: each row's costs are computed when the
recursion reaches it (less memory traffic), optionally only in a band around the diagonal (for curves already
nearly aligned; the same path wherever the band holds the best one).

The numpy versions :func:`edge_costs_reference` (the same floating-point operations in the same order) and
:func:`solve_dp_reference` (a Python loop over the rows) are kept for the tests and the benchmark: the compiled
functions return exactly their costs, paths and energies.

The compiled loops run over array slices that start at 0 rather than over offset indices (``j - dj``): numba
lets a negative index count from the end, so an index the compiler cannot prove non-negative costs a check
per element and keeps the loop from vectorising (the row recursion ran 1.8 times slower that way).
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from math import gcd

import numpy as np
from numba import njit


def _jit(fn: Callable) -> Callable:
    """``fn`` compiled on first call and cached on disk, or compiled every run where no cache directory is
    writable (numba tries the package's ``__pycache__``, then a user-wide folder)."""
    try:
        return njit(cache=True)(fn)
    except RuntimeError:  # "cannot cache function ...: no locator available"
        return njit(fn)


def dp_steps(neighbourhood: int) -> np.ndarray:
    """The allowed grid steps: ``(di, dj)`` with ``1 <= di, dj <= neighbourhood`` and ``gcd(di, dj) == 1``.

    Parameters
    ----------
    neighbourhood : int
        Largest ``di`` or ``dj`` (slopes ``dj / di`` from ``1 / neighbourhood`` to ``neighbourhood``).

    Returns
    -------
    steps : ndarray of int64, shape (S, 2)
        ``(di, dj)`` rows, ordered by ``di`` then ``dj``: the order that breaks ties between steps.
    """
    return np.array(_coprime_steps(int(neighbourhood)), dtype=np.int64).reshape(-1, 2)


@functools.lru_cache(maxsize=16)
def _coprime_steps(neighbourhood):
    r = range(1, neighbourhood + 1)
    return tuple((di, dj) for di in r for dj in r if gcd(di, dj) == 1)


def _samples(q1, steps, closed):
    """``q1`` (B, N, 2) at the sub-sample points of every step: shape (K, B, 2, N + 1), ``K = sum di``.

    Row ``k`` belongs to step ``s`` and sub-sample ``r < di`` (in order); column ``j`` is
    ``q1(j + (r + 1/2) dj / di)``, ``q1`` interpolated linearly between its edge midpoints (periodically,
    or held constant beyond the ends when not ``closed``). Columns past ``N - dj`` are never read.
    """
    n = q1.shape[1]
    di, dj = np.repeat(steps[:, 0], steps[:, 0]), np.repeat(steps[:, 1], steps[:, 0])
    r = np.arange(di.size) - np.repeat(np.cumsum(steps[:, 0]) - steps[:, 0], steps[:, 0])
    mid = np.arange(-1, n + 2) + 0.5  # midpoints of q1's edges, one extra each side
    ext = np.arange(-1, n + 2)
    q1ext = q1[:, ext % n if closed else np.clip(ext, 0, n - 1)]  # (B, N + 3, 2)
    t = np.arange(n + 1) + (dj / di * (r + 0.5))[:, None]  # (K, N + 1)
    pos = np.interp(t, mid, np.arange(mid.size, dtype=float))  # fractional index into q1ext
    lo = np.minimum(pos.astype(np.intp), mid.size - 2)
    w = (pos - lo)[None, :, :, None]
    q1s = (1.0 - w) * q1ext[:, lo] + w * q1ext[:, lo + 1]  # (B, K, N + 1, 2)
    return np.ascontiguousarray(q1s.transpose(1, 0, 3, 2))


@_jit
def _samples_compiled(q1, steps, closed):  # pragma: no cover - compiled
    """:func:`_samples`, compiled: the same values (``np.interp`` on the edge midpoints, which are 1 apart,
    is ``(t - mid[k]) + k`` on the piece ``mid[k] <= t < mid[k + 1]``, and ``fp[-1]`` from the last midpoint
    on)."""
    batch, n = q1.shape[0], q1.shape[1]
    n_sub = 0
    for s in range(steps.shape[0]):
        n_sub += steps[s, 0]
    out = np.empty((n_sub, batch, 2, n + 1))
    last = n + 2  # index of the last midpoint, mid[k] = k - 1/2
    k = 0
    for s in range(steps.shape[0]):
        di, dj = steps[s, 0], steps[s, 1]
        for r in range(di):
            offset = dj / di * (r + 0.5)
            for j in range(n + 1):
                t = j + offset
                if t >= last - 0.5:
                    pos = float(last)
                else:
                    m = min(max(int(np.floor(t + 0.5)), 0), last - 1)
                    while m > 0 and m - 0.5 > t:
                        m -= 1
                    while m < last - 1 and m + 0.5 <= t:
                        m += 1
                    pos = (t - (m - 0.5)) + m
                lo = min(int(pos), last - 1)
                w = pos - lo
                # q1ext[m] = q1[(m - 1) mod n] (closed) or q1[clip(m - 1, 0, n - 1)]
                a = (lo - 1) % n if closed else min(max(lo - 1, 0), n - 1)
                b = lo % n if closed else min(max(lo, 0), n - 1)
                for bb in range(batch):
                    for c in range(2):
                        out[k, bb, c, j] = (1.0 - w) * q1[bb, a, c] + w * q1[bb, b, c]
            k += 1
    return out


@_jit
def _fill_costs(q0, q1s, steps):  # pragma: no cover - compiled
    """The cost grid from the sub-samples of :func:`_samples`; as :func:`edge_costs_reference` computes it."""
    n, batch = q0.shape[0], q1s.shape[1]
    costs = np.zeros((steps.shape[0], batch, n, n + 1))
    k = 0
    for s in range(steps.shape[0]):
        di, dj = steps[s, 0], steps[s, 1]
        scale = np.sqrt(dj / di) / n
        for b in range(batch):
            for i in range(n + 1 - di):
                row = costs[s, b, i]
                for r in range(di):
                    x, y, qx, qy = q0[i + r, 0], q0[i + r, 1], q1s[k + r, b, 0], q1s[k + r, b, 1]
                    for j in range(n + 1 - dj):
                        row[j] += x * qx[j] + y * qy[j]
                for j in range(n + 1 - dj):
                    row[j] *= scale
        k += di
    return costs


def _prepare(q0, q1, steps):
    q0 = np.ascontiguousarray(q0, dtype=np.float64)
    q1 = np.asarray(q1, dtype=np.float64)
    steps = np.ascontiguousarray(steps, dtype=np.int64)
    if q0.ndim != 2 or q1.ndim != 3 or q1.shape[1:] != q0.shape or q0.shape[1] != 2:
        raise ValueError(f"need q0 of shape (N, 2) and q1 of shape (B, N, 2), not {q0.shape} and {q1.shape}")
    return q0, q1, steps


def edge_costs(q0: np.ndarray, q1: np.ndarray, steps: np.ndarray, closed: bool = True) -> np.ndarray:
    """The DP's grid of step costs: what each step of a warp earns towards ``<q0, (q1 o gamma) sqrt(gamma')>``.

    Parameters
    ----------
    q0 : ndarray of shape (N, 2)
        Reference SRV function, piecewise constant on the edges ``[k / N, (k + 1) / N)``.
    q1 : ndarray of shape (B, N, 2)
        The SRV functions to reparametrise, interpolated linearly between their edge midpoints.
    steps : ndarray of int, shape (S, 2)
        The grid steps ``(di, dj)`` (:func:`dp_steps`).
    closed : bool
        ``q1`` is periodic; with False it is held constant beyond its first and last edge midpoints.

    Returns
    -------
    costs : ndarray of shape (S, B, N, N + 1)
        ``costs[s, b, i, j]`` for the step ``(di, dj) = steps[s]`` from node ``(i, j)`` to ``(i + di, j + dj)``:
        ``sqrt(dj / di) / N sum_r <q0_{i + r}, q1_b(j + (r + 1/2) dj / di)>`` over ``r < di``; zero where the
        step would leave the grid.
    """
    q0, q1, steps = _prepare(q0, q1, steps)
    return _fill_costs(q0, _samples_compiled(np.ascontiguousarray(q1), steps, bool(closed)), steps)


def edge_costs_reference(q0: np.ndarray, q1: np.ndarray, steps: np.ndarray, closed: bool = True) -> np.ndarray:
    """:func:`edge_costs` in numpy, vectorised over each step's grid; for the tests and the benchmark."""
    q0, q1, steps = _prepare(q0, q1, steps)
    n = q0.shape[0]
    q1s = _samples(q1, steps, closed)
    costs = np.zeros((len(steps), q1.shape[0], n, n + 1))
    k = 0
    for s, (di, dj) in enumerate(steps.tolist()):
        cost = costs[s, :, : max(n + 1 - di, 0), : max(n + 1 - dj, 0)]
        for r in range(di):
            x, y = (q0[r : r + cost.shape[1], c, None] for c in (0, 1))
            cost += x * q1s[k + r, :, None, 0, : cost.shape[2]] + y * q1s[k + r, :, None, 1, : cost.shape[2]]
        cost *= np.sqrt(dj / di) / n
        k += di
    return costs


@_jit
def _forward(costs, steps):  # pragma: no cover - compiled
    """Best total ``energy[b, i, j]`` of a path from ``(0, 0)`` to every node, and the step ``choice`` into it.

    Row by row; within a row, step by step over the whole row, keeping a candidate only if it is strictly
    better (so the first best step wins). Unreachable nodes: ``-inf`` and step 0.
    """
    n_steps, batch, n = costs.shape[0], costs.shape[1], costs.shape[2]
    energy = np.full((batch, n + 1, n + 1), -np.inf)
    choice = np.zeros((batch, n + 1, n + 1), dtype=np.int32)
    for b in range(batch):
        energy[b, 0, 0] = 0.0
        for i in range(1, n + 1):
            row, arg = energy[b, i], choice[b, i]
            for s in range(n_steps):
                di, dj = steps[s, 0], steps[s, 1]
                if di > i or dj > n:
                    continue
                # the loop over slices that start at 0: an index the compiler knows is not negative, so that
                # the loop vectorises (``j - dj`` defeats that)
                m = n + 1 - dj
                prev, cost, into, step = energy[b, i - di, :m], costs[s, b, i - di, :m], row[dj:], arg[dj:]
                for j in range(m):
                    e = prev[j] + cost[j]
                    if e > into[j]:
                        into[j] = e
                        step[j] = s
    return energy, choice


@_jit
def _forward_srv(q0, q1s, steps, lo, hi):  # pragma: no cover - compiled
    """:func:`_forward` of one grid fused with :func:`_fill_costs`: each row's step costs are computed when the
    recursion needs them (the same products and sums, in the same order: the same energies), and only
    between nodes of the band ``lo[i] <= j <= hi[i]`` (the whole grid for ``lo = 0``, ``hi = N``)."""
    n, n_steps = q0.shape[0], steps.shape[0]
    energy = np.full((1, n + 1, n + 1), -np.inf)
    choice = np.zeros((1, n + 1, n + 1), dtype=np.int32)
    energy[0, 0, 0] = 0.0
    first = np.zeros(n_steps, dtype=np.int64)  # row of q1s where each step's sub-samples start
    for s in range(1, n_steps):
        first[s] = first[s - 1] + steps[s - 1, 0]
    buffer = np.empty(n + 1)
    for i in range(1, n + 1):
        row, arg = energy[0, i], choice[0, i]
        for s in range(n_steps):
            di, dj = steps[s, 0], steps[s, 1]
            if di > i:
                continue
            i0 = i - di
            j0 = max(dj, lo[i], lo[i0] + dj)  # the steps (i0, j - dj) -> (i, j), j = j0 .. j0 + m - 1
            m = min(n, hi[i], hi[i0] + dj) + 1 - j0
            if m <= 0:
                continue
            cost = buffer[:m]  # slices from 0, as in _forward
            for j in range(m):
                cost[j] = 0.0
            for r in range(di):
                x, y, k = q0[i0 + r, 0], q0[i0 + r, 1], first[s] + r
                qx, qy = q1s[k, 0, 0, j0 - dj : j0 - dj + m], q1s[k, 0, 1, j0 - dj : j0 - dj + m]
                for j in range(m):
                    cost[j] += x * qx[j] + y * qy[j]
            scale = np.sqrt(dj / di) / n
            prev, into, step = energy[0, i0, j0 - dj : j0 - dj + m], row[j0 : j0 + m], arg[j0 : j0 + m]
            for j in range(m):
                e = prev[j] + cost[j] * scale
                if e > into[j]:
                    into[j] = e
                    step[j] = s
    return energy, choice


@_jit
def _backtrack(choice, steps):  # pragma: no cover - compiled
    """``gamma[b, k] = gamma(k / N)`` along the chosen steps back from ``(N, N)``, linear between the nodes.

    Evaluated as ``np.interp`` does (``slope * (k - i0) + j0``, nodes exact), then divided by ``N``.
    """
    batch, n = choice.shape[0], choice.shape[1] - 1
    gamma = np.empty((batch, n + 1))
    for b in range(batch):
        i = j = n
        gamma[b, n] = 1.0
        while i > 0:
            s = choice[b, i, j]
            i0, j0 = i - steps[s, 0], j - steps[s, 1]
            slope = float(j - j0) / float(i - i0)
            gamma[b, i0] = j0 / n
            for k in range(i0 + 1, i):
                gamma[b, k] = (slope * float(k - i0) + float(j0)) / n
            i, j = i0, j0
    return gamma


def _check(costs, steps):
    costs = np.ascontiguousarray(costs, dtype=np.float64)
    steps = np.ascontiguousarray(steps, dtype=np.int64).reshape(-1, 2)
    if costs.ndim != 4 or costs.shape[3] != costs.shape[2] + 1 or costs.shape[0] != steps.shape[0]:
        raise ValueError(f"costs of shape {costs.shape} do not match {steps.shape[0]} steps: need (S, B, N, N + 1)")
    if steps.size and steps.min() < 1:
        raise ValueError(f"steps must move forward in both i and j (di, dj >= 1), not {steps.tolist()}")
    return costs, steps


def _reached(best, steps):
    """The best totals at ``(N, N)`` (a copy), checked to be paths."""
    if not np.all(best > -np.inf):
        raise ValueError(f"no path of the steps {steps.tolist()} reaches the end of the grid")
    return best.copy()


def solve_dp(costs: np.ndarray, steps: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Best path through a grid of step costs, for a batch of grids (compiled).

    Parameters
    ----------
    costs : ndarray of shape (S, B, N, N + 1)
        ``costs[s, b, i, j]``: what the step ``steps[s]`` from node ``(i, j)`` earns in grid ``b`` (not NaN;
        ``-inf`` forbids a step). Only the entries with ``i + di <= N`` and ``j + dj <= N`` are read.
    steps : ndarray of int, shape (S, 2)
        The allowed steps ``(di, dj)``, ``di, dj >= 1`` (:func:`dp_steps`); ties go to the first.

    Returns
    -------
    gamma : ndarray of shape (B, N + 1)
        The best path as a warp: ``gamma[b, k] = j(k) / N`` at ``k = 0 .. N``, the path's ``j`` at ``i = k``,
        linear between its nodes; increasing from 0 to 1.
    energy : ndarray of shape (B,)
        The best total cost.

    Raises
    ------
    ValueError
        If the shapes do not match, a step does not advance in both ``i`` and ``j``, or no path of the steps
        reaches ``(N, N)``.
    """
    costs, steps = _check(costs, steps)
    energy, choice = _forward(costs, steps)
    n = costs.shape[2]
    best = _reached(energy[:, n, n], steps)
    return _backtrack(choice, steps), best


def solve_dp_reference(costs: np.ndarray, steps: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """:func:`solve_dp` in numpy: a Python loop over the rows, each row and the batch vectorised.

    The reference the compiled version is tested against (same paths, same energies); slow.
    """
    costs, steps = _check(costs, steps)
    n_steps, batch, n = costs.shape[:3]
    energy = np.full((n + 1, batch, n + 1), -np.inf)
    energy[0, :, 0] = 0.0
    choice = np.zeros((n + 1, batch, n + 1), dtype=np.intp)
    cand = np.full((n_steps, batch, n + 1), -np.inf)
    rows, cols = np.meshgrid(np.arange(batch), np.arange(n + 1), indexing="ij")
    for i in range(1, n + 1):
        for s, (di, dj) in enumerate(steps.tolist()):
            i0 = i - di
            if i0 >= 0 and dj <= n:
                np.add(energy[i0, :, : n + 1 - dj], costs[s, :, i0, : n + 1 - dj], out=cand[s, :, dj:])
        arg = np.argmax(cand, axis=0)
        choice[i] = arg
        energy[i] = cand[arg, rows, cols]
    best = _reached(energy[n, :, n], steps)
    gammas = np.empty((batch, n + 1))
    for b in range(batch):  # backtrack from (N, N): O(N) steps each
        path_i, path_j = [n], [n]
        i = j = n
        while i > 0:
            di, dj = steps[choice[i, b, j]]
            i, j = i - di, j - dj
            path_i.append(i)
            path_j.append(j)
        gammas[b] = np.interp(np.arange(n + 1), path_i[::-1], path_j[::-1]) / n
    return gammas, best


def solve_dp_srv(
    q0: np.ndarray, q1: np.ndarray, steps: np.ndarray, closed: bool = True, width: int | None = None
) -> tuple[np.ndarray, float, bool]:
    """``solve_dp(edge_costs(q0, q1[None], steps, closed), steps)`` for one curve, without the cost grid: the
    costs of each row are computed as the recursion reaches it (the same warp and energy, to the last bit,
    in less time and memory); optionally only within ``width`` columns of the diagonal.

    Parameters
    ----------
    q0, q1 : ndarray of shape (N, 2)
        As in :func:`edge_costs` (one curve ``q1``).
    steps : ndarray of int, shape (S, 2)
        The grid steps (:func:`dp_steps`).
    closed : bool
        As in :func:`edge_costs`.
    width : int, optional
        Search only the paths with ``|j - i| <= width`` (1 or more). Where the best path of the whole grid
        lies inside that band, the result is still that path with its energy, to the last bit.

    Returns
    -------
    gamma : ndarray of shape (N + 1,)
        The best path (inside the band) as a warp, as :func:`solve_dp` returns it.
    energy : float
        Its total.
    inside : bool
        Whole grid, or the path keeps more than one column away from the band's edges (where they are not
        the grid's): False says the band may have cut off a better path.

    Raises
    ------
    ValueError
        If the shapes do not match, or ``width`` is below 1.
    """
    q0, q1b, steps = _prepare(q0, np.asarray(q1, dtype=float)[None], steps)
    if steps.size and steps.min() < 1:
        raise ValueError(f"steps must move forward in both i and j (di, dj >= 1), not {steps.tolist()}")
    n = q0.shape[0]
    lo, hi = np.zeros(n + 1, dtype=np.int64), np.full(n + 1, n, dtype=np.int64)
    if width is not None:
        if int(width) < 1:
            raise ValueError(f"the band needs a half-width of 1 column or more, not {width}")
        diagonal = np.arange(n + 1)
        lo, hi = np.maximum(diagonal - int(width), 0), np.minimum(diagonal + int(width), n)
    energy, choice = _forward_srv(q0, _samples_compiled(np.ascontiguousarray(q1b), steps, bool(closed)), steps, lo, hi)
    best = float(_reached(energy[:, n, n], steps)[0])
    gamma = _backtrack(choice, steps)[0]
    j = gamma * n
    inside = bool(np.all(((j > lo + 1) | (lo == 0)) & ((j < hi - 1) | (hi == n))))
    return gamma, best, inside


__all__ = ["dp_steps", "edge_costs", "edge_costs_reference", "solve_dp", "solve_dp_reference", "solve_dp_srv"]
