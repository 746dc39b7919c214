"""Keyframe detail carried along the morph: every keyframe frame is the keyframe's own outline, at full detail.

The shape path lives on N samples: that is where the correspondence, the geodesics and the C1 fit are
computed. N samples cannot resolve a deer's antlers or a horse's legs (4,000-7,000 boundary pixels), and an
elastic warp spends them unevenly, so the keyframe frames of a morph drawn from the N samples alone lose thin
parts. A :class:`DetailLayer` adds back, on top of the N-sample path, every keyframe's own outline:

* **Dense parameters.** The morph parameter runs over ``[0, N)`` (sample k at ``tau = k``, linear between
  samples on each keyframe's outline, following the warp the alignment chose). The dense set holds the N
  samples and, for every keyframe, the parameter of each vertex of its outline (simplified within a small
  tolerance, so straight runs of pixels do not count). Every keyframe sampled at the dense parameters
  therefore contains all its (simplified) vertices: its polygon is its own outline.
* **Edge-relative offsets.** A dense point between samples k and k + 1 is stored as the complex number
  ``z = (D - C_k) / (C_{k+1} - C_k)``: its position relative to that edge of the N-sample polygon, invariant
  to the similarity that places the edge. The frame at time t puts it back on the frame's own N-sample edge,
  ``D(t) = F_k(t) + (F_{k+1}(t) - F_k(t)) z(t)``.
* **Blend in time.** ``z(t)`` mixes the keyframes' offsets with :func:`blend_weights`, a C1 partition of unity
  (smoothstep between consecutive keyframes): exactly keyframe i's offsets at its time, convex in between
  (no overshoot, so no detail tangles that neither keyframe has), and C1 in time.

At a keyframe's time the N-sample path passes through that keyframe's samples, so the dense frame is the
keyframe's outline to rounding error, whatever the warp.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import cv2
import numpy as np

from .polygon import (
    arc_fractions,
    morph_parameter_to_outline,
    outline_to_morph_parameter,
    polygon_length,
    sample_closed,
)

#: vertices of a keyframe outline within this fraction of its perimeter of the chord between their neighbours
#: are dropped before the dense parameters are collected (0.2 px for a 2,000 px outline)
SIMPLIFY_TOLERANCE = 1e-4
#: dense parameters closer than this (in samples) are merged
MERGE_TOLERANCE = 1e-7


def simplified_vertices(poly: np.ndarray, tolerance: float = SIMPLIFY_TOLERANCE) -> np.ndarray:
    """Indices of the vertices of a closed polygon kept by Douglas-Peucker at ``tolerance`` x its perimeter.

    Parameters
    ----------
    poly : ndarray of shape (M, 2)
        Closed polygon (trusted).
    tolerance : float
        Largest distance of a dropped vertex from the simplified polygon, as a fraction of the perimeter.

    Returns
    -------
    ndarray of int, increasing
    """
    length = float(polygon_length(poly))
    centre = poly.mean(axis=0)
    scale = 1e4 / max(float(np.max(np.abs(poly - centre))), 1e-300)  # float32-friendly coordinates
    pts = ((poly - centre) * scale).astype(np.float32)
    kept = cv2.approxPolyDP(pts.reshape(-1, 1, 2), tolerance * length * scale, True).reshape(-1, 2)
    # approxPolyDP returns a subset of its input points: find their indices (in polygon order)
    key = pts.view(np.complex64).ravel()
    idx = np.flatnonzero(np.isin(key, kept.view(np.complex64).ravel()))
    return idx if idx.size >= 3 else np.arange(len(poly))


def blend_weights(knot_times: np.ndarray, ts: np.ndarray, n_keyframes: int, loop: bool = False) -> np.ndarray:
    """C1 partition of unity over the keyframes: smoothstep between consecutive keyframes.

    Parameters
    ----------
    knot_times : ndarray of shape (n,) or (n + 1,)
        Keyframe times (with ``loop``, one more: the return to keyframe 0).
    ts : ndarray of shape (F,)
        Times, clipped to ``[knot_times[0], knot_times[-1]]``.
    n_keyframes : int
        n.
    loop : bool
        The last segment goes back to keyframe 0.

    Returns
    -------
    ndarray of shape (F, n)
        Non-negative, rows summing to 1; at ``knot_times[i]`` the row is the unit vector of keyframe i;
        on each segment ``w_k = 1 - S(s)``, ``w_{k+1} = S(s)`` with ``S(s) = 3 s^2 - 2 s^3``, whose derivative
        vanishes at both ends, so the weights are C1 in time across the keyframes.
    """
    ts = np.clip(np.asarray(ts, dtype=float), knot_times[0], knot_times[-1])
    seg = np.clip(np.searchsorted(knot_times, ts, side="right") - 1, 0, len(knot_times) - 2)
    s = (ts - knot_times[seg]) / (knot_times[seg + 1] - knot_times[seg])
    smooth = s * s * (3.0 - 2.0 * s)
    rows = np.arange(ts.shape[0])
    w = np.zeros((ts.shape[0], n_keyframes))
    nxt = (seg + 1) % n_keyframes if loop else seg + 1
    np.add.at(w, (rows, seg), 1.0 - smooth)
    np.add.at(w, (rows, nxt), smooth)
    return w


@dataclass
class DetailLayer:
    """Dense, edge-relative keyframe detail over an N-sample morph (see the module docstring).

    Attributes
    ----------
    tau : ndarray of shape (P,)
        Sorted dense morph parameters in ``[0, N)``; the integers ``0 .. N-1`` are among them.
    edge : ndarray of int, shape (P,)
        ``floor(tau)``: the N-sample edge each dense point lies on.
    offsets : ndarray of complex, shape (n, P)
        Per keyframe, each dense point relative to its edge: ``(D - C_k) / (C_{k+1} - C_k)``.
    """

    tau: np.ndarray
    edge: np.ndarray
    offsets: np.ndarray

    @classmethod
    def build(
        cls,
        outlines: Sequence[np.ndarray],
        params: np.ndarray,
        curves: np.ndarray,
        tolerance: float = SIMPLIFY_TOLERANCE,
    ) -> DetailLayer:
        """Dense parameters and offsets of keyframes aligned along a chain.

        Parameters
        ----------
        outlines : sequence of ndarray of shape (M_i, 2)
            The keyframe outlines (validated, as the chain used them).
        params : ndarray of shape (n, N)
            Arc-length fractions of each keyframe's N samples (``ChainAlignment.params``).
        curves : ndarray of shape (n, N, 2)
            The N-sample polygons ``sample_closed(outlines[i], params[i])``.
        tolerance : float
            Simplification tolerance (:func:`simplified_vertices`).

        Returns
        -------
        DetailLayer
        """
        n_kf, n = params.shape
        taus = [np.arange(n, dtype=float)]
        for poly, u in zip(outlines, params):
            keep = simplified_vertices(poly, tolerance)
            taus.append(outline_to_morph_parameter(arc_fractions(poly)[keep], u))
        tau = np.sort(np.concatenate(taus))
        tau = tau[np.r_[True, np.diff(tau) > MERGE_TOLERANCE]]
        edge = np.minimum(np.floor(tau).astype(np.intp), n - 1)
        offsets = np.empty((n_kf, tau.size), dtype=complex)
        for i, (poly, u) in enumerate(zip(outlines, params)):
            dense = sample_closed(poly, morph_parameter_to_outline(tau, u))
            offsets[i] = cls._relative(curves[i], edge, dense)
        return cls(tau, edge, offsets)

    @staticmethod
    def _relative(coarse, edge, dense):
        """Edge-relative complex coordinates of dense points ``dense`` (P, 2) on the polygon ``coarse``."""
        c = coarse[..., 0] + 1j * coarse[..., 1]
        a, b = c[..., edge], np.roll(c, -1, axis=-1)[..., edge]
        d = dense[..., 0] + 1j * dense[..., 1]
        chord = b - a
        tiny = np.abs(chord) <= 1e-12 * np.max(np.abs(c - c.mean(axis=-1, keepdims=True)), initial=1e-300)
        return np.where(tiny, 0.0, (d - a) / np.where(tiny, 1.0, chord))

    @property
    def n_points(self) -> int:
        """Number P of dense points per outline."""
        return int(self.tau.size)

    def apply(self, coarse: np.ndarray, weights: np.ndarray) -> np.ndarray:
        """Dense outlines from N-sample outlines and keyframe blend weights.

        Parameters
        ----------
        coarse : ndarray of shape (F, N, 2)
            The frames' N-sample outlines (placed: pixel coordinates).
        weights : ndarray of shape (F, n)
            Keyframe weights per frame (:func:`blend_weights`).

        Returns
        -------
        ndarray of shape (F, P, 2)
        """
        c = coarse[..., 0] + 1j * coarse[..., 1]
        a = c[:, self.edge]
        b = np.roll(c, -1, axis=-1)[:, self.edge]
        z = weights @ self.offsets
        d = a + (b - a) * z
        return np.stack([d.real, d.imag], axis=-1)


__all__ = [
    "DetailLayer",
    "blend_weights",
    "morph_parameter_to_outline",
    "outline_to_morph_parameter",
    "simplified_vertices",
]
