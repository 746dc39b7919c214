"""Checks of an output before any work is done: it must not overwrite an input, and its format must be able to
hold what the options ask for."""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path
from typing import TYPE_CHECKING

from app.cli.errors import UsageError, quoted

if TYPE_CHECKING:
    from shapes_core.project import OutputOptions


def check_not_an_input(output: str | os.PathLike[str], inputs: Iterable[str | os.PathLike[str]]) -> None:
    """Refuse an output that is one of the inputs, or a folder that holds one (it would be overwritten).

    Raises
    ------
    UsageError
        Naming the output and the input.
    """
    target = Path(output).resolve()
    for path in inputs:
        source = Path(path).resolve()
        if source == target:
            raise UsageError(f"the output {quoted(output)} is also an input; choose another output")
        if target in source.parents:
            raise UsageError(
                f"the output folder {quoted(output)} holds the input {quoted(path)}, whose frames "
                "would replace it; choose another output"
            )


def check_output_early(path: str | os.PathLike[str], out: OutputOptions) -> None:
    """Reject a bad output format for ``out`` before any work is done (the option values were checked when
    parsed): a frame rate the format cannot play, a picture fill in a format of outlines
    (:func:`shapes_core.export.compat.conflicts`, which the library and the export dialog decide by too).

    Raises
    ------
    UsageError
        Saying what the format cannot do and what to use instead.
    ExportError
        The extension names no format.
    """
    from shapes_core.export import format_entry_for_path
    from shapes_core.export.compat import conflicts
    from shapes_core.project import IMAGE_FILL

    fmt = format_entry_for_path(path)
    for conflict in conflicts(fmt, fps=out.fps, picture=out.fill == IMAGE_FILL):
        if conflict.blocking:
            raise UsageError(conflict.usage)


__all__ = ["check_not_an_input", "check_output_early"]
