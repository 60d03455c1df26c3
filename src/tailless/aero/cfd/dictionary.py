"""OpenFOAM dictionaries written from Python values.

A dictionary is a nested mapping: a mapping value is a sub-dictionary, a tuple or list a
parenthesized list (a mapping in it a braced dictionary), a bool ``true``/``false``, a float
with round-trip precision, anything else its ``str`` (already OpenFOAM text, e.g. ``"uniform
(1 0 0)"`` or ``"Gauss linear"``). Only what tailless's cases need; the files stay plain text
that a user can open, edit and rerun.
"""

from __future__ import annotations

import numbers
from collections.abc import Mapping
from pathlib import Path


def value_text(value) -> str:
    """One value as OpenFOAM text."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, Mapping):   # a dictionary inside a list
        return "{ " + " ".join(f"{k} {value_text(v)};" for k, v in value.items()) + " }"
    if isinstance(value, (list, tuple)):
        return "(" + " ".join(value_text(v) for v in value) + ")"
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        return repr(float(value))
    return str(value)


def dictionary_text(entries: Mapping, indent: int = 0) -> str:
    """The entries of a dictionary, one ``key value;`` a line, sub-dictionaries in braces."""
    pad, out = "    " * indent, []
    for key, value in entries.items():
        if isinstance(value, Mapping):
            out.append(f"{pad}{key}\n{pad}{{\n{dictionary_text(value, indent + 1)}{pad}}}\n")
        else:
            out.append(f"{pad}{key} {value_text(value)};\n")
    return "".join(out)


def write_dictionary(path: Path, cls: str, entries: Mapping, raw: str = "") -> Path:
    """Write ``entries`` (and ``raw`` text after them) as the OpenFOAM file ``path`` of class
    ``cls`` (``dictionary``, ``volVectorField``, ...), its object named after the file."""
    path.parent.mkdir(parents=True, exist_ok=True)
    header = ("FoamFile\n{\n    version     2.0;\n    format      ascii;\n"
              f"    class       {cls};\n    object      {path.name};\n}}\n")
    path.write_text(header + dictionary_text(entries) + raw)
    return path
