"""The compiled dynamic programme (shapes_core.shape_space.dp) against its numpy reference, and what any DP of
the elastic reparametrisation must satisfy (monotone warps within the slope bound, the identity, a known warp,
the best of all paths on small grids)."""

from __future__ import annotations

import functools
import itertools

import numba
import numpy as np
import pytest

from shapes_core.contours import extract_contour
from shapes_core.polygon import sample_closed
from shapes_core.shape_space import dp
from shapes_core.shape_space.align import reparametrize_dp, reparametrize_dp_reference, srv_of_outline
from shapes_core.shape_space.srv import l2_inner, prepare_outline, srv_from_curve
from tests import hard_shapes as hs
from tests.shape_space.curves import blob, ellipse, smooth_warp, star


def both(costs, steps):
    """Compiled and reference solutions of one grid, checked identical: (gamma, energy)."""
    gamma, energy = dp.solve_dp(costs, steps)
    ref_gamma, ref_energy = dp.solve_dp_reference(costs, steps)
    np.testing.assert_array_equal(gamma, ref_gamma)
    np.testing.assert_array_equal(energy, ref_energy)
    return gamma, energy


def solve_srv(q0, q1, neighbourhood, closed=True):
    """Compiled and reference costs and solutions for SRVs, checked identical: (gamma, energy, costs, steps)."""
    steps = dp.dp_steps(neighbourhood)
    costs = dp.edge_costs(q0, q1, steps, closed)
    np.testing.assert_array_equal(costs, dp.edge_costs_reference(q0, q1, steps, closed))
    return *both(costs, steps), costs, steps


def path_nodes(gamma):
    """The grid nodes ``(i, j)`` of a DP warp: steps with ``gcd(di, dj) = 1`` pass no other node."""
    n = gamma.size - 1
    j = gamma * n
    on = np.flatnonzero(np.abs(j - np.round(j)) < 1e-9)
    return on, np.round(j[on]).astype(int)


def path_energy(costs, steps, b, nodes):
    index = {(int(di), int(dj)): s for s, (di, dj) in enumerate(steps)}
    i, j = nodes
    return sum(costs[index[di, dj], b, i0, j0] for i0, j0, di, dj in zip(i[:-1], j[:-1], np.diff(i), np.diff(j)))


def check_warp(gamma, neighbourhood):
    """Increasing from 0 to 1 with every slope within the bound."""
    n = gamma.shape[-1] - 1
    assert np.all(gamma[..., 0] == 0.0) and np.all(gamma[..., -1] == 1.0)
    slopes = np.diff(gamma, axis=-1) * n
    assert slopes.min() >= 1.0 / neighbourhood - 1e-12 and slopes.max() <= neighbourhood + 1e-12


@functools.cache
def silhouette_srv(name, n):
    return srv_of_outline(prepare_outline(extract_contour(hs.SHAPES[name]())), n)


# ------------------------------------------------------------------ compiled == reference
def test_steps_are_the_coprime_pairs_within_the_neighbourhood_in_order():
    assert dp.dp_steps(1).tolist() == [[1, 1]]
    assert dp.dp_steps(3).tolist() == [[1, 1], [1, 2], [1, 3], [2, 1], [2, 3], [3, 1], [3, 2]]
    assert len(dp.dp_steps(6)) == 23


@pytest.mark.parametrize("n", [1, 2, 5, 31])
@pytest.mark.parametrize("neighbourhood", [1, 2, 3, 4, 5, 6])
def test_compiled_dp_matches_the_reference_on_random_grids(n, neighbourhood):
    rng = np.random.default_rng(100 * n + neighbourhood)
    steps = dp.dp_steps(neighbourhood)
    shape = (len(steps), 3, n, n + 1)
    gamma, _ = both(rng.normal(size=shape), steps)
    check_warp(gamma, neighbourhood)
    both(rng.normal(size=shape)[:, :1], steps)  # a single grid
    # small integers: many exactly equal paths, so the tie-breaking (first best step) is what is compared
    gamma, _ = both(rng.integers(0, 3, size=shape).astype(float), steps)
    check_warp(gamma, neighbourhood)


@pytest.mark.parametrize("closed", [True, False])
@pytest.mark.parametrize("n", [3, 16, 64])
def test_compiled_costs_and_dp_match_the_reference_on_random_srvs(n, closed):
    rng = np.random.default_rng(n)
    q0, q1 = rng.normal(size=(n, 2)), rng.normal(size=(4, n, 2))
    for neighbourhood in range(1, 7):
        gamma, energy, costs, steps = solve_srv(q0, q1, neighbourhood, closed)
        check_warp(gamma, neighbourhood)
        for q, expected in ((q1, gamma), (q1[2], gamma[2])):  # a batch and a single curve
            for reparametrize in (reparametrize_dp, reparametrize_dp_reference):
                np.testing.assert_array_equal(reparametrize(q0, q, neighbourhood, closed), expected)
        # the energy is the cost of the returned path
        for b in range(len(q1)):
            assert path_energy(costs, steps, b, path_nodes(gamma[b])) == pytest.approx(energy[b], abs=1e-12)


