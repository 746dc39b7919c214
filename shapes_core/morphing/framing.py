"""Where a morph's shapes sit in its frame: the frame's size, and the placement of a unit shape at a path time.

With pose "keep" a shape is placed by the pose path: :func:`~shapes_core.bezier.fit_c1` on R^4 through the
keyframes' poses ``(c_x, c_y, s, phi)`` at the same times as the shape path: centroid (in units of the first
keyframe's length, so that position, log size and angle have comparable scales in the bisector rule), log
size (:func:`~shapes_core.shape_space.pose.size_pose_points`), and the unwrapped angle. A loop
returns to the first keyframe's angle plus ``2 pi k`` (the nearest one): the pose path is then quasi-periodic,
``pose(t + T) = pose(t) + (0, 0, 0, 2 pi k)``, which is periodic as a placement. The frame at a keyframe's
time is then that keyframe's outline, resampled, in place.

With pose "normalize" every shape is centred in the frame, at one common size (the largest keyframe fits
:data:`NORMALIZED_FILL` of the frame), in the aligned orientation.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..bezier import PiecewiseBezier, fit_c1
from ..manifolds import Euclidean
from ..polygon import area_centroid, polygon_length
from ..shape_space.pose import Pose, compose_at_size, size_pose_points

#: the pose track is monotone per coordinate where its keyframes are (``fit_c1(monotone=...)``); where a
#: coordinate turns back at a keyframe, the centroid and the angle keep half the monotone bound, so the shape
#: keeps moving there, and the size stops turning (Fritsch–Carlson's 0): an in-between frame is never larger or
#: smaller than its keyframes by the pose
POSE_EXTREMUM_SHARES = np.array([0.5, 0.5, 0.0, 0.5])

if TYPE_CHECKING:
    from ..settings import MorphSettings
    from ..shape_space.pose import ChainAlignment
    from ..shape_space.space import ShapeSpace
    from .keyframes import Keyframe
    from .timing import MorphTiming

#: normalised frames: the largest keyframe fits in this fraction of the frame's smaller side
NORMALIZED_FILL = 0.8


@dataclass(frozen=True, eq=False)
class Framing:
    """The frame of a morph and where its shapes go in it (see the module docstring).

    Attributes
    ----------
    size : tuple of int
        ``(w, h)`` of the frame (:func:`frame_size`).
    normalize : bool
        Pose "normalize": shapes centred at one size, not placed by :attr:`pose_curve`.
    pose_curve : PiecewiseBezier
        The path of poses in R^4, on the path times.
    unit : float
        The first keyframe's length: the unit of the pose path's centroids.
    normal_scale : float
        Normalised frames: the scale of the unit-length shapes.
    normal_centre : ndarray of shape (2,)
        Normalised frames: the frame's centre.
    """

    size: tuple[int, int]
    normalize: bool
    pose_curve: PiecewiseBezier
    unit: float
    normal_scale: float
    normal_centre: np.ndarray

    @classmethod
    def fit(
        cls,
        keyframes: Sequence[Keyframe],
        chain: ChainAlignment,
        space: ShapeSpace,
        timing: MorphTiming,
        settings: MorphSettings,
    ) -> Framing:
        """Fit the pose path through the keyframes' poses and measure the frame.

        Parameters
        ----------
        keyframes : sequence of Keyframe
            Their image sizes give the frame's size.
        chain : ChainAlignment
            The aligned keyframes (poses, sampled outlines, SRV points).
        space : ShapeSpace
            Turns the chain's SRV points into unit shapes (for the normalised size).
        timing : MorphTiming
            The path times and the keyframes' velocity factors (the pose path eases like the shape path).
        settings : MorphSettings
            ``pose``, ``directions`` and ``loop``.

        Returns
        -------
        Framing
        """
        unit = float(np.exp(chain.log_lengths[0]))
        pose_points = size_pose_points(chain.pose(), chain.curves, unit)
        shift = None
        if settings.loop:  # back to the first angle + 2 pi k, the one nearest the last angle
            turns = np.round((pose_points[-1, 3] - pose_points[0, 3]) / (2 * np.pi))
            shift = np.array([0.0, 0.0, 0.0, 2 * np.pi * turns])
        pose_curve = fit_c1(
            Euclidean(4),
            pose_points,
            timing.path_times,
            settings.directions,
            periodic=settings.loop,
            period_shift=shift,
            velocity_scale=timing.velocity_factors(),
            monotone=POSE_EXTREMUM_SHARES,
            tcb=timing.tcb,
        )
        size = frame_size(keyframes, chain.outlines)
        scale, centre = normalised_frame(space.to_curve(chain.q), size)
        return cls(size, settings.pose == "normalize", pose_curve, unit, scale, centre)

    def pose_at(self, path_ts: np.ndarray) -> Pose:
        """The interpolated pose at path times ``path_ts``; ``log_length`` holds the log size
        (:func:`~shapes_core.polygon.outline_size`)."""
        x = self.pose_curve.evaluate(path_ts)
        return Pose(x[:, :2] * self.unit, x[:, 2], x[:, 3])

    def place(self, shapes: np.ndarray, path_ts: np.ndarray) -> np.ndarray:
        """Unit shapes ``shapes`` (F, N, 2) at path times ``path_ts`` (F,) in frame pixel coordinates: at their
        poses (pose "keep") or in the normalised frame."""
        if self.normalize:
            return self.normal_centre + self.normal_scale * shapes
        return compose_at_size(shapes, self.pose_at(path_ts))

    def normalised(self, outlines: np.ndarray) -> np.ndarray:
        """Placed outlines (F, P, 2) centred in the frame at one size, as :meth:`place` puts normalised shapes
        (for outlines that :meth:`place` did not produce: the dense ones, keyframe detail blended in)."""
        centre = area_centroid(outlines)[..., None, :]
        size = polygon_length(outlines)[..., None, None]
        return self.normal_centre + (outlines - centre) * (self.normal_scale / size)


def frame_size(keyframes: Sequence[Keyframe], outlines: Sequence[np.ndarray]) -> tuple[int, int]:
    """The union of the keyframe images' rectangles, each image at its own pixel position (0, 0).

    Parameters
    ----------
    keyframes : sequence of Keyframe
    outlines : sequence of ndarray of shape (M_i, 2)
        The keyframes' outlines (pixel coordinates).

    Returns
    -------
    tuple of int
        ``(w, h)``, at least 1 each. A keyframe without an image size counts with a box around its outline
        (as far from the origin on the far side as on the near side).
    """
    w = h = 0
    for k, poly in zip(keyframes, outlines):
        if k.image_size is not None:
            kw, kh = int(k.image_size[0]), int(k.image_size[1])
        else:
            lo, hi = np.min(poly, axis=0), np.max(poly, axis=0)
            kw, kh = int(np.ceil(hi[0] + max(lo[0], 0.0))), int(np.ceil(hi[1] + max(lo[1], 0.0)))
        w, h = max(w, kw), max(h, kh)
    return (max(w, 1), max(h, 1))


def normalised_frame(shapes: np.ndarray, size: tuple[int, int]) -> tuple[float, np.ndarray]:
    """Scale and centre of normalised frames: the largest of the unit shapes fits in the frame.

    Parameters
    ----------
    shapes : ndarray of shape (n, N, 2)
        The keyframes' unit shapes (centred).
    size : tuple of int
        ``(w, h)`` of the frame.

    Returns
    -------
    scale : float
        The shapes fill :data:`NORMALIZED_FILL` of the frame along the tighter axis.
    centre : ndarray of shape (2,)
    """
    extent = np.max(np.abs(shapes), axis=(0, 1))  # half-extents in x and y
    w, h = size
    scale = NORMALIZED_FILL * 0.5 * min(w / max(extent[0], 1e-12), h / max(extent[1], 1e-12))
    return scale, np.array([w / 2.0, h / 2.0])


__all__ = ["NORMALIZED_FILL", "Framing", "frame_size", "normalised_frame"]
