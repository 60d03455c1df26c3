"""Plain-numpy reference implementations of the influence kernels (slow, for tests).

Formulas (unit strengths, point P, all lengths in m):

* Straight vortex segment A -> B (Katz & Plotkin, Low-Speed Aerodynamics, 2nd ed., eq. 10.115):
  v = (r1 x r2) / (4 pi |r1 x r2|^2) * r0 . (r1/|r1| - r2/|r2|), r0 = B - A, r1 = P - A, r2 = P - B,
  written where r1 . r2 >= 0 (P off the segment's ends, near its line's extensions) in the
  equal form v = (r1 x r2) (|r1| + |r2|) / (4 pi |r1| |r2| (|r1| |r2| + r1 . r2)), whose terms do
  not cancel there (the first loses all its digits at a point 1e-8 m off the extension of a
  neighbouring strip's bound vortex, where a deflected lattice's force points lie).
* Regularized segment (a free wake's; van Garrel, ECN-C--03-079, 2003): v = (r1 x r2) (|r1| +
  |r2|) / (4 pi (|r1| |r2| (|r1| |r2| + r1 . r2) + (rc |r0|)^2)), rc the core radius [m]: the
  straight segment's far from it, going smoothly to zero on its line (h / (2 pi (h^2 + 2 rc^2))
  at a distance h from the middle of a long one).
* Semi-infinite segment from A along unit d: v = (d x r1) / (4 pi |r1| (|r1| - d . r1)),
  |r1| - d . r1 taken as h^2 / (|r1| + d . r1) downstream (d . r1 > 0), h = |d x r1| the distance
  from the line: the same cancellation avoided.
* Horseshoe: bound A -> B plus legs that follow the lattice's node rows from B aft to the
  trailing edge and on to infinity along d, and from infinity to A likewise.
* Doublet sheet (normal n, unit strength): potential = Omega / (4 pi), Omega the solid angle of
  the panel's edge loop seen from P, positive on the +n side (van Oosterom & Strackee, IEEE
  Trans. Biomed. Eng. 30, 1983, per triangle). Jump across the sheet: +1.
* Source sheet (unit strength): potential = -(1/4 pi) int dA / R, for the panel projected on its
  mean plane: int dA/R = sum_edges d_k ln((r_a + r_b + l_k)/(r_a + r_b - l_k)) - z Omega_p
  (Hess & Smith 1967; Newman, J. Ship Res. 30, 1986), d_k the in-plane distance of P's projection
  to edge k (positive inside), z the height of P over the plane, Omega_p the signed solid angle of
  the projected panel.
* Regularized point source of outflow q: v = q r / (4 pi (|r|^2 + rc^2)^(3/2)), r = P - C
  (a source panel's far field, of outflow sigma A, smoothed within rc of its centre).
* Far field (|P - centroid| > far x diameter): point source -A / (4 pi R), point doublet
  A n . (P - c) / (4 pi R^3).
Points closer than ``core`` to a vortex line get no velocity from it.
"""

from __future__ import annotations

import numpy as np

FOUR_PI = 4.0 * np.pi


def segment_velocity(p, a, b, core=1e-10):
    """(M, N, 3) velocity at points p (M, 3) of unit vortex segments a -> b (N, 3)."""
    r1 = p[:, None, :] - a[None]
    r2 = p[:, None, :] - b[None]
    r0 = b - a
    cross = np.cross(r1, r2)
    c2 = np.einsum("mnk,mnk->mn", cross, cross)
    n1, n2 = np.linalg.norm(r1, axis=-1), np.linalg.norm(r2, axis=-1)
    scale2 = np.einsum("nk,nk->n", r0, r0)[None] * core**2
    ok = (c2 > scale2) & (n1 > core) & (n2 > core)
    dot = np.einsum("mnk,mnk->mn", r1, r2)
    with np.errstate(invalid="ignore", divide="ignore"):
        beside = np.einsum("nk,mnk->mn", r0, r1 / n1[..., None] - r2 / n2[..., None]) / (
            FOUR_PI * c2)
        off_ends = (n1 + n2) / (FOUR_PI * n1 * n2 * (n1 * n2 + dot))
    k = np.where(dot >= 0.0, off_ends, beside)
    return np.where(ok[..., None], cross * k[..., None], 0.0)


