"""AVL's z image plane (``Aircraft.z_symmetry`` iZsym, ``z_symmetry_plane`` Zsym): the flow is
mirrored in the plane z = Zsym, symmetric for iZsym = 1 (no flow through the plane: ground
effect) and antisymmetric for iZsym = -1 (zero perturbation potential on it: a free surface).
Each solver adds the mirror images of its singularities: :mod:`.vlm` its horseshoes, the panel
method its panels and wake (:mod:`.panel.solver`)."""

from __future__ import annotations

import numpy as np

from ...errors import InputError
from ...geometry.aircraft import Aircraft


def image_plane(aircraft: Aircraft, points) -> tuple[float, int] | None:
    """(Zsym [m], iZsym) of the aircraft's image plane, or None; refuses a plane that the
    geometry ``points`` (N, 3) [m] touch or lie on both sides of."""
    if aircraft.z_symmetry == 0:
        return None
    z0 = aircraft.z_symmetry_plane
    z = np.asarray(points, dtype=float)[..., 2].ravel()
    side = np.sign(np.round(z - z0, 12))
    if not (side.min() > 0 or side.max() < 0):
        raise InputError("z_symmetry_plane", z0, "a z image plane with the whole aircraft on "
                         f"one side, off it (it spans z {z.min():.4g} to {z.max():.4g} m)")
    return z0, aircraft.z_symmetry


def reflect(points, z0: float) -> np.ndarray:
    """Points (..., 3) mirrored in the plane z = z0 [m]."""
    out = np.array(points, dtype=float, copy=True)
    out[..., 2] = 2.0 * z0 - out[..., 2]
    return out


def add_image(total: np.ndarray, image: np.ndarray, factor: float) -> None:
    """total += factor * image in place, ``image`` overwritten: the images' N x N influences
    then need no third array of that size."""
    image *= factor
    total += image
