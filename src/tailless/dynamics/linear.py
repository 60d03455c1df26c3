"""Small-perturbation equations of motion in stability axes (Etkin & Reid, Dynamics of Flight,
3rd ed., sec. 4.9; Stevens & Lewis sec. 2.6).

Reference flight: straight, symmetric, steady, at speed V and flight-path angle gamma; in
stability axes the reference alpha is zero, so theta0 = gamma. Thrust acts along x through the
c.g. and balances drag and the weight's component in trim, so the X-force coefficient is
CX0 = C_W sin gamma and CZ0 = -C_W cos gamma, C_W = m g / (q S). ``thrust="constant"`` (the
default; a jet, and AVL's eigenmodes, whose X_u is the drag's alone): the thrust does not change
with speed, so its coefficient C_T0 = CD + C_W sin gamma falls as 1 / V^2 and adds
C_Tu = -2 C_T0 to the aerodynamic CX_u (Etkin & Reid): in level flight X_u = -rho V S CD +
rho V S CX_u / 2, the drag damping of the phugoid. ``thrust="in_derivatives"``: CX_u already
holds the propulsion's speed dependence (Etkin's tables give C_xu = C_Tu - C_Du).

Longitudinal state (u, w, q, theta), lateral state (v, p, r, phi, psi); inputs: every control
[rad]. With dimensional derivatives (Etkin Table 4.4), e.g. X_u = rho V S CX0 + rho V S CX_u/2,
Z_w = rho V S CZ_alpha / 2, Z_q = rho V c S CZ_q / 4, Z_wdot = rho c S CZ_alphadot / 4,
L_p = rho V b^2 S Cl_p / 4, ..., the equations E xdot = K x + G delta are solved for
A = E^-1 K and B = E^-1 G; E carries the alphadot and betadot terms and the Ixz coupling.

``form="paper"`` names the fourth longitudinal state alpha, as Park et al. Eq. 10 do after
setting d(alpha) = d(theta) ("the angle of attack alpha is equivalent to the pitching angle
theta"). That identity holds only if the flight path does not rotate; the matrices are the same
as the standard form's, so the modes are too, and the true d(alpha) is w / V (the second state).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np

from ..conditions import G0, FlightCondition
from ..errors import InputError
from ..geometry.aircraft import MassProperties, Reference
from ..derivatives.table import StabilityDerivatives


@dataclass(frozen=True)
class StateSpaceBlock:
    """One decoupled set of equations: x' = A x + B u."""

    A: np.ndarray
    B: np.ndarray
    states: tuple[str, ...]
    inputs: tuple[str, ...]

    def to_dict(self) -> dict:
        """For JSON: the ``states`` and ``inputs`` names, and ``A`` and ``B`` as row lists."""
        return {"states": list(self.states), "inputs": list(self.inputs),
                "A": self.A.tolist(), "B": self.B.tolist()}

    def to_statespace(self):
        """python-control StateSpace with outputs = states."""
        import control
        n = len(self.states)
        return control.ss(self.A, self.B, np.eye(n), np.zeros((n, len(self.inputs))),
                          states=list(self.states), inputs=list(self.inputs),
                          outputs=list(self.states))


@dataclass(frozen=True)
class LinearModel:
    """Longitudinal and lateral linear models with their reference flight."""

    longitudinal: StateSpaceBlock
    lateral: StateSpaceBlock
    speed: float
    gamma: float
    derivatives: StabilityDerivatives
    mass: MassProperties
    density: float
    info: dict = field(default_factory=dict)

    def modes(self):
        from .modes import modes
        return modes(self)

    def to_statespace(self):
        """(longitudinal, lateral) python-control StateSpace systems."""
        return self.longitudinal.to_statespace(), self.lateral.to_statespace()


THRUST_MODELS = ("constant", "in_derivatives")
MODEL_DERIVATIVES = tuple((c, v) for c in ("CX", "CZ", "Cm")      # what linearize reads,
                          for v in ("u", "alpha", "q", "alphadot")) + tuple(  # the controls'
    (c, v) for c in ("CY", "Cl", "Cn") for v in ("beta", "p", "r", "betadot"))  # aside
LIFT_BALANCE = 0.01   # |CL / (C_W cos gamma) - 1| beyond which the reference flight is warned
                      # of as not steady (a threshold chosen here; trim converges to 1e-7)


def _lift_balance(d: StabilityDerivatives, needed: float, mass: float, q: float) -> list[str]:
    """A warning (also issued) when the derivatives' CL is not the weight's C_W cos(gamma):
    the model's reference flight is then no equilibrium, and its modes not the aircraft's."""
    if "CL" not in d.base or abs(d.base["CL"] - needed) <= LIFT_BALANCE * abs(needed):
        return []
    text = (f"linear model: CL {d.base['CL']:.4g} at the reference condition, but steady flight "
            f"of {mass:.4g} kg at q {q:.4g} Pa needs {needed:.4g}: the modes are not those of "
            "a steady flight; trim first (tl.trim, or tailless modes --trim)")
    warnings.warn(text, stacklevel=3)
    return [text]


