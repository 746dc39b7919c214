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
    parsed): a frame rate the format cannot play, a picture fill in a format of outlines.

    Raises
    ------
    UsageError
        Saying what the format cannot do and what to use instead.
    ExportError
        The extension names no format.
    """
    from shapes_core.export import export_format, format_for_path

    fmt = export_format(format_for_path(path))
    if fmt.max_fps is not None and out.fps > fmt.max_fps:
        raise UsageError(
            f"{fmt.key.upper()} cannot play at {out.fps:g} fps (at most {fmt.max_fps:g}); use a lower --fps, or MP4"
        )
    if out.fill == "image" and not fmt.raster:
        raise UsageError(
            f"--fill image needs a raster format (GIF, APNG, WebP, PNG frames, MP4, WebM); {fmt.label} stores outlines"
        )


__all__ = ["check_not_an_input", "check_output_early"]
