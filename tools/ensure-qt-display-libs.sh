#!/usr/bin/env bash
# Qt's X11 platform plugin (xcb) needs a few system libraries that a minimal Debian/Ubuntu lacks.
# `make run` calls this before opening the window: on a display it installs what is missing (as root, with
# apt-get), or says which command to run. Nothing happens without a display (the GUI then explains itself).
set -u
[ -n "${DISPLAY:-}" ] || exit 0
libs="libxcb-cursor.so.0:libxcb-cursor0 libxcb-icccm.so.4:libxcb-icccm4 libxcb-keysyms.so.1:libxcb-keysyms1
libxcb-image.so.0:libxcb-image0 libxcb-render-util.so.0:libxcb-render-util0 libxcb-xinerama.so.0:libxcb-xinerama0
libxcb-xkb.so.1:libxcb-xkb1 libxkbcommon-x11.so.0:libxkbcommon-x11-0 libxcb-shape.so.0:libxcb-shape0
libxcb-randr.so.0:libxcb-randr0 libEGL.so.1:libegl1 libGL.so.1:libgl1 libfontconfig.so.1:libfontconfig1"
missing=""
for entry in $libs; do
  lib=${entry%%:*}; pkg=${entry#*:}
  ldconfig -p 2>/dev/null | grep -q "$lib" || missing="$missing $pkg"
done
[ -z "$missing" ] && exit 0
if command -v apt-get >/dev/null 2>&1 && [ "$(id -u)" = 0 ]; then
  echo "Installing the system libraries Qt needs for a window:$missing"
  apt-get update -qq && apt-get install -y -qq --no-install-recommends $missing
elif command -v apt-get >/dev/null 2>&1; then
  echo "Qt needs these system libraries for a window; install them with:"
  echo "  sudo apt-get install$missing"
  exit 1
else
  echo "warning: Qt may need these system libraries for a window:$missing" >&2
fi
