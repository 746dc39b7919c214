"""Paths a hostile user gives (issue 25): symlink loops and names too long are clear errors (exit 1, one line,
before any work), and a name the file system takes is written however long it is."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

from app.cli import SAMPLE_DIR, main
from shapes_core.atomic import atomic_dir, atomic_file, name_max, remove_stale_temporaries, temp_name
from shapes_core.errors import ExportError
from shapes_core.export import export
from shapes_core.sample_shapes import SAMPLE_SHAPES

RABBIT, HEART = str(SAMPLE_DIR / "rabbit.png"), str(SAMPLE_DIR / "heart.png")
pytestmark = pytest.mark.skipif(not hasattr(os, "symlink") or sys.platform == "win32", reason="POSIX paths")


@pytest.fixture()
def loops(tmp_path):
    (tmp_path / "self").symlink_to("self")
    (tmp_path / "a").symlink_to("b")
    (tmp_path / "b").symlink_to("a")
    return tmp_path


def one_error_line(capsys) -> str:
    err = capsys.readouterr().err
    assert "Traceback" not in err and "internal error" not in err, err
    lines = [line for line in err.strip().splitlines() if line.startswith("shapemorph")]
    assert len(lines) == 1, err
    return lines[0]


@pytest.mark.parametrize(
    "output",
    ["self", "self/m.gif", "a/m.gif", "a/frames", "self/deeper/m.mp4"],
)
def test_an_output_through_a_symlink_loop_is_a_clear_error_before_any_work(loops, capsys, output):
    target = loops / output
    assert main(["batch", RABBIT, HEART, "-o", str(target), "--frames", "3"]) == 1
    line = one_error_line(capsys)
    assert f"cannot write {target}" in line and "is a symlink loop" in line
    assert sorted(p.name for p in loops.iterdir()) == ["a", "b", "self"]  # nothing written, links untouched
    assert (loops / "self").is_symlink() and os.readlink(loops / "self") == "self"


def test_a_contour_output_through_a_symlink_loop_is_a_clear_error(loops, capsys):
    assert main(["contour", RABBIT, "-o", str(loops / "a" / "c.svg")]) == 1
    assert "is a symlink loop" in one_error_line(capsys)


@pytest.mark.parametrize("where", ["self", "a"])
def test_an_input_that_is_a_symlink_loop_cannot_be_read(loops, capsys, where):
    assert main(["batch", str(loops / where), HEART, "-o", str(loops / "m.gif"), "--frames", "3"]) == 1
    line = one_error_line(capsys)
    assert "keyframe 1" in line and "cannot read" in line and "symbolic links" in line
    assert main(["batch", "--project", str(loops / where), "-o", str(loops / "m.gif")]) == 1
    assert "symbolic links" in one_error_line(capsys)
    assert not (loops / "m.gif").exists()


@pytest.mark.parametrize("output", ["self", "self.gif", "a/m.gif", "a/frames"])
def test_the_library_refuses_to_write_through_a_symlink_loop(loops, output):
    if output == "self.gif":
        (loops / "self.gif").symlink_to("self.gif")
    outlines = np.stack([SAMPLE_SHAPES["heart"](64) * 20 + 50] * 3)
    with pytest.raises(ExportError, match="is a symlink loop"):
        export(loops / output, outlines, size=(100, 100))
    assert os.readlink(loops / "self") == "self" and not (loops / "m.gif").exists()


@pytest.mark.parametrize("output", ["{long}.gif", "{long}", "{long}/m.gif"])
def test_a_name_longer_than_the_file_system_takes_is_a_clear_error(tmp_path, capsys, output):
    long = "x" * (name_max(tmp_path) + 1)
    target = tmp_path / output.format(long=long)
    assert main(["batch", RABBIT, HEART, "-o", str(target), "--frames", "3"]) == 1
    line = one_error_line(capsys)
    assert "bytes long; this file system takes at most" in line
    assert list(tmp_path.iterdir()) == []


def test_a_project_or_image_name_too_long_is_a_clear_error(tmp_path, capsys):
    long = "y" * (name_max(tmp_path) + 5)
    assert main(["batch", "--project", str(tmp_path / long), "-o", str(tmp_path / "m.gif")]) == 1
    assert "File name too long" in one_error_line(capsys)
    assert main(["batch", RABBIT, str(tmp_path / f"{long}.png"), "-o", str(tmp_path / "m.gif")]) == 1
    assert "File name too long" in one_error_line(capsys)


@pytest.mark.parametrize("suffix", [".gif", ".svg", ""])
def test_the_longest_name_the_file_system_takes_is_written(tmp_path, capsys, suffix):
    target = tmp_path / ("z" * (name_max(tmp_path) - len(suffix)) + suffix)
    assert main(["batch", RABBIT, HEART, "-o", str(target), "--frames", "3", "--quiet"]) == 0, capsys.readouterr()
    assert target.exists() and [p.name for p in tmp_path.iterdir()] == [target.name]


def test_a_long_name_s_temporaries_are_short_enough_and_its_own(tmp_path):
    limit = name_max(tmp_path)
    first, second = (tmp_path / ("w" * (limit - 5) + tail) for tail in ("1.gif", "2.gif"))
    names = {temp_name(first, ".gif").name, temp_name(first, ".old").name, temp_name(second, ".gif").name}
    assert all(len(os.fsencode(n)) <= limit for n in names)
    assert len({n.split(".")[1] for n in names}) == 2  # the two targets' temporaries are told apart
    # a dead writer's temporary of the long name is recognised and removed, the other target's is not
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    pid = int(dead.stdout)
    stale_first = tmp_path / temp_name(first, ".gif").name.replace(f".{os.getpid()}-", f".{pid}-")
    stale_second = tmp_path / temp_name(second, ".gif").name.replace(f".{os.getpid()}-", f".{pid}-")
    stale_first.write_bytes(b"x")
    stale_second.write_bytes(b"x")
    assert remove_stale_temporaries(first) == [stale_first] and stale_second.exists()
    with atomic_file(first) as tmp:
        tmp.write_bytes(b"new")
    with atomic_dir(tmp_path / ("v" * limit)) as folder:
        (folder / "frame-0001.png").write_bytes(b"new")
    assert first.read_bytes() == b"new" and (tmp_path / ("v" * limit) / "frame-0001.png").exists()


def test_a_multibyte_name_is_cut_between_characters(tmp_path):
    limit = name_max(tmp_path)
    target = tmp_path / ("é" * (limit // 2 - 2) + ".gif")  # 2 bytes a character: at the limit
    name = temp_name(target, ".gif").name
    assert len(os.fsencode(name)) <= limit
    name.encode("utf-8")  # whole characters only: no surrogate escapes
