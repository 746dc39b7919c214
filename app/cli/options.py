"""The option groups of the command line, shared by the subcommands that take them: contour extraction,
morph, output and resource limits.

Every option defaults to None ("not given"), so that a value given on the command line overrides a project
file's and one not given leaves it alone (:mod:`app.cli.project_args`).
"""

from __future__ import annotations

import argparse

from app.cli.values import bounded, colour, frame_size, keyframe_numbers, keyframe_times, positive


def _default_quality() -> int:
    from shapes_core.options import DEFAULT_VIDEO_QUALITY

    return DEFAULT_VIDEO_QUALITY


def add_extraction_options(p: argparse.ArgumentParser, keyframes: bool = False) -> None:
    """The ``contour extraction`` group: ``--threshold``, ``--invert``, ``--smoothing``; ``--mirror`` too with
    ``keyframes`` (a command that takes several keyframes)."""
    g = p.add_argument_group("contour extraction")
    if keyframes:
        g.add_argument(
            "--mirror",
            action="append",
            type=keyframe_numbers,
            default=None,
            metavar="K[,K...]",
            help="flip keyframe K (numbered from 1) left-right before extraction: for a keyframe "
            "that faces the other way; repeatable, or a comma list like 2,4; adds to a "
            "--project's mirrored keyframes",
        )
    g.add_argument(
        "--threshold",
        type=bounded("threshold"),
        default=None,
        metavar="T",
        help="manual threshold strictly between 0 and 1 (default: Otsu)",
    )
    g.add_argument(
        "--invert",
        action="store_true",
        default=None,
        help="the object is lighter than the background (default: decided automatically)",
    )
    g.add_argument(
        "--smoothing",
        type=bounded("smoothing"),
        default=None,
        metavar="PX",
        help="boundary smoothing in pixels, 0..50 (default 1)",
    )


def add_morph_options(p: argparse.ArgumentParser) -> None:
    """The ``morph`` group: samples, detail, elastic, pose, directions, timing, times, turn limit, loop, and
    the keyframes' spline controls (tension, continuity, bias)."""
    g = p.add_argument_group("morph")
    g.add_argument(
        "--samples",
        dest="n_samples",
        type=bounded("n_samples"),
        default=None,
        metavar="N",
        help="points per outline (32..2000, default 200)",
    )
    g.add_argument(
        "--no-detail",
        dest="detail",
        action="store_false",
        default=None,
        help="frames of exactly --samples points (default: every keyframe's outline at full detail)",
    )
    g.add_argument(
        "--no-elastic",
        dest="elastic",
        action="store_false",
        default=None,
        help="align by rotation and start point only (no elastic reparametrisation)",
    )
    g.add_argument(
        "--pose",
        choices=("keep", "normalize"),
        default=None,
        help="keep each keyframe where it was (default) or centre and normalise every frame",
    )
    g.add_argument(
        "--directions",
        choices=("bisector", "free"),
        default=None,
        help="velocity directions: the paper's bisector rule (default) or optimal",
    )
    g.add_argument(
        "--timing",
        choices=("uniform", "distance"),
        default=None,
        help="keyframe times 0,1,2,... (default) or spaced by shape distance; see --times",
    )
    g.add_argument(
        "--times",
        type=keyframe_times,
        default=None,
        metavar="T0,T1,...",
        help="explicit keyframe times T0,T1,... (increasing)",
    )
    g.add_argument(
        "--max-rotation",
        dest="max_rotation",
        type=bounded("max_rotation"),
        default=None,
        metavar="DEG",
        help="largest turn between consecutive keyframes, 1..180 degrees (default 45; 180: any, the best shape match)",
    )
    g.add_argument(
        "--loop",
        action="store_true",
        default=None,
        help="closed loop back to the first keyframe, smooth across the wrap",
    )
    g.add_argument(
        "--main-part-only",
        action="store_true",
        default=None,
        help="morph only each keyframe's largest part, its holes filled (default: every part and hole)",
    )
    _add_spline_options(g)


#: ``--tension``, ``--continuity``, ``--bias``: metavar and what each does at a keyframe
_SPLINE_OPTIONS = (
    (
        "tension",
        "T",
        "> 0 tightens the path there (1: it stops at each keyframe), < 0 loosens it (up to twice the velocity)",
    ),
    (
        "continuity",
        "C",
        "!= 0 makes the velocities into and out of a keyframe differ (-1: a corner), giving up the smooth (C1) "
        "path there",
    ),
    ("bias", "B", "> 0 leans the path on the way into a keyframe, < 0 on the way out"),
)


