"""An aerodynamic database at two fidelities in one (issue 21): the cheap database everywhere,
its static table (body-axis CX..Cn over alpha and beta) corrected by a few solves of an
expensive fidelity (panel or lattice by Euler or RANS) through the co-kriging of
:mod:`tailless.derivatives.fusion`, the expensive points chosen where the fused table is
least certain or, given a mass and flight conditions, where an error of the table's size
would move the modes there most, under a budget of cases or of CPU hours; the rate and Mach
tables likewise from a few expensive derivative sets where asked. Each expensive solve is a
case of the results store (resumable; a second build with a larger budget runs only the new
points); points held out of the fit are solved too and compared with the fused prediction,
per coefficient. The control tables stay the cheap level's, and so does a coefficient
constant in the cheap tables (zero by symmetry; the notes say which).
"""

from __future__ import annotations

import math
import time
import warnings
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
from scipy.optimize import linear_sum_assignment

from ..aero.registry import get_fidelity
from ..conditions import FlightCondition
from ..derivatives.database import RATES, AeroDatabase
from ..derivatives.fusion import START, TINY, fuse_adaptively, uncertainty
from ..derivatives.table import COEFFICIENTS, StabilityDerivatives
from ..dynamics.analysis import analyse
from ..dynamics.linear import linearize
from ..errors import InputError
from ..geometry.aircraft import Aircraft, MassProperties
from .cases import Case, CaseId
from .executor import run_cases
from .records import SolveRecord
from .store import ResultsStore


SETTLED = 1e-4   # a change of the modes (relative, mode_effect) below which the table's
                 # uncertainty no longer moves them: the next point goes where it is largest
                 # (a choice)


@dataclass(frozen=True)
class FusionRates(CaseId):
    """An expensive derivative set (no controls) of a fused database at ``alpha_deg``."""

    alpha_deg: float
    LABEL = "fusion rates alpha {alpha_deg:.6g}"


@dataclass(frozen=True)
class FusionPoint(CaseId):
    """An expensive solve of a fused database at (``alpha_deg``, ``beta_deg``)."""

    alpha_deg: float
    beta_deg: float
    LABEL = "fusion point alpha {alpha_deg:.6g} beta {beta_deg:.6g}"


