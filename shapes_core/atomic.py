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
import ctypes
import errno
import hashlib
import os
import re
import secrets
import shutil
import signal
import sys
import threading
from collections.abc import Iterator
from pathlib import Path

from .cancel import StopFn, check_stop

__all__ = [
    "atomic_dir",
    "atomic_file",
    "check_no_symlink_loop",
    "check_output_name",
    "deferred_signals",
    "name_max",
    "remove_live_temporaries",
    "remove_path",
    "remove_stale_temporaries",
    "symlink_loop",
    "temp_name",
    "write_bytes_atomic",
    "write_text_atomic",
]


def symlink_loop(path: str | os.PathLike[str]) -> Path | None:
    """The first part of ``path`` that is a symlink loop (a link that leads back to itself), or None.

    Writing through such a path fails with an obscure "Not a directory" or "File exists"; the writers check
    it first to say what is wrong (:func:`check_no_symlink_loop`).
    """
    path = Path(os.path.abspath(path))
    for part in [*reversed(path.parents), path]:
        try:
            os.stat(part)
        except OSError as exc:
            if exc.errno == errno.ELOOP:
                return part
            return None  # missing: the rest does not exist either
    return None


def check_no_symlink_loop(path: str | os.PathLike[str]) -> None:
    """Raise :class:`OSError` (``ELOOP``) naming the symlink loop on the way to ``path``, if there is one."""
    loop = symlink_loop(path)
    if loop is not None:
        raise OSError(errno.ELOOP, f"{loop} is a symlink loop (a link that leads back to itself)", str(path))


def name_max(folder: str | os.PathLike[str]) -> int:
    """The longest file name, in bytes, that the file system of ``folder`` takes (255 where it cannot say)."""
    for candidate in (Path(folder), *Path(os.path.abspath(folder)).parents):
        try:
            return int(os.pathconf(candidate, "PC_NAME_MAX"))
        except (OSError, ValueError, AttributeError):
            continue
    return _DEFAULT_NAME_MAX


_DEFAULT_NAME_MAX = 255
#: bytes a temporary name adds to its stem at most: "." + "." + pid (10 digits) + "-" + 8 hex + ".part" + a
#: suffix of up to 16 bytes (the target's own, or the fallback commit's ".old")
_TEMP_OVERHEAD = 1 + 1 + 10 + 1 + 8 + len(".part") + 16


def check_output_name(path: str | os.PathLike[str]) -> None:
    """Raise :class:`OSError` when ``path`` cannot be written for what its name is, before any work is done.

    A name (of the file or of a folder on the way) longer than its file system takes, or a whole path longer
    than the system takes (``ENAMETOOLONG``, with the lengths); a symlink loop on the way (``ELOOP``,
    :func:`check_no_symlink_loop`).
    """
    path = Path(os.path.abspath(path))
    whole, path_max = len(os.fsencode(path)), _path_max()
    if whole >= path_max:
        raise OSError(
            errno.ENAMETOOLONG, f"the path is {whole} bytes long; this system takes at most {path_max - 1}", str(path)
        )
    for part in [*reversed(path.parents[:-1]), path]:
        size, limit = len(os.fsencode(part.name)), name_max(part.parent)
        if size > limit:
            what = "the name" if part == path else f"the folder name {part.name[:40]}..."
            raise OSError(
                errno.ENAMETOOLONG, f"{what} is {size} bytes long; this file system takes at most {limit}", str(path)
            )
    check_no_symlink_loop(path)


def _path_max() -> int:
    try:
        return int(os.pathconf("/", "PC_PATH_MAX"))
    except (OSError, ValueError, AttributeError):
        return 4096


def _temp_stem(path: Path) -> str:
    """The target's name as its temporaries spell it: whole, or (when a temporary name would be too long for
    the file system) cut and followed by ``~`` and 8 hex digits of the whole name's hash, so that two long
    names with one beginning still have temporaries of their own."""
    encoded = os.fsencode(path.name)
    budget = name_max(path.parent) - _TEMP_OVERHEAD
    if len(encoded) <= budget:
        return path.name
    stem = os.fsdecode(encoded[: max(budget - 9, 1)])
    while stem and "\udc80" <= stem[-1] <= "\udcff":
        stem = stem[:-1]  # no half of a character at the cut
    return f"{stem}~{hashlib.sha1(encoded).hexdigest()[:8]}"


