"""Mirror symmetry of a layout about the plane y = y0: half the influence, a quarter of the
factorization.

Where every element (a panel, a horseshoe) has a distinct mirror image among the others, the
influence of element j on element i equals that of P(j) on P(i), P the mirror map: for the
potential of a doublet or a source panel, and for the normalwash of a horseshoe, whose mirror
runs the other way; an induced velocity comes back reflected. So only the rows of the
right-hand elements R are computed, and a system C x = r splits into its even and odd parts,

    (C_RR + C_RL) e = (r_R + r_L) / 2,   (C_RR - C_RL) o = (r_R - r_L) / 2,
    x_R = e + o,   x_L = e - o,

two systems of half the size: half the assembly, a quarter of the LU, and a flow symmetric
about the plane needs the even one alone. A layout with an element on the plane or without its
image (a control deflected on one side, a wake turned by sideslip) is solved whole.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

REFLECT = np.array([1.0, -1.0, 1.0])   # a free vector's mirror image in a plane y = const


def mirrored(points, plane_y: float) -> np.ndarray:
    """Points (..., 3) [m] mirrored in the plane y = ``plane_y``."""
    out = np.array(points, dtype=float, copy=True)
    out[..., 1] = 2.0 * plane_y - out[..., 1]
    return out


@dataclass(frozen=True)
class Mirror:
    """The mirror pairs of a layout of n elements: ``left[k]`` is the mirror image of
    ``right[k]``, and every element is in one pair."""

    right: np.ndarray
    left: np.ndarray
    n: int

    @classmethod
    def find(cls, points, plane_y: float, size: float, point_sets=(), vectors=(),
             clouds=()) -> "Mirror | None":
        """The pairs of elements whose reference ``points`` (N, 3) [m] are each other's mirror
        images in y = ``plane_y``, to 1e-9 ``size`` [m], checked further on their
        ``point_sets`` (arrays (N, k, 3) [m] of each element's points, its image's in any
        order: corners, vortex ends) and ``vectors`` ((N, 3): normals, reflected); and
        ``clouds`` ((M, 3) [m] point sets the whole layout carries: nodes, wake nodes) must
        be their own images. None where anything has no distinct image."""
        points = np.asarray(points, dtype=float)
        n, tol = len(points), 1e-9 * size
        if n < 2 or n % 2:
            return None
        dist, partner = cKDTree(points).query(mirrored(points, plane_y),
                                              distance_upper_bound=tol)
        if (not np.all(np.isfinite(dist)) or np.any(partner == np.arange(n))
                or not np.array_equal(partner[partner], np.arange(n))):
            return None
        for sets in point_sets:
            sets = np.asarray(sets, dtype=float)
            image = mirrored(sets, plane_y)[partner]
            gaps = np.linalg.norm(sets[:, :, None] - image[:, None], axis=-1)
            if gaps.min(axis=2).max() > tol or gaps.min(axis=1).max() > tol:
                return None
        for vec in vectors:
            vec = np.asarray(vec, dtype=float)
            if np.abs(vec * REFLECT - vec[partner]).max() > 1e-9:
                return None
        for cloud in clouds:
            cloud = np.asarray(cloud, dtype=float)
            if len(cloud):
                far, _ = cKDTree(cloud).query(mirrored(cloud, plane_y))
                if far.max() > tol:
                    return None
        right = np.flatnonzero(points[:, 1] > plane_y)
        if 2 * len(right) != n:
            return None
        return cls(right, partner[right], n)

    def halves(self, index) -> tuple[np.ndarray, np.ndarray]:
        """(pair (K,), side (K,)): the pair of each element of ``index`` (K,) and its side,
        +1 right, -1 left."""
        pair = np.empty(self.n, dtype=int)
        pair[self.right] = pair[self.left] = np.arange(len(self.right))
        side = np.ones(self.n)
        side[self.left] = -1.0
        index = np.asarray(index, dtype=int)
        return pair[index], side[index]

    def even_odd(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(e, o): the even and odd parts (..., H) of x (..., n)."""
        xr, xl = x[..., self.right], x[..., self.left]
        return 0.5 * (xr + xl), 0.5 * (xr - xl)

    def join(self, e: np.ndarray, o: np.ndarray) -> np.ndarray:
        """x (..., n) from its even and odd parts (..., H)."""
        x = np.empty(e.shape[:-1] + (self.n,), dtype=np.result_type(e, o))
        x[..., self.right], x[..., self.left] = e + o, e - o
        return x
