"""``shapemorph figures -o DIR``: the seed paper's figures as PNG files."""

from __future__ import annotations

import argparse
from collections.abc import Callable

from app.cli.checks import check_writable_path
from app.cli.errors import EXIT_OK, UsageError, quoted
from shapes_core.cancel import check_stop


def cmd_figures(args: argparse.Namespace, should_stop: Callable[[], bool]) -> int:
    """Run ``figures`` with the parsed options ``args``; returns the exit code.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.
    should_stop : callable () -> bool
        The run's interruption. :func:`~shapes_core.figures.make_figures` reports its progress between two
        figures, so that is where it is checked: the figures written so far stay, the next is not begun.
    """
    from shapes_core.figures import make_figures

    check_writable_path(args.output)
    if args.output.exists() and not args.output.is_dir():
        raise UsageError(f"{quoted(args.output)} is a file; figures are written into a folder (give a folder)")
    which = None if args.only is None else [w.strip() for w in args.only.split(",") if w.strip()]

    def between_figures(_fraction: float) -> None:
        check_stop(should_stop, "cancelled between two figures")

    paths = make_figures(args.output, which=which, progress=between_figures)
    for path in paths:
        print(path)
    return EXIT_OK


__all__ = ["cmd_figures"]
