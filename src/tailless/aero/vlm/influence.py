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
from ..potential.system import InfluenceSystem, RefinedSystem, updated
from .geometry import LatticeGeometry
from .horseshoes import legs_of, moved_downstream

WAKE = np.array([1.0, 0.0, 0.0])   # the legs leave the trailing edge along +x
STORED_FRACTION = 0.25   # of the physical memory, at most, for the stored force influence
UPDATED = 0.5   # the fraction of the horseshoes a deflection may move for an update of the
                # near influence; more (a full-span flap moves every leg) is assembled whole


class LatticeInfluence:
    """The ``system`` (normalwash at the control points, an :class:`~tailless.aero.potential.
    system.InfluenceSystem`) and :meth:`induced` (the velocity at the bound vortices) of a
    lattice at Mach ``mach``; ``mirror``: its mirror pairs, or None. ``near``: the influence
    of a nearby configuration whose factorization serves this one's solves
    (:class:`~tailless.aero.potential.system.RefinedSystem`): the same lattice at another Mach
    number (assembled whole), or the same Mach number with a deflection's panels moved (only
    the horseshoes and points that moved assembled anew, up to UPDATED of the horseshoes)."""

    def __init__(self, aircraft: Aircraft, geometry: LatticeGeometry, mach: float,
                 near: "LatticeInfluence | None" = None):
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
            self._image_rows = self._imaged(self._rows)
        self.mirror = (near.mirror if near is not None and near.geometry is geometry else
                       mirror_of(geometry))
        self._control = stretch(geometry.control, s)
        self._normal = geometry.normal * np.array([1.0 / s, 1.0, 1.0])
        self._mid = stretch(geometry.mid, s)
        self._near = None
        if near is not None and not isinstance(near.system, InfluenceSystem):
            near = None   # only a system factorized itself serves another
        moved = moved_elements(geometry, near.geometry) if near is not None else None
        if moved is not None and near.mach == mach and len(moved[1]) <= UPDATED * geometry.n:
            self._near, self._moved = near, moved
            self.system = self._updated_system(near, *moved[:2])
            self._velocity = None
            return
        m = self.mirror
        targets = self._control[m.right] if m else self._control
        normals = self._normal[m.right] if m else self._normal
        self.system = InfluenceSystem(self._blocks(
            lambda legs: (kernels.horseshoe_normalwash_pairs(targets, normals, legs, WAKE,
                                                             m.right, m.left) if m else
                          (kernels.horseshoe_normalwash(targets, normals, legs, WAKE),))), m)
        if near is not None:
            own = self.system
            self.system = RefinedSystem(own.matvec, near.system, lambda: own)
        self._velocity = self._velocity_matrices() if self._stored_fits() else None

    def _updated_system(self, near: "LatticeInfluence", targets: np.ndarray,
                        horseshoes: np.ndarray) -> RefinedSystem:
        """``near``'s system with the rows of the moved control points ``targets`` and the
        columns of the moved ``horseshoes`` assembled anew."""
        rows = self._normalwash(self._control[targets], self._normal[targets], self._rows)
        part = legs_of(self._rows, horseshoes)
        columns = self._normalwash(self._control, self._normal, part)
        return updated(near.system, targets, rows, horseshoes, columns)

    def _normalwash(self, points, normals, legs) -> np.ndarray:
        """(M, N): the normalwash at ``points`` of the horseshoes ``legs``, images added."""
        out = kernels.horseshoe_normalwash(points, normals, legs, WAKE)
        if self.image:
            add_image(out, kernels.horseshoe_normalwash(points, normals, self._imaged(legs),
                                                        WAKE), self._image_sign)
        return out

    def _imaged(self, legs):
        """The image legs of ``legs`` in the z image plane."""
        return (reflect(legs[0], self.image[0]), *legs[1:])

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
        the bound vortices (physical: the stretched x component divided by beta); for several
        circulations (K, P), (K, P, 3)."""
        gamma = np.asarray(gamma, dtype=float)
        if self._velocity is None or self._near is not None:
            out = np.stack([self._stretched_induced(g) for g in np.atleast_2d(gamma)])
        else:
            out = self._stored_induced(np.atleast_2d(gamma))
        out[..., 0] /= self.beta
        return out if gamma.ndim == 2 else out[0]

    def _stretched_induced(self, gamma: np.ndarray) -> np.ndarray:
        if self._near is not None:
            return self._near._stretched_induced(gamma) + self._induced_change(gamma)
        if self._velocity is None:
            return self._velocity_at(self._mid, self._rows, gamma)
        return self._stored_induced(gamma[None])[0]

    def _stored_induced(self, gammas: np.ndarray) -> np.ndarray:
        """(K, P, 3) stretched induced velocity of circulations (K, P) by the stored matrices
        (one matrix product for all K)."""
        m = self.mirror
        if not m:
            return _apply(self._velocity[0], gammas)
        parts = [_apply(v, x) for v, x in zip(self._velocity, m.even_odd(gammas))]
        out = np.empty((len(gammas), m.n, 3))
        out[:, m.right], out[:, m.left] = parts[0] + parts[1], (parts[0] - parts[1]) * REFLECT
        return out

    def _velocity_at(self, points, legs, gamma) -> np.ndarray:
        """(M, 3) stretched velocity at ``points`` of the horseshoes ``legs`` with circulations
        ``gamma``, images added."""
        out = kernels.horseshoe_velocity(points, legs, WAKE, gamma)
        if self.image:
            add_image(out, kernels.horseshoe_velocity(points, self._imaged(legs), WAKE, gamma),
                      self._image_sign)
        return out

    def _induced_change(self, gamma: np.ndarray) -> np.ndarray:
        """(P, 3) this lattice's stretched induced velocity at the bound vortices less the
        near one's: anew at the moved bound vortices, and from the moved horseshoes at the
        others."""
        near, (_, horseshoes, mids) = self._near, self._moved
        out = np.zeros((self.geometry.n, 3))
        out[mids] = (self._velocity_at(self._mid[mids], self._rows, gamma)
                     - near._velocity_at(near._mid[mids], near._rows, gamma))
        rest = np.setdiff1d(np.arange(self.geometry.n), mids)
        g = gamma[horseshoes]
        out[rest] = (self._velocity_at(self._mid[rest], legs_of(self._rows, horseshoes), g)
                     - near._velocity_at(near._mid[rest], legs_of(near._rows, horseshoes), g))
        return out


def _apply(velocity: np.ndarray, gammas: np.ndarray) -> np.ndarray:
    """(K, M, 3): the velocity matrices (3, M, N) times circulations (K, N), as one BLAS
    product (3 x 576 x 576 by four circulations: 0.7 ms, numpy.einsum 1.0 ms)."""
    k, m, n = velocity.shape
    return (velocity.reshape(k * m, n) @ gammas.T).reshape(k, m, -1).transpose(2, 1, 0)


def moved_elements(geometry: LatticeGeometry, near: LatticeGeometry
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """(control points, horseshoes, bound vortices): the indices of those of ``geometry``
    that differ from ``near``'s, a lattice of the same layout (a deflection moves some; a
    horseshoe moves with any point of its legs); None where the layouts differ."""
    rows, is_te, at_a, at_b = geometry.legs
    near_rows, near_te, near_a, near_b = near.legs
    if (rows.shape != near_rows.shape or not np.array_equal(is_te, near_te)
            or not np.array_equal(at_a, near_a) or not np.array_equal(at_b, near_b)):
        return None
    targets = np.flatnonzero(np.any(geometry.control != near.control, axis=1)
                             | np.any(geometry.normal != near.normal, axis=1))
    moved_after = moved_downstream(np.any(rows != near_rows, axis=1), is_te)
    horseshoes = np.flatnonzero(moved_after[at_a] | moved_after[at_b])
    mids = np.flatnonzero(np.any(geometry.mid != near.mid, axis=1))
    return targets, horseshoes, mids


def mirror_of(geometry: LatticeGeometry) -> Mirror | None:
    """The mirror pairs of the horseshoes where the lattice is its own image in y = 0 (each
    horseshoe's control point, bound-vortex ends and normal, and the node rows)."""
    rows = geometry.legs[0]
    size = float(np.ptp(rows, axis=0).max())
    return Mirror.find(geometry.control, 0.0, size,
                       point_sets=(np.stack([geometry.a, geometry.b], axis=1),),
                       vectors=(geometry.normal,), clouds=(rows,))
