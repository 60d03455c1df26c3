"""A study end to end (its file, :mod:`.config`; the paper's by default): cases through the
store and an executor, then the flight dynamics at each condition
(:func:`~tailless.dynamics.analysis.analyse`), gathered in one :class:`StudyResult` for the
report (:mod:`tailless.report.study_report`)."""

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
from .config import StudyConfig, paper_study
from .executor import check_executor, run_cases
from .plan import (DerivativeSet, DerivativeSweepPoint, DynamicSet, DynamicSweepPoint,
                   EffectorPoint, LevelDerivatives, LevelDynamic, LevelPoint, LevelSweepPoint,
                   SurfacePoint, SweepPoint, TrimCase, condition_cases, cross_check_case,
                   derivative_conditions, dynamic_cases, level_cases, sweep_cases,
                   trim_cases, trimmed_case, vortex_lift_cases)
from .records import SolveRecord, TrimRecord
from .store import ResultsStore


@dataclass(frozen=True)
class CrossCheckResult:
    """The other fidelity's flow derivatives at the cross-check condition: its name, and its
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
    the study file's k), the ``sweep`` along its k sweep (k -> set), and the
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
    """The cheaper fidelities' cases beside the study's (:func:`~.plan.level_cases`): the
    ``solves`` by case, the ``derivatives`` by fidelity (at the cross-check condition), the
    flow derivatives along the derivative sweep, ``sweeps`` {fidelity: {alpha [deg]: set}},
    and for each fidelity that could not run, the ``errors`` saying why (the study goes on
    without it)."""

    solves: dict[LevelPoint, SolveRecord]
    errors: dict[str, str]
    derivatives: dict[str, StabilityDerivatives] = field(default_factory=dict)
    sweeps: dict[str, dict[float, StabilityDerivatives]] = field(default_factory=dict)
    dynamic: dict[str, StabilityDerivatives] = field(default_factory=dict)


@dataclass(frozen=True)
class AugmentationResult:
    """The stability augmentation (LQR, :func:`~tailless.flight_control.augmentation.design_sas`)
    at the ``trim`` (its name) through every control: the ``design``, or None and the
    ``error`` saying why (no feasible trim, or the controls cannot command an axis); the linear
    ``responses`` {(input, "open" | "closed"): Response} to a pitch and a roll doublet
    (DOUBLET)."""

    design: SasDesign | None
    error: str = ""
    responses: dict = field(default_factory=dict)
    trim: str = ""


DOUBLET = (math.radians(1.0), 0.5, 5.0)   # the responses' doublet: 1 deg, 0.5 s each way, 5 s


def _augmentation(aircraft: Aircraft, trims: dict[str, TrimRecord], derivative_sets: dict,
                  analyses: dict, category: str) -> AugmentationResult:
    """The LQR design at the first feasible trim of the study file, where there is one."""
    name = next((n for n, t in trims.items() if t.feasible), None)
    if name is None:
        reasons = "; ".join(f"{n}: {t.reason}" for n, t in trims.items()) or "none asked for"
        return AugmentationResult(None, f"no feasible trim ({reasons})")
    der, lin = derivative_sets[name], analyses[name].linear
    try:
        design = design_sas(lin, effectors(der, aircraft, dict(trims[name].deflections)),
                            "lqr", category)
    except TaillessError as exc:
        return AugmentationResult(None, str(exc), trim=name)
    responses = {}
    for kind, gains in (("pitch", symmetric_pitch_controls(aircraft)),
                        ("roll", antisymmetric_roll_controls(aircraft))):
        if gains:
            for loop, sas in (("open", None), ("closed", design)):
                responses[kind, loop] = linear_response(lin, "doublet", gains, *DOUBLET,
                                                        sas=sas)
    return AugmentationResult(design, "", responses, name)


@dataclass(frozen=True)
class StudyResult:
    """Everything the study computed: its ``config`` (the study file); the ``aircraft``
    (moments about its c.g.), the ``fidelity`` and its solver ``options``; the ``trims`` by
    name; the alpha ``sweep`` (alpha [deg] -> solve), the ``surface`` solve (surface kept),
    the full ``derivative_sets`` by condition or trim name, the ``derivative_sweep`` (alpha
    [deg] -> flow derivatives), the ``effectors`` ((effector, alpha [deg]) -> solve
    deflected, effector "" clean); the ``cross_check``; the cheaper ``levels``; the
    flight-dynamics ``analyses`` by condition name at MIL-F-8785C ``category`` (quasi-steady:
    no alpha-dot or beta-dot terms) and the ``dynamic`` derivatives with the analyses they
    give; the stability ``augmentation``; the stored ``records`` of the cases by case; its
    wall time ``elapsed_s``, the number of ``cases`` and how many came from the store
    (``reused``); the lattice's sweep attached and with vortex lift, ``vortex_lift``
    {(vortex lift, alpha [deg]): solve} (empty where the lattice cannot run or the file does
    not ask)."""

    config: StudyConfig
    aircraft: Aircraft
    fidelity: str
    options: dict
    trims: dict[str, TrimRecord]
    sweep: dict[float, SolveRecord]
    surface: SolveRecord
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
    (mass and inertias by one factor), making a condition without a mass (the paper's) an
    equilibrium. A condition without positive lift keeps the real mass."""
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


