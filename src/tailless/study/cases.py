"""Study cases: one unit of work each (a solve, a derivative set, a trim), keyed for the store.

A case is plain data, so it can travel to a worker process or a Dask cluster; ``run_case``
rebuilds the aircraft from its file form and does the work. The key is the SHA-256 of the
canonical JSON of everything that determines the answer: the aircraft definition, the case
(kind, condition, fidelity, mesh and solver options), the version and the fingerprint of the
code that computes (:mod:`.fingerprint`), so that a changed solver never serves results stored
by the old one, while a documentation change keeps them.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import asdict, dataclass, field

from ..conditions import FlightCondition
from ..version import __version__
from .fingerprint import code_fingerprint

KINDS = ("solve", "derivatives", "trim")


@dataclass(frozen=True)
class Case:
    """kind: solve | derivatives | trim; label: a readable name; condition: the flight
    condition in file form (degrees); fidelity; options: mesh and solver settings."""

    kind: str
    label: str
    condition: dict
    fidelity: str
    options: dict = field(default_factory=dict)

    @classmethod
    def make(cls, kind: str, label: str, condition: FlightCondition, fidelity: str,
             **options) -> "Case":
        if kind not in KINDS:
            raise ValueError(f"case kind: got {kind!r}; expected one of {KINDS}")
        return cls(kind, label, condition.to_file_dict(), fidelity, options)

    def flight_condition(self) -> FlightCondition:
        return FlightCondition(**self.condition)

    def key(self, aircraft_data: dict) -> str:
        payload = {"aircraft": aircraft_data, "case": {k: v for k, v in asdict(self).items()
                                                       if k != "label"},
                   "version": __version__, "code": code_fingerprint()}
        text = json.dumps(payload, sort_keys=True, default=float)
        return hashlib.sha256(text.encode()).hexdigest()


def run_case(aircraft_data: dict, case: Case) -> dict:
    """Do the work of one case and return JSON-able results (runs in a worker). BLAS runs on
    one thread in every executor: threaded LAPACK rounds differently with its thread count,
    and the results must not depend on which executor ran the case (the cases themselves run
    in parallel)."""
    from threadpoolctl import threadpool_limits
    with threadpool_limits(limits=1, user_api="blas"):
        return _run_case(aircraft_data, case)


def _run_case(aircraft_data: dict, case: Case) -> dict:
    from ..aero.solve import solve
    from ..derivatives.compute import derivatives
    from ..dynamics.trim import trim
    from ..io.files import aircraft_from_dict

    aircraft = aircraft_from_dict(dict(aircraft_data), source="study aircraft")
    cond = case.flight_condition()
    opts = dict(case.options)
    if case.kind == "solve":
        keep_surface = opts.pop("keep_surface", False)
        res = solve(aircraft, cond, case.fidelity, **opts)
        out = {"coefficients": res.coefficients.to_dict(), "CL_trefftz": res.loading.CL,
               "settings": _plain(res.settings), "diagnostics": res.diagnostics.to_dict(),
               "timings": res.timings}
        if keep_surface:
            out["loading"] = {k: getattr(res.loading, k).tolist() for k in ("y", "cl",
                                                                            "c_cl_cref")}
            if "cp" in res.surface:
                out["cp"] = res.surface["cp"].tolist()
        return out
    if case.kind == "derivatives":
        der = derivatives(aircraft, cond, case.fidelity, **opts)
        return der.to_dict()
    pitch = opts.pop("pitch")
    result = trim(aircraft, cond, pitch=pitch, fidelity=case.fidelity, **opts)
    return {"feasible": result.feasible, "reason": result.reason, "alpha": result.alpha,
            "deflections": result.deflections, "CL": result.CL, "Cm": result.Cm,
            "iterations": result.iterations}


def _plain(d: dict) -> dict:
    return json.loads(json.dumps(d, default=lambda v: v.item() if hasattr(v, "item") else str(v)))
