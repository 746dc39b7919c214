"""The argument parser of ``shapemorph``: the subcommands ``gui``, ``batch``, ``contour`` and ``figures``."""

from __future__ import annotations

import argparse
from collections.abc import Callable
from pathlib import Path

from app.cli.options import add_extraction_options, add_limit_options, add_morph_options, add_output_options
from app.cli.values import output_path, positive
from shapes_core import __version__


def _add_batch_parser(sub, describe_targets: Callable[[str], str]) -> None:
    """The ``batch`` subcommand and its options."""
    batch = sub.add_parser(
        "batch",
        help="render a morph headless",
        description="Render a morph of keyframe IMAGES (or a --project) to OUT. OUT's "
        f"extension picks the format: {describe_targets(' ')}.",
    )
    batch.add_argument("images", nargs="*", type=Path, help="keyframe images, in morph order")
    batch.add_argument(
        "-o",
        "--output",
        type=output_path,
        required=True,
        metavar="OUT",
        help=f"output file or folder: {describe_targets(' ')}",
    )
    batch.add_argument(
        "--project",
        type=Path,
        action="append",
        metavar="FILE",
        help="render this project file (options below override it); repeat it, or give a folder of project "
        "files, to render several in parallel into the folder OUT (see --jobs, --format)",
    )
    batch.add_argument(
        "--scheduler",
        default=None,
        metavar="ADDRESS",
        help="render the projects on a Dask cluster: 'local' starts one of --jobs worker processes, or give a "
        "scheduler address such as tcp://host:8786 (needs the dask extra: pip install 'shapemorph[dask]')",
    )
    batch.add_argument(
        "--jobs",
        type=positive(int, "a positive integer"),
        default=None,
        metavar="N",
        help="with several projects: how many to render at once (default: the number of cores)",
    )
    batch.add_argument(
        "--format",
        dest="out_format",
        default=None,
        metavar="EXT",
        help="with several projects: the output format of each, by extension (default gif; 'png' for frames)",
    )
    batch.add_argument(
        "--svg-mode",
        choices=("animated", "per-frame", "layered"),  # shapes_core.export.registry.SVG_MODES (not imported for --help)
        default=None,
        help="an .svg output: one animated SVG (the default), a folder of one SVG a frame, or one SVG of one "
        "Inkscape layer a frame (for Inkscape, Figma, After Effects)",
    )
    batch.add_argument(
        "--sample-keyframes",
        dest="use_samples",
        action="store_true",
        help="use the sample keyframes (rabbit, turtle, bottle, heart)",
    )
    batch.add_argument("--quiet", action="store_true", help="no progress bar")
    add_morph_options(batch)
    add_output_options(batch)
    add_extraction_options(batch, keyframes=True)
    add_limit_options(batch, batch=True)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``shapemorph``."""
    parser = argparse.ArgumentParser(
        prog="shapemorph", description="Smooth C1 morphs of 2D shapes through keyframe images (elastic shape space)."
    )
    parser.add_argument("--verbose", action="store_true", help="show tracebacks of errors")
    parser.add_argument("--version", action="version", version=f"shapemorph {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")

    gui = sub.add_parser("gui", help="open the desktop app (the default command)")
    gui.add_argument("images", nargs="*", type=Path, help="keyframe images to load")
    gui.add_argument("--project", type=Path, metavar="FILE", help="project file to open")
    gui.add_argument(
        "--sample-keyframes",
        dest="samples",
        action="store_true",
        help="load the sample keyframes (rabbit, turtle, bottle, heart)",
    )

    from shapes_core.export import describe_targets  # the export format registry's list

    _add_batch_parser(sub, describe_targets)

    contour = sub.add_parser(
        "contour",
        help="show what the outline extraction sees",
        description="Extract the outline of IMAGE and write it to OUT: .svg or .json "
        "(the outline) or .png (the image with the outline drawn over it).",
    )
    contour.add_argument("image", type=Path)
    contour.add_argument("-o", "--output", type=output_path, required=True, metavar="OUT")
    add_extraction_options(contour)
    contour.add_argument(
        "--main-part-only",
        action="store_true",
        help="the largest part's outer boundary only (default: every part and hole is drawn and listed)",
    )
    add_limit_options(contour)

    figures = sub.add_parser("figures", help="reproduce the seed paper's figures as PNGs")
    figures.add_argument("-o", "--output", type=output_path, required=True, metavar="DIR", help="output folder")
    figures.add_argument("--only", default=None, help="comma-separated subset, e.g. fig2,fig5")
    return parser


__all__ = ["build_parser"]
