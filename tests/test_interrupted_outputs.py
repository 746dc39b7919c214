"""An existing output survives anything (issue 12): signals mid-export, a killed writer, concurrent writers.

The folder commit is one ``renameat2(RENAME_EXCHANGE)`` of the finished temporary folder with the target, with
SIGINT/SIGTERM/SIGHUP deferred around it; SIGINT, SIGTERM and SIGHUP interrupt the command line cooperatively
(the handler sets the flag that ``should_stop`` reads, the work stops at its next checkpoint); and the
temporaries carry their writer's pid, so a later run removes those of a killed writer (and only those).
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from app.cli import COMMANDS, SAMPLE_DIR, main
from app.cli.interrupt import Interruption, listening
from shapes_core import atomic
from shapes_core.atomic import atomic_dir, atomic_file, deferred_signals, remove_stale_temporaries, temp_name
from shapes_core.cancel import check_stop
from shapes_core.errors import Cancelled
from shapes_core.project import KeyframeEntry, OutputOptions, Project, save_project

ROOT = Path(__file__).resolve().parent.parent
RABBIT, HEART = SAMPLE_DIR / "rabbit.png", SAMPLE_DIR / "heart.png"


def dead_pid() -> int:
    child = subprocess.Popen([sys.executable, "-c", "pass"])
    child.wait()
    return child.pid


def leftovers(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.rglob("*") if ".part" in p.name)


def test_the_folder_commit_is_one_exchange_when_the_system_has_it(tmp_path, monkeypatch):
    if atomic._RENAMEAT2 is None:
        pytest.skip("no renameat2 on this system (the fallback is tested below)")
    target = tmp_path / "frames"
    target.mkdir()
    for k in range(1, 301):
        (target / f"frame-{k:04d}.png").write_bytes(b"old")
    (target / "notes.txt").write_text("mine")
    renames = []
    real_rename = os.rename
    monkeypatch.setattr(atomic.os, "rename", lambda a, b: (renames.append((a, b)), real_rename(a, b)))
    with atomic_dir(target, replace=r"frame-\d+\.png") as tmp:
        for k in range(1, 11):
            (tmp / f"frame-{k:04d}.png").write_bytes(b"new")
    assert renames == []  # no file-by-file swap: one exchange
    names = sorted(p.name for p in target.iterdir())
    assert names == [f"frame-{k:04d}.png" for k in range(1, 11)] + ["notes.txt"]
    assert (target / "notes.txt").read_text() == "mine" and leftovers(tmp_path) == []


def test_without_renameat2_the_fallback_commits_and_a_crash_between_its_renames_is_repaired(tmp_path, monkeypatch):
    monkeypatch.setattr(atomic, "_RENAMEAT2", None)
    target = tmp_path / "frames"
    target.mkdir()
    (target / "frame-0001.png").write_bytes(b"old")
    with atomic_dir(target, replace=r"frame-\d+\.png") as tmp:
        (tmp / "frame-0001.png").write_bytes(b"new")
    assert (target / "frame-0001.png").read_bytes() == b"new" and leftovers(tmp_path) == []
    # a writer killed between "old aside" and "new in place": the next run puts the old folder back
    backup = tmp_path / f".frames.{dead_pid()}-0123abcd.part.old"
    os.rename(target, backup)
    remove_stale_temporaries(target)
    assert (target / "frame-0001.png").read_bytes() == b"new" and leftovers(tmp_path) == []


def test_stale_temporaries_of_a_killed_writer_are_removed_and_nobody_else_s(tmp_path):
    target = tmp_path / "out.gif"
    dead = tmp_path / f".out.gif.{dead_pid()}-89abcdef.part.gif"
    alive = tmp_path / f".out.gif.{os.getppid()}-89abcdef.part.gif"  # a writer still running
    other = tmp_path / f".other.gif.{dead_pid()}-89abcdef.part.gif"  # another target's
    mine = tmp_path / ".out.gif.notes"  # not a temporary name
    for p in (dead, alive, other, mine):
        p.write_bytes(b"x")
    with atomic_file(target) as tmp:
        tmp.write_bytes(b"new")
    assert not dead.exists() and alive.exists() and other.exists() and mine.exists()
    assert target.read_bytes() == b"new"
    assert temp_name(target).name.startswith(f".out.gif.{os.getpid()}-")


def test_signals_during_a_commit_are_delivered_after_it(tmp_path):
    got = []
    previous = signal.signal(signal.SIGTERM, lambda n, f: got.append(n))
    try:
        with deferred_signals():
            os.kill(os.getpid(), signal.SIGTERM)
            time.sleep(0.05)
            assert got == []  # held back while the commit runs
        assert got == [signal.SIGTERM]  # and delivered right after
    finally:
        signal.signal(signal.SIGTERM, previous)


def test_concurrent_writers_to_one_new_folder_never_mix_and_never_both_fail(tmp_path):
    target = tmp_path / "frames"
    errors = []
    start = threading.Barrier(2)

    def write(tag):
        try:
            with atomic_dir(target, replace=r"frame-\d+\.png") as tmp:
                for k in range(1, 51):
                    (tmp / f"frame-{k:04d}.png").write_bytes(tag)
                start.wait()  # both commit at the same moment
        except Exception as exc:  # noqa: BLE001 - the test reports it
            errors.append(exc)

    threads = [threading.Thread(target=write, args=(t,)) for t in (b"A", b"B")]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == []
    contents = {p.read_bytes() for p in target.iterdir()}
    assert len(list(target.iterdir())) == 50 and contents in ({b"A"}, {b"B"})  # one complete writer won
    assert leftovers(tmp_path) == []


def _start_batch(args, cwd):
    return subprocess.Popen(
        [sys.executable, "-m", "app.cli", "batch", *args],
        cwd=cwd,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
    )


@pytest.mark.slow
@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGHUP, signal.SIGINT])
def test_a_signal_mid_export_leaves_the_old_output_and_no_temporaries(tmp_path, signum):
    out = tmp_path / "frames"
    out.mkdir()
    for k in range(1, 41):
        (out / f"frame-{k:04d}.png").write_bytes(b"old")
    proc = _start_batch([str(RABBIT), str(HEART), "-o", str(out), "--frames", "600", "--size", "400x400"], tmp_path)
    deadline = time.monotonic() + 90
    while not leftovers(tmp_path) and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.02)  # until the new frames are being written
    time.sleep(0.3)
    proc.send_signal(signum)
    _, err = proc.communicate(timeout=120)
    if proc.returncode == 0:
        pytest.skip("the export finished before the signal arrived")
    assert proc.returncode == 128 + signum, err
    assert "Traceback" not in err and "interrupted" in err
    names = sorted(p.name for p in out.iterdir())
    assert names == [f"frame-{k:04d}.png" for k in range(1, 41)]  # the old output, whole
    assert {p.read_bytes() for p in out.iterdir()} == {b"old"}
    assert leftovers(tmp_path) == []


@pytest.mark.slow
def test_after_sigkill_the_next_run_cleans_up_the_killed_writer_s_temporaries(tmp_path):
    out = tmp_path / "m.gif"
    proc = _start_batch([str(RABBIT), str(HEART), "-o", str(out), "--frames", "300", "--size", "300x300"], tmp_path)
    deadline = time.monotonic() + 90
    while not leftovers(tmp_path) and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.05)  # until its temporary exists
    proc.kill()
    proc.communicate()
    stale = leftovers(tmp_path)
    if not stale:
        pytest.skip("the writer had not created its temporary yet")
    proc = _start_batch([str(RABBIT), str(HEART), "-o", str(out), "--frames", "3"], tmp_path)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 0, err
    assert out.exists() and leftovers(tmp_path) == []


# ------------------------------------------------------------------ cooperative interruption
@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGHUP, signal.SIGINT])
def test_the_signal_handler_only_sets_the_flag_that_should_stop_reads(signum):
    before = signal.getsignal(signum)
    stop = Interruption()
    with listening(stop):
        os.kill(os.getpid(), signum)
        time.sleep(0.05)  # the handler has run: in no checkpoint, and nothing was raised
        total = sum(range(100_000))
        assert stop() and stop.signum == signum and total > 0
        os.kill(os.getpid(), signal.SIGTERM)  # a second signal changes nothing
        time.sleep(0.05)
        assert stop.signum == signum
        with pytest.raises(Cancelled, match="stopped here"):
            check_stop(stop, "stopped here")  # the next checkpoint stops the work
    assert signal.getsignal(signum) is before


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGHUP, signal.SIGINT])
def test_a_signal_outside_any_checkpoint_ends_the_run_as_interrupted_without_a_traceback(monkeypatch, capsys, signum):
    ran = []

    def command(args, should_stop):
        os.kill(os.getpid(), signum)
        time.sleep(0.05)
        ran.append(should_stop())  # the work went on to its end: the handler raised nothing
        return 0

    monkeypatch.setitem(COMMANDS, "figures", command)
    assert main(["figures", "-o", "x"]) == 128 + signum
    err = capsys.readouterr().err
    assert ran == [True] and "Traceback" not in err
    assert err.strip() == f"shapemorph: interrupted ({signal.Signals(signum).name})"


@pytest.mark.slow
def test_sigterm_during_a_batch_of_projects_exits_143_and_leaves_no_partial_output(tmp_path):
    folder = tmp_path / "projects"
    folder.mkdir()
    for name, pair in (("one", (RABBIT, HEART)), ("two", (HEART, RABBIT))):
        project = Project([KeyframeEntry(p) for p in pair], output=OutputOptions(frames=600, size=(400, 400)))
        save_project(project, folder / f"{name}.smproj")
    out = tmp_path / "out"
    out.mkdir()
    (out / "one.gif").write_bytes(b"old")
    proc = _start_batch(["--project", str(folder), "-o", str(out), "--format", "gif", "--jobs", "2"], tmp_path)
    deadline = time.monotonic() + 120
    while not leftovers(out) and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.02)  # until the workers write their outputs
    time.sleep(0.3)
    proc.send_signal(signal.SIGTERM)
    signalled = time.monotonic()
    _, err = proc.communicate(timeout=120)
    if proc.returncode == 0:
        pytest.skip("the exports finished before the signal arrived")
    assert proc.returncode == 143, err
    assert "Traceback" not in err and err.strip().endswith("shapemorph: interrupted (SIGTERM)"), err
    assert time.monotonic() - signalled < 60  # the workers stopped at a checkpoint, they did not finish
    assert sorted(p.name for p in out.iterdir()) == ["one.gif"] and (out / "one.gif").read_bytes() == b"old"
    assert leftovers(tmp_path) == []
