"""The morph's per-segment report: which segments fold, by how much the fit was tempered, and why.

Two stages can leave an outline that crosses itself between two keyframes, and the report keeps them apart:

* the **correspondence** (:mod:`.correspondence`): the geodesic of the chosen alignment folds. The counts of
  :attr:`~shapes_core.shape_space.ChainAlignment.folds` say whether the best alignment folded, how many
  alternatives were compared, and how many folds the chosen one keeps; when every candidate folds no fit can
  avoid it (the shapes are too far apart for this correspondence: a pin or an extra keyframe helps);
* the **fit** (:mod:`.untangle`): the C1 path folds where its geodesic does not, and was pulled towards the
  geodesic or slowed at a keyframe (:class:`~.untangle.SegmentFit`).

:func:`segment_reports` builds one :class:`SegmentReport` per segment; :attr:`SegmentReport.message` is the
sentence the command line prints and the app shows.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .correspondence import FOLD_CHECKS
from .untangle import SegmentFit


@dataclass(frozen=True)
class SegmentReport:
    """One segment of the morph (keyframe ``index`` to the next) as fitted.

    Attributes
    ----------
    index : int
        0-based keyframe at the segment's start.
    names : tuple of str
        The names of the two keyframes (their 1-based numbers where unnamed).
    geodesic_folds : float
        Share of the chosen alignment's in-between shapes (on its geodesic) that cross themselves.
    best_alignment_folds : float or None
        The same share for the alignment that is best by distance alone; None where it was not checked (the
        first keyframe, a loop's return, a quick preview, rigid matching).
    candidates_compared : int
        Alternative alignments compared because the best one folds (0: it did not fold, or none was close).
    path_folds : float
        Share of the fitted path's checked shapes that cross themselves.
    pull : float
        Strength of the pull of the path towards the geodesic (0: the C1 fit as it is, 1: the geodesic in the
        middle of the segment).
    velocity_factor : tuple of float
        What untangling left of the velocity at the two keyframes (1: untouched).
    """

    index: int
    names: tuple[str, str]
    geodesic_folds: float
    best_alignment_folds: float | None
    candidates_compared: int
    path_folds: float
    pull: float
    velocity_factor: tuple[float, float]

    @property
    def folds(self) -> bool:
        """True when the fitted path or its geodesic folds somewhere in this segment."""
        return self.path_folds > 0 or self.geodesic_folds > 0

    @property
    def tempered(self) -> bool:
        """True when the fit was changed to untangle this segment (pulled or slowed)."""
        return self.pull > 0 or min(self.velocity_factor) < 1

    @property
    def message(self) -> str:
        """One sentence: the segment, what folds, what was done and why."""
        a, b = self.names
        head = f"{a} -> {b}"
        parts = []
        if self.geodesic_folds > 0:
            share = f"{100 * self.geodesic_folds:.0f} %"
            if self.candidates_compared:
                parts.append(
                    f"the geodesic itself folds at every alignment tried ({self.candidates_compared + 1} "
                    f"compared; {share} of its shapes cross themselves): a pin or an extra keyframe can help"
                )
            else:
                parts.append(f"the geodesic itself folds ({share} of its shapes cross themselves)")
        elif self.best_alignment_folds:
            parts.append(
                f"the closest alignment folds ({100 * self.best_alignment_folds:.0f} % of its shapes); a near one "
                "that does not was chosen"
            )
        if self.tempered:
            done = []
            if self.pull > 0:
                done.append(f"pulled towards the geodesic at strength {self.pull:.2g}")
            slowed = [f"{name} to {f:.2g}" for name, f in zip(self.names, self.velocity_factor) if f < 1]
            if slowed:
                done.append("velocity at " + " and ".join(slowed))
            parts.append("the C1 path folded where the geodesic does not: " + ", ".join(done))
        if self.path_folds > 0 and not self.geodesic_folds:
            parts.append(f"{100 * self.path_folds:.0f} % of the path's checked shapes still cross themselves")
        if not parts:
            return f"{head}: no fold"
        return f"{head}: " + "; ".join(parts)


def segment_reports(names: Sequence[str], folds: np.ndarray, fits: Sequence[SegmentFit]) -> list[SegmentReport]:
    """One :class:`SegmentReport` per segment of a fitted morph.

    Parameters
    ----------
    names : sequence of str
        The keyframes' names ('' for unnamed: their 1-based number is used).
    folds : ndarray of shape (n, 3)
        :attr:`~shapes_core.shape_space.ChainAlignment.folds`: per keyframe (aligned to the one before), the
        folded shapes of the best alignment's geodesic, of the chosen one's, and the candidates compared
        (-1: not checked).
    fits : sequence of SegmentFit
        :attr:`~.fit.MorphPath.segment_fits` (empty when the fit was not checked); a loop's last segment
        returns to the first keyframe.

    Returns
    -------
    list of SegmentReport
        Empty when the fit was not checked.
    """
    labels = [str(n) if n else f"keyframe {i + 1}" for i, n in enumerate(names)]
    n = len(labels)
    out = []
    for fit in fits:
        k, nxt = fit.index, (fit.index + 1) % n
        best, chosen, compared = (int(x) for x in folds[nxt]) if nxt < len(folds) and nxt > 0 else (-1, -1, 0)
        checked = best >= 0
        out.append(
            SegmentReport(
                index=k,
                names=(labels[k], labels[nxt]),
                geodesic_folds=fit.geodesic_folds,
                best_alignment_folds=best / FOLD_CHECKS.size if checked else None,
                candidates_compared=max(compared, 0) if checked and chosen > 0 else 0,
                path_folds=fit.path_folds,
                pull=fit.pull,
                velocity_factor=fit.velocity_factor,
            )
        )
    return out


__all__ = ["SegmentReport", "segment_reports"]
