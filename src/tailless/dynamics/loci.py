"""Root loci of the open-loop modes against the flight speed and the c.g. position, each point
its own trim: at every value the aircraft is trimmed (:func:`~.trim.trim`, its symmetric pitch
controls), its derivatives are taken at that trim and its modes found (:func:`~.modes.modes` of
:func:`~.linear.linearize`), so the locus is the aircraft's, not one linear model's rescaled.

Moving the c.g. moves the moment reference point with it and keeps the inertia about the c.g.
(a ballast shift of small mass); the speed changes at the condition's air (its density and
temperature).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from ..conditions import FlightCondition
from ..derivatives.compute import derivatives
from ..errors import InputError
from ..geometry.aircraft import Aircraft
from .linear import linearize
from .modes import ModeSet, modes
from .trim import trim

VARIABLES = {"speed": "speed [m/s]", "cg_x": "c.g. x [m] (geometry axes, aft)"}


@dataclass(frozen=True)
class LocusPoint:
    """One value of the ``variable`` (``value``: m/s or m): the trimmed ``alpha`` [rad] and
    deflections, and the ``modes``; or None and the ``reason`` where no trim exists."""

    value: float
    alpha: float
    deflections: dict
    modes: ModeSet | None
    reason: str = ""


def root_locus_of(aircraft: Aircraft, condition: FlightCondition, variable: str,
                  values: Sequence[float], fidelity: str = "vlm",
                  pitch: dict | None = None,
                  progress: Callable[[int, int, str], None] | None = None,
                  **settings) -> list[LocusPoint]:
    """The modes of ``aircraft`` (with mass properties) trimmed at each of ``values`` of
    ``variable`` ("speed" [m/s] or "cg_x" [m]) at ``condition``'s air (its speed where the
    c.g. moves), at ``fidelity`` (module docstring). ``progress(done, total, step)`` before
    each point; ``settings``: the fidelity's solver options."""
    if variable not in VARIABLES:
        raise InputError("variable", variable, " or ".join(f"'{v}'" for v in VARIABLES))
    if aircraft.mass is None:
        raise InputError("aircraft.mass", None, "mass properties (each point is a trim)")
    values = [float(v) for v in values]
    if not values or not all(math.isfinite(v) for v in values):
        raise InputError("values", values, "finite numbers")
    if variable == "speed" and min(values) <= 0:
        raise InputError("values", values, "speeds above 0 m/s")
    out = []
    for k, value in enumerate(values):
        if progress:
            progress(k, len(values), f"{variable} {value:g}")
        if variable == "speed":
            ac, cond = aircraft.about_cg(), condition.replace(speed=value)
        else:
            cg = (value, *aircraft.mass.cg[1:])
            mass = aircraft.mass.model_copy(update={"cg": cg})
            ac, cond = aircraft.model_copy(update={"mass": mass}).about_cg(), condition
        found = trim(ac, cond, pitch=pitch, fidelity=fidelity, **settings)
        if not found.feasible:
            out.append(LocusPoint(value, found.alpha, found.deflections, None, found.reason))
            continue
        der = derivatives(ac, found.condition, fidelity, **settings)
        out.append(LocusPoint(value, found.alpha, found.deflections,
                              modes(linearize(der, ac.mass, found.condition))))
    if progress:
        progress(len(values), len(values), "done")
    return out