def fused_database(cheap: AeroDatabase, aircraft: Aircraft, condition: FlightCondition,
                   out: str | Path, expensive: str = "euler", budget: int = 6,
                   max_hours: float | None = None, held_out=(), show_progress: bool = True,
                   modes_at=(), mass: MassProperties | None = None, rate_budget: int = 0,
                   **settings) -> AeroDatabase:
    """``cheap`` (built for ``aircraft`` at ``condition``'s air and deflections) with its
    static table fused with solves by ``expensive`` (its solver ``settings``): at most
    ``budget`` expensive points (at least 3) among the table's nodes, fewer where their CPU
    time (a solve's wall time times its ranks, a derivative set's CPU time; stored ones
    counted) passes ``max_hours``; ``held_out``: (alpha, beta) points [rad] solved by the
    expensive fidelity and left out of the fit, to measure it; an external engine's case
    folders go under ``out/cfd-cases`` unless the settings name a ``cases`` folder.

    With ``modes_at`` (conditions: alpha, beta, speed, air) and the aircraft's ``mass``,
    each point goes where the table's uncertainty moves the modes of the tables' linear
    models there most (:func:`mode_effect`); without, where the table is least certain.
    With ``rate_budget`` (0, or at least 3), as many derivative sets (no controls) of the
    expensive fidelity at the table's alphas (beta 0), chosen along alpha where the rate
    tables are least certain, correct the rate and Mach tables too (else they stay the
    cheap's). The result's ``notes["fusion"]`` hold the points, each coefficient's standard
    deviation table (same shape as the static table; ``rate_std`` the rate tables'), the
    held-out errors, the cost and, with ``modes_at``, the modes of the cheap and of the
    fused tables there."""
    fid = get_fidelity(expensive)
    if fid.level <= get_fidelity(cheap.fidelity).level:
        raise InputError("expensive", expensive, f"a fidelity dearer than the cheap "
                         f"database's {cheap.fidelity}")
    if not math.isclose(condition.M, cheap.mach, rel_tol=1e-9, abs_tol=1e-12):
        raise InputError("condition.mach", condition.M, f"the cheap database's {cheap.mach:g}")
    if max_hours is not None and not max_hours > 0:
        raise InputError("max_hours", max_hours, "a positive number of CPU hours")
    modes_at = list(modes_at)
    if rate_budget and not START <= rate_budget <= len(cheap.alpha):
        raise InputError("rate_budget", rate_budget, f"0, or from {START} to the table's "
                         f"{len(cheap.alpha)} alphas")
    if modes_at and mass is None:
        raise InputError("mass", mass, "the aircraft's mass properties, for the modes at "
                         "modes_at")
    if fid.capabilities.external:   # an engine's case folders beside the store, as a study's
        settings.setdefault("cases", str((Path(out) / "cfd-cases").resolve()))
    flat = condition.replace(beta=0.0, p=0.0, q=0.0, r=0.0,
                             deflections=dict(cheap.base_deflections))
    nodes = np.array([(a, b) for a in cheap.alpha for b in cheap.beta])
    dims = [0] + ([1] if len(cheap.beta) > 1 else [])           # a one-beta table: alpha only
    x = np.degrees(nodes[:, dims])
    fused = [k for k in COEFFICIENTS if np.ptp(cheap.static[k]) > TINY]   # the others: zero
    cheap_y = np.column_stack([cheap.static[k].ravel() for k in fused])     # by symmetry
    score = mode_effect(cheap, fused, x, mass, modes_at) if modes_at else None
    store = ResultsStore(Path(out) / "results.sqlite")
    data, cost = aircraft.to_file_dict(), [0.0]

    def solved(points) -> list[dict]:
        cases = [Case.make(FusionPoint(math.degrees(a), math.degrees(b)), "solve",
                           flat.replace(alpha=float(a), beta=float(b)), fid.name, settings)
                 for a, b in points]
        records = run_cases(data, cases, store, 1, None, show_progress)
        values = []
        for case in cases:
            record = SolveRecord.from_dict(records[case.id])
            cost[0] += record.cpu_seconds
            values.append({k: getattr(record.coefficients, k) for k in COEFFICIENTS})
        return values

    rated = [(n, k) for n in RATES for k in COEFFICIENTS if np.ptp(cheap.rates[n][k]) > TINY]

    def rates_at(alpha_deg: float) -> list[float]:
        case = Case.make(FusionRates(alpha_deg), "derivatives",
                         flat.replace(alpha=math.radians(alpha_deg)), fid.name, settings,
                         controls=())
        record = run_cases(data, [case], store, 1, None, show_progress)[case.id]
        der = StabilityDerivatives.from_record(record)
        cost[0] += der.notes["cpu_s"]
        return [der.body[f"{k}_{n}"] for n, k in rated]

    spent = None if max_hours is None else lambda: cost[0] > 3600 * max_hours
    try:
        t0 = time.perf_counter()
        models, chosen = fuse_adaptively(
            x, lambda _: cheap_y, lambda p: _pick(solved([_node(cheap, dims, p)])[0], fused),
            budget, spent=spent, score=score)
        rate_models, rate_chosen = fuse_adaptively(
            np.degrees(cheap.alpha), lambda _: np.column_stack([cheap.rates[n][k]
                                                                for n, k in rated]),
            lambda p: rates_at(float(p[0])), rate_budget, spent=spent) \
            if rate_budget else ([], [])
        held = list(held_out)
        truth = solved(held) if held else []
        elapsed = time.perf_counter() - t0
        reused = store.hits
    finally:
        store.close()
    shape = cheap.static[COEFFICIENTS[0]].shape
    static = dict(cheap.static)
    std = {k: np.zeros(shape) for k in COEFFICIENTS}
    for k, model in zip(fused, models):
        mean, sigma = model.predict(x)
        static[k], std[k] = mean.reshape(shape), sigma.reshape(shape)
    rates = {n: dict(table) for n, table in cheap.rates.items()}
    rate_std = {n: {k: np.zeros(len(cheap.alpha)) for k in COEFFICIENTS} for n in RATES}
    for (n, k), model in zip(rated, rate_models):
        rates[n][k], rate_std[n][k] = model.predict(np.degrees(cheap.alpha))
    checks = {}
    if held:
        at = np.degrees(np.asarray(held, dtype=float)[:, dims])
        for k, model in zip(fused, models):
            mean, sigma = model.predict(at)
            exact = np.array([t[k] for t in truth])
            checks[k] = {"max_abs_error": float(np.max(np.abs(mean - exact))),
                         "expensive": exact.tolist(), "fused": mean.tolist(),
                         "std": sigma.tolist()}
    result = replace(cheap, static=static, rates=rates,
                     fidelity=f"{cheap.fidelity}+{fid.name}")
    notes = {**cheap.notes, "fusion": {
        "model": "co-kriging y_e = rho y_c + delta (smt MFK), per coefficient",
        "cheap": cheap.fidelity, "expensive": fid.name, "settings": dict(settings),
        "points_deg": [[float(v) for v in np.degrees(nodes[k])] for k in chosen],
        "budget": budget, "max_hours": max_hours, "cpu_hours": cost[0] / 3600,
        "elapsed_s": elapsed, "reused": reused,
        "std": {k: v.tolist() for k, v in std.items()},
        "rate_points_deg": [float(math.degrees(cheap.alpha[j])) for j in rate_chosen],
        "rate_std": {n: {k: v.tolist() for k, v in table.items()}
                     for n, table in rate_std.items()},
        "held_out_deg": [[float(v) for v in np.degrees(p)] for p in held],
        "held_out": checks,
        "fused": fused, "cheap_only": ("" if rate_budget else "rates, Mach and ")
        + "control increments" + "".join(f", {k}" for k in COEFFICIENTS if k not in fused)
        + "".join(f", {k}_{n}" for n in RATES for k in COEFFICIENTS
                  if rate_budget and (n, k) not in rated),
        "chosen_by": "mode effect" if modes_at else "uncertainty",
        "modes": [{"condition": c.to_file_dict(), **{
            name: [[m.name, m.eigenvalue.real, m.eigenvalue.imag] for m in
                   analyse(db.derivatives_at(c.alpha, c.beta), mass, c).modes]
            for name, db in (("cheap", cheap), ("fused", result))}} for c in modes_at]}}
    return replace(result, notes=notes)


