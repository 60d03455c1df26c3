"""The vortex lattice's influence at one Mach number, assembled once: the normalwash of the
horseshoes at the control points (the system; its LU once) and the velocity they induce at the
bound vortices (the forces), both in the Prandtl-Glauert space of the kernels, with AVL's z
image plane and, for a lattice that is its own mirror image in y = 0, as the even and odd halves
of the right-hand rows (:mod:`..potential.symmetry`).

Memory: the force influence is stored as matrices (3 N^2 doubles, 1.5 N^2 for a mirrored
lattice: 1.5 GB at 8,000 vortices, 0.77 GB mirrored) where that is at most STORED_FRACTION of
the machine's memory, so that every load is three matrix-vector products; above, each load
runs the kernel again (as fast to build once, but once per load).
"""

from __future__ import annotations

import os

import numpy as np

from ...geometry.aircraft import Aircraft
from .. import kernels
from ..potential.compressibility import beta as pg_beta
from ..potential.compressibility import stretch
from ..potential.images import add_image, image_plane, reflect
from ..potential.symmetry import REFLECT, Mirror
from ..potential.system import InfluenceSystem
from .geometry import LatticeGeometry

WAKE = np.array([1.0, 0.0, 0.0])   # the legs leave the trailing edge along +x
STORED_FRACTION = 0.25   # of the physical memory, at most, for the stored force influence


class LatticeInfluence:
    """The ``system`` (normalwash at the control points, an :class:`~tailless.aero.potential.
    system.InfluenceSystem`) and :meth:`induced` (the velocity at the bound vortices) of a
    lattice at Mach ``mach``; ``mirror``: its mirror pairs, or None."""

    def __init__(self, aircraft: Aircraft, geometry: LatticeGeometry, mach: float):
        self.geometry, self.mach = geometry, mach
        self.beta = s = pg_beta(mach, "vlm")
        rows, is_te, at_a, at_b = geometry.legs
        self._rows = (stretch(rows, s), is_te, at_a, at_b)
        # the image of a horseshoe carries -iZsym times its circulation in the same order of
        # its points (AVL's VVOR: the reflected points in reverse, times iZsym)
        self.image = image_plane(aircraft, rows)
        self._image_rows = None
        if self.image:
            self._image_sign = -float(self.image[1])
            self._image_rows = (stretch(reflect(rows, self.image[0]), s), is_te, at_a, at_b)
        self.mirror = mirror_of(geometry)
        control = stretch(geometry.control, s)
        scaled_normal = geometry.normal * np.array([1.0 / s, 1.0, 1.0])
        m = self.mirror
        targets = control[m.right] if m else control
        normals = scaled_normal[m.right] if m else scaled_normal
        self.system = InfluenceSystem(self._blocks(
            lambda legs: (kernels.horseshoe_normalwash_pairs(targets, normals, legs, WAKE,
                                                             m.right, m.left) if m else
                          (kernels.horseshoe_normalwash(targets, normals, legs, WAKE),))), m)
        self._mid = stretch(geometry.mid, s)
        self._velocity = self._velocity_matrices() if self._stored_fits() else None

    def _blocks(self, kernel) -> tuple[np.ndarray, ...]:
        """The blocks ``kernel(legs)`` gives for the horseshoes, their images added."""
        blocks = kernel(self._rows)
        if self.image:
            for total, image in zip(blocks, kernel(self._image_rows)):
                add_image(total, image, self._image_sign)
        return blocks

    def _stored_fits(self) -> bool:
        """Whether the force influence matrices fit in STORED_FRACTION of the memory."""
        n = self.geometry.n
        need = 8 * 3 * n * n * (0.5 if self.mirror else 1.0)
        try:
            memory = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
        except (AttributeError, ValueError, OSError):
            return True
        return need <= STORED_FRACTION * memory

    def _velocity_matrices(self) -> tuple[np.ndarray, ...]:
        """(3, M, N) (or its mirror halves (3, H, H)): the velocity at the bound vortices of
        unit horseshoes, images included."""
        m = self.mirror
        if m:
            mid = self._mid[m.right]
            return self._blocks(lambda legs: kernels.horseshoe_velocity_pairs(
                mid, legs, WAKE, m.right, m.left))
        return self._blocks(lambda legs: (kernels.horseshoe_velocity_matrix(self._mid, legs,
                                                                            WAKE),))

    def induced(self, gamma: np.ndarray) -> np.ndarray:
        """(P, 3) [m/s] the velocity the horseshoes with circulations ``gamma`` (P,) induce at
        the bound vortices (physical: the stretched x component divided by beta)."""
        m = self.mirror
        if self._velocity is None:
            out = kernels.horseshoe_velocity(self._mid, self._rows, WAKE, gamma)
            if self.image:
                add_image(out, kernels.horseshoe_velocity(self._mid, self._image_rows, WAKE,
                                                          gamma), self._image_sign)
        elif m:
            even, odd = m.even_odd(gamma)
            ve, vo = (np.einsum("kmn,n->mk", v, x) for v, x in zip(self._velocity, (even, odd)))
            out = np.empty((m.n, 3))
            out[m.right], out[m.left] = ve + vo, (ve - vo) * REFLECT
        else:
            out = np.einsum("kmn,n->mk", self._velocity[0], gamma)
        out[:, 0] /= self.beta
        return out


def mirror_of(geometry: LatticeGeometry) -> Mirror | None:
    """The mirror pairs of the horseshoes where the lattice is its own image in y = 0 (each
    horseshoe's control point, bound-vortex ends and normal, and the node rows)."""
    rows = geometry.legs[0]
    size = float(np.ptp(rows, axis=0).max())
    return Mirror.find(geometry.control, 0.0, size,
                       point_sets=(np.stack([geometry.a, geometry.b], axis=1),),
                       vectors=(geometry.normal,), clouds=(rows,))
