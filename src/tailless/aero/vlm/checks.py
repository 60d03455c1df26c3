"""Self-checks of a vortex lattice's layout."""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from ...geometry.mesh import Lattice
from ..diagnostics import SolverWarning

WAKE_PLANE_GAP = 0.25   # strip widths: a trailing leg nearer a control point than this warns
                        # (a threshold chosen here: 0.05 m off the tail case of
                        # wake_plane_warnings, 0.35 widths, leaves Cm_alpha within 1.3 %)


def wake_plane_warnings(lattice: Lattice, control, edge_a, edge_b, rows, is_te
                        ) -> list[SolverWarning]:
    """Warnings for control points (P, 3) in another surface's wake plane: a trailing leg, from a
    trailing-edge node of :func:`~.horseshoes.vortex_rows` along +x, passing downstream of its
    start within WAKE_PLANE_GAP of the width of the point's strip (between its edge points
    ``edge_a``, ``edge_b`` (P, 3)). There the induced velocity is near singular and the forces
    depend on where the strips happen to fall: a tail in its wing's wake plane (the wing of
    tests/validation/wings.py avl_swept, span 4 m; tail span 1.6 m, chord 0.5 to 0.35 m, 1.5 m
    behind it) gives Cm_alpha -2.594 / -2.266 / -2.469 / -2.516 / -1.382 with 7 / 9 / 10 / 13 /
    20 tail strips a side; 0.05 m off the plane -2.575 to -2.597, 0.1 m off -2.609 to
    -2.612."""
    names = [surf.name for surf in lattice.surfaces]
    panel_surface = np.repeat(np.arange(len(names)),
                              [surf.shape[0] * surf.shape[1] for surf in lattice.surfaces])
    row_surface = np.repeat(np.arange(len(names)),
                            [surf.grid.shape[0] * (2 * surf.shape[1] + 1)
                             for surf in lattice.surfaces])[is_te]
    ends = rows[is_te]
    width = np.linalg.norm((edge_b - edge_a)[:, 1:], axis=1)
    near = cKDTree(ends[:, 1:]).query_ball_point(control[:, 1:], WAKE_PLANE_GAP * width)
    found: dict[tuple[int, int], list] = {}
    for p, legs in enumerate(near):
        for k in legs:
            if control[p, 0] > ends[k, 0]:
                gap = float(np.linalg.norm(control[p, 1:] - ends[k, 1:]))
                found.setdefault((panel_surface[p], row_surface[k]), []).append(
                    (gap, width[p], p))
    out = []
    for (point_surface, leg_surface), hits in found.items():
        gap, strip, _ = min(hits)
        panels = tuple(sorted({int(p) for _, _, p in hits}))
        out.append(SolverWarning(
            "wake_plane",
            f"vortex lattice: {len(panels)} control point(s) of '{names[point_surface]}' lie "
            f"in the wake of '{names[leg_surface]}', within {WAKE_PLANE_GAP:g} strip widths of "
            f"its trailing legs (nearest {gap:.3g} m in a strip {strip:.3g} m wide): the "
            "forces there are unreliable; move the surface off that wake plane (a tenth of "
            "its chord) or lay its strip edges on the legs",
            panels=panels, surfaces=(names[point_surface], names[leg_surface])))
    return out
