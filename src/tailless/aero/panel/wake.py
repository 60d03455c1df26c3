"""Steady prescribed wake: one flat doublet panel per trailing (wake-shedding) edge.

Each wake panel runs from its mesh edge a distance ``length`` along the wake direction: the
condition's freestream (the solver's default, :mod:`tailless.aero.solve`) or the geometry +x
axis (this function's default, the linear-theory and AVL choice that keeps the influence
matrix independent of the flow angles). Its normal points to the side of the edge's upper panel, so
its doublet strength is mu_upper - mu_lower (the Kutta condition), and its upstream edge then
carries a bound vorticity along n x (wake direction) of that strength.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...geometry.aircraft import Aircraft
from ...geometry.mesh import SurfaceMesh


@dataclass(frozen=True)
class Wake:
    """Wake panels: corners (W, 4, 3) [m], the upper and lower body panel of each (W,), the
    trailing-edge end points oriented along n x d (W, 2, 3), the wake direction d (3,) and the
    chord [m] of the strip each panel leaves (W,)."""

    corners: np.ndarray
    upper: np.ndarray
    lower: np.ndarray
    edge: np.ndarray
    direction: np.ndarray
    chord: np.ndarray

    def __len__(self) -> int:
        return len(self.upper)


def prescribed_wake(mesh: SurfaceMesh, length: float, direction=(1.0, 0.0, 0.0)) -> Wake:
    """Flat wake panels of ``length`` [m] from every wake edge of ``mesh`` along ``direction``."""
    d = np.asarray(direction, dtype=float)
    d = d / np.linalg.norm(d)
    edges = mesh.wake_edges
    a, b = mesh.nodes[edges.nodes[:, 0]], mesh.nodes[edges.nodes[:, 1]]
    target = mesh.normals[edges.upper] - mesh.normals[edges.lower]
    # orient each edge a -> b along n x d, then corners (a, b, b + L d, a + L d) have normal n
    spin = np.einsum("ij,ij->i", np.cross(target, d), b - a)
    swap = spin < 0
    a2, b2 = np.where(swap[:, None], b, a), np.where(swap[:, None], a, b)
    corners = np.stack([b2, a2, a2 + length * d, b2 + length * d], axis=1)
    return Wake(corners, edges.upper.copy(), edges.lower.copy(), np.stack([a2, b2], axis=1), d,
                edges.chord.copy())


def wake_crossings(mesh: SurfaceMesh, wake: Wake) -> list[str]:
    """Warnings for panels a wake panel passes through: panels downstream of its edge, within its
    breadth, whose corners lie on both sides of its plane or whose centroid lies in it (a fin
    standing on the wake plane: its root cap lies in the sheet). The prescribed sheet then cuts
    or lines the body and the solution is void there (a fin standing on a wake along x: CL 0.172
    against 0.2115 raised 0.01 m, CY_beta -0.54 against -0.30; a tail 0.1 m above the wing of
    tests/validation/wings.py avl_wing_and_tail, in the wing's wake along the freestream at 4
    deg: CL_alpha 42 against 4.6 in the wing's plane, where the wake passes 0.1 m above it)."""
    d, names = wake.direction, mesh.component_names
    corners, centroids = mesh.corners, mesh.centroids
    touch = 1e-9 * np.ptp(mesh.nodes, axis=0).max()   # [m]: a corner this near lies on the sheet
    found: dict[tuple[int, int], int] = {}
    for w in range(len(wake)):
        start, end = wake.edge[w]
        breadth = (end - start) - np.dot(end - start, d) * d
        across = (centroids - start) @ breadth / np.dot(breadth, breadth)
        near = np.flatnonzero((across > 0.0) & (across < 1.0))   # within the panel's breadth
        normal = np.cross(breadth, d)
        normal /= np.linalg.norm(normal)
        rel = corners[near] - start
        along, height = rel @ d, rel @ normal
        cut = (height.min(axis=1) < -touch) & (height.max(axis=1) > touch)
        on_sheet = np.abs((centroids[near] - start) @ normal) <= touch
        inside = near[(along.min(axis=1) > max(0.0, np.dot(end - start, d)))
                      & (along.max(axis=1) < np.linalg.norm(wake.corners[w, 3]
                                                            - wake.corners[w, 0]))
                      & (cut | on_sheet)]
        source = int(mesh.component[wake.upper[w]])
        for target in mesh.component[inside]:
            found[(source, int(target))] = found.get((source, int(target)), 0) + 1
    along = ", ".join(f"{v + 0.0:.3g}" for v in d)
    return [f"panel method: the wake of '{names[a]}' passes through or along {n} panel(s) of "
            f"'{names[b]}' (the prescribed wake along {along}): the "
            "solution is not valid there; move the surface off the wake, which rises with "
            "alpha by tan(alpha) per unit length behind the trailing edge, or lay it along x "
            "(wake='x')"
            for (a, b), n in found.items()]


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
