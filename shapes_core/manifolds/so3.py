"""The rotation group SO(3) with its bi-invariant metric."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from .base import Manifold


def hat(omega: ArrayLike) -> np.ndarray:
    """Skew matrix ``[omega]_x`` of shape ``(..., 3, 3)`` with ``[omega]_x y = omega x y``."""
    omega = np.asarray(omega, dtype=float)
    x, y, z = omega[..., 0], omega[..., 1], omega[..., 2]
    zero = np.zeros_like(x)
    return np.stack([np.stack([zero, -z, y], -1), np.stack([z, zero, -x], -1), np.stack([-y, x, zero], -1)], -2)


def vee(mat: ArrayLike) -> np.ndarray:
    """Inverse of :func:`hat` applied to the skew part of ``mat``: ``(..., 3, 3) -> (..., 3)``."""
    mat = np.asarray(mat, dtype=float)
    return 0.5 * np.stack(
        [mat[..., 2, 1] - mat[..., 1, 2], mat[..., 0, 2] - mat[..., 2, 0], mat[..., 1, 0] - mat[..., 0, 1]], -1
    )


def rotation_vector_to_matrix(omega: ArrayLike) -> np.ndarray:
    """Rodrigues' formula: ``expm([omega]_x)``, stable at ``omega = 0``; shape ``(..., 3) -> (..., 3, 3)``."""
    omega = np.asarray(omega, dtype=float)
    theta = np.linalg.norm(omega, axis=-1)[..., None, None]
    k = hat(omega)
    a = np.sinc(theta / np.pi)  # sin(t)/t
    b = 0.5 * np.sinc(theta / (2 * np.pi)) ** 2  # (1 - cos t)/t^2
    return np.eye(3) + a * k + b * (k @ k)


def matrix_to_rotation_vector(rot: ArrayLike) -> np.ndarray:
    """Principal rotation vector ``omega`` (``|omega| <= pi``) with ``expm([omega]_x) = rot``.

    Accurate near the identity (``atan2`` of the skew and symmetric parts) and near rotations by ``pi``,
    where the axis is read off the symmetric part. At exactly ``pi`` the sign of the axis is not
    determined by ``rot``; the answer is made deterministic by taking the axis whose largest-magnitude
    component is positive.
    """
    rot = np.asarray(rot, dtype=float)
    w = vee(rot)  # sin(theta) * axis
    s = np.linalg.norm(w, axis=-1)
    c = 0.5 * (np.trace(rot, axis1=-2, axis2=-1) - 1.0)
    theta = np.arctan2(s, c)
    omega = w / np.sinc(theta / np.pi)[..., None]
    near_pi = theta > 3.0
    if np.any(near_pi):
        sym = 0.5 * (rot + np.swapaxes(rot, -1, -2))
        aat = (sym - c[..., None, None] * np.eye(3)) / (1.0 - c)[..., None, None]  # = axis axis^T
        col = np.argmax(np.diagonal(aat, axis1=-2, axis2=-1), axis=-1)
        axis = np.take_along_axis(aat, col[..., None, None], axis=-1)[..., 0]
        axis = axis / np.linalg.norm(axis, axis=-1, keepdims=True)
        sign = np.sign(np.sum(axis * w, axis=-1))
        big = np.take_along_axis(axis, np.argmax(np.abs(axis), axis=-1)[..., None], axis=-1)[..., 0]
        sign = np.where(s > 1e-12, sign, np.sign(big))
        omega = np.where(near_pi[..., None], (sign * theta)[..., None] * axis, omega)
    return omega


class SO3(Manifold):
    """The rotation group ``SO(3)``: points are 3x3 rotation matrices, shape ``(..., 3, 3)``.

    Tangent-vector convention
    -------------------------
    A tangent vector at ``R`` is the **ambient** 3x3 matrix ``V = R [omega]_x``, where ``omega`` is the
    body angular velocity (``R(t) = R expm(t [omega]_x)``). Use :meth:`to_body` / :meth:`from_body` to convert.
    The inner product is ``<U, V>_R = (1/2) trace(U^T V) = omega_U . omega_V``, so ``|Log_R(Q)|`` is the angle of
    the relative rotation ``R^T Q`` in radians. This is the bi-invariant metric; geodesics are
    ``R expm(t [omega]_x)``.

    Cut locus: rotations by ``pi`` relative to ``R``. ``log`` returns a deterministic answer there (see
    :func:`matrix_to_rotation_vector`); the injectivity radius is ``pi``.
    """

    inner_scale = 0.5

    def __init__(self):
        self.dim = 3
        self.point_shape = (3, 3)
        self.injectivity_radius = np.pi

    @staticmethod
    def to_body(rot: ArrayLike, v: ArrayLike) -> np.ndarray:
        """Body angular velocity ``omega`` (``(..., 3)``) of the tangent vector ``v = R [omega]_x`` at ``rot``."""
        return vee(np.swapaxes(rot, -1, -2) @ v)

    @staticmethod
    def from_body(rot: ArrayLike, omega: ArrayLike) -> np.ndarray:
        """Tangent vector ``R [omega]_x`` at ``rot`` from the body angular velocity ``omega``."""
        return np.asarray(rot, dtype=float) @ hat(omega)

    def exp(self, p: np.ndarray, v: np.ndarray) -> np.ndarray:
        """``Exp_R(V) = R expm(R^T V)`` by Rodrigues' formula."""
        p = np.asarray(p, dtype=float)
        return p @ rotation_vector_to_matrix(self.to_body(p, v))

    def log(self, p: np.ndarray, q: np.ndarray) -> np.ndarray:
        """``Log_R(Q) = R logm(R^T Q)``, the principal logarithm."""
        p = np.asarray(p, dtype=float)
        q = np.asarray(q, dtype=float)
        return self.from_body(p, matrix_to_rotation_vector(np.swapaxes(p, -1, -2) @ q))

    def dist(self, p: np.ndarray, q: np.ndarray) -> np.ndarray:
        """Angle of the relative rotation ``R^T Q``."""
        rel = np.swapaxes(np.asarray(p, float), -1, -2) @ np.asarray(q, float)
        s = np.linalg.norm(vee(rel), axis=-1)
        c = 0.5 * (np.trace(rel, axis1=-2, axis2=-1) - 1.0)
        return np.arctan2(s, c)

    def check_point(self, p: np.ndarray) -> None:
        """Raise unless ``R^T R = I`` and ``det R = +1`` within ``atol`` (reflections are rejected)."""
        p = np.asarray(p, dtype=float)
        err = np.max(np.abs(np.swapaxes(p, -1, -2) @ p - np.eye(3)), axis=(-2, -1))
        if np.any(err > 1e-7):
            self._fail("matrix (not orthogonal)", err)
        det = np.linalg.det(p)
        if np.any(det < 0):
            self._fail("matrix (a reflection, det = -1)", np.abs(det - 1))

    def project_tangent(self, p: np.ndarray, v: np.ndarray) -> np.ndarray:
        """``R skew(R^T V)``: the tangent part of an ambient matrix."""
        p = np.asarray(p, dtype=float)
        return p @ hat(self.to_body(p, v))

    def tangent_basis(self, p: np.ndarray) -> np.ndarray:
        """``R [e_k]_x`` for k = 1, 2, 3 (orthonormal for ``inner``), shape ``(..., 3, 3, 3)``."""
        p = np.asarray(p, dtype=float)
        basis = hat(np.eye(3))  # (3 [k], 3, 3)
        return np.moveaxis(p[..., None, :, :] @ basis, -3, -1)

    def __repr__(self):
        return "SO3()"
