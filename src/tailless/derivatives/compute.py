"""Stability and control derivatives from any fidelity, by the method its capabilities allow.

``method="linear"`` (the default where the fidelity has exact sensitivities): the flow
derivatives (alpha, beta, p^, q^, r^) are the solver's exact sensitivities
(:mod:`tailless.aero.potential.sensitivity` for the potential-flow solvers: superposed
right-hand sides on the one factorization and the exact derivative of the quadratic force
integration). Where the fidelity also shares its factorization (``shared_factorization``), the
Mach and control derivatives linearize the solve: a one-sided difference (towards the side a
control's limits allow) of solves on the base factorization, refined to round-off
(:class:`~tailless.aero.potential.system.RefinedSystem`), of the Mach number's whole assembly
or of only the rows and columns of the panels a deflection moves, both keeping the base's
far-field branch (:mod:`tailless.aero.panel.body`); the steps (LINEAR_STEPS: 1e-5 in M^2,
1e-6 rad) balance the truncation error against the round-off of the panel kernels (1e-13 of
an entry near a thin trailing edge) over the step. Against central differences of the same
smooth branch (Richardson-extrapolated), they agree within 1e-4 relative on the ICE 101 and a
swept wing (measured worst 5e-5; ``tests/test_linearized_derivatives.py``); one
factorization serves the whole set. ``method="fd"``
(the default otherwise, e.g. for an external CFD engine): central differences of full solves at
STEPS or the fidelity's own ``fd_steps`` (:func:`step_study` shows the range where they are
good), the base solved first, on one solver for the flow variables (the mean of each pair's
CL less the base's, relative to it, in ``notes["pair_offsets"]``: the curvature h^2 CL'' / 2
where the solves are consistent, more where the perturbed solves are not the base's problem,
as an external engine's rotating frame), a solver at M +- dM and a geometric solver for each
deflected geometry; a control at a deflection limit (such as a spoiler at 0) gets the
one-sided second-order difference (-3 f0 + 4 f1 - f2) / 2h. Those carry the steps'
truncation error (1e-4 relative at dM = 0.01 and 0.5 deg) and, in the panel method, the jumps
of the far-field switch between the solves (up to 16 % of a small Cm_M). The speed
derivative is C_u = V dC/dV at constant alpha = M dC/dM (potential flow depends on speed only
through the Mach number; rates held at constant p^, q^, r^). The unsteady derivatives
(alphadot, betadot) come from forced oscillation (:func:`dynamic_derivatives`, ``dynamic=k``)
on fidelities with unsteady solutions; without them they are reported missing. What a solver
lays for its condition (the panel method's wake along the freestream) stays as laid for the
perturbed flows and deflections, as a quasi-steady derivative should have it.
"""

from __future__ import annotations

import math
import resource
import time
from collections.abc import Callable

import numpy as np

from ..aero.base import FLOW_VARIABLES, Fidelity, SolverOptions
from ..aero.diagnostics import SolverWarning
from ..aero.motion import Oscillation
from ..aero.registry import fidelities, get_fidelity, in_fidelity_threads
from ..aero.result import AeroResult
from ..conditions import FlightCondition
from ..errors import CaseFailed, InputError
from ..geometry.aircraft import Aircraft
from .table import COEFFICIENTS, StabilityDerivatives

STEPS = {"alpha": 1e-3, "beta": 1e-3, "p": 1e-3, "q": 1e-3, "r": 1e-3, "mach": 1e-2,
         "control": math.radians(0.5)}
LINEAR_STEPS = {"mach_squared": 1e-5, "control": 1e-6}   # [-], [rad] (module docstring)
METHODS = ("linear", "fd")
BODY = COEFFICIENTS + ("CL", "CD")
LATERAL = ("CY", "Cl", "Cn")
# What potential flow (VLM, panel) misses for some kinds of control: a note on every table
POTENTIAL_FLOW_CAVEATS = {
    "spoiler": "potential flow has no separated wake behind a spoiler; its derivatives (even "
               "their signs) are not physical at this fidelity",
    "all_moving_tip": "potential flow gives the tip's lift and induced drag but not the pressure "
                      "drag of a tip deflected into the stream (separated flow), on which a "
                      "drag-type yaw effector relies; its Cn derivative (even its sign) may not "
                      "be physical at this fidelity",
}


