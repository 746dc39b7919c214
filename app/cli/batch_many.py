"""``shapemorph batch`` over several projects on the local cores: a pool of worker processes (``--jobs N``,
default one per core), each output into the folder OUT.

The parent builds each project from its file and the command line's options and checks its output, as
``batch --project P -o OUT/<name><ext>`` would (a project that cannot be built is reported at once); the
workers get the built projects and only call the pipeline (:func:`app.cli.render_one.render_one`, quietly). A
line reports each project as it ends; a project that fails is reported with its reason and the others are
still done; the exit code is 0 when all succeeded and 1 otherwise (the summary names the failed ones). Each
output is written atomically by the process that renders it, so an interrupted run leaves no partial file at
any target.

Interruption (:mod:`app.cli.interrupt`): a signal to the parent raises a halt flag in shared memory that every
worker's ``should_stop`` reads (so no output is replaced after it: the commit checks it last), drops the
projects not started, and gives the running ones :data:`STOP_GRACE_S` seconds to stop at their next
checkpoint; workers still busy then are killed and their temporaries removed, so the run ends within about
two seconds of the signal (128 + its number). A signal to a worker (Ctrl-C reaches the whole process group)
stops that worker's project. A worker whose parent dies (SIGKILL, a crash) notices within
:data:`~shapes_core.parent_watch.POLL_S` seconds (:class:`~shapes_core.parent_watch.ParentWatch`), stops its
project the same way, removes its temporaries and exits, at the latest :data:`ORPHAN_GRACE_S` seconds later.
"""

from __future__ import annotations

import argparse
import contextlib
import ctypes
import io
import multiprocessing
import os
import sys
import threading
import time
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from app.cli.boundary import error_line, run_guarded, usage_line
from app.cli.checks import check_not_an_input, check_output_early
from app.cli.errors import EXIT_ERROR, EXIT_OK, EXIT_USAGE, UsageError
from app.cli.interrupt import Interruption, first_doing, install, listening
from app.cli.project_args import limits_from_args, project_from_args
from app.cli.render_one import render_one
from shapes_core.atomic import remove_live_temporaries, remove_stale_temporaries
from shapes_core.cancel import check_stop
from shapes_core.errors import ShapeMorphError
from shapes_core.parent_watch import ParentWatch

if TYPE_CHECKING:
    from shapes_core.limits import Limits
    from shapes_core.project import Project

#: seconds between two looks at the interruption while the workers run
POLL_S = 0.1
#: seconds the running projects get to stop at a checkpoint after a signal, before their workers are killed
STOP_GRACE_S = 1.5
#: seconds a worker whose parent died gives its project to stop before it removes its temporaries and exits
ORPHAN_GRACE_S = 0.5

#: how a project ended: its exit code, what it printed on stderr (the reason of a failure last), seconds
Outcome = tuple[int, str, float]


@dataclass(frozen=True)
class ProjectJob:
    """One project for a worker, built and checked by the parent.

    Attributes
    ----------
    project : Project
        The project file with the command line's options applied.
    target : Path
        Its output, in the folder OUT.
    limits : Limits
        The resource limits of the command line.
    verbose : bool
        ``--verbose`` (a traceback with an error; only the error's line is reported).
    """

    project: Project
    target: Path
    limits: Limits
    verbose: bool


def prepare(args: argparse.Namespace, path: Path, target: Path) -> ProjectJob:
    """The job of the project file ``path``: built with the options ``args``, its output ``target`` checked.

    Raises
    ------
    UsageError, ShapeMorphError
        As ``batch --project path -o target`` would (the project cannot be read, an option does not fit it).
    """
    project = project_from_args(args, path)
    check_output_early(target, project.output)
    check_not_an_input(target, [k.image for k in project.keyframes] + [path])
    return ProjectJob(project, target, limits_from_args(args), bool(args.verbose))


def render_in_pool(
    args: argparse.Namespace, projects: list[Path], targets: list[Path], should_stop: Callable[[], bool]
) -> int:
    """Render ``projects`` into ``targets`` on a pool of ``args.jobs`` processes; returns the exit code.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed ``batch`` options (the same for every project).
    projects, targets : list of Path
        The project files and where each is written.
    should_stop : callable () -> bool
        The run's interruption: when it says stop, the workers are halted and
        :class:`~shapes_core.errors.Cancelled` is raised.

    Returns
    -------
    int
        0 when every project was written, 1 otherwise.
    """
    log = _Log(len(projects), quiet=args.quiet)
    jobs: dict[Path, ProjectJob] = {}
    for path, target in zip(projects, targets):
        job = _prepared(args, path, target)
        if isinstance(job, ProjectJob):
            jobs[path] = job
        else:
            log.report(path, job)
    if jobs:
        _run_pool(jobs, args.jobs, log, should_stop)
    return log.summary(f"into {args.output}")


def _prepared(args: argparse.Namespace, path: Path, target: Path) -> ProjectJob | Outcome:
    """:func:`prepare`, or the outcome of a project that cannot be built (its message as ``batch`` gives it)."""
    started = time.perf_counter()
    try:
        return prepare(args, path, target)
    except UsageError as exc:
        return EXIT_USAGE, usage_line("batch", exc), time.perf_counter() - started
    except ShapeMorphError as exc:
        return EXIT_ERROR, error_line(exc), time.perf_counter() - started


