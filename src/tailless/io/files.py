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

from ..atomic import write_atomic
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
    aircraft = aircraft_from_dict(read_mapping(path), source=str(path))
    if mass is None:
        return aircraft
    return aircraft.model_copy(update={"mass": read_avl_mass(mass)[0]})


def read_mapping(path: str | Path):
    """The parsed content of a YAML, TOML or JSON file (an aircraft or a study file), its
    size checked (:func:`_check_size`); an unknown suffix or bad syntax names the file."""
    path = Path(path)
    kind = _TEXT_FORMATS.get(path.suffix.lower())
    if kind is None:
        raise FileFormatError(f"{path}: unknown file type '{path.suffix}'; expected one of "
                              ".yaml, .yml, .toml, .json")
    return _parse(read_text(path), kind, path)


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
    return write_atomic(path, text)


MAX_NODES = 100_000   # values in an aircraft file, counted through YAML's aliases (the ICE 101's
MAX_DEPTH = 32        # file: 234 values, 6 levels); a 350-byte alias bomb holds 9^7 = 4.8e6


def _parse(text: str, kind: str, path: Path):
    try:
        if kind == "yaml":
            data = yaml.safe_load(text)
        elif kind == "toml":
            data = tomllib.loads(text)
        else:
            data = json.loads(text)
    except RecursionError:
        raise FileFormatError(f"{path}: nested too deep to read (an aircraft file is a few "
                              f"levels deep; at most {MAX_DEPTH})") from None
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
    _check_size(data, path)
    return data


def _check_size(data, path: Path) -> None:
    """Refuse parsed data of more than MAX_NODES values or MAX_DEPTH levels (counted as
    expanded: YAML's aliases repeat what they name), before any of it is validated."""
    count, stack = 0, [(data, 0)]
    while stack:
        value, depth = stack.pop()
        count += 1
        if count > MAX_NODES or depth > MAX_DEPTH:
            what = (f"more than {MAX_NODES:,} values" if count > MAX_NODES else
                    f"nested more than {MAX_DEPTH} levels deep")
            raise FileFormatError(f"{path}: {what} (YAML aliases counted as what they repeat); "
                                  "an aircraft or study file is far smaller")
        if isinstance(value, dict):
            stack.extend((v, depth + 1) for v in value.values())
        elif isinstance(value, list):
            stack.extend((v, depth + 1) for v in value)


def _drop_none(value):
    """Remove None entries (TOML has no null; absent means default)."""
    if isinstance(value, dict):
        return {k: _drop_none(v) for k, v in value.items() if v is not None}
    if isinstance(value, list):
        return [_drop_none(v) for v in value]
    return value
