"""Vortex-lattice method: horseshoe vortices on the camber surface, laid out as AVL's.

Each lattice panel carries a horseshoe (:mod:`.horseshoes`): the bound vortex across the panel,
trailing legs from its ends along the lattice's chordwise node lines to the trailing edge and on
to infinity along +x (geometry axes), and a control point behind it, at the strip's centre
(AVL's spanwise rule, :class:`~tailless.geometry.stations.SurfaceStations`). Along the chord,
nodes, vortices and control points lie by AVL's rule (:func:`~tailless.geometry.spacing.
lattice_chord_points`; the quarter and three-quarter points of each panel for equal spacing):
on cosine-spaced panels AVL's points, not the panels' geometric quarter points, give its rate
derivatives at few chordwise panels. The legs follow the surface, so twisted, cambered and
deflected lattices need no flat lattice with tilted normals (AVL's device): legs laid straight
along x from the bound vortex would pass off a twisted surface, beside control points as close
as the strips are narrow. The flow is made tangent to the camber line at each control point,
not to its panel's chord (:func:`.horseshoes.tangent_normals`), which keeps a cambered wing's
lift right on few chordwise panels.

Forces: Kutta-Joukowski on the bound vortices with the local relative wind (freestream plus
body rates about the moment reference point) plus the induced velocity, and on the legs' parts
on the surface (from the bound vortex back to the trailing edge; each chordwise edge carries the
difference of the circulation bound ahead of it in the strips on its two sides) with the
relative wind alone: AVL's trailing-leg forces (its ``T`` option, LTRFORCE: on by default in AVL
3.36, off in 3.40; AVL lays those legs along x, in its flat lattice). In sideslip those legs
carry the load of the spanwise flow across the span loading, without which a flat straight wing
has no Cl_beta (AR-4 rectangle at 4 deg: -0.048 with them, 0 without; the panel method, 4 %
section: -0.044). Tested against AVL itself, with and without those forces, in
``tests/validation/test_avl_reference.py``.

Induced drag: the Trefftz plane (:mod:`..potential.trefftz`), the wash taken at the strips'
centres, where AVL takes it (its CDff within 0.05 %). Compressibility:
:mod:`..potential.compressibility`. AVL's z image plane (``Aircraft.z_symmetry``: 1 ground
effect, -1 a free surface) adds each horseshoe's mirror image (:mod:`..potential.images`). The
influence matrix depends on neither the flow angles nor the rates, so one LU factorization
serves every condition at a Mach number. A surface whose control points lie in another's wake
plane, beside its trailing legs, gets unreliable forces; the solver says so
(:func:`.checks.wake_plane_warnings`: a ``wake_plane`` warning in each result's diagnostics).
Every solve checks itself: the bound vortices' lift against the wake's Trefftz-plane lift
(:mod:`..potential.lift_check`; ``checks["lift_gap"]``), a ``lift_gap`` warning naming the
surfaces where the two part most when they part by more than LIFT_GAP + 1 - cos(alpha).

Leading-edge suction analogy (Polhamus, NASA TN D-3767, 1966), ``vortex_lift=True``: the
leading-edge thrust of each chordwise strip, T = -(strip force . chord direction) when T > 0,
is removed and its suction S = T / cos(leading-edge sweep) is applied along the strip normal at
the leading edge, so CN gains Kv sin^2(alpha) for a flat sharp-edged wing.
"""

from __future__ import annotations

import time
import warnings
from collections.abc import Sequence

import numpy as np

from ...conditions import FlightCondition
from ...geometry.aircraft import Aircraft
from ...geometry.mesh import Lattice
from ..base import FLOW_VARIABLES, Solver
from ..coefficients import coefficients
from ..diagnostics import Diagnostics
from ..loading import span_loading
from ..motion import SteadyFlight, wind_derivatives
from ..potential.sensitivity import body_coefficient_derivatives, directional
from ..potential.lift_check import (LIFT_GAP, gap_surfaces, lift_gap, lift_gap_floor,
                                    lift_gap_warning)
from ..potential.range_checks import area_warnings, condition_warnings
from ..potential.viscous import ProfileDrag
from ..result import AeroResult
from ..potential.system import InfluenceSystem
from .checks import induced_share_warnings, wake_plane_warnings
from .geometry import LatticeGeometry
from .influence import LatticeInfluence
from .options import VortexLatticeOptions


