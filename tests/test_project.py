"""Project files: round trip, relative paths, and a clear error naming the field for every kind of damage."""

import json
from pathlib import Path

import pytest

from shapes_core.errors import InvalidInputError, ProjectFileError
from shapes_core.project import ExtractionOptions, KeyframeEntry, OutputOptions, Project, load_project, save_project
from shapes_core.settings import MorphSettings


def sample_project(folder: Path) -> Project:
    return Project(
        keyframes=[
            KeyframeEntry(folder / "a.png", 0.0),
            KeyframeEntry(folder / "imgs" / "b.png", 1.5, ExtractionOptions(0.4, True, 2.0)),
        ],
        settings=MorphSettings(
            n_samples=120, elastic=False, pose="normalize", directions="free", timing="explicit", loop=False
        ),
        output=OutputOptions(
            frames=30,
            fps=12.5,
            size=(320, 240),
            fill="#ff0000",
            outline="#000000",
            background=None,
            gif_loop=3,
            ping_pong=True,
        ),
    )


def test_round_trip_is_exact_and_paths_are_relative(tmp_path):
    project = sample_project(tmp_path)
    path = tmp_path / "morph.smproj.json"
    save_project(project, path)
    data = json.loads(path.read_text())
    assert data["format"] == "shapemorph-project" and data["version"] == 1
    assert data["keyframes"][1]["image"] == "imgs/b.png"
    loaded = load_project(path)
    assert loaded.settings == project.settings
    assert loaded.output == project.output
    assert [k.image.resolve() for k in loaded.keyframes] == [k.image.resolve() for k in project.keyframes]
    assert [k.time for k in loaded.keyframes] == [0.0, 1.5]
    assert loaded.keyframes[1].extraction == ExtractionOptions(0.4, True, 2.0)


def test_a_moved_project_folder_still_finds_its_images(tmp_path):
    save_project(sample_project(tmp_path / "p"), (tmp_path / "p").mkdir() or tmp_path / "p" / "x.json")
    (tmp_path / "p").rename(tmp_path / "q")
    loaded = load_project(tmp_path / "q" / "x.json")
    assert loaded.keyframes[0].image.resolve() == (tmp_path / "q" / "a.png").resolve()


def write(tmp_path, data):
    path = tmp_path / "bad.json"
    path.write_text(data if isinstance(data, str) else json.dumps(data))
    return path


def good():
    return json.loads(sample_project(Path("/x")).to_json())


@pytest.mark.parametrize(
    "mutate, field",
    [
        (lambda d: d.update(format="other"), "format"),
        (lambda d: d.update(version="1"), "version"),
        (lambda d: d.update(version=99), "version"),
        (lambda d: d.update(keyframes="a.png"), "keyframes"),
        (lambda d: d["keyframes"][0].update(image=3), r"keyframes\[0\].image"),
        (lambda d: d["keyframes"][1].update(time="soon"), r"keyframes\[1\].time"),
        (lambda d: d["keyframes"][0].update(colour="red"), r"keyframes\[0\].colour"),
        (lambda d: d["keyframes"][0]["extraction"].update(threshold=128), r"keyframes\[0\].extraction.threshold"),
        (lambda d: d["keyframes"][0]["extraction"].update(invert="yes"), r"keyframes\[0\].extraction.invert"),
        (lambda d: d["keyframes"][1]["extraction"].update(mirror="yes"), r"keyframes\[1\].extraction.mirror"),
        (lambda d: d["keyframes"][0]["extraction"].update(mirror=1), r"keyframes\[0\].extraction.mirror"),
        (lambda d: d["keyframes"][0]["extraction"].update(mirror=None), r"keyframes\[0\].extraction.mirror"),
        (lambda d: d["settings"].update(n_samples=5), "settings.*n_samples"),
        (lambda d: d["settings"].update(pose="sideways"), "settings.*pose"),
        (lambda d: d["settings"].update(speed=2), "settings.*speed"),
        (lambda d: d["output"].update(frames=0), "output.frames"),
        (lambda d: d["output"].update(fps=-1), "output.fps"),
        (lambda d: d["output"].update(size=[0, 10]), "output.size"),
        (lambda d: d["output"].update(fill=None), "output.fill"),
        (lambda d: d["output"].update(gif_loop=-2), "output.gif_loop"),
        (lambda d: d["keyframes"][0].update(time=None), r"keyframes\[0\].time"),  # explicit timing needs it
    ],
)
def test_every_bad_field_is_named(tmp_path, mutate, field):
    data = good()
    mutate(data)
    with pytest.raises(ProjectFileError, match=field):
        load_project(write(tmp_path, data))


def test_not_json_missing_and_wrong_top_level(tmp_path):
    with pytest.raises(ProjectFileError, match="not valid JSON.*line 1"):
        load_project(write(tmp_path, "{not json"))
    with pytest.raises(ProjectFileError, match="not found"):
        load_project(tmp_path / "nope.json")
    with pytest.raises(ProjectFileError, match="JSON object"):
        load_project(write(tmp_path, "[1, 2]"))
    (tmp_path / "bin.json").write_bytes(b"\xff\xfe\x00garbage")
    with pytest.raises(ProjectFileError, match="cannot read"):
        load_project(tmp_path / "bin.json")


def test_failed_save_keeps_the_old_file(tmp_path, monkeypatch):
    path = tmp_path / "p.json"
    save_project(sample_project(tmp_path), path)
    before = path.read_text()

    def boom(*a, **k):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr("os.replace", boom)
    project = sample_project(tmp_path)
    project.output = project.output.with_(frames=99)
    with pytest.raises(ProjectFileError, match="No space left"):
        save_project(project, path)
    monkeypatch.undo()
    assert path.read_text() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["p.json"]


def test_settings_validation_names_the_setting():
    with pytest.raises(InvalidInputError, match="n_samples"):
        MorphSettings(n_samples=10)
    with pytest.raises(InvalidInputError, match="directions"):
        MorphSettings(directions="best")
    with pytest.raises(InvalidInputError, match="loop"):
        MorphSettings(loop="yes")
    assert MorphSettings().with_(elastic=False).elastic is False


def test_mirror_option_round_trips_and_old_files_load_without_it(tmp_path):
    project = sample_project(tmp_path)
    project.keyframes[1].extraction = project.keyframes[1].extraction.with_(mirror=True)
    path = tmp_path / "m.json"
    save_project(project, path)
    data = json.loads(path.read_text())
    assert [k["extraction"]["mirror"] for k in data["keyframes"]] == [False, True]
    assert [k.extraction.mirror for k in load_project(path).keyframes] == [False, True]
    for k in data["keyframes"]:  # a file written before the option existed
        del k["extraction"]["mirror"]
    loaded = load_project(write(tmp_path, data))
    assert [k.extraction.mirror for k in loaded.keyframes] == [False, False]
    assert loaded.keyframes[1].extraction == ExtractionOptions(0.4, True, 2.0)


def test_a_non_boolean_mirror_says_what_it_must_be(tmp_path):
    data = good()
    data["keyframes"][0]["extraction"]["mirror"] = "true"
    with pytest.raises(ProjectFileError) as info:
        load_project(write(tmp_path, data))
    assert "'keyframes[0].extraction.mirror' must be true or false, got \"true\"" in str(info.value)
