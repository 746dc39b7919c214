"""``shapemorph batch`` over several projects: rendered in parallel on the local cores, each into the folder OUT
(or on a Dask cluster with ``--scheduler``: :mod:`app.batch_dask`).

Every project runs as its own ``shapemorph batch --project P -o OUT/<name><ext>`` with the other options of the
command line, in a process pool (``--jobs N``, default one per core). A line reports each project as it ends;
a project that fails is reported with its reason and the others are still done; the exit code is 0 when all
succeeded and 1 otherwise (the summary names the failed ones). Each output is written atomically by the
process that renders it, so an interrupted run leaves no partial file at any target.
"""

from __future__ import annotations

import contextlib
import io
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

#: options of the whole run that each project's own command line must not repeat (they take a value)
_RUN_OPTIONS = ("--project", "-o", "--output", "--jobs", "--format", "--scheduler")


def shared_options(argv: list[str]) -> list[str]:
    """The run's command line less the options of the run itself (projects, output, jobs, format, scheduler)."""
    kept, skip = [], False
    for arg in argv:
        if skip:
            skip = False
            continue
        name = arg.split("=", 1)[0]
        if name in _RUN_OPTIONS:
            skip = "=" not in arg
            continue
        kept.append(arg)
    return kept


def _project_argv(argv: list[str], project: Path, output: Path) -> list[str]:
    """The command line of one project: the run's options, less those of the run itself."""
    return [*shared_options(argv), "--project", str(project), "-o", str(output), "--quiet"]


def _render_one(argv: list[str]) -> tuple[int, str, float]:
    """Run one project's ``batch`` in this (worker) process: its exit code, what it printed on stderr, seconds."""
    from app.cli import main

    started = time.perf_counter()
    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        code = main(argv)
    return code, err.getvalue().strip(), time.perf_counter() - started


def _target(out_dir: Path, project: Path, ext: str) -> Path:
    return out_dir / project.stem if ext in ("png", "") else out_dir / f"{project.stem}.{ext}"


def render_projects(args, projects: list[Path]) -> int:
    """Render ``projects`` in parallel into the folder ``args.output``; returns the exit code (0 all ok, 1 not)."""
    from app.cli import EXIT_ERROR, EXIT_OK, UsageError, quoted
    from shapes_core.export import export_format, format_for_path

    out_dir = Path(args.output)
    if out_dir.suffix or (out_dir.exists() and not out_dir.is_dir()):
        raise UsageError(
            f"with several projects, -o must be a folder (they are written into it), got {quoted(out_dir)}"
        )
    ext = str(args.out_format).lower().lstrip(".")
    try:
        export_format(format_for_path(Path("x") if ext in ("png", "") else Path(f"x.{ext}")))
    except Exception as exc:  # noqa: BLE001 - the registry's message is the one to show
        raise UsageError(f"--format {quoted(ext)}: {exc}") from None
    stems = [p.stem for p in projects]
    if len(set(stems)) != len(stems):
        raise UsageError("several projects have the same name; their outputs would overwrite each other")
    out_dir.mkdir(parents=True, exist_ok=True)
    if getattr(args, "scheduler", None):
        from app.batch_dask import render_on_cluster

        return render_on_cluster(args, projects, [_target(out_dir, p, ext) for p in projects])
    jobs = min(len(projects), args.jobs or os.cpu_count() or 1)
    argv = list(getattr(args, "argv", []))
    failed: list[tuple[Path, str]] = []
    with ProcessPoolExecutor(max_workers=jobs) as pool:
        futures = {pool.submit(_render_one, _project_argv(argv, p, _target(out_dir, p, ext))): p for p in projects}
        for done, future in enumerate(as_completed(futures), 1):
            project = futures[future]
            try:
                code, err, seconds = future.result()
            except Exception as exc:  # noqa: BLE001 - a worker that died: reported, the others go on
                code, err, seconds = EXIT_ERROR, f"the worker failed: {exc}", 0.0
            status = "ok" if code == EXIT_OK else "FAILED"
            line = f"[{done}/{len(projects)}] {project.name}: {status} ({seconds:.1f} s)"
            if code != EXIT_OK:
                failed.append((project, err.splitlines()[-1] if err else f"exit code {code}"))
                line += f": {failed[-1][1]}"
            if not args.quiet or code != EXIT_OK:
                print(line, file=sys.stderr)
    if failed:
        names = ", ".join(p.name for p, _ in failed)
        print(f"shapemorph: {len(failed)} of {len(projects)} projects failed: {names}", file=sys.stderr)
        return EXIT_ERROR
    if not args.quiet:
        print(f"wrote {len(projects)} projects into {out_dir}", file=sys.stderr)
    return EXIT_OK
