"""How a :class:`~app.gui.session.Session` runs background jobs, without knowing about Qt.

A session asks a :class:`JobRunner` for named :class:`JobSlotLike` slots (at most one live job each; a new
job cancels the old, and callbacks of a cancelled job are never called) and for single-shot
:class:`TimerLike` timers (to start one job for a burst of edits). The GUI's runner is
:class:`app.gui.workers.QtJobRunner` (QRunnable workers on a QThreadPool, QTimer); :class:`SyncRunner`
here runs the same jobs on the calling thread, one step at a time, for tests and scripts without Qt.

A job is a plain function of a context with ``progress(fraction)``, ``partial(value)`` and
``should_stop()`` that returns a result, raises :class:`~shapes_core.errors.ShapeMorphError` (reported to
``on_error`` as its message) or :class:`~shapes_core.errors.Cancelled`.
"""

from __future__ import annotations

import itertools
from collections import deque
from collections.abc import Callable
from typing import Protocol

from shapes_core.errors import Cancelled, ShapeMorphError

Callback = Callable[..., None] | None


class JobSlotLike(Protocol):
    """At most one live job of a kind (see :class:`app.gui.workers.JobSlot`)."""

    name: str
    generation: int

    @property
    def busy(self) -> bool:
        """True from :meth:`start` until the current job's callbacks have all run."""

    @property
    def running(self) -> bool:
        """True while a job of this slot still runs (cancelled ones included)."""

    def start(
        self,
        fn: Callable,
        *,
        on_result: Callback = None,
        on_error: Callback = None,
        on_progress: Callback = None,
        on_partial: Callback = None,
        on_aborted: Callback = None,
        on_finished: Callback = None,
    ) -> object:
        """Cancel the current job and start ``fn(context)``; callbacks run only while it is current."""

    def cancel(self) -> None:
        """Cancel the current job; none of its callbacks will be called."""


class TimerLike(Protocol):
    """A single-shot timer: :meth:`start` (re)starts it, it then calls its callback once."""

    @property
    def active(self) -> bool:
        """True from :meth:`start` until it fires or is stopped."""

    def start(self) -> None:
        """Start, or restart from zero."""

    def stop(self) -> None:
        """Do not fire."""


class JobRunner(Protocol):
    """Makes the slots and timers a session works with."""

    def slot(self, name: str) -> JobSlotLike:
        """A new slot; ``name`` appears in messages (``"Closing: waiting for frames…"``)."""

    def timer(self, interval_ms: int, callback: Callable[[], None]) -> TimerLike:
        """A new single-shot timer calling ``callback`` ``interval_ms`` after each start."""


# ---------------------------------------------------------------------------------------------- synchronous
class _Context:
    def __init__(self, runner: SyncRunner, job: _SyncJob):
        self._runner, self._job = runner, job

    def progress(self, fraction: float) -> None:
        self._runner._post(self._job, "progress", float(fraction))

    def partial(self, value) -> None:
        self._runner._post(self._job, "partial", value)

    def should_stop(self) -> bool:
        return self._job.cancelled


class _SyncJob:
    def __init__(self, slot: SyncSlot, fn: Callable, callbacks: dict, generation: int):
        self.slot, self.fn, self.callbacks, self.generation = slot, fn, callbacks, generation
        self.cancelled = False
        self.done = False


class SyncSlot:
    """A :class:`JobSlotLike` of a :class:`SyncRunner`: jobs wait in the runner's queue."""

    def __init__(self, runner: SyncRunner, name: str):
        self.runner, self.name = runner, name
        self.generation = 0
        self.job: _SyncJob | None = None

    @property
    def busy(self) -> bool:  # noqa: D102 - JobSlotLike
        return self.job is not None

    @property
    def running(self) -> bool:  # noqa: D102 - JobSlotLike
        return self.job is not None and not self.job.done

    def start(
        self, fn, *, on_result=None, on_error=None, on_progress=None, on_partial=None, on_aborted=None, on_finished=None
    ):  # noqa: D102 - JobSlotLike
        self.cancel()
        self.generation += 1
        self.job = _SyncJob(
            self,
            fn,
            dict(
                result=on_result,
                error=on_error,
                progress=on_progress,
                partial=on_partial,
                aborted=on_aborted,
                finished=on_finished,
            ),
            self.generation,
        )
        self.runner.started.append(self.name)
        self.runner._queue.append(lambda job=self.job: self.runner._run(job))
        return self.job

    def cancel(self) -> None:  # noqa: D102 - JobSlotLike
        if self.job is not None:
            self.job.cancelled = True
            self.generation += 1
            self.job = None


