"""The last fit's keyframe alignment, kept so that an edit aligns again only what it changed.

A time, hold, ease, tension, continuity, bias, timing, loop or directions edit leaves the alignment of the
keyframes as it was (the path is refitted on the same chain); an outline, a pin or an alignment setting
(samples, elastic, max rotation, pose) changes it. The memo hands the last
:class:`~shapes_core.shape_space.pose.ChainAlignment` back whole when none of those changed
(:meth:`AlignmentMemo.reusable`), and with the index of the first changed outline when only outlines from
there on changed (:meth:`AlignmentMemo.prefix`): the keyframes before it need no new alignment.
"""

from __future__ import annotations

import numpy as np


def alignment_key(settings, pins: list) -> tuple:
    """What an alignment depends on besides the outlines: some settings and the pins (arrays or None)."""
    pin_key = tuple(None if p is None else np.asarray(p).tobytes() for p in pins)
    return settings.n_samples, settings.elastic, settings.max_rotation, settings.pose, pin_key


class AlignmentMemo:
    """The outline arrays, alignment key and chain of the last fit (nothing until :meth:`remember`)."""

    def __init__(self):
        self._last: tuple | None = None

    def remember(self, outlines: list, settings, pins: list, chain) -> None:
        """Record the alignment ``chain`` of these outline arrays (compared by identity) with these pins."""
        self._last = (list(outlines), alignment_key(settings, pins), chain)

    def reusable(self, outlines: list, settings, pins: list):
        """The remembered chain if it was of these very outline arrays with the same pins and alignment
        settings, else None."""
        if self._last is None:
            return None
        old_outlines, key, chain = self._last
        same = len(old_outlines) == len(outlines) and all(a is b for a, b in zip(old_outlines, outlines))
        return chain if same and key == alignment_key(settings, pins) else None

    def prefix(self, outlines: list, settings, pins: list) -> tuple | None:
        """``(chain, k, only_k)`` when the same settings and pins had the same number of outlines, the first
        ``k`` of them these very arrays (``only_k``: every other one too, only outline ``k`` is new); else
        None."""
        if self._last is None:
            return None
        old_outlines, key, chain = self._last
        if len(old_outlines) != len(outlines) or key != alignment_key(settings, pins):
            return None
        same = [a is b for a, b in zip(old_outlines, outlines)]
        if all(same):
            return None
        k = same.index(False)
        return chain, k, same.count(False) == 1
