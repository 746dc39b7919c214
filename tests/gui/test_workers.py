"""Workers: results, errors, cooperative cancel, and a new job cancelling the old (stale results dropped)."""

import threading
import time

import numpy as np
import pytest
from PySide6.QtCore import QThreadPool

from app.gui.frame_cache import FrameCache
from app.gui.playback import next_frame
from app.gui.workers import JobSlot, Worker
from shapes_core.errors import Cancelled, ContourError

pytestmark = pytest.mark.gui


@pytest.fixture
def pool(no_threads_left):
    pool = QThreadPool()
    yield pool
    assert pool.waitForDone(5000)
    assert pool.activeThreadCount() == 0


def test_worker_emits_progress_partial_result_and_finished(qtbot, pool):
    seen = {"progress": [], "partial": [], "result": []}

    def job(ctx):
        for k in range(3):
            ctx.progress((k + 1) / 3)
            ctx.partial(k)
        return "done"

    w = Worker(job)
    w.signals.progress.connect(seen["progress"].append)
    w.signals.partial.connect(seen["partial"].append)
    w.signals.result.connect(seen["result"].append)
    with qtbot.waitSignal(w.signals.finished, timeout=5000):
        pool.start(w)
    assert seen["result"] == ["done"]
    assert seen["partial"] == [0, 1, 2]
    assert seen["progress"][-1] == pytest.approx(1.0)


def test_user_facing_error_becomes_its_message(qtbot, pool):
    def job(ctx):
        raise ContourError("no object found in bad.png")

    w = Worker(job)
    errors = []
    w.signals.error.connect(errors.append)
    with qtbot.waitSignal(w.signals.finished, timeout=5000):
        pool.start(w)
    assert errors == ["no object found in bad.png"]


def test_cancel_emits_aborted_and_never_a_result(qtbot, pool):
    started = threading.Event()

    def job(ctx):
        started.set()
        while not ctx.should_stop():
            time.sleep(0.005)
        raise Cancelled("stopped")

    w = Worker(job)
    results = []
    w.signals.result.connect(results.append)
    pool.start(w)
    assert started.wait(5)
    with qtbot.waitSignal(w.signals.aborted, timeout=5000):
        w.cancel()
    qtbot.waitUntil(w.done.is_set, timeout=5000)
    assert results == []


def test_new_job_cancels_the_old_and_a_stale_result_is_never_applied(qtbot, pool):
    slot = JobSlot(pool, "test")
    applied = []
    release = threading.Event()

    def slow(ctx):  # ignores the cancel flag on purpose: returns a result after being cancelled
        release.wait(5)
        return "old"

    old = slot.start(slow, on_result=applied.append)
    new = slot.start(lambda ctx: "new", on_result=applied.append)
    assert old.is_cancelled and not new.is_cancelled
    qtbot.waitUntil(lambda: applied == ["new"], timeout=5000)
    release.set()
    qtbot.waitUntil(old.done.is_set, timeout=5000)
    qtbot.wait(50)
    assert applied == ["new"]
    assert slot.wait(5)


def test_frame_cache_tracks_ready_frames():
    cache = FrameCache(np.linspace(0, 1, 5))
    assert cache.get(0) is None and cache.fraction == 0
    cache.put([3, 1], np.ones((2, 4, 2)) * np.array([3, 1])[:, None, None])
    assert cache.get(3)[0, 0] == 3 and cache.get(1)[0, 0] == 1
    assert list(cache.missing(2)) == [2, 4, 0]
    assert not cache.complete and cache.fraction == pytest.approx(0.4)
    assert cache.nearest_frame(0.74) == 3
    with pytest.raises(ValueError):
        cache.put([0], np.ones((2, 4, 2)))


@pytest.mark.parametrize(
    "args, expected",
    [
        ((3, 1, 5, True, False), (4, 1, True)),
        ((4, 1, 5, True, False), (0, 1, True)),  # loop wraps
        ((4, 1, 5, False, False), (4, 1, False)),  # stops at the end
        ((4, 1, 5, True, True), (3, -1, True)),  # ping-pong turns around
        ((0, -1, 5, True, True), (1, 1, True)),
        ((0, -1, 5, False, True), (0, 1, False)),  # ping-pong once: forward, back, stop
    ],
)
def test_next_frame(args, expected):
    assert next_frame(*args) == expected
