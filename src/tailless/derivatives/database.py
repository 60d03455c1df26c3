"""A tabulated aerodynamic model of an aircraft at one Mach number, for simulation: the body-axis
coefficients over alpha and beta, each control's increment over alpha and its deflection, and
the rate and Mach derivatives over alpha, all at one fidelity.

    C(alpha, beta, p^, q^, r^, M, delta) = C_0(alpha, beta) + sum_c dC_c(alpha, delta_c)
        + C_p(alpha) p^ + C_q(alpha) q^ + C_r(alpha) r^ + C_M(alpha) (M - M_0)

C_0 at the base condition's deflections (a trim's, say), dC_c the change when control c alone
moves from its base deflection (the others at theirs), rates about body axes (p^ = p b / 2V,
q^ = q c / 2V, r^ = r b / 2V, docs/conventions.md), moments about the aircraft's reference
point. Tables are interpolated linearly (as JSBSim does), so the database reproduces its own
grid points exactly and the slopes of the fidelity's solution to the grid's resolution: within
a cell the secant's, at a node the one-sided secants' of the cells beside it (so small motions
about a reference match the linear model best with the reference mid-cell in alpha and beta,
and with fine cells beside the base deflection, which is always a node: the default offsets
have cells of 1 deg there). The superposition of controls and rates is the linear model's,
exact at the base condition. Outside the tables it refuses (:class:`OutsideDatabase`) rather
than extrapolating.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..aero.base import SolverOptions
from ..aero.registry import get_fidelity
from ..aero.solve import solve
from ..conditions import FlightCondition
from ..errors import InputError, TaillessError
from ..geometry.aircraft import Aircraft, Reference, symmetric_pitch_controls
from ..tables import write_csv
from .compute import check_dynamic, derivatives
from .table import COEFFICIENTS, StabilityDerivatives

RATES = ("p", "q", "r", "mach")
DYNAMIC = ("alphadot", "betadot")
DEFAULT_ALPHA_DEG = tuple(range(-4, 17, 2))        # [deg]
DEFAULT_BETA_DEG = (-6.0, -3.0, 0.0, 3.0, 6.0)      # [deg]
DEFAULT_DEFLECTION_OFFSETS_DEG = (-10.0, -5.0, -1.0, 0.0, 1.0, 5.0, 10.0)  # about the base
FORMAT = "tailless-aero-database-1"
STEP = 1e-4   # [rad] the central differences of AeroDatabase.derivatives_at (a choice)


class OutsideDatabase(TaillessError):
    """A state outside the database's tables (the variable, its value, the table's range)."""


@dataclass(frozen=True)
class AeroDatabase:
    """The tables (module docstring): ``alpha`` (na,), ``beta`` (nb,) [rad]; ``static``
    {coefficient: (na, nb)}; ``rates`` {"p", "q", "r", "mach": {coefficient: (na,)}} (per
    unit nondimensional body rate, per unit Mach); ``controls`` {name: (deflections (nd,)
    [rad], {coefficient: (na, nd)} increments)}; the ``base_deflections`` [rad], the
    ``mach`` number, the ``reference`` and the ``fidelity`` that computed them, and the
    ``pitch_controls`` {name: gain} that trim it (a simulation's own trim), each tabulated
    control's position ``limits`` {name: (lower, upper)} [rad], and where asked the
    ``dynamic`` derivatives over reduced frequency {k: {"alphadot", "betadot": {coefficient:
    (na,)}}} (per unit alphadot c / 2V and betadot b / 2V, body axes; a table for reference
    and export: the simulation flies the quasi-steady model)."""

    reference: Reference
    mach: float
    alpha: np.ndarray
    beta: np.ndarray
    static: dict
    rates: dict
    controls: dict
    base_deflections: dict
    fidelity: str
    pitch_controls: dict = field(default_factory=dict)
    limits: dict = field(default_factory=dict)
    notes: dict = field(default_factory=dict)
    dynamic: dict = field(default_factory=dict)

    def coefficients(self, alpha: float, beta: float = 0.0, p: float = 0.0, q: float = 0.0,
                     r: float = 0.0, mach: float | None = None,
                     deflections: dict | None = None) -> dict[str, float]:
        """Body-axis CX, CY, CZ, Cl, Cm, Cn at the flow angles [rad], nondimensional body
        rates, Mach number (None: the database's) and deflections [rad] ({control: angle};
        those not given at their base)."""
        a = _check("alpha", alpha, self.alpha)
        b = _check("beta", beta, self.beta)
        ca, cb = _cell(self.alpha, a), _cell(self.beta, b)
        out = {k: _bilinear(self.static[k], ca, cb) for k in COEFFICIENTS}
        dm = 0.0 if mach is None else mach - self.mach
        for name, value in (("p", p), ("q", q), ("r", r), ("mach", dm)):
            if value:
                for k in COEFFICIENTS:
                    out[k] += value * _linear(self.rates[name][k], ca)
        for name, angle in (deflections or {}).items():
            if name not in self.controls:
                raise InputError("deflections", name, "a control of the database: "
                                 + ", ".join(self.controls))
            grid, table = self.controls[name]
            cd = _cell(grid, _check(f"deflection of {name}", angle, grid))
            for k in COEFFICIENTS:
                out[k] += _bilinear(table[k], ca, cd)
        return out

    def derivatives_at(self, alpha: float, beta: float = 0.0,
                       deflections: dict | None = None) -> StabilityDerivatives:
        """The linear model the tables imply at (``alpha``, ``beta``) [rad] and
        ``deflections`` {control: angle [rad]} (those not given at their base): the flow
        angles' and controls' slopes by central differences of ``STEP`` (the cell's
        secant; at a node the mean of the cells beside it; one-sided at a table's edge), the
        rates' and Mach's from their tables, the speed's M C_M; no beta slope on a one-beta
        table; quasi-steady (no alpha-dot terms, as the simulation flies)."""
        at = {**self.base_deflections, **(deflections or {})}

        def slope(name: str, grid: np.ndarray, value: float, coefficients: Callable) -> dict:
            value = _check(name, value, grid)
            lo, hi = max(value - STEP, float(grid[0])), min(value + STEP, float(grid[-1]))
            minus, plus = coefficients(lo), coefficients(hi)
            return {k: (plus[k] - minus[k]) / (hi - lo) for k in COEFFICIENTS}

        base = self.coefficients(alpha, beta, deflections=at)
        table = {"alpha": slope("alpha", self.alpha, alpha,
                                lambda a: self.coefficients(a, beta, deflections=at))}
        if len(self.beta) > 1:
            table["beta"] = slope("beta", self.beta, beta,
                                  lambda b: self.coefficients(alpha, b, deflections=at))
        cell = _cell(self.alpha, _check("alpha", alpha, self.alpha))
        for name in RATES:
            table[name] = {k: _linear(self.rates[name][k], cell) for k in COEFFICIENTS}
        table["u"] = {k: self.mach * v for k, v in table["mach"].items()}
        for name, (grid, _) in self.controls.items():
            table[name] = slope(f"deflection of {name}", grid, at.get(name, 0.0),
                                lambda d: self.coefficients(alpha, beta,
                                                            deflections={**at, name: d}))
        c, s = math.cos(alpha), math.sin(alpha)
        base.update(CL=base["CX"] * s - base["CZ"] * c, CD=-base["CX"] * c - base["CZ"] * s)
        return StabilityDerivatives.from_body(table, base, self.reference, alpha,
                                              method="database", fidelity=self.fidelity)

    def to_dict(self) -> dict:
        """Plain data (angles in rad), as :meth:`from_dict` reads it."""
        return {"format": FORMAT, "reference": self.reference.model_dump(), "mach": self.mach,
                "alpha": self.alpha.tolist(), "beta": self.beta.tolist(),
                "static": {k: v.tolist() for k, v in self.static.items()},
                "rates": {n: {k: v.tolist() for k, v in d.items()} for n, d in self.rates.items()},
                "controls": {n: {"deflections": g.tolist(),
                                 "increments": {k: v.tolist() for k, v in t.items()}}
                             for n, (g, t) in self.controls.items()},
                "base_deflections": dict(self.base_deflections), "fidelity": self.fidelity,
                "pitch_controls": dict(self.pitch_controls),
                "limits": {n: list(v) for n, v in self.limits.items()}, "notes": self.notes,
                "dynamic": {str(k): {n: {c: v.tolist() for c, v in d.items()}
                                     for n, d in t.items()} for k, t in self.dynamic.items()}}

    @classmethod
    def from_dict(cls, data: dict) -> "AeroDatabase":
        if data.get("format") != FORMAT:
            raise InputError("format", data.get("format"), f"'{FORMAT}'")
        arr = np.asarray
        return cls(Reference(**data["reference"]), float(data["mach"]), arr(data["alpha"]),
                   arr(data["beta"]), {k: arr(v) for k, v in data["static"].items()},
                   {n: {k: arr(v) for k, v in d.items()} for n, d in data["rates"].items()},
                   {n: (arr(c["deflections"]), {k: arr(v) for k, v in c["increments"].items()})
                    for n, c in data["controls"].items()},
                   dict(data["base_deflections"]), data["fidelity"],
                   dict(data["pitch_controls"]),
                   {n: tuple(v) for n, v in data["limits"].items()}, dict(data["notes"]),
                   {float(k): {n: {c: arr(v) for c, v in d.items()} for n, d in t.items()}
                    for k, t in data.get("dynamic", {}).items()})

    def save(self, path: str | Path) -> Path:
        """Write the database as JSON to ``path``."""
        path = Path(path)
        path.write_text(json.dumps(self.to_dict(), indent=1))
        return path

    @classmethod
    def load(cls, path: str | Path) -> "AeroDatabase":
        return cls.from_dict(json.loads(Path(path).read_text()))

    def to_csv(self, folder: str | Path) -> list[Path]:
        """Write the tables as CSV under ``folder`` (created), angles in degrees: static.csv
        (a row an (alpha, beta), a column a coefficient; a fused database's standard deviations
        beside it as static_std.csv), rates.csv (a row an alpha, columns
        <coefficient>_<p|q|r|mach>) and control_<name>.csv (a row an (alpha, deflection), the
        increments). Returns the files."""
        folder = Path(folder)
        deg = np.degrees
        tables = {"static.csv": self.static}
        if "fusion" in self.notes:
            tables["static_std.csv"] = {k: np.asarray(v)
                                        for k, v in self.notes["fusion"]["std"].items()}
        out = [write_csv(folder / name, ("alpha_deg", "beta_deg") + COEFFICIENTS,
                         [(deg(a), deg(b), *(table[k][i, j] for k in COEFFICIENTS))
                          for i, a in enumerate(self.alpha) for j, b in enumerate(self.beta)])
               for name, table in tables.items()]
        out.append(write_csv(folder / "rates.csv", ("alpha_deg",) + tuple(
            f"{k}_{n}" for n in RATES for k in COEFFICIENTS),
            [(deg(a), *(self.rates[n][k][i] for n in RATES for k in COEFFICIENTS))
             for i, a in enumerate(self.alpha)]))
        if self.dynamic:
            out.append(write_csv(folder / "dynamic.csv", ("alpha_deg", "k") + tuple(
                f"{c}_{n}" for n in DYNAMIC for c in COEFFICIENTS),
                [(deg(a), k, *(t[n][c][i] for n in DYNAMIC for c in COEFFICIENTS))
                 for k, t in self.dynamic.items() for i, a in enumerate(self.alpha)]))
        for name, (grid, table) in self.controls.items():
            out.append(write_csv(folder / f"control_{name}.csv",
                                 ("alpha_deg", f"{name}_deg") + COEFFICIENTS,
                                 [(deg(a), deg(d), *(table[k][i, j] for k in COEFFICIENTS))
                                  for i, a in enumerate(self.alpha)
                                  for j, d in enumerate(grid)]))
        return out


def _check(name: str, value: float, grid: np.ndarray) -> float:
    """``value`` where the table ``grid`` covers it (a grid of one point covers only it)."""
    value = float(value)
    span = 1e-9 * max(1.0, float(np.ptp(grid)))
    if not (grid[0] - span <= value <= grid[-1] + span):
        raise OutsideDatabase(f"{name} {math.degrees(value):.4g} deg is outside the aerodynamic "
                              f"database ({math.degrees(grid[0]):.4g} to "
                              f"{math.degrees(grid[-1]):.4g} deg)")
    return min(max(value, float(grid[0])), float(grid[-1]))


def _cell(grid: np.ndarray, value: float) -> tuple[int, int, float]:
    """(i, j, t): value = (1 - t) grid[i] + t grid[j], j = i + 1 (i = j, t 0 on a one-point
    grid)."""
    if len(grid) == 1:
        return 0, 0, 0.0
    i = int(np.clip(np.searchsorted(grid, value, side="right") - 1, 0, len(grid) - 2))
    return i, i + 1, (value - grid[i]) / (grid[i + 1] - grid[i])


def _linear(column: np.ndarray, cell) -> float:
    """``column`` (n,) interpolated in the ``cell`` of :func:`_cell`."""
    i, j, t = cell
    return (1 - t) * column[i] + t * column[j]


def _bilinear(table: np.ndarray, rows, columns) -> float:
    """``table`` (n, m) interpolated in the cells ``rows`` and ``columns`` of :func:`_cell`."""
    i, j, t = columns
    return (1 - t) * _linear(table[:, i], rows) + t * _linear(table[:, j], rows)


def _grid(name: str, values, default_deg) -> np.ndarray:
    """An increasing grid [rad] from ``values`` (rad) or the default (deg)."""
    grid = np.radians(default_deg) if values is None else np.asarray(values, dtype=float)
    if grid.ndim != 1 or not len(grid) or not np.all(np.isfinite(grid)):
        raise InputError(name, values, "a sequence of angles [rad]")
    if np.any(np.diff(grid) <= 0):
        raise InputError(name, values, "increasing angles [rad]")
    return grid


def _deflection_grid(aircraft: Aircraft, name: str, base: float, values) -> np.ndarray:
    """The deflections [rad] tabulated for ``name``: ``values``, or the base deflection plus
    DEFAULT_DEFLECTION_OFFSETS_DEG within the control's limits; always with the base."""
    lo, hi = aircraft.control_limits(name)
    if values is None:
        values = np.clip(base + np.radians(DEFAULT_DEFLECTION_OFFSETS_DEG), lo, hi)
    grid = np.unique(np.append(np.asarray(values, dtype=float), base))
    if grid[0] < lo - 1e-12 or grid[-1] > hi + 1e-12:
        raise InputError(f"controls[{name!r}]", values, f"deflections within the control's "
                         f"limits {math.degrees(lo):.4g} to {math.degrees(hi):.4g} deg [rad]")
    return grid


@dataclass(frozen=True)
class DatabasePlan:
    """What a database is made of (:func:`plan_database`): the ``alphas`` and ``betas``
    [rad], the deflection ``grids`` {control: (nd,) [rad]} about the ``base`` deflections, the
    ``pitch`` controls, the condition ``flat`` (beta and rates zero), the ``aircraft``, the
    ``fidelity`` name and the reduced frequencies ``dynamic`` of the dynamic derivatives."""

    aircraft: Aircraft
    flat: FlightCondition
    fidelity: str
    alphas: np.ndarray
    betas: np.ndarray
    grids: dict
    base: dict
    pitch: dict
    dynamic: tuple = ()

    def derivative_conditions(self) -> list[FlightCondition]:
        """One a alpha: the derivative sets (no controls) of the rate and Mach columns."""
        return [self.flat.replace(alpha=float(a)) for a in self.alphas]

    def static_conditions(self) -> list[FlightCondition]:
        """One a (alpha, beta), alpha-major: the static table's solves."""
        return [self.flat.replace(alpha=float(a), beta=float(b)) for a in self.alphas
                for b in self.betas]

    def control_conditions(self, name: str) -> list[FlightCondition]:
        """One a (alpha, deflection of ``name``), alpha-major: its increments' solves."""
        return [self.flat.replace(alpha=float(a), deflections={**self.base, name: float(d)})
                for a in self.alphas for d in self.grids[name]]

    def assemble(self, bodies: list[dict], static: list, controls: dict,
                 notes: dict | None = None, dynamic: dict | None = None) -> AeroDatabase:
        """The database from the body-axis derivative tables ``bodies`` (one a
        :meth:`derivative_conditions`), the coefficients ``static`` (one a
        :meth:`static_conditions`), ``controls`` {name: coefficients, one a
        :meth:`control_conditions`} and ``dynamic`` {k: body tables, one a derivative
        condition}."""
        na = len(self.alphas)
        rates = {n: {k: np.array([body[f"{k}_{n}"] for body in bodies]) for k in COEFFICIENTS}
                 for n in RATES}
        table = {k: np.array([getattr(c, k) for c in static]).reshape(na, len(self.betas))
                 for k in COEFFICIENTS}
        tables = {}
        for name, grid in self.grids.items():
            values = {k: np.array([getattr(c, k) for c in controls[name]]).reshape(
                na, len(grid)) for k in COEFFICIENTS}
            own = int(np.flatnonzero(grid == self.base.get(name, 0.0))[0])
            tables[name] = (grid, {k: v - v[:, own:own + 1] for k, v in values.items()})
        unsteady = {k: {n: {c: np.array([body[f"{c}_{n}"] for body in sets])
                            for c in COEFFICIENTS} for n in DYNAMIC}
                    for k, sets in (dynamic or {}).items()}
        ac = self.aircraft
        return AeroDatabase(ac.reference, self.flat.M, self.alphas, self.betas, table, rates,
                            tables, dict(self.base), self.fidelity, dict(self.pitch),
                            {n: ac.control_limits(n) for n in self.grids}, notes or {},
                            unsteady)


def plan_database(aircraft: Aircraft, condition: FlightCondition, fidelity: str = "vlm",
                  alpha=None, beta=None, controls: dict | None = None,
                  pitch: dict | None = None, dynamic=()) -> DatabasePlan:
    """The plan of :func:`database` (its arguments), checked."""
    fid = get_fidelity(fidelity)
    dynamic = tuple(float(k) for k in dynamic)
    for k in dynamic:
        check_dynamic(fid, k)
    alphas = _grid("alpha", alpha, DEFAULT_ALPHA_DEG)
    betas = _grid("beta", beta, DEFAULT_BETA_DEG)
    if controls is None:
        controls = {name: None for name in aircraft.control_names}
    base = dict(condition.deflections)
    grids = {name: _deflection_grid(aircraft, name, base.get(name, 0.0), values)
             for name, values in controls.items()}
    if pitch is None:
        pitch = {n: g for n, g in (symmetric_pitch_controls(aircraft) or {}).items()
                 if n in grids}
    untabulated = [n for n in pitch if n not in grids]
    if untabulated:
        raise InputError("pitch", untabulated[0], "a tabulated control: " + ", ".join(grids))
    return DatabasePlan(aircraft, condition.replace(beta=0.0, p=0.0, q=0.0, r=0.0), fid.name,
                        alphas, betas, grids, base, dict(pitch), dynamic)


def database(aircraft: Aircraft, condition: FlightCondition, fidelity: str = "vlm",
             alpha=None, beta=None, controls: dict | None = None,
             pitch: dict | None = None, dynamic=(), options: SolverOptions | None = None,
             progress: Callable[[int, int, str], None] | None = None,
             **settings) -> AeroDatabase:
    """The aerodynamic database of ``aircraft`` at ``condition``'s Mach number, air and
    deflections (the base), at ``fidelity``: ``alpha`` and ``beta`` grids [rad] (default
    DEFAULT_ALPHA_DEG, DEFAULT_BETA_DEG), ``controls`` {name: deflections [rad] or None for
    the default offsets} (default: every control); ``pitch`` {name: gain}: the tabulated
    controls that trim it (default: the aircraft's symmetric pitch controls,
    :func:`~tailless.geometry.aircraft.symmetric_pitch_controls`); ``dynamic``: reduced
    frequencies k = w c / 2V at which the alpha-dot and beta-dot derivatives are tabulated
    too (fidelities with unsteady solutions). One derivative set (no controls) per alpha
    gives the rate and Mach columns (one more per k), one solve per (alpha, beta) the
    static table and one per (alpha, deflection) each control's increments (in memory; the
    study layer's :func:`~tailless.study.aero_database.stored_database` keeps them in a
    results store, resumable). ``progress(done, total, step)`` before each step; ``options``
    and ``settings`` as :func:`tailless.solve` takes them."""
    plan = plan_database(aircraft, condition, fidelity, alpha, beta, controls, pitch, dynamic)
    fid = get_fidelity(fidelity)
    total = len(plan.alphas) * (1 + len(plan.dynamic)) + 1 + len(plan.grids)
    step = [0]

    def tick(label: str) -> None:
        if progress:
            progress(step[0], total, label)
        step[0] += 1

    bodies = []
    for cond in plan.derivative_conditions():
        tick(f"derivatives at alpha {math.degrees(cond.alpha):.4g} deg")
        bodies.append(derivatives(aircraft, cond, fid, options=options, controls=(),
                                  **settings).body)
    unsteady = {}
    for k in plan.dynamic:
        unsteady[k] = []
        for cond in plan.derivative_conditions():
            tick(f"dynamic derivatives at alpha {math.degrees(cond.alpha):.4g} deg, k {k:g}")
            unsteady[k].append(derivatives(aircraft, cond, fid, options=options, controls=(),
                                           dynamic=k, **settings).body)
    tick("static table")
    static = [r.coefficients for r in solve(aircraft, plan.static_conditions(), fid,
                                            options, **settings)]
    increments = {}
    for name in plan.grids:
        tick(f"control {name}")
        increments[name] = [r.coefficients for r in solve(
            aircraft, plan.control_conditions(name), fid, options, **settings)]
    if progress:
        progress(total, total, "done")
    return plan.assemble(bodies, static, increments, {"settings": {
        k: v for k, v in settings.items() if isinstance(v, (int, float, str, bool))}},
        unsteady)
