"""``shapemorph batch``: render a morph headless, of keyframe images, the sample keyframes or a project file.

With several projects (``--project`` repeated, or a folder of them) or a ``--scheduler``, each is rendered
into the folder OUT, named after its project file, with the extension of ``--format``: in a pool of local
processes (:mod:`app.cli.batch_many`) or on a Dask cluster (:mod:`app.cli.batch_dask`). Here, in the parent,
the options are checked once and each project is built from its file and the options
(:func:`~app.cli.project_args.project_from_args`); the workers only call the pipeline.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from pathlib import Path

from app.cli.checks import check_not_an_input, check_output_early, check_writable_path
from app.cli.errors import UsageError, quoted
from app.cli.project_args import limits_from_args, project_from_args
from app.cli.render_one import render_one


def cmd_batch(args: argparse.Namespace, should_stop: Callable[[], bool]) -> int:
    """Run ``batch`` with the parsed options ``args``; returns the exit code.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.
    should_stop : callable () -> bool
        The run's interruption, polled at every checkpoint of the work.
    """
    project_file = None
    if args.project:
        projects = expand_projects(args.project)
        if len(projects) > 1 or args.scheduler:
            return render_several(args, projects, should_stop)
        project_file = projects[0]
    project = project_from_args(args, project_file)
    check_not_an_input(
        args.output, [k.image for k in project.keyframes] + ([project_file] if project_file is not None else [])
    )
    svg_mode = getattr(args, "svg_mode", None)
    check_output_early(args.output, project.output, svg_mode)
    if args.out_format is not None:  # with one output -o's extension decides: --format may only agree with it
        check_format_agrees(args.out_format, args.output)
    limits = limits_from_args(args)
    if svg_mode is None:
        return render_one(project, args.output, quiet=args.quiet, limits=limits, should_stop=should_stop)
    return render_one(project, args.output, quiet=args.quiet, limits=limits, should_stop=should_stop, svg_mode=svg_mode)


def expand_projects(given: list[Path]) -> list[Path]:
    """The project files named by ``--project``: files as given, folders by their ``*.smproj`` / ``*.json``.

    Raises
    ------
    UsageError
        A folder that holds no project file.
    """
    out: list[Path] = []
    for path in given:
        if _is_folder(path):
            found = sorted(p for p in path.iterdir() if p.suffix.lower() in (".smproj", ".json") and p.is_file())
            if not found:
                raise UsageError(f"the folder {quoted(path)} holds no project files (*.smproj, *.json)")
            out += found
        else:
            out.append(path)
    return out


def _is_folder(path: Path) -> bool:
    """Whether ``path`` is a folder; False for a name too long or a symlink loop (reading it says so)."""
    try:
        return path.is_dir()
    except OSError:
        return False


def _probe(ext: str) -> Path:
    """A path whose format is the one ``--format ext`` names (a folder for PNG frames)."""
    return Path("x") if ext in ("png", "") else Path(f"x.{ext}")


def output_targets_ext(out_format: str) -> str:
    """``--format``'s extension (``png`` or ``''`` for PNG frames), checked: :class:`UsageError` naming it
    where it selects no format."""
    from shapes_core.export import export_format, format_for_path

    ext = str(out_format).lower().lstrip(".")
    try:
        export_format(format_for_path(_probe(ext)))
    except Exception as exc:  # noqa: BLE001 - the registry's message is the one to show
        raise UsageError(f"--format {quoted(ext)}: {exc}") from None
    return ext


def check_format_agrees(out_format: str, output: str | Path) -> None:
    """``--format`` with a single output: :class:`UsageError` where it names no format or not ``output``'s."""
    from shapes_core.export import format_for_path

    ext = output_targets_ext(out_format)
    asked = format_for_path(_probe(ext))
    if asked != format_for_path(output):
        raise UsageError(
            f"--format {quoted(ext)} does not match -o {quoted(output)}; with one output, its extension picks the "
            "format (--format is for several projects written into a folder)"
        )


def output_targets(out_dir: Path, projects: list[Path], out_format: str) -> list[Path]:
    """Where each of several projects is written: ``OUT/<project name>.<ext>`` (a folder for PNG frames).

    Raises
    ------
    UsageError
        OUT is not a folder, ``--format`` names no format, or two projects have the same name.
    """
    check_writable_path(out_dir)
    if out_dir.suffix or (out_dir.exists() and not out_dir.is_dir()):
        raise UsageError(
            f"with several projects, -o must be a folder (they are written into it), got {quoted(out_dir)}"
        )
    ext = output_targets_ext(out_format)
    stems = [p.stem for p in projects]
    if len(set(stems)) != len(stems):
        raise UsageError("several projects have the same name; their outputs would overwrite each other")
    return [out_dir / p.stem if ext in ("png", "") else out_dir / f"{p.stem}.{ext}" for p in projects]


def render_several(args: argparse.Namespace, projects: list[Path], should_stop: Callable[[], bool]) -> int:
    """Render ``projects`` into the folder ``args.output``, in a local pool or on ``args.scheduler``.

    Returns
    -------
    int
        0 when every project was written, 1 otherwise (the summary names the failed ones).
    """
    out_dir = Path(args.output)
    targets = output_targets(out_dir, projects, args.out_format or "gif")
    out_dir.mkdir(parents=True, exist_ok=True)
    if getattr(args, "scheduler", None):
        from app.cli.batch_dask import render_on_cluster

        return render_on_cluster(args, projects, targets, should_stop)
    from app.cli.batch_many import render_in_pool

    return render_in_pool(args, projects, targets, should_stop)


__all__ = ["cmd_batch", "expand_projects", "output_targets", "render_several"]
