"""The sample keyframe images the project ships (``sample_contours/``), for the CLI and the GUI alike."""

from __future__ import annotations

from pathlib import Path

SAMPLE_DIR = Path(__file__).resolve().parent.parent / "sample_contours"
SAMPLE_KEYFRAMES = ("rabbit", "turtle", "bottle", "heart")


def sample_keyframe_paths() -> list[Path]:
    """The paper's four sample keyframe images (rabbit, turtle, bottle, heart) shipped in sample_contours/."""
    return [SAMPLE_DIR / f"{name}.png" for name in SAMPLE_KEYFRAMES]
