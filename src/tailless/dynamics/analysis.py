"""The flight-dynamics analysis at one condition: linear model, modes, static criteria and
handling qualities, from a derivative set and the mass properties."""

from __future__ import annotations

from dataclasses import dataclass

from ..conditions import G0, FlightCondition
from ..derivatives.table import StabilityDerivatives
from ..geometry.aircraft import MassProperties
from .handling import Verdict, handling_qualities
from .linear import LinearModel, linearize
from .modes import ModeSet
from .static import StaticStability, static_stability


@dataclass(frozen=True)
class FlightAnalysis:
    """What :func:`analyse` finds: the reference ``condition`` and ``mass``, the
    ``derivatives``, the ``linear`` model, its ``modes``, the ``static`` criteria, the MIL-F-8785C
    ``handling`` verdicts of ``category``, and ``n_alpha``, the load factor per radian of alpha
    [g/rad] of the CAP criterion."""

    condition: FlightCondition
    mass: MassProperties
    derivatives: StabilityDerivatives
    linear: LinearModel
    modes: ModeSet
    static: StaticStability
    handling: list[Verdict]
    category: str
    n_alpha: float


def analyse(derivatives: StabilityDerivatives, mass: MassProperties,
            condition: FlightCondition, gamma: float = 0.0, category: str = "A",
            cg_x: float | None = None, thrust: str = "constant", speed_terms: bool = True,
            apparent_mass=None, g: float = G0) -> FlightAnalysis:
    """Linearize about ``condition`` (speed, density) at flight-path angle ``gamma`` [rad] with
    the ``thrust`` model, the ``speed_terms``, ``apparent_mass`` and gravity ``g`` as
    :func:`~tailless.dynamics.linear.linearize` takes them, name the modes, check the static
    criteria with the static margin about ``cg_x`` [m] (default the c.g. of ``mass``), and
    grade the modes for ``category``, n/alpha = q S CL_alpha / (m g)."""
    lin = linearize(derivatives, mass, condition, gamma=gamma, thrust=thrust,
                    speed_terms=speed_terms, apparent_mass=apparent_mass, g=g)
    found = lin.modes()
    static = static_stability(derivatives, cg_x=mass.cg[0] if cg_x is None else cg_x)
    n_alpha = condition.dynamic_pressure * derivatives.reference.area * \
        derivatives["CL_alpha"] / (mass.mass * g)
    return FlightAnalysis(condition, mass, derivatives, lin, found, static,
                          handling_qualities(found, category, n_alpha=n_alpha), category,
                          n_alpha)
