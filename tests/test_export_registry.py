"""Tests of the export format registry (shapes_core.export.registry) and of checking an export's inputs once."""

from __future__ import annotations

import argparse
import dataclasses
import re
import sys

import numpy as np
import pytest

from app.cli import build_parser
from shapes_core import render
from shapes_core.errors import ExportError, InvalidInputError
from shapes_core.export import (
    EXPORT_FORMATS,
    describe_targets,
    export,
    export_format,
    file_extensions,
    format_for_path,
    path_formats,
    registry,
    write_gif,
    write_svg,
)
from shapes_core.render import RenderStyle

SIZE = (40, 30)
F = 6


@pytest.fixture(scope="module")
def outlines() -> np.ndarray:
    t = np.linspace(0, 2 * np.pi, 24, endpoint=False)
    return np.stack([np.stack([20 + 0.5 * k + 9 * np.cos(t), 15 + 7 * np.sin(t)], axis=1) for k in range(F)])


def _request(tmp_path, fmt, name="out"):
    """(path, svg_mode) that selects ``fmt``."""
    return tmp_path / f"{name}{fmt.suffix}", fmt.svg_mode or "animated"


def _contents(path):
    """The bytes written at ``path``: a file's, or a folder's files by name."""
    if path.is_dir():
        return {p.name: p.read_bytes() for p in sorted(path.iterdir())}
    return path.read_bytes()


# ---------------------------------------------------------------------------------------------- the table
def test_keys_are_unique_and_extensions_well_formed():
    keys = [f.key for f in EXPORT_FORMATS]
    assert len(keys) == len(set(keys))
    for f in EXPORT_FORMATS:
        assert all(re.fullmatch(r"\.[a-z0-9]+", ext) for ext in f.extensions), f.key
        assert f.extensions or f.folder, f"{f.key}: a format no extension selects must be a folder"
        assert callable(f.writer)
        assert export_format(f.key) is f
    with pytest.raises(InvalidInputError, match="unknown export format"):
        export_format("bmp")


@pytest.mark.parametrize("fmt", EXPORT_FORMATS, ids=lambda f: f.key)
def test_every_entry_maps_back_through_format_for_path(tmp_path, fmt):
    mode = fmt.svg_mode or "animated"
    if not fmt.extensions:
        assert format_for_path(tmp_path / "seq", mode) == fmt.key
        assert format_for_path(tmp_path, mode) == fmt.key  # an existing folder
    for ext in fmt.extensions:
        assert format_for_path(tmp_path / f"a{ext}", mode) == fmt.key
        assert format_for_path(tmp_path / f"a{ext.upper()}", mode) == fmt.key


def test_each_path_selects_one_format_by_default(tmp_path):
    """Formats sharing an extension differ by svg_mode; a path alone selects exactly the path formats."""
    by_default = {format_for_path(tmp_path / f"a{ext}") for ext in file_extensions()}
    by_default.add(format_for_path(tmp_path / "seq"))
    assert by_default == {f.key for f in path_formats()}
    assert [f.key for f in path_formats()] == [
        "gif",
        "apng",
        "webp",
        "png",
        "mp4",
        "webm",
        "svg",
        "lottie",
        "json",
        "npz",
    ]


def test_unsupported_extension_lists_the_registry(tmp_path):
    with pytest.raises(ExportError) as info:
        format_for_path(tmp_path / "a.bmp")
    assert describe_targets() in str(info.value)
    assert describe_targets() == (
        ".gif, .apng, .webp, .mp4, .webm, .svg, .lottie, .json, .npz, or a folder (a path without extension) for a PNG "
        "sequence"
    )


def test_a_new_format_is_added_in_one_place(tmp_path, monkeypatch):
    gif = export_format("gif")
    extra = dataclasses.replace(gif, key="avif", label="AVIF animation", extensions=(".avif",), svg_mode=None)
    monkeypatch.setattr(registry, "EXPORT_FORMATS", (*EXPORT_FORMATS, extra))
    assert format_for_path(tmp_path / "a.avif") == "avif"
    assert ".avif" in describe_targets() and ".avif" in _batch_texts()[0]


# ---------------------------------------------------------------------------------------------- the flags
_VARIATIONS = {  # flag: two export keyword sets whose outputs differ exactly for the formats with the flag
    "loops": ({"loop": 0}, {"loop": 3}),
    "fps": ({"fps": 10.0}, {"fps": 20.0}),
    "colours": ({"style": RenderStyle(fill="#ff0000")}, {"style": RenderStyle(fill="#00ff00")}),
    "transparency": ({"style": RenderStyle(background=None)}, {"style": RenderStyle(background="#ffffff")}),
    "partial_alpha": (
        {"style": RenderStyle(background=(255, 255, 255, 128))},
        {"style": RenderStyle(background="#ffffff")},
    ),
    "times": ({"times": np.arange(F) * 2.0}, {}),
}


