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
worker's ``should_stop`` reads, drops the projects not started, and waits for the running ones to stop at
their next checkpoint; a signal to a worker (Ctrl-C reaches the whole process group) stops that worker's
project.
"""

from __future__ import annotations

import argparse
import contextlib
import ctypes
import io
import multiprocessing
import os
import sys
import time
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from app.cli.boundary import error_line, run_guarded, usage_line
from app.cli.checks import check_not_an_input, check_output_early
from app.cli.errors import EXIT_ERROR, EXIT_OK, EXIT_USAGE, UsageError
from app.cli.interrupt import Interruption, install, listening
from app.cli.project_args import limits_from_args, project_from_args
from app.cli.render_one import render_one
from shapes_core.cancel import check_stop
from shapes_core.errors import ShapeMorphError

if TYPE_CHECKING:
    from shapes_core.limits import Limits
    from shapes_core.project import Project

#: seconds between two looks at the interruption while the workers run
POLL_S = 0.1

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
    with ProcessPoolExecutor(workers, mp_context=context, initializer=_start_worker, initargs=(halt,)) as pool:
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
            halt.value = True  # the running workers stop at their next checkpoint; leaving the pool waits for them
            for future in waiting:
                future.cancel()
            raise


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
        return (self.halt is not None and bool(self.halt.value)) or self.signals()


#: the parent's halt flag, in this worker (set by the pool's initializer)
_HALT: list[ctypes.c_bool] = []


def _start_worker(halt: ctypes.c_bool) -> None:
    """The pool's initializer: keep the halt flag; a signal between two projects only ends the wait for one."""
    _HALT.append(halt)
    install(Interruption())  # an idle worker outlives a Ctrl-C quietly; the parent ends the pool


def _render_in_worker(job: ProjectJob) -> Outcome:
    """Render one project in this (worker) process: its exit code, what it printed on stderr, seconds."""
    started = time.perf_counter()
    stop = _WorkerStop(_HALT[-1] if _HALT else None)
    err = io.StringIO()
    with contextlib.redirect_stderr(err), listening(stop.signals):
        code = run_guarded(
            "batch",
            lambda: render_one(job.project, job.target, quiet=True, limits=job.limits, should_stop=stop),
            stop.signals,
            job.verbose,
        )
    return code, err.getvalue().strip(), time.perf_counter() - started


__all__ = ["POLL_S", "Outcome", "ProjectJob", "prepare", "render_in_pool"]
