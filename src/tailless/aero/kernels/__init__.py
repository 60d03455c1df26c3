"""Influence kernels behind one dispatch layer.

Physics modules call the functions here; :func:`use_backend` switches between the compiled
kernels (``numba``, the default) and the plain-numpy references (``numpy``), which the tests
compare to 1e-12 relative. All functions are pure: arrays in, arrays out.
"""

from __future__ import annotations

from contextlib import contextmanager

import numpy as np

from . import compiled, reference, treecode

_BACKEND = {"name": "numba"}
CORE = 1e-10     # m: vortex-line core below which a point gets no velocity
FAR_FIELD = 6.0  # panel diameters beyond which a panel acts as a point source/doublet
STRAIGHT = 1e-12  # a line's node is a bend where its segments' sine exceeds this
TREE_FROM = 2000  # segments from which the treecode sums faster than the direct loop


@contextmanager
def use_backend(name: str):
    """Temporarily use ``numba`` or ``numpy`` kernels."""
    if name not in ("numba", "numpy"):
        raise ValueError(f"kernel backend: got {name!r}; expected 'numba' or 'numpy'")
    old = _BACKEND["name"]
    _BACKEND["name"] = name
    try:
        yield
    finally:
        _BACKEND["name"] = old


def _f(x):
    return np.ascontiguousarray(x, dtype=np.float64)


def horseshoe_normalwash(points, normals, legs, d) -> np.ndarray:
    """(M, N) normal velocity at points of unit horseshoes whose legs follow the lattice's
    chordwise lines and then d: ``legs`` = (rows (K, 3), is_te (K,), at_a (N,), at_b (N,)),
    bound from rows[at_a] to rows[at_b] (:func:`.reference.horseshoe_velocity`)."""
    if _BACKEND["name"] == "numpy":
        return np.einsum("mnk,mk->mn", _reference_horseshoes(points, legs, d), normals)
    return compiled.horseshoe_normalwash(_f(points), _f(normals), *_runs(legs), _f(d), CORE)


def horseshoe_velocity(points, legs, d, gamma) -> np.ndarray:
    """(M, 3) velocity at points of horseshoes (as :func:`horseshoe_normalwash`) with
    circulations gamma (N,)."""
    if _BACKEND["name"] == "numpy":
        return np.einsum("mnk,n->mk", _reference_horseshoes(points, legs, d), gamma)
    return compiled.horseshoe_velocity(_f(points), *_runs(legs), _f(d), _f(gamma), CORE)


def core_segments_velocity(points, a, b, gamma, core, theta: float | None = None
                           ) -> np.ndarray:
    """(M, 3) velocity at points (M, 3) of vortex segments a -> b (N, 3) with circulations
    gamma (N,), regularized by the core radius ``core`` [m] (one, or one a segment:
    :mod:`.reference`). ``theta``: sum by the treecode (:mod:`.treecode`), cells opened nearer
    than their radius / theta, where there are more than TREE_FROM segments; None: directly."""
    core = np.broadcast_to(np.asarray(core, dtype=float), (len(gamma),))
    if _BACKEND["name"] == "numpy":
        return reference.core_segments_velocity(points, a, b, gamma, core)
    a, b, gamma, core = _f(a), _f(b), _f(gamma), _f(core)
    if theta is None or len(gamma) <= TREE_FROM:
        return compiled.core_segments_velocity(_f(points), a, b, gamma, core)
    return treecode.velocity(_f(points), a, b, gamma, core, treecode.build(a, b, gamma),
                             float(theta))


def core_sources_velocity(points, centres, outflow, core) -> np.ndarray:
    """(M, 3) velocity at points (M, 3) of point sources at ``centres`` (N, 3) with outflows
    (N,) [m^3/s], regularized by the core radius ``core`` [m] (one, or one a source:
    :mod:`.reference`)."""
    core = np.broadcast_to(np.asarray(core, dtype=float), (len(outflow),))
    if _BACKEND["name"] == "numpy":
        return reference.core_sources_velocity(points, centres, outflow, core)
    return compiled.core_sources_velocity(_f(points), _f(centres), _f(outflow), _f(core))


