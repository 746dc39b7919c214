"""The ``shapemorph`` console script: :func:`app.cli.main`, with Ctrl-C during start-up answered like Ctrl-C later.

Importing the command line (argparse, the parser's tables, the error boundary) takes a noticeable moment; a
SIGINT in that moment used to end in a KeyboardInterrupt traceback. The import is therefore made here, inside
the same answer the running command gives: one line and exit code 130.
"""

from __future__ import annotations

import sys

#: exit code after SIGINT (128 + 2), as :data:`app.cli.errors.EXIT_INTERRUPTED`
EXIT_INTERRUPTED = 130


def main() -> int:
    """Import and run the command line; ``shapemorph: interrupted (SIGINT)`` and 130 if Ctrl-C comes first."""
    try:
        from app.cli.entry import main as cli_main
    except KeyboardInterrupt:
        print("shapemorph: interrupted (SIGINT)", file=sys.stderr)
        return EXIT_INTERRUPTED
    return cli_main()


if __name__ == "__main__":
    sys.exit(main())
