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
    from shapes_core.contours import extract_contour, is_topology_note, load_image, save_contour
    from shapes_core.svg_input import is_svg, read_svg_artwork, render_svg
    from shapes_core.topology import Artwork, extract_artwork

    not_written = f"cancelled; {args.output} was not written"
    check_not_an_input(args.output, [args.image])
    check_contour_output(args.output)
    max_pixels = limits_from_args(args).image_pixels
    smoothing = 1.0 if args.smoothing is None else args.smoothing
    warnings: list[str] = []
    art: Artwork | None
    if is_svg(args.image):
        art = read_svg_artwork(args.image, max_pixels=max_pixels)
        image = render_svg(args.image, art.image_size).astype(float) / 255.0
        xy = art.parts[0].outer
    else:
        image = load_image(args.image, max_pixels=max_pixels)
        check_stop(should_stop, not_written)
        options = dict(threshold=args.threshold, invert=args.invert, smoothing=smoothing, max_pixels=max_pixels)
        xy, info = extract_contour(image, return_info=True, **options)
        art = None if args.main_part_only else extract_artwork(image, **options)
        warnings = [w for w in info.warnings if art is None or not is_topology_note(w)]
    check_stop(should_stop, not_written)
    others = [] if art is None or args.main_part_only else _other_boundaries(art)
    save_contour(xy, args.output, image=image if args.output.suffix.lower() == ".png" else None, others=others)
    for warning in warnings:
        print(f"warning: {warning}", file=sys.stderr)
    print(f"{args.output}: outline with {len(xy)} points")
    if others:  # numbered as a project's boundary_pairs name them
        print(f"  part 0: {len(xy)} points; " + "; ".join(f"{name}: {len(b)} points" for name, b in others))
    return EXIT_OK


def _other_boundaries(art) -> list:
    """Every boundary of the artwork but the main part's outer one, named as ``boundary_pairs`` number them."""
    return [
        (f"part {part}" if hole is None else f"hole {hole} of part {part}", xy) for (part, hole), xy in art.refs()[1:]
    ]


__all__ = ["cmd_contour"]
