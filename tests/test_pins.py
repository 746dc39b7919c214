"""Correspondence pins: the matching passes through every pinned pair, crossing pins are refused, and a pinned
project round-trips and renders the same frames from the command line as from the library."""

import json

import numpy as np
import pytest

from app.cli import main, sample_keyframe_paths
from shapes_core.errors import ProjectFileError
from shapes_core.export import load_outlines
from shapes_core.morph import Keyframe, Morph
from shapes_core.pipeline import keyframes_from_project
from shapes_core.polygon import nearest_fractions, polygon_length, sample_closed
from shapes_core.project import KeyframeEntry, Project, load_project, save_project
from shapes_core.sample_shapes import fish, rabbit
from shapes_core.settings import MorphSettings
from shapes_core.shape_space import PinError, align_chain, pin_order_problem
from shapes_core.shape_space.srv import prepare_outline

N = 120


def outlines():
    return prepare_outline(rabbit()), prepare_outline(fish())


def pins_at(pa, pb, fa, fb):
    return np.stack([sample_closed(pa, np.asarray(fa)), sample_closed(pb, np.asarray(fb))], axis=1)


def check_honoured(chain, pins, i=0):
    """Each pin: A's nearest sample is within a sample spacing of A's point, and it matches B's point exactly."""
    spacing_a = polygon_length(chain.curves[i]) / N
    for a, b in pins:
        gaps = np.linalg.norm(chain.curves[i] - a, axis=1)
        j = int(np.argmin(gaps))
        assert gaps[j] <= spacing_a
        nearest_b = sample_closed(chain.outlines[i + 1], nearest_fractions(chain.outlines[i + 1], b[None])[0])[0]
        assert np.linalg.norm(chain.curves[i + 1][j] - nearest_b) < 1e-9 * polygon_length(chain.curves[i + 1])


@pytest.mark.parametrize("elastic", [True, False])
def test_every_pinned_pair_is_honoured(elastic):
    pa, pb = outlines()
    pins = pins_at(pa, pb, [0.05, 0.4, 0.7], [0.55, 0.8, 0.1])
    chain = align_chain([pa, pb], N, elastic=elastic, pins=[pins])
    check_honoured(chain, pins)
    # the warp between pins is increasing and covers B once
    u = chain.params[1]
    assert np.all(np.diff(u) > 0) and u[-1] - u[0] < 1.0


def test_pins_steer_the_matching_where_the_free_matching_goes_elsewhere():
    pa, pb = outlines()
    free = align_chain([pa, pb], N)
    # the free matching sends A's sample 0 somewhere; pin it half a turn further round B
    target = (free.params[1][0] + 0.5) % 1.0
    pins = pins_at(pa, pb, [free.params[0][0]], [target])
    pinned = align_chain([pa, pb], N, pins=[pins])
    assert abs(((pinned.params[1][0] - target) + 0.5) % 1.0 - 0.5) < 1e-9
    assert abs(((free.params[1][0] - target) + 0.5) % 1.0 - 0.5) > 0.3
    check_honoured(pinned, pins)


