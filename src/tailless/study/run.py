"""The paper's study end to end: cases through the store and an executor, then the flight
dynamics at each condition (:func:`~tailless.dynamics.analysis.analyse`), gathered in one
:class:`StudyResult` for the report (:mod:`tailless.report.study_report`)."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from pathlib import Path

from ..aero.registry import fidelities, get_fidelity
from ..conditions import G0
from ..derivatives.table import StabilityDerivatives
from ..dynamics.analysis import FlightAnalysis, analyse
from ..dynamics.handling import check_category
from ..errors import InputError, TaillessError
from ..flight_control.allocation import effectors
from ..flight_control.augmentation import SasDesign, design_sas
from ..flight_control.responses import linear_response
from ..geometry.aircraft import (Aircraft, MassProperties, antisymmetric_roll_controls,
                                 symmetric_pitch_controls)
from .cases import CaseId
from .executor import check_executor, run_cases
from .paper import (DERIVATIVE_SWEEP_DEG, DYNAMIC_SWEEP_K, EFFECTORS, SWEEP_DEG, DerivativeSet,
                    DerivativeSweepPoint, DynamicSet, DynamicSweepPoint, EffectorPoint,
                    LevelPoint, SweepPoint, Table2Point, TrimCase, cross_check_case,
                    derivative_conditions, dynamic_cases, level_cases, study_cases, trim_case,
                    trimmed_cases, vortex_lift_cases)
from .records import SolveRecord, TrimRecord
from .store import ResultsStore


@dataclass(frozen=True)
class CrossCheckResult:
    """The other fidelity's flow derivatives at the paper's trim: its name, and its
    ``derivatives`` with the ``panels`` they were computed on, or the ``error`` that stopped it
    (the study goes on without it)."""

    fidelity: str | None
    derivatives: StabilityDerivatives | None = None
    panels: int | None = None
    error: str = ""


@dataclass(frozen=True)
class DynamicResult:
    """The dynamic derivatives: the ``fidelity`` that gave them (None: no registered fidelity
    has unsteady solutions), the ``sets`` by condition name (flow and dynamic derivatives at
    the paper's DYNAMIC_K), the ``sweep`` at the paper's trim (k -> set), and the
    flight-dynamics ``analyses`` by condition with the study's derivatives and these sets'
    alpha-dot and beta-dot terms; all empty, and the ``error`` saying why, where they could
    not be computed."""

    fidelity: str | None
    sets: dict[str, StabilityDerivatives]
    sweep: dict[float, StabilityDerivatives]
    analyses: dict[str, FlightAnalysis]
    error: str = ""


@dataclass(frozen=True)
class LevelsResult:
    """The cheaper fidelities' solves beside the study's (:func:`~.paper.level_cases`): the
    ``solves`` by case, and for each fidelity that could not run, the ``errors`` saying why
    (the study goes on without it)."""

    solves: dict[LevelPoint, SolveRecord]
    errors: dict[str, str]


@dataclass(frozen=True)
class AugmentationResult:
    """The stability augmentation (LQR, :func:`~tailless.flight_control.augmentation.design_sas`)
    at our trim through every control: the ``design``, or None and the ``error`` saying why
    (no feasible trim, or the controls cannot command an axis); the linear ``responses``
    {(input, "open" | "closed"): Response} to a pitch and a roll doublet (DOUBLET)."""

    design: SasDesign | None
    error: str = ""
    responses: dict = field(default_factory=dict)


DOUBLET = (math.radians(1.0), 0.5, 5.0)   # the responses' doublet: 1 deg, 0.5 s each way, 5 s


def _augmentation(aircraft: Aircraft, trim: TrimRecord, derivative_sets: dict,
                  analyses: dict, category: str) -> AugmentationResult:
    """The LQR design at our trim (the aircraft's own mass), where it is feasible."""
    if "our trim" not in analyses:
        return AugmentationResult(None, f"no feasible trim ({trim.reason})")
    der = derivative_sets["our trim"]
    lin = analyses["our trim"].linear
    try:
        design = design_sas(lin, effectors(der, aircraft, dict(trim.deflections)), "lqr",
                            category)
    except TaillessError as exc:
        return AugmentationResult(None, str(exc))
    responses = {}
    for name, gains in (("pitch", symmetric_pitch_controls(aircraft)),
                        ("roll", antisymmetric_roll_controls(aircraft))):
        if gains:
            for loop, sas in (("open", None), ("closed", design)):
                responses[name, loop] = linear_response(lin, "doublet", gains, *DOUBLET,
                                                        sas=sas)
    return AugmentationResult(design, "", responses)


@dataclass(frozen=True)
class StudyResult:
    """Everything the study computed: the ``aircraft`` (moments about its c.g.), the
    ``fidelity`` and its solver ``options``; the ``trim`` of its mass; the alpha ``sweep``
    (alpha [deg] -> solve), the ``table2`` solve (surface kept), the full ``derivative_sets``
    by condition name, the ``derivative_sweep`` (alpha [deg] -> flow derivatives), the
    ``effectors`` ((effector, alpha [deg]) -> solve at its 30-deg deflection); the
    ``cross_check``; the cheaper ``levels``; the flight-dynamics ``analyses`` by condition
    name at MIL-F-8785C ``category`` (quasi-steady: no alpha-dot or beta-dot terms) and the
    ``dynamic`` derivatives with the analyses they give; the stability ``augmentation`` at our
    trim; the stored ``records`` of those cases (the trim's and the cross-check's apart) by
    case; its wall time ``elapsed_s``, the number of ``cases`` and how many came from the
    store (``reused``); the lattice's sweep attached and with vortex lift, ``vortex_lift``
    {(vortex lift, alpha [deg]): solve} (empty where the lattice cannot run)."""

    aircraft: Aircraft
    fidelity: str
    options: dict
    trim: TrimRecord
    sweep: dict[float, SolveRecord]
    table2: SolveRecord
    derivative_sets: dict[str, StabilityDerivatives]
    derivative_sweep: dict[float, StabilityDerivatives]
    effectors: dict[tuple[str, float], SolveRecord]
    cross_check: CrossCheckResult
    levels: LevelsResult
    analyses: dict[str, FlightAnalysis]
    dynamic: DynamicResult
    augmentation: AugmentationResult
    category: str
    records: dict[CaseId, dict]
    elapsed_s: float
    cases: int
    reused: int
    vortex_lift: dict = field(default_factory=dict)


def balanced_mass(aircraft: Aircraft, der: StabilityDerivatives, cond) -> MassProperties:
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


def dynamic_fidelity(fidelity: str) -> str | None:
    """The fidelity of the study's dynamic derivatives: its own where it has unsteady
    solutions, else the cheapest registered one that has; None if none has."""
    if get_fidelity(fidelity).capabilities.unsteady:
        return fidelity
    return next((f.name for f in fidelities() if f.capabilities.unsteady), None)


def study_options(fidelity: str, quick: bool, settings: dict) -> dict:
    """The solver options of the study's cases: the given ``settings``, and the study's mesh
    size unless they give counts of their own; checked at once."""
    fid = get_fidelity(fidelity)
    given = any(k in settings for k in fid.Options.resolution)
    options = {**({} if given else _resolution(fidelity, quick)), **settings}
    fid.options(**options)
    return options


def _cross_check(data: dict, fidelity: str, quick: bool, store, scheduler, show_progress
                 ) -> CrossCheckResult:
    """The other fidelity's flow derivatives at the paper's trim (:class:`CrossCheckResult`)."""
    other = cross_check_fidelity(fidelity)
    if other is None:
        return CrossCheckResult(None, error="no other fidelity is registered")
    case = cross_check_case(other, _resolution(other, quick))
    try:
        record = run_cases(data, [case], store, 1, scheduler, show_progress)[case.id]
    except TaillessError as exc:
        return CrossCheckResult(other, error=str(exc))
    return CrossCheckResult(other, StabilityDerivatives.from_record(record),
                            record["notes"]["panels"])


def _levels(data: dict, aircraft: Aircraft, fidelity: str, quick: bool, store, scheduler,
            show_progress) -> LevelsResult:
    """The solves of every registered fidelity cheaper than ``fidelity`` beside its own, each
    at its own study resolution."""
    study_level = get_fidelity(fidelity).level
    solves, errors = {}, {}
    for other in (f.name for f in fidelities() if f.level < study_level):
        cases = level_cases(aircraft, {other: _resolution(other, quick)})
        try:
            records = run_cases(data, cases, store, 1, scheduler, show_progress)
        except TaillessError as exc:
            errors[other] = str(exc)
            continue
        solves.update({case.id: SolveRecord.from_dict(records[case.id]) for case in cases})
    return LevelsResult(solves, errors)


def _vortex_lift(data: dict, quick: bool, store, scheduler, show_progress) -> dict:
    """The lattice's alpha sweep attached and with the Polhamus analogy's vortex lift, at its
    study resolution (empty where it cannot run on the aircraft)."""
    cases = vortex_lift_cases(_resolution("vlm", quick))
    try:
        records = run_cases(data, cases, store, 1, scheduler, show_progress)
    except TaillessError:
        return {}
    return {(c.id.vortex_lift, c.id.alpha_deg): SolveRecord.from_dict(records[c.id])
            for c in cases}


def _dynamic_records(data: dict, fidelity: str, options: dict, quick: bool, trim: TrimRecord,
                     store, workers, scheduler, show_progress) -> tuple[str | None, dict, str]:
    """(fidelity, records by case, error): the dynamic derivative cases
    (:func:`~.paper.dynamic_cases`) by :func:`dynamic_fidelity`, at the study's options where
    it is the study's fidelity, else at its own study resolution; no records and the reason
    where there is no such fidelity or its cases fail (the study goes on without them)."""
    unsteady = dynamic_fidelity(fidelity)
    if unsteady is None:
        return None, {}, "no registered fidelity has unsteady solutions"
    chosen = options if unsteady == fidelity else _resolution(unsteady, quick)
    try:
        return unsteady, run_cases(data, dynamic_cases(unsteady, chosen, trim), store, workers,
                                   scheduler, show_progress), ""
    except TaillessError as exc:
        return unsteady, {}, str(exc)


def run_study(aircraft: Aircraft, out: str | Path, fidelity: str = "panel", workers: int = 2,
              scheduler: str | None = None, quick: bool = False, show_progress: bool = True,
              category: str = "A", **settings) -> StudyResult:
    """Run (or resume) the study into ``out``. ``settings``: solver options for every case of
    ``fidelity`` (:func:`study_options`). An external engine's cases (the CFD fidelities) are
    written under ``out/cfd-cases`` unless the settings name a ``cases`` folder, and run one
    at a time on the local machine (each takes every core on its MPI ranks; a ``scheduler``
    spreads them over a cluster's workers)."""
    if aircraft.mass is None:
        raise InputError("aircraft.mass", None, "mass properties (the study trims the aircraft "
                         "and computes its modes)")
    check_category(category)
    check_executor(workers, scheduler)
    aircraft = aircraft.about_cg()   # trim, derivatives and modes take moments at the c.g.
    t0 = time.perf_counter()
    options = study_options(fidelity, quick, settings)
    if get_fidelity(fidelity).capabilities.external:
        options.setdefault("cases", str((Path(out) / "cfd-cases").resolve()))
        workers = 1 if scheduler is None else workers
    store = ResultsStore(Path(out) / "results.sqlite")
    data = aircraft.to_file_dict()
    try:
        pitch = symmetric_pitch_controls(aircraft)
        first = [trim_case(fidelity, options, pitch)] if pitch is not None else []
        cases = study_cases(aircraft, fidelity, options)   # beside the trim, which goes first

        def after_trim(case_id, record) -> list:
            if case_id != TrimCase():
                return []
            followers = trimmed_cases(fidelity, options, TrimRecord.from_dict(record))
            cases.extend(followers)
            return followers
        records = run_cases(data, first + cases, store, workers, scheduler, show_progress,
                            then=after_trim)
        trim = (TrimRecord.from_dict(records[first[0].id]) if first else
                TrimRecord(False, "the aircraft has no symmetric pitch control", float("nan")))
        cross_check = _cross_check(data, fidelity, quick, store, scheduler, show_progress)
        levels = _levels(data, aircraft, fidelity, quick, store, scheduler, show_progress)
        vortex_lift = _vortex_lift(data, quick, store, scheduler, show_progress)
        unsteady, dynamic_records, dynamic_error = _dynamic_records(
            data, fidelity, options, quick, trim, store, workers, scheduler, show_progress)
        reused = store.hits
    finally:
        store.close()
    derivative_sets, analyses, dynamic_sets, dynamic_analyses = {}, {}, {}, {}
    for name, cond in derivative_conditions(trim).items():
        der = StabilityDerivatives.from_record(records[DerivativeSet(name)])
        mass = aircraft.mass if name == "our trim" else balanced_mass(aircraft, der, cond)
        derivative_sets[name] = der
        analyses[name] = analyse(der, mass, cond, category=category, cg_x=aircraft.mass.cg[0])
        if dynamic_records:
            dynamic_sets[name] = StabilityDerivatives.from_record(
                dynamic_records[DynamicSet(name)])
            dynamic_analyses[name] = analyse(der.with_unsteady(dynamic_sets[name]), mass, cond,
                                             category=category, cg_x=aircraft.mass.cg[0])
    augmentation = _augmentation(aircraft, trim, derivative_sets, analyses, category)
    dynamic = DynamicResult(unsteady, dynamic_sets,
                            {k: StabilityDerivatives.from_record(
                                dynamic_records[DynamicSweepPoint(k)])
                             for k in DYNAMIC_SWEEP_K} if dynamic_records else {},
                            dynamic_analyses, dynamic_error)
    present = [e for e in EFFECTORS if e in aircraft.control_names]
    return StudyResult(
        aircraft, fidelity, options, trim,
        {a: SolveRecord.from_dict(records[SweepPoint(a)]) for a in SWEEP_DEG},
        SolveRecord.from_dict(records[Table2Point()]), derivative_sets,
        {a: StabilityDerivatives.from_record(records[DerivativeSweepPoint(a)])
         for a in DERIVATIVE_SWEEP_DEG},
        {(e, a): SolveRecord.from_dict(records[EffectorPoint(e, a)])
         for e in present for a in DERIVATIVE_SWEEP_DEG},
        cross_check, levels, analyses, dynamic, augmentation, category,
        {**records, **dynamic_records},
        time.perf_counter() - t0, len(cases) + (pitch is not None)
        + (cross_check.derivatives is not None) + len(levels.solves) + len(dynamic_records)
        + len(vortex_lift), reused, vortex_lift)

