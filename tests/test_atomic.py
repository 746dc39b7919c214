"""Tests of shapes_core.atomic: replace on success, nothing changed on failure or cancel, umask permissions."""

from __future__ import annotations

import contextlib
import os
import re
import stat

import pytest

from shapes_core import atomic
from shapes_core.atomic import atomic_dir, atomic_file, write_bytes_atomic, write_text_atomic
from shapes_core.errors import Cancelled

TEMP_NAME = re.compile(r"\.out\.json\.\d+-[0-9a-f]{8}\.part\.json")


@contextlib.contextmanager
def umask(mask: int):
    old = os.umask(mask)
    try:
        yield
    finally:
        os.umask(old)


def mode(path) -> int:
    return stat.S_IMODE(os.stat(path).st_mode)


# ---------------------------------------------------------------------------------------------- files
def test_success_replaces_an_existing_file(tmp_path):
    target = tmp_path / "out.json"
    target.write_text("old", encoding="utf-8")
    with atomic_file(target) as tmp:
        assert tmp.parent == tmp_path and TEMP_NAME.fullmatch(tmp.name)  # hidden, same folder, same suffix
        assert tmp.exists() and target.read_text(encoding="utf-8") == "old"  # nothing visible before the commit
        tmp.write_text("new", encoding="utf-8")
    assert target.read_text(encoding="utf-8") == "new"
    assert os.listdir(tmp_path) == ["out.json"]


def test_write_text_and_bytes(tmp_path):
    target = tmp_path / "a.txt"
    target.write_text("old", encoding="utf-8")
    assert write_text_atomic(target, "grüße\n") == target
    assert target.read_bytes() == "grüße\n".encode()
    assert write_bytes_atomic(target, b"\x00\xff") == target
    assert target.read_bytes() == b"\x00\xff"
    assert os.listdir(tmp_path) == ["a.txt"]


@pytest.mark.parametrize("error", [RuntimeError("boom"), KeyboardInterrupt(), Cancelled("stop"), OSError(28, "full")])
def test_exception_in_the_block_keeps_the_old_file(tmp_path, error):
    target = tmp_path / "out.json"
    target.write_text("old", encoding="utf-8")
    with pytest.raises(type(error)):
        with atomic_file(target) as tmp:
            tmp.write_text("half", encoding="utf-8")
            raise error
    assert target.read_text(encoding="utf-8") == "old"
    assert os.listdir(tmp_path) == ["out.json"]  # no temporary left


def test_exception_leaves_no_new_file(tmp_path):
    with pytest.raises(RuntimeError):
        with atomic_file(tmp_path / "out.json"):
            raise RuntimeError("boom")
    assert os.listdir(tmp_path) == []


def test_should_stop_is_polled_before_the_commit(tmp_path):
    target = tmp_path / "out.json"
    target.write_text("old", encoding="utf-8")
    calls = []

    def stop():
        calls.append(1)
        return True

    with pytest.raises(Cancelled):
        with atomic_file(target, should_stop=stop) as tmp:
            tmp.write_text("new", encoding="utf-8")
            assert calls == []  # not polled before the block is done
    assert calls == [1]
    assert target.read_text(encoding="utf-8") == "old" and os.listdir(tmp_path) == ["out.json"]
    with atomic_file(target, should_stop=lambda: False) as tmp:
        tmp.write_text("new", encoding="utf-8")
    assert target.read_text(encoding="utf-8") == "new"


def test_failed_replace_removes_the_temporary(tmp_path, monkeypatch):
    target = tmp_path / "out.json"
    target.write_text("old", encoding="utf-8")

    def fail(*args, **kwargs):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(atomic.os, "replace", fail)
    with pytest.raises(OSError, match="No space left"):
        write_text_atomic(target, "new")
    monkeypatch.undo()
    assert target.read_text(encoding="utf-8") == "old" and os.listdir(tmp_path) == ["out.json"]


def test_missing_folder_and_folder_target_are_os_errors(tmp_path):
    with pytest.raises(FileNotFoundError):
        write_bytes_atomic(tmp_path / "missing" / "x.bin", b"x")
    (tmp_path / "d.json").mkdir()
    with pytest.raises(IsADirectoryError, match="it is a folder"):
        with atomic_file(tmp_path / "d.json"):
            pass
    assert sorted(os.listdir(tmp_path)) == ["d.json"] and os.listdir(tmp_path / "d.json") == []


@pytest.mark.parametrize("mask, expected", [(0o022, 0o644), (0o077, 0o600), (0o002, 0o664)])
def test_file_permissions_respect_the_umask(tmp_path, mask, expected):
    with umask(mask):
        write_text_atomic(tmp_path / "a.txt", "x")
        with atomic_file(tmp_path / "b.png") as tmp:
            tmp.write_bytes(b"x")
    assert mode(tmp_path / "a.txt") == expected
    assert mode(tmp_path / "b.png") == expected


