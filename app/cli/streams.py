"""The standard streams when they are closed or gone: the work goes on, the messages go nowhere."""

from __future__ import annotations

import os
import sys


def usable_stderr() -> None:
    """A closed or missing stderr (``2>&-``) must not fail the work: progress and warnings then go nowhere."""
    stream = sys.stderr
    try:
        ok = stream is not None and not stream.closed
        if ok:
            stream.flush()
    except (OSError, ValueError):
        ok = False
    if not ok:
        sys.stderr = open(os.devnull, "w", encoding="utf-8")  # noqa: SIM115 - lives as long as the process


def silence_stdout() -> None:
    """Point stdout at the null device, so that the interpreter's flush at exit does not fail again."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):
        pass


__all__ = ["silence_stdout", "usable_stderr"]