LATTICE_ADVICE = ("the lattice does not resolve the flow there: surfaces meeting at a joint "
                  "with end sections that differ (twist, camber) beside strips much narrower "
                  "than the step between them, or controls on few panels; give the joint's "
                  "strips equal spacing (Sspace 0) or more chordwise panels, and compare")


class VortexLatticeSolver(Solver):
    """A factorized vortex lattice for one geometry (lattice) and Mach number."""

    fidelity = "vlm"
    near_is_exact = True   # no far-field branch, no wake along the freestream

    def __init__(self, aircraft: Aircraft, lattice: Lattice, mach: float,
                 options: VortexLatticeOptions = VortexLatticeOptions(),
                 profile_drag: ProfileDrag | None = None,
                 like: "VortexLatticeSolver | None" = None):
        """profile_drag: (CD0, arm [m] from the reference point in body axes) added to every
        result; default the aircraft's cdp at the reference point. ``like``: the solver of a
        nearby configuration (the same lattice at another Mach number or with a few panels
        moved), whose factorization serves this one's solves (:class:`.influence.
        LatticeInfluence`)."""
        t0 = time.perf_counter()
        self.profile_drag = profile_drag or (aircraft.cdp, (0.0, 0.0, 0.0))
        self.aircraft, self.lattice, self.mach = aircraft, lattice, mach
        self.options = options
        self.vortex_lift = options.vortex_lift
        same = (like is not None and like.lattice is lattice
                and like.geometry.trailing_legs == options.trailing_legs)
        self.geometry = g = like.geometry if same else LatticeGeometry(lattice,
                                                                       options.trailing_legs)
        rows, is_te = g.legs[:2]
        # one built like another keeps its checks: its results serve derivatives and
        # iterations, whose reported results come from solvers of their own
        self.warnings = (list(like.warnings) if like is not None else
                         wake_plane_warnings(lattice, g.control, *g.control_edges, rows, is_te)
                         + area_warnings(lattice.planform()["area"], aircraft.reference))
        for warning in self.warnings if like is None else ():
            warnings.warn(warning.message, stacklevel=2)
        self.influence = LatticeInfluence(aircraft, g, mach,
                                          like.influence if like is not None else None)
        self.beta = self.influence.beta
        if isinstance(self.influence.system, InfluenceSystem):
            self.influence.system.factorize()
        self.assembly_time = time.perf_counter() - t0

    @property
    def n_panels(self) -> int:
        return self.geometry.n

    @property
    def mirror_symmetric(self) -> bool:
        return self.influence.mirror is not None

    def _circulations(self, winds: np.ndarray) -> np.ndarray:
        """(K, P) bound circulations [m^2/s] for relative winds (K, P, 3) at the control
        points."""
        rhs = -np.einsum("kij,ij->ki", winds, self.geometry.normal)
        return self.influence.system.solve(rhs, direct=True)[0]

    def circulation(self, condition: FlightCondition) -> np.ndarray:
        """Bound circulations (P,) [m^2/s]."""
        wind = SteadyFlight(condition, self.aircraft.reference).relative_wind(
            self.geometry.control)
        return self._circulations(wind[None])[0]

    def solve(self, conditions: Sequence[FlightCondition]) -> list[AeroResult]:
        """One result per condition, each on the one factorization."""
        return [self._solve_one(c) for c in conditions]

    def _loads(self, gamma, wind, condition, per_panel=False):
        """:meth:`~.geometry.LatticeGeometry.loads` with this lattice's induced velocity."""
        return self.geometry.loads(gamma, self.influence.induced(gamma), wind, condition,
                                   self.aircraft.reference.point, self.vortex_lift,
                                   self.influence.image, per_panel)

    def _solve_one(self, condition: FlightCondition) -> AeroResult:
        t0 = time.perf_counter()
        gamma = self.circulation(condition)
        t1 = time.perf_counter()
        ref, s, g = self.aircraft.reference, self.beta, self.geometry
        wind = SteadyFlight(condition, ref).relative_wind(g.force_points)
        force_total, moment_total, drag, force = self._loads(gamma, wind, condition, True)
        qs = condition.dynamic_pressure * ref.area
        coeffs = coefficients(force_total, moment_total, condition, ref, cdi=drag / qs,
                              cd0=self.profile_drag[0],
                              cd0_arm_body=self.profile_drag[1])
        q = condition.dynamic_pressure
        # per panel: its bound vortex's force [N] and loading; the legs' forces are in the totals
        surface = {"gamma": gamma, "force": force,
                   "delta_cp": np.einsum("ij,ij->i", force, g.normal) / (q * g.area)}
        timings = {"assembly": self.assembly_time, "solve": t1 - t0,
                   "forces": time.perf_counter() - t1}
        options = self.options
        settings = {"panels": self.n_panels, "mach": self.mach, "beta": s,
                    "vortex_lift": self.vortex_lift, "trailing_leg_forces": g.trailing_legs,
                    "wake": "horseshoe legs along +x", "n_chord": options.n_chord,
                    "n_span": options.n_span, "viscous": options.viscous,
                    "dCD0": self.profile_drag[0] - self.aircraft.cdp}
        ends_a, ends_b, chord, centres = g.wake_strips
        loading = span_loading(ends_a, ends_b, g.strip_circulation(gamma), chord,
                               condition.V, ref, centres)
        gap, cl_loads, parted = self._lift_check(force, loading, condition)
        warned = lift_gap_warning(gap, cl_loads, loading.CL, condition.alpha,
                                  LATTICE_ADVICE, parted)
        free = condition.rho * gamma[:, None] * np.cross(wind[:g.n], g.b - g.a)
        share, strips = induced_share_warnings(self.lattice, force, free, g.normal, g.area, q)
        checks = {"lift_gap": gap, "induced_share": share}
        return AeroResult(coeffs, condition, "vlm", self.lattice, surface, settings, timings,
                          loading, Diagnostics(checks=checks,
                                               warnings=tuple(self.warnings + warned + strips
                                                              + condition_warnings(condition))))

    def _lift_check(self, force: np.ndarray, loading, condition: FlightCondition):
        """(:func:`..potential.lift_check.lift_gap` of the bound vortices' lift against the
        wake's, the bound vortices' CL, the surfaces where the two part most): the self-check
        of every solve (the legs' forces, a few parts in a thousand of the lift, left out)."""
        ref, g = self.aircraft.reference, self.geometry
        up = np.array([-np.sin(condition.alpha), 0.0, np.cos(condition.alpha)])
        panel_cl = force @ up / (condition.dynamic_pressure * ref.area)
        ends_a, ends_b = g.wake_strips[:2]
        strip_cl = loading.c_cl * (ends_b - ends_a)[:, 0] / ref.area
        names, cl_near, cl_wake, panel, strip = [], [], [], 0, 0
        for surf in self.lattice.surfaces:
            n_strips, n_chord = surf.shape
            names.append(surf.name)
            cl_near.append(float(panel_cl[panel:panel + n_strips * n_chord].sum()))
            cl_wake.append(float(strip_cl[strip:strip + n_strips].sum()))
            panel, strip = panel + n_strips * n_chord, strip + n_strips
        floor = lift_gap_floor(ref)
        gap = lift_gap(sum(cl_near), loading.CL, floor)
        parted = gap_surfaces(names, cl_near, cl_wake, max(abs(loading.CL), floor),
                              0.5 * LIFT_GAP)
        return gap, sum(cl_near), parted

    def flow_sensitivities(self, condition: FlightCondition) -> dict:
        """Exact d(body coefficients)/dx for the flow variables (:mod:`..potential.
        sensitivity`): the five directions on the one factorization, their induced velocities
        in one product (linear in the circulations, so carried with them)."""
        ref, g = self.aircraft.reference, self.geometry
        gamma = self.circulation(condition)
        wind = SteadyFlight(condition, ref).relative_wind(g.force_points)
        d_cp = wind_derivatives(g.control, condition, ref)
        d_mid = wind_derivatives(g.force_points, condition, ref)
        d_gammas = self._circulations(np.stack([d_cp[var] for var in FLOW_VARIABLES]))
        gammas = np.vstack([gamma[None], d_gammas])
        states = np.hstack([gammas, self.influence.induced(gammas).reshape(len(gammas), -1)])
        n = g.n

        def loads(state, w):
            return g.loads(state[:n], state[n:].reshape(n, 3), w, condition, ref.point,
                           self.vortex_lift, self.influence.image)
        out = {}
        for k, var in enumerate(FLOW_VARIABLES, start=1):
            df, dm, dd = directional(loads, states[0], states[k], wind, d_mid[var],
                                     quadratic=not self.vortex_lift)
            out[var] = body_coefficient_derivatives(df, dm, float(dd), condition, ref,
                                                    self.profile_drag, var)
        return out
