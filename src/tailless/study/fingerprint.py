"""A fingerprint of the code that computes stored results, part of every case's store key.

It hashes each module's syntax tree with its docstrings removed (comments are not in the
tree), so a documentation change keeps stored results while any change to what runs, even a
renamed variable, computes them afresh. The report and the command line only present results;
their modules are left out (:data:`PRESENTATION`).
"""

from __future__ import annotations

import ast
import functools
import hashlib
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1]
PRESENTATION = ("report", "cli.py")   # package paths that do not compute stored results


@functools.cache
def code_fingerprint() -> str:
    """:func:`fingerprint_of` this package, computed once per process."""
    return fingerprint_of(PACKAGE)


def fingerprint_of(root: str | Path) -> str:
    """SHA-256 over the path and the docstring-free syntax tree of every computing module of
    the package whose folder is ``root``."""
    root = Path(root)
    digest = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        relative = path.relative_to(root)
        if relative.parts[0] in PRESENTATION:
            continue
        digest.update(relative.as_posix().encode())
        digest.update(ast.dump(without_docstrings(ast.parse(path.read_bytes()))).encode())
    return digest.hexdigest()


def without_docstrings(tree: ast.Module) -> ast.Module:
    """``tree`` with the docstring of the module and of every class and function removed (an
    emptied body keeps a ``pass``)."""
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            body = node.body
            if (body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant)
                    and isinstance(body[0].value.value, str)):
                node.body = body[1:] or [ast.Pass()]
    return tree
