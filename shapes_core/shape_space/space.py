"""``ShapeSpace``: the elastic shape space of closed plane curves as a :class:`Manifold` (design note, s. 1-4, 6).

Points of the manifold are SRV functions in the pre-shape space C (shape ``(n_samples, 2)``, unit L2 norm,
closed), tangent vectors are arrays of the same shape in ``T_q C``, and the inner product is the L2 one,
``<u, v> = (1/N) sum_k u_k . v_k`` (``inner_scale = 1/N``).

What ``exp``, ``log`` and ``geodesic`` mean
-------------------------------------------
They work on *representatives in C* and never reparametrise or shift the starting point: the morph engine
aligns the keyframes along the chain first (:func:`~shapes_core.shape_space.pose.align_chain`), and the points
de Casteljau produces from them are close, aligned representatives.

* ``realign=False``: exactly the Riemannian geometry of C. ``geodesic(p, q, t)`` is the path-straightened
  geodesic of C from ``p`` to ``q``; ``log`` is its initial velocity (scaled to its length); ``exp`` is the
  discrete geodesic shooting that inverts ``log``.
* ``realign=True`` (default): a cheap rotation re-alignment, undone so that the result stays consistent. With
  ``theta`` the rotation of ``q`` that minimises the discrete geodesic energy from ``p`` (optimised jointly with
  the path), ``alpha`` the geodesic of C from ``p`` to ``R(theta) q``:

  - ``geodesic(p, q, t) = R(-t theta) alpha(t)``: the end points are exactly ``p`` and ``q``; the shape moves
    along the shape-space geodesic while the representative turns uniformly by ``-theta``;
  - ``log(p, q) = Log^C_p(R(theta) q) - theta J p``: a horizontal part (orthogonal to the rotation orbit
    ``J p``, exactly, by the optimality of ``theta``) plus a vertical rotation part; ``J`` is the +90 degree
    rotation of every 2-vector;
  - ``exp(p, v) = R(w) Exp^C_p(v - w J p)`` with ``w = <v, J p>``, the inverse of ``log`` for ``|w| < pi``
    and ``|v|`` inside the injectivity radius;
  - ``dist(p, q) = |log(p, q)| (= sqrt(L^2 + theta^2))`` with ``L`` the length of ``alpha``; for aligned
    representatives (``theta = 0``) it is the shape distance. :meth:`ShapeSpace.distance` always gives the shape
    distance of two outlines.

Warm starts
-----------
Consecutive animation frames need geodesics between nearby end points. A ``ShapeSpace`` keeps no state
between calls (one instance can be used from several threads at once); the previous frame is reused
explicitly:

* ``res = S.geodesic_result(p, q)`` returns the full :class:`GeodesicResult`; pass ``init_path=res.path``
  (and ``init_theta=res.theta``) to the next ``geodesic``/``log``/``dist``/``geodesic_result`` call with
  arrays of the same batch shape;
* or pass ``cache=`` a :class:`~shapes_core.shape_space.warm.GeodesicCache`, which the caller owns: each
  call is warm-started from the call at the same position in the cache's previous batch and stored in it.
  :class:`~shapes_core.shape_space.warm.WarmStartedSpace` is the view for code that only calls
  ``M.geodesic(P, Q, t)`` (de Casteljau), see :mod:`.warm`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ..errors import InvalidInputError
from ..manifolds.base import Manifold
from ..polygon import sample_closed
from . import closed as _closed
from .align import Alignment, align_outline, align_to_reference, srv_of_outline
from .geodesic import N_PATH, GeodesicResult, evaluate_path, exp_shoot, path_straightening
from .srv import check_int, check_n_samples, curve_from_srv, l2_inner, prepare_outline, quarter_turn, rotate
from .warm import GeodesicCache

#: the most curves :meth:`ShapeSpace.geodesic_curves` returns (each is an N-sample outline: beyond this a
#: call holds gigabytes and runs for minutes)
MAX_PATH_STEPS = 100_000


class ShapeSpace(Manifold):
    """The elastic shape space of closed curves; points are SRV arrays of shape ``(n_samples, 2)`` in C.

    Parameters
    ----------
    n_samples : int
        Number N of samples of every curve (8 or more; 200 by default).
    elastic : bool
        Use elastic reparametrisation (dynamic programming) when aligning outlines: :meth:`distance`,
        :meth:`geodesic_curves`, :meth:`align` and the pose chain. ``exp``/``log``/``geodesic`` never
        reparametrise (see the module docstring).
    realign : bool
        Cheap rotation re-alignment in ``geodesic``/``log``/``exp``/``dist``, undone in the result (module
        docstring). False gives the plain Riemannian geometry of the pre-shape space C.
    n_path : int
        Number of segments K of the discrete geodesics.
    gtol : float
        Convergence tolerance of path-straightening (largest L2 norm of a Palais gradient step).

    Notes
    -----
    ``dim = 2 N - 3`` is the dimension of C (the unit sphere of R^{2N} minus the two closure conditions).
    ``injectivity_radius`` is a conservative ``pi / 2``: the geodesic between two points of C whose L2 angle is
    below that is unique in practice, and ``exp``/``log`` are inverse there.

    No attribute changes after construction: every method is a function of its arguments (warm starts are
    passed in, see the module docstring), so one ``ShapeSpace`` can be used from several threads at once.
    """

    injectivity_radius = np.pi / 2
    atol = 1e-8

    def __init__(
        self, n_samples: int = 200, elastic: bool = True, realign: bool = True, n_path: int = N_PATH, gtol: float = 1e-9
    ):
        self.n_samples = check_n_samples(n_samples)
        self.elastic = bool(elastic)
        self.realign = bool(realign)
        self.n_path = check_int(n_path, "n_path", 2)
        self.gtol = float(gtol)
        self.point_shape = (self.n_samples, 2)
        self.dim = 2 * self.n_samples - 3
        self.inner_scale = 1.0 / self.n_samples

    def __repr__(self):
        return f"ShapeSpace(n_samples={self.n_samples}, elastic={self.elastic}, realign={self.realign})"

    # ------------------------------------------------------------------ manifold primitives
    def check_point(self, p: np.ndarray) -> None:
        """Raise :class:`NotOnManifoldError` unless every ``p`` (shape ``(..., N, 2)``) is in C (unit, closed)."""
        err = _closed.closure_error(np.asarray(p, dtype=float))
        if np.any(err > self.atol):
            self._fail("SRV function", err)

    def project_tangent(self, p: np.ndarray, v: np.ndarray) -> np.ndarray:
        """L2-orthogonal projection of ``v`` onto ``T_p C`` (removes the components along p and the closure normals).

        Parameters
        ----------
        p : ndarray of shape (..., N, 2)
        v : ndarray of shape (..., N, 2)

        Returns
        -------
        ndarray of shape broadcast(p, v).shape
        """
        return _closed.project_tangent(np.asarray(p, dtype=float), np.asarray(v, dtype=float))

    def project(self, q: ArrayLike) -> np.ndarray:
        """Closest point of C (Newton projection): shape ``(..., N, 2)``; raises ``ConvergenceError``."""
        return _closed.project_to_closed(np.array(q, dtype=float))

    def geodesic_result(
        self,
        p: np.ndarray,
        q: np.ndarray,
        init_path: np.ndarray | None = None,
        init_theta: np.ndarray | None = None,
        cache: GeodesicCache | None = None,
    ) -> GeodesicResult:
        """One batched path-straightening from ``p`` to ``q`` (base point first), with all its diagnostics.

        Parameters
        ----------
        p, q : ndarray of shape (*B, N, 2)
            Points of C; batch axes broadcast.
        init_path : ndarray of shape (*B, K + 1, N, 2), optional
            Warm start (``result.path`` of a previous call with nearby end points).
        init_theta : ndarray of shape B, optional
            Initial rotation of ``q``; only with ``realign``. By default it is derived from ``init_path``
            (the closed-form rotation of the new pair plus the warm path's offset from it), which is better
            than the previous ``theta`` when ``q`` has moved.
        cache : GeodesicCache, optional
            Without ``init_path``, warm-start from the call at the same position in the cache's previous batch
            (if it fits); the result is stored in the cache's current batch either way. The cache is the
            caller's: the space itself is not modified.

        Returns
        -------
        GeodesicResult
            ``path[..., K, :, :] = rotate(q, theta)``; ``theta = 0`` unless ``realign``.
        """
        p, q = self._as_pair(p, q)
        return self._path_straighten(p, q, init_path, init_theta, cache)

    def _as_pair(self, p, q, names=("p", "q")):
        """Validated points ``p`` and ``q``, broadcast against each other (a clear error if they cannot be)."""
        p = self.as_points(p, names[0])
        q = self.as_points(q, names[1])
        try:
            return np.broadcast_arrays(p, q)
        except ValueError:
            raise InvalidInputError(
                f"{names[0]} and {names[1]} have batch shapes that do not broadcast: {p.shape} and {q.shape}"
            ) from None

    def _path_straighten(self, p, q, init_path, init_theta, cache):
        """:meth:`geodesic_result` on validated, broadcast ``p`` and ``q``, warm-started from ``cache`` if any."""
        if cache is not None and not isinstance(cache, GeodesicCache):
            raise InvalidInputError(f"cache must be a GeodesicCache, got {type(cache).__name__}")
        if init_path is None and cache is not None:
            init_path = cache.lookup(p, q)
        res = path_straightening(
            p,
            q,
            n_path=self.n_path,
            init_path=init_path,
            optimize_rotation=self.realign,
            theta=init_theta if self.realign else None,
            gtol=self.gtol,
        )
        if cache is not None:
            cache.store(res, q)
        return res

    def log(
        self,
        p: np.ndarray,
        q: np.ndarray,
        init_path: np.ndarray | None = None,
        init_theta: np.ndarray | None = None,
        cache: GeodesicCache | None = None,
    ) -> np.ndarray:
        """``Log_p(q)``: base point first; shapes ``(*B, N, 2)`` broadcast. See the module docstring.

        ``init_path``, ``init_theta`` and ``cache`` warm-start the computation (:meth:`geodesic_result`).

        Returns
        -------
        ndarray of shape (*B, N, 2)
            With ``realign``: ``Log^C_p(R(theta) q) - theta J p`` (horizontal part plus rotation part);
            otherwise the initial velocity of the C-geodesic, of norm equal to its length.
        """
        return self._log_of(self.geodesic_result(p, q, init_path, init_theta, cache), p)

    def _log_of(self, res, p):
        """``Log_p`` of the end of ``res`` (a path-straightening from ``p``), with the rotation part if ``realign``."""
        v = res.log()
        if self.realign:
            v = v - res.theta[..., None, None] * quarter_turn(np.broadcast_to(np.asarray(p, dtype=float), v.shape))
        return v

    def exp(self, p: np.ndarray, v: np.ndarray) -> np.ndarray:
        """``Exp_p(v)`` by discrete geodesic shooting: base point first; shapes ``(*B, N, 2)`` broadcast.

        With ``realign``: ``R(w) Exp^C_p(v_h)`` with ``w = <v, J p>`` and ``v_h = v - w J p`` (module docstring).
        ``v`` is projected onto ``T_p C`` first.
        """
        p = self.as_points(p, "p")
        v = np.asarray(v, dtype=float)
        if v.shape[-2:] != self.point_shape:
            raise InvalidInputError(f"v must have shape (..., {self.n_samples}, 2), got shape {v.shape}")
        if not np.all(np.isfinite(v)):
            raise InvalidInputError("v contains NaN or infinite values")
        try:
            p, v = np.broadcast_arrays(p, v)
        except ValueError:
            raise InvalidInputError(
                f"p and v have batch shapes that do not broadcast: {p.shape} and {v.shape}"
            ) from None
        v = _closed.project_tangent(p, v)
        if self.realign:
            jp = quarter_turn(p)
            w = l2_inner(v, jp)
            end = exp_shoot(p, v - w[..., None, None] * jp, self.n_path)[..., -1, :, :]
            return rotate(end, w)
        return exp_shoot(p, v, self.n_path)[..., -1, :, :]

    def dist(
        self,
        p: np.ndarray,
        q: np.ndarray,
        init_path: np.ndarray | None = None,
        init_theta: np.ndarray | None = None,
        cache: GeodesicCache | None = None,
    ) -> np.ndarray:
        """``|Log_p(q)|``: the length of the C-geodesic, combined with the re-alignment angle (module docstring).

        With ``realign`` this is ``sqrt(L^2 + theta^2)`` up to the convergence tolerance (the two parts of the
        Log are orthogonal at the optimal ``theta``). ``init_path``, ``init_theta`` and ``cache`` warm-start the
        computation (:meth:`geodesic_result`).
        """
        return self.norm(p, self.log(p, q, init_path, init_theta, cache))

    def geodesic(
        self,
        p: np.ndarray,
        q: np.ndarray,
        t: ArrayLike,
        init_path: np.ndarray | None = None,
        init_theta: np.ndarray | None = None,
        cache: GeodesicCache | None = None,
    ) -> np.ndarray:
        """Point at ``t`` on the geodesic from ``p`` (``t = 0``) to ``q`` (``t = 1``); one batched computation.

        Parameters
        ----------
        p, q : ndarray of shape (*B, N, 2)
            End points in C (batch axes broadcast).
        t : float or ndarray broadcasting with B
            E.g. ``p, q`` of shape ``(B, N, 2)`` and ``t`` of shape ``(B,)``: B geodesics in ONE
            path-straightening, each evaluated at its own t; or ``p, q`` of shape ``(N, 2)`` and ``t`` of shape
            ``(T,)``: one geodesic at T parameters. Values outside [0, 1] extrapolate with ``exp``.
        init_path, init_theta, cache : optional
            Warm start, as in :meth:`geodesic_result` (one path-straightening call: one slot of the cache).

        Returns
        -------
        ndarray of shape (*broadcast(B, t.shape), N, 2)
        """
        t = np.asarray(t, dtype=float)
        if not np.all(np.isfinite(t)):
            raise InvalidInputError("t contains NaN or infinite values")
        p, q = self._as_pair(p, q)
        full_shape = np.broadcast_shapes(p.shape[:-2], t.shape) + self.point_shape
        # batch axes along which p and q are broadcast views (stride 0, e.g. np.broadcast_to over times in
        # de Casteljau's first level) hold one pair: compute that geodesic once
        keep = tuple(
            slice(0, 1) if p.strides[ax] == 0 and q.strides[ax] == 0 else slice(None) for ax in range(p.ndim - 2)
        )
        p, q = p[keep], q[keep]
        res = self._path_straighten(p, q, init_path, init_theta, cache)
        out = evaluate_path(res.path, t)
        shape = out.shape[:-2]
        tb = np.broadcast_to(t, shape)
        if self.realign:
            out = rotate(out, -tb * np.broadcast_to(res.theta, shape))
        outside = (tb < 0.0) | (tb > 1.0)
        if np.any(outside):
            v = self._log_of(res, p)
            pb = np.broadcast_to(p, out.shape)[outside]
            vb = np.broadcast_to(v, out.shape)[outside]
            out[outside] = self.exp(pb, tb[outside][:, None, None] * vb)
        if out.shape != full_shape:  # an axis computed once above and not spanned by t
            out = np.broadcast_to(out, full_shape).copy()
        return out

    # ------------------------------------------------------------------ outlines
    def from_curve(self, xy: ArrayLike) -> np.ndarray:
        """SRV in C of an outline: resampled to N points by arc length, counter-clockwise, unit length.

        Parameters
        ----------
        xy : array_like of shape (M, 2)
            Closed outline, any point count (>= 8 distinct), position, size, orientation and start point.

        Returns
        -------
        ndarray of shape (N, 2)
        """
        return srv_of_outline(prepare_outline(xy, "xy"), self.n_samples)

    def to_curve(self, q: np.ndarray) -> np.ndarray:
        """Unit-length closed polygon of SRV ``q`` (shape ``(..., N, 2)``), area centroid at the origin.

        Exact inverse of :meth:`from_curve` up to translation and scale: ``beta_{k+1} = beta_k + q_k |q_k| / N``.
        """
        q = np.asarray(q, dtype=float)
        if q.shape[-2:] != self.point_shape:
            raise InvalidInputError(f"q must have shape (..., {self.n_samples}, 2), got shape {q.shape}")
        if not np.all(np.isfinite(q)):
            raise InvalidInputError("q contains NaN or infinite values")
        return curve_from_srv(q)

    def align(self, q_ref: np.ndarray, xy: ArrayLike, elastic: bool | None = None) -> Alignment:
        """Align an outline to a reference SRV (rotation, start point, optional elastic reparametrisation).

        Parameters
        ----------
        q_ref : ndarray of shape (N, 2)
            Reference point of C.
        xy : array_like of shape (M, 2)
            The outline to align.
        elastic : bool, optional
            Override the space's ``elastic`` setting.

        Returns
        -------
        Alignment
            ``alignment.q`` is the aligned representative in C.
        """
        q_ref = self.as_points(q_ref, "q_ref")
        if q_ref.ndim != 2:
            raise InvalidInputError(f"q_ref must be one point of shape {self.point_shape}, got {q_ref.shape}")
        return align_outline(q_ref, prepare_outline(xy, "xy"), self.elastic if elastic is None else elastic)

    def shape_geodesic(
        self, xy_a: ArrayLike, xy_b: ArrayLike, elastic: bool | None = None
    ) -> tuple[GeodesicResult, Alignment]:
        """Geodesic in shape space between two outlines: align ``xy_b`` to ``xy_a``, then path-straighten.

        Returns
        -------
        result : GeodesicResult
            The path in C from ``from_curve(xy_a)`` to the aligned representative of ``xy_b``, with the
            rotation jointly refined on the discrete energy; ``result.length`` is the shape distance.
        alignment : Alignment
            How ``xy_b`` was aligned (before the refinement of the rotation by ``result.theta``).
        """
        return self._shape_geodesic(prepare_outline(xy_a, "xy_a"), prepare_outline(xy_b, "xy_b"), elastic)

    def _shape_geodesic(self, poly_a, poly_b, elastic):
        """:meth:`shape_geodesic` between outlines already checked by :func:`prepare_outline`."""
        q0, al = self._aligned(poly_a, poly_b, elastic)
        return self._straighten(q0[None], al.q[None])[0], al

    def _aligned(self, poly_a, poly_b, elastic):
        """The reference SRV of ``poly_a`` and the alignment of ``poly_b`` to it (from both sides)."""
        reference = sample_closed(poly_a, np.arange(self.n_samples) / self.n_samples)
        q0 = srv_of_outline(poly_a, self.n_samples)
        return q0, align_to_reference(q0, reference, poly_b, self.elastic if elastic is None else elastic)

    def _straighten(self, q0, q1):
        """Path-straightenings from ``q0[i]`` to ``q1[i]`` (shape (B, N, 2)), the rotation refined from 0, in one
        batched call (the same paths as one call each): a list of B :class:`GeodesicResult`."""
        res = path_straightening(q0, q1, n_path=self.n_path, optimize_rotation=True, theta=0.0, gtol=self.gtol)
        fields = ("path", "theta", "length", "energy", "iterations", "converged", "gradient_norm", "closure")
        return [
            GeodesicResult(
                **{name: getattr(res, name)[i, ...] for name in fields}, energy_history=res.energy_history[:, i]
            )
            for i in range(q0.shape[0])
        ]

    def distance(self, xy_a: ArrayLike, xy_b: ArrayLike, elastic: bool | None = None) -> float:
        """Elastic shape distance between two outlines (any point counts, poses and start points).

        The distance is invariant to translation, scale, rotation and start point (and, with ``elastic``, to
        reparametrisation), and symmetric: it is the smaller of the geodesic lengths computed with either
        outline as the reference (the alignment of the other one is a discrete search, so the two differ by a
        discretisation error).

        Parameters
        ----------
        xy_a, xy_b : array_like of shape (M, 2) and (M', 2)
        elastic : bool, optional
            Override the space's ``elastic`` setting.

        Returns
        -------
        float
            Geodesic length in C between optimally aligned representatives (at most pi).

        Raises
        ------
        InvalidInputError, DegenerateShapeError
            A bad outline; the message names ``xy_a`` or ``xy_b`` (:func:`~.srv.prepare_outline`).
        """
        poly_a, poly_b = prepare_outline(xy_a, "xy_a"), prepare_outline(xy_b, "xy_b")
        return float(self._shorter_geodesic(poly_a, poly_b, elastic)[0].length)

    def _shorter_geodesic(self, poly_a, poly_b, elastic):
        """The shorter of the geodesics computed with either outline as the reference.

        Returns ``(result, alignment, reversed)``; with ``reversed`` the path runs from ``poly_b`` to the
        aligned ``poly_a`` (``alignment`` is then that of ``poly_a``).
        """
        (q_a, al_ab), (q_b, al_ba) = self._aligned(poly_a, poly_b, elastic), self._aligned(poly_b, poly_a, elastic)
        res_ab, res_ba = self._straighten(np.stack([q_a, q_b]), np.stack([al_ab.q, al_ba.q]))
        if res_ba.length < res_ab.length:
            return res_ba, al_ba, True
        return res_ab, al_ab, False

    def geodesic_curves(
        self, xy_a: ArrayLike, xy_b: ArrayLike, n_steps: int = 10, elastic: bool | None = None
    ) -> np.ndarray:
        """Outlines along the shape-space geodesic from ``xy_a`` to ``xy_b``.

        Parameters
        ----------
        xy_a, xy_b : array_like of shape (M, 2) and (M', 2)
        n_steps : int
            Number of outlines, at ``t = linspace(0, 1, n_steps)`` (2 or more).

        Returns
        -------
        ndarray of shape (n_steps, N, 2)
            Unit-length curves with their area centroid at the origin, in the frame of ``xy_a`` (the first is
            ``xy_a`` resampled and normalised, the last is ``xy_b`` aligned to it). The path is the shorter of
            the two computed with either outline as the reference, as :meth:`distance` uses, so its length
            is the distance.
        """
        n_steps = check_int(n_steps, "n_steps", 2, MAX_PATH_STEPS)
        poly_a, poly_b = prepare_outline(xy_a, "xy_a"), prepare_outline(xy_b, "xy_b")
        res, al, reverse = self._shorter_geodesic(poly_a, poly_b, elastic)
        t = np.linspace(0.0, 1.0, n_steps)
        if not reverse:
            return curve_from_srv(evaluate_path(res.path, t))
        # the path from xy_b to the aligned xy_a, walked backwards and turned back into xy_a's orientation
        return curve_from_srv(rotate(evaluate_path(res.path, 1.0 - t), -(al.theta + float(res.theta))))


__all__ = ["Alignment", "GeodesicResult", "ShapeSpace"]
