"""The outlines themselves, without rendering: JSON and NPZ writers, and :func:`load_outlines` to read them."""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import TypedDict, cast

import numpy as np
from numpy.typing import ArrayLike

from ..errors import ExportError, ShapeMorphError
from ..render.validate import validate_outlines, validate_size
from ._atomic import export_file
from ._common import ProgressFn, StopFn, check_stop, report
from .checked import CheckedExport, check_writer_args, validate_fps, validate_times


class LoadedOutlines(TypedDict):
    """What :func:`load_outlines` returns (a plain dict)."""

    #: (F, N, 2) float64
    outlines: np.ndarray
    #: (F,) float64
    times: np.ndarray
    fps: float
    #: ``(W, H)``
    size: tuple[int, int]


# ---------------------------------------------------------------------------------------------- JSON
def write_outlines_json(
    path: os.PathLike[str] | str,
    outlines: ArrayLike,
    size: tuple[int, int],
    fps: float = 24.0,
    times: ArrayLike | None = None,
    progress: ProgressFn = None,
    should_stop: StopFn = None,
) -> Path:
    """Write the outlines as JSON (atomically); floats round-trip exactly.

    The document is ``{"format": "shapemorph-outlines", "version": 1, "fps": fps, "times": [...],
    "size": [w, h], "frames": [[[x, y], ...], ...]}``, with the same point count and order in every frame.

    Parameters
    ----------
    path : str or PathLike
        Target ``.json`` file.
    outlines : array_like of shape (F, N, 2)
    size : tuple of int
        ``(W, H)`` of the frame the coordinates refer to.
    fps : float, optional
    times : array_like of shape (F,), optional
        Morph time of each frame; default ``arange(F) / fps``.
    progress, should_stop : callable, optional
        Progress in [0, 1]; cancellation, polled before every frame.

    Returns
    -------
    pathlib.Path
    """
    return write_checked_json(
        Path(path), check_writer_args(outlines, size, fps=fps, times=times), progress, should_stop
    )


def write_checked_json(
    path: Path, checked: CheckedExport, progress: ProgressFn = None, should_stop: StopFn = None
) -> Path:
    """:func:`write_outlines_json` of inputs already checked (they are not checked again).

    Parameters
    ----------
    path : pathlib.Path
    checked : CheckedExport
        Uses ``outlines``, ``size``, ``fps`` and ``times`` (which must be set).
    progress, should_stop : callable, optional

    Returns
    -------
    pathlib.Path
    """
    arr, times = checked.outlines, cast(np.ndarray, checked.times)  # set, as documented (not checked again)
    with export_file(path, should_stop) as tmp:
        frames = []
        for k in range(arr.shape[0]):
            check_stop(should_stop)
            frames.append(arr[k].tolist())
            report(progress, 0.9 * (k + 1) / arr.shape[0])
        doc = {
            "format": "shapemorph-outlines",
            "version": 1,
            "fps": checked.fps,
            "times": times.tolist(),
            "size": list(checked.size),
            "frames": frames,
        }
        with open(tmp, "w", encoding="utf-8") as fh:
            json.dump(doc, fh)
        report(progress, 1.0)
    return path


# ---------------------------------------------------------------------------------------------- NPZ
def write_outlines_npz(
    path: os.PathLike[str] | str,
    outlines: ArrayLike,
    size: tuple[int, int],
    fps: float = 24.0,
    times: ArrayLike | None = None,
    progress: ProgressFn = None,
    should_stop: StopFn = None,
) -> Path:
    """Write the outlines as a compressed NumPy ``.npz`` (atomically).

    Arrays: ``outlines`` float64 (F, N, 2), ``times`` float64 (F,), ``fps`` float64 scalar, ``size`` int64
    (2,) as ``(W, H)``.

    Parameters
    ----------
    path : str or PathLike
        Target ``.npz`` file.
    outlines : array_like of shape (F, N, 2)
    size : tuple of int
    fps : float, optional
    times : array_like of shape (F,), optional
        Default ``arange(F) / fps``.
    progress, should_stop : callable, optional
        Polled before writing and once more before the file is moved into place.

    Returns
    -------
    pathlib.Path
    """
    return write_checked_npz(Path(path), check_writer_args(outlines, size, fps=fps, times=times), progress, should_stop)


def write_checked_npz(
    path: Path, checked: CheckedExport, progress: ProgressFn = None, should_stop: StopFn = None
) -> Path:
    """:func:`write_outlines_npz` of inputs already checked (they are not checked again).

    Parameters
    ----------
    path : pathlib.Path
    checked : CheckedExport
        Uses ``outlines``, ``size``, ``fps`` and ``times`` (which must be set).
    progress, should_stop : callable, optional

    Returns
    -------
    pathlib.Path
    """
    times = cast(np.ndarray, checked.times)  # set, as documented (not checked again)
    with export_file(path, should_stop) as tmp:
        check_stop(should_stop)
        with open(tmp, "wb") as fh:
            np.savez_compressed(
                fh,
                outlines=checked.outlines,
                times=times,
                fps=np.float64(checked.fps),
                size=np.asarray(checked.size, np.int64),
            )
        report(progress, 1.0)
    return path


# ---------------------------------------------------------------------------------------------- reading
def load_outlines(path: os.PathLike[str] | str) -> LoadedOutlines:
    """Read outlines written by :func:`write_outlines_json` or :func:`write_outlines_npz`.

    Parameters
    ----------
    path : str or PathLike
        A ``.json`` or ``.npz`` file.

    Returns
    -------
    dict (:class:`LoadedOutlines`)
        ``outlines`` ndarray (F, N, 2), ``times`` ndarray (F,), ``fps`` float, ``size`` tuple (W, H).

    Raises
    ------
    ExportError
        If the file cannot be read or is not a shapemorph outlines file.
    """
    path = Path(path)
    try:
        if path.suffix.lower() == ".npz":
            with np.load(path) as data:
                out = {k: data[k] for k in ("outlines", "times", "fps", "size")}
        else:
            with open(path, encoding="utf-8") as fh:
                doc = json.load(fh)
            if doc.get("format") != "shapemorph-outlines" or doc.get("version") != 1:
                raise ExportError(f"{path} is not a shapemorph-outlines file (version 1)")
            out = {"outlines": doc["frames"], "times": doc["times"], "fps": doc["fps"], "size": doc["size"]}
        arr = validate_outlines(out["outlines"])
        fps = validate_fps(float(out["fps"]))
        result: LoadedOutlines = {
            "outlines": arr,
            "times": validate_times(out["times"], arr.shape[0], fps),
            "fps": fps,
            "size": validate_size(tuple(int(v) for v in np.asarray(out["size"]).tolist())),
        }
    except ShapeMorphError as exc:
        if isinstance(exc, ExportError):
            raise
        raise ExportError(f"{path}: {exc}") from exc
    except (OSError, ValueError, KeyError, TypeError, AttributeError) as exc:
        raise ExportError(f"cannot read outlines from {path}: {exc}") from exc
    return result