def check_moments_about_cg(ref: Reference, mass: MassProperties) -> None:
    """Refuse coefficients whose moment reference point (``ref``) is not the c.g. of ``mass``
    (within 1e-6 reference chords): the equations of motion balance moments there."""
    gap = float(np.linalg.norm(np.subtract(ref.point, mass.cg)))
    if gap > 1e-6 * ref.chord:
        raise InputError("mass.cg", tuple(mass.cg), f"the coefficients' moment reference point "
                         f"{tuple(ref.point)} ({gap:.4g} m apart): the equations of motion "
                         "take moments about the c.g.; compute the derivatives on "
                         "aircraft.about_cg()")


def stability_axis_inertia(mass: MassProperties, alpha: float) -> tuple[float, float, float, float]:
    """(Ix, Iy, Iz, Ixz) [kg m^2] in stability axes from body axes rotated by alpha."""
    c, s = math.cos(alpha), math.sin(alpha)
    ix = mass.Ixx * c * c + mass.Izz * s * s - 2 * mass.Ixz * s * c
    iz = mass.Ixx * s * s + mass.Izz * c * c + 2 * mass.Ixz * s * c
    ixz = (mass.Ixx - mass.Izz) * s * c + mass.Ixz * (c * c - s * s)
    return ix, mass.Iyy, iz, ixz


def linearize(derivatives: StabilityDerivatives, mass: MassProperties,
              condition: FlightCondition, gamma: float = 0.0, form: str = "standard",
              g: float = G0, thrust: str = "constant", speed_terms: bool = True,
              apparent_mass=None) -> LinearModel:
    """The linear model (module docstring) from stability-axis derivatives, mass properties
    (body axes; rotated by the derivatives' alpha0), the reference condition (speed, density),
    the flight-path angle ``gamma`` [rad] and the ``thrust`` model ("constant" or
    "in_derivatives"). AVL's eigenmode model (:func:`avl_compatible_model`) drops the
    ``speed_terms`` (the u derivatives: compressibility's) and adds an ``apparent_mass``
    (:class:`~.apparent_mass.ApparentMass`) as its SYSMAT does."""
    if form not in ("standard", "paper"):
        raise InputError("form", form, "'standard' or 'paper'")
    if thrust not in THRUST_MODELS:
        raise InputError("thrust", thrust, " or ".join(f"'{t}'" for t in THRUST_MODELS))
    if not abs(gamma) < math.pi / 2:
        raise InputError("gamma", gamma, "a flight-path angle within +-90 deg (rad)")
    check_moments_about_cg(derivatives.reference, mass)
    d, ref = derivatives, derivatives.reference
    v, rho = condition.V, condition.rho
    m = mass.mass
    s_ref, c, b = ref.area, ref.chord, ref.span
    qs = 0.5 * rho * v * v * s_ref
    cw = m * g / qs
    cx0, cz0 = cw * math.sin(gamma), -cw * math.cos(gamma)
    notes = _lift_balance(d, cw * math.cos(gamma), m, qs / s_ref)
    ix, iy, iz, ixz = stability_axis_inertia(mass, d.alpha0)
    k = 0.5 * rho * v * s_ref              # force per (m/s) for a derivative per unit alpha
    def dv(coefficient, variable):
        return 0.0 if variable == "u" and not speed_terms else d.value(coefficient, variable)
    # longitudinal: dimensional derivatives (Etkin Table 4.4)
    # constant thrust (module docstring): C_Tu = -2 C_T0, C_T0 = CD + C_W sin(gamma)
    ct_u = -2.0 * (d.base.get("CD", 0.0) + cx0) if thrust == "constant" else 0.0
    xu = rho * v * s_ref * cx0 + k * (dv("CX", "u") + ct_u)
    zu = rho * v * s_ref * cz0 + k * dv("CZ", "u")
    mu = k * c * dv("Cm", "u")
    xw, zw, mw = k * dv("CX", "alpha"), k * dv("CZ", "alpha"), k * c * dv("Cm", "alpha")
    kq = 0.25 * rho * v * c * s_ref
    xq, zq, mq = kq * dv("CX", "q"), kq * dv("CZ", "q"), kq * c * dv("Cm", "q")
    kd = 0.25 * rho * c * s_ref
    xwd, zwd, mwd = kd * dv("CX", "alphadot"), kd * dv("CZ", "alphadot"), \
        kd * c * dv("Cm", "alphadot")
    th = gamma
    e_lon = np.array([[m, -xwd, 0, 0], [0, m - zwd, 0, 0], [0, -mwd, iy, 0], [0, 0, 0, 1]])
    k_lon = np.array([[xu, xw, xq, -m * g * math.cos(th)],
                      [zu, zw, zq + m * v, -m * g * math.sin(th)],
                      [mu, mw, mq, 0.0],
                      [0.0, 0.0, 1.0, 0.0]])
    # lateral
    yv, lv, nv = k * dv("CY", "beta"), k * b * dv("Cl", "beta"), k * b * dv("Cn", "beta")
    kp = 0.25 * rho * v * b * s_ref
    yp, lp, np_ = kp * dv("CY", "p"), kp * b * dv("Cl", "p"), kp * b * dv("Cn", "p")
    yr, lr, nr = kp * dv("CY", "r"), kp * b * dv("Cl", "r"), kp * b * dv("Cn", "r")
    kb = 0.25 * rho * b * s_ref
    yvd, lvd, nvd = kb * dv("CY", "betadot"), kb * b * dv("Cl", "betadot"), \
        kb * b * dv("Cn", "betadot")
    e_lat = np.array([[m - yvd, 0, 0, 0, 0],
                      [-lvd, ix, -ixz, 0, 0],
                      [-nvd, -ixz, iz, 0, 0],
                      [0, 0, 0, 1, 0],
                      [0, 0, 0, 0, 1]])
    k_lat = np.array([[yv, yp, yr - m * v, m * g * math.cos(th), 0.0],
                      [lv, lp, lr, 0.0, 0.0],
                      [nv, np_, nr, 0.0, 0.0],
                      [0.0, 1.0, math.tan(th), 0.0, 0.0],
                      [0.0, 0.0, 1.0 / math.cos(th), 0.0, 0.0]])
    controls = d.controls
    q_dyn = 0.5 * rho * v * v * s_ref
    g_lon = np.array([[q_dyn * dv("CX", n) for n in controls],
                      [q_dyn * dv("CZ", n) for n in controls],
                      [q_dyn * c * dv("Cm", n) for n in controls],
                      [0.0] * len(controls)]).reshape(4, len(controls))
    g_lat = np.array([[q_dyn * dv("CY", n) for n in controls],
                      [q_dyn * b * dv("Cl", n) for n in controls],
                      [q_dyn * b * dv("Cn", n) for n in controls],
                      [0.0] * len(controls), [0.0] * len(controls)]).reshape(5, len(controls))
    if apparent_mass is not None:
        _add_apparent_mass(apparent_mass, d.alpha0, m, v, g, th, e_lon, k_lon, e_lat, k_lat)
    a_lon, b_lon = np.linalg.solve(e_lon, k_lon), np.linalg.solve(e_lon, g_lon)
    a_lat, b_lat = np.linalg.solve(e_lat, k_lat), np.linalg.solve(e_lat, g_lat)
    lon_states = ("u", "w", "q", "theta") if form == "standard" else ("u", "w", "q", "alpha")
    info = {"C_W": cw, "inertia_stability_axes": (ix, iy, iz, ixz), "form": form,
            "thrust": thrust, "missing": d.missing, "warnings": notes,
            "speed_terms": speed_terms, "apparent_mass": apparent_mass is not None}
    return LinearModel(StateSpaceBlock(a_lon, b_lon, lon_states, controls),
                       StateSpaceBlock(a_lat, b_lat, ("v", "p", "r", "phi", "psi"), controls),
                       v, gamma, d, mass, rho, info)


