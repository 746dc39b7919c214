"""The package as a user installs it: a wheel built from the tree holds the sample keyframes, and an installed
(non-editable) ``shapemorph`` runs ``batch --sample-keyframes`` and ``figures`` from a folder outside the checkout.

The wheel goes into a fresh virtual environment of its own (``--no-deps``); the dependencies (numpy, OpenCV, ...)
come from the test's environment through a ``.pth`` line, so nothing is downloaded. That line adds the folder only:
the editable install of the checkout there (a ``.pth`` file of its own) is not processed, so ``shapes_core`` and
``app`` can only come from the wheel, which the test checks.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import pytest
from PIL import Image

from app.samples import SAMPLE_KEYFRAMES
from shapes_core.figures import FIGURES

ROOT = Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.slow


def _copy_source(dest: Path) -> Path:
    """The files a wheel is built from, copied so that the build leaves nothing in the checkout."""
    src = dest / "src"
    src.mkdir()
    for name in ("pyproject.toml", "README.md"):
        shutil.copy2(ROOT / name, src / name)
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc")
    for package in ("shapes_core", "app"):
        shutil.copytree(ROOT / package, src / package, ignore=ignore)
    return src


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """``(wheel path, python of a fresh venv with only that wheel installed, clean environment)``."""
    work = tmp_path_factory.mktemp("wheel")
    src = _copy_source(work)
    # PYTHONPATH would let pip see (and skip installing over) a checkout's metadata, and let the venv import it
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
    pip = [sys.executable, "-m", "pip", "--disable-pip-version-check", "--no-input"]
    subprocess.run(
        [*pip, "wheel", "--quiet", "--no-deps", "--no-build-isolation", "-w", str(work / "dist"), str(src)],
        check=True,
        capture_output=True,
        env=env,
    )
    (wheel,) = (work / "dist").glob("shapemorph-*.whl")
    venv = work / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True, env=env)
    python = venv / "bin" / "python"
    subprocess.run(
        [*pip, "--python", str(python), "install", "--quiet", "--no-deps", "--no-index", str(wheel)],
        check=True,
        capture_output=True,
        env=env,
    )
    site = subprocess.run(
        [str(python), "-c", "import sysconfig; print(sysconfig.get_path('purelib'))"],
        check=True,
        capture_output=True,
        text=True,
        env=env,
    ).stdout.strip()
    Path(site, "test-dependencies.pth").write_text(sysconfig.get_path("purelib") + "\n")
    env["QT_QPA_PLATFORM"] = "offscreen"
    return wheel, python, env


def test_wheel_holds_the_sample_keyframes(installed):
    wheel, _, _ = installed
    names = set(zipfile.ZipFile(wheel).namelist())
    for name in SAMPLE_KEYFRAMES:
        assert f"app/sample_contours/{name}.png" in names
    assert "app/sample_contours/outlines.json" in names
    assert "shapes_core/__init__.py" in names and "app/cli/__init__.py" in names


def test_installed_package_is_the_wheel_not_the_checkout(installed, tmp_path):
    _, python, env = installed
    code = "import app.samples, shapes_core; print(shapes_core.__file__); print(app.samples.SAMPLE_DIR)"
    out = subprocess.run([str(python), "-c", code], cwd=tmp_path, env=env, check=True, capture_output=True, text=True)
    venv = python.parents[1]
    for line in out.stdout.split():
        assert Path(line).is_relative_to(venv), line


def test_installed_batch_runs_the_sample_keyframes_from_any_folder(installed, tmp_path):
    _, python, env = installed
    shapemorph = python.parent / "shapemorph"
    result = subprocess.run(
        [str(shapemorph), "batch", "--sample-keyframes", "-o", "morph.gif", "--frames", "7", "--quiet"],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
    )
    assert result.returncode == 0, result.stderr
    with Image.open(tmp_path / "morph.gif") as gif:
        assert gif.n_frames == 7


def test_installed_figures_runs_from_any_folder(installed, tmp_path):
    _, python, env = installed
    shapemorph = python.parent / "shapemorph"
    result = subprocess.run(
        [str(shapemorph), "figures", "-o", "figs", "--only", "fig2,fig6"],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
    )
    assert result.returncode == 0, result.stderr
    for key in ("fig2", "fig6"):
        with Image.open(tmp_path / "figs" / FIGURES[key][0]) as im:
            assert min(im.size) > 100
