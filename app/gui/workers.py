"""Background jobs: a QRunnable that owns a QObject of signals, and a slot where a new job cancels the old.

Pattern of superqt's ``thread_worker`` and Orange3's tasks: the job is a plain function of a
:class:`JobContext` (``progress``, ``should_stop``, ``partial``) that raises
:class:`~shapes_core.errors.Cancelled` when asked to stop. The worker never touches a widget; it only emits
signals, which Qt delivers on the GUI thread.

A :class:`JobSlot` holds at most one live job of a kind (the morph fit, the frame evaluation, one
keyframe's extraction, the export). Starting a job cancels the previous one and bumps a generation
counter; callbacks of a job whose generation is no longer current are never called, so a stale result is
never applied even when the old job finished before it noticed the cancel.

:class:`QtJobRunner` is the :class:`~app.gui.jobs.JobRunner` the window gives its
:class:`~app.gui.session.Session` and :class:`~app.gui.export_controller.ExportController`: its slots are
:class:`JobSlot` objects on one thread pool, its timers :class:`QTimer` objects.
"""

from __future__ import annotations

import threading
import traceback
from collections.abc import Callable

from PySide6.QtCore import QObject, QRunnable, QThreadPool, QTimer, Signal

from shapes_core.errors import Cancelled, ShapeMorphError


class WorkerSignals(QObject):
    """Signals of a :class:`Worker` (emitted from the pool thread, received on the GUI thread).

    ``started()``; ``progress(float)``; ``partial(object)`` for intermediate results (frame chunks);
    ``result(object)``; ``error(str)`` with a user-readable message; ``aborted()`` when cancelled
    (then neither ``result`` nor ``error`` is emitted); ``finished()`` always last.
    """

    started = Signal()
    progress = Signal(float)
    partial = Signal(object)
    result = Signal(object)
    error = Signal(str)
    aborted = Signal()
    finished = Signal()


class JobContext:
    """What a job function receives: progress and partial-result reporting, and the stop flag."""

    def __init__(self, worker: Worker):
        self._worker = worker

    def progress(self, fraction: float) -> None:
        """Report the fraction done (0..1)."""
        if not self._worker.is_cancelled:
            self._worker.signals.progress.emit(float(fraction))

    def partial(self, value) -> None:
        """Hand an intermediate result to the GUI (e.g. a chunk of frames)."""
        if not self._worker.is_cancelled:
            self._worker.signals.partial.emit(value)

    def should_stop(self) -> bool:
        """True once the job was cancelled; pass this to ``shapes_core`` functions."""
        return self._worker.is_cancelled


class Worker(QRunnable):
    """Run ``fn(context)`` on a thread pool, reporting through :attr:`signals`.

    Parameters
    ----------
    fn : callable
        ``fn(JobContext) -> result``. :class:`ShapeMorphError` becomes ``error(message)``; any other
        exception becomes ``error`` with the exception's type and message (and is printed with its
        traceback, since it is a bug).
    name : str, optional
        For messages and debugging.
    """

    generation: int  # set by the JobSlot that starts this worker

    def __init__(self, fn: Callable[[JobContext], object], name: str = "job"):
        super().__init__()
        self.setAutoDelete(False)
        self.fn = fn
        self.name = name
        self.signals = WorkerSignals()
        self._cancel = threading.Event()
        self.done = threading.Event()

    @property
    def is_cancelled(self) -> bool:
        """True once :meth:`cancel` was called."""
        return self._cancel.is_set()

    def cancel(self) -> None:
        """Ask the job to stop at its next ``should_stop()`` check; its result will not be emitted."""
        self._cancel.set()

    def run(self) -> None:  # noqa: D102 - QRunnable API, runs on the pool thread
        signals = self.signals
        try:
            signals.started.emit()
            try:
                value = self.fn(JobContext(self))
            except Cancelled:
                signals.aborted.emit()
                return
            except ShapeMorphError as exc:
                if self.is_cancelled:
                    signals.aborted.emit()
                else:
                    signals.error.emit(str(exc))
                return
            except Exception as exc:  # a bug: report it, never crash the GUI
                traceback.print_exc()
                if self.is_cancelled:
                    signals.aborted.emit()
                else:
                    signals.error.emit(f"internal error in {self.name}: {type(exc).__name__}: {exc}")
                return
            if self.is_cancelled:
                signals.aborted.emit()
            else:
                signals.result.emit(value)
        finally:
            self.done.set()
            signals.finished.emit()