def _add_apparent_mass(added, alpha0: float, m: float, v: float, g: float, th: float,
                       e_lon, k_lon, e_lat, k_lat) -> None:
    """Add an apparent mass and inertia (body axes) to the equations E x' = K x as AVL's
    SYSMAT has them (:mod:`.apparent_mass`): the mass matrix M = m + A and the inertia I + J
    on the accelerations, the momentum M V0 in the rates' W x P terms, and gravity acting as
    an acceleration of M (AVL's m^-1 F - g), in the stability axes of ``alpha0``."""
    c, s = math.cos(alpha0), math.sin(alpha0)
    turn = np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])   # body -> stability
    a = turn @ np.asarray(added.mass) @ turn.T
    j = turn @ np.asarray(added.inertia) @ turn.T
    big = m * np.eye(3) + a
    e_lon[0, 0], e_lon[0, 1] = e_lon[0, 0] + a[0, 0], e_lon[0, 1] + a[0, 2]
    e_lon[1, 0], e_lon[1, 1] = e_lon[1, 0] + a[2, 0], e_lon[1, 1] + a[2, 2]
    e_lon[2, 2] += j[1, 1]
    k_lon[0, 2] -= v * a[2, 0]                 # -(q x M V0)_x
    k_lon[1, 2] += v * a[0, 0]                 # -(q x M V0)_z: V (m + a_xx) q
    k_lon[0, 3] = -g * (big[0, 0] * math.cos(th) + big[0, 2] * math.sin(th))
    k_lon[1, 3] = -g * (big[2, 0] * math.cos(th) + big[2, 2] * math.sin(th))
    e_lat[0, 0] += a[1, 1]
    e_lat[1, 1] += j[0, 0]
    e_lat[1, 2] += j[0, 2]
    e_lat[2, 1] += j[2, 0]
    e_lat[2, 2] += j[2, 2]
    k_lat[0, 1] += v * a[2, 0]                 # -(W x M V0)_y: -r V (m + a_xx) + p V a_zx
    k_lat[0, 2] -= v * a[0, 0]
    k_lat[0, 3] = g * big[1, 1] * math.cos(th)
