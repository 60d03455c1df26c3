"""Self-checks of a vortex lattice's layout."""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from ...geometry.mesh import Lattice
from ..diagnostics import SolverWarning

INDUCED_SHARE = 0.25    # of a surface's largest strip load: the most the induced velocity
                        # may give a strip before it warns (a threshold chosen here: 28
                        # user-style lattices at most 0.030, the test suite's lattices 0.22;
                        # the ICE 101's elevons at -30 deg, alpha 10 deg, 0.43 / 0.18 / 0.17 at
                        # 322 / 1,190 / 2,958 vortices, CL -0.026 / -0.044 / -0.050; joints
                        # the lattice does not resolve 0.44 and 49.5)
LOAD_FLOOR = 2 * np.pi * np.radians(2.0)   # a strip's normal-force coefficient at 2 deg
                                           # (thin-airfoil lift slope 2 pi; 2 deg chosen here)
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


def induced_share_warnings(lattice: Lattice, force: np.ndarray, free: np.ndarray,
                           normal: np.ndarray, area: np.ndarray, q: float
                           ) -> tuple[float, list[SolverWarning]]:
    """(the largest share, warnings): per strip, the normal force its bound vortices owe to the
    induced velocity (``force`` less ``free``, their forces (P, 3) [N] with and without it,
    along the panels' ``normal``), as a share of the largest strip normal force of its
    surface without it, or (near zero load) of the load of its largest strip at 2 deg
    (``area`` (P,) [m^2], ``q`` [Pa], lift slope 2 pi: the ICE 101 with a 30-deg leading-edge
    flap at alpha 0, CL -0.001, has 0.45 of its largest strip load). The induced velocity at
    a lattice's bound vortices is nearly normal to the surface and turns their forces into
    induced drag; one that gives a strip a normal force of its own comes from vortex lines
    passing close by, which the lattice does not resolve: a flat, twisted wing whose winglet
    (a surface of its own, 5 sine-spaced strips) is written from its tip down has 44 % at the
    winglet's joint strip and Cm_alpha 36 % off AVL's (42 % off the converged lattice), with
    its lift within 1 % of the wake's."""
    induced = np.einsum("ij,ij->i", force - free, normal)
    alone = np.einsum("ij,ij->i", free, normal)
    worst, out, panel = 0.0, [], 0
    for surf in lattice.surfaces:
        n_strips, n_chord = surf.shape
        part = slice(panel, panel + n_strips * n_chord)
        panel += n_strips * n_chord
        floor = q * area[part].reshape(n_strips, n_chord).sum(1).max() * LOAD_FLOOR
        scale = max(np.abs(alone[part].reshape(n_strips, n_chord).sum(1)).max(), floor)
        shares = np.abs(induced[part].reshape(n_strips, n_chord).sum(1)) / scale
        k = int(np.argmax(shares))
        worst = max(worst, float(shares[k]))
        if shares[k] > INDUCED_SHARE:
            at = 0.5 * (surf.grid[k, 0] + surf.grid[k + 1, 0])
            out.append(SolverWarning(
                "induced_share",
                f"vortex lattice: strip {k + 1} of {n_strips} of '{surf.name}' (leading edge "
                f"at {np.round(at, 4).tolist()} m) takes {100 * shares[k]:.0f} % of its "
                "surface's largest strip load from the induced velocity: vortex lines pass "
                "closer to its bound vortices than the lattice resolves (at a joint of "
                "surfaces whose end sections differ, strips much narrower or wider than those "
                "beside them, or a surface in another's wake); give the joint's strips equal "
                "spacing (Sspace 0) or more strips there, and compare",
                panels=tuple(range(part.start + k * n_chord, part.start + (k + 1) * n_chord)),
                surfaces=(surf.name,)))
    return worst, out