class JobSlot:
    """At most one live job of a kind; a new one cancels the old, stale callbacks are dropped.

    Parameters
    ----------
    pool : QThreadPool
    name : str
    """

    def __init__(self, pool: QThreadPool, name: str):
        self.pool = pool
        self.name = name
        self.generation = 0
        self.worker: Worker | None = None
        self._live: set[Worker] = set()

    @property
    def busy(self) -> bool:
        """True from :meth:`start` until the current job's callbacks have all run on the GUI thread.

        (The worker thread may be done earlier; its queued ``result`` is then still to be delivered.)
        """
        return self.worker is not None

    @property
    def running(self) -> bool:
        """True while a thread still runs a job of this slot (cancelled ones included)."""
        return any(not w.done.is_set() for w in list(self._live))

    def start(
        self,
        fn: Callable[[JobContext], object],
        *,
        on_result=None,
        on_error=None,
        on_progress=None,
        on_partial=None,
        on_aborted=None,
        on_finished=None,
    ) -> Worker:
        """Cancel the current job and start ``fn``; callbacks run on the GUI thread, only while current.

        ``on_finished`` runs for the current job whatever its outcome (after the other callbacks).
        """
        self.cancel()
        self.generation += 1
        gen = self.generation
        worker = Worker(fn, name=self.name)
        worker.generation = gen

        def current(callback):
            if callback is None:
                return None

            def guarded(*args):
                if gen == self.generation and not worker.is_cancelled:
                    callback(*args)

            return guarded

        s = worker.signals
        for signal, cb in (
            (s.result, on_result),
            (s.error, on_error),
            (s.progress, on_progress),
            (s.partial, on_partial),
        ):
            if cb is not None:
                signal.connect(current(cb))
        if on_aborted is not None:
            s.aborted.connect(lambda: on_aborted() if gen == self.generation else None)

        def finished():
            self._live.discard(worker)
            if gen == self.generation:
                self.worker = None
                if on_finished is not None:
                    on_finished()

        s.finished.connect(finished)
        self._live.add(worker)
        self.worker = worker
        self.pool.start(worker)
        return worker

    def cancel(self) -> None:
        """Cancel the current job (if any); its callbacks will not be called."""
        if self.worker is not None:
            self.worker.cancel()
            self.generation += 1
            self.worker = None

    def wait(self, timeout_s: float = 10.0) -> bool:
        """Block until every job of this slot ended (for shutdown and tests)."""
        return all(w.done.wait(timeout_s) for w in list(self._live))


class SingleShotTimer:
    """A :class:`~app.gui.jobs.TimerLike` on a :class:`QTimer`: ``callback`` runs once, ``interval_ms`` after
    the last :meth:`start`."""

    def __init__(self, interval_ms: int, callback: Callable[[], None], parent: QObject | None = None):
        self.qtimer = QTimer(parent, singleShot=True, interval=int(interval_ms))
        self.qtimer.timeout.connect(callback)

    @property
    def active(self) -> bool:
        """True from :meth:`start` until it fires or is stopped."""
        return self.qtimer.isActive()

    def start(self) -> None:
        """Start, or restart from zero."""
        self.qtimer.start()

    def stop(self) -> None:
        """Do not fire."""
        self.qtimer.stop()


class QtJobRunner:
    """The :class:`~app.gui.jobs.JobRunner` of the GUI: :class:`JobSlot` slots on ``pool``, Qt timers.

    Parameters
    ----------
    pool : QThreadPool
        Where every job of the runner's slots runs.
    parent : QObject, optional
        Parent of the timers (they stop with it).
    """

    def __init__(self, pool: QThreadPool, parent: QObject | None = None):
        self.pool = pool
        self.parent = parent

    def slot(self, name: str) -> JobSlot:
        """A new :class:`JobSlot` on the runner's pool."""
        return JobSlot(self.pool, name)

    def timer(self, interval_ms: int, callback: Callable[[], None]) -> SingleShotTimer:
        """A new single-shot timer."""
        return SingleShotTimer(interval_ms, callback, self.parent)
