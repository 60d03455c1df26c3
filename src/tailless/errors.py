"""Errors raised for bad input: each names the field, the value and what was expected."""

from __future__ import annotations


SHOWN = 120        # characters of a bad value an error message repeats
SHOWN_PROBLEMS = 12  # bad fields a schema error lists


def shown(value: object) -> str:
    """``repr(value)``, cut to SHOWN characters (a 10^400 integer or a megabyte string in a
    file is named, not printed)."""
    text = repr(value)
    if len(text) <= SHOWN:
        return text
    return f"{text[:SHOWN - 20]}... ({len(text):,} characters)"


class TaillessError(Exception):
    """Base class of every error tailless raises on purpose."""


class InputError(TaillessError, ValueError):
    """A user-supplied value is invalid.

    The message always has the form ``<field>: got <value>; expected <what>``.
    """

    def __init__(self, field: str, value: object, expected: str):
        self.field = field
        self.value = value
        self.expected = expected
        super().__init__(f"{field}: got {shown(value)}; expected {expected}")


class CaseFailed(TaillessError):
    """An external engine's case failed (mesh, divergence, no convergence, time limit): its
    ``folder``, the ``reason`` and the ``tail`` of its log."""

    def __init__(self, folder, reason: str, tail: str = ""):
        self.folder, self.reason, self.tail = folder, reason, tail
        super().__init__(f"case {folder}: {reason}" + (f"\n{tail}" if tail else ""))


class MeshError(TaillessError):
    """A mesh fails a quality or topology check (watertightness, orientation, degeneracy)."""


class FileFormatError(TaillessError, ValueError):
    """An aircraft or geometry file cannot be read; the message names the file and the line or
    field."""


class SchemaError(TaillessError, ValueError):
    """Structured input (an aircraft file or dict) fails its schema; one line per bad field."""

    def __init__(self, source: str, problems: list[str]):
        self.source = source
        self.problems = problems
        listed = problems[:SHOWN_PROBLEMS] + ([f"... and {len(problems) - SHOWN_PROBLEMS} more"]
                                              if len(problems) > SHOWN_PROBLEMS else [])
        super().__init__(f"{source}: invalid input\n  " + "\n  ".join(listed))
