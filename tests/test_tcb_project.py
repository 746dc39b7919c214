"""A keyframe's spline controls (tension, continuity, bias) in project files: saved and loaded exactly, absent
in old files (default 0), refused with a message naming the keyframe's field, and used by the morph built
from the project."""

from __future__ import annotations

import json

import numpy as np
import pytest

from app.cli import SAMPLE_DIR
from shapes_core.errors import ProjectFileError
from shapes_core.morph import Morph
from shapes_core.pipeline import keyframes_from_project
from shapes_core.project import KeyframeEntry, Project, load_project, save_project
from shapes_core.settings import MorphSettings

IMAGES = [SAMPLE_DIR / f"{n}.png" for n in ("rabbit", "turtle", "heart")]


def tcb_project() -> Project:
    return Project(
        [
            KeyframeEntry(IMAGES[0], bias=-0.25),
            KeyframeEntry(IMAGES[1], hold=0.5, ease=0.3, tension=0.75, continuity=-0.5, bias=0.2),
            KeyframeEntry(IMAGES[2]),
        ],
        MorphSettings(n_samples=48),
    )


def values(project: Project) -> list[tuple[float, float, float]]:
    return [(k.tension, k.continuity, k.bias) for k in project.keyframes]


def test_tension_continuity_and_bias_round_trip_through_a_project_file(tmp_path):
    path = tmp_path / "p.smproj"
    save_project(tcb_project(), path)
    data = json.loads(path.read_text())
    # written where set only: a project without them opens in a shapemorph from before them
    assert [{n: k[n] for n in ("tension", "continuity", "bias") if n in k} for k in data["keyframes"]] == [
        {"bias": -0.25},
        {"tension": 0.75, "continuity": -0.5, "bias": 0.2},
        {},
    ]
    loaded = load_project(path)
    assert values(loaded) == [(0.0, 0.0, -0.25), (0.75, -0.5, 0.2), (0.0, 0.0, 0.0)]
    assert (loaded.keyframes[1].hold, loaded.keyframes[1].ease) == (0.5, 0.3)  # the rest of the timing kept
    save_project(loaded, tmp_path / "again.smproj")
    assert (tmp_path / "again.smproj").read_text() == path.read_text()


def test_an_old_project_file_without_the_keys_loads_with_zeros(tmp_path):
    path = tmp_path / "old.smproj"
    save_project(tcb_project(), path)
    data = json.loads(path.read_text())
    for k in data["keyframes"]:
        for name in ("tension", "continuity", "bias"):
            k.pop(name, None)
    path.write_text(json.dumps(data))
    loaded = load_project(path)
    assert values(loaded) == [(0.0, 0.0, 0.0)] * 3
    assert loaded.keyframes[1].hold == 0.5


@pytest.mark.parametrize(
    "name, value, problem",
    [
        ("tension", 1.5, "must be a number in -1..1, got 1.5"),
        ("continuity", -2, "must be a number in -1..1, got -2"),
        ("bias", "0.5", 'must be a number in -1..1, got "0.5"'),
        ("tension", True, "must be a number in -1..1, got true"),
        ("bias", None, "must be a number in -1..1, got null"),
    ],
)
def test_a_bad_value_is_refused_naming_the_keyframe_and_field(tmp_path, name, value, problem):
    path = tmp_path / "bad.smproj"
    save_project(tcb_project(), path)
    data = json.loads(path.read_text())
    data["keyframes"][2][name] = value
    path.write_text(json.dumps(data))
    with pytest.raises(ProjectFileError) as info:
        load_project(path)
    assert str(info.value) == f"{path}: field 'keyframes[2].{name}' {problem}"


def test_the_morph_of_a_project_with_tension_1_rests_at_that_keyframe(tmp_path):
    """Loaded from the file, tension 1 at the middle keyframe stops the shape there; by default it moves."""
    path = tmp_path / "p.smproj"
    plain = Project([KeyframeEntry(p) for p in IMAGES], MorphSettings(n_samples=48))
    save_project(plain, tmp_path / "plain.smproj")
    plain.keyframes[1].tension = 1.0
    save_project(plain, path)
    ts = np.array([0.5, 1.0, 1.5])
    default = Morph(keyframes_from_project(load_project(tmp_path / "plain.smproj")), plain.settings).speed(ts)
    kfs = keyframes_from_project(load_project(path))
    assert [k.tension for k in kfs] == [0.0, 1.0, 0.0]
    tense = Morph(kfs, plain.settings).speed(ts)
    assert default[1] > 0.2 * default[0]  # by default the shape passes keyframe 2 moving
    assert tense[1] < 1e-3 * default[1]  # at rest there
    assert tense[0] > 0.5 * default[0] and tense[2] > 0.5 * default[2]  # and still moving between
