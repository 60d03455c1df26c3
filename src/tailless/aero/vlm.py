"""Vortex-lattice method (horseshoe vortices on the camber surface, as AVL).

Each lattice panel carries a horseshoe: the bound vortex across the panel, trailing legs from
its ends along the lattice's chordwise node lines to the trailing edge and from there to
infinity along +x (geometry axes), and a control point behind it where the flow is tangent to
the panel, at the strip's centre (AVL's spanwise rule, :class:`~tailless.geometry.stations.
SurfaceStations`). Along the chord, nodes, vortices and control points lie by AVL's rule
(:func:`~tailless.geometry.spacing.lattice_chord_points`; the quarter and three-quarter points
of each panel for equal spacing); with the geometric quarter and three-quarter points of
cosine-spaced panels a rectangle's Cm_q (AR 4, 4 chordwise panels) was 9 % low (-0.6064
against AVL's -0.6685; now -0.6686), 2.5 % at 8. Legs that follow the surface keep
twisted, cambered and deflected lattices right: AVL keeps its lattice flat and tilts the
normals instead; legs laid straight along x from the bound vortex pass off a twisted surface,
beside control points as close as the strips are narrow (a rectangle, AR 4, with a uniform
-2 deg twist then had a 2.7 % larger CL_alpha than untwisted; now its CL at alpha equals the
untwisted wing's at alpha - 2 deg within 2e-4). The flow is made tangent to the camber line
at each control point, not to its panel's chord (:func:`tangent_normals`; the chord's slope is
the camber line's at the panel's middle, and with it a NACA 2412 wing's camber lift was 10 %
low at 10 chordwise panels and 27 % at 4; now within 0.1 % of AVL at 10 and of its converged
value at 4).
Compressibility: :mod:`.compressibility`. Forces: Kutta-Joukowski on the bound vortices with the
local relative wind (freestream plus body rates about the moment reference point) plus the induced
velocity, and on the legs' parts on the surface (bound to it, from the bound vortex back to the
trailing edge; each chordwise edge carries the difference of the circulation bound ahead of it in
the strips on its two sides) with the relative wind alone, as AVL's trailing-leg forces (its ``T``
option, LTRFORCE: on by default in AVL 3.36, off in 3.40; AVL lays those legs along x, in its flat
lattice). In sideslip those legs carry the load of the spanwise flow across the span loading:
without them a flat straight wing has no Cl_beta (AR-4 rectangle at 4 deg: 0 without, -0.048 with
them; panel method, 4 % section: -0.044 / -0.043 at 24 / 40 panels a side), and a 45-deg swept one
-0.048 instead of -0.088 (panel method -0.088 / -0.085). Tested against AVL itself, with and without
those forces, in ``tests/validation/test_avl_reference.py``.
Induced drag: Trefftz plane (:mod:`.trefftz`), the wash taken at the strips' centres (where AVL
takes it: its CDff within 0.05 %; at the strips' geometric mid-points a cosine-spaced rectangle's
CDi was 2.9 % low at 24 strips a side and converged at first order). AVL's z image plane
(``Aircraft.z_symmetry``: 1 ground effect, -1 a free surface) adds each horseshoe's mirror image
(:mod:`.images`). The influence matrix does not depend on the
flow angles or rates, so one LU factorization serves every condition at a Mach number. A surface
whose control points lie in another's wake plane, beside its trailing legs, gets unreliable
forces; the solver says so (:func:`wake_plane_warnings`, in each result's
``settings["warnings"]``).

Leading-edge suction analogy (Polhamus, NASA TN D-3767, 1966), ``vortex_lift=True``: the
leading-edge thrust of each chordwise strip, T = -(strip force . chord direction) when T > 0,
is removed and its suction S = T / cos(leading-edge sweep) is applied along the strip normal at
the leading edge, so CN gains Kv sin^2(alpha) for a flat sharp-edged wing.
"""

from __future__ import annotations

import time
import warnings
from functools import cached_property

import numpy as np
from scipy.linalg import lu_factor, lu_solve
from scipy.sparse import csr_matrix
from scipy.spatial import cKDTree

from ..conditions import FlightCondition
from ..geometry.aircraft import Aircraft
from ..geometry.mesh import Lattice
from . import kernels
from .compressibility import beta as pg_beta
from .compressibility import stretch
from .images import add_image, image_plane, reflect
from .kinematics import coefficients, relative_wind
from .loading import span_loading
from .result import AeroResult
from .sensitivity import (FLOW_VARIABLES, body_coefficient_derivatives, directional,
                          wind_derivatives)
