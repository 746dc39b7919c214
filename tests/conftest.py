"""Shared fixtures. Qt tests run offscreen (the Makefile also sets QT_QPA_PLATFORM)."""

import os

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
os.environ.setdefault("MPLBACKEND", "Agg")

import signal  # noqa: E402

# A test suite started in the background by a non-interactive shell (`make test &`) inherits SIGINT ignored,
# and so would every program the tests start: the tests of what SIGINT does would then see nothing happen.
# Restore Python's own handler (a child started from here gets the default action, not "ignored").
if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)
