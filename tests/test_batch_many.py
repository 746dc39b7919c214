"""``shapemorph batch`` over several projects at once: in parallel, one line per project, a failing one reported
while the others are done, the exit code says so."""

from __future__ import annotations

import numpy as np

from app.cli import SAMPLE_DIR, main
from shapes_core.project import KeyframeEntry, OutputOptions, Project, save_project

RABBIT, HEART, TURTLE = (SAMPLE_DIR / f"{n}.png" for n in ("rabbit", "heart", "turtle"))


def projects(folder, missing=False):
    folder.mkdir()
    paths = []
    for name, images in (("one", [RABBIT, HEART]), ("two", [TURTLE, RABBIT]), ("three", [HEART, TURTLE])):
        if missing and name == "two":
            images = [TURTLE, folder / "gone.png"]
        p = folder / f"{name}.smproj"
        save_project(Project([KeyframeEntry(i) for i in images], output=OutputOptions(frames=4)), p)
        paths.append(p)
    return paths


def test_several_projects_render_in_parallel_into_one_folder(tmp_path, capsys):
    paths = projects(tmp_path / "p")
    out = tmp_path / "out"
    argv = ["batch", *[a for p in paths for a in ("--project", str(p))], "-o", str(out), "--format", "npz"]
    assert main([*argv, "--jobs", "2", "--samples", "48"]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["one.npz", "three.npz", "two.npz"]
    err = capsys.readouterr().err
    assert err.count(": ok (") == 3 and "wrote 3 projects" in err
    assert np.load(out / "one.npz")["outlines"].shape[0] == 4
    # the same frames as rendering the project on its own, with the same options
    single = tmp_path / "single.npz"
    assert main(["batch", "--project", str(paths[0]), "-o", str(single), "--samples", "48", "--quiet"]) == 0
    np.testing.assert_array_equal(np.load(single)["outlines"], np.load(out / "one.npz")["outlines"])


def test_a_failing_project_is_reported_and_the_others_are_done(tmp_path, capsys):
    projects(tmp_path / "p", missing=True)
    out = tmp_path / "out"
    assert main(["batch", "--project", str(tmp_path / "p"), "-o", str(out), "--format", "npz", "--samples", "48"]) == 1
    err = capsys.readouterr().err
    assert "two.smproj: FAILED" in err and "gone.png" in err
    assert "1 of 3 projects failed: two.smproj" in err
    assert sorted(p.name for p in out.iterdir()) == ["one.npz", "three.npz"]  # no partial file for two


def test_several_projects_need_a_folder_output(tmp_path, capsys):
    paths = projects(tmp_path / "p")
    assert main(["batch", "--project", str(paths[0]), "--project", str(paths[1]), "-o", str(tmp_path / "x.gif")]) == 2
    assert "-o must be a folder" in capsys.readouterr().err
