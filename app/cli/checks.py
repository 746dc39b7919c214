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
    target = _real(output)
    for path in inputs:
        source = _real(path)
        if source == target:
            raise UsageError(f"the output {quoted(output)} is also an input; choose another output")
        if target in source.parents:
            raise UsageError(
                f"the output folder {quoted(output)} holds the input {quoted(path)}, whose frames "
                "would replace it; choose another output"
            )


def _real(path: str | os.PathLike[str]) -> Path:
    """``path`` with its symlinks resolved as far as they go (a symlink loop is not an error here: reading or
    writing it says so, with the file's name)."""
    return Path(os.path.realpath(path))


def check_output_early(path: str | os.PathLike[str], out: OutputOptions, svg_mode: str | None = None) -> None:
    """Reject a bad output format for ``out`` before any work is done (the option values were checked when
    parsed): a frame rate the format cannot play, a picture fill in a format of outlines
    (:func:`shapes_core.export.compat.conflicts`, which the library and the export dialog decide by too).

    Raises
    ------
    UsageError
        An extension that names no format (listing those that do), an ``svg_mode`` (``--svg-mode``) with an
        output that is no SVG, or what the format cannot do and what to use instead.
    ExportError
        A file format's extension on an existing folder.
    """
    from shapes_core.export import describe_targets, file_extensions, format_entry_for_path
    from shapes_core.export.compat import conflicts
    from shapes_core.project import IMAGE_FILL

    check_writable_path(path)
    suffix = Path(path).suffix.lower()
    if suffix and suffix not in file_extensions() and not Path(path).is_dir():
        raise UsageError(f"-o {quoted(path)}: unsupported extension {suffix!r}; use {describe_targets()}")
    if svg_mode is not None and suffix != ".svg":
        raise UsageError(f"--svg-mode {svg_mode} is for an .svg output, not -o {quoted(path)}")
    fmt = format_entry_for_path(path) if svg_mode is None else format_entry_for_path(path, svg_mode)
    for conflict in conflicts(fmt, fps=out.fps, picture=out.fill == IMAGE_FILL):
        if conflict.blocking:
            raise UsageError(conflict.usage)


def check_contour_output(path: str | os.PathLike[str]) -> None:
    """Refuse a ``contour -o`` whose extension no outline format has (bad usage, before the image is read)."""
    from shapes_core.contours import SUPPORTED_OUTPUTS

    suffix = Path(path).suffix.lower()
    if suffix not in SUPPORTED_OUTPUTS:
        raise UsageError(
            f"-o {quoted(path)}: cannot save an outline as {suffix or 'a file without extension'!r}; "
            f"use {', '.join(SUPPORTED_OUTPUTS)}"
        )
    check_writable_path(path)


def check_writable_path(path: str | os.PathLike[str]) -> None:
    """Refuse, before any work, an output whose path goes through a symlink loop or has a name longer than
    the file system takes (:func:`shapes_core.atomic.check_output_name`).

    Raises
    ------
    ExportError
        Naming the output and what is wrong with it.
    """
    from shapes_core.atomic import check_output_name
    from shapes_core.errors import ExportError

    try:
        check_output_name(path)
    except OSError as exc:
        raise ExportError(f"cannot write {path}: {exc.strerror}") from None


__all__ = ["check_contour_output", "check_not_an_input", "check_output_early", "check_writable_path"]
