"""The desktop app under SIGINT, SIGTERM and SIGHUP (issue 25's reliability paragraph, issue 22 point 7): the
signal reaches the event loop through a socket (never as an exception in a slot), the app closes its dialogs
and its window without asking, and exits 128 + the signal within a few seconds, with no traceback."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from app.gui.signal_route import SignalRoute

ROOT = Path(__file__).resolve().parents[2]
pytestmark = [pytest.mark.gui, pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")]


def test_a_signal_while_the_loop_idles_reaches_the_slot_and_raises_nothing(qtbot):
    before = signal.getsignal(signal.SIGTERM)
    route = SignalRoute()
    got: list[int] = []
    try:
        os.kill(os.getpid(), signal.SIGTERM)  # before anyone listens: kept for deliver_to
        route.deliver_to(got.append)
        qtbot.waitUntil(lambda: got == [signal.SIGTERM], timeout=3000)
        os.kill(os.getpid(), signal.SIGINT)  # later signals change nothing, and raise nothing
        qtbot.wait(100)
        assert got == [signal.SIGTERM] and route.received == signal.SIGTERM
    finally:
        route.close()
    assert signal.getsignal(signal.SIGTERM) is before
    assert signal.set_wakeup_fd(-1) == -1  # the wakeup fd was given back (none was set before)


WRAPPER = r"""
import sys
from pathlib import Path
import app.gui.main_window as main_window

shown = main_window.MainWindow.show
def show(self):
    shown(self)
    Path(sys.argv[1]).write_text("shown")
main_window.MainWindow.show = show
from app.cli import main
sys.exit(main(["gui", "--sample-keyframes"]))
"""


@pytest.mark.slow
@pytest.mark.parametrize(("signum", "after"), [(signal.SIGTERM, 0.0), (signal.SIGINT, 0.5)])
def test_the_app_quits_on_a_signal_while_it_computes(tmp_path, signum, after):
    shown = tmp_path / "shown"
    proc = subprocess.Popen(
        [sys.executable, "-c", WRAPPER, str(shown)],
        cwd=tmp_path,
        env={**os.environ, "QT_QPA_PLATFORM": "offscreen", "PYTHONPATH": str(ROOT), "HOME": str(tmp_path)},
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    deadline = time.monotonic() + 60
    while not shown.exists():
        assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
        time.sleep(0.02)
    time.sleep(after)  # the sample keyframes are being extracted and aligned meanwhile
    sent = time.monotonic()
    proc.send_signal(signum)
    try:
        out, _ = proc.communicate(timeout=15)
    finally:
        proc.kill()
    assert proc.returncode == 128 + signum, out  # exited by itself, with the code (not killed by the signal)
    assert time.monotonic() - sent < 5.0
    assert "Traceback" not in out and "Error" not in out, out
