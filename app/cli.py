"""The ``shapemorph`` command line: ``gui`` (default), ``batch``, ``contour``, ``figures``.

``main(argv) -> int`` so tests call it directly. One error boundary: a :class:`ShapeMorphError` prints
one line on stderr and exits 1, bad usage exits 2, Ctrl-C exits 130; a traceback appears only with
``--verbose``. SIGTERM and SIGHUP interrupt like Ctrl-C (exit 143, 129). Anything else is a bug: its
traceback is printed and the exit code is 70, so a script can tell a crash from a refused input. This module
never imports Qt: the GUI is imported lazily by the ``gui`` subcommand.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import signal
import sys
import threading
import time
import traceback
from pathlib import Path

from app.samples import SAMPLE_DIR, SAMPLE_KEYFRAMES, sample_keyframe_paths
from shapes_core import __version__
from shapes_core.errors import ShapeMorphError

#: exit codes: success, a user-facing error, bad usage, an unexpected crash (a bug: EX_SOFTWARE of sysexits.h),
#: interrupted
EXIT_OK, EXIT_ERROR, EXIT_USAGE, EXIT_CRASH, EXIT_INTERRUPTED = 0, 1, 2, 70, 130
__all__ = ["SAMPLE_DIR", "SAMPLE_KEYFRAMES", "build_parser", "main", "sample_keyframe_paths"]


class UsageError(Exception):
    """Bad command-line usage (exit code 2)."""


_CONTROL = {c: f"\\x{c:02x}" for c in (*range(0x20), 0x7F, *range(0x80, 0xA0))}


def one_line(text: str) -> str:
    """``text`` with control characters (newlines, ANSI escapes) written as ``\\xNN``: one line, nothing raw
    reaches the terminal."""
    return str(text).translate(_CONTROL)


def quoted(path) -> str:
    """A file name for a message: in quotes, with control characters escaped."""
    return f"'{one_line(os.fspath(path))}'"


# ---------------------------------------------------------------------------------------------- parsing
def _default_quality() -> int:
    from shapes_core.options import DEFAULT_VIDEO_QUALITY

    return DEFAULT_VIDEO_QUALITY


def _bounded(name):
    """An argparse type for the option ``name`` of :data:`shapes_core.options.BOUNDS` (the project file's bounds)."""
    from shapes_core.options import BOUNDS

    bound = BOUNDS[name]

    def parse(text):
        try:
            return bound.parse(text)
        except ShapeMorphError:
            raise argparse.ArgumentTypeError(f"expected {bound.describe()}, got {text!r}") from None

    parse.__name__ = name  # argparse names the type in its messages
    return parse


def _colour(allow_none, image=False):
    """An argparse type for a colour (``none``/``transparent`` too with ``allow_none``: no colour; ``image``
    with ``image``: the picture fill)."""
    from shapes_core.options import check_colour

    def parse(text):
        if allow_none and text.lower() in ("none", "transparent"):
            return "none"
        if image and text.lower() == "image":
            return "image"
        try:
            return check_colour(text, "colour")
        except ShapeMorphError:
            raise argparse.ArgumentTypeError(f"expected a colour like '#ff8800' or '#ff880080', got {text!r}") from None

    parse.__name__ = "colour"
    return parse


def _size(text):
    from shapes_core.options import BOUNDS

    parts = text.lower().split("x")
    try:
        w, h = (int(p) for p in parts)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected WIDTHxHEIGHT like 640x480, got {text!r}") from None
    width, height = BOUNDS["width"], BOUNDS["height"]
    if not (width.accepts(w) and height.accepts(h)):
        raise argparse.ArgumentTypeError(
            f"size must be between {width.low:g}x{height.low:g} and {width.high:g}x{height.high:g}, got {text!r}"
        )
    return (w, h)


def _output(text):
    """``-o`` values: a path, never empty (an empty path would write into the current folder)."""
    if not text.strip():
        raise argparse.ArgumentTypeError("the output path is empty")
    return Path(text)


def _times(text):
    from shapes_core.options import BOUNDS

    try:
        return [BOUNDS["time"].parse(t) for t in text.split(",")]
    except ShapeMorphError:
        raise argparse.ArgumentTypeError(
            f"expected comma-separated times like 0,1,2.5, each {BOUNDS['time'].describe()}, got {text!r}"
        ) from None


def _keyframe_numbers(text):
    """``--mirror`` values: 1-based keyframe numbers, one or a comma list (``2`` or ``2,4``)."""
    parts = [t.strip() for t in text.split(",")]
    try:
        numbers = [int(t) for t in parts]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected keyframe numbers like 2 or 2,4 (counted from 1), got {text!r}"
        ) from None
    if any(n < 1 for n in numbers):
        raise argparse.ArgumentTypeError(f"keyframes are numbered from 1, got {text!r}")
    return numbers