def temp_name(path: str | os.PathLike[str], suffix: str = "") -> Path:
    """A fresh temporary name next to ``path``: ``<folder>/.<name>.<pid>-<8 hex digits>.part<suffix>``.

    The writer's process id in the name lets a later run tell its own stale temporaries (left by a process
    that was killed, e.g. by SIGKILL) from those of a writer still at work (:func:`remove_stale_temporaries`).
    A name too long to take the additions is shortened (:func:`_temp_stem`): any name the file system takes
    can be written.
    """
    path = Path(path)
    return path.parent / f".{_temp_stem(path)}.{os.getpid()}-{secrets.token_hex(4)}.part{suffix}"


#: the temporaries this process is writing now (for :func:`remove_live_temporaries`)
_LIVE: set[Path] = set()
_LIVE_LOCK = threading.Lock()


def _track(tmp: Path, live: bool) -> None:
    with _LIVE_LOCK:
        (_LIVE.add if live else _LIVE.discard)(tmp)


def remove_live_temporaries() -> list[Path]:
    """Remove the temporaries this process is still writing; returns them.

    For a process about to end abruptly (``os._exit`` of a worker whose parent died): what it would have
    removed on the way out of :func:`atomic_file` or :func:`atomic_dir`. Never touches a target.
    """
    with _LIVE_LOCK:
        live = sorted(_LIVE)
        _LIVE.clear()
    for tmp in live:
        remove_path(tmp)
    return live


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError, ValueError):
        return True  # someone else's process, or not a pid we can test: keep
    return True


def remove_stale_temporaries(path: str | os.PathLike[str]) -> list[Path]:
    """Remove the temporaries of earlier writers of ``path`` that died before finishing; returns them.

    Only names :func:`temp_name` gives for this very ``path`` are considered, and only those whose writer
    process no longer runs, so a concurrent writer's temporary and anybody else's files are never touched.
    A stale backup of a folder (``...part.old``, left between the two renames of the fallback commit) is put
    back when the folder itself is missing.
    """
    path = Path(path)
    pattern = re.compile(rf"\.{re.escape(_temp_stem(path))}\.(\d+)-[0-9a-f]{{8}}\.part(.*)")
    removed: list[Path] = []
    try:
        entries = list(path.parent.iterdir())
    except OSError:
        return removed
    for entry in entries:
        match = pattern.fullmatch(entry.name)
        if match is None or _alive(int(match.group(1))):
            continue
        if match.group(2).endswith(".old") and not path.exists():
            with contextlib.suppress(OSError):
                os.rename(entry, path)  # the fallback commit was interrupted: restore the old one
                continue
        remove_path(entry)
        removed.append(entry)
    return removed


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
    check_output_name(path)
    if path.is_dir():
        raise IsADirectoryError(errno.EISDIR, "it is a folder", str(path))
    remove_stale_temporaries(path)
    tmp = temp_name(path, path.suffix if suffix is None else suffix)
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)  # the umask applies, as for any new file
    os.close(fd)
    _track(tmp, True)
    try:
        yield tmp
        _check_stop(should_stop, path)
        with deferred_signals():
            os.replace(tmp, path)
    except BaseException:
        remove_path(tmp)
        raise
    finally:
        _track(tmp, False)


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
    check_output_name(path)
    if path.exists() and not path.is_dir():
        raise NotADirectoryError(errno.ENOTDIR, "it exists and is not a folder", str(path))
    remove_stale_temporaries(path)
    pattern = re.compile(replace) if isinstance(replace, str) else replace
    tmp = temp_name(path)
    os.mkdir(tmp)
    _track(tmp, True)
    try:
        yield tmp
        _check_stop(should_stop, path)
        _commit_dir(tmp, path, pattern)
    except BaseException:
        remove_path(tmp)
        raise
    finally:
        _track(tmp, False)


