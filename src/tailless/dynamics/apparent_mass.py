"""The apparent mass and inertia of the air a lifting surface carries with it, as AVL 3.40
computes them for its eigenmodes (Drela & Youngren, AVL, ``amass.f``, APPGET; its MODE menu's
system matrix, ``amode.f``, SYSMAT): strip by strip of the vortex lattice, the two-dimensional
flat plate's

    m' = rho pi c_perp^2 / 4 per unit span, along the strip's normal n (no x part),
    I' = rho pi c_perp^4 / 256 per unit span, about the strip's spanwise line s,

with c_perp the strip's chord across its spanwise line, summed as A = sum m' w n n^T and
J = sum m' w (r x n)(r x n)^T + I' w s s^T, r the strip's mid-chord point. AVL takes r from the
geometry's origin, not the c.g., so J is about the origin (for the ICE 101 reference triangle,
its apex: 29,400 kg m^2 of apparent pitch inertia at sea level against its Iyy 106,365): this
module keeps that, as what a comparison with AVL needs, and says so. The result is in body axes
(x forward, z down) for :func:`~.linear.linearize`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..geometry.aircraft import Aircraft
from ..geometry.meshing import vortex_lattice

TO_BODY = np.diag([-1.0, 1.0, -1.0])   # geometry axes (x aft, z up) -> body axes


@dataclass(frozen=True)
class ApparentMass:
    """Apparent ``mass`` (3, 3) [kg] and ``inertia`` (3, 3) [kg m^2] (tensor form: the
    products with their minus signs), body axes."""

    mass: np.ndarray
    inertia: np.ndarray


def avl_apparent_mass(aircraft: Aircraft, density: float) -> ApparentMass:
    """AVL's apparent mass and inertia (module docstring) of ``aircraft``'s vortex lattice at
    air ``density`` [kg/m^3], the inertia about the geometry origin as AVL has it."""
    mass, inertia = np.zeros((3, 3)), np.zeros((3, 3))
    for surface in vortex_lattice(aircraft).surfaces:
        grid = surface.grid
        for j in range(grid.shape[0] - 1):
            le1, le2 = grid[j, 0], grid[j + 1, 0]
            c1, c2 = grid[j, -1, 0] - le1[0], grid[j + 1, -1, 0] - le2[0]
            dy, dz = le2[1] - le1[1], le2[2] - le1[2]
            width = math.hypot(dy, dz)
            if width == 0.0:
                continue
            normal = np.array([0.0, -dz / width, dy / width])
            span = np.array([le2[0] - le1[0] + 0.5 * (c2 - c1), dy, dz])
            span /= np.linalg.norm(span)
            chord = 0.5 * (c1 + c2)
            arm = np.cross(0.5 * (le1 + le2) + np.array([0.5 * chord, 0.0, 0.0]), normal)
            perp = chord * (span[1] * normal[2] - span[2] * normal[1])
            m = chord * width * 0.25 * math.pi * perp     # m' w; I' w is m' w c_perp^2 / 64
            mass += m * np.outer(normal, normal)
            inertia += m * (np.outer(arm, arm) + perp**2 / 64.0 * np.outer(span, span))
    return ApparentMass(density * TO_BODY @ mass @ TO_BODY,
                        density * TO_BODY @ inertia @ TO_BODY)