def cpu_now() -> float:
    """[s] The CPU time of this process (its threads) and of its finished children (an
    engine's MPI ranks) so far."""
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    return time.process_time() + children.ru_utime + children.ru_stime


def control_caveats(aircraft: Aircraft, controls) -> list[SolverWarning]:
    """The potential-flow caveats (``control_caveat`` warnings) that apply to the named
    controls of ``aircraft``."""
    out = []
    for kind, caveat in POTENTIAL_FLOW_CAVEATS.items():
        names = sorted({c.name for c in aircraft.controls if c.kind == kind and c.name in controls})
        if names:
            out.append(SolverWarning("control_caveat", f"{', '.join(names)}: {caveat}",
                                     controls=tuple(names)))
    return out


def _body(res: AeroResult) -> dict[str, float]:
    c = res.coefficients
    return {k: getattr(c, k) for k in BODY}


def perturbed(condition: FlightCondition, variable: str, delta: float, aircraft: Aircraft):
    """The condition with a flow variable changed by ``delta`` (rates nondimensional)."""
    ref, v = aircraft.reference, condition.V
    if variable in ("alpha", "beta"):
        return condition.replace(**{variable: getattr(condition, variable) + delta})
    length = ref.chord if variable == "q" else ref.span
    return condition.replace(**{variable: getattr(condition, variable) + delta * 2 * v / length})


def _central(plus: dict, minus: dict, h: float) -> dict:
    return {k: (plus[k] - minus[k]) / (2 * h) for k in plus}


def choose_method(fidelity: Fidelity, method: str | None) -> str:
    """``method`` checked against the fidelity's capabilities; None: "linear" where it has
    exact sensitivities, else "fd"."""
    exact = fidelity.capabilities.exact_sensitivities
    if method is None:
        return "linear" if exact else "fd"
    if method not in METHODS:
        raise InputError("method", method, "'linear' or 'fd'")
    if method == "linear" and not exact:
        raise InputError("method", method, f"'fd': fidelity '{fidelity.name}' has no exact "
                         "sensitivities")
    return method


