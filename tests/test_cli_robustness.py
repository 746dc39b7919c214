"""The command line never overwrites its inputs, never writes into the current folder by accident, and keeps
every message one line, whatever the streams and file names (issue 12 cases)."""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from app.cli import SAMPLE_DIR, main, one_line, quoted

ROOT = Path(__file__).resolve().parent.parent
RABBIT, HEART = SAMPLE_DIR / "rabbit.png", SAMPLE_DIR / "heart.png"


def digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


@pytest.fixture
def images(tmp_path):
    a, b = tmp_path / "a.png", tmp_path / "b.png"
    shutil.copy(RABBIT, a)
    shutil.copy(HEART, b)
    return a, b


def test_contour_refuses_to_overwrite_its_input(images, capsys):
    a, _ = images
    before = digest(a)
    assert main(["contour", str(a), "-o", str(a)]) == 2
    assert "is also an input" in capsys.readouterr().err
    assert digest(a) == before


def test_batch_refuses_an_output_that_is_an_input(images, tmp_path, capsys):
    a, b = images
    gif = tmp_path / "in.gif"
    shutil.copy(a, gif)  # a GIF keyframe, and the same file as the output
    before = digest(gif)
    assert main(["batch", str(gif), str(b), "-o", str(gif), "--frames", "3"]) == 2
    assert "is also an input" in capsys.readouterr().err
    assert digest(gif) == before


def test_batch_refuses_an_output_folder_that_holds_an_input(tmp_path, capsys):
    d = tmp_path / "d"
    d.mkdir()
    frames = [d / "frame-0001.png", d / "frame-0002.png"]
    for f, src in zip(frames, (RABBIT, HEART)):
        shutil.copy(src, f)
    before = [digest(f) for f in frames]
    assert main(["batch", *map(str, frames), "-o", str(d), "--frames", "3"]) == 2
    assert "holds the input" in capsys.readouterr().err
    assert [digest(f) for f in frames] == before and sorted(p.name for p in d.iterdir()) == [f.name for f in frames]


def test_batch_refuses_to_overwrite_its_project_file(images, tmp_path, capsys):
    from shapes_core.project import KeyframeEntry, Project, save_project

    p = tmp_path / "p.json"
    save_project(Project([KeyframeEntry(x) for x in images]), p)
    before = digest(p)
    assert main(["batch", "--project", str(p), "-o", str(p)]) == 2
    assert "is also an input" in capsys.readouterr().err
    assert digest(p) == before


