"""``shapemorph gui [IMAGES...] [--project FILE]`` (the default command): the desktop app.

The GUI (PySide6) is imported only here, inside the command, once a display and the system libraries of its
window are known to be there; otherwise one line says what is missing and how to run headless.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Callable

from app.cli.errors import EXIT_ERROR
from app.samples import sample_keyframe_paths


def cmd_gui(args: argparse.Namespace, should_stop: Callable[[], bool]) -> int:
    """Open the desktop app with the parsed options ``args``; returns its exit code.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.
    should_stop : callable () -> bool
        Not used: the GUI's own jobs cancel cooperatively, and signals reach its event loop
        (:mod:`app.gui.signal_route`), which quits the app.
    """
    if not display_available():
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


def display_available() -> bool:
    """Whether a window can open: Windows and macOS, a headless Qt platform, or an X11/Wayland display."""
    if sys.platform in ("win32", "darwin"):
        return True
    if os.environ.get("QT_QPA_PLATFORM", "").split(":")[0] in ("offscreen", "minimal", "vnc", "eglfs", "linuxfb"):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


__all__ = ["cmd_gui", "display_available"]
