"""Which system libraries Qt's X11 platform plugin (xcb) needs and this machine lacks (no Qt import).

A minimal Debian/Ubuntu lacks a few of them; Qt then aborts with its raw plugin error. ``shapemorph gui`` asks
:func:`missing_xcb_packages` first and names the packages to install in one line instead. The list is the one
``tools/ensure-qt-display-libs.sh`` (run by ``make run``) installs.
"""

from __future__ import annotations

import ctypes
import os
import sys

#: shared library -> the Debian package that provides it
XCB_LIBRARIES = {
    "libxcb-cursor.so.0": "libxcb-cursor0",
    "libxcb-icccm.so.4": "libxcb-icccm4",
    "libxcb-keysyms.so.1": "libxcb-keysyms1",
    "libxcb-image.so.0": "libxcb-image0",
    "libxcb-render-util.so.0": "libxcb-render-util0",
    "libxcb-xinerama.so.0": "libxcb-xinerama0",
    "libxcb-xkb.so.1": "libxcb-xkb1",
    "libxkbcommon-x11.so.0": "libxkbcommon-x11-0",
    "libxcb-shape.so.0": "libxcb-shape0",
    "libxcb-randr.so.0": "libxcb-randr0",
    "libEGL.so.1": "libegl1",
    "libGL.so.1": "libgl1",
    "libfontconfig.so.1": "libfontconfig1",
}


def _loadable(name: str) -> bool:
    try:
        ctypes.CDLL(name)
    except OSError:
        return False
    return True


def uses_xcb() -> bool:
    """True where Qt will open its window through X11 (Linux, and no other platform plugin asked for)."""
    if not sys.platform.startswith("linux"):
        return False
    platform = os.environ.get("QT_QPA_PLATFORM", "").split(":")[0]
    return platform in ("", "xcb") and bool(os.environ.get("DISPLAY"))


def missing_xcb_packages(loadable=_loadable) -> list[str]:
    """The Debian packages of the X11 libraries Qt needs that cannot be loaded here (empty off X11)."""
    if not uses_xcb():
        return []
    return [package for library, package in XCB_LIBRARIES.items() if not loadable(library)]