def core_segments_velocity(p, a, b, gamma, core):
    """(M, 3) velocity at points p (M, 3) of vortex segments a -> b (N, 3) with circulations
    gamma (N,), regularized with the core radii ``core`` (N,) [m] (module docstring)."""
    r1 = p[:, None, :] - a[None]
    r2 = p[:, None, :] - b[None]
    l0 = np.einsum("nk,nk->n", b - a, b - a)
    n1, n2 = np.linalg.norm(r1, axis=-1), np.linalg.norm(r2, axis=-1)
    dot = np.einsum("mnk,mnk->mn", r1, r2)
    with np.errstate(invalid="ignore", divide="ignore"):
        k = (n1 + n2) / (FOUR_PI * (n1 * n2 * (n1 * n2 + dot) + (core**2 * l0)[None]))
    k = np.where(np.isfinite(k), k, 0.0)
    return np.einsum("mnk,mn,n->mk", np.cross(r1, r2), k, gamma)


def core_sources_velocity(p, c, q, core):
    """(M, 3) velocity at points p (M, 3) of point sources at c (N, 3) with outflows q (N,)
    [m^3/s], regularized with the core radii ``core`` (N,) [m] (module docstring)."""
    r = p[:, None, :] - c[None]
    k = q[None] / (FOUR_PI * (np.einsum("mnk,mnk->mn", r, r) + (core**2)[None]) ** 1.5)
    return np.einsum("mnk,mn->mk", r, k)


def semi_infinite_velocity(p, a, d, core=1e-10):
    """(M, N, 3) velocity of unit semi-infinite vortices from a (N, 3) along unit d (3,)."""
    r1 = p[:, None, :] - a[None]
    n1 = np.linalg.norm(r1, axis=-1)
    along = r1 @ d
    cross = np.cross(d, r1)
    h2 = np.einsum("mnk,mnk->mn", cross, cross)
    ok = (h2 > core**2) & (n1 > core)
    with np.errstate(invalid="ignore", divide="ignore"):
        gap = np.where(along > 0.0, h2 / (n1 + along), n1 - along)
        k = 1.0 / (FOUR_PI * n1 * gap)
    return np.where(ok[..., None], cross * k[..., None], 0.0)


def tails(p, rows, is_te, d, core=1e-10):
    """(M, K, 3) velocity of each row point's tail: the segments from it along its row to the
    trailing edge, then the semi-infinite line along d."""
    out = np.empty((len(p), len(rows), 3))
    for q in range(len(rows) - 1, -1, -1):
        if is_te[q]:
            out[:, q] = semi_infinite_velocity(p, rows[q:q + 1], d, core)[:, 0]
        else:
            out[:, q] = (segment_velocity(p, rows[q:q + 1], rows[q + 1:q + 2], core)[:, 0]
                         + out[:, q + 1])
    return out


def horseshoe_velocity(p, rows, is_te, at_a, at_b, d, core=1e-10):
    """(M, N, 3) velocity of unit horseshoes whose legs follow the lattice: bound from row point
    ``at_a`` to row point ``at_b``, each leg the tail of its end (in from infinity to a, out
    from b). ``rows`` (K, 3): the points of the lattice's chordwise lines, each line from the
    leading to the trailing edge, ``is_te`` marking each line's last."""
    tail = tails(p, rows, is_te, d, core)
    return segment_velocity(p, rows[at_a], rows[at_b], core) + tail[:, at_b] - tail[:, at_a]