@in_fidelity_threads
def derivatives(aircraft: Aircraft, condition: FlightCondition, fidelity: str | Fidelity = "vlm",
                method: str | None = None, options: SolverOptions | None = None, *,
                controls: tuple[str, ...] | None = None,
                progress: Callable[[int, int, str], None] | None = None,
                dynamic: float | None = None,
                **settings) -> StabilityDerivatives:
    """Static, speed, rotary and control derivatives at ``condition`` (module docstring).
    ``controls``: the controls to differentiate (default: all of the aircraft's). ``dynamic``:
    a reduced frequency k = w c / 2V at which the alpha-dot and beta-dot derivatives come from
    forced oscillation (:func:`dynamic_derivatives`; fidelities with unsteady solutions), else none.
    ``progress(done, total, step)`` is called before each step. Where the fidelity's options
    say ``failures="skip"``, a derivative whose cases fail
    (:class:`~tailless.errors.CaseFailed`) is left out: reported missing, its reason in
    ``notes["failed"]``, never averaged in. ``options`` and ``settings``: the fidelity's
    solver options, as :func:`tailless.solve` takes them."""
    t0, cpu0 = time.perf_counter(), cpu_now()
    fid = get_fidelity(fidelity)
    method = choose_method(fid, method)
    if dynamic is not None:
        check_dynamic(fid, dynamic)
    prepared = fid.setup(aircraft, options, **settings)
    controls = aircraft.control_names if controls is None else tuple(controls)
    for name in controls:
        aircraft.control_parts(name)
    steps = 2 + len(controls) + (dynamic is not None)
    done = [0]

    def tick(label: str) -> None:
        if progress:
            progress(done[0], steps, label)
        done[0] += 1

    def solver_for(cond, like=None):   # Mach and control solves keep the condition's flow
        if like is None:                 # angles (its wake)
            return fid.build_solver(aircraft, cond, prepared)
        return fid.build_solver(aircraft, cond, prepared, like)

    solver = solver_for(condition)
    table: dict = {}
    pair_offsets: dict = {}
    failed: dict[str, str] = {}
    skip = getattr(prepared, "failures", "stop") == "skip"

    def attempt(name: str, compute: Callable):
        """compute(), or None where a case it needs failed and failures are skipped."""
        try:
            return compute()
        except CaseFailed as failure:
            if not skip:
                raise
            failed[name] = f"{failure.folder}: {failure.reason}"
            return None

    tick("flow derivatives")
    steps_used = {**STEPS, **(fid.fd_steps or {})}
    if method == "linear":   # the base then solved on the factorization, as its neighbours
        exact = solver.flow_sensitivities(condition)
        for var in FLOW_VARIABLES:
            table[var] = {k: exact[var][k] for k in COEFFICIENTS}
        base_result = solver.solve_one(condition)
    else:   # the base first: an external engine's neighbours start from its solution
        base_result = solver.solve_one(condition)
        lift = base_result.coefficients.CL
        for var in FLOW_VARIABLES:
            pair = attempt(var, lambda var=var: [_body(r) for r in solver.solve(
                [perturbed(condition, var, s * steps_used[var], aircraft) for s in (1, -1)])])
            if pair is not None:
                table[var] = _central(*pair, steps_used[var])
                if lift != 0.0:
                    mean = 0.5 * (pair[0]["CL"] + pair[1]["CL"])
                    pair_offsets[var] = (mean - lift) / abs(lift)
    base = _body(base_result)
    linear = method == "linear" and fid.capabilities.shared_factorization
    if linear:
        steps_used.update(LINEAR_STEPS)
    tick("Mach derivatives")
    mach = attempt("mach", lambda: _mach_derivative(condition, solver, solver_for, base, linear,
                                                    steps_used))
    if mach is not None:
        table["mach"], table["u"] = mach, {k: condition.M * v for k, v in mach.items()}
    symmetric = (solver.mirror_symmetric and condition.beta == 0.0 and condition.p == 0.0
                 and condition.r == 0.0)
    for name in controls:
        tick(f"control {name}")
        image = aircraft.mirror_control(name) if symmetric else None
        derivative = (mirrored(table[image]) if image in table else attempt(
            name, lambda name=name: _control_derivative(aircraft, condition, name, solver,
                                                        solver_for, base, linear, steps_used)))
        if derivative is not None:
            table[name] = derivative
    if progress:
        progress(steps, steps, "done")
    dynamic_notes = {}
    if dynamic is not None:
        tick("dynamic derivatives")
        table["alphadot"], table["betadot"], dynamic_notes = dynamic_derivatives(
            lambda motions: fid.harmonic_responses(aircraft, motions, condition, prepared,
                                                   solver),
            aircraft, condition, dynamic)
    for var in table:
        table[var] = {k: table[var][k] for k in COEFFICIENTS}
    warnings = tuple(base_result.warnings) + tuple(control_caveats(aircraft, controls))
    derivatives_set = StabilityDerivatives.from_body(
        table, base, aircraft.reference, condition.alpha, method=method, fidelity=fid.name,
        warnings=warnings,
        notes={"n_chord": getattr(prepared, "n_chord", None),   # None: not a panel mesh
               "n_span": getattr(prepared, "n_span", None),
               "panels": solver.n_panels, "elements": fid.elements, "steps": steps_used,
               "trailing_legs": getattr(prepared, "trailing_legs", None),
               "mach": condition.M, "elapsed_s": time.perf_counter() - t0,
               "cpu_s": cpu_now() - cpu0, **dynamic_notes,
               **({"pair_offsets": pair_offsets} if pair_offsets else {}),
               **({"failed": failed} if failed else {})})
    lost = [f"C*_{name}" for name in controls if name not in table]
    return derivatives_set.with_missing(derivatives_set.missing + tuple(lost))