def _add_extraction_options(p, keyframes=False):
    g = p.add_argument_group("contour extraction")
    if keyframes:
        g.add_argument(
            "--mirror",
            action="append",
            type=_keyframe_numbers,
            default=None,
            metavar="K[,K...]",
            help="flip keyframe K (numbered from 1) left-right before extraction: for a keyframe "
            "that faces the other way; repeatable, or a comma list like 2,4; adds to a "
            "--project's mirrored keyframes",
        )
    g.add_argument(
        "--threshold",
        type=_bounded("threshold"),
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
        type=_bounded("smoothing"),
        default=None,
        metavar="PX",
        help="boundary smoothing in pixels, 0..50 (default 1)",
    )


def _add_morph_options(p):
    g = p.add_argument_group("morph")
    g.add_argument(
        "--samples",
        dest="n_samples",
        type=_bounded("n_samples"),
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
        "--times", type=_times, default=None, metavar="T0,T1,...", help="explicit keyframe times T0,T1,... (increasing)"
    )
    g.add_argument(
        "--max-rotation",
        dest="max_rotation",
        type=_bounded("max_rotation"),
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


def _positive(kind, what):
    """An argparse type for a limit: a positive ``kind`` (int or float)."""

    def parse(text):
        try:
            value = kind(text)
        except ValueError:
            value = None
        if value is None or not 0 < value < float("inf"):
            raise argparse.ArgumentTypeError(f"expected {what}, got {text!r}")
        return value

    parse.__name__ = what
    return parse


def _add_limit_options(p, batch=False):
    from shapes_core.limits import DEFAULT_LIMITS as d

    g = p.add_argument_group("resource limits (for power users; the defaults protect against hostile input)")
    g.add_argument(
        "--max-image-pixels",
        type=_positive(int, "a positive integer"),
        default=None,
        metavar="N",
        help=f"largest keyframe image, width x height (default {d.image_pixels:,})",
    )
    if batch:
        g.add_argument(
            "--max-keyframes",
            type=_positive(int, "a positive integer"),
            default=None,
            metavar="N",
            help=f"most keyframes (default {d.keyframes:,})",
        )
        g.add_argument(
            "--max-project-mib",
            type=_positive(float, "a positive number"),
            default=None,
            metavar="MIB",
            help=f"largest project file in MiB (default {d.project_bytes / 2**20:g})",
        )
        g.add_argument(
            "--max-export-gib",
            type=_positive(float, "a positive number"),
            default=None,
            metavar="GIB",
            help=f"most memory an export may need, in GiB (default {d.export_bytes / 2**30:g})",
        )


def _limits(args):
    """The :class:`~shapes_core.limits.Limits` the command line asks for (the defaults where not given)."""
    from dataclasses import replace

    from shapes_core.limits import DEFAULT_LIMITS

    changes = {
        "image_pixels": getattr(args, "max_image_pixels", None),
        "keyframes": getattr(args, "max_keyframes", None),
    }
    mib, gib = getattr(args, "max_project_mib", None), getattr(args, "max_export_gib", None)
    changes["project_bytes"] = None if mib is None else int(mib * 2**20)
    changes["export_bytes"] = None if gib is None else int(gib * 2**30)
    return replace(DEFAULT_LIMITS, **{k: v for k, v in changes.items() if v is not None})


def _add_output_options(p):
    g = p.add_argument_group("output")
    g.add_argument(
        "--frames",
        type=_bounded("frames"),
        default=None,
        metavar="N",
        help="number of frames, 1..100000 (default: 40 per keyframe segment, every keyframe on a frame)",
    )
    g.add_argument(
        "--fps",
        type=_bounded("fps"),
        default=None,
        metavar="F",
        help="frames per second, 0.5..240 (default 24; a GIF plays at most 50)",
    )
    g.add_argument(
        "--size",
        type=_size,
        default=None,
        metavar="WxH",
        help="frame size WxH (default: the union of the keyframe images, grown by --margin)",
    )
    g.add_argument(
        "--margin",
        type=_bounded("margin"),
        default=None,
        metavar="PX",
        help="pixels added to the frame on every side, for in-between frames that reach outside it, 0..4096 "
        "(default 0)",
    )
    g.add_argument(
        "--fill",
        type=_colour(False, image=True),
        default=None,
        metavar="COLOUR",
        help="fill colour, e.g. '#1f4e9c' (the default), or 'image': the keyframes' pictures warped and blended",
    )
    g.add_argument(
        "--outline", type=_colour(True), default=None, metavar="COLOUR", help="outline colour (default: none)"
    )
    g.add_argument(
        "--background",
        type=_colour(True),
        default=None,
        metavar="COLOUR",
        help="background colour, or 'none' for transparent",
    )
    g.add_argument(
        "--gif-loop",
        type=_bounded("gif_loop"),
        default=None,
        metavar="N",
        help="GIF loop count, 0..65535 (0 = forever, the default)",
    )
    g.add_argument("--ping-pong", action="store_true", default=None, help="play forward then backward")
    g.add_argument(
        "--quality",
        type=_bounded("quality"),
        default=None,
        metavar="Q",
        help=f"video quality (MP4, WebM), 1..100, higher is better (default {_default_quality()})",
    )


def _add_batch_parser(sub, describe_targets) -> None:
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
        type=_output,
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
        type=_positive(int, "a positive integer"),
        default=None,
        metavar="N",
        help="with several projects: how many to render at once (default: the number of cores)",
    )
    batch.add_argument(
        "--format",
        dest="out_format",
        default="gif",
        metavar="EXT",
        help="with several projects: the output format of each, by extension (default gif; 'png' for frames)",
    )
    batch.add_argument(
        "--sample-keyframes",
        dest="use_samples",
        action="store_true",
        help="use the sample keyframes (rabbit, turtle, bottle, heart)",
    )
    batch.add_argument("--quiet", action="store_true", help="no progress bar")
    _add_morph_options(batch)
    _add_output_options(batch)
    _add_extraction_options(batch, keyframes=True)
    _add_limit_options(batch, batch=True)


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
    contour.add_argument("-o", "--output", type=_output, required=True, metavar="OUT")
    _add_extraction_options(contour)
    _add_limit_options(contour)

    figures = sub.add_parser("figures", help="reproduce the seed paper's figures as PNGs")
    figures.add_argument("-o", "--output", type=_output, required=True, metavar="DIR", help="output folder")
    figures.add_argument("--only", default=None, help="comma-separated subset, e.g. fig2,fig5")
    return parser


