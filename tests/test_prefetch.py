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


def test_ordered_in_parallel_runs_every_call_gives_the_results_in_order_and_raises_an_error():
    from shapes_core.export.prefetch import ordered_in_parallel

    def square(k):
        time.sleep(0.001 * (k % 3))  # finish out of order
        return k * k

    assert list(ordered_in_parallel(square, range(50), workers=2)) == [k * k for k in range(50)]

    def fails(k):
        if k == 7:
            raise OSError(28, "No space left on device")

    with pytest.raises(OSError, match="No space left"):
        list(ordered_in_parallel(fails, range(20), workers=2))


def test_a_cancel_while_the_items_are_made_drops_the_calls_not_started():
    from shapes_core.export.prefetch import ordered_in_parallel

    started = []

    def slow(k):
        started.append(k)
        time.sleep(0.05)

    def items():
        yield 0
        yield 1
        raise Cancelled("export cancelled")

    with pytest.raises(Cancelled):
        list(ordered_in_parallel(slow, items(), workers=1))
    assert started == [0]  # the call in flight finished; the queued one never ran
