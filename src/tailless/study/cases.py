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
from dataclasses import asdict, dataclass, field, fields
from typing import ClassVar

from ..conditions import FlightCondition
from ..version import __version__
from .fingerprint import code_fingerprint

KINDS = ("solve", "derivatives", "trim")
REQUESTS = {"solve": ("keep_surface",), "derivatives": ("controls", "dynamic"),
            "trim": ("pitch",)}


@dataclass(frozen=True)
class CaseId:
    """What a case is within its study: a frozen (hashable) dataclass per kind of case, whose
    ``LABEL`` formats its fields into the ``label`` people and the store read."""

    LABEL: ClassVar[str]

    @property
    def label(self) -> str:
        return self.LABEL.format(**{f.name: getattr(self, f.name) for f in fields(self)})


@dataclass(frozen=True)
class Case:
    """One unit of work: ``kind`` (solve | derivatives | trim), the ``condition`` in file form
    (degrees), the ``fidelity``, its solver ``options``, and the ``request`` of the kind beyond
    them (a solve's ``keep_surface``, the ``controls`` of a derivative set and its ``dynamic``
    reduced frequency, a trim's ``pitch`` gains); ``id`` says what it is in its study and is
    not part of its key."""

    id: CaseId
    kind: str
    condition: dict
    fidelity: str
    options: dict = field(default_factory=dict)
    request: dict = field(default_factory=dict)

    @classmethod
    def make(cls, case_id: CaseId, kind: str, condition: FlightCondition, fidelity: str,
             options: dict, **request) -> "Case":
        if kind not in KINDS:
            raise ValueError(f"case kind: got {kind!r}; expected one of {KINDS}")
        unknown = set(request) - set(REQUESTS[kind])
        if unknown:
            raise ValueError(f"{kind} case: got {sorted(unknown)}; expected only "
                             f"{REQUESTS[kind]}")
        return cls(case_id, kind, condition.to_file_dict(), fidelity, dict(options), request)

    @property
    def label(self) -> str:
        return self.id.label

    def flight_condition(self) -> FlightCondition:
        return FlightCondition(**self.condition)

    def key(self, aircraft_data: dict) -> str:
        payload = {"aircraft": aircraft_data, "case": {k: v for k, v in asdict(self).items()
                                                       if k != "id"},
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
    from .records import SolveRecord, TrimRecord

    aircraft = aircraft_from_dict(dict(aircraft_data), source="study aircraft")
    cond = case.flight_condition()
    if case.kind == "solve":
        res = solve(aircraft, cond, case.fidelity, **case.options)
        return SolveRecord.of(res, case.request.get("keep_surface", False)).to_dict()
    if case.kind == "derivatives":
        der = derivatives(aircraft, cond, case.fidelity, controls=case.request.get("controls"),
                          dynamic=case.request.get("dynamic"), **case.options)
        return der.to_dict()
    result = trim(aircraft, cond, pitch=case.request["pitch"], fidelity=case.fidelity,
                  **case.options)
    return TrimRecord.of(result).to_dict()

