"""Surface gradient of a panel-constant field by least squares over edge neighbours.

For each panel the gradient in its tangent plane is fitted to the differences to its edge
neighbours (weights 1/distance^2), leaving out neighbours across wake-shedding edges, where the
doublet strength jumps by the wake strength, and across the folds of pinched ends (the same jump:
the end strip's circulation, across a zero-thickness edge). Each neighbour offset is unfolded into the tangent
plane: its direction is the projection of the centroid offset, its length the path over the
shared edge (centroid to edge midpoint to the neighbour's centroid), the distance along the
surface that the straight offset cuts short where the surface turns tightly (a thin section's
leading edge). Beside the straight offset, on a 4 % thick wing with 16 panels a side, the
pressure-integrated CL stands 1.1 % from the wake's instead of 10.1 %, and the sphere's largest
Cp error at 512 panels is 0.0037 instead of 0.0050. Quadratic fits, over the two-ring or the
four edge neighbours, give the sphere (512 to 4,608 panels) 1.6-2.3 and 1.4-1.7 times the
error of this linear fit.
"""

from __future__ import annotations

import numpy as np

from ...geometry.mesh import SurfaceMesh


def neighbours(mesh: SurfaceMesh) -> tuple[np.ndarray, np.ndarray]:
    """(N, 4) edge neighbours of each panel (-1 where none), wake edges and folds excluded, and
    (N, 4, 2)
    the two nodes of the edge shared with each (-1 where none)."""
    edges = mesh.directed_edges()
    key = np.sort(edges[:, :2], axis=1)
    order = np.lexsort((key[:, 1], key[:, 0]))
    key, owner = key[order], edges[order, 2]
    same = np.all(key[1:] == key[:-1], axis=1)
    pairs = np.column_stack([owner[:-1][same], owner[1:][same], key[:-1][same]])
    apart = np.concatenate([np.column_stack([mesh.wake_edges.upper, mesh.wake_edges.lower]),
                            mesh.folds]).astype(np.int64)
    if len(apart):
        def code(a, b):   # one integer per unordered panel pair
            return np.minimum(a, b) * mesh.n_panels + np.maximum(a, b)
        pairs = pairs[~np.isin(code(pairs[:, 0], pairs[:, 1]), code(apart[:, 0], apart[:, 1]))]
    # both directions of every pair, grouped by panel; the first four of each panel kept
    rows = np.concatenate([pairs, pairs[:, [1, 0, 2, 3]]])
    rows = rows[np.argsort(rows[:, 0], kind="stable")]
    start = np.searchsorted(rows[:, 0], rows[:, 0])
    slot = np.arange(len(rows)) - start
    rows, slot = rows[slot < 4], slot[slot < 4]
    out = np.full((mesh.n_panels, 4), -1, dtype=np.int64)
    shared = np.full((mesh.n_panels, 4, 2), -1, dtype=np.int64)
    out[rows[:, 0], slot] = rows[:, 1]
    shared[rows[:, 0], slot] = rows[:, 2:]
    return out, shared


class SurfaceGradient:
    """Precomputed least-squares gradient operator on a mesh: centroids, normals and nodes
    given (so the stretched geometry of the compressible solver can be used), with the
    neighbours and shared edges of :func:`neighbours`."""

    def __init__(self, centroids: np.ndarray, normals: np.ndarray, nodes: np.ndarray,
                 nbrs: np.ndarray, shared: np.ndarray):
        self.nbrs = nbrs
        helper = np.where(np.abs(normals[:, 0:1]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
        t1 = np.cross(normals, helper)
        t1 /= np.linalg.norm(t1, axis=1, keepdims=True)
        t2 = np.cross(normals, t1)
        self.t1, self.t2 = t1, t2
        valid = nbrs >= 0
        other = centroids[np.where(valid, nbrs, 0)]
        d = other - centroids[:, None]
        x, y = np.einsum("nkj,nj->nk", d, t1), np.einsum("nkj,nj->nk", d, t2)
        mid = 0.5 * (nodes[np.maximum(shared[..., 0], 0)] + nodes[np.maximum(shared[..., 1], 0)])
        path = (np.linalg.norm(mid - centroids[:, None], axis=2)
                + np.linalg.norm(other - mid, axis=2))
        with np.errstate(invalid="ignore", divide="ignore"):
            stretch = np.where(valid, path / np.hypot(x, y), 0.0)
        stretch = np.nan_to_num(stretch, nan=0.0, posinf=0.0)
        x, y = x * stretch, y * stretch
        w = np.where(valid, 1.0 / np.maximum(x * x + y * y, 1e-300), 0.0)
        self.x, self.y, self.w, self.valid = x, y, w, valid
        sxx, sxy, syy = (w * x * x).sum(1), (w * x * y).sum(1), (w * y * y).sum(1)
        det = sxx * syy - sxy * sxy
        self.inv = np.stack([syy, -sxy, sxx], axis=1) / det[:, None]

    def __call__(self, values: np.ndarray) -> np.ndarray:
        """(N, 3) tangential gradient of panel values (N,)."""
        dv = np.where(self.valid, values[np.where(self.valid, self.nbrs, 0)] - values[:, None], 0)
        bx, by = (self.w * self.x * dv).sum(1), (self.w * self.y * dv).sum(1)
        gx = self.inv[:, 0] * bx + self.inv[:, 1] * by
        gy = self.inv[:, 1] * bx + self.inv[:, 2] * by
        return gx[:, None] * self.t1 + gy[:, None] * self.t2
