"""One table of option bounds: the command line and a project file accept and refuse exactly the same values.

For every option that both take, the same candidate values (the ends, just outside them, fractions for whole
numbers, non-numbers, NaN and infinities, huge numbers) are given to ``shapemorph batch`` as a flag and to
:func:`load_project` as a field; each value must be accepted by both or refused by both.
"""

from __future__ import annotations

import dataclasses
import json
import math

import pytest

from app.cli import build_parser
from shapes_core.errors import InvalidInputError, InvalidOptionError, ProjectFileError
from shapes_core.options import BOUNDS, Bound, check_colour
from shapes_core.project import ExtractionOptions, OutputOptions, load_project
from shapes_core.settings import MorphSettings

#: option -> (command-line flag, where the project file holds it)
SHARED = {
    "n_samples": ("--samples", ("settings", "n_samples")),
    "max_rotation": ("--max-rotation", ("settings", "max_rotation")),
    "frames": ("--frames", ("output", "frames")),
    "fps": ("--fps", ("output", "fps")),
    "gif_loop": ("--gif-loop", ("output", "gif_loop")),
    "quality": ("--quality", ("output", "quality")),
    "margin": ("--margin", ("output", "margin")),
    "threshold": ("--threshold", ("extraction", "threshold")),
    "smoothing": ("--smoothing", ("extraction", "smoothing")),
}


def candidates(bound: Bound) -> list[str]:
    """Command-line texts around and inside the bound (each is also a JSON number, or a non-number)."""
    lo, hi = bound.low, bound.high
    span = hi - lo
    texts = {repr(x) for x in (lo, hi, lo - 1, hi + 1, lo + span / 2, lo - 1e-9, hi + 1e-9, lo + 0.5)}
    if bound.integer:
        texts |= {str(int(lo)), str(int(hi)), str(int(lo) - 1), str(int(hi) + 1), f"{int(lo)}.0"}
    return sorted(texts | {"1e400", "-1e400", "nan", "abc", "", "1e20"})


def cli_accepts(flag: str, text: str) -> bool:
    try:
        build_parser().parse_args(["batch", "a.png", "b.png", "-o", "x.gif", flag, text])
    except SystemExit:
        return False
    return True


def project_accepts(tmp_path, where, text: str) -> bool:
    try:
        value = json.loads(text)
    except ValueError:
        value = text  # not a JSON number: stored as a string
    if isinstance(value, float) and math.isinf(value):
        value = text  # JSON has no infinity; a file could only hold it as text
    section, field = where
    keyframe = {"image": "a.png"}
    data = {
        "format": "shapemorph-project",
        "version": 1,
        "keyframes": [keyframe, {"image": "b.png"}],
        "settings": {},
        "output": {},
    }
    if section == "extraction":
        keyframe["extraction"] = {field: value}
    else:
        data[section][field] = value
    path = tmp_path / "p.json"
    path.write_text(json.dumps(data))
    try:
        load_project(path)
    except ProjectFileError:
        return False
    return True


@pytest.mark.parametrize("name", sorted(SHARED))
def test_the_cli_and_a_project_file_accept_and_refuse_the_same_values(tmp_path, name, capsys):
    flag, where = SHARED[name]
    bound = BOUNDS[name]
    verdicts = {text: (cli_accepts(flag, text), project_accepts(tmp_path, where, text)) for text in candidates(bound)}
    capsys.readouterr()
    differ = {t: v for t, v in verdicts.items() if v[0] != v[1]}
    assert not differ, f"{name}: (cli, project) verdicts differ for {differ}"
    accepted = [t for t, v in verdicts.items() if v[0]]
    # and the verdict is the bound's: the ends are in (unless open), just outside is out
    assert all(bound.accepts(float(t)) for t in accepted), accepted
    assert any(True for _ in accepted), f"{name}: nothing accepted from {sorted(verdicts)}"


def test_the_size_has_the_same_bounds_on_the_cli_and_in_a_project(tmp_path):
    for w, ok in ((1, True), (16384, True), (0, False), (16385, False)):
        assert cli_accepts("--size", f"{w}x10") is ok
        path = tmp_path / "p.json"
        path.write_text(
            json.dumps({"format": "shapemorph-project", "version": 1, "keyframes": [], "output": {"size": [w, 10]}})
        )
        try:
            load_project(path)
            loaded = True
        except ProjectFileError as exc:
            loaded = False
            assert "output.size width" in str(exc)
        assert loaded is ok


@pytest.mark.parametrize("text, ok", [("#ff8800", True), ("#ff880080", True), ("blue", False), ("#ff88", False)])
def test_colours_are_checked_alike(tmp_path, text, ok):
    assert cli_accepts("--fill", text) is ok
    path = tmp_path / "p.json"
    path.write_text(
        json.dumps({"format": "shapemorph-project", "version": 1, "keyframes": [], "output": {"fill": text}})
    )
    if ok:
        assert load_project(path).output.fill == text
    else:
        with pytest.raises(ProjectFileError, match="'output.fill' must be a colour"):
            load_project(path)


def test_a_bound_describes_and_checks_its_range():
    b = Bound("x", True, 1, 10)
    assert b.describe() == "an integer in 1..10"
    assert b.check(3) == 3 and b.check(3.0) == 3 and isinstance(b.check(3.0), int)
    for bad in (0, 11, 2.5, True, "3", None, float("nan"), float("inf"), 10**400):
        with pytest.raises(InvalidOptionError) as info:
            b.check(bad)
        assert info.value.field == "x" and info.value.expected == "an integer in 1..10"
        assert len(str(info.value)) < 120  # a huge value stays one short line
    t = BOUNDS["threshold"]
    assert t.describe() == "a number strictly between 0 and 1"
    assert not t.accepts(0) and not t.accepts(1) and t.accepts(0.5)
    assert BOUNDS["fps"].parse("12.5") == 12.5


def test_the_value_objects_validate_themselves_with_the_table():
    with pytest.raises(InvalidOptionError, match="frames must be an integer in 1..100000, got 0"):
        OutputOptions(frames=0)
    with pytest.raises(InvalidOptionError, match="smoothing must be a number in 0..50 pixels"):
        ExtractionOptions(smoothing=51)
    with pytest.raises(InvalidOptionError, match="n_samples must be an integer in 32..2000"):
        MorphSettings(n_samples=31)
    with pytest.raises(InvalidOptionError, match="fill must be a colour"):
        OutputOptions(fill="blueish")
    out = OutputOptions(size=[320, 240])
    assert out.size == (320, 240)
    with pytest.raises(dataclasses.FrozenInstanceError):
        out.frames = 3  # frozen: change with with_()
    assert out.with_(frames=3).frames == 3 and out.frames is None  # None: the morph's default count
    assert OutputOptions.from_dict(out.to_dict()) == out
    assert ExtractionOptions.from_dict(ExtractionOptions(0.3, True, 2.0, True).to_dict()) == ExtractionOptions(
        0.3, True, 2.0, True
    )
    with pytest.raises(InvalidInputError, match="colour"):
        check_colour(3, "fill")
