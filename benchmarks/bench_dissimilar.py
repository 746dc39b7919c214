"""Morphs between dissimilar shapes (issue 20): do they tangle, balloon or stop at keyframes? One row per sequence.

Run by hand::

    .venv/bin/python benchmarks/bench_dissimilar.py [--frames 61|121] [--data DIR] [--before REV]
                                                    [--only TEXT] [--strips DIR]

Each sequence is morphed with the default ``MorphSettings()`` at ``--frames`` frames (61 by default) and
measured with ``tests/morph_quality.py``:

* crossings %: in-between frames (keyframe frames excluded) whose outline crosses itself, for the default
  morph, the naive linear morph (points resampled by arc length, best cyclic shift, linear in pixels) and the
  C0 piecewise geodesic of the same keyframes (every ease 0, sampled at constant speed). Target <= 10 % and
  never more than either; the within-class four horses <= 5 %.
* resting keyframes: interior keyframes next to which the outline moves at less than 0.35 of the morph's
  median speed (``morph_quality.REST_RATIO``), and the smallest such speed ratio. Target: none.
* size %: the largest excess of a frame's size (square root of |area|) outside its two keyframes' range;
  extent %: the largest reach of a frame's bounding box beyond its two keyframes' boxes, relative to the
  larger keyframe diagonal. Target <= 10 % each.
* naive better: the naive morph has fewer crossings and no more overshoot (``morph_quality.naive_looks_better``).
* time: seconds to fit the default morph and compute its frames.

The sequences are procedural (``tests/hard_shapes.py``: heart, apple, cup, bottle, bird, fish, bat, photos of a
duck, a car and a cup, letters, horses) and real MPEG-7 silhouettes from ``--data`` (default
``../shared/real-shapes/mpeg7``; cross-class chains and four horses). The totals count the sequences that meet
each target.

``--before REV`` (e.g. ``--before 602581f``) also measures revision REV: a temporary ``git worktree`` of it is
created, this script runs in a subprocess with that worktree's ``shapes_core`` (and this checkout's
``tests/`` for the measures and shapes), and both tables are printed, then the two side by side; the worktree
is removed afterwards. ``--strips DIR`` writes a PNG per sequence with 9 frames of the default morph (frames
that cross themselves in red). The whole run takes about 1-2 minutes at 61 frames (twice that with
``--before``).
"""

from __future__ import annotations

import os

# one OpenBLAS thread, as the app runs (app/__init__.py; README, Performance): read when numpy is first imported
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse
import json
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
TESTS = ROOT / "tests"
DEFAULT_DATA = ROOT.parent / "shared/real-shapes/mpeg7"

#: procedural sequences: image specs of :func:`procedural_image`
PROCEDURAL = [
    ("heart -> apple -> cup", ("heart", "apple", "cup")),
    ("apple -> bottle -> heart -> cup", ("apple", "bottle", "heart", "cup")),
    ("bird -> fish -> bat", ("bird", "fish", "bat")),
    ("photo duck -> car -> cup", ("photo:duck", "photo:car", "photo:cup")),
    ("letters S -> G -> R", ("letter:S", "letter:G", "letter:R")),
    ("horse -> fish -> bird -> cup", ("horse", "fish", "bird", "cup")),
]
#: MPEG-7 cross-class chains (file names without .gif)
MPEG7 = [
    ("bird-1", "butterfly-1", "cup-1", "octopus-1"),
    ("horse-1", "deer-1", "camel-1"),
    ("elephant-1", "cup-1", "bird-1"),
    ("camel-1", "octopus-1", "butterfly-1"),
    ("deer-1", "elephant-1", "cup-1", "bird-1"),
]
#: within-class sequences, target <= 5 % crossings
WITHIN_CLASS = [
    ("four horses (procedural)", ("horse:0.0", "horse:0.25", "horse:0.5", "horse:0.75")),
]
MPEG7_HORSES = ("horse-1", "horse-2", "horse-3", "horse-4")
WITHIN_CLASS_CROSSING_MAX = 0.05


# ------------------------------------------------------------------ imports from a chosen shapes_core
def use_core(core_root):
    """Put ``core_root``'s ``shapes_core`` first on the path and this checkout's ``tests/`` after it; return the
    measures and shapes modules.

    The editable install's finder comes after the path entries, so a worktree's ``shapes_core`` wins.
    """
    sys.path.insert(0, str(TESTS))
    sys.path.insert(0, str(core_root))
    import hard_shapes
    import morph_quality

    import shapes_core

    return morph_quality, hard_shapes, Path(shapes_core.__file__).resolve().parent


