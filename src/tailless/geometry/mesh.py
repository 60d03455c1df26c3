"""Mesh types: the closed surface panel mesh and the camber-surface vortex lattice.

Both are plain arrays, built by :mod:`tailless.geometry.meshing` (aircraft) and
:mod:`tailless.geometry.primitives` (sphere, ellipsoid); lengths in metres, geometry frame.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from ..errors import MeshError


@dataclass(frozen=True)
class EdgeSet:
    """Mesh edges where a wake leaves the surface: node pairs (E, 2), the panel above
    (``upper``) and below (``lower``) each edge (E,), which the Kutta condition pairs, and the
    local ``chord`` [m] of the strip each edge ends (E,)."""

    nodes: np.ndarray
    upper: np.ndarray
    lower: np.ndarray
    chord: np.ndarray

    @classmethod
    def empty(cls) -> "EdgeSet":
        z = np.zeros(0, dtype=np.int64)
        return cls(np.zeros((0, 2), dtype=np.int64), z, z.copy(), np.zeros(0))

    def __len__(self) -> int:
        return len(self.upper)


@dataclass(frozen=True)
class SurfaceMesh:
    """A closed surface of quadrilateral and triangular panels.

    nodes: (n, 3) [m]; panels: (N, 4) node indices counter-clockwise seen from outside (normals
    outward), the fourth index -1 for a triangle; component: (N,) index into
    ``component_names`` (each component is closed on its own); wake_edges: trailing edges with
    their upper and lower panels; separation_edges: optional leading-edge separation edges;
    folds: (F, 2) the panel pairs that meet back to back on an edge where an open end was
    closed by pinching (:func:`~tailless.geometry.meshing.pinched_ends`), as the upper and
    lower panels at a trailing edge do.
    """

    nodes: np.ndarray
    panels: np.ndarray
    component: np.ndarray
    component_names: tuple[str, ...]
    wake_edges: EdgeSet = field(default_factory=EdgeSet.empty)
    separation_edges: EdgeSet = field(default_factory=EdgeSet.empty)
    folds: np.ndarray = field(default_factory=lambda: np.zeros((0, 2), dtype=np.int64))

    # -- sizes ---------------------------------------------------------------------------
    @property
    def n_panels(self) -> int:
        return len(self.panels)

    @property
    def is_triangle(self) -> np.ndarray:
        return self.panels[:, 3] < 0

    @property
    def n_triangles(self) -> int:
        return int(self.is_triangle.sum())

    # -- panel geometry --------------------------------------------------------------------
    @cached_property
    def corners(self) -> np.ndarray:
        """(N, 4, 3) corner points; a triangle repeats its third corner."""
        idx = np.where(self.panels < 0, self.panels[:, 2:3], self.panels)
        return self.nodes[idx]

    @cached_property
    def vector_areas(self) -> np.ndarray:
        """(N, 3) area-weighted normals [m^2] (half the cross product of the diagonals)."""
        c = self.corners
        return 0.5 * np.cross(c[:, 2] - c[:, 0], c[:, 3] - c[:, 1])

    @cached_property
    def areas(self) -> np.ndarray:
        """(N,) panel areas [m^2]."""
        return np.linalg.norm(self.vector_areas, axis=1)

    @cached_property
    def normals(self) -> np.ndarray:
        """(N, 3) outward unit normals."""
        with np.errstate(invalid="ignore", divide="ignore"):
            return self.vector_areas / self.areas[:, None]

    @cached_property
    def centroids(self) -> np.ndarray:
        """(N, 3) panel centroids [m] (mean of the distinct corners)."""
        c = self.corners
        n = np.where(self.is_triangle, 3.0, 4.0)[:, None]
        return (c[:, 0] + c[:, 1] + c[:, 2] + np.where(self.is_triangle[:, None], 0.0, c[:, 3])) / n

    @property
    def wetted_area(self) -> float:
        return float(self.areas.sum())

    def volume(self, component: int | None = None) -> float:
        """Enclosed volume [m^3] by the divergence theorem, V = (1/3) sum(x_c . A_vec)."""
        terms = np.einsum("ij,ij->i", self.centroids, self.vector_areas) / 3.0
        if component is not None:
            terms = terms[self.component == component]
        return float(terms.sum())

    # -- topology and quality ---------------------------------------------------------------
    def directed_edges(self) -> np.ndarray:
        """(sum of panel sides, 3): (from node, to node, panel) for every panel side."""
        p = self.panels
        nxt = np.where(self.is_triangle[:, None], p[:, [1, 2, 0, 0]], p[:, [1, 2, 3, 0]])
        owner = np.broadcast_to(np.arange(len(p))[:, None], p.shape)
        rows = np.stack([p, nxt, owner], axis=-1).reshape(-1, 3)
        return rows[rows[:, 0] >= 0]

    def warp(self) -> np.ndarray:
        """(N,) quad warp: distance of the corners from the mean plane (the plane through the
        centroid normal to the diagonal cross product) over the longer diagonal; 0 for planar
        quads and triangles. A corner raised by the full side length of a square gives 0.12."""
        c = self.corners
        centre = c.mean(axis=1, keepdims=True)
        dist = np.abs(np.einsum("ikj,ij->ik", c - centre, np.nan_to_num(self.normals)))
        diag = np.maximum(np.linalg.norm(c[:, 2] - c[:, 0], axis=1),
                          np.linalg.norm(c[:, 3] - c[:, 1], axis=1))
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(self.is_triangle, 0.0, np.nan_to_num(dist.max(axis=1) / diag))

    def check(self, max_warp: float = 0.1, min_area_ratio: float = 1e-10) -> "SurfaceMesh":
        """Raise :class:`MeshError` unless the mesh is watertight, consistently oriented with
        outward normals, and free of degenerate and badly warped panels. Returns the mesh.

        Degenerate: area <= ``min_area_ratio`` x the panel's longest edge squared (a collapsed
        shape whatever its size: small, well-shaped panels at a thin trailing edge are fine)."""
        problems = []
        c = self.corners
        edge = np.linalg.norm(c - np.roll(c, -1, axis=1), axis=2).max(axis=1)
        degenerate = np.flatnonzero(self.areas <= min_area_ratio * edge**2)
        if len(degenerate):
            problems.append(f"{len(degenerate)} degenerate (zero-area) panels, e.g. panel "
                            f"{degenerate[0]} at {np.round(self.centroids[degenerate[0]], 4)}")
        warp = self.warp()
        bad = np.flatnonzero(warp > max_warp)
        if len(bad):
            problems.append(f"{len(bad)} panels warped beyond {max_warp} (worst {warp.max():.3f} "
                            f"at panel {int(np.argmax(warp))})")
        edges = self.directed_edges()
        key = np.sort(edges[:, :2], axis=1)
        _, inverse, counts = np.unique(key, axis=0, return_inverse=True, return_counts=True)
        if np.any(counts != 2):
            n_open = int(np.sum(counts == 1))
            n_multi = int(np.sum(counts > 2))
            problems.append(f"not watertight: {n_open} open edges, {n_multi} edges shared by more "
                            "than two panels")
        else:
            same_direction = np.unique(edges[:, :2], axis=0).shape[0] != len(edges)
            if same_direction:
                problems.append("inconsistent orientation: some neighbouring panels traverse "
                                "their shared edge in the same direction")
        for k, name in enumerate(self.component_names):
            volume = self.volume(k)
            if volume <= 0:
                problems.append(f"component '{name}' has normals pointing inward (volume "
                                f"{volume:.4g} m^3)")
        if problems:
            raise MeshError("surface mesh check failed:\n  " + "\n  ".join(problems))
        return self

    def summary(self) -> dict:
        """Counts and sizes for printing."""
        return {"nodes": len(self.nodes), "panels": self.n_panels,
                "quadrilaterals": self.n_panels - self.n_triangles,
                "triangles": self.n_triangles, "components": len(self.component_names),
                "wake edges": len(self.wake_edges),
                "separation edges": len(self.separation_edges),
                "wetted area [m^2]": self.wetted_area, "volume [m^3]": self.volume(),
                "max warp": float(self.warp().max()) if self.n_panels else 0.0}


@dataclass(frozen=True)
class LatticeSurface:
    """One contiguous camber surface: nodes (M, N + 1, 3) [m], index j along the span (with y
    for mirrored wings, root to tip otherwise) and i from leading to trailing edge;
    strip_centre (M - 1,): where across each strip its control point and bound-vortex midpoint
    lie (0 at node row j, 1 at j + 1; AVL's rule, :class:`~tailless.geometry.stations.
    SurfaceStations`); vortex_fraction (N,), control_fraction (M - 1, N): where along each
    chordwise panel (0 at node i, 1 at i + 1) its bound vortex and, strip by strip, its control
    point lie (AVL's chordwise rule, with the sections' lift-slope factors);
    camber_angle (M - 1, N) [rad]: the camber tangent's turn from each panel's chord at its
    control point, towards the upper side (:func:`~tailless.geometry.meshing.camber_angles`);
    own_grid (M, N + 1, 3) [m]: the surface's own nodes where an end row of ``grid`` is shared
    with another surface's at a joint (:func:`~tailless.geometry.joints.share_joint_rows`),
    which give the panels' normals and areas (None: ``grid``'s)."""

    name: str
    grid: np.ndarray
    strip_centre: np.ndarray
    vortex_fraction: np.ndarray
    control_fraction: np.ndarray
    camber_angle: np.ndarray | None = None
    own_grid: np.ndarray | None = None

    @property
    def shape(self) -> tuple[int, int]:
        """(spanwise strips, chordwise panels)."""
        return self.grid.shape[0] - 1, self.grid.shape[1] - 1


def _corners(grids) -> np.ndarray:
    """(P, 4, 3) the corners (LE j, LE j+1, TE j+1, TE j) of the panels of ``grids``."""
    return np.concatenate([np.stack([g[:-1, :-1], g[1:, :-1], g[1:, 1:], g[:-1, 1:]],
                                    axis=2).reshape(-1, 4, 3) for g in grids])


@dataclass(frozen=True)
class Lattice:
    """The camber-surface lattice of an aircraft for the vortex-lattice method."""

    surfaces: tuple[LatticeSurface, ...]

    @property
    def n_panels(self) -> int:
        return sum(a * b for a, b in (s.shape for s in self.surfaces))

    @cached_property
    def corners(self) -> np.ndarray:
        """(P, 4, 3) panel corners in the order (LE j, LE j+1, TE j+1, TE j) of each panel,
        surfaces one after another, chordwise index fastest."""
        return _corners([s.grid for s in self.surfaces])

    @cached_property
    def own_corners(self) -> np.ndarray:
        """(P, 4, 3) :attr:`corners` of each surface's own nodes (``own_grid``), where the
        panels' normals and areas are taken: a joint's shared rows lay the legs, not the
        surface."""
        return _corners([s.grid if s.own_grid is None else s.own_grid for s in self.surfaces])

    @cached_property
    def control_fractions(self) -> np.ndarray:
        """(P,) each panel's control-point fraction along its chord, panels as :attr:`corners`."""
        return np.concatenate([s.control_fraction.ravel() for s in self.surfaces])

    @cached_property
    def strip_centres(self) -> np.ndarray:
        """(P,) each panel's strip-centre fraction, in :attr:`corners` order."""
        return np.concatenate([np.repeat(s.strip_centre, s.shape[1]) for s in self.surfaces])

    @cached_property
    def camber_angles(self) -> np.ndarray:
        """(P,) [rad] the camber tangent's turn from each panel's chord at its control point
        (:func:`~tailless.geometry.meshing.camber_angles`; 0 where not given)."""
        return np.concatenate([np.zeros(s.shape[0] * s.shape[1]) if s.camber_angle is None
                               else s.camber_angle.ravel() for s in self.surfaces])

    def planform(self) -> dict[str, float]:
        """Planform properties projected on the x-y plane, exact for chords linear between
        nodes: area S [m^2], span [m], MAC = int c^2 dy / S [m], x and y of the MAC leading
        edge [m] (int c x_le dy / S, int c |y| dy / S over the y > 0 side)."""
        area = c2 = cx = cy = 0.0
        ys = []
        for s in self.surfaces:
            le, te = s.grid[:, 0], s.grid[:, -1]
            chord = te[:, 0] - le[:, 0]
            y, x = le[:, 1], le[:, 0]
            ys.append(s.grid[..., 1].ravel())
            dy = np.abs(np.diff(y))
            ca, cb, xa, xb = chord[:-1], chord[1:], x[:-1], x[1:]
            ya, yb = np.abs(y[:-1]), np.abs(y[1:])
            area += np.sum(dy * (ca + cb) / 2)
            c2 += np.sum(dy * (ca * ca + ca * cb + cb * cb) / 3)
            cx += np.sum(dy * (2 * ca * xa + ca * xb + cb * xa + 2 * cb * xb) / 6)
            cy += np.sum(dy * (2 * ca * ya + ca * yb + cb * ya + 2 * cb * yb) / 6)
        ys = np.concatenate(ys)
        return {"area": area, "span": float(ys.max() - ys.min()), "mac": c2 / area,
                "x_lemac": cx / area, "y_mac": cy / area}
