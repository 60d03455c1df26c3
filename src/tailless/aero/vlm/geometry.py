"""What the vortex lattice computes from a lattice, and its loads.

:class:`LatticeGeometry` holds the horseshoes of a :class:`~tailless.geometry.mesh.Lattice`
(:mod:`.horseshoes`: the node rows the legs follow, the bound vortices' ends, control points,
normals, the legs' parts on the surface, the wake strips); :meth:`LatticeGeometry.loads` turns
circulations, the induced velocity at the bound vortices and the relative wind into the force,
the moment and the Trefftz-plane drag (Kutta-Joukowski on the bound vortices with the relative
wind plus the induced velocity, on the legs' parts with the relative wind alone; the Polhamus
suction analogy on request).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ...conditions import FlightCondition
from ...geometry.mesh import Lattice
from ..potential.trefftz import trefftz_forces
from .horseshoes import surface_legs, tangent_normals, vortex_rows


@dataclass(frozen=True)
class LatticeGeometry:
    """The horseshoes of ``lattice`` (module docstring); ``trailing_legs``: whether the legs'
    parts on the surface carry forces (AVL's ``T`` option)."""

    lattice: Lattice
    trailing_legs: bool = True

    @cached_property
    def _rows(self):
        return vortex_rows(self.lattice)

    @property
    def legs(self) -> tuple:
        """(rows (K, 3), is_te (K,), at_a (P,), at_b (P,)) of :func:`.horseshoes.vortex_rows`."""
        return self._rows

    @property
    def n(self) -> int:
        return len(self._rows[2])

    @cached_property
    def a(self) -> np.ndarray:
        """(P, 3) [m] where each bound vortex begins."""
        rows, _, at_a, _ = self._rows
        return rows[at_a]

    @cached_property
    def b(self) -> np.ndarray:
        """(P, 3) [m] where each bound vortex ends."""
        rows, _, _, at_b = self._rows
        return rows[at_b]

    @cached_property
    def centre(self) -> np.ndarray:
        """(P, 1) each panel's strip-centre fraction (AVL's spanwise rule)."""
        return self.lattice.strip_centres[:, None]

    @cached_property
    def _edges(self) -> tuple[np.ndarray, np.ndarray]:
        c, at = self.lattice.corners, self.lattice.control_fractions[:, None]
        return c[:, 0] + at * (c[:, 3] - c[:, 0]), c[:, 1] + at * (c[:, 2] - c[:, 1])

    @cached_property
    def control(self) -> np.ndarray:
        """(P, 3) [m] the control points: at the control fraction of the chord, the strip's
        centre across it."""
        edge_a, edge_b = self._edges
        return (1.0 - self.centre) * edge_a + self.centre * edge_b

    @property
    def control_edges(self) -> tuple[np.ndarray, np.ndarray]:
        """The strips' edge points (P, 3) [m] level with the control points."""
        return self._edges

    @cached_property
    def _panel_normal(self) -> np.ndarray:
        c = self.lattice.own_corners
        return np.cross(c[:, 3] - c[:, 1], c[:, 2] - c[:, 0])

    @cached_property
    def area(self) -> np.ndarray:
        """(P,) [m^2] panel areas."""
        return 0.5 * np.linalg.norm(self._panel_normal, axis=1)

    @cached_property
    def normal(self) -> np.ndarray:
        """(P, 3) unit normals at the control points, tangent to the camber line there
        (:func:`.horseshoes.tangent_normals`), of each surface's own panels."""
        c = self.lattice.own_corners
        chord = (1.0 - self.centre) * (c[:, 3] - c[:, 0]) + self.centre * (c[:, 2] - c[:, 1])
        return tangent_normals(self._panel_normal, chord, self.lattice.camber_angles)

    @cached_property
    def surface_legs(self) -> tuple:
        """(midpoints (L, 3), vectors (L, 3), circulation map (L, P)) of the legs' parts that
        carry forces (none without ``trailing_legs``)."""
        rows, is_te, at_a, at_b = self._rows
        return surface_legs(self.lattice, rows, is_te, at_a, at_b, self.trailing_legs)

    @cached_property
    def mid(self) -> np.ndarray:
        """(P, 3) [m] where each bound vortex takes its force: at its strip's centre."""
        return (1.0 - self.centre) * self.a + self.centre * self.b

    @cached_property
    def force_points(self) -> np.ndarray:
        """Where the loads take the relative wind: bound-vortex midpoints, then legs."""
        return np.concatenate([self.mid, self.surface_legs[0]])

    @cached_property
    def wake_strips(self) -> tuple:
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

    def strip_sums(self, values: np.ndarray):
        """Per lattice surface: (surface, values (P, ...) summed over each chordwise strip)."""
        offset = 0
        for surf in self.lattice.surfaces:
            n_strips, n_chord = surf.shape
            block = values[offset:offset + n_strips * n_chord]
            yield surf, block.reshape(n_strips, n_chord, *values.shape[1:]).sum(1)
            offset += n_strips * n_chord

    def strip_circulation(self, gamma: np.ndarray) -> np.ndarray:
        """(K,) circulation of each wake strip [m^2/s]: its panels' sum."""
        return np.concatenate([g for _, g in self.strip_sums(gamma)])

    def trefftz(self, gamma, condition: FlightCondition, image):
        """(lift, side force, induced drag) [N] of the wake strips (:mod:`..potential.
        trefftz`)."""
        ends_a, ends_b, _, centres = self.wake_strips
        return trefftz_forces(ends_a, ends_b, self.strip_circulation(gamma), condition.V,
                              condition.rho, image, centres)

    def loads(self, gamma, induced, wind, condition: FlightCondition, reference_point,
              vortex_lift: bool, image, per_panel: bool = False, trefftz: bool = True):
        """(force [N], moment about ``reference_point`` [N m], Trefftz drag [N]) in geometry
        axes for circulations (P,), the induced velocity (P, 3) [m/s] at the bound vortices
        and the relative wind at :attr:`force_points`; quadratic in (gamma, induced, wind)
        unless the suction analogy is on. ``per_panel`` adds the bound vortices' forces
        (P, 3); ``trefftz`` False leaves the drag out (0: an unsteady wake has no Trefftz
        plane)."""
        rho, n = condition.rho, self.n
        ref = np.asarray(reference_point)
        force = rho * gamma[:, None] * np.cross(wind[:n] + induced, self.b - self.a)
        moment = np.cross(self.mid - ref, force)
        force_total, moment_total = force.sum(0), moment.sum(0)
        mid, vec, circulation = self.surface_legs
        if len(mid):
            leg_force = rho * (circulation @ gamma)[:, None] * np.cross(wind[n:], vec)
            force_total = force_total + leg_force.sum(0)
            moment_total = moment_total + np.cross(mid - ref, leg_force).sum(0)
        if vortex_lift:
            extra_f, extra_m = self.suction_analogy(force, ref)
            force_total, moment_total = force_total + extra_f, moment_total + extra_m
        drag = self.trefftz(gamma, condition, image)[2] if trefftz else 0.0
        if per_panel:
            return force_total, moment_total, drag, force
        return force_total, moment_total, np.array(drag)

    def suction_analogy(self, force, ref):
        """Extra (force, moment) of the Polhamus suction analogy (:mod:`.solver`)."""
        extra_f, extra_m = np.zeros(3), np.zeros(3)
        for surf, f in self.strip_sums(force):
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
