"""The paper's study end to end: cases through the store and an executor, then the flight
dynamics at each condition, then the report (:mod:`tailless.report.study_report`)."""

from __future__ import annotations

import math
import time
from pathlib import Path

from ..aero.registry import fidelities, get_fidelity
from ..derivatives.table import StabilityDerivatives
from ..dynamics.handling import check_category, handling_qualities
from ..dynamics.linear import linearize
from ..dynamics.static import static_stability
from ..dynamics.trim import symmetric_pitch_controls
from ..errors import InputError, TaillessError
from ..conditions import G0
from ..geometry.aircraft import Aircraft, MassProperties
from .executor import run_cases
from .paper import cross_check_case, derivative_conditions, study_cases, trim_case
from .store import ResultsStore



def _balanced_mass(aircraft: Aircraft, der: StabilityDerivatives, cond) -> MassProperties:
    """The aircraft's mass properties scaled so that its weight equals the lift at ``cond``
    (mass and inertias by one factor), making the paper's conditions equilibria; the paper
    gives no mass. A condition without positive lift keeps the real mass."""
    lift = der.base["CL"] * cond.dynamic_pressure * aircraft.reference.area
    m = aircraft.mass
    if lift <= 0:
        return m
    k = lift / (m.mass * G0)
    return MassProperties(mass=m.mass * k, Ixx=m.Ixx * k, Iyy=m.Iyy * k, Izz=m.Izz * k,
                          Ixz=m.Ixz * k, cg=m.cg)


def _resolution(fidelity: str, quick: bool) -> dict:
    """The study's mesh size for a fidelity, as it declares it."""
    return dict(get_fidelity(fidelity).study_resolution["quick" if quick else "default"])


def cross_check_fidelity(fidelity: str) -> str | None:
    """The fidelity to set beside the study's: the next cheaper registered one, or, for the
    cheapest, the next dearer; None if there is no other."""
    names = [f.name for f in fidelities()]
    k = names.index(fidelity)
    others = names[:k][-1:] or names[k + 1:k + 2]
    return others[0] if others else None


def study_options(fidelity: str, quick: bool, settings: dict) -> dict:
    """The solver options of the study's cases: the given ``settings``, and the study's mesh
    size unless they give counts of their own; checked at once."""
    fid = get_fidelity(fidelity)
    given = any(k in settings for k in fid.Options.resolution)
    options = {**({} if given else _resolution(fidelity, quick)), **settings}
    fid.options(**options)
    return options


def _cross_check(data: dict, fidelity: str, quick: bool, store, scheduler, show_progress
                 ) -> dict:
    """The other fidelity's flow derivatives at the paper's trim: {"fidelity", "derivatives"
    (a StabilityDerivatives), "panels"}, or {"fidelity", "error"} where that method refuses the
    geometry (the study goes on without it)."""
    other = cross_check_fidelity(fidelity)
    if other is None:
        return {"fidelity": None, "error": "no other fidelity is registered"}
    case = cross_check_case(other, _resolution(other, quick))
    try:
        record = run_cases(data, [case], store, 1, scheduler, show_progress)[case.label]
    except TaillessError as exc:
        return {"fidelity": other, "error": str(exc)}
    return {"fidelity": other, "derivatives": StabilityDerivatives.from_record(record),
            "panels": record["notes"]["panels"]}


def run_study(aircraft: Aircraft, out: str | Path, fidelity: str = "panel", workers: int = 2,
              scheduler: str | None = None, quick: bool = False, show_progress: bool = True,
              category: str = "A", **settings) -> dict:
    """Run (or resume) the study into ``out``; returns everything the report shows.
    ``settings``: solver options for every case of ``fidelity`` (:func:`study_options`)."""
    if aircraft.mass is None:
        raise InputError("aircraft.mass", None, "mass properties (the study trims the aircraft "
                         "and computes its modes)")
    check_category(category)
    aircraft = aircraft.about_cg()   # trim, derivatives and modes take moments at the c.g.
    out = Path(out)
    t0 = time.perf_counter()
    resolution = study_options(fidelity, quick, settings)
    store = ResultsStore(out / "results.sqlite")
    data = aircraft.to_file_dict()
    try:
        pitch = symmetric_pitch_controls(aircraft)
        if pitch is None:
            trim = {"feasible": False, "reason": "the aircraft has no symmetric pitch control",
                    "alpha": math.nan, "deflections": {}, "CL": math.nan, "Cm": math.nan,
                    "iterations": 0}
        else:
            trim = run_cases(data, [trim_case(fidelity, resolution, pitch)], store, 1,
                             scheduler, show_progress)["trim of the aircraft mass"]
        cases = study_cases(aircraft, fidelity, resolution, trim if trim["feasible"] else None)
        results = run_cases(data, cases, store, workers, scheduler, show_progress)
        cross_check = _cross_check(data, fidelity, quick, store, scheduler, show_progress)
        reused = store.hits
    finally:
        store.close()
    dynamics = {}
    for name, cond in derivative_conditions(trim if trim["feasible"] else None).items():
        der = StabilityDerivatives.from_record(results[f"derivatives {name}"])
        a, b = math.degrees(cond.alpha), math.degrees(cond.beta)
        mass = aircraft.mass if name == "our trim" else _balanced_mass(aircraft, der, cond)
        lin = linearize(der, mass, cond)
        modes = lin.modes()
        n_alpha = cond.dynamic_pressure * aircraft.reference.area * der["CL_alpha"] / (
            mass.mass * 9.80665)
        dynamics[name] = {"alpha_deg": a, "beta_deg": b, "derivatives": der, "linear": lin,
                          "mass": mass.mass,
                          "modes": modes, "static": static_stability(der,
                                                                     cg_x=aircraft.mass.cg[0]),
                          "handling": handling_qualities(modes, category, n_alpha=n_alpha)}
    return {"aircraft": aircraft, "fidelity": fidelity, "resolution": resolution,
            "results": results, "trim": trim, "dynamics": dynamics, "category": category,
            "cross_check": cross_check,
            "elapsed_s": time.perf_counter() - t0,
            "cases": len(cases) + (pitch is not None) + ("derivatives" in cross_check),
            "reused": reused}