def check_dynamic(fid: Fidelity, k) -> None:
    """Refuse a ``dynamic`` reduced frequency that is not from 0 to 10, or a fidelity without
    unsteady solutions."""
    if not fid.capabilities.unsteady:
        having = ", ".join(f"'{f.name}'" for f in fidelities() if f.capabilities.unsteady)
        raise InputError("dynamic", k, f"None: fidelity '{fid.name}' has no unsteady "
                         f"solutions ({having} have)")
    if isinstance(k, bool) or not isinstance(k, (int, float)) or not 0 < k <= 10:
        raise InputError("dynamic", k, "a reduced frequency k = w c / 2V from 0 to 10")


def dynamic_derivatives(responses: Callable[[list], list[dict]], aircraft: Aircraft,
                        condition: FlightCondition, k: float) -> tuple[dict, dict, dict]:
    """(alphadot, betadot, notes): {coefficient: d/d(alphadot c / 2V)} and {coefficient:
    d/d(betadot b / 2V)} in body axes, from the first harmonics C_1 of five small oscillations
    at reduced frequency ``k`` (k_b = k b / c), one factorization for all. Plunge (alpha =
    -hdot/V = -cos(w t)) gives C_1 = -(C_alpha + i k C_alphadot) and sideslip (beta = ydot/V =
    cos(w t)) C_1 = C_beta + i k_b C_betadot: the unsteady terms alone out of phase. Each
    rotation of amplitude 1 rad (pitch, roll, yaw about body y, x, z: its rate q, p, r) turns
    alpha by s_a and beta by s_b times its angle (pitch 1, 0; roll 0, sin(alpha); yaw 0,
    -cos(alpha) at beta 0), so -Im C_1 = s_a C_alpha + s_b C_beta and Re C_1 = k_x C_x + s_a k
    C_alphadot + s_b k_b C_betadot, from which the dynamic C_q, C_p, C_r (body rates) come.
    ``responses(motions)``: the first harmonics of each motion (a fidelity's
    ``harmonic_responses`` at the aircraft and condition).
    notes: {"dynamic": {"k", "q_plus_alphadot" (Re C_1 / k of pitch), "q", "p", "r", "alpha",
    "beta" (the in-phase slopes of plunge and sideslip)}}; ``k`` as :func:`check_dynamic`
    accepts it."""
    ref = aircraft.reference
    kinds = ("pitch", "roll", "yaw")
    unit = Oscillation(condition, ref, "pitch", 1.0, k)
    translation = condition.V / unit.omega          # the displacement whose angle is 1 rad
    motions = [Oscillation(condition, ref, kind, 1.0, k) for kind in kinds] + [
        Oscillation(condition, ref, kind, translation, k) for kind in ("plunge", "sideslip")]
    pitch, roll, yaw, plunge, sideslip = responses(motions)
    k_b = k * ref.span / ref.chord
    alphadot = {c: -plunge[c].imag / k for c in COEFFICIENTS}
    betadot = {c: sideslip[c].imag / k_b for c in COEFFICIENTS}
    rates = {}
    for kind, rate, c_1, k_x in (("pitch", "q", pitch, k), ("roll", "p", roll, k_b),
                                 ("yaw", "r", yaw, k_b)):
        s_a, s_b = Oscillation(condition, ref, kind, 1.0, k).flow_angle_turns()
        rates[rate] = {c: (c_1[c].real - s_a * k * alphadot[c] - s_b * k_b * betadot[c]) / k_x
                       for c in COEFFICIENTS}
    notes = {"k": k, "q_plus_alphadot": {c: pitch[c].real / k for c in COEFFICIENTS}, **rates,
             "alpha": {c: -plunge[c].real for c in COEFFICIENTS},
             "beta": {c: sideslip[c].real for c in COEFFICIENTS}}
    return alphadot, betadot, {"dynamic": notes}


def mirrored(derivative: dict) -> dict:
    """The derivative of the mirror-image control in a flow symmetric about y = 0: the
    lateral body coefficients (CY, Cl, Cn) change sign."""
    return {k: -v if k in LATERAL else v for k, v in derivative.items()}


def _mach_condition(condition: FlightCondition, mach: float) -> FlightCondition:
    """``condition`` at Mach ``mach``, its body rates scaled with the speed (constant p^, q^,
    r^)."""
    c_m = condition.replace(mach=mach)
    ratio = c_m.V / condition.V
    return c_m.replace(p=condition.p * ratio, q=condition.q * ratio, r=condition.r * ratio)


