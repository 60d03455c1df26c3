"""An aerodynamic database (:mod:`tailless.derivatives.database`) built as stored cases: every
derivative set and solve of its plan is a case of the results store (keyed by the aircraft,
the case and the code, :mod:`.cases`), run by the study's executors (a local pool or a Dask
cluster), so an interrupted build resumes where it stopped and a second build of the same
tables, or of tables sharing points, computes only what is new.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from ..conditions import FlightCondition
from ..derivatives.database import AeroDatabase, plan_database
from ..derivatives.table import StabilityDerivatives
from ..geometry.aircraft import Aircraft
from .cases import Case, CaseId
from .executor import run_cases
from .records import SolveRecord
from .store import ResultsStore


@dataclass(frozen=True)
class DatabaseRates(CaseId):
    """The derivative set (no controls) of a database's alpha column (``k`` None), or its
    dynamic derivatives at reduced frequency ``k``."""

    alpha_deg: float
    k: float | None = None
    LABEL = "database derivatives alpha {alpha_deg:.6g} k {k}"


@dataclass(frozen=True)
class DatabasePoint(CaseId):
    """A database solve: the static table's (``control`` "") or a control's."""

    control: str
    alpha_deg: float
    second_deg: float      # beta, or the control's deflection
    LABEL = "database {control} alpha {alpha_deg:.6g} at {second_deg:.6g}"


def stored_database(aircraft: Aircraft, condition: FlightCondition, out: str | Path,
                    fidelity: str = "vlm", alpha=None, beta=None, controls: dict | None = None,
                    pitch: dict | None = None, dynamic=(), workers: int = 1,
                    scheduler: str | None = None, show_progress: bool = True,
                    **settings) -> AeroDatabase:
    """:func:`~tailless.derivatives.database.database`'s tables (the same arguments), each of
    their solves a case of the results store ``out/results.sqlite`` run by ``workers`` local
    processes or the Dask ``scheduler``; ``settings``: the fidelity's solver options."""
    plan = plan_database(aircraft, condition, fidelity, alpha, beta, controls, pitch, dynamic)
    deg = math.degrees
    rate_cases = [Case.make(DatabaseRates(deg(c.alpha)), "derivatives", c, plan.fidelity,
                            settings, controls=()) for c in plan.derivative_conditions()]
    dynamic_cases = {k: [Case.make(DatabaseRates(deg(c.alpha), k), "derivatives", c,
                                   plan.fidelity, settings, controls=(), dynamic=k)
                         for c in plan.derivative_conditions()] for k in plan.dynamic}
    static_cases = [Case.make(DatabasePoint("", deg(c.alpha), deg(c.beta)), "solve", c,
                              plan.fidelity, settings) for c in plan.static_conditions()]
    control_cases = {name: [Case.make(DatabasePoint(name, deg(c.alpha),
                                                    deg(c.deflections[name])), "solve", c,
                                      plan.fidelity, settings)
                            for c in plan.control_conditions(name)] for name in plan.grids}
    every = rate_cases + static_cases + [c for cases in control_cases.values() for c in cases]
    every += [c for cases in dynamic_cases.values() for c in cases]
    Path(out).mkdir(parents=True, exist_ok=True)
    store = ResultsStore(Path(out) / "results.sqlite")
    try:
        records = run_cases(aircraft.to_file_dict(), every, store, workers, scheduler,
                            show_progress)
        reused = store.hits
    finally:
        store.close()

    def coefficients(cases):
        return [SolveRecord.from_dict(records[c.id]).coefficients for c in cases]
    def bodies(cases):
        return [StabilityDerivatives.from_record(records[c.id]).body for c in cases]
    return plan.assemble(bodies(rate_cases), coefficients(static_cases),
                         {name: coefficients(cases) for name, cases in control_cases.items()},
                         {"settings": dict(settings), "cases": len(every), "reused": reused},
                         {k: bodies(cases) for k, cases in dynamic_cases.items()})
