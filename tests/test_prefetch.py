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