# ------------------------------------------------------------------ the sequences
def procedural_image(hs, spec):
    """The image of a spec: a :data:`hard_shapes.SHAPES` name, ``letter:S``, ``horse:0.25`` or ``photo:duck``."""
    kind, _, arg = spec.partition(":")
    if kind == "photo":
        return hs.photo(procedural_image(hs, arg))
    if kind == "letter":
        return hs.letter(arg)
    if kind == "horse" and arg:
        return hs.horse(float(arg))
    return hs.SHAPES[kind]()


def sequences(mq, hs, data):
    """``(name, keyframes, within_class)`` of every sequence, procedural first; MPEG-7 ones when ``data`` is
    a folder of the silhouettes."""
    from shapes_core.contours import load_image

    out = []
    for name, specs in PROCEDURAL + WITHIN_CLASS:
        keys = [mq.image_keyframe(procedural_image(hs, s), s) for s in specs]
        out.append((name, keys, (name, specs) in WITHIN_CLASS))
    if data is None:
        return out
    for names in [*MPEG7, MPEG7_HORSES]:
        keys = [mq.image_keyframe(load_image(data / f"{n}.gif"), n) for n in names]
        label = "MPEG-7 four horses" if names == MPEG7_HORSES else "MPEG-7 " + " -> ".join(names)
        out.append((label, keys, names == MPEG7_HORSES))
    return out


# ------------------------------------------------------------------ printing
HEADER = (
    f"{'sequence':<46} {'crossings %':>20}  {'resting':>11}  {'size %':>6} {'extent %':>8}  {'naive':>6}  "
    f"{'time':>6}\n{'':<46} {'default/naive/C0':>20}  {'n (min)':>11}  {'':>6} {'':>8}  {'better':>6}  {'s':>6}"
)


def row_line(r):
    """One table line of a :func:`morph_quality.sequence_row` row."""
    crossings = f"{100 * r['crossings_default']:5.1f}/{100 * r['crossings_naive']:5.1f}/{100 * r['crossings_c0']:5.1f}"
    ratio = r["min_speed_ratio"]
    resting = f"{r['resting']} ({ratio:.2f})" if np.isfinite(ratio) else "-"
    return (
        f"{r['name']:<46} {crossings:>20}  {resting:>11}  {100 * r['size_excess']:6.1f} "
        f"{100 * r['extent_excess']:8.1f}  {'yes' if r['naive_better'] else 'no':>6}  {r['time']:6.1f}"
    )


def print_table(mq, rows, title):
    print(f"\n{title}\n{HEADER}")
    for r in rows:
        print(row_line(r))
    print_totals(mq, rows)


def print_totals(mq, rows):
    t = mq.table_totals(rows)
    n = t["sequences"]
    print(
        f"totals of {n}: crossings <= {100 * mq.CROSSING_MAX:.0f} %: {t['crossings_ok']}; never more than naive or "
        f"C0: {t['not_worse']}; no resting keyframe: {t['no_rest']}; overshoot <= "
        f"{100 * mq.SIZE_EXCESS_MAX:.0f} %: {t['overshoot_ok']}; all four: {t['all_ok']}"
    )
    within = [r for r in rows if r.get("within_class")]
    if within:
        fine = sum(r["crossings_default"] <= WITHIN_CLASS_CROSSING_MAX for r in within)
        print(f"within class (<= {100 * WITHIN_CLASS_CROSSING_MAX:.0f} % crossings): {fine} of {len(within)}")
    print(f"untangling left velocity factors < 1 in: {_slowed(rows)}")


def _slowed(rows):
    slowed = [f"{r['name']} {np.round(r['velocity_scale'], 3).tolist()}" for r in rows if min(r["velocity_scale"]) < 1]
    return "; ".join(slowed) or "none"


def print_side_by_side(before, after, rev):
    """The two tables' main numbers, ``before -> after`` per sequence."""
    print(f"\nbefore ({rev}) -> after (this checkout)")
    print(f"{'sequence':<46} {'crossings %':>15}  {'resting':>7}  {'size %':>13}  {'extent %':>13}")
    by_name = {r["name"]: r for r in before}
    for a in after:
        b = by_name.get(a["name"])
        if b is None:
            continue
        print(
            f"{a['name']:<46} {100 * b['crossings_default']:6.1f} -> {100 * a['crossings_default']:5.1f}  "
            f"{b['resting']:>2} -> {a['resting']:<2}  {100 * b['size_excess']:5.1f} -> {100 * a['size_excess']:5.1f}  "
            f"{100 * b['extent_excess']:5.1f} -> {100 * a['extent_excess']:5.1f}"
        )


