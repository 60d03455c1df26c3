"""A study's cases, from its configuration (:class:`~.config.StudyConfig`).

Cases: the alpha sweep; the solve at the surface alpha (its surface kept for the Cp picture and
the VTK file); a full derivative set (every control) at each named condition and at each trim;
the trims of the mass cases; flow derivatives (no controls) at the cross-check condition by
another fidelity; the surface alpha and the effectors' deflections at the levels alpha by every
cheaper fidelity; the dynamic (alpha-dot, beta-dot) derivatives by forced oscillation at every
condition and trim (at the file's k) and along k at one condition, by the study's fidelity
where it has unsteady solutions, else by the cheapest one that has; flow derivatives along the
derivative sweep, and each effector's deflection along it (its effect is the difference to the
clean solve at the same alpha); the lattice's alpha sweep attached and with vortex lift.
Linear models are in level flight (gamma = 0) about each condition's alpha.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..aero.registry import get_fidelity
from ..conditions import FlightCondition
from .cases import Case, CaseId
from .config import StudyConfig
from .records import TrimRecord

TRIM_GUESS_DEG = 2.0   # the trims' starting alpha


@dataclass(frozen=True)
class TrimCase(CaseId):
    """The trim ``name`` of the study file."""

    name: str
    LABEL = "trim {name}"


@dataclass(frozen=True)
class SweepPoint(CaseId):
    """A solve of the alpha sweep at ``alpha_deg``."""

    alpha_deg: float
    LABEL = "sweep alpha {alpha_deg:g}"


@dataclass(frozen=True)
class SurfacePoint(CaseId):
    """The solve at the surface alpha, its surface kept."""

    LABEL = "surface"


@dataclass(frozen=True)
class DerivativeSet(CaseId):
    """The full derivative set (every control) at a named condition or trim of the study."""

    condition: str
    LABEL = "derivatives {condition}"


@dataclass(frozen=True)
class DerivativeSweepPoint(CaseId):
    """Flow derivatives (no controls) at ``alpha_deg`` of the derivative sweep."""

    alpha_deg: float
    LABEL = "derivative sweep alpha {alpha_deg:g}"


@dataclass(frozen=True)
class EffectorPoint(CaseId):
    """A solve with ``effector`` at the study's effector deflection at ``alpha_deg`` (""
    clean: the reference of the effectors' increments, the alpha sweep's solve where that has
    the alpha, from the store)."""

    effector: str
    alpha_deg: float
    LABEL = "{effector} deflected, alpha {alpha_deg:g}"


@dataclass(frozen=True)
class DynamicSet(CaseId):
    """Flow and dynamic (alpha-dot, beta-dot) derivatives at a named condition or trim, by
    forced oscillation at the study's k."""

    condition: str
    LABEL = "dynamic derivatives {condition}"


@dataclass(frozen=True)
class DynamicSweepPoint(CaseId):
    """Flow and dynamic derivatives at the dynamic sweep's condition at reduced frequency
    ``k``."""

    k: float
    LABEL = "dynamic derivatives sweep, k {k:g}"


@dataclass(frozen=True)
class CrossCheck(CaseId):
    """Flow derivatives at the cross-check condition by another ``fidelity``."""

    fidelity: str
    LABEL = "derivatives cross-check, {fidelity}"


@dataclass(frozen=True)
class LevelPoint(CaseId):
    """A solve by a ``fidelity`` cheaper than the study's, to set beside the study's own: at
    ``alpha_deg``, clean (``effector`` "") or with ``effector`` deflected."""

    fidelity: str
    effector: str
    alpha_deg: float
    LABEL = "{fidelity} {effector} alpha {alpha_deg:g}"


@dataclass(frozen=True)
class LevelDerivatives(CaseId):
    """The full derivative set at the cross-check condition by a ``fidelity`` cheaper than the
    study's (or the study's own: its derivative set there, from the store), for the
    trade-off between the levels."""

    fidelity: str
    LABEL = "{fidelity} derivatives for the trade-off"


@dataclass(frozen=True)
class LevelDynamic(CaseId):
    """The dynamic derivatives (alpha-dot, beta-dot; the file's k) at the cross-check
    condition by a level with unsteady solutions, for the trade-off."""

    fidelity: str
    LABEL = "{fidelity} dynamic derivatives for the trade-off"


@dataclass(frozen=True)
class LevelSweepPoint(CaseId):
    """Flow derivatives (no controls) by a cheaper ``fidelity`` at ``alpha_deg`` of the
    derivative sweep: the cheap level of the fused derivatives beside the study's sweep."""

    fidelity: str
    alpha_deg: float
    LABEL = "{fidelity} derivative sweep alpha {alpha_deg:g}"


@dataclass(frozen=True)
class VortexLiftPoint(CaseId):
    """The lattice's solve at ``alpha_deg`` of the sweep with the Polhamus leading-edge
    suction analogy (``vortex_lift``) or attached, where attached flow stops being credible."""

    vortex_lift: bool
    alpha_deg: float
    LABEL = "vlm vortex lift {vortex_lift} alpha {alpha_deg:g}"


def _deflected(config: StudyConfig, effector: str) -> dict:
    return {effector: math.radians(config.effector_deflection_deg)} if effector else {}


