"""Where potential flow ends: warnings on results beyond the range the potential solvers can
represent (attached flow, Prandtl-Glauert's subsonic range) and on a geometry whose area is not
its reference's (a mistyped reference, or a section of zero chord), so that such a number is
never given silently."""

from __future__ import annotations

import math

from ...conditions import FlightCondition
from ...geometry.aircraft import Reference
from ..diagnostics import SolverWarning

ALPHA_LIMIT_DEG = 30.0   # |alpha|, |beta| beyond which potential flow's attached-flow answer
                         # is warned of (chosen here: the paper's sweep ends at 30 deg; a delta's
                         # leading-edge vortex bursts near 30-40 deg, Polhamus TN D-3767)
MACH_LIMIT = 0.7         # Prandtl-Glauert's (Goethert's) linear compressibility, reasonable to
                         # about M 0.7 for thin sections (Anderson, Fundamentals of Aerodynamics,
                         # sec. 11.4); beyond, shocks that the solvers do not have
AREA_TOLERANCE = 0.4     # |planform area / reference area - 1| warned of (chosen here; a zero
                         # root chord halves the area, and a fin adds no planform)


def condition_warnings(condition: FlightCondition) -> list[SolverWarning]:
    """``flow_range`` warnings for flow angles beyond ALPHA_LIMIT_DEG and a Mach number beyond
    MACH_LIMIT."""
    found = []
    for name, angle in (("alpha", condition.alpha), ("beta", condition.beta)):
        if abs(math.degrees(angle)) > ALPHA_LIMIT_DEG:
            found.append(SolverWarning(
                "flow_range", f"{name} {math.degrees(angle):.4g} deg is beyond "
                f"{ALPHA_LIMIT_DEG:g} deg: potential flow gives the attached flow, whereas the "
                "real flow separates there; treat the forces as an upper bound"))
    if condition.M > MACH_LIMIT:
        found.append(SolverWarning(
            "flow_range", f"Mach {condition.M:.3g} is beyond {MACH_LIMIT:g}: Prandtl-Glauert's "
            "linear compressibility misses the shocks of transonic flow (the 'euler' and "
            "'rans' fidelities solve the nonlinear flow up to Mach 0.9)"))
    return found


def area_warnings(planform_area: float, reference: Reference) -> list[SolverWarning]:
    """A ``reference_area`` warning where the geometry's planform area [m^2] (projected on the
    x-y plane) differs from the reference area by more than AREA_TOLERANCE of it."""
    ratio = planform_area / reference.area
    if abs(ratio - 1.0) <= AREA_TOLERANCE:
        return []
    return [SolverWarning(
        "reference_area", f"the geometry's planform area {planform_area:.4g} m^2 is "
        f"{ratio:.3g} times the reference area {reference.area:.4g} m^2: every coefficient is "
        "scaled by the reference; check the reference area, and sections of zero chord")]
