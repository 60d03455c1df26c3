"""Trim: symmetric flight (level or climbing) and steady sideslip.

Moments are balanced about the c.g. of the mass (:meth:`~tailless.geometry.aircraft.Aircraft.
about_cg`), wherever the aircraft's moment reference point is.

Symmetric trim solves CL(alpha, delta) = W cos(gamma) / (q S) and Cm(alpha, delta) = 0 for
alpha and one pitch command delta, allocated to controls by gains (``pitch={"elevon_left": 1,
"elevon_right": 1}``), by Newton iterations whose Jacobian is taken at a base solver (the
alpha column the solver's exact sensitivity, the delta column its linearized control
derivative, :mod:`..derivatives.compute`; central differences of full solves for a fidelity
without them) and then updated along each step by Broyden's rule. Where the fidelity shares its
factorization, each iterate is solved on the base's (only the rows and columns of the panels
the command moves, or that shed a wake re-laid along the iterate's freestream, assembled anew);
a new base, with its own assembly and factorization, is taken where an iterate's command is
more than REBASE from the base's; a point converged on the base is solved once more on its own
(the panel method's differs by the base's far-field branch, :mod:`tailless.aero.panel.body`),
and the iteration goes on by solves of their own where that is not converged, so the trim is
that of the fidelity's own solves.
Thrust is taken along the flight path (it balances D + W sin gamma and adds no lift). A trim
is reported infeasible, with the reason, when the iteration does not converge, alpha leaves
[alpha_min, alpha_max] (the attached-flow range the potential solvers represent; 20 deg by
default; an iterate more than ALPHA_MARGIN beyond it ends the iteration), or a control leaves
its limits.

Steady sideslip (beta given) is solved with the derivatives at the trimmed point: roll and yaw
commands from Cl = Cn = 0, the bank angle from the side-force balance
CY + C_W cos(gamma) sin(phi) = 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..aero.base import Fidelity, SolverOptions
from ..aero.registry import get_fidelity, in_fidelity_threads
from ..conditions import G0, FlightCondition
from ..derivatives.compute import LINEAR_STEPS, STEPS, perturbed
from ..derivatives.table import StabilityDerivatives
from ..errors import InputError
from ..geometry.aircraft import Aircraft, MassProperties, symmetric_pitch_controls
from ..units import to_deg
from .linear import check_moments_about_cg


ALPHA_STEP = math.radians(5.0)     # the largest Newton step in alpha (a choice)
ALPHA_MARGIN = ALPHA_STEP          # how far beyond [alpha_min, alpha_max] an iterate may go
REBASE = math.radians(2.0)         # command change from the base beyond which an iterate gets
                                   # a base of its own (a choice: the refinement on the base's
                                   # factorization then takes ~10 steps)


@dataclass(frozen=True)
class TrimResult:
    """feasible; condition (trimmed, deflections included); alpha [rad]; command [rad];
    deflections [rad]; CL, Cm; iterations; reason (why infeasible); bank angle phi [rad] and
    the lateral commands for a sideslip trim."""

    feasible: bool
    condition: FlightCondition
    alpha: float
    command: float
    deflections: dict
    CL: float
    Cm: float
    iterations: int
    reason: str = ""
    phi: float = 0.0
    lateral: dict = field(default_factory=dict)

    def __str__(self) -> str:
        head = "trimmed" if self.feasible else f"NOT trimmed: {self.reason}"
        defl = ", ".join(f"{k} {to_deg(v):+.3f} deg" for k, v in self.deflections.items())
        where = "" if self.feasible else "last iterate "
        forces = (f", CL {self.CL:.5f}, Cm {self.Cm:+.2e}" if math.isfinite(self.CL) else
                  " (not solved)")
        return (f"{head}; {where}alpha {to_deg(self.alpha):.4f} deg{forces}; {defl}"
                + (f"; bank {to_deg(self.phi):+.3f} deg" if self.phi else ""))


def _allocate(aircraft: Aircraft, allocation: dict, command: float) -> dict:
    return {name: gain * command for name, gain in allocation.items()}


def _limits_violation(aircraft: Aircraft, deflections: dict) -> str:
    for name, angle in deflections.items():
        for part in aircraft.control_parts(name):
            lo, hi = part.limits
            if not lo - 1e-12 <= angle <= hi + 1e-12:
                return (f"control '{name}' needs {to_deg(angle):.2f} deg, outside its limits "
                        f"[{to_deg(lo):.3g}, {to_deg(hi):.3g}] deg")
    return ""


@in_fidelity_threads
def trim(aircraft: Aircraft, condition: FlightCondition, mass: MassProperties | None = None,
         pitch: dict | None = None, gamma: float = 0.0, fidelity: str | Fidelity = "vlm",
         options: SolverOptions | None = None, *,
         alpha_min: float = math.radians(-10.0), alpha_max: float = math.radians(20.0),
         tolerance: float | None = None, max_iterations: int = 20, g: float = G0,
         progress=None, **settings) -> TrimResult:
    """Symmetric trim at the speed and atmosphere of ``condition`` (module docstring) by the
    ``pitch`` controls with their gains (default: :func:`symmetric_pitch_controls`, as the
    command line picks them), to the CL and Cm errors ``tolerance`` (default: the fidelity's
    ``trim_tolerance``); ``options`` and ``settings``: the fidelity's solver options, as
    :func:`tailless.solve` takes them; ``progress(iteration, max_iterations, step)`` is called
    at each Newton iteration."""
    fid = get_fidelity(fidelity)
    tolerance = fid.trim_tolerance if tolerance is None else tolerance
    prepared = fid.setup(aircraft, options, **settings)
    mass = mass or aircraft.mass
    if mass is None:
        raise InputError("mass", None, "MassProperties (the aircraft has none)")
    aircraft = aircraft.about_cg(mass)
    pitch = symmetric_pitch_controls(aircraft) if pitch is None else pitch
    if pitch is None:
        raise InputError("pitch", None, "the pitch controls and their gains, e.g. "
                         "{'elevon_left': 1, 'elevon_right': 1} (the aircraft has no flap "
                         "to pick by default)")
    for name in pitch:
        aircraft.control_parts(name)
    if not any(pitch.values()):
        raise InputError("pitch", pitch, "at least one control with a nonzero gain")
    ref = aircraft.reference
    cl_req = mass.mass * g * math.cos(gamma) / (condition.dynamic_pressure * ref.area)
    shared = fid.capabilities.shared_factorization
    alpha, command = condition.alpha, 0.0
    base = None                      # (solver, command) the iterates are solved on
    jacobian = None
    own_only = False                 # after a point converged on the base: solves of its own
    last = None                      # (state, residual) of the previous iterate

    def at(a, cmd) -> FlightCondition:
        return condition.replace(alpha=a, beta=0.0, p=0.0, q=0.0, r=0.0,
                                 deflections={**condition.deflections,
                                              **_allocate(aircraft, pitch, cmd)})

    for it in range(1, max_iterations + 1):
        violation = _limits_violation(aircraft, _allocate(aircraft, pitch, command))
        if violation:
            return _fail(condition, alpha, command, aircraft, pitch, it, violation)
        cond = at(alpha, command)
        near = (shared and not own_only and base is not None
                and abs(command - base[1]) <= REBASE)
        solver = (fid.build_solver(aircraft, cond, prepared, base[0]) if near else
                  fid.build_solver(aircraft, cond, prepared))
        res = solver.solve_one(cond)
        r = np.array([res.CL - cl_req, res.Cm])
        if progress:
            progress(it, max_iterations, f"alpha {to_deg(alpha):.3f} deg, CL error "
                                         f"{r[0]:+.1e}, Cm {r[1]:+.1e}")
        if abs(r[0]) < tolerance and abs(r[1]) < tolerance:
            if near and not solver.near_is_exact:
                own_only = True          # the point once more, on a solve of its own
                continue
            if not alpha_min <= alpha <= alpha_max:
                return _fail(cond, alpha, command, aircraft, pitch, it,
                             f"alpha {to_deg(alpha):.2f} deg outside [{to_deg(alpha_min):.1f}, "
                             f"{to_deg(alpha_max):.1f}] deg", res)
            return TrimResult(True, cond, alpha, command, _allocate(aircraft, pitch, command),
                              res.CL, res.Cm, it)
        state = np.array([alpha, command])
        if jacobian is None or (shared and not near and not own_only):
            base = (solver, command)
            jacobian = _jacobian(fid, aircraft, prepared, pitch, cond, res, solver, command, at)
            if jacobian is None:
                return _fail(cond, alpha, command, aircraft, pitch, it,
                             "the pitch controls' limits leave no room to probe their "
                             "effectiveness", res)
            if abs(np.linalg.det(jacobian)) < 1e-12:
                return _fail(cond, alpha, command, aircraft, pitch, it,
                             "the pitch controls have no pitching effectiveness here", res)
        elif last is not None:           # Broyden's update along the step just taken
            step, change = state - last[0], r - last[1]
            jacobian = jacobian + np.outer(change - jacobian @ step, step) / (step @ step)
        last = (state, r)
        da, dc = np.linalg.solve(jacobian, -r)
        alpha += float(np.clip(da, -ALPHA_STEP, ALPHA_STEP))
        command += float(np.clip(dc, -math.radians(10), math.radians(10)))
        if not alpha_min - ALPHA_MARGIN <= alpha <= alpha_max + ALPHA_MARGIN:
            return _fail(cond, alpha, command, aircraft, pitch, it,
                         f"the iteration went to alpha {to_deg(alpha):.2f} deg, outside "
                         f"[{to_deg(alpha_min):.1f}, {to_deg(alpha_max):.1f}] deg by more than "
                         f"{to_deg(ALPHA_MARGIN):g} deg: no trim in that range", res)
    return _fail(condition, alpha, command, aircraft, pitch, max_iterations,
                 f"no convergence in {max_iterations} iterations")


def _jacobian(fid, aircraft, prepared, pitch, cond, res, solver, command, at
              ) -> np.ndarray | None:
    """d(CL, Cm)/d(alpha, command) at ``cond`` (solved as ``res`` by ``solver``): the alpha
    column exact where the fidelity has sensitivities, the command column the linearized
    control derivative on the solver's factorization where it shares it; central differences
    of full solves otherwise (one-sided at a control limit; None where the limits leave no
    room for the probe)."""
    if fid.capabilities.exact_sensitivities:
        sens = solver.flow_sensitivities(cond)["alpha"]
        a = cond.alpha
        column_a = (sens["CX"] * math.sin(a) - sens["CZ"] * math.cos(a) + res.CX * math.cos(a)
                    + res.CZ * math.sin(a)), sens["Cm"]
    else:
        h = STEPS["alpha"]
        plus, minus = solver.solve([perturbed(cond, "alpha", s * h, aircraft) for s in (1, -1)])
        column_a = (plus.CL - minus.CL) / (2 * h), (plus.Cm - minus.Cm) / (2 * h)
    if fid.capabilities.shared_factorization and fid.capabilities.exact_sensitivities:
        h = LINEAR_STEPS["control"]
        if _limits_violation(aircraft, _allocate(aircraft, pitch, command + h)):
            h = -h
        c = at(cond.alpha, command + h)
        moved = fid.build_solver(aircraft, c, prepared, solver).solve_one(c)
        base = solver.solve_one(cond)    # on the factorization, as its neighbour
        column_c = (moved.CL - base.CL) / h, (moved.Cm - base.Cm) / h
    else:   # central differences, one-sided at a control limit (the probe stays inside,
        for h in (math.radians(0.5 / 4**k) for k in range(4)):   # smaller where it must)
            ends = [command + s * h for s in (1, -1)]
            ends = [c if not _limits_violation(aircraft, _allocate(aircraft, pitch, c))
                    else command for c in ends]
            if ends[0] != ends[1]:
                break
        else:
            return None      # no room inside the limits for the probe
        plus, minus = (fid.build_solver(aircraft, c, prepared).solve_one(c)
                       for c in (at(cond.alpha, e) for e in ends))
        span = ends[0] - ends[1]
        column_c = (plus.CL - minus.CL) / span, (plus.Cm - minus.Cm) / span
    return np.array([[column_a[0], column_c[0]], [column_a[1], column_c[1]]])


def _fail(cond, alpha, command, aircraft, pitch, iterations, reason, res=None) -> TrimResult:
    return TrimResult(False, cond, alpha, command, _allocate(aircraft, pitch, command),
                      res.CL if res is not None else math.nan,
                      res.Cm if res is not None else math.nan, iterations, reason)


def sideslip_trim(aircraft: Aircraft, derivatives: StabilityDerivatives, beta: float,
                  roll: dict, yaw: dict, mass: MassProperties | None = None,
                  condition: FlightCondition | None = None, gamma: float = 0.0,
                  g: float = G0) -> TrimResult:
    """Steady sideslip at ``beta`` [rad] about the derivatives' (trimmed) condition: roll and
    yaw commands (allocated by gains) and the bank angle (module docstring)."""
    mass = mass or aircraft.mass
    if mass is None or condition is None:
        raise InputError("mass/condition", None, "the mass properties and the reference "
                         "condition (speed, density)")
    check_moments_about_cg(derivatives.reference, mass)
    d = derivatives.stability

    def column(coef, allocation):
        return sum(g_ * d[f"{coef}_{name}"] for name, g_ in allocation.items())

    a = np.array([[column("Cl", roll), column("Cl", yaw)],
                  [column("Cn", roll), column("Cn", yaw)]])
    rhs = -beta * np.array([d["Cl_beta"], d["Cn_beta"]])
    if abs(np.linalg.det(a)) < 1e-14:
        return TrimResult(False, condition, derivatives.alpha0, 0.0, {}, derivatives.base["CL"],
                          derivatives.base["Cm"], 0, "roll and yaw controls are not independent "
                          "(singular Cl/Cn control matrix)")
    da, dr = np.linalg.solve(a, rhs)
    defl = {}
    for allocation, cmd in ((roll, da), (yaw, dr)):
        for name, gain in allocation.items():
            defl[name] = defl.get(name, 0.0) + gain * cmd
    cy = d["CY_beta"] * beta + column("CY", roll) * da + column("CY", yaw) * dr
    cw = mass.mass * g / (condition.dynamic_pressure * derivatives.reference.area)
    ratio = -cy / (cw * math.cos(gamma))
    reason = _limits_violation(aircraft, defl)
    if abs(ratio) > 1:
        reason = reason or f"side force {cy:.4f} exceeds the weight component"
    phi = math.asin(max(-1.0, min(1.0, ratio)))
    return TrimResult(not reason, condition.replace(beta=beta), derivatives.alpha0, 0.0, defl,
                      derivatives.base["CL"], derivatives.base["Cm"], 1, reason, phi,
                      {"roll_command": da, "yaw_command": dr, "CY": cy})
