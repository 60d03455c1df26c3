"""Validated, immutable value objects and their file form.

Every value object of the aircraft model is a frozen pydantic model (:class:`FrozenModel`):
fields are checked on construction, unknown fields are refused, and the objects are hashable
and comparable. Inside, angles are radians. In files (YAML/TOML/JSON) an angle field ``twist``
is written ``twist_deg`` in degrees; either spelling is accepted on input. Fields are marked as
angles with ``Annotated[..., ANGLE]``.
"""

from __future__ import annotations

import math
from contextvars import ContextVar
from typing import Any

from pydantic import BaseModel, ConfigDict, ValidationError, model_validator

from .errors import SchemaError, shown

ANGLE = "angle"  # metadata marker: this field is an angle (radians inside, degrees in files)


def _convert(value: Any, factor: float, digits: int | None = None) -> Any:
    """Scale a number, or the numbers of a sequence or mapping; round to ``digits`` decimals
    when given."""
    if isinstance(value, dict):
        return {k: _convert(v, factor, digits) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return type(value)(_convert(v, factor, digits) for v in value)
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        try:
            scaled = value * factor
        except OverflowError:
            raise ValueError(f"got a number of {len(str(value)):,} digits; expected an "
                             "angle in degrees") from None
        return round(scaled, digits) if digits is not None else scaled
    return value


_BUILDING = ContextVar("tailless_models_being_built", default=0)


class FrozenModel(BaseModel):
    """Immutable, validated value object (see module docstring)."""

    model_config = ConfigDict(frozen=True, extra="forbid", arbitrary_types_allowed=False,
                              allow_inf_nan=False)

    def __init__(self, **data):
        """Validate ``data``; a failure is one :class:`~tailless.errors.SchemaError` (the
        package's own error, a line per bad field), not pydantic's, where this is the outermost
        model being built (models built inside another's validation leave their errors to it,
        which places them by field)."""
        depth = _BUILDING.get()
        token = _BUILDING.set(depth + 1)
        try:
            super().__init__(**data)
        except ValidationError as err:
            if depth:
                raise
            raise SchemaError(type(self).__name__, validation_problems(err)) from None
        finally:
            _BUILDING.reset(token)

    def replace(self, **changes):
        """A copy with ``changes`` (field names, or ``<angle>_deg``), validated again: pydantic's
        ``model_copy(update=...)`` is not (a negative reference area would pass it and flip
        every coefficient's sign)."""
        data = {name: getattr(self, name) for name in type(self).model_fields
                if name not in changes and f"{name}_deg" not in changes}
        return type(self)(**data, **changes)

    @classmethod
    def angle_fields(cls) -> tuple[str, ...]:
        return tuple(n for n, f in cls.model_fields.items() if ANGLE in f.metadata)

    @model_validator(mode="before")
    @classmethod
    def _degrees_in(cls, data: Any) -> Any:
        if not isinstance(data, dict):
            return data
        data = dict(data)
        for name in cls.angle_fields():
            key = f"{name}_deg"
            if key in data:
                if name in data:
                    raise ValueError(f"give either '{name}' (rad) or '{key}' (deg), not both")
                data[name] = _convert(data.pop(key), math.pi / 180.0)
        return data

    def to_file_dict(self) -> dict[str, Any]:
        """Plain dict for files: nested models expanded, angles in degrees as ``<name>_deg``."""
        out: dict[str, Any] = {}
        angles = self.angle_fields()
        for name in type(self).model_fields:
            value = _plain(getattr(self, name))
            if name in angles:
                # 12 decimals of a degree: 30.0, not 29.999999999999996 (1e-14 rad)
                out[f"{name}_deg"] = _convert(value, 180.0 / math.pi, digits=12)
            else:
                out[name] = value
        return out


def _plain(value: Any) -> Any:
    if isinstance(value, FrozenModel):
        return value.to_file_dict()
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value


def validation_problems(err: ValidationError) -> list[str]:
    """One line per problem: ``field.path: got VALUE; why``."""
    lines = []
    errors = err.errors()
    for e in errors:
        if e["type"] == "too_short" and any(o["loc"][:len(e["loc"])] == e["loc"]
                                            and len(o["loc"]) > len(e["loc"]) for o in errors):
            continue   # a sequence short only because an item inside it failed: said there
        msg = e["msg"].removeprefix("Value error, ")
        if not e["loc"]:   # a whole-object check: its message names the fields itself
            lines.append(f"{err.title}: {msg}")
            continue
        path = ".".join(str(p) for p in e["loc"])
        got = e.get("input")
        if isinstance(got, dict):
            got = "{" + ", ".join(list(map(str, got))[:6]) + "}"
        lines.append(f"{path}: got {shown(got)}; {msg}")
    return lines


def problem_text(exc: ValueError) -> str:
    """A model's validation failure as :func:`validation_problems` lines joined (any other
    ValueError as its message)."""
    if isinstance(exc, ValidationError):
        return "; ".join(validation_problems(exc))
    if isinstance(exc, SchemaError):
        return "; ".join(exc.problems)
    return str(exc)


def build(model: type[FrozenModel], data: Any, source: str = "") -> Any:
    """Construct ``model`` from ``data``; a validation failure becomes one readable SchemaError."""
    token = _BUILDING.set(_BUILDING.get() + 1)   # the models built inside report through it
    try:
        return model.model_validate(data)
    except ValidationError as err:
        raise SchemaError(source or model.__name__, validation_problems(err)) from None
    finally:
        _BUILDING.reset(token)