@pytest.mark.parametrize("pair", [("horse", "deer"), ("cup", "octopus"), ("bird", "fish")])
def test_compiled_dp_matches_the_reference_on_silhouettes(pair):
    n = 100
    q0, q1 = (silhouette_srv(name, n) for name in pair)
    for neighbourhood in (3, 4, 6):
        gamma, _, _, _ = solve_srv(q0, np.stack([q1, np.roll(q1, 17, axis=0)]), neighbourhood)
        check_warp(gamma, neighbourhood)
    # an open piece of each, as the pins' arcs are matched
    gamma, _, _, _ = solve_srv(q0[:40], q1[None, 10:50], 4, closed=False)
    check_warp(gamma, 4)


# ------------------------------------------------------------------ properties of the optimum
@pytest.mark.parametrize("neighbourhood", [2, 3])
def test_the_dp_finds_the_best_of_all_paths_on_small_grids(neighbourhood):
    n = 6
    steps = dp.dp_steps(neighbourhood)
    costs = np.random.default_rng(neighbourhood).normal(size=(len(steps), 2, n, n + 1))

    def paths(i, j):  # every path from (i, j) to (n, n)
        if (i, j) == (n, n):
            yield [(i, j)]
        for di, dj in steps:
            if i + di <= n and j + dj <= n:
                yield from ([(i, j), *rest] for rest in paths(i + di, j + dj))

    _, energy = both(costs, steps)
    for b in range(2):
        totals = [path_energy(costs, steps, b, np.array(p).T) for p in paths(0, 0)]
        assert energy[b] == pytest.approx(max(totals), abs=1e-12)


@pytest.mark.parametrize("neighbourhood", [1, 4])
def test_a_curve_matched_to_itself_keeps_the_identity(neighbourhood):
    for q in (srv_of_outline(prepare_outline(star()), 100), silhouette_srv("horse", 100)):
        gamma, _, _, _ = solve_srv(q, q[None], neighbourhood)
        np.testing.assert_array_equal(gamma[0], np.arange(101) / 100)


def test_a_known_warp_is_recovered():
    n = 128
    u = np.arange(n) / n
    for curve in (star(k=4, amp=0.35), ellipse(), blob(3)):
        poly = prepare_outline(curve)
        warp = smooth_warp(2 * np.pi * u, 0.5) / (2 * np.pi)  # increasing, fixes 0 and 1; slopes 0.5 .. 1.5
        q0, q1 = (srv_from_curve(sample_closed(poly, t)) for t in (u, warp))
        q0, q1 = q0 / np.sqrt(l2_inner(q0, q0)), q1 / np.sqrt(l2_inner(q1, q1))
        gamma, energy, _, _ = solve_srv(q0, q1[None], 4)
        back = np.interp(gamma[0, :-1], np.append(u, 1.0), np.append(warp, 1.0))  # warp(gamma(t)) ~ t
        assert np.max(np.abs(back - u)) < 2.0 / n
        assert energy[0] > l2_inner(q0, q1)


# ------------------------------------------------------------------ checks and the cache fallback
def test_mismatched_or_impossible_grids_are_refused():
    steps = dp.dp_steps(2)
    with pytest.raises(ValueError, match="do not match"):
        dp.solve_dp(np.zeros((len(steps), 1, 4, 4)), steps)
    with pytest.raises(ValueError, match="di, dj >= 1"):
        dp.solve_dp(np.zeros((1, 1, 4, 5)), np.array([[1, 0]]))
    for solve in (dp.solve_dp, dp.solve_dp_reference):
        with pytest.raises(ValueError, match="no path"):
            solve(np.zeros((1, 1, 4, 5)), np.array([[1, 2]]))
    with pytest.raises(ValueError, match=r"q1 of shape \(B, N, 2\)"):
        dp.edge_costs(np.zeros((5, 2)), np.zeros((1, 4, 2)), steps)


def test_kernels_compile_without_a_writable_cache(monkeypatch):
    def njit_without_cache(fn=None, cache=False):  # numba's error when no cache directory is writable
        if cache:
            raise RuntimeError("cannot cache function 'f': no locator available for file 'f.py'")
        return numba.njit(fn)

    monkeypatch.setattr(dp, "njit", njit_without_cache)
    add_one = dp._jit(lambda x: x + 1)
    assert add_one(1) == 2


def test_all_small_grids_agree():
    """Every step set of the neighbourhoods on every grid up to N = 4, single and batch."""
    rng = np.random.default_rng(0)
    for n, neighbourhood in itertools.product(range(1, 5), range(1, 5)):
        steps = dp.dp_steps(neighbourhood)
        both(rng.normal(size=(len(steps), 2, n, n + 1)), steps)


# ------------------------------------------------------------------ the compiled sub-samples and the band
@pytest.mark.parametrize("closed", [True, False])
def test_compiled_sub_samples_are_the_numpy_ones(closed):
    rng = np.random.default_rng(7)
    for n, neighbourhood in itertools.product((1, 2, 3, 5, 16, 64, 201), (1, 2, 4, 6)):
        steps = dp.dp_steps(neighbourhood)
        q1 = rng.normal(size=(3, n, 2))
        np.testing.assert_array_equal(dp._samples_compiled(q1, steps, closed), dp._samples(q1, steps, closed))