def level_cases(config: StudyConfig, levels: dict[str, dict], swept: bool) -> list[Case]:
    """The cases of the cheaper ``levels`` (fidelity name -> its options) beside the study's:
    the full derivative set at the cross-check condition (and its dynamic derivatives where
    the file asks for them and the level has unsteady solutions), flow derivatives along the
    derivative sweep where ``swept``, and solves at the surface alpha and at the levels alpha
    clean and with each effector deflected."""
    at = config.point_condition(config.cross_check_condition)
    cases = [Case.make(LevelDerivatives(fidelity), "derivatives", at, fidelity, options)
             for fidelity, options in levels.items()]
    if config.dynamic is not None:
        cases += [Case.make(LevelDynamic(fidelity), "derivatives", at, fidelity, options,
                            controls=(), dynamic=config.dynamic.k)
                  for fidelity, options in levels.items()
                  if get_fidelity(fidelity).capabilities.unsteady]
    cases += [Case.make(LevelSweepPoint(fidelity, a), "derivatives", config.flight_condition(a),
                        fidelity, options, controls=())
              for fidelity, options in levels.items() if swept
              for a in config.derivative_sweep_deg]
    for fidelity, options in levels.items():
        cases.append(Case.make(LevelPoint(fidelity, "", config.surface_alpha), "solve",
                               config.flight_condition(config.surface_alpha), fidelity,
                               options))
        for effector in ("",) + config.effectors:
            cases.append(Case.make(LevelPoint(fidelity, effector, config.levels_alpha),
                                   "solve", config.flight_condition(
                                       config.levels_alpha,
                                       deflections=_deflected(config, effector)),
                                   fidelity, options))
    return list({case.id: case for case in cases}.values())   # surface alpha = levels alpha


def vortex_lift_cases(config: StudyConfig, options: dict) -> list[Case]:
    """The lattice's alpha sweep attached and with vortex lift, with its ``options``."""
    return [Case.make(VortexLiftPoint(v, a), "solve", config.flight_condition(a), "vlm",
                      {**options, "vortex_lift": v})
            for v in (False, True) for a in config.alpha_sweep_deg]


def derivative_conditions(config: StudyConfig, trims: dict[str, TrimRecord]
                          ) -> dict[str, FlightCondition]:
    """The conditions of the study's derivative sets: the named conditions, and each trim
    that is feasible (at its alpha and deflections)."""
    out = {name: config.point_condition(name) for name in config.conditions}
    for name, trim in trims.items():
        if trim.feasible:
            out[name] = config.flight_condition(math.degrees(trim.alpha), 0.0,
                                                config.trims[name],
                                                deflections=dict(trim.deflections))
    return out


def trim_cases(config: StudyConfig, names, fidelity: str, options: dict,
               pitch: dict) -> list[Case]:
    """The trims ``names`` of the study file."""
    return [Case.make(TrimCase(name), "trim",
                      config.flight_condition(TRIM_GUESS_DEG, 0.0, config.trims[name]),
                      fidelity, options, pitch=pitch) for name in names]


def cross_check_case(config: StudyConfig, fidelity: str, options: dict) -> Case:
    """Flow derivatives (no controls) at the cross-check condition by ``fidelity``, the
    method the study does not use, to set beside the study's own there."""
    return Case.make(CrossCheck(fidelity), "derivatives",
                     config.point_condition(config.cross_check_condition), fidelity, options,
                     controls=())


def dynamic_cases(config: StudyConfig, fidelity: str, options: dict,
                  conditions: dict[str, FlightCondition]) -> list[Case]:
    """The dynamic derivatives by ``fidelity`` (one with unsteady solutions) at the
    ``conditions`` of the derivative sets (the file's k) and along its k sweep at one."""
    k = config.dynamic.k
    cases = [Case.make(DynamicSet(name), "derivatives", cond, fidelity, options, controls=(),
                       dynamic=k) for name, cond in conditions.items()]
    at = conditions[config.dynamic_sweep_condition]
    return cases + [Case.make(DynamicSweepPoint(k), "derivatives", at, fidelity, options,
                              controls=(), dynamic=k) for k in config.dynamic.sweep_k]


def condition_cases(config: StudyConfig, names, fidelity: str, options: dict) -> list[Case]:
    """The derivative sets at the named conditions ``names``."""
    return [Case.make(DerivativeSet(name), "derivatives", config.point_condition(name),
                      fidelity, options) for name in names]


def trimmed_case(config: StudyConfig, name: str, trim: TrimRecord, fidelity: str,
                 options: dict) -> list[Case]:
    """The derivative set at the trim ``name``'s alpha and deflections (none where it is
    infeasible)."""
    cond = derivative_conditions(config, {name: trim}).get(name)
    return [] if cond is None else [Case.make(DerivativeSet(name), "derivatives", cond,
                                              fidelity, options)]


def sweep_cases(config: StudyConfig, fidelity: str, options: dict) -> list[Case]:
    """The cases that need neither a trim nor a mass: the alpha sweep, the surface solve, the
    derivative sweep and the effectors along it."""
    cond = config.flight_condition
    cases = [Case.make(SweepPoint(a), "solve", cond(a), fidelity, options)
             for a in config.alpha_sweep_deg]
    cases.append(Case.make(SurfacePoint(), "solve", cond(config.surface_alpha), fidelity,
                           options, keep_surface=True))
    for a in config.derivative_sweep_deg:
        cases.append(Case.make(DerivativeSweepPoint(a), "derivatives", cond(a), fidelity,
                               options, controls=()))
    for effector in ("",) * bool(config.effectors) + config.effectors:   # "": clean
        for a in config.derivative_sweep_deg:
            cases.append(Case.make(EffectorPoint(effector, a), "solve",
                                   cond(a, deflections=_deflected(config, effector)),
                                   fidelity, options))
    return cases