@dataclass(frozen=True)
class _Run:
    """What every stage of a study runs its cases with: the store, the executor and the
    progress switch."""

    store: ResultsStore
    workers: int
    scheduler: str | None
    show_progress: bool

    def cases(self, data: dict, cases: list, workers: int | None = None, then=None) -> dict:
        return run_cases(data, cases, self.store, self.workers if workers is None else workers,
                         self.scheduler, self.show_progress, then=then)


def _cross_check(config: StudyConfig, data: dict, fidelity: str, quick: bool, run: _Run
                 ) -> CrossCheckResult:
    """The other fidelity's flow derivatives at the cross-check condition."""
    if not config.cross_check:
        return CrossCheckResult(None, error="the study file asks for none")
    other = cross_check_fidelity(fidelity)
    if other is None:
        return CrossCheckResult(None, error="no other fidelity is registered")
    case = cross_check_case(config, other, _resolution(other, quick))
    try:
        record = run.cases(data, [case], 1)[case.id]
    except TaillessError as exc:
        return CrossCheckResult(other, error=str(exc))
    return CrossCheckResult(other, StabilityDerivatives.from_record(record),
                            record["notes"]["panels"])


def _levels(config: StudyConfig, data: dict, fidelity: str, options: dict, quick: bool,
            run: _Run) -> LevelsResult:
    """The solves of every registered fidelity cheaper than ``fidelity``, each at its own
    study resolution, and the study's own at its ``options`` beside them (from the store
    where the study has solved the same condition); none where there is no cheaper one."""
    study_level = get_fidelity(fidelity).level
    cheaper = [f.name for f in fidelities() if f.level < study_level and config.levels]
    solves, errors, sets, sweeps, dynamic = {}, {}, {}, {}, {}
    for other in cheaper + [fidelity] * bool(cheaper):
        chosen = options if other == fidelity else _resolution(other, quick)
        swept = other in (cheaper[0], fidelity)
        cases = level_cases(config, {other: chosen}, swept)
        try:
            records = run.cases(data, cases, 1)
        except TaillessError as exc:
            errors[other] = str(exc)
            continue
        sets[other] = StabilityDerivatives.from_record(records[LevelDerivatives(other)])
        if swept:
            sweeps[other] = {a: StabilityDerivatives.from_record(
                records[LevelSweepPoint(other, a)]) for a in config.derivative_sweep_deg}
        if LevelDynamic(other) in records:
            dynamic[other] = StabilityDerivatives.from_record(records[LevelDynamic(other)])
        solves.update({case.id: SolveRecord.from_dict(records[case.id]) for case in cases
                       if isinstance(case.id, LevelPoint)})
    return LevelsResult(solves, errors, sets, sweeps, dynamic)


def _vortex_lift(config: StudyConfig, data: dict, quick: bool, run: _Run) -> dict:
    """The lattice's alpha sweep attached and with the Polhamus analogy's vortex lift, at its
    study resolution (empty where it cannot run on the aircraft or the file asks for none)."""
    if not config.vortex_lift:
        return {}
    cases = vortex_lift_cases(config, _resolution("vlm", quick))
    try:
        records = run.cases(data, cases, 1)
    except TaillessError:
        return {}
    return {(c.id.vortex_lift, c.id.alpha_deg): SolveRecord.from_dict(records[c.id])
            for c in cases}