def horseshoe_normalwash_pairs(points, normals, legs, d, right, left):
    """(M, H) twice: the normalwash at points of the horseshoes ``right`` (H,) plus and minus
    that of their mirror images ``left`` (H,) (:mod:`tailless.aero.potential.symmetry`)."""
    right, left = _ints(right), _ints(left)
    if _BACKEND["name"] == "numpy":
        wash = np.einsum("mnk,mk->mn", _reference_horseshoes(points, legs, d), normals)
        return wash[:, right] + wash[:, left], wash[:, right] - wash[:, left]
    return compiled.horseshoe_normalwash_pairs(_f(points), _f(normals), *_runs(legs), _f(d),
                                               CORE, right, left)


def horseshoe_velocity_matrix(points, legs, d) -> np.ndarray:
    """(3, M, N): the velocity components at points of unit horseshoes."""
    if _BACKEND["name"] == "numpy":
        return np.moveaxis(_reference_horseshoes(points, legs, d), 2, 0).copy()
    return compiled.horseshoe_velocity_matrix(_f(points), *_runs(legs), _f(d), CORE)


def horseshoe_velocity_pairs(points, legs, d, right, left):
    """(3, M, H) twice: the velocity at points of the horseshoes ``right`` plus and minus that
    of their mirror images ``left``."""
    right, left = _ints(right), _ints(left)
    if _BACKEND["name"] == "numpy":
        v = np.moveaxis(_reference_horseshoes(points, legs, d), 2, 0)
        return v[..., right] + v[..., left], v[..., right] - v[..., left]
    return compiled.horseshoe_velocity_pairs(_f(points), *_runs(legs), _f(d), CORE, right,
                                             left)


def _reference_horseshoes(points, legs, d) -> np.ndarray:
    """(M, N, 3): the plain-numpy velocity of unit horseshoes, every segment of every leg."""
    return reference.horseshoe_velocity(_f(points), *_legs(legs), _f(d), CORE)


def _ints(x):
    return np.ascontiguousarray(x, dtype=np.int64)


def _legs(legs):
    rows, is_te, at_a, at_b = legs
    return (_f(rows), np.ascontiguousarray(is_te, dtype=np.bool_),
            np.ascontiguousarray(at_a, dtype=np.int64),
            np.ascontiguousarray(at_b, dtype=np.int64))


def _runs(legs):
    """The compiled kernels' legs: (rows, is_te, after, order, at_a, at_b), where ``after[q]``
    is the next bend of row point q's line (or its trailing edge) and ``order`` the points
    whose tails are needed (the bound vortices' ends and the bends). A straight run of a line
    is one segment: the Biot-Savart velocity of collinear segments a-b and b-c is that of a-c,
    so a flat lattice's legs cost one segment each instead of one per chordwise node."""
    rows, is_te, at_a, at_b = _legs(legs)
    step = np.diff(rows, axis=0)
    turn = np.linalg.norm(np.cross(step[:-1], step[1:]), axis=1)
    size = np.linalg.norm(step[:-1], axis=1) * np.linalg.norm(step[1:], axis=1)
    bend = np.zeros(len(rows), dtype=bool)
    bend[1:-1] = (turn > STRAIGHT * size) & ~is_te[:-2]   # not across the end of a line
    bend |= is_te
    knots = np.flatnonzero(bend)
    after = knots[np.minimum(np.searchsorted(knots, np.arange(len(rows)), side="right"),
                             len(knots) - 1)]
    needed = bend.copy()
    needed[at_a] = needed[at_b] = True
    return rows, is_te, after, np.flatnonzero(needed), at_a, at_b


def _branch(points, corners, is_triangle, branch, centroid, diam):
    """(points, centroids, reaches) that set the far-field choice: of ``branch`` (points,
    corners) where given, else of the layout itself."""
    if branch is None:
        return _f(points), centroid, FAR_FIELD * diam
    b_points, b_corners = _f(branch[0]), _f(branch[1])
    if b_points.shape != np.shape(points) or b_corners.shape != corners.shape:
        raise ValueError("panel kernel: the branch layout must have the shape of the layout")
    b_centroid, _, _, b_diam = reference.panel_geometry(b_corners, is_triangle)
    return b_points, _f(b_centroid), _f(FAR_FIELD * b_diam)


