"""The outlines of an export's frames, made chunk by chunk as the writer asks for them.

An export of F frames never holds F outlines. A :class:`FrameOutlines` knows how many frames there are and
how many points each has, and computes the frames of chunk ``c`` (frames ``c * chunk`` up to
``(c + 1) * chunk``) with the function it was given when the writer first reads one of them: for a morph,
``morph.outlines`` at those frames' times, mapped to output pixels (:func:`shapes_core.pipeline.export_morph`).
The chunks are fixed by frame number, not by the order of the reads, so a frame has the same outline whatever
asks for it, in whatever order, and however often.

The chunks made last are kept, up to :data:`KEEP_BYTES`, for a writer that reads frames twice: ping-pong goes
back over the frames. With fewer frames than that, nothing is computed twice; with more, the memory stays at
that bound and the frames read again are computed again (with the same result). A GIF's palette comes from a
sample of the frames before every frame is written: :meth:`FrameOutlines.sample` computes only the sampled
frames where the source can (``compute_at``), not the whole chunks they fall in (a 5,000-frame GIF computed
every outline twice that way).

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
#: ``compute_at(indices)``: the outlines of the frames ``indices`` (in that order), shape ``(len(indices), N, 2)``
FramesFn = Callable[[np.ndarray], np.ndarray]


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
    compute_at : callable ``(indices) -> ndarray (len(indices), N, 2)``, optional
        The outlines of any frames, for :meth:`sample` (without it a sample reads whole chunks).
    """

    def __init__(
        self,
        n_frames: int,
        n_points: int,
        compute: ChunkFn,
        chunk: int = CHUNK,
        keep_bytes: int = KEEP_BYTES,
        layout: BoundaryLayout | None = None,
        compute_at: FramesFn | None = None,
    ):
        if n_frames < 1 or n_points < 3:
            raise InvalidInputError(f"outlines need at least 1 frame of at least 3 points; got {n_frames} x {n_points}")
        if layout is not None and layout.n_points != n_points:
            raise InvalidInputError(f"the boundary layout has {layout.n_points} points, the frames {n_points}")
        self.layout = layout
        self.n_frames, self.n_points = int(n_frames), int(n_points)
        self.chunk = max(1, int(chunk))
        self._compute, self._compute_at = compute, compute_at
        self._keep = max(0, int(keep_bytes)) // max(1, self.chunk * self.n_points * 16)  # chunks kept
        self._kept: OrderedDict[int, np.ndarray] = OrderedDict()

    @classmethod
    def of_array(cls, outlines: ArrayLike, layout: BoundaryLayout | None = None) -> FrameOutlines:
        """Outlines already in memory, checked (:func:`~shapes_core.render.validate.validate_outlines`), read
        as one chunk."""
        arr = validate_outlines(outlines)
        n, p = arr.shape[:2]
        return cls(n, p, lambda lo, hi: arr[lo:hi], chunk=n, keep_bytes=0, layout=layout, compute_at=lambda k: arr[k])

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
        self._check(out, f"{lo + 1}-{hi}", hi - lo)
        if self._keep:
            self._kept[c] = out
            while len(self._kept) > self._keep:
                self._kept.popitem(last=False)
        return out

    def _check(self, out: np.ndarray, frames: str, n: int) -> None:
        if out.shape != (n, self.n_points, 2):
            expected = (n, self.n_points, 2)
            raise InvalidInputError(f"outlines of frames {frames} must have shape {expected}; got {out.shape}")
        if not np.all(np.isfinite(out)):
            raise InvalidInputError(f"outlines of frames {frames} contain NaN or infinite coordinates")

    def sample(self, indices: Iterable[int]) -> Iterator[np.ndarray]:
        """The outlines of frames ``indices``, for a sample of the export (a GIF's palette): with
        ``compute_at``, and more chunks than are kept, only those frames, ``chunk`` of them a call, nothing
        kept; otherwise as :meth:`iter` (the chunks read stay kept for the frames written after).

        A sampled frame is computed in another batch than the chunk it is written from, so it can differ from
        it within the geodesics' convergence tolerance (far below a pixel): good for a sample, and never what
        is written.
        """
        if self._compute_at is None or -(-self.n_frames // self.chunk) <= self._keep:
            yield from self.iter(indices)  # every chunk stays kept for the writing: nothing is computed twice
            return
        wanted = np.asarray(list(indices), dtype=np.int64)
        for start in range(0, len(wanted), self.chunk):
            batch = wanted[start : start + self.chunk]
            out = np.asarray(self._compute_at(batch), dtype=float)
            self._check(out, f"{batch[0] + 1}..{batch[-1] + 1} (a sample)", len(batch))
            yield from out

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


__all__ = ["CHUNK", "KEEP_BYTES", "ChunkFn", "FrameOutlines", "FramesFn", "as_frame_outlines"]