# ---------------------------------------------------------------------------------------------- progress
class ProgressBar:
    """Progress on stderr: a redrawn bar on a terminal; otherwise (a log, a pipe) a line every ``period``
    seconds while a stage runs and one when it ends, so a long job is never silent for minutes.

    ``quiet`` silences it. :meth:`stage` starts a named stage; calling the object reports a fraction.
    """

    def __init__(self, quiet=False, stream=None, width=30, period=5.0, clock=time.monotonic):
        self.quiet = quiet
        self.stream = stream or sys.stderr
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.width = width
        self.period, self.clock = period, clock
        self.label = ""
        self._last = -1.0
        self._printed = clock()

    def stage(self, label):
        """Finish the current stage and start a new one."""
        self._finish()
        self.label = label
        self._last = -1.0
        self._printed = self.clock()
        self(0.0)

    def __call__(self, fraction):
        if self.quiet or not self.label:
            return
        fraction = min(max(float(fraction), 0.0), 1.0)
        if fraction - self._last < 0.01 and fraction < 1.0:
            return
        self._last = fraction
        if self.tty:
            filled = int(round(fraction * self.width))
            self.stream.write(f"\r{self.label:<22} [{'#' * filled}{'.' * (self.width - filled)}] {fraction:4.0%}")
            self.stream.flush()
        elif fraction < 1.0 and self.clock() - self._printed >= self.period:
            self._printed = self.clock()
            self.stream.write(f"{self.label}: {fraction:.0%}\n")
            self.stream.flush()

    def _finish(self):
        if self.quiet or not self.label:
            return
        if self.tty:
            self.stream.write("\n")
        elif self._last >= 1.0:
            self.stream.write(f"{self.label}: 100%\n")
        self.stream.flush()
        self.label = ""

    def done(self):
        """End the last stage (also after an error, so the error message starts on its own line)."""
        self._finish()