@pytest.mark.parametrize("flag", sorted(_VARIATIONS))
@pytest.mark.parametrize("fmt", EXPORT_FORMATS, ids=lambda f: f.key)
def test_the_flags_say_what_the_output_keeps(tmp_path, outlines, fmt, flag):
    written = []
    for k, kwargs in enumerate(_VARIATIONS[flag]):
        path, mode = _request(tmp_path, fmt, f"out{k}")
        target = export(path, outlines, size=SIZE, svg_mode=mode, **kwargs)
        assert target == fmt.target(path) and target.is_dir() == fmt.folder
        written.append(_contents(target))
    assert (written[0] != written[1]) == getattr(fmt, flag)


def test_gif_max_fps_is_enforced(tmp_path, outlines):
    gif = export_format("gif")
    assert gif.max_fps == 50.0
    with pytest.raises(InvalidInputError, match="GIF cannot play"):
        export(tmp_path / "a.gif", outlines, size=SIZE, fps=gif.max_fps + 1)
    export(tmp_path / "a.gif", outlines, size=SIZE, fps=gif.max_fps)


def test_an_existing_folder_named_like_a_file_format_is_refused(tmp_path, outlines):
    """``out.gif/`` asks for a GIF: frames are not written into the folder (issue 12); a folder whose suffix
    names no format is still a PNG sequence."""
    folder = tmp_path / "seq.gif"
    folder.mkdir()
    with pytest.raises(ExportError, match="existing folder"):
        export(folder, outlines, size=SIZE)
    assert list(folder.iterdir()) == []
    other = tmp_path / "seq.v2"
    other.mkdir()
    assert export(other, outlines, size=SIZE) == other
    assert min(p.name for p in other.iterdir()) == "frame-0001.png"


# ---------------------------------------------------------------------------------------------- the CLI
def _batch_texts() -> tuple[str, str]:
    """The ``batch`` subcommand's description and ``-o`` help."""
    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    batch = sub.choices["batch"]
    output = next(a for a in batch._actions if "-o" in a.option_strings)
    return batch.description, output.help


@pytest.mark.parametrize("which", [0, 1], ids=["description", "-o help"])
def test_cli_help_lists_exactly_the_registry_formats(which):
    text = _batch_texts()[which]
    assert set(re.findall(r"(?<![\w-])\.[a-z0-9]+\b", text)) == set(file_extensions())
    for f in path_formats():
        assert f.extensions or f.label in text


# ---------------------------------------------------------------------------------------------- checked once
class _Counter:
    """Counts the calls of the validation helpers, wherever a module of shapes_core bound them."""

    NAMES = ("validate_outlines", "validate_size", "validate_style")

    def __init__(self, monkeypatch):
        self.calls = dict.fromkeys(self.NAMES, 0)
        for name in self.NAMES:
            real = getattr(render, name)
            counting = self._counting(name, real)
            for module in list(sys.modules.values()):
                if getattr(module, "__name__", "").startswith("shapes_core") and getattr(module, name, None) is real:
                    monkeypatch.setattr(module, name, counting)

    def _counting(self, name, real):
        def counting(*args, **kwargs):
            self.calls[name] += 1
            return real(*args, **kwargs)

        return counting


@pytest.mark.parametrize("fmt", EXPORT_FORMATS, ids=lambda f: f.key)
def test_an_export_checks_its_inputs_once(tmp_path, outlines, monkeypatch, fmt):
    counter = _Counter(monkeypatch)
    path, mode = _request(tmp_path, fmt)
    export(path, outlines, size=SIZE, svg_mode=mode, frames=(1, F), ping_pong=True)
    assert counter.calls == dict.fromkeys(_Counter.NAMES, 1)


def test_the_public_writers_check_their_inputs_once(tmp_path, outlines, monkeypatch):
    counter = _Counter(monkeypatch)
    write_gif(tmp_path / "a.gif", outlines, SIZE)
    assert counter.calls == dict.fromkeys(_Counter.NAMES, 1)
    write_svg(tmp_path / "a.svg", outlines, SIZE)
    assert counter.calls == dict.fromkeys(_Counter.NAMES, 2)


def test_bad_outlines_are_refused_before_anything_is_written(tmp_path):
    bad = np.zeros((F, 2, 2))
    for fmt in EXPORT_FORMATS:
        path, mode = _request(tmp_path, fmt)
        with pytest.raises(InvalidInputError, match="at least 3 points"):
            export(path, bad, size=SIZE, svg_mode=mode)
    assert list(tmp_path.iterdir()) == []
