"""Ctrl-C while the ``shapemorph`` script starts (issue 25): one line and exit code 130 at any moment, never a
KeyboardInterrupt traceback (the parser used to be built, and the command line imported, outside every
handler)."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from app.cli import SAMPLE_DIR

ROOT = Path(__file__).resolve().parent.parent
#: what the installed console script runs (pyproject.toml, [project.scripts]), after a line that says the
#: interpreter itself has started (a SIGINT during Python's own start-up is Python's, not ours)
SCRIPT = "import sys; print('started', file=sys.stderr, flush=True); from app.launch import main; sys.exit(main())"


@pytest.mark.parametrize("delay", [0.05, 0.1, 0.2, 0.35, 0.6])
def test_ctrl_c_at_any_moment_of_start_up_is_one_line_and_130(tmp_path, delay):
    args = [str(SAMPLE_DIR / "rabbit.png"), str(SAMPLE_DIR / "heart.png"), "-o", str(tmp_path / "m.gif")]
    proc = subprocess.Popen(
        [sys.executable, "-c", SCRIPT, "batch", *args, "--frames", "200"],
        cwd=tmp_path,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
    )
    assert proc.stderr.readline().strip() == "started"
    time.sleep(delay)  # from 50 ms: the script's own two-line import of app.launch is done by then
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert "Traceback" not in err and "KeyboardInterrupt" not in err, err
    assert proc.returncode == 130, (proc.returncode, err)
    assert err.strip().endswith("shapemorph: interrupted (SIGINT)"), err
    assert not (tmp_path / "m.gif").exists()