def _run_pool(jobs: dict[Path, ProjectJob], n_jobs: int | None, log: _Log, should_stop: Callable[[], bool]) -> None:
    check_stop(should_stop, "interrupted")  # a signal while the projects were read: no worker is started
    context = multiprocessing.get_context()
    halt = context.RawValue(ctypes.c_bool, False)
    workers = min(len(jobs), n_jobs or os.cpu_count() or 1)
    initargs = (halt, os.getpid())
    with (
        first_doing(lambda: setattr(halt, "value", True)),
        ProcessPoolExecutor(workers, mp_context=context, initializer=_start_worker, initargs=initargs) as pool,
    ):
        futures = {pool.submit(_render_in_worker, job): path for path, job in jobs.items()}
        order = list(futures)
        waiting = set(futures)
        try:
            while waiting:
                finished, waiting = wait(waiting, timeout=POLL_S, return_when=FIRST_COMPLETED)
                check_stop(should_stop, "interrupted")
                for future in sorted(finished, key=order.index):
                    log.report(futures[future], _outcome(future))
        except BaseException:
            halt.value = True  # the running workers stop at their next checkpoint, and commit nothing more
            _stop_workers(waiting, [job.target for job in jobs.values()])
            raise


def _stop_workers(unfinished: set[Future[Outcome]], targets: list[Path]) -> None:
    """After a signal: the running projects get :data:`STOP_GRACE_S` to stop; then the workers are killed.

    The projects not started end at once in their worker (it sees the halt flag first); they are not
    cancelled here, as Python 3.11's pool fails on a cancelled future when a worker is then killed. Leaving
    the pool would wait for every running project to reach its next checkpoint, which can be many seconds
    away (an alignment, a video encoder's flush). A killed worker leaves its temporaries behind, with its pid
    in their names: once it is reaped, :func:`~shapes_core.atomic.remove_stale_temporaries` removes them.
    """
    _, late = wait(unfinished, timeout=STOP_GRACE_S)
    if not late:
        return
    children = multiprocessing.active_children()
    for child in children:
        with contextlib.suppress(OSError, ValueError):
            child.kill()
    for child in children:
        child.join(timeout=STOP_GRACE_S)
    for target in targets:
        remove_stale_temporaries(target)


def _outcome(future: Future[Outcome]) -> Outcome:
    try:
        return future.result()
    except Exception as exc:  # noqa: BLE001 - a worker that died: reported, the others go on
        return EXIT_ERROR, f"the worker failed: {exc}", 0.0


class _Log:
    """The lines of a run over several projects: one as each project ends, and the summary."""

    def __init__(self, count: int, quiet: bool):
        self.count, self.quiet = count, quiet
        self.done = 0
        self.failed: list[tuple[Path, str]] = []

    def report(self, project: Path, outcome: Outcome) -> None:
        code, err, seconds = outcome
        self.done += 1
        status = "ok" if code == EXIT_OK else "FAILED"
        line = f"[{self.done}/{self.count}] {project.name}: {status} ({seconds:.1f} s)"
        if code != EXIT_OK:
            self.failed.append((project, err.splitlines()[-1] if err else f"exit code {code}"))
            line += f": {self.failed[-1][1]}"
        if not self.quiet or code != EXIT_OK:
            print(line, file=sys.stderr)

    def summary(self, where: str) -> int:
        if self.failed:
            names = ", ".join(p.name for p, _ in self.failed)
            print(f"shapemorph: {len(self.failed)} of {self.count} projects failed: {names}", file=sys.stderr)
            return EXIT_ERROR
        if not self.quiet:
            print(f"wrote {self.count} projects {where}", file=sys.stderr)
        return EXIT_OK


# ---------------------------------------------------------------------------------------------- in a worker
class _WorkerStop:
    """``should_stop`` of the project a worker renders: the parent's halt flag, or a signal to this worker."""

    def __init__(self, halt: ctypes.c_bool | None = None):
        self.halt = halt
        self.signals = Interruption()

    def __call__(self) -> bool:
        halted = self.halt is not None and bool(self.halt.value)
        return halted or self.signals() or any(watch.orphaned.is_set() for watch in _WATCH)


#: the parent's halt flag, in this worker (set by the pool's initializer)
_HALT: list[ctypes.c_bool] = []
#: the watch on the parent, in this worker
_WATCH: list[ParentWatch] = []
#: set while this worker renders no project
_IDLE = threading.Event()
_IDLE.set()


def _start_worker(halt: ctypes.c_bool, parent_pid: int) -> None:
    """The pool's initializer: keep the halt flag and watch the parent; a signal between two projects only ends
    the wait for one."""
    _HALT.append(halt)
    install(Interruption())  # an idle worker outlives a Ctrl-C quietly; the parent ends the pool
    _WATCH.append(ParentWatch(parent_pid, _end_orphaned_worker))


def _end_orphaned_worker() -> None:
    """The parent died: the project (``should_stop`` now says stop) gets :data:`ORPHAN_GRACE_S` to stop, then
    this worker removes what it was writing and exits; nobody reads its answer any more."""
    _IDLE.wait(ORPHAN_GRACE_S)
    remove_live_temporaries()
    os._exit(EXIT_ERROR)


def _render_in_worker(job: ProjectJob) -> Outcome:
    """Render one project in this (worker) process: its exit code, what it printed on stderr, seconds."""
    started = time.perf_counter()
    stop = _WorkerStop(_HALT[-1] if _HALT else None)
    if stop():  # the run was interrupted before this project started: nobody reads the outcome
        return EXIT_ERROR, "interrupted", 0.0
    err = io.StringIO()
    _IDLE.clear()
    try:
        with contextlib.redirect_stderr(err), listening(stop.signals):
            code = run_guarded(
                "batch",
                lambda: render_one(job.project, job.target, quiet=True, limits=job.limits, should_stop=stop),
                stop.signals,
                job.verbose,
            )
    finally:
        _IDLE.set()
    return code, err.getvalue().strip(), time.perf_counter() - started


__all__ = ["ORPHAN_GRACE_S", "POLL_S", "STOP_GRACE_S", "Outcome", "ProjectJob", "prepare", "render_in_pool"]
