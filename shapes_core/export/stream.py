"""The outlines of an export's frames, made chunk by chunk as the writer asks for them.

An export of F frames never holds F outlines. A :class:`FrameOutlines` knows how many frames there are and
how many points each has, and computes the frames of chunk ``c`` (frames ``c * chunk`` up to
``(c + 1) * chunk``) with the function it was given when the writer first reads one of them: for a morph,
``morph.outlines`` at those frames' times, mapped to output pixels (:func:`shapes_core.pipeline.export_morph`).
The chunks are fixed by frame number, not by the order of the reads, so a frame has the same outline whatever
asks for it, in whatever order, and however often.

The chunks made last are kept, up to :data:`KEEP_BYTES`, for a writer that reads frames twice: a GIF's palette
comes from a sample of the frames before every frame is written, and ping-pong goes back over the frames. With
fewer frames than that, nothing is computed twice; with more, the memory stays at that bound and the frames
read again are computed again (with the same result).

An array of outlines in memory (:meth:`FrameOutlines.of_array`) is read through the same interface.
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Callable, Iterable, Iterator

import numpy as np
from numpy.typing import ArrayLike

from ..boundary_layout import BoundaryLayout
from ..errors import InvalidInputError
from ..render.validate import validate_outlines

#: frames made in one call of the chunk function (``morph.outlines`` warm-starts the frames of one call from
#: each other: larger chunks are faster, up to about this size)
CHUNK = 128
#: bytes of recently made chunks kept for a second read (a GIF's palette sample, ping-pong's way back)
KEEP_BYTES = 8 * 1024**2

#: ``compute(lo, hi)``: the outlines of frames ``lo <= k < hi``, shape ``(hi - lo, N, 2)``
ChunkFn = Callable[[int, int], np.ndarray]


class FrameOutlines:
    """F outlines of N points, shape ``(F, N, 2)``, computed in chunks when they are read (module docstring).

    Parameters
    ----------
    n_frames, n_points : int
        F and N.
    compute : callable ``(lo, hi) -> ndarray (hi - lo, N, 2)``
        The outlines of frames ``lo <= k < hi`` (one chunk; ``lo`` is a multiple of ``chunk``). What it
        returns is checked (shape, finite coordinates).
    chunk : int, optional
        Frames a call of ``compute`` makes. Default :data:`CHUNK`.
    keep_bytes : int, optional
        Bytes of chunks kept after they were read (the most recent ones). Default :data:`KEEP_BYTES`.
    layout : BoundaryLayout, optional
        Frames of several boundaries (parts and holes, one after another): which points are which
        (:mod:`shapes_core.boundary_layout`). None: each frame is one outline.
    """

    def __init__(
        self,
        n_frames: int,
        n_points: int,
        compute: ChunkFn,
        chunk: int = CHUNK,
        keep_bytes: int = KEEP_BYTES,
        layout: BoundaryLayout | None = None,
    ):
        if n_frames < 1 or n_points < 3:
            raise InvalidInputError(f"outlines need at least 1 frame of at least 3 points; got {n_frames} x {n_points}")
        if layout is not None and layout.n_points != n_points:
            raise InvalidInputError(f"the boundary layout has {layout.n_points} points, the frames {n_points}")
        self.layout = layout
        self.n_frames, self.n_points = int(n_frames), int(n_points)
        self.chunk = max(1, int(chunk))
        self._compute = compute
        self._keep = max(0, int(keep_bytes)) // max(1, self.chunk * self.n_points * 16)  # chunks kept
        self._kept: OrderedDict[int, np.ndarray] = OrderedDict()

    @classmethod
    def of_array(cls, outlines: ArrayLike, layout: BoundaryLayout | None = None) -> FrameOutlines:
        """Outlines already in memory, checked (:func:`~shapes_core.render.validate.validate_outlines`), read
        as one chunk."""
        arr = validate_outlines(outlines)
        n, p = arr.shape[:2]
        return cls(n, p, lambda lo, hi: arr[lo:hi], chunk=n, keep_bytes=0, layout=layout)

    @property
    def shape(self) -> tuple[int, int, int]:
        """``(F, N, 2)``."""
        return (self.n_frames, self.n_points, 2)

    def __len__(self) -> int:
        return self.n_frames

    def _chunk(self, c: int) -> np.ndarray:
        kept = self._kept.get(c)
        if kept is not None:
            self._kept.move_to_end(c)
            return kept
        lo, hi = c * self.chunk, min((c + 1) * self.chunk, self.n_frames)
        out = np.asarray(self._compute(lo, hi), dtype=float)
        if out.shape != (hi - lo, self.n_points, 2):
            raise InvalidInputError(
                f"outlines of frames {lo + 1}-{hi} must have shape {(hi - lo, self.n_points, 2)}; got {out.shape}"
            )
        if not np.all(np.isfinite(out)):
            raise InvalidInputError(f"outlines of frames {lo + 1}-{hi} contain NaN or infinite coordinates")
        if self._keep:
            self._kept[c] = out
            while len(self._kept) > self._keep:
                self._kept.popitem(last=False)
        return out

    def iter(self, indices: Iterable[int] | None = None) -> Iterator[np.ndarray]:
        """The outlines (N, 2) of frames ``indices`` (default all, in order), one at a time.

        Each chunk is computed when its first frame is read (unless it is kept from an earlier read); reading in
        order computes each once and holds one chunk.
        """
        current, data = -1, np.empty((0, self.n_points, 2))
        for k in range(self.n_frames) if indices is None else indices:
            k = int(k)
            c = k // self.chunk
            if c != current:
                current, data = c, self._chunk(c)
            yield data[k - c * self.chunk]


def as_frame_outlines(outlines: ArrayLike | FrameOutlines, layout: BoundaryLayout | None = None) -> FrameOutlines:
    """``outlines`` as :class:`FrameOutlines`: itself (with its own layout), or an array checked and wrapped
    with ``layout``."""
    if isinstance(outlines, FrameOutlines):
        if layout is not None and outlines.layout != layout:
            raise InvalidInputError("the frames already have another boundary layout")
        return outlines
    return FrameOutlines.of_array(outlines, layout)


__all__ = ["CHUNK", "KEEP_BYTES", "ChunkFn", "FrameOutlines", "as_frame_outlines"]
