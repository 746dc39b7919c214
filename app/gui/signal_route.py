"""SIGINT, SIGTERM and SIGHUP reach the desktop app through Qt's event loop, never as an exception in a slot.

The command line's way (a Python handler that raises) is unsafe inside Qt: the exception surfaces in whatever
slot or paint event runs, is printed there and swallowed, and the app keeps running; and while the event loop
idles in C++ a Python handler does not run at all, so Ctrl-C did nothing. Here the C-level handler writes the
signal's number into a socket (:func:`signal.set_wakeup_fd`), a :class:`QSocketNotifier` on the other end
wakes the event loop, and a slot reads the number and calls ``on_signal`` (the window quits). The Python
handlers installed only record: they never raise.
"""

from __future__ import annotations

import contextlib
import signal
import socket
from collections.abc import Callable

from PySide6.QtCore import QObject, QSocketNotifier, QTimer
from PySide6.QtWidgets import QApplication, QWidget

#: on a signal, how long the GUI thread waits for the cancelled jobs before the window closes anyway
SIGNAL_CLOSE_WAIT_MS = 1000
#: the signals that quit the app (SIGHUP does not exist on Windows)
SIGNALS = tuple(getattr(signal, name) for name in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, name))


class SignalRoute(QObject):
    """While it lives, the first of :data:`SIGNALS` calls the function given to :meth:`deliver_to`, from the
    event loop. Install it first thing (before the window is built); a signal that comes before
    :meth:`deliver_to` is delivered then.

    Parameters
    ----------
    parent : QObject, optional
        Qt parent.

    Attributes
    ----------
    received : int or None
        The first signal that came.
    """

    def __init__(self, parent: QObject | None = None):
        super().__init__(parent)
        self._on_signal: Callable[[int], None] | None = None
        self._delivered = False
        self.received: int | None = None
        self._reader, self._writer = socket.socketpair()
        for end in (self._reader, self._writer):
            end.setblocking(False)
        self._previous_fd = signal.set_wakeup_fd(self._writer.fileno(), warn_on_full_buffer=False)
        self._previous: dict[int, object] = {}
        for signum in SIGNALS:
            with contextlib.suppress(ValueError, OSError):
                if signal.getsignal(signum) is not signal.SIG_IGN:  # ignored (nohup) stays ignored
                    self._previous[signum] = signal.signal(signum, _record)
        self._notifier = QSocketNotifier(self._reader.fileno(), QSocketNotifier.Type.Read, self)
        self._notifier.activated.connect(self._drain)

    def _drain(self, *_args: object) -> None:
        try:
            data = self._reader.recv(256)
        except (BlockingIOError, InterruptedError):
            return
        signums = [n for n in data if n in SIGNALS]
        if signums and self.received is None:
            self.received = signums[0]
        self._deliver()

    def deliver_to(self, on_signal: Callable[[int], None]) -> None:
        """From now on the first signal calls ``on_signal(signum)`` in the GUI thread (at once if it came)."""
        self._on_signal = on_signal
        if self.received is not None:
            QTimer.singleShot(0, self._deliver)

    def _deliver(self) -> None:
        if self.received is not None and self._on_signal is not None and not self._delivered:
            self._delivered = True
            self._on_signal(self.received)

    def close(self) -> None:
        """Give the signals and the wakeup fd back to what they were before."""
        self._notifier.setEnabled(False)
        for signum, handler in self._previous.items():
            with contextlib.suppress(ValueError, OSError, TypeError):
                signal.signal(signum, handler)  # type: ignore[arg-type]
        self._previous.clear()
        with contextlib.suppress(ValueError):
            signal.set_wakeup_fd(self._previous_fd)
        self._reader.close()
        self._writer.close()


def close_other_windows(keep: QWidget) -> None:
    """Close every visible top-level window but ``keep``: a dialog's own event loop ends (rejected), so that
    closing ``keep`` can run."""
    for widget in QApplication.topLevelWidgets():
        if widget is not keep and widget.isVisible():
            widget.close()


def _record(_signum: int, _frame: object) -> None:
    """The Python-level handler: nothing to do (the wakeup fd carries the signal), and above all no raise."""


__all__ = ["SIGNALS", "SIGNAL_CLOSE_WAIT_MS", "SignalRoute", "close_other_windows"]