def _mach_derivative(condition, solver, solver_for, base: dict, linear: bool,
                     steps: dict) -> dict:
    """d(body coefficients)/dM: forward in M^2 on the base factorization (``linear``; the
    compressibility scaling's variable, 1 - beta^2, in which the coefficients are nearly
    linear), or central between two solvers."""
    mach = condition.M
    if linear:   # the condition itself on the solver at the new M: the same speed, so that
        # nothing scales with it (the coefficients depend on speed only through M)
        ds = steps["mach_squared"]
        c_m = _mach_condition(condition, math.sqrt(mach * mach + ds))
        plus = _body(solver_for(c_m, solver).solve_one(condition))
        return {k: 2.0 * mach * (plus[k] - base[k]) / ds for k in base}
    h = steps["mach"]
    if mach - h <= 0:
        raise InputError("mach", mach, f"> {h} for the Mach derivative by finite differences "
                         "(method 'fd')")
    plus, minus = (_body(solver_for(c).solve_one(c)) for c in
                   (_mach_condition(condition, mach + s * h) for s in (1, -1)))
    return _central(plus, minus, h)


def _control_derivative(aircraft, condition, name, solver, solver_for, base: dict,
                        linear: bool, steps: dict) -> dict:
    """d(body coefficients)/d(deflection of ``name``) [1/rad] at the condition's deflection:
    forward on the base factorization (``linear``), or the central (one-sided second-order at
    a limit) difference of geometric solves."""
    lo, hi = aircraft.control_limits(name)
    d0 = condition.deflections.get(name, 0.0)
    h = steps["control"]

    def at(delta):
        c = condition.replace(deflections={**condition.deflections, name: delta})
        return _body(solver_for(c, solver if linear else None).solve_one(c))

    if linear:
        sign = 1.0 if d0 + h <= hi + 1e-12 else -1.0
        moved = at(d0 + sign * h)
        return {k: sign * (moved[k] - base[k]) / h for k in base}
    if d0 - h >= lo - 1e-12 and d0 + h <= hi + 1e-12:
        return _central(at(d0 + h), at(d0 - h), h)
    sign = 1.0 if d0 + 2 * h <= hi + 1e-12 else -1.0
    f1, f2 = at(d0 + sign * h), at(d0 + 2 * sign * h)
    return {k: sign * (-3 * base[k] + 4 * f1[k] - f2[k]) / (2 * h) for k in base}


@in_fidelity_threads
def step_study(aircraft: Aircraft, condition: FlightCondition, variable: str = "alpha",
               steps=None, fidelity: str | Fidelity = "vlm",
               options: SolverOptions | None = None, **settings) -> dict:
    """Central-difference derivatives of the body coefficients for a range of steps (the
    paper's Fig. 19), beside the exact value where the fidelity has exact sensitivities:
    {"steps", "fd": {coef: [...]}, "exact": {coef: value} or None}. Too small a step shows
    round-off, too large truncation; the plateau between is the usable range."""
    if variable not in FLOW_VARIABLES:
        raise InputError("variable", variable, f"one of {', '.join(FLOW_VARIABLES)}")
    fid = get_fidelity(fidelity)
    steps = np.logspace(-9, -0.5, 18) if steps is None else np.asarray(steps, dtype=float)
    solver = fid.build_solver(aircraft, condition, fid.setup(aircraft, options, **settings))
    conds = [perturbed(condition, variable, s * h, aircraft) for h in steps for s in (1, -1)]
    body = [_body(r) for r in solver.solve(conds)]
    fd = {k: [(body[2 * i][k] - body[2 * i + 1][k]) / (2 * h) for i, h in enumerate(steps)]
          for k in COEFFICIENTS}
    if not fid.capabilities.exact_sensitivities:
        return {"steps": steps.tolist(), "fd": fd, "exact": None}
    exact = solver.flow_sensitivities(condition)[variable]
    return {"steps": steps.tolist(), "fd": fd, "exact": {k: exact[k] for k in COEFFICIENTS}}