# ------------------------------------------------------------------ strips of frames
def write_strip(path, frames, crossing, n_show=9, height=160):
    """A PNG of ``n_show`` frames evenly spread over the morph, crossing frames in red."""
    import cv2

    pick = np.unique(np.round(np.linspace(0, len(frames) - 1, n_show)).astype(int))
    lo, hi = frames.min(axis=(0, 1)), frames.max(axis=(0, 1))
    scale = (height - 10) / max(float(np.max(hi - lo)), 1e-9)
    w = int(np.ceil((hi - lo)[0] * scale)) + 10
    tiles = []
    for f in pick:
        tile = np.full((height + 16, w, 3), 255, np.uint8)
        pts = np.round((frames[f] - lo) * scale * 4 + 20).astype(np.int32)  # 2 bits of sub-pixel precision
        colour = (0, 0, 220) if f in crossing else (40, 40, 40)
        cv2.polylines(tile, [pts], True, colour, 1, cv2.LINE_AA, shift=2)
        cv2.putText(tile, str(f), (4, height + 12), cv2.FONT_HERSHEY_SIMPLEX, 0.4, (90, 90, 90), 1, cv2.LINE_AA)
        tiles.append(tile)
    cv2.imwrite(str(path), np.hstack(tiles))


def strip_frames(mq, keyframes, n_frames):
    """Frames of the default morph of ``keyframes`` (for :func:`write_strip`)."""
    from shapes_core.morph import Morph
    from shapes_core.settings import MorphSettings

    return mq.morph_frames(Morph(keyframes, MorphSettings()), n_frames).frames


# ------------------------------------------------------------------ the run
def measure(mq, hs, data, n_frames, only=None, strips=None):
    """The rows of every sequence (whose name contains ``only``), printed as they come."""
    rows = []
    print(HEADER)
    for name, keys, within in sequences(mq, hs, data):
        if only and only not in name:
            continue
        r = mq.sequence_row(name, keys, n_frames)
        r["within_class"] = within
        print(row_line(r), flush=True)
        rows.append(r)
        if strips is not None:
            strips.mkdir(parents=True, exist_ok=True)
            slug = "".join(c if c.isalnum() else "_" for c in name).strip("_")
            write_strip(strips / f"{slug}.png", strip_frames(mq, keys, n_frames), set(r["crossing_frames"]))
    return rows


def run_before(rev, args):
    """Rows of revision ``rev``: this script in a subprocess on a temporary worktree of it."""
    tmp = Path(tempfile.mkdtemp(prefix="bench_dissimilar-"))
    tree = tmp / "before"
    subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", "--quiet", str(tree), rev], check=True)
    try:
        out = tmp / "rows.json"
        cmd = [sys.executable, str(Path(__file__).resolve()), "--core", str(tree), "--json", str(out)]
        cmd += ["--frames", str(args.frames), "--data", str(args.data), "--title", f"before: {rev}"]
        if args.only:
            cmd += ["--only", args.only]
        subprocess.run(cmd, check=True)
        return json.loads(out.read_text())
    finally:
        subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(tree)], check=False)
        subprocess.run(["git", "-C", str(ROOT), "worktree", "prune"], check=False)
        shutil.rmtree(tmp, ignore_errors=True)


def parse_args(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=61, help="frames per morph (61 or 121; default 61)")
    ap.add_argument("--data", type=Path, default=DEFAULT_DATA, help=f"MPEG-7 GIF folder (default {DEFAULT_DATA})")
    ap.add_argument("--before", metavar="REV", help="also measure revision REV (a temporary git worktree)")
    ap.add_argument("--only", metavar="TEXT", help="only the sequences whose name contains TEXT")
    ap.add_argument("--strips", type=Path, metavar="DIR", help="write a PNG of 9 frames per sequence to DIR")
    ap.add_argument("--core", type=Path, default=ROOT, help=argparse.SUPPRESS)  # --before's subprocess
    ap.add_argument("--json", type=Path, help=argparse.SUPPRESS)
    ap.add_argument("--title", default="after: this checkout", help=argparse.SUPPRESS)
    return ap.parse_args(argv)


def main(argv=None):
    args = parse_args(argv)
    before = run_before(args.before, args) if args.before else None
    started = time.perf_counter()
    mq, hs, core = use_core(args.core)
    data = args.data if (args.data / "horse-1.gif").is_file() else None
    print(f"\n{args.title} (shapes_core from {core}); default MorphSettings(); {args.frames} frames")
    if data is None:
        print(f"(no MPEG-7 silhouettes at {args.data}: procedural sequences only; pass --data DIR)")
    rows = measure(mq, hs, data, args.frames, args.only, args.strips)
    print_totals(mq, rows)
    print(f"wall time {time.perf_counter() - started:.0f} s")
    if args.json:
        args.json.write_text(json.dumps(rows, default=lambda o: np.asarray(o).tolist()))
    if before is not None:
        print_table(mq, before, f"before: {args.before}")
        print_table(mq, rows, "after: this checkout")
        print_side_by_side(before, rows, args.before)


if __name__ == "__main__":
    main()
