"""What the ``batch`` options ask for: the project to render (keyframe images, the sample keyframes or a project
file, with the options given applied over it) and the resource limits.

An option that was not given (None) leaves the project's value alone; one that was given replaces it. A value
the project refuses is bad usage (:class:`~app.cli.errors.UsageError`).
"""

from __future__ import annotations

import argparse
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING

from app.cli.errors import UsageError
from app.samples import sample_keyframe_paths
from shapes_core.errors import ShapeMorphError

if TYPE_CHECKING:
    from shapes_core.limits import Limits
    from shapes_core.project import Project

#: the ``batch`` options that set a project's output options (OutputOptions fields of the same names)
OUTPUT_OPTION_NAMES = (
    "frames",
    "fps",
    "size",
    "margin",
    "fill",
    "outline",
    "background",
    "gif_loop",
    "ping_pong",
    "quality",
    "fill_rule",
)

#: the ``batch`` options that set a project's morph settings (MorphSettings fields of the same names)
SETTING_OPTION_NAMES = (
    "n_samples",
    "elastic",
    "pose",
    "directions",
    "timing",
    "loop",
    "max_rotation",
    "detail",
    "main_part_only",
)

#: the ``batch`` options that set every keyframe's spline controls (KeyframeEntry fields of the same names)
KEYFRAME_OPTION_NAMES = ("tension", "continuity", "bias")


def limits_from_args(args: argparse.Namespace) -> Limits:
    """The :class:`~shapes_core.limits.Limits` the command line asks for (the defaults where not given).

    Parameters
    ----------
    args : argparse.Namespace
        Parsed options; a command without some of the ``--max-...`` options keeps their defaults.
    """
    from shapes_core.limits import DEFAULT_LIMITS

    changes = {
        "image_pixels": getattr(args, "max_image_pixels", None),
        "keyframes": getattr(args, "max_keyframes", None),
    }
    mib, gib = getattr(args, "max_project_mib", None), getattr(args, "max_export_gib", None)
    changes["project_bytes"] = None if mib is None else int(mib * 2**20)
    changes["export_bytes"] = None if gib is None else int(gib * 2**30)
    return replace(DEFAULT_LIMITS, **{k: v for k, v in changes.items() if v is not None})


def project_from_args(args: argparse.Namespace, project_file: Path | None = None) -> Project:
    """The project ``batch`` renders: the images, the samples or ``project_file``, with the options given.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed ``batch`` options.
    project_file : Path, optional
        The project file to start from (one of ``--project``); exactly one of it, keyframe IMAGES and
        ``--sample-keyframes`` must be given.

    Returns
    -------
    Project
        A new project (the file is read, not changed).

    Raises
    ------
    UsageError
        Not exactly one source, too many keyframes, or an option value the project refuses.
    ProjectFileError
        The project file cannot be read.
    """
    from shapes_core.project import KeyframeEntry, Project, load_project

    limits = limits_from_args(args)
    sources = [bool(args.images), project_file is not None, args.use_samples]
    if sum(sources) != 1:
        raise UsageError("give keyframe IMAGES, or --project FILE, or --sample-keyframes (exactly one of them)")
    if project_file is not None:
        project = load_project(project_file, limits)
    else:
        images = sample_keyframe_paths() if args.use_samples else list(args.images)
        if len(images) > limits.keyframes:
            raise UsageError(
                f"{len(images)} keyframe images given; a morph may have at most {limits.keyframes} (--max-keyframes)"
            )
        project = Project([KeyframeEntry(Path(p)) for p in images])
    _apply_extraction_options(project, args)
    _apply_settings(project, args)
    _apply_keyframe_options(project, args)
    changes = {name: getattr(args, name) for name in OUTPUT_OPTION_NAMES if getattr(args, name) is not None}
    for name in ("outline", "background"):
        if changes.get(name) == "none":
            changes[name] = None
    try:
        project.output = project.output.with_(**changes)
    except ShapeMorphError as exc:
        raise UsageError(str(exc)) from None
    return project


def _apply_extraction_options(project: Project, args: argparse.Namespace) -> None:
    """``--threshold``/``--invert``/``--smoothing`` for every keyframe, ``--mirror K`` for keyframe K."""
    ex_overrides = {k: getattr(args, k) for k in ("threshold", "invert", "smoothing") if getattr(args, k) is not None}
    if ex_overrides:
        for k in project.keyframes:
            k.extraction = k.extraction.with_(**ex_overrides)
    if args.mirror:
        count = len(project.keyframes)
        numbers = sorted({n for group in args.mirror for n in group})
        outside = [n for n in numbers if n > count]
        if outside:
            raise UsageError(
                f"--mirror {outside[0]}: there is no keyframe {outside[0]}, the {count} keyframes "
                f"are numbered 1..{count}"
            )
        for n in numbers:
            k = project.keyframes[n - 1]
            k.extraction = k.extraction.with_(mirror=True)


def _apply_keyframe_options(project: Project, args: argparse.Namespace) -> None:
    """``--tension``/``--continuity``/``--bias`` for every keyframe, each checked against its bound."""
    from shapes_core.options import BOUNDS

    for name in KEYFRAME_OPTION_NAMES:
        value = getattr(args, name, None)
        if value is None:
            continue
        try:
            value = BOUNDS[name].check(value, f"--{name}")
        except ShapeMorphError as exc:
            raise UsageError(str(exc)) from None
        for k in project.keyframes:
            setattr(k, name, value)


def _apply_settings(project: Project, args: argparse.Namespace) -> None:
    """The morph options given on the command line, and ``--times`` (explicit timing)."""
    settings = {k: getattr(args, k) for k in SETTING_OPTION_NAMES if getattr(args, k) is not None}
    if args.times is not None:
        if len(args.times) != len(project.keyframes):
            raise UsageError(f"--times has {len(args.times)} values for {len(project.keyframes)} keyframes")
        for k, t in zip(project.keyframes, args.times):
            k.time = t
        settings["timing"] = "explicit"
    try:
        project.settings = project.settings.with_(**settings)
    except ShapeMorphError as exc:
        raise UsageError(str(exc)) from None


__all__ = [
    "KEYFRAME_OPTION_NAMES",
    "OUTPUT_OPTION_NAMES",
    "SETTING_OPTION_NAMES",
    "limits_from_args",
    "project_from_args",
]
