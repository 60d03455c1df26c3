"""The wake behind a panel mesh's trailing edges, as plain growable arrays.

A :class:`Wake` is a sheet of doublet panels: node rows (R + 1, K, 3) [m] behind the K
trailing-edge nodes, row 0 on the trailing edge, and the strengths (R, W) of its R rows of W
panels, one panel per wake-shedding edge in every row. :meth:`Wake.extend` adds a row at the
far end, so a time-marching solver grows the sheet step by step and a kernel reads its panels
as one array (:meth:`Wake.corners`). Each panel's normal points to the side of its edge's upper
panel, so the strength of a row-0 panel is mu_upper - mu_lower (the Kutta condition), and its
upstream edge carries a bound vorticity along n x (downstream) of that strength.

The steady solver's prescribed wake (:func:`prescribed_wake`) is one row reaching a length L
along a fixed direction: the condition's freestream (the steady limit of a shed wake, the
fidelity's default, :mod:`.fidelity`) or the geometry +x axis (the linear-theory and AVL
choice that keeps the influence matrix independent of the flow angles).
"""

from __future__ import annotations

import math

import numpy as np

from ...geometry.aircraft import Aircraft
from ...geometry.mesh import SurfaceMesh


class Wake:
    """A growable wake sheet (module docstring): ``edges`` (W, 2) node columns (a, b) of each
    wake-shedding edge, ordered along n x ``direction``; ``upper``, ``lower`` (W,) the body
    panels above and below it; ``chord`` (W,) [m] of the strip it ends; ``direction`` (3,) the
    unit shedding direction the edges are ordered by; ``trailing_edge`` (K, 3) [m] row 0;
    ``mesh_nodes`` (K,) the mesh's nodes there, where :meth:`behind` knows them (else None)."""

    def __init__(self, trailing_edge, edges, upper, lower, chord, direction):
        self.edges, self.upper, self.lower = edges, upper, lower
        self.chord, self.direction = chord, direction
        self._nodes = np.empty((2, *np.shape(trailing_edge)))
        self._nodes[0] = trailing_edge
        self._strength = np.zeros((2, len(edges)))   # a row per node row: one to spare
        self._rows = 0
        self.mesh_nodes = None

    def __len__(self) -> int:
        """Panels per row: one per wake-shedding edge."""
        return len(self.upper)

    @property
    def rows(self) -> int:
        return self._rows

    @property
    def nodes(self) -> np.ndarray:
        """(rows + 1, K, 3) node rows [m], row 0 on the trailing edge (a view)."""
        return self._nodes[:self._rows + 1]

    @property
    def strength(self) -> np.ndarray:
        """(rows, W) doublet strengths (a view, to be written by the solver)."""
        return self._strength[:self._rows]

    def extend(self, far_nodes) -> None:
        """Add a row of panels from the last node row to ``far_nodes`` (K, 3) [m], with zero
        strength; the arrays double their capacity when full."""
        if self._rows + 1 == len(self._nodes):
            self._nodes = np.concatenate([self._nodes, np.empty_like(self._nodes)])
            self._strength = np.concatenate([self._strength, np.zeros_like(self._strength)])
        self._rows += 1
        self._nodes[self._rows] = far_nodes
        self._strength[self._rows - 1] = 0.0

    def corners(self, rows=None) -> np.ndarray:
        """(n W, 4, 3) corners [m] of the panels of ``rows`` (an index, a slice; default all),
        row after row: (row r: b, a; row r + 1: a, b) of each edge's node columns."""
        r = np.arange(self._rows)[slice(None) if rows is None else rows]
        r = np.atleast_1d(r)
        near, far = self._nodes[r], self._nodes[r + 1]
        a, b = self.edges[:, 0], self.edges[:, 1]
        return np.stack([near[:, b], near[:, a], far[:, a], far[:, b]], axis=2).reshape(-1, 4, 3)

    @property
    def edge(self) -> np.ndarray:
        """(W, 2, 3) the end points a, b [m] of each wake-shedding edge (row 0)."""
        return self._nodes[0][self.edges]

    @classmethod
    def behind(cls, mesh: SurfaceMesh, direction) -> "Wake":
        """The wake's row 0 on ``mesh``'s wake-shedding edges, each edge ordered along n x d
        with n its upper panel's normal less its lower's and d the unit ``direction``."""
        d = np.asarray(direction, dtype=float)
        d = d / np.linalg.norm(d)
        edges = mesh.wake_edges
        columns, index = np.unique(edges.nodes, return_inverse=True)
        index = index.reshape(edges.nodes.shape)
        a, b = mesh.nodes[edges.nodes[:, 0]], mesh.nodes[edges.nodes[:, 1]]
        target = mesh.normals[edges.upper] - mesh.normals[edges.lower]
        swap = np.einsum("ij,ij->i", np.cross(target, d), b - a) < 0
        ordered = np.where(swap[:, None], index[:, ::-1], index)
        wake = cls(mesh.nodes[columns], ordered, edges.upper.copy(), edges.lower.copy(),
                   edges.chord.copy(), d)
        wake.mesh_nodes = columns     # the mesh's node of each of row 0's nodes
        return wake


