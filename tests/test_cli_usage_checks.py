"""Outputs the command line can refuse before any work (issue 25): bad usage, exit 2, one line, no file."""

from pathlib import Path

import pytest

from app.cli import SAMPLE_DIR, main

RABBIT, HEART = str(SAMPLE_DIR / "rabbit.png"), str(SAMPLE_DIR / "heart.png")


@pytest.mark.parametrize(
    "argv, message",
    [
        (["batch", RABBIT, HEART, "-o", "{tmp}/m.xyz"], "unsupported extension '.xyz'"),
        (["batch", RABBIT, HEART, "-o", "{tmp}/m.png"], "unsupported extension '.png'"),
        (["batch", RABBIT, HEART, "-o", HEART], "is also an input"),
        (["batch", RABBIT, HEART, "-o", "{tmp}/m.gif", "--format", "xyz"], "--format 'xyz'"),
        (["batch", RABBIT, HEART, "-o", "{tmp}/m.gif", "--format", "mp4"], "does not match -o"),
        (["contour", RABBIT, "-o", "{tmp}/c.xyz"], "cannot save an outline as '.xyz'"),
    ],
)
def test_an_output_no_format_can_take_is_bad_usage(tmp_path, capsys, argv, message):
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err and len(err.strip().splitlines()) == 1, err
    assert list(tmp_path.iterdir()) == []


def test_a_format_that_agrees_with_the_single_output_is_fine(tmp_path):
    assert main(["batch", RABBIT, HEART, "-o", str(tmp_path / "m.gif"), "--format", "gif", "--frames", "3"]) == 0
    assert (tmp_path / "m.gif").stat().st_size > 0


@pytest.mark.parametrize("command", ["batch", "contour"])
def test_an_output_that_is_a_symlink_to_an_input_is_bad_usage(tmp_path, capsys, command):
    link = tmp_path / "link.png"
    link.symlink_to(HEART)
    argv = ["batch", RABBIT, HEART, "-o", str(link)] if command == "batch" else ["contour", HEART, "-o", str(link)]
    assert main(argv) == 2
    assert "is also an input" in capsys.readouterr().err
    assert link.is_symlink() and link.resolve() == Path(HEART).resolve()