from .trefftz import trefftz_forces

_WAKE = np.array([1.0, 0.0, 0.0])
WAKE_PLANE_GAP = 0.25   # strip widths: a trailing leg nearer a control point than this warns
                        # (a threshold chosen here: 0.05 m off the tail case of
                        # wake_plane_warnings, 0.35 widths, leaves Cm_alpha within 1.3 %)


class VortexLatticeSolver:
    """A factorized vortex lattice for one geometry (lattice) and Mach number."""

    def __init__(self, aircraft: Aircraft, lattice: Lattice, mach: float,
                 vortex_lift: bool = False, profile_drag=None, trailing_legs: bool = True):
        """profile_drag: (CD0, arm [m] from the reference point in body axes) added to every
        result; default the aircraft's cdp at the reference point. trailing_legs: False leaves
        out the forces on the legs' parts on the surface (as AeroSandbox, and AVL 3.40 by
        default)."""
        t0 = time.perf_counter()
        self.profile_drag = profile_drag or (aircraft.cdp, (0.0, 0.0, 0.0))
        self.aircraft, self.lattice, self.mach = aircraft, lattice, mach
        self.vortex_lift = vortex_lift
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
        for text in self.warnings:
            warnings.warn(text, stacklevel=2)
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
        wind = relative_wind(self.control, condition, self.aircraft.reference)
        return lu_solve(self._lu, -np.einsum("ij,ij->i", wind, self.normal))

    def solve(self, condition: FlightCondition) -> AeroResult:
        t0 = time.perf_counter()
        gamma = self.circulation(condition)
        t1 = time.perf_counter()
        ref, s = self.aircraft.reference, self.beta
        wind = relative_wind(self._force_points, condition, ref)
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
        settings = {"panels": self.n_panels, "mach": self.mach, "beta": s,
                    "vortex_lift": self.vortex_lift, "trailing_leg_forces": self.trailing_legs,
                    "wake": "horseshoe legs along +x", "warnings": list(self.warnings)}
        ends_a, ends_b, chord, centres = self._wake_geometry
        loading = span_loading(ends_a, ends_b, self._strip_circulation(gamma), chord,
                               condition.V, ref, centres)
        return AeroResult(coeffs, condition, "vlm", self.lattice, surface, settings, timings,
                          loading)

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
        wind = relative_wind(self._force_points, condition, ref)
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


def tangent_normals(normal, chord, angle) -> np.ndarray:
    """(P, 3) unit normals at the control points: each panel's ``normal`` (P, 3) turned in the
    plane of its ``chord`` direction (P, 3) by the camber ``angle`` (P,) [rad] (positive: the
    tangent turns towards the normal, the normal back towards -chord), so that the flow is made
    tangent to the camber line there rather than to the panel's chord."""
    n = normal / np.linalg.norm(normal, axis=1, keepdims=True)
    t = chord - np.einsum("ij,ij->i", chord, n)[:, None] * n
    t /= np.linalg.norm(t, axis=1, keepdims=True)
    return n * np.cos(angle)[:, None] - t * np.sin(angle)[:, None]


def vortex_rows(lattice: Lattice):
    """The lattice's chordwise lines as the horseshoes' legs run them: (rows (K, 3) [m], each
    node row from leading to trailing edge with the bound vortex's point on every panel edge
    between its nodes, surface after surface; is_te (K,), each row's last point; at_a, at_b
    (P,), the row points where each panel's bound vortex begins and ends, on rows j and
    j + 1)."""
    rows, is_te, at_a, at_b, offset = [], [], [], [], 0
    for surf in lattice.surfaces:
        g = surf.grid
        n_rows, n_chord = g.shape[0], g.shape[1] - 1
        bound = g[:, :-1] + surf.vortex_fraction[None, :, None] * (g[:, 1:] - g[:, :-1])
        line = np.empty((n_rows, 2 * n_chord + 1, 3))
        line[:, 0::2], line[:, 1::2] = g, bound
        rows.append(line.reshape(-1, 3))
        te = np.zeros((n_rows, 2 * n_chord + 1), dtype=bool)
        te[:, -1] = True
        is_te.append(te.ravel())
        j, i = np.meshgrid(np.arange(n_rows - 1), np.arange(n_chord), indexing="ij")
        at_a.append((offset + j * (2 * n_chord + 1) + 2 * i + 1).ravel())
        at_b.append((offset + (j + 1) * (2 * n_chord + 1) + 2 * i + 1).ravel())
        offset += n_rows * (2 * n_chord + 1)
    return (np.concatenate(rows), np.concatenate(is_te), np.concatenate(at_a),
            np.concatenate(at_b))