class SyncTimer:
    """A :class:`TimerLike` of a :class:`SyncRunner`: it fires when the runner has nothing else to do."""

    def __init__(self, runner: SyncRunner, callback: Callable[[], None]):
        self.runner, self.callback = runner, callback
        self.due: int | None = None

    @property
    def active(self) -> bool:  # noqa: D102 - TimerLike
        return self.due is not None

    def start(self) -> None:  # noqa: D102 - TimerLike
        self.due = next(self.runner._clock)

    def stop(self) -> None:  # noqa: D102 - TimerLike
        self.due = None


class SyncRunner:
    """Runs jobs on the calling thread, when :meth:`run_until_idle` is called, in the order Qt would.

    Starting a job only queues it, as the thread pool does; running it queues its progress, partial
    results and result (or error) as the worker's signals would be queued for the GUI thread, and each
    callback is dropped when its job is no longer current when it is delivered. Timers fire, earliest
    started first, once the queue is empty (as if their interval had passed). Exceptions other than
    :class:`ShapeMorphError` and :class:`Cancelled` propagate: here they are bugs to see.

    Attributes
    ----------
    started : list of str
        The slot name of every job started, in order (what a test checks: which jobs ran).
    """

    def __init__(self):
        self._queue: deque = deque()
        self._timers: list[SyncTimer] = []
        self._clock = itertools.count()
        self.started: list[str] = []

    def slot(self, name: str) -> SyncSlot:  # noqa: D102 - JobRunner
        return SyncSlot(self, name)

    def timer(self, interval_ms: int, callback) -> SyncTimer:  # noqa: D102 - JobRunner
        timer = SyncTimer(self, callback)
        self._timers.append(timer)
        return timer

    def _post(self, job: _SyncJob, kind: str, *args) -> None:
        """Queue one of ``job``'s callbacks; it runs only if ``job`` is still current then."""
        callback = job.callbacks.get(kind)
        if callback is None:
            return

        def deliver():
            current = job.generation == job.slot.generation
            if current and (kind == "aborted" or not job.cancelled):
                callback(*args)

        self._queue.append(deliver)

    def _run(self, job: _SyncJob) -> None:
        outcome: tuple[object, ...]
        try:
            outcome = ("result", job.fn(_Context(self, job)))
        except Cancelled:
            outcome = ("aborted",)
        except ShapeMorphError as exc:
            outcome = ("error", str(exc))
        finally:
            job.done = True
        self._post(job, *(("aborted",) if job.cancelled else outcome))

        def finished():
            if job.generation == job.slot.generation and job.slot.job is job:
                job.slot.job = None
                if job.callbacks["finished"] is not None:
                    job.callbacks["finished"]()

        self._queue.append(finished)

    def step(self) -> bool:
        """Do the next queued thing (or fire the earliest timer); False when there was nothing to do."""
        if self._queue:
            self._queue.popleft()()
            return True
        due = [(t.due, t) for t in self._timers if t.due is not None]
        if not due:
            return False
        _, timer = min(due, key=lambda pair: pair[0])
        timer.due = None
        timer.callback()
        return True

    def run_until_idle(self, max_steps: int = 100000) -> int:
        """Run queued jobs, their callbacks and due timers until none is left; returns the steps taken."""
        for n in range(max_steps):
            if not self.step():
                return n
        raise RuntimeError(f"jobs still queued after {max_steps} steps (a job restarts itself?)")
