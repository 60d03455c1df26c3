"""Nonlinear six-degree-of-freedom flight of a rigid aircraft on its tabulated aerodynamics
(:class:`~tailless.derivatives.database.AeroDatabase`): the body-axis equations of Stevens &
Lewis (Aircraft Control and Simulation, 3rd ed., sec. 1.7) over a flat, non-rotating Earth,

    m (u' + q w - r v) = X,   I w' + w x (I w) = (L, M, N),   Euler angles (phi, theta, psi),

X = q_bar S (CX, CY, CZ) + thrust + weight, moments about the c.g. (the database's reference
point must be it), q_bar and the Mach number from the speed at the reference condition's air
(density and speed of sound held: the linear model's assumption). Thrust is the linear model's
constant thrust (:mod:`~tailless.dynamics.linear`): fixed along the reference stability axis and
sized so that the reference flight is steady. Integrated by the classical fourth-order
Runge-Kutta method at 1 / STEPS_PER_SECOND s, the inputs linear between the time points as
python-control's ``forced_response`` takes them, so that a doublet is the same signal to both.

The result is a :class:`~.responses.Response` in the linear model's terms: perturbations of u, w
(reference stability axes) [m/s], q [rad/s], theta [rad], v [m/s], p, r [rad/s], phi, psi [rad]
(Euler angles of the reference stability axes).
"""

from __future__ import annotations

import math

import numpy as np

from ..conditions import G0, FlightCondition
from ..derivatives.database import AeroDatabase, OutsideDatabase
from ..dynamics.linear import check_moments_about_cg
from ..errors import InputError, TaillessError
from ..geometry.aircraft import MassProperties
from .responses import (STEPS_PER_SECOND, Response, check_response_input, input_gains,
                        input_signal)


class SimulationError(TaillessError):
    """A simulation that cannot start or go on (no steady flight on the tables)."""


