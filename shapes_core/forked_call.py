"""Run one pure function in a forked process beside the caller's work, on a core the caller does not use.

The batch command compares its keyframes with their mirror images (:mod:`shapes_core.mirror`, about 0.4 s
for the four sample keyframes) while it fits the path (0.6 s): both are Python-bound, so a thread gains
nothing (measured: 0.87 s one after the other, 1.12 s in two threads), but a forked process runs the
comparison on the second core.

Forking is only safe where nothing else runs: :func:`beside` forks only when the platform has ``fork``, the
process is not a daemon (pool and Dask workers are: they have no core to spare and may not have children)
and it has no other thread. Otherwise, and if the child dies or cannot start, the function runs in the
caller's process, so the answer is always the same; only where the time goes differs. The child ends with
its parent (:func:`~shapes_core.parent_watch.die_with_parent`): a killed batch leaves no comparison running.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import threading
from collections.abc import Callable
from typing import Generic, TypeVar

from .parent_watch import ParentWatch, die_with_parent

T = TypeVar("T")

#: seconds a child that has answered gets to exit before it is terminated
_EXIT_WAIT_S = 2.0


class Beside(Generic[T]):
    """A call of ``fn(*args)`` under way in a child process (or, where none could start, not yet made).

    :meth:`result` waits for it and gives what ``fn`` returned or raises what it raised; :meth:`close` stops
    the child. Use it as a context manager so that the child never outlives the caller's work.
    """

    def __init__(self, fn: Callable[..., T], args: tuple, fork: bool):
        self._fn, self._args = fn, args
        self._process: multiprocessing.process.BaseProcess | None = None
        self._receiver = None
        self._answered = False
        if fork:
            context = multiprocessing.get_context("fork")
            self._receiver, sender = context.Pipe(duplex=False)
            self._process = context.Process(target=_child, args=(fn, args, sender, os.getpid()), daemon=True)
            try:
                self._process.start()
            except OSError:  # no memory or process slots: run it here instead
                self._process = None
            sender.close()

    @property
    def forked(self) -> bool:
        """Whether the call runs in a child process."""
        return self._process is not None

    def result(self) -> T:
        """What ``fn(*args)`` returned (raises what it raised); computed here when no child has it."""
        if self._process is not None and self._receiver is not None:
            try:
                ok, value = self._receiver.recv()
                self._answered = True
            except (EOFError, OSError):  # the child died without an answer: ask again, here
                ok, value = None, None
            finally:
                self.close()
            if ok is True:
                return value
            if ok is False:
                raise value
        return self._fn(*self._args)

    def close(self) -> None:
        """Stop the child (if any) and release its pipe (a child that has answered is let exit on its own)."""
        process, self._process = self._process, None
        if process is not None:
            if self._answered:
                process.join(timeout=_EXIT_WAIT_S)
            if process.is_alive():
                process.terminate()
            process.join()
            process.close()
        if self._receiver is not None:
            self._receiver.close()
            self._receiver = None

    def __enter__(self) -> Beside[T]:
        return self

    def __exit__(self, *exc_info: object) -> None:
        self.close()


def _child(fn, args, sender, parent_pid: int) -> None:
    # a killed parent waits for no answer: the child ends with it (at once on Linux, else within a poll)
    if not die_with_parent(parent_pid):
        ParentWatch(parent_pid, lambda: os._exit(1))
    # the parent's handlers (the command line turns SIGTERM and Ctrl-C into exceptions) are not the child's:
    # the parent stops the child when it must, and Ctrl-C reaches the parent, which then does
    for name in ("SIGTERM", "SIGHUP"):
        if hasattr(signal, name):
            signal.signal(getattr(signal, name), signal.SIG_DFL)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        answer = (True, fn(*args))
    except BaseException as exc:  # noqa: BLE001 - every outcome goes back to the parent
        answer = (False, exc)
    try:
        sender.send(answer)
    except Exception as exc:  # noqa: BLE001 - an answer that does not pickle
        sender.send((False, RuntimeError(f"the answer of {fn.__name__} could not be sent back: {exc}")))
    finally:
        sender.close()


def can_fork() -> bool:
    """Whether :func:`beside` would fork here (see the module's docstring)."""
    return (
        "fork" in multiprocessing.get_all_start_methods()
        and not multiprocessing.current_process().daemon
        and threading.active_count() == 1
    )


def beside(fn: Callable[..., T], *args: object, enabled: bool = True) -> Beside[T]:
    """Start ``fn(*args)`` in a forked child process where that is safe (and ``enabled``).

    ``fn`` and its answer must pickle (the answer travels back through a pipe); ``fn`` must not depend on
    anything the caller changes meanwhile (the child sees the process as it was at the call).

    Returns
    -------
    Beside
        ``.result()`` gives the answer (computed in the caller's process where no child runs it).
    """
    return Beside(fn, args, fork=bool(enabled) and can_fork())


__all__ = ["Beside", "beside", "can_fork"]
