"""The panel method's self-checks: meshes it refuses, and warnings on results it cannot trust
(a prescribed wake through a surface, overlapping components; the lift self-check is
:mod:`..potential.lift_check`)."""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from ...errors import MeshError
from ...geometry.mesh import SurfaceMesh
from ..diagnostics import SolverWarning
from .wake import Wake


def check_coincident_panels(mesh: SurfaceMesh) -> None:
    """Refuse a mesh in which panels of two components share their centroids (within 1e-9 of
    the mesh's size): the end caps of a surface standing on another's end section (a winglet
    on a wing tip at equal chordwise counts) cross along their mean lines. A doublet panel's
    potential jumps at its own centroid, and the influence matrix is singular."""
    size = np.ptp(mesh.nodes, axis=0).max()
    pairs = cKDTree(mesh.centroids).query_pairs(1e-9 * size, output_type="ndarray")
    if not len(pairs):
        return
    comp = mesh.component[pairs]
    pairs, comp = pairs[comp[:, 0] != comp[:, 1]], comp[comp[:, 0] != comp[:, 1]]
    if len(pairs):
        a, b = (mesh.component_names[k] for k in comp[0])
        raise MeshError(f"panel mesh: {len(pairs)} panel(s) of different components share "
                        f"their centroids (first between '{a}' and '{b}': a surface standing "
                        "on another's end section, their end caps crossing); the panel method "
                        "needs such a junction as one closed surface: give the second surface's "
                        "sections to the first (a surface may turn by up to 90 deg, as from a "
                        "wing to its winglet), or use the vortex lattice (fidelity 'vlm')")


def overlap_warnings(mesh: SurfaceMesh, winding: np.ndarray) -> list[SolverWarning]:
    """Warnings for components that reach into one another: panel centroids inside another
    closed component, where the unit doublets of that component's panels sum to -1 (0
    outside; ``winding`` (N, components): those sums at every centroid, the panel's own -1/2
    included). Each component's inside is held at zero perturbation potential, so overlapping
    volumes make the solution void (a fin whose root lies inside a 12 % wing raises CL by 15 %
    at beta 0)."""
    out, names = [], mesh.component_names
    for k in range(len(names)) if len(names) > 1 else ():
        mine = mesh.component == k
        inside = ~mine & (winding[:, k] < -0.5)
        for j in np.unique(mesh.component[inside]):
            panels = tuple(int(p) for p in np.flatnonzero(inside & (mesh.component == j)))
            out.append(SolverWarning(
                "overlap", f"panel method: {len(panels)} panel(s) of '{names[j]}' lie inside "
                f"'{names[k]}': overlapping components make the solution void; move the "
                "surfaces apart (or end one at the other's surface)",
                panels=panels, surfaces=(names[j], names[k])))
    return out


def wake_crossings(mesh: SurfaceMesh, wake: Wake) -> list[SolverWarning]:
    """Warnings for panels the wake's first row passes through: panels downstream of its edge,
    within its breadth, whose corners lie on both sides of its plane or whose centroid lies in
    it (a fin standing on the wake plane: its root cap lies in the sheet). The prescribed sheet
    then cuts or lines the body and the solution is void there (a fin standing on a wake along
    x: CL 0.172 against 0.2115 raised 0.01 m, CY_beta -0.54 against -0.30; a tail 0.1 m above
    the wing of tests/validation/wings.py avl_wing_and_tail, in the wing's wake along the
    freestream at 4 deg: CL_alpha 42 against 4.6 in the wing's plane, where the wake passes
    0.1 m above it)."""
    d, names = wake.direction, mesh.component_names
    corners, centroids = mesh.corners, mesh.centroids
    sheet = wake.corners(0)
    touch = 1e-9 * np.ptp(mesh.nodes, axis=0).max()   # [m]: a corner this near lies on the sheet
    found: dict[tuple[int, int], set[int]] = {}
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
                      & (along.max(axis=1) < np.linalg.norm(sheet[w, 3] - sheet[w, 0]))
                      & (cut | on_sheet)]
        source = int(mesh.component[wake.upper[w]])
        for panel in inside:
            found.setdefault((source, int(mesh.component[panel])), set()).add(int(panel))
    along = ", ".join(f"{v + 0.0:.3g}" for v in d)
    return [SolverWarning(
        "wake_crossing", f"panel method: the wake of '{names[a]}' passes through or along "
        f"{len(panels)} panel(s) of '{names[b]}' (the prescribed wake along {along}): the "
        "solution is not valid there; move the surface off the wake, which rises with alpha by "
        "tan(alpha) per unit length behind the trailing edge, or lay it along x (wake='x')",
        panels=tuple(sorted(panels)), surfaces=(names[a], names[b]))
        for (a, b), panels in found.items()]
