"""Frames made ahead on a worker thread: the same items in order, errors and cancels raised in the consumer,
and a consumer that stops early stops the worker."""

import threading
import time

import pytest

from shapes_core.errors import Cancelled
from shapes_core.export.prefetch import prefetched


def test_the_items_come_in_order():
    assert list(prefetched(iter(range(100)), depth=3)) == list(range(100))


def test_an_error_of_the_producer_is_raised_where_it_happened():
    def items():
        yield 1
        yield 2
        raise Cancelled("export cancelled")

    got = []
    with pytest.raises(Cancelled, match="export cancelled"):
        for x in prefetched(items()):
            got.append(x)
    assert got == [1, 2]


def test_a_consumer_that_stops_stops_the_worker_at_once():
    made = []

    def items():
        for k in range(1000):
            made.append(k)
            yield k

    before = threading.active_count()
    for x in prefetched(items(), depth=2):
        if x == 3:
            break
    time.sleep(0.05)
    assert len(made) <= 3 + 2 + 2  # at most the queue's depth (and one in hand) beyond what was taken
    assert threading.active_count() == before  # the worker has ended


def test_in_parallel_runs_every_call_and_raises_an_error_at_the_end_of_the_block():
    from shapes_core.export.prefetch import in_parallel

    done = []
    with in_parallel(lambda k: done.append(k), workers=2) as submit:
        for k in range(50):
            submit(k)
    assert sorted(done) == list(range(50))

    def fails(k):
        if k == 7:
            raise OSError(28, "No space left on device")

    with pytest.raises(OSError, match="No space left"):
        with in_parallel(fails, workers=2) as submit:
            for k in range(20):
                submit(k)


def test_a_cancel_in_the_block_drops_the_calls_not_started():
    from shapes_core.export.prefetch import in_parallel

    started = []

    def slow(k):
        started.append(k)
        time.sleep(0.05)

    with pytest.raises(Cancelled):
        with in_parallel(slow, workers=1) as submit:
            submit(0)
            submit(1)
            raise Cancelled("export cancelled")
    assert started == [0]  # the call in flight finished; the queued one never ran
