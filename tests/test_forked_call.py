"""shapes_core.forked_call: a pure call in a forked process, with the caller's process as the fallback; and the
batch's mirror check run beside the fit, with the same hints as before it."""

import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from shapes_core import forked_call as beside_module
from shapes_core.errors import InvalidInputError
from shapes_core.forked_call import beside, can_fork


@pytest.fixture
def forking():
    """Skip where this process cannot fork safely (checked when the test runs: earlier tests of the suite leave
    threads); :func:`test_the_forking_tests_pass_in_a_fresh_interpreter` then runs them."""
    if not can_fork():
        pytest.skip(f"threads running ({[t.name for t in threading.enumerate()]}): run in a fresh interpreter")


needs_fork = pytest.mark.usefixtures("forking")


def test_the_forking_tests_pass_in_a_fresh_interpreter():
    if can_fork():
        pytest.skip("this process can fork: the tests below run here")
    done = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-rs", __file__],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=Path(__file__).resolve().parent.parent,
    )
    # every test of this module passed there; only this one skipped (that interpreter can fork)
    import re

    ran = re.search(r"(\d+) passed, 1 skipped in", done.stdout)
    assert done.returncode == 0 and ran and int(ran.group(1)) >= 7, done.stdout + done.stderr


def pid_and_square(x):
    return os.getpid(), x * x


def refuse(x):
    raise InvalidInputError(f"no {x}")


@needs_fork
def test_the_call_runs_in_another_process_and_gives_its_answer():
    with beside(pid_and_square, 7) as call:
        assert call.forked
        pid, value = call.result()
    assert value == 49 and pid != os.getpid()


@needs_fork
def test_what_the_call_raises_is_raised_by_result():
    with beside(refuse, "way") as call, pytest.raises(InvalidInputError, match="no way"):
        call.result()


@needs_fork
def test_a_child_that_dies_is_answered_in_the_callers_process():
    """A killed child gives no answer: the call is made again here (here ``die`` would kill the test, so the
    fallback is checked with a function that only dies in the child)."""
    parent = os.getpid()

    def die_unless_parent(x):
        if os.getpid() != parent:
            os.kill(os.getpid(), signal.SIGKILL)
        return os.getpid(), x

    with beside(die_unless_parent, 3) as call:
        assert call.forked
        assert call.result() == (parent, 3)


def test_not_enabled_or_not_safe_runs_in_the_callers_process(monkeypatch):
    call = beside(pid_and_square, 5, enabled=False)
    assert not call.forked and call.result() == (os.getpid(), 25)
    stop = threading.Event()
    worker = threading.Thread(target=stop.wait)
    worker.start()
    try:
        assert not can_fork()  # another thread: a fork would copy its locks in whatever state they are
        assert not beside(pid_and_square, 5).forked
    finally:
        stop.set()
        worker.join()
    monkeypatch.setattr(beside_module.multiprocessing.current_process(), "daemon", True, raising=False)
    assert not can_fork()  # a pool or Dask worker: no core to spare, and no children allowed


@needs_fork
def test_closing_stops_a_child_that_is_still_working():
    call = beside(time.sleep, 30)
    assert call.forked
    pid = call._process.pid  # noqa: SLF001
    started = time.perf_counter()
    call.close()
    assert time.perf_counter() - started < 5
    with pytest.raises(ProcessLookupError):  # terminated and reaped
        os.kill(pid, 0)


@needs_fork
def test_the_batch_mirror_check_beside_the_fit_gives_the_same_hints_after_the_fit(tmp_path):
    """fit_project(compare_beside=True): the hints of the mirror check made in a child process equal those made
    before the fit, and are reported after the fit (the warning callback runs once the path is fitted)."""
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from hard_shapes import letter_p_image

    from shapes_core.pipeline import RenderReport, fit_project
    from shapes_core.project import KeyframeEntry, Project
    from shapes_core.settings import MorphSettings

    images = [letter_p_image(tmp_path / "a.png"), letter_p_image(tmp_path / "b.png", flip=True, offset=(25, 10))]
    project = Project([KeyframeEntry(Path(p)) for p in images], MorphSettings(n_samples=64))
    found = {}
    for compare_beside in (False, True):
        events = []
        report = RenderReport()
        fit_project(
            project,
            tmp_path / "m.json",
            stage=events.append,
            report=report,
            warn=lambda m, events=events: events.append(f"warn: {m}"),
            compare_beside=compare_beside,
        )
        found[compare_beside] = (report.mirror_hints, report.mirror_messages)
        assert [e for e in events if e.startswith("warn")] == [f"warn: {m}" for m in report.mirror_messages]
        warned_at = events.index(f"warn: {report.mirror_messages[0]}")
        assert (warned_at > events.index("fitting the path")) == compare_beside, events
    assert [h.index for h in found[True][0]] == [1]
    assert found[True] == found[False]


def test_where_no_fork_is_safe_the_mirror_check_runs_before_the_fit_as_without_it(tmp_path):
    """fit_project(compare_beside=True) in a process with another thread: the comparison is made first and
    its warning comes before the fit, as the docstring says (not after it, computed late)."""
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from hard_shapes import letter_p_image

    from shapes_core.pipeline import RenderReport, fit_project
    from shapes_core.project import KeyframeEntry, Project
    from shapes_core.settings import MorphSettings

    images = [letter_p_image(tmp_path / "a.png"), letter_p_image(tmp_path / "b.png", flip=True, offset=(25, 10))]
    project = Project([KeyframeEntry(Path(p)) for p in images], MorphSettings(n_samples=64))
    stop = threading.Event()
    worker = threading.Thread(target=stop.wait)
    worker.start()
    try:
        events = []
        report = RenderReport()
        fit_project(
            project, tmp_path / "m.json", stage=events.append, report=report, warn=events.append, compare_beside=True
        )
    finally:
        stop.set()
        worker.join()
    assert report.mirror_messages and "comparing keyframes" in events
    assert events.index(report.mirror_messages[0]) < events.index("fitting the path"), events
