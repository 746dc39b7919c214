"""The elastic shape space of closed plane curves (design note ``shape-space.md``).

Modules: :mod:`.srv` (resampling, SRV transform), :mod:`.closed` (pre-shape space C), :mod:`.align` (rotation and
start point by FFT, elastic reparametrisation by DP), :mod:`.geodesic` (path-straightening, shooting),
:mod:`.space` (the :class:`ShapeSpace` manifold), :mod:`.warm` (warm starts of consecutive frames' geodesics),
:mod:`.pose` (keyframe poses and the alignment chain), :mod:`.pins` (correspondence pins between keyframes).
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
