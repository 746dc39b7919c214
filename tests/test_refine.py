"""The gradient refinement of an elastic warp (shapes_core/shape_space/refine.py)."""

from __future__ import annotations

import numpy as np
import pytest

from shapes_core.shape_space.align import srv_of_outline
from shapes_core.shape_space.refine import _WarpObjective, refine_warp


def _curve(m, a=0.3, b=0.2):
    t = np.linspace(0.0, 2.0 * np.pi, m, endpoint=False)
    return np.c_[np.cos(t) * (1.0 + a * np.sin(3 * t)), np.sin(t) * (1.0 + b * np.cos(2 * t))]


def _variables(u):
    gaps = np.diff(np.append(u, u[0] + 1.0))
    return np.concatenate([[u[0]], np.log(gaps)])


@pytest.mark.parametrize("theta", [None, 0.3])
def test_the_analytic_gradient_matches_finite_differences(theta):
    """Central differences of -F in every variable (start and log-spacings), free and fixed rotation."""
    rng = np.random.default_rng(0)
    poly = _curve(60)
    q0 = srv_of_outline(_curve(80, 0.1, 0.4), 40)
    objective = _WarpObjective(q0, poly, theta)
    x0 = _variables(np.sort(rng.uniform(0.0, 1.0, 40)))
    _, grad = objective(x0)
    h = 1e-7
    numeric = np.array([(objective(x0 + e)[0] - objective(x0 - e)[0]) / (2 * h) for e in np.eye(x0.size) * h])
    assert np.max(np.abs(grad - numeric)) < 1e-6 * max(1.0, np.max(np.abs(numeric)))


def test_the_value_is_the_cosine_to_the_reference_and_a_perturbed_warp_is_recovered():
    """Aligning an outline to its own uniform SRV from a perturbed warp: refining takes the value back to
    (nearly) 1 and the warp back to (nearly) uniform; the returned value is F of the returned warp."""
    poly = _curve(400)
    n = 64
    q0 = srv_of_outline(poly, n)
    grid = np.arange(n) / n
    start = grid + 0.3 / n * np.sin(2 * np.pi * 3 * grid)
    objective = _WarpObjective(q0, poly, None)
    before = -objective(_variables(start))[0]
    u, value = refine_warp(q0, poly, start, iterations=200)
    assert value == pytest.approx(-objective(_variables(u))[0], abs=1e-12)
    assert 1.0 - value < 0.05 * (1.0 - before), (before, value)
    assert np.max(np.abs(u - grid)) < 0.1 / n
