"""The paper's study (Park et al. 2017, Sec. V and Tables 2-9) as cases.

Atmosphere: the SARL tunnel condition of Table 3 (M 0.3, rho 1.10557 kg/m^3, T 287.371 K).
Cases: an alpha sweep -4 to 30 deg (2-deg steps); the Table 2 condition (alpha 3.76 deg,
surface kept for the Cp picture and the VTK file); full derivative sets (every control) at the
paper's trim (alpha 1.63 deg), climb (9.97 deg) and sideslip (3.76 deg, beta 5 deg) conditions
and at our own trim; flow derivatives (no controls) at the paper's trim by the other fidelity,
as a cross-check; the Table 2 condition and the effectors' 30-deg deflections at 4 deg by every
cheaper fidelity, to set the levels side by side; the dynamic (alpha-dot, beta-dot) derivatives
by forced oscillation at those four conditions (k = DYNAMIC_K) and along reduced frequency at
the paper's trim, by the study's fidelity where it has unsteady solutions, else by the cheapest
one that has; derivatives without controls along alpha (0 to 28 deg, 4-deg steps); 30-deg
deflections of the right AMT, DLEF and SSD along that alpha range (their effect is the
difference to the sweep's clean solve at the same alpha); and the trim of the aircraft's mass
at the paper's speed (symmetric elevons). The paper gives no flight-path angle and no mass, so
every linear model is linearized in level flight (gamma = 0) about the condition's alpha, with
the aircraft's mass and inertias scaled so that weight equals lift there (our own trim keeps
the real mass).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..conditions import FlightCondition
from ..units import deg
from .cases import Case, CaseId
from .records import TrimRecord

SARL = dict(mach=0.3, density=1.10557, temperature=287.371)
PAPER_CONDITIONS = {"trim": (1.63, 0.0), "climb": (9.97, 0.0), "sideslip": (3.76, 5.0)}
SWEEP_DEG = tuple(float(a) for a in np.arange(-4.0, 30.1, 2.0))
DERIVATIVE_SWEEP_DEG = tuple(float(a) for a in np.arange(0.0, 28.1, 4.0))
EFFECTORS = ("amt_right", "dlef_right", "ssd_right")
EFFECTOR_DEFLECTION_DEG = 30.0
CROSS_CHECK = "trim"   # the condition at which the other fidelity's derivatives are computed
LEVELS_ALPHA = 4.0     # [deg] where the cheaper levels' effector increments are set beside the
                       # study's (a point of the alpha sweep and of the effector sweep)
TABLE2_ALPHA = 3.76
DYNAMIC_K = 0.05       # reduced frequency w c / 2V of the dynamic derivatives: the paper's short
                       # periods (0.50 and 1.54 1/s) are k 0.021 and 0.066 on the ICE 101 at M 0.3
DYNAMIC_SWEEP_K = (0.02, 0.05, 0.1, 0.2, 0.5, 1.0)   # the dynamic derivatives' k sweep, at trim


# the paper's numbers: Tables 2, 6, 7 and 9 and the modes of Sec. V
PAPER = {
    "table2": {"panel": {"CN": 0.122787, "CA": -0.0005133},
               "Euler": {"CN": 0.122184, "CA": -0.0044026},
               "RANS": {"CN": 0.123002, "CA": 0.0030484}},
    "table6": {"panel": {"Cm_zero_lift": 0.000490843, "Cm_alpha": -0.0003982},
               "RANS": {"Cm_zero_lift": 0.000632694, "Cm_alpha": -0.02043265}},
    "table7_trim_rans": {"CA": 0.00247919, "CN": 0.0419428, "Cm": -0.00056505},
    "table9_climb_rans": {"CA": -0.0184432, "CN": 0.383961, "Cm": -0.0103034},
    "modes": {"trim": "short period zeta 0.4852, frequency 0.4988 1/s; phugoid divergent "
                      "(0.0098 1/s)",
              "climb": "short period zeta 0.4981, frequency 1.5362 1/s; phugoid divergent "
                       "(0.0767 1/s)",
              "sideslip": "Dutch roll stable (eigenvalue -0.7487); spiral zeta 0.1709 at "
                          "0.2199 1/s; roll mode divergent (0.4803 1/s)"},
}


def is_paper_aircraft(aircraft) -> bool:
    """Whether ``aircraft`` is one of the built-in ICE 101 models (by its name), beside which
    the report sets the paper's numbers; another aircraft's report leaves them out."""
    return aircraft.name.startswith("ICE 101")


def condition(alpha_deg: float, beta_deg: float = 0.0, **changes) -> FlightCondition:
    return FlightCondition(alpha=deg(alpha_deg), beta=deg(beta_deg), **SARL, **changes)


# -- the study's cases, by what they are ------------------------------------------------------
@dataclass(frozen=True)
class TrimCase(CaseId):
    """The trim of the aircraft's mass at the paper's speed."""

    LABEL = "trim of the aircraft mass"


@dataclass(frozen=True)
class SweepPoint(CaseId):
    """A solve of the alpha sweep at ``alpha_deg``."""

    alpha_deg: float
    LABEL = "sweep alpha {alpha_deg:g}"


@dataclass(frozen=True)
class Table2Point(CaseId):
    """The solve at the paper's Table 2 condition, its surface kept."""

    LABEL = "table 2"