def test_pins_that_agree_with_the_free_matching_keep_its_quality():
    pa, pb = outlines()
    free = align_chain([pa, pb], N)
    picks = [0, N // 3, 2 * N // 3]
    pins = np.stack([free.curves[0][picks], free.curves[1][picks]], axis=1)
    pinned = align_chain([pa, pb], N, pins=[pins])
    check_honoured(pinned, pins)
    assert pinned.values[1] > free.values[1] - 0.01


def test_the_elastic_matching_between_pins_beats_the_uniform_one():
    pa, pb = outlines()
    pins = pins_at(pa, pb, [0.0, 0.5], [0.2, 0.6])
    elastic = align_chain([pa, pb], N, elastic=True, pins=[pins])
    uniform = align_chain([pa, pb], N, elastic=False, pins=[pins])
    assert elastic.values[1] > uniform.values[1] + 0.05


def test_an_identical_outline_pinned_to_itself_with_a_shift_follows_the_pin():
    pa, _ = outlines()
    pins = pins_at(pa, pa, [0.0], [0.25])
    chain = align_chain([pa, pa], N, elastic=False, pins=[pins])
    assert abs(chain.params[1][0] - 0.25) < 1e-9
    np.testing.assert_allclose(np.diff(chain.params[1]), 1.0 / N, atol=1e-9)  # one arc: uniform


def test_crossing_pins_are_refused_with_a_message_naming_them():
    pa, pb = outlines()
    pins = pins_at(pa, pb, [0.1, 0.4, 0.7], [0.1, 0.7, 0.4])
    with pytest.raises(PinError, match="between keyframes 1 and 2: pins 2 and 3 cross"):
        align_chain([pa, pb], N, pins=[pins])
    assert pin_order_problem([0.1, 0.4, 0.7], [0.9, 0.2, 0.5]) is None  # cyclic order kept (wraps round B)
    assert "cross" in pin_order_problem([0.1, 0.4, 0.7], [0.9, 0.5, 0.2])


def test_pins_on_one_sample_or_one_point_are_refused():
    pa, pb = outlines()
    with pytest.raises(PinError, match="same one of the 120 samples"):
        align_chain([pa, pb], N, pins=[pins_at(pa, pb, [0.3, 0.3 + 0.1 / N], [0.1, 0.5])])
    with pytest.raises(PinError, match="same point of keyframe B"):
        align_chain([pa, pb], N, pins=[pins_at(pa, pb, [0.1, 0.5], [0.3, 0.3])])
    with pytest.raises(PinError, match="pairs of points"):
        align_chain([pa, pb], N, pins=[np.zeros((2, 3))])


def test_a_pinned_morph_shows_the_pinned_points_matched_at_the_keyframes():
    pa, pb = outlines()
    pins = pins_at(pa, pb, [0.05, 0.45], [0.6, 0.95])
    settings = MorphSettings(n_samples=N, detail=False)
    morph = Morph([Keyframe(pa, pins=pins), Keyframe(pb)], settings)
    check_honoured(morph.chain, pins)
    first, last = morph.outlines([morph.t_start, morph.t_end])
    j = int(np.argmin(np.linalg.norm(first - pins[0, 0], axis=1)))
    nearest_b = sample_closed(pb, nearest_fractions(pb, pins[:1, 1])[0])[0]
    assert np.linalg.norm(last[j] - nearest_b) < 1e-6 * polygon_length(pb)


@pytest.mark.parametrize("loop", [False, True])
def test_pins_on_the_last_keyframe_are_refused(loop):
    pa, pb = outlines()
    with pytest.raises(PinError, match="keyframe 2 has correspondence pins"):
        Morph([Keyframe(pa), Keyframe(pb, pins=pins_at(pb, pa, [0.1], [0.2]))], MorphSettings(n_samples=N, loop=loop))


# ---------------------------------------------------------------------------------------------- project and CLI
def pinned_project(folder):
    paths = sample_keyframe_paths()[:3]
    settings = MorphSettings(n_samples=64, detail=False)
    kfs = keyframes_from_project(Project([KeyframeEntry(p) for p in paths], settings))
    pa, pb = prepare_outline(kfs[0].outline), prepare_outline(kfs[1].outline)
    pins = pins_at(pa, pb, [0.1, 0.45, 0.75], [0.5, 0.75, 0.95]).tolist()
    project = Project([KeyframeEntry(paths[0], pins=pins)] + [KeyframeEntry(p) for p in paths[1:]], settings)
    path = folder / "pinned.json"
    save_project(project, path)
    return project, path


def test_a_pinned_project_round_trips(tmp_path):
    project, path = pinned_project(tmp_path)
    again = load_project(path)
    assert again.keyframes[0].pins == project.keyframes[0].pins
    assert again.keyframes[1].pins == ()
    data = json.loads(path.read_text())
    assert len(data["keyframes"][0]["pins"]) == 3 and "pins" not in data["keyframes"][1]


@pytest.mark.parametrize(
    "pins, problem",
    [
        ("here", "list of pin pairs"),
        ([[1, 2]], "list of pin pairs"),
        ([[[1, 2], [3, None]]], "list of pin pairs"),
        ([[[1, 2], [3, float("inf")]]], "list of pin pairs"),
    ],
)
def test_bad_pins_in_a_project_file_name_the_field(tmp_path, pins, problem):
    _, path = pinned_project(tmp_path)
    data = json.loads(path.read_text())
    data["keyframes"][1]["pins"] = pins
    path.write_text(json.dumps(data))
    with pytest.raises(ProjectFileError, match=r"keyframes\[1\]\.pins.*" + problem):
        load_project(path)


def test_batch_renders_a_pinned_project_to_the_library_frames(tmp_path, capsys):
    project, path = pinned_project(tmp_path)
    out = tmp_path / "frames.npz"
    assert main(["batch", "--project", str(path), "-o", str(out), "--frames", "9", "--quiet"]) == 0
    got = load_outlines(out)
    morph = Morph(keyframes_from_project(load_project(path)), project.settings)
    expected = morph.outlines(morph.frame_times(9))
    np.testing.assert_allclose(got["outlines"], expected, atol=1e-9)
    unpinned = Morph(
        keyframes_from_project(Project([KeyframeEntry(k.image) for k in project.keyframes])), project.settings
    )
    assert np.max(np.abs(unpinned.outlines(unpinned.frame_times(9))[4] - expected[4])) > 1.0
    capsys.readouterr()


def test_batch_reports_crossing_pins_in_one_line(tmp_path, capsys):
    project, path = pinned_project(tmp_path)
    data = json.loads(path.read_text())
    a, b, c = data["keyframes"][0]["pins"]
    data["keyframes"][0]["pins"] = [a, [b[0], c[1]], [c[0], b[1]]]
    path.write_text(json.dumps(data))
    code = main(["batch", "--project", str(path), "-o", str(tmp_path / "x.npz"), "--quiet"])
    err = capsys.readouterr().err
    assert code == 1 and "pins 2 and 3 cross" in err and "Traceback" not in err
    assert not (tmp_path / "x.npz").exists()
