"""The outlines themselves, without rendering: JSON and NPZ writers, and :func:`load_outlines` to read them.

Both files hold every frame, but the writers do not: they write the frames as they are computed (the JSON
document's ``frames`` come last, and an NPZ is a zip file whose members are written as streams), with the bytes
``json.dump`` and ``numpy.savez_compressed`` would write.
"""

from __future__ import annotations

import json
import os
import zipfile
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
    times, n = cast(np.ndarray, checked.times), checked.n_frames  # set, as documented (not checked again)
    doc = {
        "format": "shapemorph-outlines",
        "version": 1,
        "fps": checked.fps,
        "times": times.tolist(),
        "size": list(checked.size),
        "frames": [],
    }
    head = json.dumps(doc)
    assert head.endswith("[]}")  # the frames come last: written one by one between "[" and "]}"
    with export_file(path, should_stop) as tmp, open(tmp, "w", encoding="utf-8") as fh:
        fh.write(head[:-2])
        for k, outline in enumerate(checked.outline_frames(should_stop)):
            fh.write((", " if k else "") + json.dumps(outline.tolist()))
            report(progress, 0.9 * (k + 1) / n)
        fh.write("]}")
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
        Progress in [0, 1]; cancellation, polled before every frame and once more before the file is moved
        into place.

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
    times, n = cast(np.ndarray, checked.times), checked.n_frames  # set, as documented (not checked again)
    with export_file(path, should_stop) as tmp:
        check_stop(should_stop)
        with (
            open(tmp, "wb") as fh,
            zipfile.ZipFile(fh, mode="w", compression=zipfile.ZIP_DEFLATED, allowZip64=True) as zf,
        ):
            # numpy.savez_compressed's members, the outlines streamed frame by frame
            with zf.open("outlines.npy", "w", force_zip64=True) as member:
                header = {"descr": np.lib.format.dtype_to_descr(np.dtype(float)), "fortran_order": False}
                np.lib.format.write_array_header_1_0(member, {**header, "shape": (n, checked.n_points, 2)})
                for k, outline in enumerate(checked.outline_frames(should_stop)):
                    member.write(np.ascontiguousarray(outline, float).tobytes())
                    report(progress, 0.95 * (k + 1) / n)
            extra = {"times": times, "fps": np.float64(checked.fps), "size": np.asarray(checked.size, np.int64)}
            for name, value in extra.items():
                with zf.open(f"{name}.npy", "w", force_zip64=True) as member:
                    np.lib.format.write_array(member, np.asanyarray(value), allow_pickle=True)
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