def test_an_empty_output_path_is_refused_and_nothing_is_written(images, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    before = sorted(os.listdir(tmp_path))
    assert main(["batch", *map(str, images), "-o", "", "--frames", "2"]) == 2
    assert "output path is empty" in capsys.readouterr().err
    assert sorted(os.listdir(tmp_path)) == before


def test_control_characters_in_a_file_name_stay_escaped_on_one_line(tmp_path, capsys):
    bad = tmp_path / "evil\n\x1b[31mname.png"
    bad.write_bytes(b"not an image")
    assert main(["contour", str(bad), "-o", str(tmp_path / "x.json")]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "\x1b" not in err and "\\x0a" in err, err
    assert one_line("a\nb") == "a\\x0ab" and quoted(Path("x\ty")) == "'x\\x09y'"


def _run(args, **kw):
    return subprocess.run([sys.executable, "-m", "app.cli", *args], cwd=ROOT, capture_output=False, **kw)


def test_a_closed_stdout_pipe_is_one_line_not_a_traceback(tmp_path):
    read, write = os.pipe()
    os.close(read)  # the reader has gone, as with `| head -c1`
    try:
        done = subprocess.run(
            [sys.executable, "-m", "app.cli", "contour", str(RABBIT), "-o", str(tmp_path / "x.json")],
            cwd=ROOT,
            stdout=write,
            stderr=subprocess.PIPE,
            text=True,
            timeout=120,
        )
    finally:
        os.close(write)
    assert done.returncode == 1, done.stderr
    assert "Traceback" not in done.stderr and "pipe was closed" in done.stderr
    assert (tmp_path / "x.json").exists()  # the work itself was done


def test_batch_with_stderr_closed_still_renders(tmp_path):
    out = tmp_path / "m.npz"
    cmd = f"{sys.executable} -m app.cli batch {RABBIT} {HEART} -o {out} --frames 3 2>&-"
    done = subprocess.run(["bash", "-c", cmd], cwd=ROOT, timeout=300)
    assert done.returncode == 0 and out.exists()


def test_figures_into_an_existing_file_is_one_line(tmp_path, capsys):
    f = tmp_path / "taken"
    f.write_text("mine")
    assert main(["figures", "-o", str(f), "--only", "fig2"]) == 2
    assert "is a file" in capsys.readouterr().err and f.read_text() == "mine"


def test_progress_in_a_log_is_a_line_every_few_seconds():
    import io

    from app.cli.progress import ProgressBar

    now = [0.0]
    log = io.StringIO()
    bar = ProgressBar(stream=log, period=5.0, clock=lambda: now[0])
    bar.stage("computing frames")
    for k in range(1, 100):
        now[0] = k * 0.5  # 0.5 s per percent: 49.5 s in all
        bar(k / 100)
    bar(1.0)
    bar.done()
    lines = log.getvalue().splitlines()
    assert lines[-1] == "computing frames: 100%"
    assert 8 <= len(lines) - 1 <= 10 and all(line.startswith("computing frames: ") for line in lines)
    quiet = io.StringIO()
    bar = ProgressBar(quiet=True, stream=quiet, clock=lambda: now[0])
    bar.stage("x")
    now[0] += 100
    bar(0.5)
    assert quiet.getvalue() == ""


@pytest.mark.parametrize(
    ("extra", "code", "message"),
    [
        (["--fps", "0.001"], 2, "--fps: expected a number in 0.5..240"),
        (["--fps", "1e-300"], 2, "--fps: expected a number in 0.5..240"),
        (["--gif-loop", "65537"], 2, "--gif-loop: expected an integer in 0..65535"),
        (["--gif-loop", "1e20"], 2, "--gif-loop: expected an integer in 0..65535"),
        (["--frames", "1e9"], 2, "--frames: expected an integer in 1..100000"),
        (["--threshold", "0"], 2, "--threshold: expected a number strictly between 0 and 1"),
        (["--smoothing", "nan"], 2, "--smoothing: expected a number in 0..50"),
        (["--smoothing", "-1"], 2, "--smoothing: expected a number in 0..50"),
        (["--fill", "red"], 2, "--fill: expected a colour"),
    ],
)
def test_values_the_core_would_refuse_are_bad_usage_in_one_line(images, tmp_path, capsys, extra, code, message):
    a, b = images
    assert main(["batch", str(a), str(b), "-o", str(tmp_path / "m.gif"), *extra]) == code
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err and not (tmp_path / "m.gif").exists()


@pytest.mark.parametrize("time_text", ["1" + "0" * 400, "1e400", "-1e400"])
def test_a_project_time_beyond_any_float_is_one_line(images, tmp_path, capsys, time_text):
    p = tmp_path / "p.json"
    entries = ", ".join(f'{{"image": "{x}", "time": {t}}}' for x, t in zip(images, (time_text, "1")))
    p.write_text(
        f'{{"format": "shapemorph-project", "version": 1, "keyframes": [{entries}], '
        f'"settings": {{"timing": "explicit"}}}}'
    )
    assert main(["batch", "--project", str(p), "-o", str(tmp_path / "m.npz")]) == 1
    err = capsys.readouterr().err
    assert "keyframes[0].time' must be a number in -1000000..1000000" in err and len(err.splitlines()) == 1


def test_gui_without_the_x11_libraries_names_the_packages_in_one_line(monkeypatch, capsys):
    from app import display_libs

    monkeypatch.setattr(display_libs, "uses_xcb", lambda: True)
    monkeypatch.setattr(display_libs, "_loadable", lambda name: name != "libxcb-cursor.so.0")
    monkeypatch.setenv("DISPLAY", ":0")
    monkeypatch.delenv("QT_QPA_PLATFORM", raising=False)
    assert display_libs.missing_xcb_packages(display_libs._loadable) == ["libxcb-cursor0"]
    monkeypatch.setattr(display_libs, "missing_xcb_packages", lambda: ["libxcb-cursor0"])
    assert main(["gui"]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "sudo apt-get install libxcb-cursor0" in err


def test_the_x11_check_stays_quiet_where_qt_uses_another_platform(monkeypatch):
    from app import display_libs

    monkeypatch.setenv("QT_QPA_PLATFORM", "offscreen")
    assert display_libs.missing_xcb_packages(lambda name: False) == []
