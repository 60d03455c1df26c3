"""Golden outputs (issue 20 point 7): the command line's top-level help as a user reads it, and
the shape of `tailless derivatives --json` (its keys and value types) that scripts parse. A
change to either shows here as a diff; rewrite the files on purpose with
``TAILLESS_UPDATE_GOLDEN=1 pytest tests/test_golden.py``."""

import json
import os
from pathlib import Path

from typer.testing import CliRunner

from tailless.cli import app

GOLDEN = Path(__file__).parent / "golden"
UPDATE = os.environ.get("TAILLESS_UPDATE_GOLDEN") == "1"


def _check(name: str, text: str) -> None:
    path = GOLDEN / name
    if UPDATE:
        path.write_text(text)
    assert text == path.read_text(), f"{name} changed (TAILLESS_UPDATE_GOLDEN=1 to accept)"


def _shape(value):
    """The keys and value types of a JSON document, recursively (lists by their first
    item)."""
    if isinstance(value, dict):
        return {k: _shape(v) for k, v in sorted(value.items())}
    if isinstance(value, list):
        return [_shape(value[0])] if value else []
    return type(value).__name__


def test_the_top_level_help_reads_as_it_did():
    result = CliRunner().invoke(app, ["--help"], prog_name="tailless",
                                env={"COLUMNS": "100", "NO_COLOR": "1", "TERM": "dumb"})
    assert result.exit_code == 0
    _check("cli_help.txt", result.output)


def test_the_derivatives_json_keeps_its_shape():
    result = CliRunner().invoke(app, ["derivatives", "--alpha", "2", "--json"])
    assert result.exit_code == 0, result.output
    shape = _shape(json.loads(result.stdout))
    shape["notes"].pop("steps", None)      # the fidelity's steps: their names are its own
    _check("derivatives_json_shape.json", json.dumps(shape, indent=1, sort_keys=True) + "\n")