def mode_effect(cheap: AeroDatabase, fused: list[str], x: np.ndarray, mass: MassProperties,
                conditions: list[FlightCondition]):
    """The score of :func:`~tailless.derivatives.fusion.fuse_adaptively` at the nodes ``x``
    (the static table's, in order) for models of the coefficients ``fused``: at each node the
    change of the linear models' eigenvalues at the ``conditions`` (the tables' own
    derivatives there, :meth:`AeroDatabase.derivatives_at`, with ``mass``) when one fused
    coefficient at that node moves by its standard deviation, summed in |.| over the
    eigenvalues (matched) and over the ``conditions`` relative to the sum of their |lambda|,
    root-sum-square over the coefficients. A bilinear table's slopes at a condition depend on
    the nodes of its cells alone: once those are solved, where no node moves the modes by
    ``SETTLED`` any more, the score is the uncertainty's."""
    shape = cheap.static[COEFFICIENTS[0]].shape

    def roots(db: AeroDatabase) -> list[np.ndarray]:
        out = []
        with warnings.catch_warnings():   # the lift need not balance the mass: no matter
            warnings.simplefilter("ignore")
            for c in conditions:
                lin = linearize(db.derivatives_at(c.alpha, c.beta), mass, c)
                out.append(np.concatenate([np.linalg.eigvals(lin.longitudinal.A),
                                           np.linalg.eigvals(lin.lateral.A)]))
        return out

    def eigenvalue_change(before: list[np.ndarray], after: list[np.ndarray]) -> float:
        """Sum over the conditions of |after - before| over eigenvalues matched one to one
        (least total distance), relative to the sum of |before|."""
        total = 0.0
        for lam0, lam in zip(before, after):
            gap = np.abs(lam0[:, None] - lam[None, :])
            rows, cols = linear_sum_assignment(gap)
            total += gap[rows, cols].sum() / max(np.abs(lam0).sum(), TINY)
        return total

    def score(models) -> np.ndarray:
        predicted = [m.predict(x) for m in models]
        tables = {k: mean.reshape(shape) for k, (mean, _) in zip(fused, predicted)}
        here = replace(cheap, static={**cheap.static, **tables})
        base = roots(here)
        effect = np.zeros(len(x))
        for k, (_, sigma) in zip(fused, predicted):
            for n in np.flatnonzero(sigma > 0):
                table = tables[k].copy()
                table.flat[n] += sigma[n]
                effect[n] += eigenvalue_change(base, roots(replace(
                    here, static={**here.static, k: table}))) ** 2
        if np.sqrt(effect.max()) > SETTLED:
            return np.sqrt(effect)
        return uncertainty(models, x, np.column_stack([cheap.static[k].ravel()
                                                       for k in fused]))

    return score


def _pick(values: dict, names: list[str]) -> list[float]:
    return [values[k] for k in names]


def _node(cheap: AeroDatabase, dims: list[int], point) -> tuple[float, float]:
    """The (alpha, beta) [rad] of a candidate ``point`` (degrees, in the fit's dimensions)."""
    alpha = math.radians(point[0])
    beta = math.radians(point[1]) if len(dims) > 1 else float(cheap.beta[0])
    return alpha, beta