# ---------------------------------------------------------------------------------------------- commands
def cmd_contour(args) -> int:
    from shapes_core.contours import extract_contour, load_image, save_contour

    _check_not_an_input(args.output, [args.image])
    image = load_image(args.image, max_pixels=_limits(args).image_pixels)
    xy, info = extract_contour(
        image,
        threshold=args.threshold,
        invert=args.invert,
        smoothing=1.0 if args.smoothing is None else args.smoothing,
        return_info=True,
    )
    save_contour(xy, args.output, image=image if args.output.suffix.lower() == ".png" else None)
    for warning in info.warnings:
        print(f"warning: {warning}", file=sys.stderr)
    print(f"{args.output}: outline with {len(xy)} points")
    return EXIT_OK


def cmd_figures(args) -> int:
    from shapes_core.figures import make_figures

    if args.output.exists() and not args.output.is_dir():
        raise UsageError(f"{quoted(args.output)} is a file; figures are written into a folder (give a folder)")
    which = None if args.only is None else [w.strip() for w in args.only.split(",") if w.strip()]
    paths = make_figures(args.output, which=which)
    for path in paths:
        print(path)
    return EXIT_OK


def cmd_batch(args) -> int:
    from shapes_core import pipeline

    if args.project:
        projects = _expand_projects(args.project)
        if len(projects) > 1 or args.scheduler:
            from app.batch_many import render_projects

            return render_projects(args, projects)
        args.project = projects[0]
    else:
        args.project = None
    project = _project_from_args(args)
    out = project.output
    _check_output_early(args.output, out)
    _check_not_an_input(
        args.output, [k.image for k in project.keyframes] + ([args.project] if args.project is not None else [])
    )
    bar = ProgressBar(quiet=args.quiet)
    report = pipeline.RenderReport()

    def warn(message):  # a mirror hint, right after extraction: on its own line, also with --quiet
        bar.done()
        print(f"warning: {message}", file=sys.stderr)

    started = time.perf_counter()
    try:
        result = pipeline.render_project(
            project,
            args.output,
            stage=bar.stage,
            progress=bar,
            report=report,
            warn=warn,
            limits=_limits(args),
            compare_beside=(os.cpu_count() or 1) > 1,
        )
    finally:
        bar.done()
    if report.crossing is not None:
        # the tangle report: a defect (frames crossing themselves) is a warning, shown also with --quiet
        if report.crossing.any():
            print(f"warning: {report.crossing_summary}", file=sys.stderr)
        elif not args.quiet:
            print(report.crossing_summary, file=sys.stderr)
    if report.outside_summary is not None:  # frames cut off at the frame's edge: a warning, with the fix
        print(f"warning: {report.outside_summary} (--margin)", file=sys.stderr)
    if not args.quiet:
        print(f"wrote {result} ({report.n_frames} frames) in {time.perf_counter() - started:.1f} s", file=sys.stderr)
    return EXIT_OK


