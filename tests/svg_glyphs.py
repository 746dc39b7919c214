"""SVG keyframes for the tests: DejaVu Sans glyphs (matplotlib ships the font) as SVG paths of quadratic
Béziers, written from matplotlib's TextPath, and small hand-made drawings."""

from __future__ import annotations

from pathlib import Path

import matplotlib
import numpy as np
from matplotlib.font_manager import FontProperties
from matplotlib.path import Path as MPath
from matplotlib.textpath import TextPath

FONT = Path(matplotlib.get_data_path()) / "fonts" / "ttf" / "DejaVuSans.ttf"


def glyph_path_data(text: str, size: float = 200, margin: float = 40) -> tuple[str, int, int]:
    """SVG path data of ``text`` (y down, ``margin`` pixels around it) and the document's width and height."""
    tp = TextPath((0, 0), text, size=size, prop=FontProperties(fname=str(FONT)))
    v = tp.vertices.copy()
    lo, hi = v.min(axis=0), v.max(axis=0)
    w, h = int(np.ceil(hi[0] - lo[0] + 2 * margin)), int(np.ceil(hi[1] - lo[1] + 2 * margin))
    v[:, 0] = v[:, 0] - lo[0] + margin
    v[:, 1] = h - (v[:, 1] - lo[1] + margin)
    words, i, codes = [], 0, tp.codes
    step = {MPath.MOVETO: ("M", 1), MPath.LINETO: ("L", 1), MPath.CURVE3: ("Q", 2), MPath.CURVE4: ("C", 3)}
    while i < len(codes):
        if codes[i] == MPath.CLOSEPOLY:
            words.append("Z")
            i += 1
            continue
        letter, n = step[codes[i]]
        words.append(letter + " ".join(f"{x:.3f},{y:.3f}" for x, y in v[i : i + n]))
        i += n
    return " ".join(words), w, h


def glyph_svg(path: Path, text: str, rule: str = "nonzero", size: float = 200) -> Path:
    """Write ``text`` as one filled SVG path to ``path``."""
    d, w, h = glyph_path_data(text, size)
    path.write_text(
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}">'
        f'<path fill="#000" fill-rule="{rule}" d="{d}"/></svg>'
    )
    return path


def svg_file(path: Path, body: str, size: tuple[int, int] = (200, 200), view_box: str | None = None) -> Path:
    """An SVG document of ``size`` with ``body`` inside."""
    vb = f' viewBox="{view_box}"' if view_box else ""
    path.write_text(f'<svg xmlns="http://www.w3.org/2000/svg" width="{size[0]}" height="{size[1]}"{vb}>{body}</svg>')
    return path
