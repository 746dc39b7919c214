"""The ``shapemorph`` console script: :func:`app.cli.main`, with Ctrl-C during start-up answered like Ctrl-C later.

Importing the command line and building its parser (argparse, numpy, the export registry) takes a noticeable
moment; a SIGINT in that moment used to end in a KeyboardInterrupt traceback, or, inside numpy's C import, in
an ImportError. Until the command's own handlers listen (:mod:`app.cli.interrupt`), :func:`startup_sigint`
notes the signal, so that whatever exception it causes is answered as the running command answers it: one line
and exit code 130.
"""

from __future__ import annotations

import contextlib
import signal
import sys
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


def main() -> int:
    """Import and run the command line; :data:`INTERRUPTED_LINE` and 130 if Ctrl-C comes where no handler of
    the command listens (the command's own replace this one while it runs)."""
    with startup_sigint() as seen:
        try:
            from app.cli.entry import main as cli_main

            return cli_main()
        except Exception:
            if not seen:
                raise
        except KeyboardInterrupt:
            pass
        print(INTERRUPTED_LINE, file=sys.stderr)
        return EXIT_INTERRUPTED


if __name__ == "__main__":
    sys.exit(main())
