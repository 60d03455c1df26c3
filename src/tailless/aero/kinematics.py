"""Kinematics and force bookkeeping shared by the solvers (DESIGN.md section 1 conventions).

The relative wind at a point r of the aircraft, in the geometry frame: the freestream
(u, v, w) = V (cos a cos b, sin b, sin a cos b) of the aircraft's motion in body axes, reversed
and turned into geometry axes, minus the velocity omega x (r - r_ref) of the point due to the
body rates. The geometry<->body flip is a proper rotation, so cross products carry over.
"""

from __future__ import annotations

import math

import numpy as np

from ..conditions import FlightCondition
from ..errors import InputError
from ..frames import vector_geometry_to_body
from ..geometry.aircraft import Reference
from .result import Coefficients, wind_axes


def freestream_geometry(condition: FlightCondition) -> np.ndarray:
    """Relative wind far from the aircraft [m/s], geometry axes (x aft, y right, z up)."""
    a, b, v = condition.alpha, condition.beta, condition.V
    motion_body = v * np.array([math.cos(a) * math.cos(b), math.sin(b), math.sin(a) * math.cos(b)])
    return vector_geometry_to_body(-motion_body)   # the flip is its own inverse


def rates_geometry(condition: FlightCondition) -> np.ndarray:
    """Body rates (p, q, r) [rad/s] as an angular-velocity vector in geometry axes."""
    return vector_geometry_to_body(np.array([condition.p, condition.q, condition.r]))


def relative_wind(points, condition: FlightCondition, reference: Reference) -> np.ndarray:
    """(N, 3) relative wind [m/s] at points (N, 3) of the aircraft, geometry axes. Refuses body
    rates that move a point as fast as the aircraft flies (reversed flow: outside a steady
    potential-flow solution)."""
    r = np.asarray(points, dtype=float) - np.asarray(reference.point)
    turning = np.cross(rates_geometry(condition), r)
    fastest = float(np.sqrt((turning**2).sum(axis=1)).max(initial=0.0)) / condition.V
    if fastest >= 1.0:
        hats = condition.nondimensional_rates(reference.span, reference.chord)
        raise InputError("body rates (p, q, r)", (condition.p, condition.q, condition.r),
                         "rates under which every point of the aircraft moves slower than it "
                         f"flies (here up to {fastest:.3g} times the flight speed; rate hats "
                         "p b/2V, q c/2V, r b/2V = " + ", ".join(f"{h:.3g}" for h in hats) + ")")
    return freestream_geometry(condition) - turning


def motion_direction_body(condition: FlightCondition) -> np.ndarray:
    """Unit vector of the aircraft's velocity in body axes (the drag acts along minus it)."""
    a, b = condition.alpha, condition.beta
    return np.array([math.cos(a) * math.cos(b), math.sin(b), math.sin(a) * math.cos(b)])


def coefficients(force_g, moment_g, condition: FlightCondition, reference: Reference,
                 cdi: float, cd0: float = 0.0, cd0_arm_body=(0.0, 0.0, 0.0)) -> Coefficients:
    """Coefficients from the total force [N] and moment about the reference point [N m] in
    geometry axes. ``cdi``: Trefftz-plane induced drag coefficient. ``cd0``: a profile drag
    coefficient acting along the relative wind at ``cd0_arm_body`` [m] from the reference point
    (body axes); it enters the body-axis forces and moments and CD = cdi + cd0."""
    qs = condition.dynamic_pressure * reference.area
    fb = vector_geometry_to_body(force_g) / qs
    mb = vector_geometry_to_body(moment_g) / qs
    if cd0:
        drag = -cd0 * motion_direction_body(condition)
        fb = fb + drag
        mb = mb + np.cross(np.asarray(cd0_arm_body, dtype=float), drag)
    a, b = condition.alpha, condition.beta
    cl, cd_near, cyw = wind_axes(fb[0], fb[1], fb[2], a, b)
    return Coefficients(CX=float(fb[0]), CY=float(fb[1]), CZ=float(fb[2]), CL=float(cl),
                        CD=float(cdi + cd0), CYw=float(cyw), Cl=float(mb[0] / reference.span),
                        Cm=float(mb[1] / reference.chord), Cn=float(mb[2] / reference.span),
                        CD_nearfield=float(cd_near), CDi=float(cdi), CD0=float(cd0))
