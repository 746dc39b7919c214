"""The elastic shape space of closed plane curves (design note ``shape-space.md``).

Modules:

- :mod:`.srv`: closed polygons and their SRV functions (edge form), outline validation, the L2 inner product;
- :mod:`.closed`: the pre-shape space C of closed unit-length SRV functions (projection, tangent space);
- :mod:`.align`: alignment of SRV functions and outlines: rotation and starting point by FFT (optionally
  within a turn limit), elastic reparametrisation by dynamic programming, alignment to a reference outline;
- :mod:`.dp`: the dynamic programme of the elastic reparametrisation, compiled with numba (with numpy
  references for the tests);
- :mod:`.refine`: gradient refinement of an elastic alignment, the continuous step after the DP;
- :mod:`.geodesic`: geodesics in C: path-straightening, discrete shooting (Exp) and Log;
- :mod:`.space`: :class:`ShapeSpace`, the shape space as a :class:`~shapes_core.manifolds.base.Manifold`;
- :mod:`.warm`: warm starts of consecutive frames' geodesics (:class:`GeodesicCache`, :class:`WarmStartedSpace`);
- :mod:`.pose`: keyframe poses and the alignment chain (:func:`align_chain`, :class:`ChainAlignment`);
- :mod:`.pins`: correspondence pins between consecutive keyframes (:func:`align_through_pins`).

The package exports the names in ``__all__`` (``resample_closed`` and ``sample_closed`` come from
:mod:`shapes_core.polygon`).
"""

from __future__ import annotations

from ..polygon import resample_closed, sample_closed
from .align import Alignment, align_outline, best_rotation_shift, optimal_rotation, reparametrize_dp
from .closed import closure_residual, project_tangent, project_to_closed
from .geodesic import GeodesicResult, evaluate_path, exp_shoot, path_straightening
from .pins import PinError, align_through_pins, pin_order_problem
from .pose import ChainAlignment, Pose, align_chain, compose_pose, outline_pose
from .space import ShapeSpace
from .srv import curve_from_srv, prepare_outline, srv_from_curve
from .warm import GeodesicCache, WarmStartedSpace

__all__ = [
    "Alignment",
    "ChainAlignment",
    "PinError",
    "align_through_pins",
    "pin_order_problem",
    "GeodesicCache",
    "GeodesicResult",
    "Pose",
    "ShapeSpace",
    "WarmStartedSpace",
    "align_chain",
    "align_outline",
    "best_rotation_shift",
    "closure_residual",
    "compose_pose",
    "curve_from_srv",
    "evaluate_path",
    "exp_shoot",
    "optimal_rotation",
    "outline_pose",
    "path_straightening",
    "prepare_outline",
    "project_tangent",
    "project_to_closed",
    "reparametrize_dp",
    "resample_closed",
    "sample_closed",
    "srv_from_curve",
]
