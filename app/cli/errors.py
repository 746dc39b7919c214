"""What a run of the command line ends with: the exit codes, bad usage, and text that is safe on one line."""

from __future__ import annotations

import os

#: exit codes: success, a user-facing error, bad usage, an unexpected crash (a bug: EX_SOFTWARE of sysexits.h),
#: interrupted by Ctrl-C (a signal N exits 128 + N: 130 SIGINT, 143 SIGTERM, 129 SIGHUP)
EXIT_OK, EXIT_ERROR, EXIT_USAGE, EXIT_CRASH, EXIT_INTERRUPTED = 0, 1, 2, 70, 130


class UsageError(Exception):
    """Bad command-line usage (exit code 2)."""


_CONTROL = {c: f"\\x{c:02x}" for c in (*range(0x20), 0x7F, *range(0x80, 0xA0))}


def one_line(text: object) -> str:
    """``text`` with control characters (newlines, ANSI escapes) written as ``\\xNN``.

    Parameters
    ----------
    text : object
        What to show (``str()`` of it).

    Returns
    -------
    str
        One line: nothing raw reaches the terminal.
    """
    return str(text).translate(_CONTROL)


def quoted(path: str | os.PathLike[str]) -> str:
    """A file name for a message: in quotes, with control characters escaped (:func:`one_line`)."""
    return f"'{one_line(os.fspath(path))}'"


__all__ = ["EXIT_CRASH", "EXIT_ERROR", "EXIT_INTERRUPTED", "EXIT_OK", "EXIT_USAGE", "UsageError", "one_line", "quoted"]
