"""Rigid-body motion of the aircraft: the relative wind at points fixed to it.

The solvers work in the geometry frame, fixed to the aircraft (conventions:
``docs/conventions.md``). A :class:`Motion` gives the relative wind at such points at time t:
the wind far from the aircraft, minus each point's velocity from the body rates about the
moment reference point. Steady flight (:class:`SteadyFlight`: a flight condition's speed, flow
angles and rates) is the motion that is the same at every t. The geometry<->body flip is a
proper rotation, so cross products carry over between the frames.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod

import numpy as np

from ..conditions import FlightCondition
from ..errors import InputError
from ..frames import vector_geometry_to_body
from ..geometry.aircraft import Reference


def flight_direction_body(condition: FlightCondition) -> np.ndarray:
    """Unit vector of the aircraft's velocity in body axes: (cos a cos b, sin b, sin a cos b)
    (the drag acts along minus it)."""
    a, b = condition.alpha, condition.beta
    return np.array([math.cos(a) * math.cos(b), math.sin(b), math.sin(a) * math.cos(b)])


def flight_direction_derivative(condition: FlightCondition, variable: str) -> np.ndarray:
    """d(:func:`flight_direction_body`)/dx for a flow variable: nonzero for alpha and beta."""
    a, b = condition.alpha, condition.beta
    if variable == "alpha":
        return np.array([-math.sin(a) * math.cos(b), 0.0, math.cos(a) * math.cos(b)])
    if variable == "beta":
        return np.array([-math.cos(a) * math.sin(b), math.cos(b), -math.sin(a) * math.sin(b)])
    return np.zeros(3)


def freestream_geometry(condition: FlightCondition) -> np.ndarray:
    """Relative wind far from the aircraft [m/s], geometry axes (x aft, y right, z up)."""
    motion_body = condition.V * flight_direction_body(condition)
    return vector_geometry_to_body(-motion_body)   # the flip is its own inverse


def rates_geometry(condition: FlightCondition) -> np.ndarray:
    """Body rates (p, q, r) [rad/s] as an angular-velocity vector in geometry axes."""
    return vector_geometry_to_body(np.array([condition.p, condition.q, condition.r]))


def wind_derivatives(points, condition: FlightCondition, reference: Reference) -> dict:
    """d(relative wind)/dx (N, 3) [m/s per unit x] at points, geometry axes, for the flow
    variables (rates as p^ = p b / 2V, q^ = q c / 2V, r^ = r b / 2V)."""
    v = condition.V
    r = np.asarray(points, dtype=float) - np.asarray(reference.point)
    n = len(r)
    d_motion = {k: v * flight_direction_derivative(condition, k) for k in ("alpha", "beta")}
    out = {k: np.broadcast_to(vector_geometry_to_body(-d), (n, 3)).copy()
           for k, d in d_motion.items()}
    scale = {"p": 2 * v / reference.span, "q": 2 * v / reference.chord,
             "r": 2 * v / reference.span}
    for k, axis in (("p", 0), ("q", 1), ("r", 2)):
        omega_b = np.zeros(3)
        omega_b[axis] = scale[k]
        out[k] = -np.cross(vector_geometry_to_body(omega_b), r)
    return out


class Motion(ABC):
    """A prescribed rigid-body motion of the aircraft."""

    @abstractmethod
    def relative_wind(self, points, t: float = 0.0) -> np.ndarray:
        """(N, 3) relative wind [m/s] at body-fixed points (N, 3) [m] at time ``t`` [s],
        geometry axes."""


class SteadyFlight(Motion):
    """Steady flight at ``condition`` (speed, alpha, beta, body rates), rates about the
    ``reference`` point."""

    def __init__(self, condition: FlightCondition, reference: Reference):
        self.condition, self.reference = condition, reference

    def relative_wind(self, points, t: float = 0.0) -> np.ndarray:
        """The relative wind (the same at every ``t``). Refuses body rates that move a point
        as fast as the aircraft flies (reversed flow: outside a steady potential-flow
        solution)."""
        condition, reference = self.condition, self.reference
        r = np.asarray(points, dtype=float) - np.asarray(reference.point)
        turning = np.cross(rates_geometry(condition), r)
        fastest = float(np.sqrt((turning**2).sum(axis=1)).max(initial=0.0)) / condition.V
        if fastest >= 1.0:
            hats = condition.nondimensional_rates(reference.span, reference.chord)
            raise InputError("body rates (p, q, r)", (condition.p, condition.q, condition.r),
                             "rates under which every point of the aircraft moves slower than "
                             f"it flies (here up to {fastest:.3g} times the flight speed; rate "
                             "hats p b/2V, q c/2V, r b/2V = " + ", ".join(f"{h:.3g}" for h in
                                                                           hats) + ")")
        return freestream_geometry(condition) - turning


def one_frequency(motions) -> tuple[tuple, float]:
    """(motions, omega [rad/s]): ``motions`` as a tuple, checked to be Oscillations of one
    frequency (what one frequency-domain solve takes)."""
    motions = tuple(motions)
    if not motions or not all(isinstance(m, Oscillation) for m in motions):
        raise InputError("motion", [type(m).__name__ for m in motions],
                         "tailless Oscillations")
    omega = motions[0].omega
    if any(not math.isclose(m.omega, omega, rel_tol=1e-12) for m in motions):
        raise InputError("motion", [m.omega for m in motions], "motions of one frequency")
    return motions, omega


class Oscillation(Motion):
    """A small harmonic motion of the aircraft flying at ``condition``, from t = 0, at the
    reduced frequency k = w c / (2 V) on the reference chord c (Theodorsen's k on the
    semichord; the lateral derivatives' k_b = w b / (2 V) follows from w). Rotations
    ("pitch", "roll", "yaw": about the body's y, x, z axes through the ``reference`` point,
    angle theta(t) = amplitude sin(w t) [rad], the flight path fixed, so the wind turns in the
    body frame and the body rate is theta-dot) and translations ("plunge": up, normal to the
    flight path in the plane of symmetry, alpha = alpha0 - h-dot / V; "sideslip": to the
    right, normal to the path, beta = beta0 + y-dot / V; displacement amplitude sin(w t) [m]).
    To first order, pitch turns alpha by theta, roll beta by theta sin(alpha), yaw beta by
    -theta cos(alpha) (at beta 0)."""

    ROTATIONS = {"roll": 0, "pitch": 1, "yaw": 2}   # body axis of each rotation
    TRANSLATIONS = ("plunge", "sideslip")
    KINDS = tuple(ROTATIONS) + TRANSLATIONS

    def __init__(self, condition: FlightCondition, reference: Reference, kind: str,
                 amplitude: float, reduced_frequency: float):
        if kind not in self.KINDS:
            raise InputError("kind", kind, " or ".join(repr(k) for k in self.KINDS))
        for name, value in (("amplitude", amplitude), ("reduced_frequency", reduced_frequency)):
            if not (isinstance(value, (int, float)) and math.isfinite(value)):
                raise InputError(name, value, "a finite number")
        if reduced_frequency <= 0:
            raise InputError("reduced_frequency", reduced_frequency, "k = w c / (2 V) > 0")
        self.condition, self.reference, self.kind = condition, reference, kind
        self.amplitude = float(amplitude)
        self.omega = 2.0 * condition.V * reduced_frequency / reference.chord

    @property
    def direction(self) -> np.ndarray:
        """Geometry axes: a rotation's axis (unit), or a translation's direction of motion
        (plunge along d(wind)/d(alpha) / V, sideslip along -d(wind)/d(beta) / V: unit at beta
        0)."""
        if self.kind in self.ROTATIONS:
            axis = np.zeros(3)
            axis[self.ROTATIONS[self.kind]] = 1.0
            return vector_geometry_to_body(axis)
        d = wind_derivatives(np.asarray(self.reference.point)[None], self.condition,
                             self.reference)
        return (d["alpha"][0] if self.kind == "plunge" else -d["beta"][0]) / self.condition.V

    def flow_angle_turns(self) -> tuple[float, float]:
        """(d alpha, d beta) per radian of a rotation's angle (the flight path fixed): the mean
        wind's turn -e x W0 resolved on d(wind)/d(alpha), d(wind)/d(beta) and the wind itself
        (the speed, which a rotation keeps)."""
        if self.kind not in self.ROTATIONS:
            raise InputError("kind", self.kind, " or ".join(repr(k) for k in self.ROTATIONS))
        c, point = self.condition, np.asarray(self.reference.point)[None]
        d = wind_derivatives(point, c, self.reference)
        mean = freestream_geometry(c)
        basis = np.column_stack([d["alpha"][0], d["beta"][0], mean / c.V])
        turns = np.linalg.solve(basis, -np.cross(self.direction, mean))
        return float(turns[0]), float(turns[1])

    def harmonic_wind(self, points) -> np.ndarray:
        """(N, 3) complex: the relative wind's first-order change at body points, as the
        amplitude w of Re(w e^(i omega t)) (the motion's linearization about ``condition``):
        theta = Re(-i A e^(iwt)) turns the mean wind W0 by -theta e x W0 and the body rate
        theta-dot e adds -theta-dot e x r; a translation's velocity Re(A w e^(iwt)) d adds
        minus itself."""
        e, a, w = self.direction, self.amplitude, self.omega
        if self.kind in self.TRANSLATIONS:
            return np.broadcast_to(-a * w * e, (len(points), 3)).astype(complex)
        r = np.asarray(points, dtype=float) - np.asarray(self.reference.point)
        mean = freestream_geometry(self.condition)
        return a * (1j * np.cross(e, mean)[None] - w * np.cross(e, r))

    def relative_wind(self, points, t: float = 0.0) -> np.ndarray:
        """The relative wind at ``t``: the mean wind turned into the rotated body (Rodrigues'
        formula, exact at any angle) less the body rate's turning, or less the translation's
        velocity."""
        e, w = self.direction, self.omega
        value, rate = self.amplitude * math.sin(w * t), self.amplitude * w * math.cos(w * t)
        steady = SteadyFlight(self.condition, self.reference)
        if self.kind in self.TRANSLATIONS:
            return steady.relative_wind(points, t) - rate * e
        mean = freestream_geometry(self.condition)
        turned = (mean * math.cos(value) - np.cross(e, mean) * math.sin(value)
                  + e * (e @ mean) * (1.0 - math.cos(value)))
        r = np.asarray(points, dtype=float) - np.asarray(self.reference.point)
        swing = rate * np.cross(e, r)
        fastest = float(np.sqrt((swing**2).sum(axis=1)).max(initial=0.0)) / self.condition.V
        if fastest >= 1.0:
            raise InputError("amplitude", self.amplitude, "an oscillation under which every "
                             "point of the aircraft moves slower than it flies (here up to "
                             f"{fastest:.3g} times the flight speed)")
        return turned - swing - np.cross(rates_geometry(self.condition), r)
