"""The one error boundary of the command line: how a command's end becomes an exit code and one line on stderr.

A :class:`~shapes_core.errors.ShapeMorphError` prints one line and exits 1 (its traceback too with
``--verbose``), bad usage exits 2, an interruption (:mod:`app.cli.interrupt`) exits 128 + the signal's number,
a closed output pipe exits 1; anything else is a bug: its traceback is printed and the exit code is 70, so a
script can tell a crash from a refused input.
"""

from __future__ import annotations

import signal
import sys
import traceback
from collections.abc import Callable

from app.cli.errors import EXIT_CRASH, EXIT_ERROR, EXIT_USAGE, UsageError, one_line
from app.cli.interrupt import Interruption
from app.cli.streams import silence_stdout
from shapes_core import __version__
from shapes_core.errors import Cancelled, ShapeMorphError


def usage_line(command: str, exc: BaseException) -> str:
    """The message of bad usage of ``command``: ``shapemorph batch: error: ...``."""
    return f"shapemorph {command}: error: {one_line(str(exc))}"


def error_line(exc: BaseException) -> str:
    """The message of a user-facing error: ``shapemorph: error: ...``."""
    return f"shapemorph: error: {one_line(str(exc))}"


def interrupted_line(signum: int) -> str:
    """The message of a run the signal ``signum`` stopped: ``shapemorph: interrupted (SIGTERM)``."""
    return f"shapemorph: interrupted ({signal.Signals(signum).name})"


def _interrupted(signum: int) -> int:
    print(f"\n{interrupted_line(signum)}", file=sys.stderr)
    return 128 + int(signum)


def _error(exc: ShapeMorphError, verbose: bool) -> int:
    if verbose:
        traceback.print_exc()
    print(error_line(exc), file=sys.stderr)
    return EXIT_ERROR


def run_guarded(command: str, work: Callable[[], int], interruption: Interruption, verbose: bool = False) -> int:
    """Run ``work()`` (the command ``command``) and turn how it ends into the exit code.

    Parameters
    ----------
    command : str
        The subcommand's name, for the usage message.
    work : callable () -> int
        The command; returns its exit code.
    interruption : Interruption
        The run's stop request: once a signal set it, the run ends as interrupted (128 + the signal's number),
        whether ``work`` stopped at a checkpoint (:class:`~shapes_core.errors.Cancelled`) or had passed its
        last one.
    verbose : bool
        Print the traceback of a user-facing error too.

    Returns
    -------
    int
        The exit code; the one line that explains it is on stderr.
    """
    try:
        code = work()
        if interruption.signum is not None:
            return _interrupted(interruption.signum)
        return code
    except UsageError as exc:
        print(usage_line(command, exc), file=sys.stderr)
        return EXIT_USAGE
    except Cancelled as exc:
        if interruption.signum is not None:
            return _interrupted(interruption.signum)
        return _error(exc, verbose)
    except ShapeMorphError as exc:
        return _error(exc, verbose)
    except BrokenPipeError:  # the reader went away (`... | head -c1`): nothing left to tell it
        silence_stdout()
        print("shapemorph: error: the output pipe was closed early", file=sys.stderr)
        return EXIT_ERROR
    except KeyboardInterrupt:  # Ctrl-C where no handler of ours listens (the GUI keeps Python's own)
        return _interrupted(signal.SIGINT)
    except Exception:  # a bug, not the user's doing: the traceback is what a report needs
        traceback.print_exc()
        print(
            f"shapemorph: internal error (a bug in shapemorph {__version__}; please report it with the "
            "traceback above)",
            file=sys.stderr,
        )
        return EXIT_CRASH


__all__ = ["error_line", "interrupted_line", "run_guarded", "usage_line"]
