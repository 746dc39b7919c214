"""Atomic targets for the writers: :mod:`shapes_core.atomic`, with failures as :class:`ExportError`."""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from pathlib import Path

import cv2

from ..atomic import atomic_dir, atomic_file
from ..errors import ExportError
from ._common import StopFn


def _fail(path: Path, exc: BaseException) -> ExportError:
    reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
    return ExportError(f"cannot write {path}: {reason}")


@contextlib.contextmanager
def export_file(path: Path, should_stop: StopFn = None) -> Iterator[Path]:
    """:func:`shapes_core.atomic.atomic_file`, with ``OSError`` and ``cv2.error`` as :class:`ExportError`.

    The temporary keeps the target's suffix (OpenCV picks the container from it); ``should_stop`` is polled
    once more before the commit.
    """
    try:
        with atomic_file(path, should_stop=should_stop) as tmp:
            yield tmp
    except (OSError, cv2.error) as exc:
        raise _fail(Path(path), exc) from exc


@contextlib.contextmanager
def export_dir(path: Path, pattern: str, should_stop: StopFn = None) -> Iterator[Path]:
    """:func:`shapes_core.atomic.atomic_dir` replacing the files matching ``pattern``, errors as ExportError.

    A new ``path`` is created by renaming the temporary folder. When ``path`` is an existing folder, its
    files whose names match ``pattern`` (frames of an earlier export) are swapped for the new ones; other
    files are left alone, and the old frames are restored if the swap fails.
    """
    try:
        with atomic_dir(path, replace=pattern, should_stop=should_stop) as tmp:
            yield tmp
    except (OSError, cv2.error) as exc:
        raise _fail(Path(path), exc) from exc
