"""The panel method's free wake: the rows of doublet panels behind the trailing edges
(:mod:`.unsteady`) with their nodes moved by the local flow (force-free, to first order in the
step).

Row 0, from the trailing edge to node row 1 SHED of a step's flight behind it, carries the jump
of this step (the Kutta condition, in the body's factorized matrix), so node row 1 stays fixed
to the body; after each step every node row from 1 on moves by its nodes' velocity times dt and
becomes the next one back, and node row 1 is laid again (explicit Euler, Katz & Plotkin,
Low-Speed Aerodynamics, 2nd ed., sec. 13.12, as the lattice's :mod:`..vlm.free_wake`). Moved by
the mean wind alone, the rows lie where the prescribed wake's lie and the run is the prescribed
one's (``tests/validation/test_unsteady.py``).

The velocity at a node: the relative wind plus the perturbation of the body's and the wake's
doublet panels and of the body's source panels. A constant-strength doublet panel is the vortex
ring of its edges with circulation minus its strength (in its corners' order: the gradient of
its potential, checked in the tests), so the doublets' part is a sum over segments, regularized
by van Garrel's core (``core`` [m], a quarter step's flight by default) and summed by the
treecode (:mod:`..kernels.treecode`, opening ratio ``theta``; None: direct sums); a source
panel acts as a point source of outflow sigma A at its centroid, smoothed within half its size
(:func:`~..kernels.core_sources_velocity`). The influences are those of Goethert's stretched
problem (:mod:`..potential.compressibility`): the physical perturbation velocity is
(u'/beta^2, v'/beta, w'/beta); the rings' shared edges are summed once, with their net
circulation (the trailing edge's then cancel exactly where the Kutta condition holds). The
rows' potential at the body (the rows move, so it is summed again every step) takes the far
rows in groups (:func:`lumped_rows`), and the sources act only on nodes within SOURCE_REACH.

Measured (``tests/validation/test_unsteady.py``, ``benchmarks/unsteady.py``): on Katz &
Plotkin's AR-4 start (NACA 0012, 626 panels, 160 steps) the lumped rows keep the CL within
2.8e-4 of every row summed alone at every step, the source cut-off within 5e-5, the treecode
within 2.5e-5 of direct sums (5.9 times faster); the nodes' velocity is the gradient of the
potential within 1.2e-3 of its largest; the ICE 101 at 4,968 panels marches 200 steps in 58 s
(its prescribed wake 13 s).
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from .. import kernels
from ..potential.compressibility import stretch

CORE = 0.25   # default core radius, in a step's flight (the lattice's free wake's choice)
THETA = 0.25  # the treecode's opening ratio at the wake's nodes (as the lattice's)
LUMPING = 0.1  # the rows' potential at the body: a group of rows summed as one panel per edge,
               # its length at most this fraction of its distance behind the trailing edge
SOURCE_REACH = 2.0   # reference chords from the body beyond which a node takes no velocity
                     # from the body's sources (the cut-off; its error in the tests)


class PanelFreeWake:
    """The free wake of the rows ``rows`` (:class:`.unsteady._Rows`, node rows laid for one
    step more than the run) behind ``body`` (a :class:`.body.PanelBody`), a step's flight
    ``step`` [m] and ``dt`` [s] apart; ``core`` [m] (default CORE steps' flight), ``theta``
    (None: direct sums)."""

    def __init__(self, rows, body, step: float, dt: float, chord: float,
                 core: float | None = None, theta: float | None = THETA):
        self.rows, self.body, self.dt, self.theta = rows, body, dt, theta
        self.lumping, self.reach = LUMPING, SOURCE_REACH * chord
        self.body_tree = cKDTree(body.mesh.centroids)
        self.core = CORE * step if core is None else core
        self.fixed = rows.wake.nodes[1].copy()
        rings = body.mesh.panels.copy()
        rings[:, 3] = np.where(rings[:, 3] < 0, rings[:, 2], rings[:, 3])
        self.body_rings = rings
        self.wake_rings = _wake_rings(rows.wake, len(body.mesh.nodes))
        c = body.corners_s
        area = 0.5 * np.linalg.norm(np.cross(c[:, 2] - c[:, 0], c[:, 3] - c[:, 1]), axis=1)
        self.area_s = area
        self.source_core = np.maximum(self.core, 0.5 * np.sqrt(area))

    def potential(self, jumps: np.ndarray, n: int) -> np.ndarray:
        """(N,) the stretched potential of rows 1 .. n - 1 at the body's collocation points at
        step ``n`` (row r with the jump of step n - r): consecutive rows in groups
        (:func:`lumped_rows`), each group one panel per edge from its first node row to its
        last, of the rows' area-weighted mean jump (their dipole moment)."""
        wake, b = self.rows.wake, self.body.beta
        if n < 2:
            return np.zeros(len(self.body.centroids_s))
        nodes = wake.nodes
        corners = stretch(wake.corners(slice(1, n)), b).reshape(n - 1, len(wake), 4, 3)
        area = np.linalg.norm(np.cross(corners[..., 2, :] - corners[..., 0, :],
                                       corners[..., 3, :] - corners[..., 1, :]), axis=-1)
        strength = jumps[n - np.arange(1, n)]                       # (n - 1, W)
        first, last = lumped_rows(n - 1, n, self.lumping)
        weight = np.add.reduceat(area * strength, first - 1) / np.add.reduceat(area, first - 1)
        a, e = wake.edges[:, 0], wake.edges[:, 1]
        near, far = stretch(nodes[first], b), stretch(nodes[last + 1], b)
        merged = np.stack([near[:, e], near[:, a], far[:, a], far[:, e]], axis=2)
        return kernels.doublet_potential(self.body.centroids_s, merged.reshape(-1, 4, 3),
                                         np.nan_to_num(weight).ravel())

    def velocity(self, points: np.ndarray, mu: np.ndarray, sigma: np.ndarray,
                 jumps: np.ndarray, n: int, wind) -> tuple[np.ndarray, np.ndarray]:
        """(flow, perturbation) (M, 3) [m/s] at physical ``points`` after step ``n``'s solve:
        ``wind(points)`` plus the perturbation of the body's doublets ``mu`` and sources
        ``sigma`` (N,) (stretched) and of wake rows 0 .. n - 1 (row r with the jump of step
        n - r, ``jumps`` (steps + 1, W))."""
        b, wake = self.body.beta, self.rows.wake
        nodes = stretch(np.concatenate([self.body.mesh.nodes,
                                        wake.nodes[1:n + 1].reshape(-1, 3)]), b)
        start, end, gamma = merged_edges(np.concatenate([self.body_rings, self.wake_rings[:n]
                                                         .reshape(-1, 4)]),
                                         -np.concatenate([mu, jumps[n - np.arange(n)].ravel()]))
        at = stretch(points, b)
        induced = kernels.core_segments_velocity(at, nodes[start], nodes[end], gamma,
                                                 self.core, self.theta)
        near = self.body_tree.query(points, distance_upper_bound=self.reach)[0] < self.reach
        induced[near] += kernels.core_sources_velocity(at[near], self.body.centroids_s,
                                                       sigma * self.area_s, self.source_core)
        induced *= np.array([1.0 / b**2, 1.0 / b, 1.0 / b])
        return wind(points) + induced, induced

    def convect(self, mu, sigma, jumps, n: int, wind) -> float:
        """Move node rows 1 .. n by their velocity (:meth:`velocity`) times dt to rows 2 ..
        n + 1 and lay node row 1 again; the largest perturbation speed at a node [m/s]."""
        nodes = self.rows.wake.nodes
        moving = nodes[1:n + 1].reshape(-1, 3)
        flow, induced = self.velocity(moving, mu, sigma, jumps, n, wind)
        nodes[2:n + 2] = (moving + flow * self.dt).reshape(n, -1, 3)
        nodes[1] = self.fixed
        return float(np.sqrt((induced**2).sum(axis=1)).max(initial=0.0))


def lumped_rows(count: int, n: int, lumping: float) -> tuple[np.ndarray, np.ndarray]:
    """Rows 1 .. ``count`` at step ``n`` (row r shed at step n - r) in consecutive groups,
    their first and last rows (G,) each: a row of age r at level j = floor(log2(``lumping`` r)) (0 below 2), groups
    the rows of one level whose shed steps agree but for their last j bits, so that 2^j rows
    between (2^j, 2^(j + 1)) / lumping behind the trailing edge make a group (at most lumping
    of its distance long) and a group keeps its rows from step to step until they pass to the
    next level (0: every row alone). Summed as one panel, a group's far field keeps its dipole
    moment: the error is second order in its length over its distance."""
    age = np.arange(1, count + 1)
    level = np.floor(np.log2(np.maximum(lumping * age, 1.0))).astype(int)
    key = (n - age) >> level
    new = np.r_[True, (level[1:] != level[:-1]) | (key[1:] != key[:-1])]
    first = age[new]
    return first, np.r_[first[1:] - 1, count]


def _wake_rings(wake, offset: int) -> np.ndarray:
    """(rows, W, 4) the node numbers of the wake's panels in the corners' order (near b, near
    a, far a, far b): node (r, k) of row r >= 1 numbered offset + (r - 1) K + k, row 0's the
    mesh's own (``wake.mesh_nodes``), so that its edges on the trailing edge are the body's."""
    count, k = wake.nodes.shape[:2]
    number = offset + (np.arange(count)[:, None] - 1) * k + np.arange(k)[None]
    number[0] = wake.mesh_nodes
    a, b = wake.edges[:, 0], wake.edges[:, 1]
    near, far = number[:-1], number[1:]
    return np.stack([near[:, b], near[:, a], far[:, a], far[:, b]], axis=2)


def merged_edges(rings: np.ndarray, circulation: np.ndarray) -> tuple:
    """(start, end, gamma): the distinct edges (node numbers) of vortex rings ``rings`` (P, 4)
    (corner node numbers, a repeated one a triangle) with circulations (P,), each edge's net
    circulation from start to end (an edge two rings share carries their difference)."""
    start, end = rings.ravel(), np.roll(rings, -1, axis=1).ravel()
    gamma = np.repeat(circulation, 4)
    keep = start != end
    start, end, gamma = start[keep], end[keep], gamma[keep]
    flip = start > end
    low, high = np.where(flip, end, start), np.where(flip, start, end)
    size = int(rings.max()) + 1
    key, slot = np.unique(low.astype(np.int64) * size + high, return_inverse=True)
    net = np.bincount(slot, weights=np.where(flip, -gamma, gamma), minlength=len(key))
    return key // size, key % size, net