@dataclass(frozen=True)
class DerivativeSet(CaseId):
    """The full derivative set (every control) at a named condition of the study."""

    condition: str
    LABEL = "derivatives {condition}"


@dataclass(frozen=True)
class DerivativeSweepPoint(CaseId):
    """Flow derivatives (no controls) at ``alpha_deg`` of the derivative sweep."""

    alpha_deg: float
    LABEL = "derivative sweep alpha {alpha_deg:g}"


@dataclass(frozen=True)
class EffectorPoint(CaseId):
    """A solve with ``effector`` at EFFECTOR_DEFLECTION_DEG at ``alpha_deg``."""

    effector: str
    alpha_deg: float
    LABEL = "{effector} " + f"{EFFECTOR_DEFLECTION_DEG:g}" + " alpha {alpha_deg:g}"


@dataclass(frozen=True)
class DynamicSet(CaseId):
    """Flow and dynamic (alpha-dot, beta-dot) derivatives at a named condition, by forced
    oscillation at DYNAMIC_K."""

    condition: str
    LABEL = "dynamic derivatives {condition}"


@dataclass(frozen=True)
class DynamicSweepPoint(CaseId):
    """Flow and dynamic derivatives at the paper's trim at reduced frequency ``k``."""

    k: float
    LABEL = "dynamic derivatives trim, k {k:g}"


@dataclass(frozen=True)
class CrossCheck(CaseId):
    """Flow derivatives at the paper's trim by another ``fidelity``."""

    fidelity: str
    LABEL = f"derivatives {CROSS_CHECK}, " + "{fidelity} cross-check"


@dataclass(frozen=True)
class LevelPoint(CaseId):
    """A solve by a ``fidelity`` cheaper than the study's, to set beside the study's own: at
    ``alpha_deg``, clean (``effector`` "") or with ``effector`` at EFFECTOR_DEFLECTION_DEG."""

    fidelity: str
    effector: str
    alpha_deg: float
    LABEL = "{fidelity} {effector} alpha {alpha_deg:g}"


def level_cases(aircraft, levels: dict[str, dict]) -> list[Case]:
    """The solves of the cheaper ``levels`` (fidelity name -> its options) beside the study's:
    the Table 2 condition, and LEVELS_ALPHA clean and with each of the paper's effectors the
    aircraft has at its 30-deg deflection."""
    names = set(aircraft.control_names)
    cases = []
    for fidelity, options in levels.items():
        cases.append(Case.make(LevelPoint(fidelity, "", TABLE2_ALPHA), "solve",
                               condition(TABLE2_ALPHA), fidelity, options))
        for effector in ("",) + tuple(e for e in EFFECTORS if e in names):
            defl = {effector: math.radians(EFFECTOR_DEFLECTION_DEG)} if effector else {}
            cases.append(Case.make(LevelPoint(fidelity, effector, LEVELS_ALPHA), "solve",
                                   condition(LEVELS_ALPHA, deflections=defl), fidelity,
                                   options))
    return cases