def _mass_groups(config: StudyConfig) -> dict[str, tuple[list[str], list[str]]]:
    """The named conditions and trims by the mass case whose c.g. their moments are taken
    about ("aircraft", first, for the aircraft's own and the balanced masses)."""
    groups: dict[str, tuple[list[str], list[str]]] = {"aircraft": ([], [])}
    for name, point in config.conditions.items():
        key = "aircraft" if point.mass == "balanced" else point.mass
        groups.setdefault(key, ([], []))[0].append(name)
    for name, point in config.trims.items():
        groups.setdefault(point.mass, ([], []))[1].append(name)
    return groups


def _group_aircraft(config: StudyConfig, aircraft: Aircraft, group: str) -> Aircraft:
    """The aircraft with the mass case ``group``, moments about its c.g."""
    return aircraft.replace(mass=config.mass_of(group, aircraft.mass)).about_cg()


def _dynamic_records(config: StudyConfig, aircraft: Aircraft, fidelity: str, options: dict,
                     quick: bool, trims: dict[str, TrimRecord], run: _Run
                     ) -> tuple[str | None, dict, str]:
    """(fidelity, records by case, error): the dynamic derivative cases
    (:func:`~.plan.dynamic_cases`) by :func:`dynamic_fidelity`, at the study's options where
    it is the study's fidelity, else at its own study resolution; no records and the reason
    where the file asks for none, there is no such fidelity or its cases fail (the study goes
    on without them)."""
    if config.dynamic is None:
        return None, {}, "the study file asks for none"
    unsteady = dynamic_fidelity(fidelity)
    if unsteady is None:
        return None, {}, "no registered fidelity has unsteady solutions"
    chosen = options if unsteady == fidelity else _resolution(unsteady, quick)
    conditions = derivative_conditions(config, trims)
    records = {}
    try:
        for group, (names, trim_names) in _mass_groups(config).items():
            mine = {n: c for n, c in conditions.items() if n in names + trim_names}
            cases = [c for c in dynamic_cases(config, unsteady, chosen, conditions)
                     if getattr(c.id, "condition", None) in mine
                     or (group == "aircraft" and isinstance(c.id, DynamicSweepPoint))]
            data = _group_aircraft(config, aircraft, group).to_file_dict()
            records.update(run.cases(data, cases))
    except TaillessError as exc:
        return unsteady, {}, str(exc)
    return unsteady, records, ""


def _check_effectors(config: StudyConfig, aircraft: Aircraft) -> None:
    for name in config.effectors:
        if name not in aircraft.control_names:
            raise InputError("effectors", name, f"a control of {aircraft.name} "
                             f"({', '.join(aircraft.control_names) or 'it has none'})")