def _triangle_solid_angle(p, c1, c2, c3):
    r1, r2, r3 = c1 - p, c2 - p, c3 - p
    n1, n2, n3 = (np.linalg.norm(r, axis=-1) for r in (r1, r2, r3))
    num = np.einsum("...k,...k->...", r1, np.cross(r2, r3))
    den = (n1 * n2 * n3 + np.einsum("...k,...k->...", r1, r2) * n3
           + np.einsum("...k,...k->...", r1, r3) * n2 + np.einsum("...k,...k->...", r2, r3) * n1)
    return -2.0 * np.arctan2(num, den)


def panel_geometry(corners, is_triangle):
    """Centroid, unit normal, area and diameter of each panel (N, 4, 3); a triangle repeats its
    third corner."""
    c = corners
    va = 0.5 * np.cross(c[:, 2] - c[:, 0], c[:, 3] - c[:, 1])
    area = np.linalg.norm(va, axis=1)
    normal = va / area[:, None]
    k = np.where(is_triangle, 3.0, 4.0)[:, None]
    centroid = (c[:, 0] + c[:, 1] + c[:, 2] + np.where(is_triangle[:, None], 0.0, c[:, 3])) / k
    diam = np.max(np.linalg.norm(c - centroid[:, None], axis=2), axis=1) * 2.0
    return centroid, normal, area, diam


def influence(points, corners, is_triangle, far=6.0, branch=None):
    """Doublet (M, N) and source (M, N) potential influence of unit-strength panels at points;
    a point beyond ``far`` diameters of a panel sees it as a point doublet and source, the
    distances measured in ``branch`` (points, corners: a layout of the same shape) where
    given."""
    centroid, normal, area, diam = panel_geometry(corners, is_triangle)
    b_points, b_centroid, b_diam = points, centroid, diam
    if branch is not None:
        b_points = branch[0]
        b_centroid, _, _, b_diam = panel_geometry(branch[1], is_triangle)
    m, n = len(points), len(corners)
    dub = np.zeros((m, n))
    src = np.zeros((m, n))
    for j in range(n):
        c = corners[j]
        rel = points - centroid[j]
        dist = np.linalg.norm(rel, axis=1)
        farfield = np.linalg.norm(b_points - b_centroid[j], axis=1) > far * b_diam[j]
        near = ~farfield
        dub[farfield, j] = area[j] * (rel[farfield] @ normal[j]) / (FOUR_PI * dist[farfield]**3)
        src[farfield, j] = -area[j] / (FOUR_PI * dist[farfield])
        if not near.any():
            continue
        p = points[near]
        omega = _triangle_solid_angle(p, c[0], c[1], c[2])
        if not is_triangle[j]:
            omega = omega + _triangle_solid_angle(p, c[0], c[2], c[3])
        dub[near, j] = omega / FOUR_PI
        # source: the panel projected on its mean plane
        nv = normal[j]
        proj = c - np.outer((c - centroid[j]) @ nv, nv)
        k_corners = 3 if is_triangle[j] else 4
        z = (p - centroid[j]) @ nv
        pp = p - np.outer(z, nv)
        omega_p = _triangle_solid_angle(p, proj[0], proj[1], proj[2])
        if k_corners == 4:
            omega_p = omega_p + _triangle_solid_angle(p, proj[0], proj[2], proj[3])
        total = -z * omega_p
        for e in range(k_corners):
            a, b = proj[e], proj[(e + 1) % k_corners]
            edge = b - a
            length = np.linalg.norm(edge)
            if length == 0.0:
                continue
            outward = np.cross(edge, nv) / length
            d = (a - pp) @ outward
            ra, rb = np.linalg.norm(p - a, axis=1), np.linalg.norm(p - b, axis=1)
            s = ra + rb
            with np.errstate(divide="ignore", invalid="ignore"):
                log = np.where(s - length > 1e-14 * length,
                               np.log((s + length) / (s - length)), 0.0)
            total = total + d * log
        src[near, j] = -total / FOUR_PI
    return dub, src


def strong_entries(matrix, threshold):
    """(rows, cols, values) of the entries with |a_ij| >= threshold, row by row."""
    rows, cols = np.nonzero(np.abs(matrix) >= threshold)
    return rows, cols, matrix[rows, cols]
