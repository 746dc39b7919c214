"""The cache of computed morph frames that makes scrubbing instant (plain Python, no Qt)."""

from __future__ import annotations

import numpy as np


class FrameCache:
    """Frame outlines of one morph at fixed frame times, filled chunk by chunk by a worker.

    Parameters
    ----------
    times : array_like of shape (F,)
        Morph time of every frame.
    generation : int, optional
        Which morph request these frames belong to (the window ignores chunks of another generation).

    Attributes
    ----------
    times : ndarray of shape (F,)
    ready : ndarray of shape (F,), bool
        Which frames are computed.
    outlines : ndarray of shape (F, N, 2) or None
        The frames; allocated when the first chunk arrives (N is known then).
    crossing : ndarray of shape (F,), bool
        Which computed frames have an outline that crosses itself (False for frames not computed or not
        checked).
    """

    def __init__(self, times, generation: int = 0):
        self.times = np.asarray(times, dtype=float)
        self.ready = np.zeros(len(self.times), dtype=bool)
        self.outlines: np.ndarray | None = None
        self.crossing = np.zeros(len(self.times), dtype=bool)
        self.generation = generation

    def __len__(self) -> int:
        return len(self.times)

    def put(self, indices, outlines, crossing=None) -> None:
        """Store ``outlines`` (K, N, 2) for frame ``indices`` (K,), and which of them cross themselves (K,)."""
        indices = np.asarray(indices, dtype=int)
        outlines = np.asarray(outlines, dtype=float)
        if outlines.shape[0] != len(indices):
            raise ValueError(f"{len(indices)} frame indices but {outlines.shape[0]} outlines")
        if crossing is not None:
            crossing = np.asarray(crossing, dtype=bool).reshape(-1)
            if len(crossing) != len(indices):
                raise ValueError(f"{len(indices)} frame indices but {len(crossing)} crossing flags")
        if self.outlines is None:
            self.outlines = np.zeros((len(self.times),) + outlines.shape[1:], dtype=float)
        self.outlines[indices] = outlines
        self.ready[indices] = True
        self.crossing[indices] = False if crossing is None else crossing

    def get(self, index: int) -> np.ndarray | None:
        """The outline of frame ``index``, or None while it is not computed."""
        if 0 <= index < len(self.times) and self.ready[index]:
            assert self.outlines is not None  # allocated by the put() that marked the frame ready
            return self.outlines[index]
        return None

    @property
    def complete(self) -> bool:
        """True when every frame is computed."""
        return bool(self.ready.all())

    @property
    def crossing_frames(self) -> np.ndarray:
        """Indices of the computed frames whose outline crosses itself."""
        return np.flatnonzero(self.crossing & self.ready)

    @property
    def fraction(self) -> float:
        """Fraction of the frames computed."""
        return float(self.ready.mean()) if len(self.ready) else 1.0

    def missing(self, start: int = 0) -> np.ndarray:
        """Indices of the frames not yet computed, starting at ``start`` and wrapping around."""
        n = len(self.times)
        order = (np.arange(n) + max(0, min(start, n - 1))) % n if n else np.arange(0)
        return order[~self.ready[order]]

    def nearest_frame(self, t: float) -> int:
        """Index of the frame whose time is closest to ``t``."""
        return int(np.argmin(np.abs(self.times - t))) if len(self.times) else 0
