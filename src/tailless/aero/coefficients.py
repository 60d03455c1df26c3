"""Force and moment coefficients (conventions: ``docs/conventions.md``), and the coefficients
of a force and a moment in geometry axes, the step from any solver's loads to its result."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from ..conditions import FlightCondition
from ..frames import vector_geometry_to_body
from ..geometry.aircraft import Reference
from .motion import flight_direction_body


@dataclass(frozen=True)
class Coefficients:
    """Force and moment coefficients.

    Body axes (x forward, y right, z down): CX, CY, CZ; CA = -CX (axial, aft), CN = -CZ (normal,
    up). Wind axes: CL (normal to V in the symmetry plane, up), CD (along -V), CYw (wind-axes
    side force). ``CD`` is the Trefftz-plane induced drag ``CDi`` plus profile/viscous parts
    ``CD0``; ``CD_nearfield`` is the drag from the integrated surface forces. Moments about the
    moment reference point, body axes: Cl (roll, right wing down), Cm (pitch, nose up), Cn
    (yaw, nose right); divided by q S b, q S c, q S b.
    """

    CX: float
    CY: float
    CZ: float
    CL: float
    CD: float
    CYw: float
    Cl: float
    Cm: float
    Cn: float
    CD_nearfield: float
    CDi: float
    CD0: float = 0.0

    @property
    def CA(self) -> float:
        return -self.CX

    @property
    def CN(self) -> float:
        return -self.CZ

    def to_dict(self) -> dict[str, float]:
        out = asdict(self)
        out.update(CA=self.CA, CN=self.CN)
        return out


HARMONIC = ("CL", "CD_nearfield", "CX", "CY", "CZ", "Cl", "Cm", "Cn")   # what a run reports


def harmonic_coefficients(force_g, moment_g, condition: FlightCondition,
                          reference: Reference) -> dict[str, complex]:
    """{name: complex amplitude} of the coefficients HARMONIC of a harmonic force [N] and
    moment about the reference point [N m] given as complex amplitudes in geometry axes (the
    coefficients are linear in them: real and imaginary parts apart, about the mean
    condition's axes)."""
    real = coefficients(force_g.real, moment_g.real, condition, reference, cdi=0.0)
    imag = coefficients(force_g.imag, moment_g.imag, condition, reference, cdi=0.0)
    return {k: complex(getattr(real, k), getattr(imag, k)) for k in HARMONIC}


def wind_axes(cx, cy, cz, alpha, beta):
    """(CL, CD, CYw) from body-axis force coefficients."""
    ca, sa, cb, sb = math.cos(alpha), math.sin(alpha), math.cos(beta), math.sin(beta)
    cl = cx * sa - cz * ca
    cd = -(cx * ca * cb + cy * sb + cz * sa * cb)
    cyw = -cx * ca * sb + cy * cb - cz * sa * sb
    return cl, cd, cyw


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
        drag = -cd0 * flight_direction_body(condition)
        fb = fb + drag
        mb = mb + np.cross(np.asarray(cd0_arm_body, dtype=float), drag)
    a, b = condition.alpha, condition.beta
    cl, cd_near, cyw = wind_axes(fb[0], fb[1], fb[2], a, b)
    return Coefficients(CX=float(fb[0]), CY=float(fb[1]), CZ=float(fb[2]), CL=float(cl),
                        CD=float(cdi + cd0), CYw=float(cyw), Cl=float(mb[0] / reference.span),
                        Cm=float(mb[1] / reference.chord), Cn=float(mb[2] / reference.span),
                        CD_nearfield=float(cd_near), CDi=float(cdi), CD0=float(cd0))
