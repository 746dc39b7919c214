"""Frames stream end to end: the peak memory of an export does not grow with its frame count.

Each export runs in a fresh process (``shapemorph batch`` of two sample keyframes, small frames so that the
frame count is what matters) that reports its own peak RSS. Before the frames streamed, every frame's outline
(about 1,300 points with the keyframes' detail) was computed before the first frame was written, and the GIF
encoder kept every frame: 5,000 frames then took hundreds of MB more than 50.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent

#: the export in a fresh process; prints its peak RSS in KiB (Linux ru_maxrss)
SCRIPT = """
import resource, sys
from app.cli import main
code = main(sys.argv[1:])
print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
sys.exit(code)
"""

TARGETS = {"png": "frames", "gif": "m.gif", "mp4": "m.mp4"}


def _start(tmp_path: Path, key: str, n_frames: int) -> subprocess.Popen:
    from app.samples import SAMPLE_DIR

    out = tmp_path / f"{n_frames}" / TARGETS[key]
    images = [str(SAMPLE_DIR / "rabbit.png"), str(SAMPLE_DIR / "heart.png")]
    argv = ["batch", *images, "-o", str(out), "--frames", str(n_frames), "--size", "64x48", "--samples", "40"]
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    command = [sys.executable, "-c", SCRIPT, *argv, "--no-elastic", "--quiet"]
    return subprocess.Popen(command, cwd=tmp_path, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


@pytest.mark.slow
def test_peak_memory_is_flat_from_50_to_5000_frames(tmp_path):
    """PNG folder, GIF and MP4: the peak RSS of 5,000 frames is within 10 % + 30 MB of that of 50 frames
    (two exports at a time; about 15 s on 2 cores)."""
    runs = [(key, n) for key in TARGETS for n in (50, 5000)]
    peaks: dict[tuple[str, int], float] = {}
    for pair in (runs[i : i + 2] for i in range(0, len(runs), 2)):
        started = {run: _start(tmp_path, *run) for run in pair}
        for run, process in started.items():
            out, err = process.communicate(timeout=300)
            assert process.returncode == 0, err
            peaks[run] = int(out.split()[-1]) / 1024
    for key in TARGETS:
        few, many = peaks[key, 50], peaks[key, 5000]
        assert many <= 1.1 * few + 30, f"{key}: {few:.0f} MB for 50 frames, {many:.0f} MB for 5,000"
    assert len(list((tmp_path / "5000" / "frames").iterdir())) == 5000
