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

Leading-edge suction analogy (Polhamus, NASA TN D-3767, 1966), ``vortex_lift=True``: the
leading-edge thrust of each chordwise strip, T = -(strip force . chord direction) when T > 0,
is removed and its suction S = T / cos(leading-edge sweep) is applied along the strip normal at
the leading edge, so CN gains Kv sin^2(alpha) for a flat sharp-edged wing.
"""

from __future__ import annotations

import time
import warnings
from collections.abc import Sequence
from functools import cached_property

import numpy as np
from scipy.linalg import lu_factor, lu_solve

from ...conditions import FlightCondition
from ...geometry.aircraft import Aircraft
from ...geometry.mesh import Lattice
from .. import kernels
from ..base import FLOW_VARIABLES, Solver
from ..coefficients import coefficients
from ..diagnostics import Diagnostics
from ..loading import span_loading
from ..motion import SteadyFlight
from ..potential.compressibility import beta as pg_beta
from ..potential.compressibility import stretch
from ..potential.images import add_image, image_plane, reflect
from ..potential.sensitivity import body_coefficient_derivatives, directional, wind_derivatives
from ..potential.trefftz import trefftz_forces
from ..potential.viscous import ProfileDrag
from ..result import AeroResult
from .checks import wake_plane_warnings
from .horseshoes import surface_legs, tangent_normals, vortex_rows
from .options import VortexLatticeOptions

_WAKE = np.array([1.0, 0.0, 0.0])


class VortexLatticeSolver(Solver):
    """A factorized vortex lattice for one geometry (lattice) and Mach number."""

    fidelity = "vlm"

    def __init__(self, aircraft: Aircraft, lattice: Lattice, mach: float,
                 options: VortexLatticeOptions = VortexLatticeOptions(),
                 profile_drag: ProfileDrag | None = None):
        """profile_drag: (CD0, arm [m] from the reference point in body axes) added to every
        result; default the aircraft's cdp at the reference point."""
        t0 = time.perf_counter()
        self.profile_drag = profile_drag or (aircraft.cdp, (0.0, 0.0, 0.0))
        self.aircraft, self.lattice, self.mach = aircraft, lattice, mach
        self.options = options
        self.vortex_lift, trailing_legs = options.vortex_lift, options.trailing_legs
        self.beta = pg_beta(mach, "vlm")
        c = lattice.corners                       # (P, 4, 3): LE j, LE j+1, TE j+1, TE j
        rows, is_te, at_a, at_b = vortex_rows(lattice)
        self.a, self.b = rows[at_a], rows[at_b]   # the bound vortices' ends
        self._centre = lattice.strip_centres[:, None]
        self.trailing_legs = trailing_legs
        self._legs = surface_legs(lattice, rows, is_te, at_a, at_b, trailing_legs)
        at = lattice.control_fractions[:, None]
        edge_a, edge_b = c[:, 0] + at * (c[:, 3] - c[:, 0]), c[:, 1] + at * (c[:, 2] - c[:, 1])
        self.control = (1.0 - self._centre) * edge_a + self._centre * edge_b
        self.warnings = wake_plane_warnings(lattice, self.control, edge_a, edge_b, rows, is_te)
        for warning in self.warnings:
            warnings.warn(warning.message, stacklevel=2)
        normal = np.cross(c[:, 3] - c[:, 1], c[:, 2] - c[:, 0])
        self.area = 0.5 * np.linalg.norm(normal, axis=1)
        chord = (1.0 - self._centre) * (c[:, 3] - c[:, 0]) + self._centre * (c[:, 2] - c[:, 1])
        self.normal = tangent_normals(normal, chord, lattice.camber_angles)
        scaled_normal = self.normal * np.array([1.0 / self.beta, 1.0, 1.0])
        s = self.beta
        self._rows = (stretch(rows, s), is_te, at_a, at_b)
        control = stretch(self.control, s)
        aic = kernels.horseshoe_normalwash(control, scaled_normal, self._rows, _WAKE)
        # the image of a horseshoe carries -iZsym times its circulation in the same order of
        # its points (AVL's VVOR: the reflected points in reverse, times iZsym)
        self._image = image_plane(aircraft, rows)
        if self._image:
            self._image_sign = -float(self._image[1])
            self._image_rows = (stretch(reflect(rows, self._image[0]), s), is_te, at_a, at_b)
            add_image(aic, kernels.horseshoe_normalwash(control, scaled_normal,
                                                        self._image_rows, _WAKE),
                      self._image_sign)
        self._lu = lu_factor(aic)
        self.assembly_time = time.perf_counter() - t0

    @property
    def n_panels(self) -> int:
        return len(self.a)

    def _strip_sums(self, values: np.ndarray):
        """Per lattice surface: (surface, values (P, ...) summed over each chordwise strip)."""
        offset = 0
        for surf in self.lattice.surfaces:
            n_strips, n_chord = surf.shape
            block = values[offset:offset + n_strips * n_chord]
            yield surf, block.reshape(n_strips, n_chord, *values.shape[1:]).sum(1)
            offset += n_strips * n_chord

    def circulation(self, condition: FlightCondition) -> np.ndarray:
        """Bound circulations (P,) [m^2/s]."""
        wind = SteadyFlight(condition, self.aircraft.reference).relative_wind(self.control)
        return lu_solve(self._lu, -np.einsum("ij,ij->i", wind, self.normal))

    def solve(self, conditions: Sequence[FlightCondition]) -> list[AeroResult]:
        """One result per condition, each on the one factorization."""
        return [self._solve_one(c) for c in conditions]

    def _solve_one(self, condition: FlightCondition) -> AeroResult:
        t0 = time.perf_counter()
        gamma = self.circulation(condition)
        t1 = time.perf_counter()
        ref, s = self.aircraft.reference, self.beta
        wind = SteadyFlight(condition, ref).relative_wind(self._force_points)
        force_total, moment_total, drag, force = self._loads(gamma, wind, condition, True)
        qs = condition.dynamic_pressure * ref.area
        coeffs = coefficients(force_total, moment_total, condition, ref, cdi=drag / qs,
                              cd0=self.profile_drag[0],
                              cd0_arm_body=self.profile_drag[1])
        q = condition.dynamic_pressure
        # per panel: its bound vortex's force [N] and loading; the legs' forces are in the totals
        surface = {"gamma": gamma, "force": force,
                   "delta_cp": np.einsum("ij,ij->i", force, self.normal) / (q * self.area)}
        timings = {"assembly": self.assembly_time, "solve": t1 - t0,
                   "forces": time.perf_counter() - t1}
        options = self.options
        settings = {"panels": self.n_panels, "mach": self.mach, "beta": s,
                    "vortex_lift": self.vortex_lift, "trailing_leg_forces": self.trailing_legs,
                    "wake": "horseshoe legs along +x", "n_chord": options.n_chord,
                    "n_span": options.n_span, "viscous": options.viscous,
                    "dCD0": self.profile_drag[0] - self.aircraft.cdp}
        ends_a, ends_b, chord, centres = self._wake_geometry
        loading = span_loading(ends_a, ends_b, self._strip_circulation(gamma), chord,
                               condition.V, ref, centres)
        return AeroResult(coeffs, condition, "vlm", self.lattice, surface, settings, timings,
                          loading, Diagnostics(warnings=tuple(self.warnings)))

    @cached_property
    def _mid(self) -> np.ndarray:
        """Where each bound vortex takes its force: at its strip's centre."""
        return (1.0 - self._centre) * self.a + self._centre * self.b

    @cached_property
    def _mid_stretched(self) -> np.ndarray:
        """:attr:`_mid` in the Prandtl-Glauert space of the influence kernels."""
        return stretch(self._mid, self.beta)

    @cached_property
    def _force_points(self) -> np.ndarray:
        """Where the loads take the relative wind: bound-vortex midpoints, then legs."""
        return np.concatenate([self._mid, self._legs[0]])

    def _loads(self, gamma, wind, condition, per_panel=False):
        """(force [N], moment about the reference [N m], Trefftz drag [N]) in geometry axes for
        circulations and the relative wind at :attr:`_force_points`; quadratic in both unless
        the suction analogy is on. ``per_panel`` adds the bound vortices' forces (P, 3)."""
        rho, s, n = condition.rho, self.beta, self.n_panels
        ref = np.asarray(self.aircraft.reference.point)
        induced = kernels.horseshoe_velocity(self._mid_stretched, self._rows, _WAKE, gamma)
        if self._image:
            add_image(induced, kernels.horseshoe_velocity(self._mid_stretched, self._image_rows,
                                                          _WAKE, gamma), self._image_sign)
        induced[:, 0] /= s
        force = rho * gamma[:, None] * np.cross(wind[:n] + induced, self.b - self.a)
        moment = np.cross(self._mid - ref, force)
        force_total, moment_total = force.sum(0), moment.sum(0)
        mid, vec, circulation = self._legs
        if len(mid):
            leg_force = rho * (circulation @ gamma)[:, None] * np.cross(wind[n:], vec)
            force_total = force_total + leg_force.sum(0)
            moment_total = moment_total + np.cross(mid - ref, leg_force).sum(0)
        if self.vortex_lift:
            extra_f, extra_m = self._suction_analogy(force)
            force_total, moment_total = force_total + extra_f, moment_total + extra_m
        drag = self._trefftz(gamma, condition)[2]
        if per_panel:
            return force_total, moment_total, drag, force
        return force_total, moment_total, np.array(drag)

    def flow_sensitivities(self, condition: FlightCondition) -> dict:
        """Exact d(body coefficients)/dx for the flow variables (:mod:`.sensitivity`)."""
        ref = self.aircraft.reference
        gamma = self.circulation(condition)
        wind = SteadyFlight(condition, ref).relative_wind(self._force_points)
        d_cp = wind_derivatives(self.control, condition, ref)
        d_mid = wind_derivatives(self._force_points, condition, ref)
        out = {}
        for var in FLOW_VARIABLES:
            d_gamma = lu_solve(self._lu, -np.einsum("ij,ij->i", d_cp[var], self.normal))
            df, dm, dd = directional(lambda g, w: self._loads(g, w, condition), gamma, d_gamma,
                                     wind, d_mid[var], quadratic=not self.vortex_lift)
            out[var] = body_coefficient_derivatives(df, dm, float(dd), condition, ref,
                                                    self.profile_drag, var)
        return out

    @cached_property
    def _wake_geometry(self):
        """(end points a, b (K, 2) as (y, z) [m], chords (K,) [m], centre fractions (K,)) of
        the wake strips, one per lattice strip, from its trailing-edge stations."""
        ends_a, ends_b, chord, centre = [], [], [], []
        for surf in self.lattice.surfaces:
            te = surf.grid[:, -1, 1:]
            station_chord = np.linalg.norm(surf.grid[:, -1] - surf.grid[:, 0], axis=1)
            ends_a.append(te[:-1])
            ends_b.append(te[1:])
            chord.append(0.5 * (station_chord[:-1] + station_chord[1:]))
            centre.append(surf.strip_centre)
        return tuple(np.concatenate(v) for v in (ends_a, ends_b, chord, centre))

    def _strip_circulation(self, gamma):
        """(K,) circulation of each wake strip [m^2/s]: its panels' sum."""
        return np.concatenate([g for _, g in self._strip_sums(gamma)])

    def _trefftz(self, gamma, condition):
        ends_a, ends_b, _, centres = self._wake_geometry
        return trefftz_forces(ends_a, ends_b, self._strip_circulation(gamma), condition.V,
                              condition.rho, self._image, centres)

    def _suction_analogy(self, force):
        """Extra (force, moment) of the Polhamus suction analogy (module docstring)."""
        ref = np.asarray(self.aircraft.reference.point)
        extra_f, extra_m = np.zeros(3), np.zeros(3)
        for surf, f in self._strip_sums(force):
            g = surf.grid
            le_mid = 0.5 * (g[:-1, 0] + g[1:, 0])
            te_mid = 0.5 * (g[:-1, -1] + g[1:, -1])
            chord = te_mid - le_mid
            length = np.linalg.norm(chord, axis=1)
            ok = length > 0
            e_c = np.zeros_like(chord)
            e_c[ok] = chord[ok] / length[ok, None]
            le = g[1:, 0] - g[:-1, 0]
            e_le = le / np.maximum(np.linalg.norm(le, axis=1, keepdims=True), 1e-300)
            cos_sweep = np.sqrt(np.clip(1.0 - np.einsum("ij,ij->i", e_le, e_c) ** 2, 1e-12, 1))
            normal = np.cross(e_c, e_le)
            normal /= np.maximum(np.linalg.norm(normal, axis=1, keepdims=True), 1e-300)
            normal *= np.sign(np.einsum("ij,ij->i", f, normal))[:, None]
            thrust = -np.einsum("ij,ij->i", f, e_c)
            thrust = np.where(ok & (thrust > 0), thrust, 0.0)
            df = thrust[:, None] * e_c + (thrust / cos_sweep)[:, None] * normal
            extra_f += df.sum(0)
            extra_m += np.cross(le_mid - ref, df).sum(0)
        return extra_f, extra_m
