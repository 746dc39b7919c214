"""Frames made ahead on a second thread while the encoder works on the previous ones, and frames encoded on a
pool of threads, the results in order (:func:`ordered_in_parallel`, for encoders that work frame by frame
without the GIL: PNG, APNG).

The video encoders spend their time in native code without the GIL (FFmpeg's x264 and libvpx); rendering the
next frames (Skia, the YUV conversion) meanwhile on another thread keeps both cores busy: a 120-frame 1080p
H.264 export takes 0.8 s instead of 1.5 s. The queue is bounded (:data:`DEPTH` frames), so memory stays flat,
and a cancel or an error on either side stops both at once.

Waiting on another thread (a queue, a future) takes locks inside ``with`` statements, so a signal handler that
raises there could leave a lock held and the other thread waiting for it for ever. The command line's handlers
do not raise: they set the flag that ``should_stop`` reads (``app/cli/interrupt.py``), and the frames stop at
the next frame's check, on whichever thread makes it.
"""

from __future__ import annotations

import collections
import os
import queue
import threading
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import ThreadPoolExecutor
from typing import TypeVar

T = TypeVar("T")
R = TypeVar("R")

#: frames made ahead at most
DEPTH = 6
_DONE = object()


def prefetched(items: Iterable[T], depth: int = DEPTH) -> Iterator[T]:
    """Iterate ``items`` on a worker thread, at most ``depth`` ahead of the consumer.

    An exception raised by ``items`` (a :class:`~shapes_core.errors.Cancelled` from its ``should_stop``
    included) is raised here, in the consumer, at that point of the sequence. When the consumer stops early
    (an error of its own, or it closes the generator), the worker stops after at most one more item.
    """
    out: queue.Queue = queue.Queue(maxsize=depth)
    stop = threading.Event()

    def put(item) -> bool:
        while not stop.is_set():
            try:
                out.put(item, timeout=0.05)
                return True
            except queue.Full:
                continue
        return False

    def work() -> None:
        try:
            for item in items:
                if not put((item, None)):
                    return
        except BaseException as exc:  # handed to the consumer, which re-raises it
            put((_DONE, exc))
            return
        put((_DONE, None))

    worker = threading.Thread(target=work, name="frame-prefetch", daemon=True)
    worker.start()
    try:
        while True:
            item, error = out.get()
            if item is _DONE:
                if error is not None:
                    raise error
                return
            yield item
    finally:
        stop.set()
        worker.join()


def ordered_in_parallel(work: Callable[[T], R], items: Iterable[T], workers: int | None = None) -> Iterator[R]:
    """``work(item)`` for each of ``items`` on a pool of threads (default one per core), yielded in order.

    ``items`` is iterated here (in the consumer's thread), at most two calls a worker ahead of what was
    yielded (memory stays flat). An error of a call is raised when its turn comes; when the consumer stops
    early, the calls not started are dropped and the running ones waited for.
    """
    workers = workers or os.cpu_count() or 1
    pending: collections.deque = collections.deque()

    def next_result():
        return pending.popleft().result()

    with ThreadPoolExecutor(max_workers=workers, thread_name_prefix="export") as pool:
        try:
            for item in items:
                if len(pending) >= 2 * workers:
                    yield next_result()
                pending.append(pool.submit(work, item))
            while pending:
                yield next_result()
        finally:
            for future in pending:
                future.cancel()


__all__ = ["DEPTH", "ordered_in_parallel", "prefetched"]
