"""The ``shapemorph`` console script: :func:`app.cli.main`, with Ctrl-C during start-up answered like Ctrl-C later.

Importing the command line and building its parser (argparse, numpy, the export registry) takes a noticeable
moment; a SIGINT in that moment used to end in a KeyboardInterrupt traceback, or, inside numpy's C import, in
an ImportError. :func:`~app.startup_signal.startup_sigint` notes the signal wherever no handler of the command
listens, and the run ends as the running command ends after SIGINT: one line and exit code 130.
"""

from __future__ import annotations

import sys

from app.startup_signal import EXIT_INTERRUPTED, INTERRUPTED_LINE, startup_sigint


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
