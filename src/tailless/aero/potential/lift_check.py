"""The potential solvers' lift self-check: the lift of the surface loads against the lift of
the circulation left in the wake (the Trefftz plane). The two are one lift computed twice; on
a mesh or lattice that does not resolve the flow (a thin leading edge, a deflected control on
few panels, strips twisted on edge at a joint) the surface loads stray first, so a result whose
two lifts part carries a ``lift_gap`` warning naming the surfaces where they part."""

from __future__ import annotations

import math

import numpy as np

from ...geometry.aircraft import Reference
from ..diagnostics import SolverWarning

LIFT_GAP = 0.05   # tolerated |CL / CL_trefftz - 1| on top of 1 - cos(alpha), both methods: a
                  # threshold chosen here. Converged ICE 101 panel meshes stay within 1 % at low
                  # alpha; 48 user-style lattices (wings, fins, winglets, the ICE 101) within
                  # 1.6 % to 10 deg and 1 - cos(alpha) + 0.2 % at 20 deg, the ICE 101's 30-deg
                  # SSD at zero lift -3.5 % (the linear wake); joints turned on edge -16 to -53 %


def lift_gap(cl: float, cl_trefftz: float, floor: float) -> float:
    """(surface loads' CL - the wake's CL) / |the wake's CL|, or / ``floor`` near zero lift
    (:func:`lift_gap_floor`)."""
    return (cl - cl_trefftz) / max(abs(cl_trefftz), floor)


def lift_gap_floor(reference: Reference) -> float:
    """The scale of the lift gap near zero lift, where a cambered wing's two lifts are both
    small: the lift of 2 deg of alpha (a scale chosen here) at Helmbold's lift slope
    2 pi A / (2 + sqrt(A^2 + 4)) of the reference aspect ratio A = b^2 / S (Helmbold 1942, a
    lifting-surface estimate for low aspect ratios)."""
    a = reference.span**2 / reference.area
    return 2 * math.pi * a / (2 + math.sqrt(a * a + 4)) * math.radians(2.0)


def gap_surfaces(names, cl_loads, cl_wake, scale: float, share: float) -> tuple[str, ...]:
    """The surfaces whose own loads' lift and wake lift (per surface, as coefficients on the
    aircraft's reference) part most: the largest, and any other parting by more than ``share``
    of the aircraft's lift ``scale``, largest first."""
    parts = np.abs(np.asarray(cl_loads, float) - np.asarray(cl_wake, float)) / scale
    order = np.argsort(-parts)
    return tuple(names[k] for n, k in enumerate(order) if n == 0 or parts[k] > share)


def lift_gap_warning(gap: float, cl: float, cl_trefftz: float, alpha: float, advice: str,
                     surfaces: tuple[str, ...] = ()) -> list[SolverWarning]:
    """A ``lift_gap`` warning when the :func:`lift_gap` ``gap`` exceeds LIFT_GAP +
    1 - cos(alpha) [rad] (the wake's own linearization); ``advice``: what to change,
    ``surfaces``: where the two lifts part most."""
    if abs(gap) <= LIFT_GAP + 1 - math.cos(alpha):
        return []
    where = f" (most on {', '.join(repr(s) for s in surfaces)})" if surfaces else ""
    return [SolverWarning(
        "lift_gap", f"the surface loads' CL {cl:.4f} differs from the wake's Trefftz-plane CL "
        f"{cl_trefftz:.4f} by {100 * gap:+.1f} %{where}: {advice}", surfaces=surfaces)]