def run_study(aircraft: Aircraft, out: str | Path, fidelity: str | None = None,
              workers: int = 2, scheduler: str | None = None, quick: bool = False,
              show_progress: bool = True, category: str | None = None,
              config: StudyConfig | None = None, **settings) -> StudyResult:
    """Run (or resume) the study ``config`` (default: the paper's, :func:`paper_study`, with
    those of its effectors the aircraft has) into ``out``; ``fidelity`` and ``category``
    replace the file's where given; a file's effectors must be controls of the aircraft.
    ``settings``: solver options for every case of the fidelity (:func:`study_options`). An external
    engine's cases (the CFD fidelities) are written under ``out/cfd-cases`` unless the
    settings name a ``cases`` folder, and run one at a time on the local machine (each takes
    every core on its MPI ranks; a ``scheduler`` spreads them over a cluster's workers)."""
    if config is None:   # the paper's study on any aircraft: the effectors it has
        config = paper_study()
        config = config.replace(effectors=tuple(e for e in config.effectors
                                                if e in aircraft.control_names))
    fidelity = fidelity or config.fidelity
    category = category or config.category
    get_fidelity(fidelity)
    if aircraft.mass is None:
        raise InputError("aircraft.mass", None, "mass properties (the study trims the aircraft "
                         "and computes its modes)")
    check_category(category)
    check_executor(workers, scheduler)
    _check_effectors(config, aircraft)
    own = aircraft.about_cg()   # trim, derivatives and modes take moments at the c.g.
    t0 = time.perf_counter()
    options = study_options(fidelity, quick, settings)
    if get_fidelity(fidelity).capabilities.external:
        options.setdefault("cases", str((Path(out) / "cfd-cases").resolve()))
        workers = 1 if scheduler is None else workers
    store = ResultsStore(Path(out) / "results.sqlite")
    run = _Run(store, workers, scheduler, show_progress)
    pitch = symmetric_pitch_controls(own)
    records, trims = {}, {}
    try:
        for group, (names, trim_names) in _mass_groups(config).items():
            data = _group_aircraft(config, aircraft, group).to_file_dict()
            first = trim_cases(config, trim_names, fidelity, options, pitch) if pitch else []
            cases = (sweep_cases(config, fidelity, options) if group == "aircraft" else []) \
                + condition_cases(config, names, fidelity, options)

            def after_trim(case_id, record) -> list:   # the derivatives at a finished trim
                if not isinstance(case_id, TrimCase):
                    return []
                return trimmed_case(config, case_id.name, TrimRecord.from_dict(record),
                                    fidelity, options)
            records.update(run.cases(data, first + cases, then=after_trim))
        for name in config.trims:
            trims[name] = (TrimRecord.from_dict(records[TrimCase(name)]) if pitch else
                           TrimRecord(False, "the aircraft has no symmetric pitch control",
                                      float("nan")))
        own_data = own.to_file_dict()
        cross_check = _cross_check(config, own_data, fidelity, quick, run)
        levels = _levels(config, own_data, fidelity, options, quick, run)
        vortex_lift = _vortex_lift(config, own_data, quick, run)
        unsteady, dynamic_records, dynamic_error = _dynamic_records(
            config, aircraft, fidelity, options, quick, trims, run)
        reused = store.hits
    finally:
        store.close()
    derivative_sets, analyses, dynamic_sets, dynamic_analyses = {}, {}, {}, {}
    for name, cond in derivative_conditions(config, trims).items():
        der = StabilityDerivatives.from_record(records[DerivativeSet(name)])
        point = config.conditions.get(name) or config.trims[name]
        mass = (balanced_mass(own, der, cond) if point.mass == "balanced" else
                config.mass_of(point.mass, aircraft.mass))
        derivative_sets[name] = der
        analyses[name] = analyse(der, mass, cond, category=category, cg_x=mass.cg[0])
        if dynamic_records:
            dynamic_sets[name] = StabilityDerivatives.from_record(
                dynamic_records[DynamicSet(name)])
            dynamic_analyses[name] = analyse(der.with_unsteady(dynamic_sets[name]), mass, cond,
                                             category=category, cg_x=mass.cg[0])
    augmentation = _augmentation(own, trims, derivative_sets, analyses, category)
    dynamic = DynamicResult(unsteady, dynamic_sets,
                            {k: StabilityDerivatives.from_record(
                                dynamic_records[DynamicSweepPoint(k)])
                             for k in config.dynamic.sweep_k} if dynamic_records else {},
                            dynamic_analyses, dynamic_error)
    every = {**records, **dynamic_records}
    return StudyResult(
        config, own, fidelity, options, trims,
        {a: SolveRecord.from_dict(records[SweepPoint(a)]) for a in config.alpha_sweep_deg},
        SolveRecord.from_dict(records[SurfacePoint()]), derivative_sets,
        {a: StabilityDerivatives.from_record(records[DerivativeSweepPoint(a)])
         for a in config.derivative_sweep_deg},
        {(e, a): SolveRecord.from_dict(records[EffectorPoint(e, a)])
         for e in ("",) * bool(config.effectors) + config.effectors
         for a in config.derivative_sweep_deg},
        cross_check, levels, analyses, dynamic, augmentation, category, every,
        time.perf_counter() - t0,
        len(every) + (cross_check.derivatives is not None) + len(levels.solves)
        + len(vortex_lift), reused, vortex_lift)
