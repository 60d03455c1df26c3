"""Exact flow sensitivities of the linear potential solvers (``method="linear"``).

Both solvers are linear in the relative wind: their singularity strengths s solve A s = R w,
with w the relative wind at the solver's points, and their loads (surface forces, moments and
the Trefftz drag) are quadratic forms in (s, w). For a flow variable x (alpha, beta, and the
nondimensional body rates p^, q^, r^) the wind derivative dw/dx is analytic
(:func:`..motion.wind_derivatives`), ds/dx solves A ds = R dw on the same factorization, and
since a quadratic form Q satisfies exactly

    dQ(s, w)[ds, dw] = (Q(s + ds, w + dw) - Q(s - ds, w - dw)) / 2,

the load derivatives follow without truncation error. Only the Polhamus suction analogy is not
quadratic (it switches on positive thrust); with it the same difference is taken with a step of
1e-6 of the state.
"""

from __future__ import annotations

import numpy as np

from ...conditions import FlightCondition
from ...frames import vector_geometry_to_body
from ...geometry.aircraft import Reference
from ..motion import flight_direction_derivative


def directional(loads, state, dstate, wind, dwind, quadratic: bool):
    """Directional derivative of ``loads(state, wind)`` (a tuple of arrays)."""
    t = 1.0 if quadratic else 1e-6
    plus = loads(state + t * dstate, wind + t * dwind)
    minus = loads(state - t * dstate, wind - t * dwind)
    return tuple((p - m) / (2 * t) for p, m in zip(plus, minus))


def body_coefficient_derivatives(d_force_g, d_moment_g, d_drag, condition: FlightCondition,
                                 reference: Reference, profile, variable: str) -> dict:
    """d(CX, CY, CZ, Cl, Cm, Cn, CDi)/dx from load derivatives [N, N m per unit x], with the
    profile drag's change of direction for alpha and beta."""
    qs = condition.dynamic_pressure * reference.area
    fb = vector_geometry_to_body(d_force_g) / qs
    mb = vector_geometry_to_body(d_moment_g) / qs
    cd0, arm = profile
    if cd0:
        d_drag_vec = -cd0 * flight_direction_derivative(condition, variable)
        fb = fb + d_drag_vec
        mb = mb + np.cross(np.asarray(arm, dtype=float), d_drag_vec)
    return {"CX": fb[0], "CY": fb[1], "CZ": fb[2], "Cl": mb[0] / reference.span,
            "Cm": mb[1] / reference.chord, "Cn": mb[2] / reference.span, "CDi": d_drag / qs}
