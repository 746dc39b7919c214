"""``shapemorph batch --scheduler``: the projects rendered on a Dask cluster (the optional ``dask`` extra).

The parent builds each project from its file and the command line's options
(:func:`~app.cli.project_args.project_from_args`); on the cluster each becomes a small task graph: one task
extracts and fits it (:func:`shapes_core.pipeline.fit_project`), one task per chunk of :data:`CHUNK` frames
evaluates them (the fitted :class:`~shapes_core.morph.Morph` is shipped to the workers), and one task renders
and writes the output (:func:`shapes_core.pipeline.write_project`), atomically, on the worker that runs it: a
target holds the old file or the new one, never a partial file. A worker that dies has its tasks run again
elsewhere (Dask's own retry); a project that still fails is reported with its reason, the others are done,
and the exit code is 1 if any output is missing (the summary names them). An interruption of the parent
(:mod:`app.cli.interrupt`) is noticed within :data:`POLL_S` seconds: the client and a local cluster are
closed, which drops the tasks not yet done.

``--scheduler local`` starts a ``distributed.LocalCluster`` of ``--jobs`` worker processes (default one per
core); ``--scheduler tcp://host:8786`` uses a running scheduler (``dask scheduler`` and ``dask worker``).
The workers need shapemorph installed and the projects' files at the same paths.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

from app.cli.errors import EXIT_ERROR, EXIT_OK, UsageError
from app.cli.project_args import project_from_args
from shapes_core.cancel import check_stop
from shapes_core.errors import ShapeMorphError

if TYPE_CHECKING:
    import numpy as np

    from shapes_core.pipeline import AnyMorph
    from shapes_core.project import Project

#: frames evaluated by one task
CHUNK = 32
#: seconds between two looks at the interruption while the cluster works
POLL_S = 0.1

#: a fitted project, as the fit task returns it: the project, its morph, its frame times, the mirror hints
Fitted = tuple["Project", "AnyMorph", "np.ndarray", list[str]]


def _fit(project: Project, out: Path) -> Fitted:
    from shapes_core.pipeline import RenderReport, fit_project

    report = RenderReport()
    morph, times = fit_project(project, out, report=report)
    return project, morph, times, report.mirror_messages


def _frames(fitted: Fitted, lo: int, hi: int) -> np.ndarray:
    _, morph, times, _ = fitted
    return morph.outlines(times[lo:hi])


def _write(out: Path, fitted: Fitted, *chunks: np.ndarray) -> tuple[str, list[str], list[str]]:
    import numpy as np

    from shapes_core.pipeline import RenderReport, write_project

    project, morph, times, messages = fitted  # the project the parent built: not read and parsed again
    report = RenderReport(segments=morph.segment_report)
    written = write_project(project, morph, times, np.concatenate(chunks), out, report=report)
    notes = [f"segment {m}" for m in report.segment_messages]
    notes += [line for line in (report.crossing_summary, report.holes_summary, report.outside_summary) if line]
    return str(written), notes, messages


def _client(address: str, jobs: int | None) -> tuple[Any, Any]:
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise UsageError("--scheduler needs Dask: pip install 'shapemorph[dask]'") from None
    if address == "local":
        cluster = LocalCluster(
            n_workers=jobs or os.cpu_count() or 1, threads_per_worker=1, processes=True, dashboard_address=None
        )
        return Client(cluster), cluster
    return Client(address, timeout="20s"), None


def _submit_frames(client: Any, out: Path, fitted: Any, n_frames: int) -> Any:
    """The frame-chunk tasks and the write task of a fitted project; returns the write task's future."""
    chunks = [
        client.submit(_frames, fitted, lo, min(lo + CHUNK, n_frames), pure=False) for lo in range(0, n_frames, CHUNK)
    ]
    return client.submit(_write, out, fitted, *chunks, pure=False)


def render_on_cluster(
    args: argparse.Namespace, projects: list[Path], targets: list[Path], should_stop: Callable[[], bool]
) -> int:
    """Render ``projects`` into ``targets`` on the scheduler ``args.scheduler``; the exit code (0 all written).

    The fits are submitted at once; as each one ends, its frame chunks and its write are submitted (the fit
    decides how many frames there are).

    Parameters
    ----------
    args : argparse.Namespace
        The parsed ``batch`` options (the same for every project).
    projects, targets : list of Path
        The project files and where each is written.
    should_stop : callable () -> bool
        The run's interruption: when it says stop, :class:`~shapes_core.errors.Cancelled` is raised.

    Returns
    -------
    int
        0 when every output was written, 1 otherwise.
    """
    from distributed import as_completed

    failed: list[Path] = []
    started, done = time.perf_counter(), 0

    def fail(path: Path, exc: BaseException) -> None:
        failed.append(path)
        print(f"[{done}/{len(projects)}] {path.name}: FAILED: {_reason(exc)}", file=sys.stderr)

    built: list[tuple[Path, Project, Path]] = []
    for path, out in zip(projects, targets):
        try:
            built.append((path, project_from_args(args, path), out))
        except (UsageError, ShapeMorphError) as exc:  # reported, the others go on
            done += 1
            fail(path, exc)
    client, cluster = _client(args.scheduler, args.jobs)
    try:
        fits = {client.submit(_fit, project, out, pure=False): (path, out) for path, project, out in built}
        writes = {}
        running = as_completed(list(fits))
        while not running.is_empty():
            check_stop(should_stop, "interrupted")
            if not running.has_ready():
                time.sleep(POLL_S)
                continue
            future = next(running)
            if future in fits:
                path, out = fits[future]
                try:
                    n_frames = len(future.result()[2])
                except Exception as exc:  # noqa: BLE001 - reported, the others go on
                    done += 1
                    fail(path, exc)
                    continue
                write = _submit_frames(client, out, future, n_frames)
                writes[write] = path
                running.add(write)
                continue
            path, done = writes[future], done + 1
            try:
                written, reports, messages = future.result()
            except Exception as exc:  # noqa: BLE001 - reported, the others go on
                fail(path, exc)
                continue
            if not args.quiet:
                notes = "; ".join([*messages, *reports])
                line = f"[{done}/{len(projects)}] {path.name}: ok -> {written}" + (f" ({notes})" if notes else "")
                print(line, file=sys.stderr)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    if failed:
        missing = ", ".join(str(t) for p, t in zip(projects, targets) if p in failed)
        print(f"shapemorph: {len(failed)} of {len(projects)} projects failed; missing: {missing}", file=sys.stderr)
        return EXIT_ERROR
    if not args.quiet:
        print(f"wrote {len(projects)} projects in {time.perf_counter() - started:.1f} s", file=sys.stderr)
    return EXIT_OK


def _reason(exc: BaseException) -> str:
    text = str(exc).strip().splitlines()
    return text[-1] if text else type(exc).__name__


__all__ = ["CHUNK", "POLL_S", "render_on_cluster"]
