"""Child processes that do not outlive their parent.

A worker process (the many-project batch's pool, the forked mirror check of :mod:`shapes_core.forked_call`)
holds the caller's stdout and stderr and may be about to replace an output. When its parent is killed
(SIGKILL gives it no chance to stop them), nobody waits for its answer any more: it must stop, write nothing
more, and be gone within moments. Two ways to notice, both used:

* :func:`die_with_parent` asks Linux to kill this process the moment its parent ends
  (``prctl(PR_SET_PDEATHSIG)``): for a child that has nothing to clean up;
* :class:`ParentWatch` is a thread that looks every :data:`POLL_S` seconds whether the parent is still the
  same process (``os.getppid()`` changes when it dies) and then calls a function: for a worker that must
  first stop its work and remove its temporaries (and on systems without ``prctl``).
"""

from __future__ import annotations

import ctypes
import os
import signal
import sys
import threading
import time
from collections.abc import Callable

#: seconds between two looks at the parent
POLL_S = 0.05

_PR_SET_PDEATHSIG = 1
_SIGKILL = int(getattr(signal, "SIGKILL", 9))


def parent_alive(parent_pid: int) -> bool:
    """Whether this process's parent is still the process ``parent_pid`` (an orphan is re-parented)."""
    return os.getppid() == parent_pid


def die_with_parent(parent_pid: int, signum: int = _SIGKILL) -> bool:
    """Have this process receive ``signum`` as soon as its parent ``parent_pid`` ends (Linux only).

    Call it first thing in a child. The parent dies from the moment the request is made; if it already died
    before (between the fork and this call), ``signum`` is sent at once.

    Parameters
    ----------
    parent_pid : int
        The pid of the parent as the parent knew it before starting this child.
    signum : int
        The signal the kernel sends (default SIGKILL: the child has nothing to clean up).

    Returns
    -------
    bool
        True when the kernel watches the parent; False where ``prctl`` is not available (then use
        :class:`ParentWatch`).
    """
    if not sys.platform.startswith("linux"):
        return False
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        if libc.prctl(_PR_SET_PDEATHSIG, ctypes.c_ulong(signum), 0, 0, 0) != 0:
            return False
    except (OSError, AttributeError):
        return False
    if not parent_alive(parent_pid):
        os.kill(os.getpid(), signum)
    return True


class ParentWatch:
    """A daemon thread that calls ``on_orphan()`` once when the parent ``parent_pid`` is gone.

    Parameters
    ----------
    parent_pid : int
        The parent's pid, as known before the child was started.
    on_orphan : callable () -> None
        Run in the watching thread; typically stops the work and ends the process (``os._exit``).
    """

    def __init__(self, parent_pid: int, on_orphan: Callable[[], None]):
        self.parent_pid = parent_pid
        self._on_orphan = on_orphan
        self.orphaned = threading.Event()
        self._thread = threading.Thread(target=self._watch, name="parent-watch", daemon=True)
        self._thread.start()

    def _watch(self) -> None:
        while parent_alive(self.parent_pid):
            time.sleep(POLL_S)
        self.orphaned.set()
        self._on_orphan()


__all__ = ["POLL_S", "ParentWatch", "die_with_parent", "parent_alive"]
