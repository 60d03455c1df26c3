"""The zero-alpha drag correction of Park et al. (2017), Eqs. 20-24, for the potential solvers.

A drag increment dCD0 (from one measurement or an estimate) acts along the relative wind at
the centroid of the lateral (side-view) area, a height dZ above the moment reference point.
Written as that force and its moment in body axes it gives

    CA* = CA + dCD0 cos a cos b,  CN* = CN + dCD0 sin a cos b,  CY* = CY - dCD0 sin b,
    Cl* = Cl - (dZ/b) dCD0 sin b, Cm* = Cm + (dZ/c) dCD0 cos a cos b,

which are the paper's Eqs. 20-24 at beta = 0 (the paper writes cos a sin b in Eqs. 22-23, and
drops cos b in 20, 21 and 24: differences of second order in beta).

The estimate (``estimate_cd0``): turbulent flat-plate skin friction (Prandtl-Schlichting,
Cf = 0.455 / (log10 Re)^2.58) on the reference chord's Reynolds number, times the wetted-to-
reference area ratio and Raymer's wing form factor 1 + 2 (t/c) + 60 (t/c)^4 (Raymer, Aircraft
Design, 6th ed., eq. 12.30, without the sweep/Mach terms).
"""

from __future__ import annotations

import math

import numpy as np

from ...conditions import FlightCondition
from ...geometry.aircraft import Aircraft
from ...geometry.mesh import SurfaceMesh

ProfileDrag = tuple[float, tuple[float, float, float]]   # (CD0, arm [m] in body axes)


def lateral_centroid_height(mesh: SurfaceMesh) -> float:
    """z [m] (geometry frame) of the centroid of the side-view projected area."""
    w = np.abs(mesh.vector_areas[:, 1])
    if w.sum() == 0:
        return float(mesh.centroids[:, 2].mean())
    return float(np.sum(w * mesh.centroids[:, 2]) / w.sum())


def estimate_cd0(aircraft: Aircraft, condition: FlightCondition, mesh: SurfaceMesh) -> float:
    """Estimated zero-lift drag coefficient dCD0 (module docstring)."""
    ref = aircraft.reference
    re = condition.reynolds(condition.reynolds_length or ref.chord)
    cf = 0.455 / math.log10(re) ** 2.58
    tc = max(s.airfoil.thickness_ratio for surf in aircraft.surfaces for s in surf.sections)
    form = 1.0 + 2.0 * tc + 60.0 * tc**4
    return cf * form * mesh.wetted_area / ref.area


def profile_drag(aircraft: Aircraft, condition: FlightCondition, mesh: SurfaceMesh | None,
                 viscous: bool | float, lateral_z: float) -> ProfileDrag:
    """(CD0 in all, its arm [m] from the reference point in body axes): the aircraft's cdp
    alone at the reference point, or, with a viscous correction (True: estimated on the panel
    ``mesh``, :func:`estimate_cd0`; a number: that dCD0), cdp + dCD0 together at the lateral
    area's centroid height ``lateral_z`` [m] (geometry frame)."""
    if viscous is False or viscous is None:
        return aircraft.cdp, (0.0, 0.0, 0.0)
    dcd0 = estimate_cd0(aircraft, condition, mesh) if viscous is True else float(viscous)
    dz = float(lateral_z) - aircraft.reference.point[2]
    return aircraft.cdp + dcd0, (0.0, 0.0, -dz)
