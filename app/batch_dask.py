"""``shapemorph batch --scheduler``: the projects rendered on a Dask cluster (the optional ``dask`` extra).

Each project becomes a small task graph on the cluster: one task extracts and fits it
(:func:`shapes_core.pipeline.fit_project`), one task per chunk of :data:`CHUNK` frames evaluates them (the
fitted :class:`~shapes_core.morph.Morph` is shipped to the workers), and one task renders and writes the output
(:func:`shapes_core.pipeline.write_project`), atomically, on the worker that runs it: a target holds the old
file or the new one, never a partial file. A worker that dies has its tasks run again elsewhere (Dask's own
retry); a project that still fails is reported with its reason, the others are done, and the exit code is 1 if
any output is missing (the summary names them).

``--scheduler local`` starts a ``distributed.LocalCluster`` of ``--jobs`` worker processes (default one per
core); ``--scheduler tcp://host:8786`` uses a running scheduler (``dask scheduler`` and ``dask worker``).
The workers need shapemorph installed and the projects' files at the same paths.
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

#: frames evaluated by one task
CHUNK = 32


def _project(argv: list[str], path: Path):
    """The project at ``path`` with the command line's options applied (as ``batch --project`` would)."""
    from app.cli import _project_from_args, build_parser

    args = build_parser().parse_args([*argv, "--project", str(path), "-o", "unused.gif"])
    args.project = path
    return _project_from_args(args)


def _fit(argv: list[str], path: Path, out: Path):
    from shapes_core.pipeline import RenderReport, fit_project

    report = RenderReport()
    project = _project(argv, path)
    morph, times = fit_project(project, out, report=report)
    return project, morph, times, report.mirror_messages


def _frames(fitted, lo: int, hi: int):
    _, morph, times, _ = fitted
    return morph.outlines(times[lo:hi])


def _write(out: Path, fitted, *chunks):
    import numpy as np

    from shapes_core.pipeline import RenderReport, write_project

    project, morph, times, messages = fitted  # the project as the fit read it: not read and parsed again
    report = RenderReport()
    written = write_project(project, morph, times, np.concatenate(chunks), out, report=report)
    notes = [line for line in (report.crossing_summary, report.outside_summary) if line]
    return str(written), notes, messages


def _client(address: str, jobs: int | None):
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        from app.cli import UsageError

        raise UsageError("--scheduler needs Dask: pip install 'shapemorph[dask]'") from None
    if address == "local":
        cluster = LocalCluster(
            n_workers=jobs or os.cpu_count() or 1, threads_per_worker=1, processes=True, dashboard_address=None
        )
        return Client(cluster), cluster
    return Client(address, timeout="20s"), None


def _submit_frames(client, out: Path, fitted, n_frames: int):
    """The frame-chunk tasks and the write task of a fitted project; returns the write task's future."""
    chunks = [
        client.submit(_frames, fitted, lo, min(lo + CHUNK, n_frames), pure=False) for lo in range(0, n_frames, CHUNK)
    ]
    return client.submit(_write, out, fitted, *chunks, pure=False)


def render_on_cluster(args, projects: list[Path], targets: list[Path]) -> int:
    """Render ``projects`` into ``targets`` on the scheduler ``args.scheduler``; the exit code (0 all written).

    The fits are submitted at once; as each one ends, its frame chunks and its write are submitted (the fit
    decides how many frames there are).
    """
    from distributed import as_completed

    from app.batch_many import shared_options
    from app.cli import EXIT_ERROR, EXIT_OK

    argv = shared_options(list(getattr(args, "argv", [])))
    client, cluster = _client(args.scheduler, args.jobs)
    failed: list[Path] = []
    started, done = time.perf_counter(), 0

    def fail(path, exc):
        failed.append(path)
        print(f"[{done}/{len(projects)}] {path.name}: FAILED: {_reason(exc)}", file=sys.stderr)

    try:
        fits = {client.submit(_fit, argv, p, o, pure=False): (p, o) for p, o in zip(projects, targets)}
        writes = {}
        running = as_completed(list(fits))
        for future in running:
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
