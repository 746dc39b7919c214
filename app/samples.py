"""The sample keyframe images the project ships (``app/sample_contours/``), for the CLI and the GUI alike.

They are package data (``pyproject.toml``: ``[tool.setuptools.package-data]``), found with
:mod:`importlib.resources`, so an installed ``shapemorph`` (not only a checkout) finds them from any folder.
"""

from __future__ import annotations

from importlib.resources import files
from pathlib import Path

SAMPLE_KEYFRAMES = ("rabbit", "turtle", "bottle", "heart")


def _sample_dir() -> Path:
    # A regular install or a checkout: the package's folder on disk. (A zip import would need as_file(); no
    # installer puts shapemorph in one, and the images are read by path through OpenCV and Pillow.)
    return Path(str(files("app") / "sample_contours"))


SAMPLE_DIR = _sample_dir()


def sample_keyframe_paths() -> list[Path]:
    """The paper's four sample keyframe images (rabbit, turtle, bottle, heart) shipped with the app."""
    return [SAMPLE_DIR / f"{name}.png" for name in SAMPLE_KEYFRAMES]
