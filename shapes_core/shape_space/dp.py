"""The dynamic programme of the elastic reparametrisation (:func:`.align.reparametrize_dp`), compiled with numba.

A warp is a path of grid nodes ``(i, j)`` from ``(0, 0)`` to ``(N, N)`` made of the steps ``(di, dj)`` of
:func:`dp_steps` (the slope bound); a step from node ``(i, j)`` earns ``costs[s, b, i, j]``, the grid
:func:`edge_costs` builds from two SRV functions. :func:`solve_dp` finds the path of the largest total for
every batch item ``b``: a row recursion over the nodes, then a backtrack from ``(N, N)``. Of several equally
good steps into a node it keeps the first in the order of :func:`dp_steps` (as ``np.argmax`` does).

The numpy versions :func:`edge_costs_reference` (the same floating-point operations in the same order) and
:func:`solve_dp_reference` (a Python loop over the rows) are kept for the tests and the benchmark: the compiled
functions return exactly their costs, paths and energies.
"""

from __future__ import annotations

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
    r = range(1, neighbourhood + 1)
    return np.array([(di, dj) for di in r for dj in r if gcd(di, dj) == 1], dtype=np.int64).reshape(-1, 2)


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
    return _fill_costs(q0, _samples(q1, steps, closed), steps)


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
                if di > i:
                    continue
                prev, cost = energy[b, i - di], costs[s, b, i - di]
                for j in range(dj, n + 1):
                    e = prev[j - dj] + cost[j - dj]
                    if e > row[j]:
                        row[j] = e
                        arg[j] = s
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


# ------------------------------------------------------------------ the DP in a band of the grid
@_jit
def _forward_banded(q0, q1s, steps, lo, hi):  # pragma: no cover - compiled
    """:func:`_forward` restricted to the nodes ``lo[i] <= j <= hi[i]`` of each row ``i``, one grid, with the
    step costs computed on the fly (the products and sums of :func:`_fill_costs`, in its order), so that a
    path inside the band gets exactly the energy it gets in the whole grid. Nodes outside: ``-inf``."""
    n = q0.shape[0]
    energy = np.full((1, n + 1, n + 1), -np.inf)
    choice = np.zeros((1, n + 1, n + 1), dtype=np.int32)
    energy[0, 0, 0] = 0.0
    first = np.zeros(steps.shape[0], dtype=np.int64)  # row of q1s where each step's sub-samples start
    for s in range(1, steps.shape[0]):
        first[s] = first[s - 1] + steps[s - 1, 0]
    for i in range(1, n + 1):
        row, arg = energy[0, i], choice[0, i]
        for s in range(steps.shape[0]):
            di, dj = steps[s, 0], steps[s, 1]
            if di > i:
                continue
            i0 = i - di
            prev = energy[0, i0]
            scale = np.sqrt(dj / di) / n
            k = first[s]
            for j in range(max(lo[i], lo[i0] + dj), min(hi[i], hi[i0] + dj) + 1):
                before = prev[j - dj]
                if before == -np.inf:
                    continue
                cost = 0.0
                for r in range(di):
                    cost += q0[i0 + r, 0] * q1s[k + r, 0, 0, j - dj] + q0[i0 + r, 1] * q1s[k + r, 0, 1, j - dj]
                e = before + cost * scale
                if e > row[j]:
                    row[j] = e
                    arg[j] = s
    return energy, choice


def solve_dp_banded(
    q0: np.ndarray, q1: np.ndarray, steps: np.ndarray, lo: np.ndarray, hi: np.ndarray, closed: bool = True
) -> tuple[np.ndarray, float]:
    """The best path of the grid of ``edge_costs(q0, q1[None], steps, closed)`` among those inside a band.

    Parameters
    ----------
    q0, q1 : ndarray of shape (N, 2)
        As in :func:`edge_costs` (one curve ``q1``).
    steps : ndarray of int, shape (S, 2)
        The grid steps (:func:`dp_steps`).
    lo, hi : ndarray of int, shape (N + 1,)
        The band: the path may pass node ``(i, j)`` only if ``lo[i] <= j <= hi[i]`` (``(0, 0)`` and ``(N, N)``
        must be in it).

    Returns
    -------
    gamma : ndarray of shape (N + 1,)
        As :func:`solve_dp` returns it. Where the whole grid's best path lies inside the band, this is that
        path, with the same energy to the last bit (the costs are summed in the same order).
    energy : float
        Its total; ``-inf`` when no path of the steps stays inside the band (``gamma`` is then meaningless).

    Raises
    ------
    ValueError
        If the shapes do not match or the band leaves out ``(0, 0)`` or ``(N, N)``.
    """
    q0, q1b, steps = _prepare(q0, np.asarray(q1, dtype=float)[None], steps)
    n = q0.shape[0]
    lo = np.ascontiguousarray(lo, dtype=np.int64)
    hi = np.ascontiguousarray(hi, dtype=np.int64)
    if lo.shape != (n + 1,) or hi.shape != (n + 1,) or lo[0] > 0 or hi[0] < 0 or lo[n] > n or hi[n] < n:
        raise ValueError(f"a band of the grid needs lo, hi of shape ({n + 1},) that hold (0, 0) and ({n}, {n})")
    energy, choice = _forward_banded(q0, _samples(q1b, steps, closed), steps, lo, hi)
    best = float(energy[0, n, n])
    if best == -np.inf:
        return np.linspace(0.0, 1.0, n + 1), best
    return _backtrack(choice, steps)[0], best


def band_around(gamma: np.ndarray, n: int, width: float) -> tuple[np.ndarray, np.ndarray]:
    """The band of an ``n x n`` grid within ``width`` columns of a warp: the ``lo, hi`` of :func:`solve_dp_banded`.

    Parameters
    ----------
    gamma : ndarray of shape (M + 1,)
        A warp at ``k / M`` (increasing from 0 to 1), e.g. the solution on a coarser grid.
    n : int
        Rows of the grid (``N``).
    width : float
        Half-width of the band in columns.

    Returns
    -------
    lo, hi : ndarray of int64, shape (N + 1,)
        In row ``i``, the columns ``j`` with ``|j - N gamma(i / N)| <= width``, within ``0 .. N``.
    """
    m = gamma.size - 1
    centre = n * np.interp(np.arange(n + 1) / n, np.arange(m + 1) / m, gamma)
    lo = np.clip(np.ceil(centre - width - 1e-9), 0, n).astype(np.int64)
    hi = np.clip(np.floor(centre + width + 1e-9), 0, n).astype(np.int64)
    lo[0], hi[-1] = 0, n
    return lo, hi


__all__ = [
    "band_around",
    "dp_steps",
    "edge_costs",
    "edge_costs_reference",
    "solve_dp",
    "solve_dp_banded",
    "solve_dp_reference",
]
