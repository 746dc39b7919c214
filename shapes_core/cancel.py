"""Progress and cancellation of long operations: the callback types, and the one "stop if asked" check.

Long operations take ``progress(fraction)`` and ``should_stop()`` callbacks (architecture note); they call
:func:`check_stop` between steps, which raises :class:`~shapes_core.errors.Cancelled` with a message saying
what was stopped.
"""

from __future__ import annotations

from collections.abc import Callable

from .errors import Cancelled

#: ``progress(fraction)`` with a fraction in 0..1, or None
ProgressFn = Callable[[float], None] | None
#: ``should_stop() -> bool``, polled between steps, or None
StopFn = Callable[[], bool] | None


def check_stop(should_stop: StopFn, message: str = "cancelled") -> None:
    """Raise :class:`~shapes_core.errors.Cancelled` with ``message`` if ``should_stop`` says so.

    Parameters
    ----------
    should_stop : callable or None
        The operation's stop callback (None: never stop).
    message : str
        What the user reads, e.g. ``"cancelled while fitting the path"``.
    """
    if should_stop is not None and should_stop():
        raise Cancelled(message)


__all__ = ["ProgressFn", "StopFn", "check_stop"]