def _expand_projects(given: list[Path]) -> list[Path]:
    """The project files named by ``--project``: files as given, folders by their ``*.smproj`` / ``*.json``."""
    out: list[Path] = []
    for path in given:
        if path.is_dir():
            found = sorted(p for p in path.iterdir() if p.suffix.lower() in (".smproj", ".json") and p.is_file())
            if not found:
                raise UsageError(f"the folder {quoted(path)} holds no project files (*.smproj, *.json)")
            out += found
        else:
            out.append(path)
    return out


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
)


def _project_from_args(args):
    """The project ``batch`` renders: the images, the samples or ``--project``, with the options given."""
    from shapes_core.project import KeyframeEntry, Project, load_project

    limits = _limits(args)
    sources = [bool(args.images), args.project is not None, args.use_samples]
    if sum(sources) != 1:
        raise UsageError("give keyframe IMAGES, or --project FILE, or --sample-keyframes (exactly one of them)")
    if args.project is not None:
        project = load_project(args.project, limits)
    else:
        images = sample_keyframe_paths() if args.use_samples else list(args.images)
        if len(images) > limits.keyframes:
            raise UsageError(
                f"{len(images)} keyframe images given; a morph may have at most {limits.keyframes} (--max-keyframes)"
            )
        project = Project([KeyframeEntry(Path(p)) for p in images])
    _apply_extraction_options(project, args)
    _apply_settings(project, args)
    changes = {name: getattr(args, name) for name in OUTPUT_OPTION_NAMES if getattr(args, name) is not None}
    for name in ("outline", "background"):
        if changes.get(name) == "none":
            changes[name] = None
    try:
        project.output = project.output.with_(**changes)
    except ShapeMorphError as exc:
        raise UsageError(str(exc)) from None
    return project


def _apply_extraction_options(project, args) -> None:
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


def _apply_settings(project, args) -> None:
    """The morph options given on the command line, and ``--times`` (explicit timing)."""
    settings = {
        k: getattr(args, k)
        for k in ("n_samples", "elastic", "pose", "directions", "timing", "loop", "max_rotation", "detail")
        if getattr(args, k) is not None
    }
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


def _check_not_an_input(output: Path, inputs) -> None:
    """Refuse an output that is one of the inputs, or a folder that holds one (it would be overwritten)."""
    target = Path(output).resolve()
    for path in inputs:
        source = Path(path).resolve()
        if source == target:
            raise UsageError(f"the output {quoted(output)} is also an input; choose another output")
        if target in source.parents:
            raise UsageError(
                f"the output folder {quoted(output)} holds the input {quoted(path)}, whose frames "
                "would replace it; choose another output"
            )


def _check_output_early(path, out):
    """Reject a bad output format before any work is done (the option values were checked when parsed)."""
    from shapes_core.export import export_format, format_for_path

    fmt = export_format(format_for_path(path))
    if fmt.max_fps is not None and out.fps > fmt.max_fps:
        raise UsageError(
            f"{fmt.key.upper()} cannot play at {out.fps:g} fps (at most {fmt.max_fps:g}); use a lower --fps, or MP4"
        )
    if out.fill == "image" and not fmt.raster:
        raise UsageError(
            f"--fill image needs a raster format (GIF, APNG, WebP, PNG frames, MP4, WebM); {fmt.label} stores outlines"
        )


def cmd_gui(args) -> int:
    if not _display_available():
        print(
            "shapemorph: no display found (DISPLAY/WAYLAND_DISPLAY unset), so the GUI cannot open. "
            "Run headless with `shapemorph batch IMAGES... -o out.gif` (or `make demo`).",
            file=sys.stderr,
        )
        return EXIT_ERROR
    from app.display_libs import missing_xcb_packages

    missing = missing_xcb_packages()
    if missing:
        print(
            "shapemorph: the desktop app needs these system libraries for its window: "
            f"{' '.join(missing)}; install them with `sudo apt-get install {' '.join(missing)}` (or run `make run`)",
            file=sys.stderr,
        )
        return EXIT_ERROR
    from app.gui.main_window import run_gui

    images = list(args.images)
    if args.samples:
        images = sample_keyframe_paths() + images
    return run_gui(images=images, project=args.project)


