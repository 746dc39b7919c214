"""One project rendered to one output, as ``shapemorph batch`` shows it: a progress bar per step, the warnings
(mirrored keyframes, tangled frames, frames cut off at the edge) and a closing line on stderr.

The pool of :mod:`app.cli.batch_many` runs this too, in its workers, with ``quiet``.
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING

from app.cli.errors import EXIT_OK
from app.cli.progress import ProgressBar

if TYPE_CHECKING:
    from shapes_core.cancel import StopFn
    from shapes_core.limits import Limits
    from shapes_core.project import Project


def render_one(
    project: Project, output: Path, *, quiet: bool, limits: Limits, should_stop: StopFn, svg_mode: str | None = None
) -> int:
    """Render ``project`` to ``output`` (:func:`shapes_core.pipeline.render_project`); returns the exit code.

    Parameters
    ----------
    project : Project
        What to render, the command line's options applied.
    output : Path
        The file or folder to write (atomically); its extension picks the format.
    quiet : bool
        No progress bar and no closing line (the warnings are still printed).
    limits : Limits
        Resource limits.
    should_stop : callable () -> bool or None
        Polled at the pipeline's checkpoints (the run's :class:`~app.cli.interrupt.Interruption`).
    svg_mode : str, optional
        An SVG output's mode (``--svg-mode``: animated, per-frame, layered); default animated.

    Returns
    -------
    int
        0; errors are raised (:class:`~shapes_core.errors.ShapeMorphError`, ``Cancelled`` when stopped).
    """
    from shapes_core import pipeline

    bar = ProgressBar(quiet=quiet)
    report = pipeline.RenderReport()

    def warn(message: str) -> None:  # a mirror hint, right after extraction: on its own line, also with --quiet
        bar.done()
        print(f"warning: {message}", file=sys.stderr)

    started = time.perf_counter()
    try:
        result = pipeline.render_project(
            project,
            output,
            stage=bar.stage,
            progress=bar,
            should_stop=should_stop,
            report=report,
            warn=warn,
            limits=limits,
            compare_beside=(os.cpu_count() or 1) > 1,
            **({} if svg_mode is None else {"svg_mode": svg_mode}),
        )
    finally:
        bar.done()
    for message in report.segment_messages:  # the per-segment report: what folds, what the fit did, why
        print(f"segment {message}", file=sys.stderr)
    if report.crossing is not None:
        # the tangle report: a defect (frames crossing themselves) is a warning, shown also with --quiet
        if report.crossing.any():
            print(f"warning: {report.crossing_summary}", file=sys.stderr)
        elif not quiet:
            print(report.crossing_summary, file=sys.stderr)
    if report.holes_summary is not None:  # a hole drawn outside its part: a defect, like a tangle
        print(f"warning: {report.holes_summary}", file=sys.stderr)
    if report.outside_summary is not None:  # frames cut off at the frame's edge: a warning, with the fix
        print(f"warning: {report.outside_summary} (--margin)", file=sys.stderr)
    if not quiet:
        print(f"wrote {result} ({report.n_frames} frames) in {time.perf_counter() - started:.1f} s", file=sys.stderr)
    return EXIT_OK


__all__ = ["render_one"]
