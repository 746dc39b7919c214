"""SIGINT before the command's own handlers listen: :func:`startup_sigint` notes it, so that whatever exception
it causes (a KeyboardInterrupt, or an ImportError where numpy's C import swallowed it) is answered as the
running command answers a SIGINT (:data:`INTERRUPTED_LINE`, :data:`EXIT_INTERRUPTED`). Imports nothing of the
app: the console script (:mod:`app.launch`) uses it before the command line is imported.
"""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Iterator

#: exit code after SIGINT (128 + 2), as :data:`app.cli.errors.EXIT_INTERRUPTED`
EXIT_INTERRUPTED = 130
#: what the command line prints then (as :mod:`app.cli.boundary` does)
INTERRUPTED_LINE = "shapemorph: interrupted (SIGINT)"


@contextlib.contextmanager
def startup_sigint() -> Iterator[list[int]]:
    """While the block runs, SIGINT raises KeyboardInterrupt as Python's own handler does and is noted in the
    list yielded; the previous handler comes back after it. Outside the main thread, nothing is installed."""
    seen: list[int] = []
    if threading.current_thread() is not threading.main_thread():
        yield seen
        return

    def note(signum, frame):
        seen.append(signum)
        raise KeyboardInterrupt

    previous = signal.signal(signal.SIGINT, note)
    try:
        yield seen
    finally:
        signal.signal(signal.SIGINT, previous)


__all__ = ["EXIT_INTERRUPTED", "INTERRUPTED_LINE", "startup_sigint"]