# ---------------------------------------------------------------------------------------------- folders
def test_folder_is_created_on_success_only(tmp_path):
    target = tmp_path / "seq"
    with atomic_dir(target) as tmp:
        assert tmp.parent == tmp_path and tmp.name.startswith(".seq.") and ".part" in tmp.name
        (tmp / "frame-1.png").write_bytes(b"1")
        assert not target.exists()
    assert os.listdir(target) == ["frame-1.png"] and os.listdir(tmp_path) == ["seq"]
    with pytest.raises(KeyboardInterrupt):
        with atomic_dir(tmp_path / "other") as tmp:
            (tmp / "frame-1.png").write_bytes(b"1")
            raise KeyboardInterrupt
    assert os.listdir(tmp_path) == ["seq"]


def test_existing_folder_swaps_matching_files_only(tmp_path):
    target = tmp_path / "seq"
    target.mkdir()
    for name in ("frame-1.png", "frame-2.png", "frame-3.png", "notes.txt"):
        (target / name).write_bytes(b"old")
    with atomic_dir(target, replace=r"frame-\d+\.png") as tmp:
        assert tmp.parent == tmp_path and tmp.name.startswith(".seq.")  # a sibling: one exchange commits it
        (tmp / "frame-1.png").write_bytes(b"new")
        (tmp / "frame-2.png").write_bytes(b"new")
    assert {p.name: p.read_bytes() for p in target.iterdir()} == {
        "frame-1.png": b"new",
        "frame-2.png": b"new",
        "notes.txt": b"old",
    }  # the stale frame-3 went, the unrelated file stayed, no temporary or backup is left
    with atomic_dir(target) as tmp:  # replace=None: only same-named files are replaced
        (tmp / "frame-2.png").write_bytes(b"newer")
    assert {p.name: p.read_bytes() for p in target.iterdir()} == {
        "frame-1.png": b"new",
        "frame-2.png": b"newer",
        "notes.txt": b"old",
    }


@pytest.mark.parametrize("error", [RuntimeError("boom"), Cancelled("stop")])
def test_failure_keeps_an_existing_folder(tmp_path, error):
    target = tmp_path / "seq"
    target.mkdir()
    (target / "frame-1.png").write_bytes(b"old")
    with pytest.raises(type(error)):
        with atomic_dir(target, replace=r"frame-\d+\.png") as tmp:
            (tmp / "frame-1.png").write_bytes(b"new")
            raise error
    with pytest.raises(Cancelled):
        with atomic_dir(target, replace=r"frame-\d+\.png", should_stop=lambda: True) as tmp:
            (tmp / "frame-1.png").write_bytes(b"new")
    assert os.listdir(tmp_path) == ["seq"]
    assert {p.name: p.read_bytes() for p in target.iterdir()} == {"frame-1.png": b"old"}


def test_failed_swap_restores_the_old_files(tmp_path, monkeypatch):
    """The commit is one exchange of two folders: when it fails, the old folder is whole and nothing is left."""
    target = tmp_path / "seq"
    target.mkdir()
    for k in (1, 2):
        (target / f"frame-{k}.png").write_bytes(b"old")

    def exchange(a, b):
        raise OSError(28, "No space left on device")

    with pytest.raises(OSError, match="No space left"):
        with atomic_dir(target, replace=r"frame-\d+\.png") as tmp:
            (tmp / "frame-1.png").write_bytes(b"new")
            (tmp / "frame-2.png").write_bytes(b"new")
            monkeypatch.setattr(atomic, "_exchange", exchange)
    monkeypatch.undo()
    assert {p.name: p.read_bytes() for p in target.iterdir()} == {"frame-1.png": b"old", "frame-2.png": b"old"}
    assert os.listdir(tmp_path) == ["seq"]


def test_folder_target_that_is_a_file(tmp_path):
    (tmp_path / "seq").write_bytes(b"x")
    with pytest.raises(NotADirectoryError, match="not a folder"):
        with atomic_dir(tmp_path / "seq"):
            pass
    assert os.listdir(tmp_path) == ["seq"]


@pytest.mark.parametrize("mask, expected", [(0o022, 0o755), (0o077, 0o700)])
def test_folder_permissions_respect_the_umask(tmp_path, mask, expected):
    with umask(mask):
        with atomic_dir(tmp_path / "seq") as tmp:
            (tmp / "frame-1.png").write_bytes(b"x")
    assert mode(tmp_path / "seq") == expected
    assert mode(tmp_path / "seq" / "frame-1.png") == expected & 0o666