def surface_legs(lattice: Lattice, rows, is_te, at_a, at_b, include: bool = True):
    """The horseshoes' legs on the surface as the straight pieces between consecutive points of
    :func:`vortex_rows`: (midpoints (L, 3) [m], vectors aft (L, 3) [m], the map (L, P) from the
    panels' circulations to each piece's: the circulation bound ahead of it in the strip on its
    far side less that in the strip on its near side); with ``include`` False, none."""
    n = len(at_a)
    if not include:
        return np.zeros((0, 3)), np.zeros((0, 3)), csr_matrix((0, n))
    piece = np.flatnonzero(~is_te)          # piece k runs from row point k to k + 1
    index = np.full(len(rows), -1)
    index[piece] = np.arange(len(piece))
    entries, row0, panel0 = [], 0, 0
    for surf in lattice.surfaces:
        n_strips, n_chord = surf.shape
        width = 2 * n_chord + 1
        e, k, i = np.meshgrid(np.arange(n_strips + 1), np.arange(width - 1),
                              np.arange(n_chord), indexing="ij")
        ahead = 2 * i + 1 <= k              # panel i's bound vortex starts before piece k
        e, k, i = e[ahead], k[ahead], i[ahead]
        for strip, sign in ((e - 1, 1.0), (e, -1.0)):   # legs out of b (aft), into a (forward)
            ok = (strip >= 0) & (strip < n_strips)
            entries.append((index[row0 + e[ok] * width + k[ok]],
                            panel0 + strip[ok] * n_chord + i[ok], np.full(ok.sum(), sign)))
        row0 += (n_strips + 1) * width
        panel0 += n_strips * n_chord
    r, c, v = (np.concatenate(x) for x in zip(*entries))
    circulation = csr_matrix((v, (r, c)), shape=(len(piece), n))
    start, end = rows[piece], rows[piece + 1]
    return 0.5 * (start + end), end - start, circulation


def wake_plane_warnings(lattice: Lattice, control, edge_a, edge_b, rows, is_te) -> list[str]:
    """Warnings for control points (P, 3) in another surface's wake plane: a trailing leg, from a
    trailing-edge node of :func:`vortex_rows` along +x, passing downstream of its start within
    WAKE_PLANE_GAP of the width of the point's strip (between its edge points ``edge_a``,
    ``edge_b`` (P, 3)). There the induced velocity is near singular and the forces depend on
    where the strips happen to fall: a tail in its wing's wake plane (the wing of
    tests/validation/wings.py avl_swept, span 4 m; tail span 1.6 m, chord 0.5 to 0.35 m, 1.5 m
    behind it) had Cm_alpha -2.594 / -2.266 / -2.469 / -2.516 / -1.382 with 7 / 9 / 10 / 13 / 20
    tail strips a side; 0.05 m off the plane -2.575 to -2.597, 0.1 m off -2.609 to -2.612."""
    names = [surf.name for surf in lattice.surfaces]
    panel_surface = np.repeat(np.arange(len(names)),
                              [surf.shape[0] * surf.shape[1] for surf in lattice.surfaces])
    row_surface = np.repeat(np.arange(len(names)),
                            [surf.grid.shape[0] * (2 * surf.shape[1] + 1)
                             for surf in lattice.surfaces])[is_te]
    ends = rows[is_te]
    width = np.linalg.norm((edge_b - edge_a)[:, 1:], axis=1)
    near = cKDTree(ends[:, 1:]).query_ball_point(control[:, 1:], WAKE_PLANE_GAP * width)
    found: dict[tuple[int, int], list] = {}
    for p, legs in enumerate(near):
        for k in legs:
            if control[p, 0] > ends[k, 0]:
                gap = float(np.linalg.norm(control[p, 1:] - ends[k, 1:]))
                found.setdefault((panel_surface[p], row_surface[k]), []).append(
                    (gap, width[p], p))
    out = []
    for (point_surface, leg_surface), hits in found.items():
        gap, strip, _ = min(hits)
        count = len({p for _, _, p in hits})
        out.append(f"vortex lattice: {count} control point(s) of '{names[point_surface]}' lie "
                   f"in the wake of '{names[leg_surface]}', within {WAKE_PLANE_GAP:g} strip "
                   f"widths of its trailing legs (nearest {gap:.3g} m in a strip {strip:.3g} m "
                   "wide): the forces there are unreliable; move the surface off that wake "
                   "plane (a tenth of its chord) or lay its strip edges on the legs")
    return out
