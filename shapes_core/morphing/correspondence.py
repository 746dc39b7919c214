"""Tangle-aware correspondence: among near-optimal alignments of a keyframe pair, one whose geodesic does not fold.

Most outlines that cross themselves in a morph between dissimilar shapes are the geodesic's own: the chosen
alignment (rotation, start point, warp) leads through folded shapes, a limb whose two sides pass through each
other as it grows out of a body. The alignment that is best by distance alone is often one of several that
are almost as close, and another of them may not fold at all. :class:`FoldAwareChoice` is the ``choose`` of
:func:`~shapes_core.shape_space.align_chain`: it checks the best alignment's geodesic at
:data:`FOLD_CHECKS` in-between shapes and, only when some of them cross themselves, compares the
alternatives of :func:`~shapes_core.shape_space.align.alignment_candidates` (other warps, the reverse match,
a gentler warp bound, other start points) whose distance is within :data:`DISTANCE_SLACK` of the best, and
keeps the one with the fewest folded shapes (the closest among equals). When every candidate folds, the
counts say so (:attr:`~shapes_core.shape_space.ChainAlignment.folds`, and the morph's per-segment report).

The elastic distance that :class:`~shapes_core.shape_space.ShapeSpace` reports is unchanged: only the
morph's correspondence is chosen this way.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

from ..polygon import crossing_frames

if TYPE_CHECKING:
    from ..shape_space.align import Alignment
    from ..shape_space.space import ShapeSpace

#: local parameters of the in-between shapes of a pair's geodesic that are checked for folds
FOLD_CHECKS = np.linspace(0.0, 1.0, 21)[1:-1]
#: an alternative alignment may be up to this much longer (relative shape distance) than the best
DISTANCE_SLACK = 0.25


class FoldAwareChoice:
    """The ``choose`` of :func:`~shapes_core.shape_space.align_chain` that avoids folding geodesics.

    Parameters
    ----------
    space : ShapeSpace
        The morph's shape space (its geodesics are the morph's segments before the C1 fit).
    slack : float
        :data:`DISTANCE_SLACK`.
    """

    def __init__(self, space: ShapeSpace, slack: float = DISTANCE_SLACK):
        self.space, self.slack = space, slack

    def folds(self, q_prev: np.ndarray, aligned: list[Alignment]) -> np.ndarray:
        """How many of the :data:`FOLD_CHECKS` shapes on the geodesic from ``q_prev`` to each alignment fold.

        All geodesics are one batched computation.
        """
        k = len(aligned)
        p = np.broadcast_to(q_prev, (k, 1) + q_prev.shape)
        q = np.stack([a.q for a in aligned])[:, None]
        shapes = self.space.geodesic(p, q, FOLD_CHECKS[None, :])  # (k, checks, N, 2)
        curves = self.space.to_curve(shapes.reshape((-1,) + q_prev.shape))
        return crossing_frames(curves).reshape(k, -1).sum(axis=1)

    def __call__(
        self, i: int, q_prev: np.ndarray, best: Alignment, candidates: Callable[[], list[Alignment]]
    ) -> tuple[Alignment, int, int, int]:
        """``(alignment, folds of the best, folds of the chosen, candidates compared)`` for keyframe ``i``."""
        best_folds = int(self.folds(q_prev, [best])[0])
        if best_folds == 0:
            return best, 0, 0, 0
        found = candidates()[1:]
        limit = (1.0 + self.slack) * _distance(best)
        near = [a for a in found if _distance(a) <= limit]
        if not near:
            return best, best_folds, best_folds, 0
        counts = self.folds(q_prev, near)
        order = np.lexsort((np.array([_distance(a) for a in near]), counts))
        pick = int(order[0])
        if counts[pick] >= best_folds:
            return best, best_folds, best_folds, len(near)
        return near[pick], best_folds, int(counts[pick]), len(near)


def _distance(al: Alignment) -> float:
    """The pre-shape distance (L2 angle) of an alignment to its reference."""
    return float(np.arccos(np.clip(al.value, -1.0, 1.0)))


__all__ = ["DISTANCE_SLACK", "FOLD_CHECKS", "FoldAwareChoice"]
