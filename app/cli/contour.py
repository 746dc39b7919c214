"""``shapemorph contour IMAGE -o OUT``: show what the outline extraction sees (SVG or JSON of the outline, or
a PNG of the image with the outline drawn over it)."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable

from app.cli.checks import check_contour_output, check_not_an_input
from app.cli.errors import EXIT_OK
from app.cli.project_args import limits_from_args
from shapes_core.cancel import check_stop


def cmd_contour(args: argparse.Namespace, should_stop: Callable[[], bool]) -> int:
    """Run ``contour`` with the parsed options ``args``; returns the exit code.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.
    should_stop : callable () -> bool
        The run's interruption, checked after each step (reading, extracting) and before the output is written.
    """
    from shapes_core.contours import extract_contour, load_image, save_contour

    not_written = f"cancelled; {args.output} was not written"
    check_not_an_input(args.output, [args.image])
    check_contour_output(args.output)
    max_pixels = limits_from_args(args).image_pixels
    image = load_image(args.image, max_pixels=max_pixels)
    check_stop(should_stop, not_written)
    xy, info = extract_contour(
        image,
        max_pixels=max_pixels,
        threshold=args.threshold,
        invert=args.invert,
        smoothing=1.0 if args.smoothing is None else args.smoothing,
        return_info=True,
    )
    check_stop(should_stop, not_written)
    save_contour(xy, args.output, image=image if args.output.suffix.lower() == ".png" else None)
    for warning in info.warnings:
        print(f"warning: {warning}", file=sys.stderr)
    print(f"{args.output}: outline with {len(xy)} points")
    return EXIT_OK


__all__ = ["cmd_contour"]