def _display_available() -> bool:
    if sys.platform in ("win32", "darwin"):
        return True
    if os.environ.get("QT_QPA_PLATFORM", "").split(":")[0] in ("offscreen", "minimal", "vnc", "eglfs", "linuxfb"):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


COMMANDS = {"gui": cmd_gui, "batch": cmd_batch, "contour": cmd_contour, "figures": cmd_figures}


def main(argv=None) -> int:
    """Run the command line; returns the exit code (0 ok, 1 error, 2 usage, 70 internal error, 130 interrupted)."""
    _usable_stderr()
    parser = build_parser()
    argv = list(sys.argv[1:] if argv is None else argv)
    try:
        args = parser.parse_args(argv if argv and argv != ["--verbose"] else argv + ["gui"])
    except SystemExit as exc:  # argparse already printed the usage message
        return EXIT_OK if exc.code in (0, None) else EXIT_USAGE
    args.argv = argv  # several projects: each is rendered with the same options
    try:
        with _signals_interrupt():
            return COMMANDS[args.command](args)
    except UsageError as exc:
        print(f"shapemorph {args.command}: error: {one_line(str(exc))}", file=sys.stderr)
        return EXIT_USAGE
    except ShapeMorphError as exc:
        if args.verbose:
            traceback.print_exc()
        print(f"shapemorph: error: {one_line(str(exc))}", file=sys.stderr)
        return EXIT_ERROR
    except BrokenPipeError:  # the reader went away (`... | head -c1`): nothing left to tell it
        _silence_stdout()
        print("shapemorph: error: the output pipe was closed early", file=sys.stderr)
        return EXIT_ERROR
    except KeyboardInterrupt as exc:
        signum = getattr(exc, "signum", signal.SIGINT)
        print(f"\nshapemorph: interrupted ({signal.Signals(signum).name})", file=sys.stderr)
        return 128 + int(signum)
    except Exception:  # a bug, not the user's doing: the traceback is what a report needs
        traceback.print_exc()
        print(
            f"shapemorph: internal error (a bug in shapemorph {__version__}; please report it with the "
            "traceback above)",
            file=sys.stderr,
        )
        return EXIT_CRASH


class Interrupted(KeyboardInterrupt):
    """SIGTERM or SIGHUP, raised like Ctrl-C so that every temporary file is removed on the way out."""

    def __init__(self, signum: int):
        super().__init__(signal.Signals(signum).name)
        self.signum = signum


@contextlib.contextmanager
def _signals_interrupt():
    """While a command runs, SIGTERM and SIGHUP interrupt it as SIGINT does (exit 128 + the signal's number:
    143, 129); outside the main thread (a test's worker) nothing is changed."""
    previous = {}
    if threading.current_thread() is threading.main_thread():
        for signum in (getattr(signal, n) for n in ("SIGTERM", "SIGHUP") if hasattr(signal, n)):

            def interrupt(n, _frame):
                raise Interrupted(n)

            previous[signum] = signal.signal(signum, interrupt)
    try:
        yield
    finally:
        for signum, handler in previous.items():
            signal.signal(signum, handler)


def _usable_stderr() -> None:
    """A closed or missing stderr (``2>&-``) must not fail the work: progress and warnings then go nowhere."""
    stream = sys.stderr
    try:
        ok = stream is not None and not stream.closed
        if ok:
            stream.flush()
    except (OSError, ValueError):
        ok = False
    if not ok:
        sys.stderr = open(os.devnull, "w", encoding="utf-8")  # noqa: SIM115 - lives as long as the process


def _silence_stdout() -> None:
    """Point stdout at the null device, so that the interpreter's flush at exit does not fail again."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):
        pass


if __name__ == "__main__":
    sys.exit(main())