def prescribed_wake(mesh: SurfaceMesh, length: float, direction=(1.0, 0.0, 0.0)) -> Wake:
    """One row of flat wake panels of ``length`` [m] from every wake-shedding edge of ``mesh``
    along ``direction`` (geometry axes)."""
    wake = Wake.behind(mesh, direction)
    wake.extend(wake.nodes[0] + length * wake.direction)
    return wake


WAKE_REACH = math.radians(30.0)   # the flow angles a default wake must stay clear over (a choice:
                                  # the study's sweep reaches 30 deg)


def surface_in_wake(aircraft: Aircraft, reach: float = WAKE_REACH) -> tuple[str, str] | None:
    """(wake's surface, reached surface) names of the first surface with a section's leading or
    trailing edge behind another's trailing edge, inside its span, within ``reach`` [rad] above
    or below it (a tail or fin behind a wing, a wing behind a canard): a wake along the
    freestream would pass through it at some alpha up to ``reach``. None if there is none."""
    def pieces(surface):
        """Its sections' (leading edges, trailing edges) (the chord along x) per contiguous
        piece: a mirrored surface's two halves are one piece where its root lies on the mirror
        plane, two otherwise (a trailing edge is not interpolated across the gap between)."""
        le = surface.leading_edges()
        te = le + np.array([[sec.chord, 0.0, 0.0] for sec in surface.sections])
        if not surface.mirrored:
            return [(le, te)]
        halves = [(le, te), (surface.mirror_image(le), surface.mirror_image(te))]
        if abs(le[0, 1] - surface.mirror_plane_y) < 1e-9:
            return [tuple(np.vstack(pair) for pair in zip(*halves))]
        return halves
    edge_points = {s.name: pieces(s) for s in aircraft.surfaces}
    all_points = {name: np.vstack([np.vstack(piece) for piece in parts])
                  for name, parts in edge_points.items()}
    for a in aircraft.surfaces:
        for _, te in edge_points[a.name]:
            te = te[np.argsort(te[:, 1])]
            tol = 1e-9 * max(np.ptp(te[:, 1]), 1.0)
            for b in aircraft.surfaces:
                if b is a:
                    continue
                p = all_points[b.name]
                inside = (p[:, 1] > te[0, 1] + tol) & (p[:, 1] < te[-1, 1] - tol)
                behind = p[:, 0] - np.interp(p[:, 1], te[:, 1], te[:, 0])
                rise = np.abs(p[:, 2] - np.interp(p[:, 1], te[:, 1], te[:, 2]))
                if np.any(inside & (behind > tol) & (rise <= behind * math.tan(reach))):
                    return a.name, b.name
    return None
