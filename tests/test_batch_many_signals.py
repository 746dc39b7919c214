"""Many-project batch under signals (issue 25): it ends within 3 s with 128 + the signal, replaces no output
after the signal, and leaves no process of the run and no temporary behind, also when its parent is killed.

The projects are real project files run through the real command line; only the rendering inside a worker
is replaced (the pool is forked, so the workers inherit the replacement) by one that writes its output the
way every exporter does (:func:`~shapes_core.atomic.atomic_file`, the stop flag checked before the commit) and
otherwise sleeps: either looking at ``should_stop`` often (a checkpoint) or never (an encoder's long flush),
so the test costs no CPU and the moment of the signal is known.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from app.cli import SAMPLE_DIR
from app.cli.interrupt import Interruption, first_doing, listening
from shapes_core.atomic import atomic_dir, atomic_file, remove_live_temporaries
from shapes_core.project import KeyframeEntry, OutputOptions, Project, save_project

ROOT = Path(__file__).resolve().parent.parent
pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="process states read from /proc")

WRAPPER = r"""
import os, sys, time
from pathlib import Path
import app.cli.batch_many as batch_many
from shapes_core.atomic import atomic_file
from shapes_core.errors import Cancelled

MODE, PIDS = sys.argv[1], Path(sys.argv[2])

def render(project, target, *, quiet, limits, should_stop):
    with open(PIDS, "a") as fh:
        fh.write(f"{os.getpid()}\n")
    with atomic_file(target, should_stop=should_stop) as tmp:
        tmp.write_bytes(b"new")
        for _ in range(600):  # 30 s of work
            time.sleep(0.05)
            if MODE == "checkpoints" and should_stop():
                raise Cancelled("interrupted")  # what a checkpoint raises
    return 0

batch_many.render_one = render
from app.cli import main
sys.exit(main(sys.argv[3:]))
"""


def make_projects(folder: Path, count: int = 4) -> tuple[Path, Path]:
    projects, out = folder / "projects", folder / "out"
    projects.mkdir()
    out.mkdir()
    images = [SAMPLE_DIR / "rabbit.png", SAMPLE_DIR / "heart.png"]
    for k in range(count):
        save_project(
            Project([KeyframeEntry(i) for i in images], output=OutputOptions(frames=4)), projects / f"p{k}.smproj"
        )
        (out / f"p{k}.gif").write_bytes(b"old")
    return projects, out


def start(folder: Path, mode: str) -> tuple[subprocess.Popen, Path]:
    projects, out = make_projects(folder)
    pids = folder / "pids"
    argv = ["batch", "--project", str(projects), "-o", str(out), "--format", "gif", "--jobs", "2", "--samples", "48"]
    proc = subprocess.Popen(
        [sys.executable, "-c", WRAPPER, mode, str(pids), *argv],
        cwd=folder,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
    )
    deadline = time.monotonic() + 60
    while (not pids.exists() or len(pids.read_text().split()) < 2) and time.monotonic() < deadline:
        assert proc.poll() is None, proc.communicate()
        time.sleep(0.02)  # until both workers are inside a project
    return proc, pids


def running(pid: int) -> bool:
    """Whether ``pid`` still runs (a zombie waiting for init to reap it has ended)."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except (OSError, IndexError):
        return False
    return state not in ("Z", "X")


def wait_gone(pids: list[int], seconds: float) -> list[int]:
    deadline = time.monotonic() + seconds
    while any(running(p) for p in pids) and time.monotonic() < deadline:
        time.sleep(0.02)
    return [p for p in pids if running(p)]


def outputs(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted((folder / "out").iterdir())}


@pytest.mark.parametrize(
    ("mode", "signum"),
    [("checkpoints", signal.SIGTERM), ("checkpoints", signal.SIGINT), ("no-checkpoint", signal.SIGTERM)],
)
def test_a_signal_ends_the_run_within_3_s_and_replaces_no_output(tmp_path, mode, signum):
    proc, pids = start(tmp_path, mode)
    workers = [int(p) for p in pids.read_text().split()]
    signalled = time.monotonic()
    proc.send_signal(signum)
    _, err = proc.communicate(timeout=30)
    took = time.monotonic() - signalled
    assert proc.returncode == 128 + signum, err
    assert took < 3.0, f"{took:.1f} s"
    assert "Traceback" not in err and "interrupted" in err
    assert wait_gone(workers, 2.0) == []  # no worker of the run left
    assert outputs(tmp_path) == {f"p{k}.gif": b"old" for k in range(4)}  # nothing replaced, no temporary


@pytest.mark.parametrize("mode", ["checkpoints", "no-checkpoint"])
def test_workers_of_a_killed_parent_stop_write_nothing_and_exit(tmp_path, mode):
    proc, pids = start(tmp_path, mode)
    workers = [int(p) for p in pids.read_text().split()]
    proc.kill()
    proc.communicate(timeout=30)  # returns once no worker holds the caller's stdout and stderr any more
    assert wait_gone(workers, 2.0) == []
    assert outputs(tmp_path) == {f"p{k}.gif": b"old" for k in range(4)}


CHILD = r"""
import os, sys, time
from pathlib import Path
from shapes_core.forked_call import beside

def report_pid_and_sleep(pid_file):
    Path(pid_file).write_text(str(os.getpid()))
    time.sleep(30)

with beside(report_pid_and_sleep, sys.argv[1]) as call:
    assert call.forked
    call.result()
"""


def test_a_forked_call_ends_with_its_killed_parent(tmp_path):
    pid_file = tmp_path / "child"
    proc = subprocess.Popen([sys.executable, "-c", CHILD, str(pid_file)], env={**os.environ, "PYTHONPATH": str(ROOT)})
    deadline = time.monotonic() + 30
    while not pid_file.exists() or not pid_file.read_text():
        assert proc.poll() is None and time.monotonic() < deadline
        time.sleep(0.02)
    child = int(pid_file.read_text())
    assert running(child)
    proc.kill()
    proc.wait()
    assert wait_gone([child], 0.5) == []


def test_first_doing_runs_its_action_in_the_handler_before_the_command_s_own():
    order = []
    stop = Interruption()
    with listening(stop), first_doing(lambda: order.append(stop())):
        os.kill(os.getpid(), signal.SIGTERM)
        time.sleep(0.05)
    assert order == [False] and stop.signum == signal.SIGTERM  # the action saw the run not yet stopped
    assert signal.getsignal(signal.SIGTERM) is not None


def test_remove_live_temporaries_removes_what_this_process_writes_and_no_target(tmp_path):
    target, folder = tmp_path / "a.gif", tmp_path / "frames"
    target.write_bytes(b"old")
    with atomic_file(target) as tmp, atomic_dir(folder) as tmp_folder:
        (tmp_folder / "frame-0001.png").write_bytes(b"new")
        assert sorted(remove_live_temporaries()) == sorted([tmp, tmp_folder])
        assert not tmp.exists() and not tmp_folder.exists()
        tmp.write_bytes(b"new")  # the block goes on: its commit is still its own business
        tmp_folder.mkdir()
    assert remove_live_temporaries() == [] and target.read_bytes() == b"new"