def _commit_dir(tmp: Path, path: Path, pattern: re.Pattern[str] | None) -> None:
    """Make the finished folder ``tmp`` the folder ``path``, in one atomic step where the system allows it.

    A new ``path`` is one rename. An existing one (also one that another writer created meanwhile) first has
    the files it keeps hard-linked into ``tmp`` (those the new files do not replace), then the two folders
    are exchanged with one ``renameat2(RENAME_EXCHANGE)`` and the old one, now at ``tmp``, is removed: at
    every moment ``path`` is either the whole old folder or the whole new one, and the last writer to finish
    wins. Without ``renameat2`` (not Linux) the old folder is renamed aside and the new one into place, with
    signals deferred in between; a crash in that gap is repaired by :func:`remove_stale_temporaries`.
    """
    if not path.is_dir():
        try:
            with deferred_signals():
                os.rename(tmp, path)
            return
        except OSError as exc:
            if exc.errno not in (errno.EEXIST, errno.ENOTEMPTY) or not path.is_dir():
                raise  # not "another writer made it meanwhile"
    _carry_over(path, tmp, pattern)
    with deferred_signals():
        if not _exchange(tmp, path):
            backup = temp_name(path, ".old")
            os.rename(path, backup)
            os.rename(tmp, path)
            tmp = backup
    remove_path(tmp)  # the old folder


def _carry_over(old: Path, new: Path, pattern: re.Pattern[str] | None) -> None:
    """Give ``new`` the entries of ``old`` that stay: those not replaced (``pattern``, or the new names).

    Files are hard-linked (copied where links are not possible), so this costs no copy of their data;
    sub-folders are moved, and moved back if the commit fails (they are not frames).
    """
    new_names = {p.name for p in new.iterdir()}
    for entry in old.iterdir():
        replaced = entry.name in new_names if pattern is None else bool(pattern.fullmatch(entry.name))
        if replaced or entry.name in new_names or _is_temporary(entry):
            continue
        target = new / entry.name
        if entry.is_symlink():
            os.symlink(os.readlink(entry), target)
        elif entry.is_dir():
            shutil.copytree(entry, target, symlinks=True)
        else:
            try:
                os.link(entry, target)
            except OSError:
                shutil.copy2(entry, target)


def _is_temporary(entry: Path) -> bool:
    """A writer's temporary (also one an older version left inside the folder): not carried over."""
    return entry.name.startswith(".") and ".part" in entry.name


def _load_renameat2():
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        fn = libc.renameat2
    except (OSError, AttributeError):
        return None
    fn.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_uint]
    fn.restype = ctypes.c_int
    return fn


_RENAMEAT2 = _load_renameat2() if sys.platform.startswith("linux") else None
#: the signals a commit holds back (SIGHUP does not exist on Windows)
DEFERRED_SIGNALS = tuple(getattr(signal, name) for name in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, name))
_AT_FDCWD, _RENAME_EXCHANGE = -100, 2


def _exchange(a: Path, b: Path) -> bool:
    """Swap the names ``a`` and ``b`` atomically (Linux ``renameat2``); False where that is not available."""
    if _RENAMEAT2 is None:
        return False
    if _RENAMEAT2(_AT_FDCWD, os.fsencode(a), _AT_FDCWD, os.fsencode(b), _RENAME_EXCHANGE) == 0:
        return True
    err = ctypes.get_errno()
    if err in (errno.ENOSYS, errno.EINVAL, errno.EOPNOTSUPP):
        return False  # old kernel, or a filesystem that cannot exchange
    raise OSError(err, os.strerror(err), str(b))


@contextlib.contextmanager
def deferred_signals(signums: tuple[int, ...] = DEFERRED_SIGNALS) -> Iterator[None]:
    """Hold back SIGINT, SIGTERM and SIGHUP during a commit; a signal that arrived is delivered afterwards.

    Only the main thread can set signal handlers; elsewhere (a GUI worker) the block runs as it is.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    caught: list[int] = []
    previous = {}
    for signum in signums:
        with contextlib.suppress(ValueError, OSError):
            previous[signum] = signal.signal(signum, lambda n, _frame: caught.append(n))
    try:
        yield
    finally:
        for signum, handler in previous.items():
            signal.signal(signum, handler)
        for signum in caught[:1]:
            signal.raise_signal(signum)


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
