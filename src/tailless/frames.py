"""The geometry-to-body frame transform (docs/conventions.md), written once.

Geometry frame: origin at the nose/apex, x aft, y right, z up (m).
Body frame: origin at the moment reference point, x forward, y right, z down (m).
"""

from __future__ import annotations

import numpy as np

# Axis flips geometry -> body: x and z change sign, y is kept.
_FLIP = np.array([-1.0, 1.0, -1.0])


def geometry_to_body(points, reference_point) -> np.ndarray:
    """Positions (..., 3) in the geometry frame [m] -> body frame about ``reference_point`` [m]."""
    return (np.asarray(points, dtype=float) - np.asarray(reference_point, dtype=float)) * _FLIP


def body_to_geometry(points, reference_point) -> np.ndarray:
    """Inverse of :func:`geometry_to_body`."""
    return np.asarray(points, dtype=float) * _FLIP + np.asarray(reference_point, dtype=float)


def vector_geometry_to_body(vectors) -> np.ndarray:
    """Free vectors (..., 3) (velocities, normals, forces) geometry -> body axes: no translation."""
    return np.asarray(vectors, dtype=float) * _FLIP
