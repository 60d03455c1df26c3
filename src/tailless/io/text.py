"""Reading the text input files (aircraft, AVL geometry and mass, airfoil coordinates): the
file's text, or a FileFormatError naming it, and AVL's trailing comments.

Only regular files are read (a link to /dev/zero or a pipe is refused before a byte is read),
of at most MAX_BYTES, as UTF-8: a byte that is not (a Latin-1 degree sign in a comment) is
refused naming its line."""

from __future__ import annotations

import stat
from pathlib import Path

from ..errors import FileFormatError

MAX_BYTES = 16 * 2**20   # 16 MiB: aircraft, AVL and airfoil files are kilobytes (the ICE 101's
                         # YAML 2.8 kB, its AVL export 4.3 kB; a 1,000-point airfoil 18 kB)


def read_text(path: str | Path, what: str = "") -> str:
    """The text of the file at ``path``; a file that cannot be read, is not a regular file, is
    larger than MAX_BYTES or is not UTF-8 is a FileFormatError naming it (and ``what`` it
    should hold, e.g. "airfoil file")."""
    path = Path(path)
    kind = f" {what}" if what else ""
    try:
        info = path.stat()
        if not stat.S_ISREG(info.st_mode):
            raise FileFormatError(f"{path}: not a regular file; expected a{kind or 'n input'} "
                                  "file")
        if info.st_size > MAX_BYTES:
            raise FileFormatError(f"{path}: {info.st_size:,} bytes; input files are read up "
                                  f"to {MAX_BYTES:,} bytes")
        with open(path, "rb") as f:
            data = f.read(MAX_BYTES + 1)
    except OSError as exc:
        raise FileFormatError(f"{path}: cannot read{kind} ({exc.strerror})") from None
    if len(data) > MAX_BYTES:
        raise FileFormatError(f"{path}: more than {MAX_BYTES:,} bytes; input files are read up "
                              f"to {MAX_BYTES:,} bytes")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data[:exc.start].count(b"\n") + 1
        raise FileFormatError(f"{path}, line {line}: byte 0x{data[exc.start]:02x} is not UTF-8 "
                              "text; save the file as UTF-8 (e.g. a degree sign written in "
                              "Latin-1)") from None


def strip_comment(line: str, marks: str = "!#") -> str:
    """``line`` up to its first comment mark (AVL's ``!`` and ``#``, whole-line or trailing)."""
    for mark in marks:
        line = line.split(mark, 1)[0]
    return line
