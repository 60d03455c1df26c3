"""One entry point for every fidelity: ``tl.solve(aircraft, condition, fidelity=...)``.

Resolution: explicit ``n_chord`` (panels per side chordwise) and ``n_span`` (per half span), or
``panels=N`` for about N panels (N vortices for the VLM), the counts scaled from the aircraft's
own ratio. Several conditions at once are grouped by geometry (deflections) and Mach number,
and for the panel method's default wake by flow angles too; each group shares one assembled
and factorized system.

Wake (panel method): ``wake="freestream"`` (the default, but over AVL's z image plane and
where a surface stands behind another's trailing edge, a tail or fin behind a wing, where
``"x"`` is) lays the prescribed wake along the
condition's freestream, as the steady limit of a shed wake; ``wake="x"`` along the geometry x
axis (the linear-theory and AVL choice), so that one factorization serves every alpha and beta.
A prescribed wake cannot bend round a surface in its way, and one through a closed surface voids
the solution: a glider's tail 0.05 m above its wing's plane, 0.75 m behind it, gave CL 2.06 at
4 deg with the wake along the freestream, 0.7085 along x (the lattice: 0.6898).
On the ICE 101 (3,080 panels) the x-axis wake gives CN -0.15 % at 4 deg, -1.4 % at 12, -3.9 %
at 20 and -7.7 % at 28 deg, and turns Cm from -0.0026 to +0.0053 at 20 deg. The vortex
lattice's legs leave its trailing edge along x, as AVL's.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Sequence
from typing import Literal

import numpy as np

from ..conditions import FlightCondition
from ..errors import InputError
from ..geometry.aircraft import Aircraft
from ..geometry.meshing import check_counts, panel_mesh, vortex_lattice
from ..geometry.spacing import is_count
from .kinematics import freestream_geometry
from .panel.solver import PanelSolver
from .panel.wake import surface_in_wake
from .result import AeroResult
from .viscous import estimate_cd0, lateral_centroid_height
from .vlm import VortexLatticeSolver

Fidelity = Literal["vlm", "panel", "euler", "rans"]
FIDELITIES = ("vlm", "panel", "euler", "rans")
WAKES = ("freestream", "x")
MIN_CHORDWISE = 6   # panels per side: room for the hinge lines of a control-rich station
DENSE_COPIES = 3    # N x N float64 arrays alive at the peak of a solve (influence matrices, LU;
                    # measured: 2.4 at 8,000 panels and at 8,000 vortices; 3.9 for the panel
                    # method over an image plane, whose two image influences come on top)


def resolution(aircraft: Aircraft, fidelity: str, panels: int | None = None,
               n_chord: int | None = None, n_span: int | None = None) -> tuple:
    """(n_chord, n_span) of a solve: the counts given (None: the surfaces' own), or those for
    about ``panels`` panels; refuses anything but an Aircraft, and panels given with counts."""
    if not isinstance(aircraft, Aircraft):
        raise InputError("aircraft", type(aircraft).__name__,
                         "an Aircraft (tl.ice101(), tl.load_aircraft(...))")
    check_counts(n_chord, n_span)
    if n_chord is not None and n_span is not None:   # a lower bound, before meshing
        check_system_size(n_chord * n_span * (2 if fidelity == "panel" else 1),
                          f"panels of n_chord {n_chord} x n_span {n_span}")
    if panels is None:
        return n_chord, n_span
    if n_chord is not None or n_span is not None:
        raise InputError("panels", panels, "either panels or n_chord/n_span, not both")
    return resolution_for(aircraft, panels, fidelity)


def resolution_for(aircraft: Aircraft, panels: int, fidelity: str) -> tuple[int, int]:
    """(n_chord, n_span) giving about ``panels`` panels (vortices for the VLM)."""
    if not is_count(panels, 16):
        raise InputError("panels", panels, "an integer >= 16")
    check_system_size(panels, "panels")
    surf = aircraft.surfaces[0]
    ratio = surf.n_chord / surf.n_span

    def chordwise(n_span: int) -> int:
        return max(MIN_CHORDWISE, int(round(ratio * n_span)))

    def count(n_span: int) -> int:
        n_chord = chordwise(n_span)
        lattice = vortex_lattice(aircraft, n_chord, n_span)
        return lattice.n_panels * (2 if fidelity == "panel" else 1)

    lo, hi = 2, 4
    while count(hi) < panels and hi < 4096:
        lo, hi = hi, hi * 2
    while hi - lo > 1:
        mid = (lo + hi) // 2
        lo, hi = (mid, hi) if count(mid) < panels else (lo, mid)
    best = min((lo, hi), key=lambda n: abs(count(n) - panels))
    return chordwise(best), best


def solve(aircraft: Aircraft, condition: FlightCondition | Sequence[FlightCondition],
          fidelity: Fidelity = "vlm", *, n_chord: int | None = None, n_span: int | None = None,
          panels: int | None = None, vortex_lift: bool = False,
          viscous: bool | float = False, wake_length: float = 50.0,
          wake: str | None = None, trailing_legs: bool = True,
          progress: Callable[[int, int, str], None] | None = None):
    """Solve one condition (returns an AeroResult) or a sequence (returns a list).

    viscous: False; True to add the estimated zero-alpha drag correction (paper Eqs. 20-24,
    :mod:`.viscous`); or a number, the dCD0 to use. vortex_lift: the Polhamus suction analogy
    (VLM). wake_length: panel-method wake length [reference spans]; wake: its direction,
    ``"freestream"`` or ``"x"``; None for the default (module docstring). trailing_legs: the
    VLM's forces on its trailing legs' parts on the surface (AVL's ``T`` option, :mod:`.vlm`);
    False loads the bound vortices alone, as AeroSandbox and AVL 3.40 by default do.
    ``progress(done, total, step)`` is called before each group of conditions that shares a
    system, and once at the end.
    """
    single = isinstance(condition, FlightCondition)
    conditions = [condition] if single else list(condition)
    if not conditions or not all(isinstance(c, FlightCondition) for c in conditions):
        raise InputError("condition", type(condition).__name__,
                         "a FlightCondition or a sequence of them")
    check_fidelity(fidelity, vortex_lift, trailing_legs)
    check_wake(wake)
    n_chord, n_span = resolution(aircraft, fidelity, panels, n_chord, n_span)
    wake = resolve_wake(aircraft, wake)
    groups: dict = {}
    along_flow = fidelity == "panel" and wake == "freestream"
    for k, c in enumerate(conditions):
        key = (tuple(sorted(c.deflections.items())), round(c.M, 12))
        if along_flow:
            key += (round(c.alpha, 12), round(c.beta, 12))
        groups.setdefault(key, []).append(k)
    results: list[AeroResult | None] = [None] * len(conditions)
    for done, members in enumerate(groups.values()):
        if progress:
            progress(done, len(groups), f"{len(members)} condition(s) from condition "
                                        f"{members[0] + 1}")
        solver = build_solver(aircraft, conditions[members[0]], fidelity, n_chord=n_chord,
                              n_span=n_span, vortex_lift=vortex_lift, viscous=viscous,
                              wake_length=wake_length, wake=wake, trailing_legs=trailing_legs)
        if fidelity == "vlm":
            solved = [solver.solve(conditions[k]) for k in members]
        else:
            solved = solver.solve_many([conditions[k] for k in members])
        for k, res in zip(members, solved):
            res.settings.update(n_chord=n_chord, n_span=n_span, viscous=viscous,
                                dCD0=solver.profile_drag[0] - aircraft.cdp)
            results[k] = res
    if progress:
        progress(len(groups), len(groups), "done")
    return results[0] if single else results


def check_fidelity(fidelity: str, vortex_lift: bool = False, trailing_legs: bool = True
                   ) -> None:
    """Refuse fidelities and options that are not available."""
    if fidelity not in FIDELITIES:
        raise InputError("fidelity", fidelity, f"one of {', '.join(FIDELITIES)}")
    if fidelity in ("euler", "rans"):
        raise InputError("fidelity", fidelity, "'vlm' or 'panel' (the CFD level is not built yet)")
    if vortex_lift and fidelity != "vlm":
        raise InputError("vortex_lift", vortex_lift, "False for fidelity 'panel' (the suction "
                         "analogy is implemented in the vortex lattice)")
    if not trailing_legs and fidelity != "vlm":
        raise InputError("trailing_legs", trailing_legs, "True for fidelity 'panel' (a "
                         "vortex-lattice option; the panel method integrates pressures)")


def check_wake(wake: str | None) -> None:
    """Refuse an unknown panel-method wake direction."""
    if wake is not None and wake not in WAKES:
        raise InputError("wake", wake, f"one of {', '.join(WAKES)}")


def resolve_wake(aircraft: Aircraft, wake: str | None) -> str:
    """The panel method's wake direction: as given; by default along the freestream, but along
    x over a z image plane and where a surface stands behind another's trailing edge within
    30 deg of it (:func:`~tailless.aero.panel.wake.surface_in_wake`): along the freestream
    the wake would pass through them."""
    if wake is None:
        return "x" if aircraft.z_symmetry or surface_in_wake(aircraft) else "freestream"
    return wake


def check_system_size(n: int, field: str, copies: int = DENSE_COPIES) -> None:
    """Refuse a dense system of ``n`` unknowns that would not fit in this machine's memory,
    ``copies`` N x N arrays at its peak."""
    try:
        memory = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (AttributeError, ValueError, OSError):
        return  # no sysconf (Windows): let numpy report it
    need = copies * 8 * n * n
    if need > memory:
        raise InputError(field, n, f"at most {math.isqrt(memory // (8 * copies)):,} "
                         f"unknowns on this machine: the dense system of {n:,} needs about "
                         f"{need / 1e9:.0f} GB, the machine has {memory / 1e9:.0f} GB")


def build_solver(aircraft: Aircraft, condition: FlightCondition, fidelity: str, *,
                 n_chord=None, n_span=None, vortex_lift=False, viscous=False,
                 wake_length=50.0, wake=None, trailing_legs=True):
    """The assembled solver for the geometry (deflections) and Mach number of ``condition``,
    and for the panel method's default wake its flow angles (the wake along its freestream)."""
    deflections = dict(condition.deflections)
    if fidelity == "vlm":
        mesh = vortex_lattice(aircraft, n_chord, n_span, deflections)
        heights = mesh.corners[..., 2].mean()
    else:
        mesh = panel_mesh(aircraft, n_chord, n_span, deflections)
        heights = lateral_centroid_height(mesh)
    check_system_size(mesh.n_panels, f"panels of the mesh (n_chord {n_chord}, n_span {n_span})",
                      DENSE_COPIES + (2 if aircraft.z_symmetry and fidelity == "panel" else 0))
    profile = _profile_drag(aircraft, condition, mesh, viscous, heights, fidelity)
    if fidelity == "vlm":
        return VortexLatticeSolver(aircraft, mesh, condition.M, vortex_lift, profile,
                                   trailing_legs)
    direction = (freestream_geometry(condition) / condition.V
                 if resolve_wake(aircraft, wake) == "freestream"
                 else (1.0, 0.0, 0.0))
    return PanelSolver(aircraft, mesh, condition.M, wake_length, profile, direction)


def _profile_drag(aircraft, condition, mesh, viscous, lateral_z, fidelity):
    """(CD0 total, arm in body axes [m]) of the profile drag: the aircraft's cdp alone at the
    reference point, or, with a viscous correction, cdp + dCD0 together at the lateral-area
    centroid."""
    if viscous is False or viscous is None:
        return aircraft.cdp, (0.0, 0.0, 0.0)
    if viscous is True:
        if fidelity == "vlm":
            raise InputError("viscous", True, "a dCD0 value for the VLM (the estimate needs the "
                             "wetted area of the panel mesh)")
        dcd0 = estimate_cd0(aircraft, condition, mesh)
    else:
        dcd0 = float(viscous)
        if not np.isfinite(dcd0) or dcd0 < 0:
            raise InputError("viscous", viscous, "True, False or a dCD0 >= 0")
    dz = float(lateral_z) - aircraft.reference.point[2]
    return aircraft.cdp + dcd0, (0.0, 0.0, -dz)
