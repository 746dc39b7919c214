"""Shared fixtures. Qt tests run offscreen (the Makefile also sets QT_QPA_PLATFORM)."""

import os

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
os.environ.setdefault("MPLBACKEND", "Agg")
