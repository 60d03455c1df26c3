"""Aircraft files: YAML (.yaml, .yml), TOML (.toml) and JSON (.json), and AVL (.avl) import.

The file holds :class:`~tailless.geometry.aircraft.Aircraft` as a mapping (its JSON schema:
:func:`aircraft_schema`, or ``tailless schema``) plus ``schema_version`` (currently 1). Angles
are in degrees as ``<field>_deg`` (``twist_deg``, ``limits_deg``); radians under the plain name
are accepted too. A bad file raises an error naming the file, the field, the value and what was
expected.
"""

from __future__ import annotations

import json
import tomllib
from pathlib import Path

import tomli_w
import yaml

from ..errors import FileFormatError, SchemaError
from ..geometry.aircraft import Aircraft
from ..schema import build
from .avl import read_avl
from .avl_export import write_avl
from .avl_mass import read_avl_mass
from .text import read_text

SCHEMA_VERSION = 1
_TEXT_FORMATS = {".yaml": "yaml", ".yml": "yaml", ".toml": "toml", ".json": "json"}


def aircraft_schema() -> dict:
    """JSON schema of the aircraft file (as the models validate it, angles in radians; each
    angle field may instead be given in degrees as ``<name>_deg``)."""
    return Aircraft.model_json_schema()


def load_aircraft(path: str | Path, mass: str | Path | None = None) -> Aircraft:
    """Read an aircraft from a YAML, TOML or JSON file, or import an AVL ``.avl`` file (with
    the ``.mass`` file beside it, :func:`~.avl.read_avl`); ``mass``: an AVL mass file whose
    mass properties replace the file's (its Lunit also scales an ``.avl`` file's lengths)."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix == ".avl":
        return read_avl(path, mass)
    if suffix not in _TEXT_FORMATS:
        raise FileFormatError(f"{path}: unknown aircraft file type '{suffix}'; expected one of "
                              ".yaml, .yml, .toml, .json, .avl")
    text = read_text(path)
    aircraft = aircraft_from_dict(_parse(text, _TEXT_FORMATS[suffix], path), source=str(path))
    if mass is None:
        return aircraft
    return aircraft.model_copy(update={"mass": read_avl_mass(mass)[0]})


def aircraft_from_dict(data, source: str = "aircraft") -> Aircraft:
    """Validate a parsed aircraft mapping (as in a file) into an Aircraft."""
    if not isinstance(data, dict):
        raise SchemaError(source, [f"(top level): got {type(data).__name__}; expected a mapping "
                                   "of aircraft fields"])
    data = dict(data)
    version = data.pop("schema_version", SCHEMA_VERSION)
    if version != SCHEMA_VERSION:
        raise SchemaError(source, [f"schema_version: got {version!r}; expected "
                                   f"{SCHEMA_VERSION}"])
    return build(Aircraft, data, source)


def save_aircraft(aircraft: Aircraft, path: str | Path) -> Path:
    """Write ``aircraft`` as YAML, TOML or JSON (by extension), angles in degrees, or as an
    AVL file (.avl, :mod:`.avl_export`)."""
    path = Path(path)
    if path.suffix.lower() == ".avl":
        return write_avl(aircraft, path)
    kind = _TEXT_FORMATS.get(path.suffix.lower())
    if kind is None:
        raise FileFormatError(f"{path}: cannot save to '{path.suffix}'; expected .yaml, .yml, "
                              ".toml, .json or .avl")
    data = {"schema_version": SCHEMA_VERSION, **_drop_none(aircraft.to_file_dict())}
    if kind == "yaml":
        text = yaml.safe_dump(data, sort_keys=False, default_flow_style=None, width=100)
    elif kind == "toml":
        text = tomli_w.dumps(data)
    else:
        text = json.dumps(data, indent=2)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def _parse(text: str, kind: str, path: Path):
    try:
        if kind == "yaml":
            return yaml.safe_load(text)
        if kind == "toml":
            return tomllib.loads(text)
        return json.loads(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"line {mark.line + 1}, column {mark.column + 1}: " if mark else ""
        raise FileFormatError(f"{path}: {where}not valid YAML ({getattr(exc, 'problem', exc)})"
                              ) from None
    except tomllib.TOMLDecodeError as exc:
        raise FileFormatError(f"{path}: not valid TOML ({exc})") from None
    except json.JSONDecodeError as exc:
        raise FileFormatError(f"{path}: line {exc.lineno}, column {exc.colno}: not valid JSON "
                              f"({exc.msg})") from None


def _drop_none(value):
    """Remove None entries (TOML has no null; absent means default)."""
    if isinstance(value, dict):
        return {k: _drop_none(v) for k, v in value.items() if v is not None}
    if isinstance(value, list):
        return [_drop_none(v) for v in value]
    return value