def _add_spline_options(g) -> None:
    """``--tension``, ``--continuity``, ``--bias``: every keyframe's spline controls (Kochanek–Bartels)."""
    for name, metavar, effect in _SPLINE_OPTIONS:
        g.add_argument(
            f"--{name}",
            type=bounded(name),
            default=None,
            metavar=metavar,
            help=f"spline {name} at every keyframe, -1..1 (default: the project's, else 0): {effect}",
        )


def add_limit_options(p: argparse.ArgumentParser, batch: bool = False) -> None:
    """The ``resource limits`` group: image pixels; with ``batch`` also keyframes, project and export size."""
    from shapes_core.limits import DEFAULT_LIMITS as d

    g = p.add_argument_group("resource limits (for power users; the defaults protect against hostile input)")
    g.add_argument(
        "--max-image-pixels",
        type=positive(int, "a positive integer"),
        default=None,
        metavar="N",
        help=f"largest keyframe image, width x height (default {d.image_pixels:,})",
    )
    if batch:
        g.add_argument(
            "--max-keyframes",
            type=positive(int, "a positive integer"),
            default=None,
            metavar="N",
            help=f"most keyframes (default {d.keyframes:,})",
        )
        g.add_argument(
            "--max-project-mib",
            type=positive(float, "a positive number"),
            default=None,
            metavar="MIB",
            help=f"largest project file in MiB (default {d.project_bytes / 2**20:g})",
        )
        g.add_argument(
            "--max-export-gib",
            type=positive(float, "a positive number"),
            default=None,
            metavar="GIB",
            help=f"most memory an export may need, in GiB (default {d.export_bytes / 2**30:g})",
        )


def add_output_options(p: argparse.ArgumentParser) -> None:
    """The ``output`` group: frames, fps, size, margin, colours, GIF loop, ping-pong, video quality."""
    g = p.add_argument_group("output")
    g.add_argument(
        "--frames",
        type=bounded("frames"),
        default=None,
        metavar="N",
        help="number of frames, 1..100000 (default: 40 per keyframe segment, every keyframe on a frame)",
    )
    g.add_argument(
        "--fps",
        type=bounded("fps"),
        default=None,
        metavar="F",
        help="frames per second, 0.5..240 (default 24; a GIF plays at most 50)",
    )
    g.add_argument(
        "--size",
        type=frame_size,
        default=None,
        metavar="WxH",
        help="frame size WxH (default: the union of the keyframe images, grown by --margin)",
    )
    g.add_argument(
        "--margin",
        type=bounded("margin"),
        default=None,
        metavar="PX",
        help="pixels added to the frame on every side, for in-between frames that reach outside it, 0..4096 "
        "(default 0)",
    )
    g.add_argument(
        "--fill",
        type=colour(False, image=True),
        default=None,
        metavar="COLOUR",
        help="fill colour, e.g. '#1f4e9c' (the default), or 'image': the keyframes' pictures warped and blended",
    )
    g.add_argument(
        "--outline", type=colour(True), default=None, metavar="COLOUR", help="outline colour (default: none)"
    )
    g.add_argument(
        "--background",
        type=colour(True),
        default=None,
        metavar="COLOUR",
        help="background colour, or 'none' for transparent",
    )
    g.add_argument(
        "--gif-loop",
        type=bounded("gif_loop"),
        default=None,
        metavar="N",
        help="GIF loop count, 0..65535 (0 = forever, the default)",
    )
    g.add_argument("--ping-pong", action="store_true", default=None, help="play forward then backward")
    g.add_argument(
        "--fill-rule",
        choices=("non-zero", "even-odd"),  # shapes_core.render.style.FILL_RULES (not imported for --help)
        default=None,
        help="how parts and holes fill: non-zero (the default) or even-odd (overlapping parts cancel)",
    )
    g.add_argument(
        "--quality",
        type=bounded("quality"),
        default=None,
        metavar="Q",
        help=f"video quality (MP4, WebM), 1..100, higher is better (default {_default_quality()})",
    )


__all__ = ["add_extraction_options", "add_limit_options", "add_morph_options", "add_output_options"]