@dataclass(frozen=True)
class VortexLiftPoint(CaseId):
    """The lattice's solve at ``alpha_deg`` of the sweep with the Polhamus leading-edge
    suction analogy (``vortex_lift``) or attached, where attached flow stops being credible."""

    vortex_lift: bool
    alpha_deg: float
    LABEL = "vlm vortex lift {vortex_lift} alpha {alpha_deg:g}"


def vortex_lift_cases(options: dict) -> list[Case]:
    """The lattice's sweep (SWEEP_DEG) attached and with vortex lift, with its ``options``."""
    return [Case.make(VortexLiftPoint(v, a), "solve", condition(a), "vlm",
                      {**options, "vortex_lift": v}) for v in (False, True) for a in SWEEP_DEG]


def derivative_conditions(trim: TrimRecord) -> dict[str, FlightCondition]:
    """The conditions of the study's derivative sets: the paper's three, and 'our trim' at a
    feasible ``trim`` (its alpha and deflections)."""
    out = {name: condition(a, b) for name, (a, b) in PAPER_CONDITIONS.items()}
    if trim.feasible:
        out["our trim"] = condition(math.degrees(trim.alpha),
                                    deflections=dict(trim.deflections))
    return out


def trim_case(fidelity: str, options: dict, pitch: dict) -> Case:
    return Case.make(TrimCase(), "trim", condition(2.0), fidelity, options, pitch=pitch)


def cross_check_case(fidelity: str, options: dict) -> Case:
    """Flow derivatives (no controls) at the paper's trim condition by ``fidelity``, the
    method the study does not use, to set beside the study's own there."""
    a, b = PAPER_CONDITIONS[CROSS_CHECK]
    return Case.make(CrossCheck(fidelity), "derivatives", condition(a, b), fidelity, options,
                     controls=())


def dynamic_cases(fidelity: str, options: dict, trim: TrimRecord) -> list[Case]:
    """The dynamic derivatives by ``fidelity`` (one with unsteady solutions) at the conditions
    of the derivative sets (k = DYNAMIC_K) and along DYNAMIC_SWEEP_K at the paper's trim."""
    cases = [Case.make(DynamicSet(name), "derivatives", cond, fidelity, options, controls=(),
                       dynamic=DYNAMIC_K) for name, cond in derivative_conditions(trim).items()]
    return cases + [Case.make(DynamicSweepPoint(k), "derivatives",
                              condition(*PAPER_CONDITIONS["trim"]), fidelity, options,
                              controls=(), dynamic=k) for k in DYNAMIC_SWEEP_K]


def trimmed_cases(fidelity: str, options: dict, trim: TrimRecord) -> list[Case]:
    """The cases that take the trim's result: the derivatives at our trim, at its alpha with
    its deflections (none where the trim is infeasible)."""
    return [Case.make(DerivativeSet(name), "derivatives", cond, fidelity, options)
            for name, cond in derivative_conditions(trim).items()
            if name not in PAPER_CONDITIONS]


def study_cases(aircraft, fidelity: str, options: dict) -> list[Case]:
    """Every case of the study that does not need the trim's result (all but the trim and
    :func:`trimmed_cases`), so they can run beside the trim."""
    cases = [Case.make(SweepPoint(a), "solve", condition(a), fidelity, options)
             for a in SWEEP_DEG]
    cases.append(Case.make(Table2Point(), "solve", condition(TABLE2_ALPHA), fidelity, options,
                           keep_surface=True))
    for name, (a, b) in PAPER_CONDITIONS.items():
        cases.append(Case.make(DerivativeSet(name), "derivatives", condition(a, b), fidelity,
                               options))
    for a in DERIVATIVE_SWEEP_DEG:
        cases.append(Case.make(DerivativeSweepPoint(a), "derivatives", condition(a), fidelity,
                               options, controls=()))
    names = set(aircraft.control_names)
    for effector in (e for e in EFFECTORS if e in names):
        for a in DERIVATIVE_SWEEP_DEG:
            defl = {effector: math.radians(EFFECTOR_DEFLECTION_DEG)}
            cases.append(Case.make(EffectorPoint(effector, a), "solve",
                                   condition(a, deflections=defl), fidelity, options))
    return cases
