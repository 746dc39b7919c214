"""Atomic writes: a file (or folder) appears complete at its final path, or not at all.

This is the one implementation of "write a temporary next to the target, move it into place with
:func:`os.replace` on success, remove it on failure" used by the exporters, outline saving and project files.

* The temporary lives in the target's folder (so the final rename stays on one filesystem and is atomic) and
  is named ``.<target name>.<random>.part<suffix>``: hidden, recognisable, and by default ending in the
  target's suffix, so writers that pick a format from the extension (OpenCV, Pillow) still do.
* It is created with the permissions of any new file, ``0o666`` (folders ``0o777``) less the umask, unlike
  :func:`tempfile.mkstemp`, whose private ``0o600`` would stick to the user's file.
* On **any** exception in the block (including :class:`KeyboardInterrupt` and
  :class:`~shapes_core.errors.Cancelled`) the temporary is removed and the exception propagates unchanged; an
  existing target is left untouched.
* An optional ``should_stop`` callable is polled once more just before the commit; when it returns True,
  :class:`~shapes_core.errors.Cancelled` is raised (and nothing is written).

Errors are plain :class:`OSError`: translating them into a user-facing error naming the file is the caller's
job (``ExportError``, ``ProjectFileError``, ...), as the right message depends on what was being written.
"""

from __future__ import annotations

import contextlib
import errno
import os
import re
import secrets
import shutil
from collections.abc import Iterator
from pathlib import Path

from .cancel import StopFn, check_stop

__all__ = [
    "atomic_dir",
    "atomic_file",
    "remove_path",
    "temp_name",
    "write_bytes_atomic",
    "write_text_atomic",
]


def temp_name(path: str | os.PathLike[str], suffix: str = "") -> Path:
    """A fresh temporary name next to ``path``: ``<folder>/.<name>.<8 hex digits>.part<suffix>``."""
    path = Path(path)
    return path.parent / f".{path.name}.{secrets.token_hex(4)}.part{suffix}"


def remove_path(p: str | os.PathLike[str]) -> None:
    """Remove a file or a folder tree, ignoring errors (cleanup must not mask the original exception)."""
    p = Path(p)
    with contextlib.suppress(OSError):
        if p.is_dir() and not p.is_symlink():
            shutil.rmtree(p)
        else:
            p.unlink()


def _check_stop(should_stop: StopFn, path: Path) -> None:
    check_stop(should_stop, f"cancelled; {path} was not written")


@contextlib.contextmanager
def atomic_file(
    path: str | os.PathLike[str], *, should_stop: StopFn = None, suffix: str | None = None
) -> Iterator[Path]:
    """Yield a temporary file path next to ``path``; move it onto ``path`` when the block succeeds.

    Parameters
    ----------
    path : str or PathLike
        The target file. Its folder must exist.
    should_stop : callable () -> bool, optional
        Polled once before the commit; True raises :class:`Cancelled` and writes nothing.
    suffix : str, optional
        Suffix of the temporary name; default the target's suffix.

    Yields
    ------
    pathlib.Path
        The temporary file, already created empty (mode ``0o666`` less the umask); write it by name.

    Raises
    ------
    OSError
        When the temporary cannot be created or moved into place (``IsADirectoryError`` when ``path`` is a
        folder); the temporary is removed first.
    """
    path = Path(path)
    if path.is_dir():
        raise IsADirectoryError(errno.EISDIR, "it is a folder", str(path))
    tmp = temp_name(path, path.suffix if suffix is None else suffix)
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)  # the umask applies, as for any new file
    os.close(fd)
    try:
        yield tmp
        _check_stop(should_stop, path)
        os.replace(tmp, path)
    except BaseException:
        remove_path(tmp)
        raise


@contextlib.contextmanager
def atomic_dir(
    path: str | os.PathLike[str], *, replace: str | re.Pattern[str] | None = None, should_stop: StopFn = None
) -> Iterator[Path]:
    """Yield a temporary folder whose files become the contents of the folder ``path`` on success.

    A new ``path`` is created by renaming the temporary folder onto it. When ``path`` is an existing folder,
    its files whose names fully match ``replace`` (for example the frames of an earlier export) are swapped
    for the new files, and its other files are left alone; with ``replace=None`` only the files the new ones
    overwrite are replaced. If the swap fails half-way the old files are restored.

    Parameters
    ----------
    path : str or PathLike
        The target folder. Its parent must exist.
    replace : str or re.Pattern, optional
        Names of existing files to replace (regular expression, full match).
    should_stop : callable () -> bool, optional
        Polled once before the commit; True raises :class:`Cancelled` and changes nothing.

    Yields
    ------
    pathlib.Path
        The temporary folder (mode ``0o777`` less the umask); write the files into it.

    Raises
    ------
    OSError
        When the temporary cannot be created or the commit fails (``NotADirectoryError`` when ``path`` exists
        and is not a folder); the temporary is removed first.
    """
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise NotADirectoryError(errno.ENOTDIR, "it exists and is not a folder", str(path))
    existing = path.is_dir()
    tmp = temp_name(path / "frames") if existing else temp_name(path)
    os.mkdir(tmp)
    try:
        yield tmp
        _check_stop(should_stop, path)
        if existing:
            pattern = re.compile(replace) if isinstance(replace, str) else replace
            _swap_files(tmp, path, pattern)
            os.rmdir(tmp)
        else:
            os.rename(tmp, path)
    except BaseException:
        remove_path(tmp)
        raise


def _swap_files(src: Path, dst: Path, pattern: re.Pattern | None) -> None:
    """Move every file of ``src`` into ``dst``, replacing ``dst``'s files that match ``pattern``.

    With ``pattern=None`` the replaced files are those with the names of the new ones.
    """
    new_names = {p.name for p in src.iterdir()}
    backup = temp_name(dst / "old")
    os.mkdir(backup)
    old = [
        p
        for p in dst.iterdir()
        if p.is_file() and (p.name in new_names if pattern is None else pattern.fullmatch(p.name))
    ]
    moved_old: list[Path] = []
    moved_new: list[Path] = []
    try:
        for p in old:
            os.rename(p, backup / p.name)
            moved_old.append(p)
        for p in sorted(src.iterdir()):
            os.rename(p, dst / p.name)
            moved_new.append(dst / p.name)
    except BaseException:
        for p in moved_new:
            with contextlib.suppress(OSError):
                os.rename(p, src / p.name)
        for p in moved_old:
            with contextlib.suppress(OSError):
                os.rename(backup / p.name, p)
        remove_path(backup)
        raise
    remove_path(backup)


def write_bytes_atomic(path: str | os.PathLike[str], data: bytes, *, fsync: bool = True) -> Path:
    """Write ``data`` to ``path`` atomically (flushed to disk before the rename unless ``fsync=False``).

    Raises
    ------
    OSError
        On failure; ``path`` is then untouched and no temporary is left.
    """
    path = Path(path)
    with atomic_file(path) as tmp:
        with open(tmp, "wb") as fh:
            fh.write(data)
            if fsync:
                fh.flush()
                os.fsync(fh.fileno())
    return path


def write_text_atomic(path: str | os.PathLike[str], text: str, encoding: str = "utf-8", *, fsync: bool = True) -> Path:
    """Write ``text`` to ``path`` atomically, encoded with ``encoding`` (see :func:`write_bytes_atomic`)."""
    return write_bytes_atomic(path, text.encode(encoding), fsync=fsync)
