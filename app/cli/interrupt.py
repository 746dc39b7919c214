"""Cooperative interruption: SIGINT, SIGTERM and SIGHUP ask the running command to stop; they never raise.

While a command runs, :func:`listening` points the three signals at a handler that only records the signal in
an :class:`Interruption`. That object is the command's ``should_stop()`` callback (as a GUI job's cancel flag
is): the long operations poll it at their checkpoints and raise :class:`~shapes_core.errors.Cancelled`, so a
signal never surfaces as an exception in the middle of arbitrary code (with a lock half taken, or between a
write and its commit), and an output is either the whole new file or the old one. The command then exits
128 + the signal's number: 130 (SIGINT), 143 (SIGTERM), 129 (SIGHUP).

The handler only assigns an attribute. It runs between two bytecodes of the main thread, which may hold any
lock at that moment (a queue's, an event's, a stream's), so it takes none and prints nothing.
"""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Callable, Iterator
from types import FrameType
from typing import Any

#: what :func:`signal.signal` takes and gives back
Handler = Callable[[int, FrameType | None], Any] | int | signal.Handlers | None

#: the signals that interrupt a command (SIGHUP does not exist on Windows)
SIGNALS = tuple(getattr(signal, name) for name in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, name))


class Interruption:
    """The stop request of one run: the signal that asked for it, or none yet.

    Calling the object answers ``should_stop()`` (True once a signal came); the signal handler calls
    :meth:`request`.

    Attributes
    ----------
    signum : int or None
        The first signal received (later ones change nothing).
    """

    def __init__(self) -> None:
        self.signum: int | None = None

    def __call__(self) -> bool:
        return self.signum is not None

    def request(self, signum: int) -> None:
        """Ask the command to stop, on behalf of the signal ``signum`` (the first one is kept)."""
        if self.signum is None:
            self.signum = int(signum)

    def handle(self, signum: int, _frame: FrameType | None) -> None:
        """The signal handler: records the signal (:meth:`request`) and returns; never raises."""
        self.request(signum)


def install(interruption: Interruption) -> dict[int, Handler]:
    """Point :data:`SIGNALS` at ``interruption``'s handler; returns the handlers they had.

    Only the main thread can set handlers: elsewhere (a test's worker thread) nothing is changed. A signal the
    process ignores (SIGHUP under ``nohup``) stays ignored.

    Parameters
    ----------
    interruption : Interruption
        What the signals set.

    Returns
    -------
    dict
        Signal number to the handler it had, for :func:`restore`.
    """
    return _replace_handlers(lambda current: None if current is signal.SIG_IGN else interruption.handle)


def _replace_handlers(handler_for: Callable[[Handler], Handler | None]) -> dict[int, Handler]:
    """Give each of :data:`SIGNALS` the handler ``handler_for(its current one)`` (None: leave it); returns the
    handlers replaced. Only the main thread can set handlers: elsewhere nothing is changed."""
    previous: dict[int, Handler] = {}
    if threading.current_thread() is not threading.main_thread():
        return previous
    for signum in SIGNALS:
        with contextlib.suppress(ValueError, OSError):
            new = handler_for(signal.getsignal(signum))
            if new is not None:
                previous[signum] = signal.signal(signum, new)
    return previous


def restore(previous: dict[int, Handler]) -> None:
    """Give the signals back the handlers :func:`install` returned (one not set from Python stays as it is)."""
    for signum, handler in previous.items():
        if handler is not None:
            signal.signal(signum, handler)


@contextlib.contextmanager
def first_doing(action: Callable[[], None]) -> Iterator[None]:
    """While the block runs, SIGINT, SIGTERM and SIGHUP first call ``action()``, then the handler they had.

    For what must happen the moment a signal arrives rather than at the next look at ``should_stop`` (the
    many-project batch raises its workers' halt flag here, so that none commits an output after the signal).
    ``action`` runs in a signal handler: it may only assign (see the module's docstring). Signals without a
    Python handler (ignored, default) are left as they are.
    """
    previous = _replace_handlers(lambda current: _chain(action, current) if callable(current) else None)
    try:
        yield
    finally:
        restore(previous)


def _chain(action: Callable[[], None], handler: Callable[[int, FrameType | None], Any]) -> Handler:
    def handle(signum: int, frame: FrameType | None) -> None:
        action()
        handler(signum, frame)

    return handle


@contextlib.contextmanager
def listening(interruption: Interruption) -> Iterator[Interruption]:
    """While the block runs, SIGINT, SIGTERM and SIGHUP set ``interruption`` (see :func:`install`).

    Yields
    ------
    Interruption
        ``interruption``, to pass on as ``should_stop``.
    """
    previous = install(interruption)
    try:
        yield interruption
    finally:
        restore(previous)


__all__ = ["SIGNALS", "Handler", "Interruption", "first_doing", "install", "listening", "restore"]