def _rotation_y(angle: float) -> np.ndarray:
    """The direction cosines from body to axes turned by ``angle`` about body y (x_s = x_b
    cos a + z_b sin a)."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def _body_from_earth(phi: float, theta: float, psi: float) -> np.ndarray:
    """Direction cosines C (earth NED -> body) of the Euler angles [rad]."""
    cf, sf, ct, st, cp, sp = (math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta),
                              math.cos(psi), math.sin(psi))
    return np.array([[ct * cp, ct * sp, -st],
                     [sf * st * cp - cf * sp, sf * st * sp + cf * cp, sf * ct],
                     [cf * st * cp + sf * sp, cf * st * sp - sf * cp, cf * ct]])


def _euler(c: np.ndarray) -> tuple[float, float, float]:
    """(phi, theta, psi) [rad] of direction cosines earth -> axes."""
    return (math.atan2(c[1, 2], c[2, 2]), -math.asin(max(-1.0, min(1.0, c[0, 2]))),
            math.atan2(c[0, 1], c[0, 0]))


class SixDof:
    """The equations of motion of one aircraft on one database about one reference flight:
    ``derivative(state, deflections)`` for the state (u, v, w [m/s], p, q, r [rad/s], phi,
    theta, psi [rad]) and deflections {control: angle [rad]} (absolute)."""

    def __init__(self, database: AeroDatabase, mass: MassProperties,
                 condition: FlightCondition, gamma: float, g: float):
        self.db, self.mass, self.g = database, mass, g
        self.rho, self.sound = condition.rho, condition.speed_of_sound
        ref = database.reference
        self.S, self.b, self.c = ref.area, ref.span, ref.chord
        self.inertia = np.array([[mass.Ixx, 0.0, -mass.Ixz], [0.0, mass.Iyy, 0.0],
                                 [-mass.Ixz, 0.0, mass.Izz]])
        self.inverse_inertia = np.linalg.inv(self.inertia)
        self.speed, self.gamma = condition.V, gamma
        self.pitch = dict(database.pitch_controls)
        self.base = dict(database.base_deflections)
        self.thrust = np.zeros(3)
        self.alpha0, self.command0 = self._trim(condition.alpha)
        self.state0 = self._level(self.alpha0)
        self.deflections0 = self._deflected(self.command0)

    def _level(self, alpha: float) -> np.ndarray:
        """The state of wings-level flight at the reference speed and flight path."""
        v = self.speed
        return np.array([v * math.cos(alpha), 0.0, v * math.sin(alpha), 0.0, 0.0, 0.0, 0.0,
                         alpha + self.gamma, 0.0])

    def _deflected(self, command: float) -> dict:
        """The base deflections with the pitch controls moved by ``command`` [rad]."""
        return {**self.base, **{n: self.base.get(n, 0.0) + g * command
                                for n, g in self.pitch.items()}}

    def _balance(self, alpha: float, command: float) -> np.ndarray:
        """Sets the thrust along the stability x of ``alpha`` that balances the forces along
        it; returns (normal specific force [m/s^2], pitching moment [N m]) left."""
        axis = _rotation_y(alpha)
        state, deflections = self._level(alpha), self._deflected(command)
        self.thrust = np.zeros(3)
        force = self.loads(state, deflections)[0]
        self.thrust = -float(axis[0] @ force) * self.mass.mass * axis[0]
        force, moment = self.loads(state, deflections)
        return np.array([axis[2] @ force, moment[1] / (self.mass.mass * self.c)])

    def _trim(self, alpha: float) -> tuple[float, float]:
        """(alpha [rad], pitch command [rad]) of steady flight on the database's own tables
        from ``alpha``, by the pitch controls the database names (without them, alpha alone
        balancing the normal force, the moment left as it is)."""
        from scipy.optimize import root
        if not self.pitch:
            sol = root(lambda x: self._balance(x[0], 0.0)[:1], [alpha], tol=1e-12)
            found = (float(sol.x[0]), 0.0)
        else:
            sol = root(lambda x: self._balance(x[0], x[1]), [alpha, 0.0], tol=1e-12)
            found = (float(sol.x[0]), float(sol.x[1]))
        if not sol.success:
            raise SimulationError(f"no steady flight on the aerodynamic database near alpha "
                                  f"{math.degrees(alpha):.4g} deg: {sol.message}")
        self._balance(*found)
        return found

    def _aero(self, state, deflections) -> tuple[np.ndarray, np.ndarray]:
        """(force (3,) [N], moment (3,) [N m]) of the aerodynamics, body axes."""
        u, v, w, p, q, r = state[:6]
        speed = math.sqrt(u * u + v * v + w * w)
        alpha, beta = math.atan2(w, u), math.asin(v / speed)
        k = 2.0 * speed
        co = self.db.coefficients(alpha, beta, p * self.b / k, q * self.c / k, r * self.b / k,
                                  speed / self.sound, deflections)
        qs = 0.5 * self.rho * speed * speed * self.S
        return (qs * np.array([co["CX"], co["CY"], co["CZ"]]),
                qs * np.array([self.b * co["Cl"], self.c * co["Cm"], self.b * co["Cn"]]))

    def loads(self, state, deflections) -> tuple[np.ndarray, np.ndarray]:
        """(specific force (3,) [m/s^2] of aerodynamics, thrust and weight; aerodynamic
        moment (3,) [N m]), body axes."""
        force, moment = self._aero(state, deflections)
        phi, theta = state[6], state[7]
        weight = self.g * np.array([-math.sin(theta), math.sin(phi) * math.cos(theta),
                                    math.cos(phi) * math.cos(theta)])
        return (force + self.thrust) / self.mass.mass + weight, moment

    def derivative(self, state, deflections) -> np.ndarray:
        u, v, w, p, q, r, phi, theta, _ = state
        accel, moment = self.loads(state, deflections)
        sf, cf = math.sin(phi), math.cos(phi)
        omega = np.array([p, q, r])
        spin = self.inverse_inertia @ (moment - np.cross(omega, self.inertia @ omega))
        return np.array([accel[0] + r * v - q * w, accel[1] + p * w - r * u,
                         accel[2] + q * u - p * v, *spin,
                         p + math.tan(theta) * (q * sf + r * cf), q * cf - r * sf,
                         (q * sf + r * cf) / math.cos(theta)])


def nonlinear_response(database: AeroDatabase, mass: MassProperties,
                       condition: FlightCondition, kind: str = "doublet",
                       control: str | dict | None = None,
                       amplitude: float = math.radians(1.0),
                       width: float = 1.0, duration: float = 20.0,
                       initial: dict[str, float] | None = None, gamma: float = 0.0,
                       sas=None, g: float = G0) -> Response:
    """The response of the aircraft flying ``database`` with ``mass`` from the steady flight
    ``condition`` (its speed, alpha, air; the database's base deflections; flight path
    ``gamma`` [rad]) to a ``kind`` of input on ``control`` (as
    :func:`~.responses.linear_response` takes it; an impulse as the rate kick it gives the
    linear model is not defined here and refused), or from ``initial`` perturbations of u, w,
    q, theta, v, p, r, phi (stability axes). ``sas``: a
    :class:`~.augmentation.SasDesign` whose gains close the loops (the allocated
    deflections added to the input). Actuators follow their commands at once, held within
    their controls' position limits (the response's notes say which were held, how long)."""
    if kind == "impulse":
        raise InputError("kind", kind, "step, doublet or initial for a nonlinear response")
    check_response_input(kind, control, duration, width, initial, tuple(database.controls))
    check_moments_about_cg(database.reference, mass)
    model = SixDof(database, mass, condition, gamma, g)
    time = np.linspace(0.0, duration, int(round(duration * STEPS_PER_SECOND)) + 1)
    signal = input_signal(kind, time, float(amplitude), width)
    gains = input_gains(control)
    to_stability = _rotation_y(model.alpha0)
    state = model.state0.copy()
    if initial:
        state = _perturbed(model, state, to_stability, initial)

    saturated: dict[str, int] = {}

    def deflections(t: float, x: np.ndarray, count: bool = False) -> dict:
        """The deflections at time t and state x, each held within its position limits
        (time points where one is held counted for the notes when ``count``)."""
        out = dict(model.deflections0)
        command = float(np.interp(t, time, signal))
        for name, gain in gains.items():
            out[name] = out.get(name, 0.0) + gain * command
        if sas is not None:
            for name, extra in _feedback(sas, perturbations(x, model.state0, model.alpha0)).items():
                out[name] = out.get(name, 0.0) + extra
        for name, (lo, hi) in database.limits.items():
            if name in out and not lo <= out[name] <= hi:
                out[name] = min(max(out[name], lo), hi)
                if count:
                    saturated[name] = saturated.get(name, 0) + 1
        return out

    history = np.empty((len(time), len(state)))
    history[0] = state
    dt = time[1] - time[0]
    for n in range(len(time) - 1):
        t = time[n]
        try:
            k1 = model.derivative(state, deflections(t, state, count=True))
            x2 = state + 0.5 * dt * k1
            k2 = model.derivative(x2, deflections(t + 0.5 * dt, x2))
            x3 = state + 0.5 * dt * k2
            k3 = model.derivative(x3, deflections(t + 0.5 * dt, x3))
            x4 = state + dt * k3
            k4 = model.derivative(x4, deflections(t + dt, x4))
        except OutsideDatabase as outside:
            raise OutsideDatabase(f"at t = {t:.4g} s: {outside}") from None
        state = state + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        history[n + 1] = state
    rows = [perturbations(x, model.state0, model.alpha0) for x in history]
    states = {name: np.array([row[name] for row in rows]) for name in rows[0]}
    notes = tuple(f"{name} held at its position limit for {n * dt:.3g} s of {duration:.4g} s"
                  for name, n in saturated.items())
    return Response(time, states, signal if control else np.zeros_like(time), control, kind,
                    sas is not None, notes)


def perturbations(x: np.ndarray, x0: np.ndarray, alpha0: float) -> dict:
    """The linear model's perturbation states (module docstring) of the body state ``x`` (u,
    v, w [m/s], p, q, r [rad/s], phi, theta, psi [rad]) from the reference flight's ``x0`` at
    angle of attack ``alpha0`` [rad]."""
    to_stability = _rotation_y(alpha0)
    vel = to_stability @ (np.asarray(x[:3]) - np.asarray(x0[:3]))
    rates = to_stability @ np.asarray(x[3:6])
    phi, theta, psi = _euler(to_stability @ _body_from_earth(*x[6:9]))
    _, theta0, _ = _euler(to_stability @ _body_from_earth(*x0[6:9]))
    return {"u": vel[0], "w": vel[2], "q": rates[1], "theta": theta - theta0, "v": vel[1],
            "p": rates[0], "r": rates[2], "phi": phi, "psi": psi}


def _perturbed(model: SixDof, state: np.ndarray, to_stability: np.ndarray,
               initial: dict) -> np.ndarray:
    """The body state of the reference flight with the stability-axis perturbations
    ``initial`` ({state: value}) added."""
    known = ("u", "w", "q", "theta", "v", "p", "r", "phi")
    unknown = [k for k in initial if k not in known]
    if unknown:
        raise InputError("initial", unknown[0], "a state among " + ", ".join(known))
    given = {k: float(initial.get(k, 0.0)) for k in known}
    out = state.copy()
    back = to_stability.T
    out[:3] += back @ np.array([given["u"], given["v"], given["w"]])
    out[3:6] = back @ np.array([given["p"], given["q"], given["r"]])
    phi, theta, psi = _euler(to_stability @ _body_from_earth(*state[6:9]))
    turned = _body_from_earth(phi + given["phi"], theta + given["theta"], psi)
    out[6:9] = _euler(to_stability.T @ turned)
    return out


def _feedback(sas, x: dict) -> dict:
    """The deflection increments [rad] the design's gains command from perturbations ``x``."""
    lon = sas.open_loop.longitudinal.states
    lat = sas.open_loop.lateral.states
    cm = -sas.K_longitudinal @ np.array([x[s if s != "alpha" else "theta"] for s in lon])
    cl_cn = -sas.K_lateral @ np.array([x[s] for s in lat])
    moments = np.array([cl_cn[0], cm[0], cl_cn[1]])
    return dict(zip(sas.effectors, sas.allocation @ moments))