@pytest.mark.parametrize("closed", [True, False])
@pytest.mark.parametrize("n", [1, 3, 16, 64])
def test_the_dp_without_a_cost_grid_is_the_dp_of_the_cost_grid(n, closed):
    rng = np.random.default_rng(n + 1)
    q0, q1 = rng.normal(size=(n, 2)), rng.normal(size=(n, 2))
    for neighbourhood in range(1, 7):
        steps = dp.dp_steps(neighbourhood)
        gamma, energy = dp.solve_dp(dp.edge_costs(q0, q1[None], steps, closed), steps)
        gamma_srv, energy_srv, inside = dp.solve_dp_srv(q0, q1, steps, closed)
        np.testing.assert_array_equal(gamma_srv, gamma[0])
        assert energy_srv == energy[0] and inside
    for name, other in (("horse", "deer"), ("cup", "octopus")):
        q0, q1 = silhouette_srv(name, 100), silhouette_srv(other, 100)
        steps = dp.dp_steps(4)
        gamma, energy = dp.solve_dp(dp.edge_costs(q0, q1[None], steps, closed), steps)
        gamma_srv, energy_srv, _ = dp.solve_dp_srv(q0, q1, steps, closed)
        np.testing.assert_array_equal(gamma_srv, gamma[0])
        assert energy_srv == energy[0]


def _deviation(gamma):
    """Largest distance of a DP warp from the diagonal, in columns."""
    n = gamma.size - 1
    return float(np.max(np.abs(gamma * n - np.arange(n + 1))))


@pytest.mark.parametrize("closed", [True, False])
@pytest.mark.parametrize("neighbourhood", [2, 4])
def test_the_banded_dp_is_the_whole_grids_dp_where_the_band_holds_its_path(neighbourhood, closed):
    """Curves near alignment (a silhouette against a slightly warped copy, and against another one): wherever
    the whole grid's best path keeps inside the band, the banded DP returns that path and its energy to the
    last bit; a band too narrow for it is reported (``inside`` False) or holds a path no better."""
    n = 100
    steps = dp.dp_steps(neighbourhood)
    u = np.arange(n) / n
    checked = 0
    for name, other in (("horse", "deer"), ("cup", "octopus"), ("bird", "bird")):
        poly = prepare_outline(extract_contour(hs.SHAPES[name]()))
        q0 = srv_of_outline(poly, n)
        for q1 in (
            srv_from_curve(sample_closed(poly, u + 0.03 * np.sin(2 * np.pi * u))),
            silhouette_srv(other, n),
        ):
            full_gamma, full_energy = dp.solve_dp(dp.edge_costs(q0, q1[None], steps, closed), steps)
            deviation = _deviation(full_gamma[0])
            for width in (3, 8, 16, 40, n):
                gamma, energy, inside = dp.solve_dp_srv(q0, q1, steps, closed, width)
                check_warp(gamma, neighbourhood)
                assert _deviation(gamma) <= width + 1e-9
                assert energy <= full_energy[0]
                if deviation <= width:
                    checked += 1
                    np.testing.assert_array_equal(gamma, full_gamma[0])
                    assert energy == full_energy[0]
                if width >= n:
                    assert inside
                if not np.array_equal(gamma, full_gamma[0]):
                    assert energy < full_energy[0] or not inside or deviation > width
    assert checked >= 6


def test_a_band_cutting_off_the_best_path_is_reported():
    """A warp far from the identity (a start point shifted by 20 samples) does not fit a band of 5 columns:
    the banded path runs along its edge."""
    n = 100
    steps = dp.dp_steps(4)
    poly = prepare_outline(blob(3))
    u = np.arange(n) / n
    q0 = srv_from_curve(sample_closed(poly, u))
    q1 = srv_from_curve(sample_closed(poly, u + 0.25 * np.sin(np.pi * u) ** 2))
    full_gamma, _ = dp.solve_dp(dp.edge_costs(q0, q1[None], steps), steps)
    assert _deviation(full_gamma[0]) > 8
    _, _, inside = dp.solve_dp_srv(q0, q1, steps, width=5)
    assert not inside
    with pytest.raises(ValueError, match="half-width"):
        dp.solve_dp_srv(q0, q1, steps, width=0)


def test_reparametrize_dp_with_a_band_falls_back_to_the_whole_grid():
    n = 100
    poly = prepare_outline(blob(3))
    u = np.arange(n) / n
    q0 = srv_from_curve(sample_closed(poly, u))
    for warp in (0.02 * np.sin(2 * np.pi * u), 0.25 * np.sin(np.pi * u) ** 2):  # near and far from the identity
        q1 = srv_from_curve(sample_closed(poly, u + warp))
        for band in (5, 16):
            np.testing.assert_array_equal(reparametrize_dp(q0, q1, band=band), reparametrize_dp(q0, q1))
