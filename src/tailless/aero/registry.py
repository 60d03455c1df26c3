"""The fidelity registry: every fidelity once, by name.

A built-in fidelity is a subpackage of :mod:`tailless.aero` whose ``__init__`` defines
``FIDELITY``, a :class:`~tailless.aero.base.Fidelity` (or ``FIDELITIES``, several that share
the package's code); the registry finds those packages on
first use, so adding a fidelity touches its own package and nothing else. Code outside the
package registers its own with :func:`register_fidelity`.
"""

from __future__ import annotations

import functools
import importlib
import inspect
import pkgutil

from ..errors import InputError
from .base import Fidelity

_REGISTERED: dict[str, Fidelity] = {}
_FOUND = {"built-ins": False}


def register_fidelity(fidelity: Fidelity) -> Fidelity:
    """Add ``fidelity`` under its name (refused if the name is taken); returns it."""
    _load_built_ins()
    if not isinstance(fidelity, Fidelity):
        raise InputError("fidelity", type(fidelity).__name__, "a tailless.aero.base.Fidelity")
    if fidelity.name in _REGISTERED:
        raise InputError("fidelity", fidelity.name, "a name not registered yet (registered: "
                         f"{', '.join(_REGISTERED)})")
    _REGISTERED[fidelity.name] = fidelity
    return fidelity


def fidelities() -> tuple[Fidelity, ...]:
    """Every registered fidelity, from the cheapest level up."""
    _load_built_ins()
    return tuple(sorted(_REGISTERED.values(), key=lambda f: (f.level, f.name)))


def fidelity_names() -> tuple[str, ...]:
    return tuple(f.name for f in fidelities())


def get_fidelity(name: str | Fidelity) -> Fidelity:
    """The registered fidelity called ``name`` (a Fidelity passes through)."""
    if isinstance(name, Fidelity):
        return name
    _load_built_ins()
    if name not in _REGISTERED:
        raise InputError("fidelity", name, f"one of {', '.join(fidelity_names())}")
    return _REGISTERED[name]


def in_fidelity_threads(compute):
    """Decorator: ``compute`` (a function with a ``fidelity`` argument) runs in that
    fidelity's :meth:`~tailless.aero.base.Fidelity.threads`."""
    signature = inspect.signature(compute)
    default = signature.parameters["fidelity"].default

    @functools.wraps(compute)
    def run(*args, **kwargs):
        given = signature.bind_partial(*args, **kwargs).arguments.get("fidelity", default)
        with get_fidelity(given).threads():
            return compute(*args, **kwargs)
    return run


def _load_built_ins() -> None:
    """Import every subpackage of tailless.aero once and register its FIDELITY (or
    FIDELITIES)."""
    if _FOUND["built-ins"]:
        return
    _FOUND["built-ins"] = True
    package = importlib.import_module(__package__)
    for info in pkgutil.iter_modules(package.__path__):
        if info.ispkg:
            module = importlib.import_module(f"{__package__}.{info.name}")
            one = getattr(module, "FIDELITY", None)
            for found in getattr(module, "FIDELITIES", (one,) if one is not None else ()):
                _REGISTERED.setdefault(found.name, found)
