"""``main(argv) -> int``: parse the command line, run the subcommand inside the error boundary, return the exit
code (tests call it directly).

While ``batch``, ``contour`` or ``figures`` runs, SIGINT, SIGTERM and SIGHUP interrupt it cooperatively
(:mod:`app.cli.interrupt`: the work stops at its next checkpoint, the exit code is 130, 143 or 129). The
``gui`` command keeps the process's own handlers: the Qt event loop runs no Python that would read a flag.
"""

from __future__ import annotations

import argparse
import contextlib
import sys
from collections.abc import Callable, Sequence

from app.cli.batch import cmd_batch
from app.cli.boundary import run_guarded
from app.cli.contour import cmd_contour
from app.cli.errors import EXIT_INTERRUPTED, EXIT_OK, EXIT_USAGE
from app.cli.figures import cmd_figures
from app.cli.gui import cmd_gui
from app.cli.interrupt import Interruption, listening
from app.cli.parser import build_parser
from app.cli.streams import usable_stderr
from app.startup_signal import INTERRUPTED_LINE, startup_sigint

#: a subcommand: ``command(args, should_stop) -> exit code``
Command = Callable[[argparse.Namespace, Callable[[], bool]], int]

#: the subcommands, by name
COMMANDS: dict[str, Command] = {"gui": cmd_gui, "batch": cmd_batch, "contour": cmd_contour, "figures": cmd_figures}

#: the subcommands that signals interrupt cooperatively (see the module's docstring)
COOPERATIVE = frozenset({"batch", "contour", "figures"})


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line.

    Parameters
    ----------
    argv : sequence of str, optional
        The arguments (default ``sys.argv[1:]``); none, or only ``--verbose``, opens the GUI.

    Returns
    -------
    int
        The exit code: 0 ok, 1 a user-facing error, 2 bad usage, 70 an internal error, 128 + N when the signal
        N interrupted the run (130 SIGINT, 143 SIGTERM, 129 SIGHUP).
    """
    usable_stderr()
    argv = list(sys.argv[1:] if argv is None else argv)
    # Ctrl-C before the command's own handlers listen: the same line and code as after (building the parser
    # imports numpy, whose C import turns a KeyboardInterrupt into an ImportError)
    with startup_sigint() as seen:
        try:
            parser = build_parser()
            args = parser.parse_args(argv if argv and argv != ["--verbose"] else argv + ["gui"])
        except SystemExit as exc:  # argparse already printed the usage message
            return EXIT_OK if exc.code in (0, None) else EXIT_USAGE
        except BaseException:
            if not seen:
                raise
            print(INTERRUPTED_LINE, file=sys.stderr)
            return EXIT_INTERRUPTED
    command = COMMANDS[args.command]
    interruption = Interruption()
    listen = listening(interruption) if args.command in COOPERATIVE else contextlib.nullcontext(interruption)
    with listen:
        return run_guarded(args.command, lambda: command(args, interruption), interruption, verbose=args.verbose)


__all__ = ["COMMANDS", "COOPERATIVE", "Command", "main"]
