"""Airfoil coordinate files: Selig or Lednicer ``.dat`` (a name line, then ``x y`` per line)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import FileFormatError
from ..geometry.airfoils import Airfoil
from .text import read_text


def load_airfoil(path: str | Path) -> Airfoil:
    """The coordinate airfoil in the file at ``path``. Selig order runs from the trailing edge
    over one surface to the leading edge and back; Lednicer files begin with the two point
    counts and list each surface from the leading edge."""
    path = Path(path)
    text = read_text(path, "airfoil file")
    lines = [ln.split() for ln in text.splitlines() if ln.strip()]
    name = " ".join(lines[0]) if lines and not _is_pair(lines[0]) else path.stem
    pairs = [tuple(map(float, ln[:2])) for ln in lines if _is_pair(ln)]
    if len(pairs) < 5:
        raise FileFormatError(f"{path}: expected at least 5 'x y' coordinate lines, "
                              f"found {len(pairs)}")
    pts = np.array(pairs)
    if pts[0, 0] > 1.5 and pts[0, 1] > 1.5:  # Lednicer: first pair is the point counts
        nu, nl = int(pts[0, 0]), int(pts[0, 1])
        upper, lower = pts[1:1 + nu], pts[1 + nu:1 + nu + nl]
        pts = np.vstack([upper[::-1], lower[1:]])
    try:
        return Airfoil(kind="coordinates", points=tuple(map(tuple, pts)), name=name)
    except ValueError as exc:
        raise FileFormatError(f"{path}: {exc}") from None


def _is_pair(tokens: list[str]) -> bool:
    """Whether a line's first two tokens are numbers."""
    if len(tokens) < 2:
        return False
    try:
        float(tokens[0]), float(tokens[1])
    except ValueError:
        return False
    return True
