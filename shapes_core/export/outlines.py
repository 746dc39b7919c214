"""The outlines themselves, without rendering: JSON and NPZ writers, and :func:`load_outlines` to read them.

Both files hold every frame, but the writers do not: they write the frames as they are computed (the JSON
document's ``frames`` come last, and an NPZ is a zip file whose members are written as streams), with the bytes
``json.dump`` and ``numpy.savez_compressed`` would write.

Layout versions: **1**, one outline a frame (``frames`` is ``[[[x, y], ...], ...]``); **2**, frames of several
boundaries (parts and holes, :mod:`shapes_core.boundary_layout`): the JSON document's ``boundaries`` lists
each boundary's ``role`` (``"outer"`` or ``"hole"``) and ``part`` (the index of a hole's outer boundary, else
null), its ``fill_rule`` how they fill, and each frame is a list of boundaries, each a list of points; the
NPZ adds ``boundary_counts``, ``boundary_roles``, ``boundary_parents`` (-1: none) and ``fill_rule`` to the
same arrays, its ``outlines`` the boundaries one after another. A one-outline export is written as version 1,
and :func:`load_outlines` reads both.
"""

from __future__ import annotations

import json
import os
import zipfile
from pathlib import Path
from typing import TypedDict, cast

import numpy as np
from numpy.typing import ArrayLike

from ..boundary_layout import BoundaryLayout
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
    #: which points of a frame are which boundary (layout version 2), or None (version 1: one outline)
    layout: BoundaryLayout | None


# ---------------------------------------------------------------------------------------------- JSON
def write_outlines_json(
    path: os.PathLike[str] | str,
    outlines: ArrayLike,
    size: tuple[int, int],
    fps: float = 24.0,
    times: ArrayLike | None = None,
    progress: ProgressFn = None,
    should_stop: StopFn = None,
    layout: BoundaryLayout | None = None,
) -> Path:
    """Write the outlines as JSON (atomically); floats round-trip exactly.

    The document is ``{"format": "shapemorph-outlines", "version": 1, "fps": fps, "times": [...],
    "size": [w, h], "frames": [[[x, y], ...], ...]}``, with the same point count and order in every frame;
    with a ``layout`` of several boundaries, version 2 (the module docstring).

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
    checked = check_writer_args(outlines, size, fps=fps, times=times, layout=layout)
    return write_checked_json(Path(path), checked, progress, should_stop)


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
    layout = checked.layout
    doc: dict = {"format": "shapemorph-outlines", "version": 1 if layout is None else 2, "fps": checked.fps}
    doc.update(times=times.tolist(), size=list(checked.size))
    if layout is not None:
        doc["boundaries"] = [{"role": r, "part": p} for r, p in zip(layout.roles, layout.parents)]
        doc["fill_rule"] = checked.style.fill_rule
    doc["frames"] = []
    head = json.dumps(doc)
    assert head.endswith("[]}")  # the frames come last: written one by one between "[" and "]}"
    with export_file(path, should_stop) as tmp, open(tmp, "w", encoding="utf-8") as fh:
        fh.write(head[:-2])
        for k, outline in enumerate(checked.outline_frames(should_stop)):
            frame = outline.tolist() if layout is None else [b.tolist() for b in layout.split(outline)]
            fh.write((", " if k else "") + json.dumps(frame))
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
    layout: BoundaryLayout | None = None,
) -> Path:
    """Write the outlines as a compressed NumPy ``.npz`` (atomically).

    Arrays: ``outlines`` float64 (F, N, 2), ``times`` float64 (F,), ``fps`` float64 scalar, ``size`` int64
    (2,) as ``(W, H)``; with a ``layout`` of several boundaries, those of layout version 2 too (the module
    docstring).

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
    checked = check_writer_args(outlines, size, fps=fps, times=times, layout=layout)
    return write_checked_npz(Path(path), checked, progress, should_stop)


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
            if checked.layout is not None:
                extra.update(_npz_layout(checked.layout, checked.style.fill_rule))
            for name, value in extra.items():
                with zf.open(f"{name}.npy", "w", force_zip64=True) as member:
                    np.lib.format.write_array(member, np.asanyarray(value), allow_pickle=True)
        report(progress, 1.0)
    return path


def _npz_layout(layout: BoundaryLayout, fill_rule: str) -> dict[str, np.ndarray]:
    return {
        "boundary_counts": np.asarray(layout.counts, np.int64),
        "boundary_roles": np.asarray(layout.roles, dtype="U5"),
        "boundary_parents": np.asarray([-1 if p is None else p for p in layout.parents], np.int64),
        "fill_rule": np.asarray(fill_rule, dtype="U8"),
    }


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
        ``outlines`` ndarray (F, N, 2), ``times`` ndarray (F,), ``fps`` float, ``size`` tuple (W, H),
        ``layout`` (BoundaryLayout of a version 2 file, or None).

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
                layout = _npz_read_layout(data)
        else:
            with open(path, encoding="utf-8") as fh:
                doc = json.load(fh)
            if doc.get("format") != "shapemorph-outlines" or doc.get("version") not in (1, 2):
                raise ExportError(f"{path} is not a shapemorph-outlines file (version 1 or 2)")
            out = {"outlines": doc["frames"], "times": doc["times"], "fps": doc["fps"], "size": doc["size"]}
            layout = None
            if doc["version"] == 2:
                out["outlines"], layout = _json_boundaries(doc)
        arr = validate_outlines(out["outlines"])
        if layout is not None and layout.n_points != arr.shape[1]:
            raise ExportError(f"{path}: the boundaries have {layout.n_points} points, the frames {arr.shape[1]}")
        fps = validate_fps(float(out["fps"]))
        result: LoadedOutlines = {
            "outlines": arr,
            "times": validate_times(out["times"], arr.shape[0], fps),
            "fps": fps,
            "size": validate_size(tuple(int(v) for v in np.asarray(out["size"]).tolist())),
            "layout": layout,
        }
    except ShapeMorphError as exc:
        if isinstance(exc, ExportError):
            raise
        raise ExportError(f"{path}: {exc}") from exc
    except (OSError, ValueError, KeyError, TypeError, AttributeError) as exc:
        raise ExportError(f"cannot read outlines from {path}: {exc}") from exc
    return result


def _json_boundaries(doc: dict) -> tuple[np.ndarray, BoundaryLayout]:
    """A version 2 document's frames, the boundaries one after another, and their layout."""
    frames, described = doc["frames"], doc["boundaries"]
    if not isinstance(frames, list) or not frames or not isinstance(described, list):
        raise ExportError("version 2 needs a list of frames and of boundaries")
    counts = tuple(len(b) for b in frames[0])
    if any(tuple(len(b) for b in frame) != counts for frame in frames):
        raise ExportError("every frame must have the same boundaries with the same point counts")
    layout = BoundaryLayout.from_dict(
        {"counts": counts, "roles": [b.get("role") for b in described], "parents": [b.get("part") for b in described]}
    )
    return np.asarray([np.concatenate([np.asarray(b, float) for b in frame]) for frame in frames]), layout


def _npz_read_layout(data: np.lib.npyio.NpzFile) -> BoundaryLayout | None:
    if "boundary_counts" not in data.files:
        return None
    parents = [None if int(p) < 0 else int(p) for p in data["boundary_parents"].tolist()]
    roles = [str(r) for r in data["boundary_roles"].tolist()]
    return BoundaryLayout.from_dict({"counts": data["boundary_counts"].tolist(), "roles": roles, "parents": parents})