def _panel_arrays(corners, is_triangle):
    """The compiled panel kernels' per-panel arrays: corners, triangle flags, centroids,
    normals, areas, diameters, corners projected on the mean plane, the projected edges'
    lengths (N, 4) and in-plane outward unit normals (N, 4, 3) (zero for a triangle's
    repeated corner)."""
    corners, is_triangle = _f(corners), np.ascontiguousarray(is_triangle, dtype=np.bool_)
    centroid, normal, area, diam = reference.panel_geometry(corners, is_triangle)
    offset = np.einsum("njk,nk->nj", corners - centroid[:, None], normal)
    proj = corners - offset[..., None] * normal[:, None]
    nxt = np.where(is_triangle[:, None], [1, 2, 0, 0], [1, 2, 3, 0])
    edge = np.take_along_axis(proj, nxt[:, :, None], axis=1) - proj
    length = np.linalg.norm(edge, axis=2)
    with np.errstate(invalid="ignore", divide="ignore"):
        outward = np.where(length[..., None] > 0.0,
                           np.cross(edge, normal[:, None]) / length[..., None], 0.0)
    return (corners, is_triangle, _f(centroid), _f(normal), _f(area), _f(diam), _f(proj),
            _f(length), _f(outward))


def panel_influence(points, corners, is_triangle, branch=None) -> tuple[np.ndarray, np.ndarray]:
    """(doublet, source) potential influence (M, N) of unit panels (corners (N, 4, 3), a
    triangle repeating its third corner) at points (M, 3). ``branch``: (points, corners) of a
    layout of the same shape (the same panels before a small motion) whose choice of which
    pairs are far enough for point singularities (FAR_FIELD diameters) is kept, so that the
    influence varies smoothly between the two."""
    corners, is_triangle, centroid, normal, area, diam, proj, length, outward = \
        _panel_arrays(corners, is_triangle)
    if _BACKEND["name"] == "numpy":
        return reference.influence(_f(points), corners, is_triangle, FAR_FIELD, branch)
    return compiled.panel_influence(_f(points), corners, is_triangle, centroid, normal, area,
                                    proj, length, outward,
                                    *_branch(points, corners, is_triangle, branch, centroid,
                                             diam))


def doublet_potential(points, corners, strength) -> np.ndarray:
    """(M,) the potential at points (M, 3) of quadrilateral doublet panels (corners (N, 4, 3))
    of strengths (N,): :func:`panel_influence`'s doublet part summed, without the sources."""
    plain = np.zeros(len(corners), dtype=bool)
    if _BACKEND["name"] == "numpy":
        return reference.influence(_f(points), _f(corners), plain, FAR_FIELD)[0] @ strength
    centroid, normal, area, diam = reference.panel_geometry(_f(corners), plain)
    return compiled.doublet_potential(_f(points), _f(corners), _f(strength), _f(centroid),
                                      _f(normal), _f(area), _f(FAR_FIELD * diam))


def panel_influence_pairs(points, own, corners, is_triangle, right, left, branch=None):
    """(M, H) four times: the doublet potential at points of the panels ``right`` (H,) plus
    and minus that of their mirror images ``left`` (H,), then the source potential likewise;
    a point's ``own`` pair (M,) (-1: none) has its right member's doublet potential -1/2.
    ``branch`` as :func:`panel_influence`."""
    corners, is_triangle, centroid, normal, area, diam, proj, length, outward = \
        _panel_arrays(corners, is_triangle)
    right, left, own = _ints(right), _ints(left), _ints(own)
    if _BACKEND["name"] == "numpy":
        dub, src = reference.influence(_f(points), corners, is_triangle, FAR_FIELD, branch)
        mine = np.flatnonzero(own >= 0)
        dub[mine, right[own[mine]]] = -0.5
        return (dub[:, right] + dub[:, left], dub[:, right] - dub[:, left],
                src[:, right] + src[:, left], src[:, right] - src[:, left])
    return compiled.panel_influence_pairs(_f(points), own, corners, is_triangle, centroid,
                                          normal, area, proj, length, outward,
                                          *_branch(points, corners, is_triangle, branch,
                                                   centroid, diam), right, left)


def strong_entries(matrix, threshold: float):
    """(rows, cols, values) of the entries of a dense matrix with |a_ij| >= threshold."""
    if _BACKEND["name"] == "numpy":
        return reference.strong_entries(matrix, threshold)
    return compiled.strong_entries(np.ascontiguousarray(matrix), float(threshold))
