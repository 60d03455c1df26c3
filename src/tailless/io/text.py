"""Reading the text input files (aircraft, AVL geometry and mass, airfoil coordinates): the
file's text, or a FileFormatError naming it, and AVL's trailing comments."""

from __future__ import annotations

from pathlib import Path

from ..errors import FileFormatError


def read_text(path: str | Path, what: str = "") -> str:
    """The text of the file at ``path``; a file that cannot be read is a FileFormatError naming
    it (and ``what`` it should hold, e.g. "airfoil file")."""
    path = Path(path)
    try:
        return path.read_text()
    except OSError as exc:
        kind = f" {what}" if what else ""
        raise FileFormatError(f"{path}: cannot read{kind} ({exc.strerror})") from None


def strip_comment(line: str, marks: str = "!#") -> str:
    """``line`` up to its first comment mark (AVL's ``!`` and ``#``, whole-line or trailing)."""
    for mark in marks:
        line = line.split(mark, 1)[0]
    return line
