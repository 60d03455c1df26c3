"""numba-compiled, parallel influence kernels; the same formulas as :mod:`.reference`
(documented there), written as loops. Compiled on first use and cached on disk."""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

FOUR_PI = 4.0 * math.pi
_OPTS = dict(cache=True, fastmath=False, nogil=True)


@njit(inline="always", **_OPTS)
def _segment(rel, a, b, core):
    """Velocity of a unit vortex segment from row point a to b, at the point whose offsets
    from the row points (point minus row point) and their lengths are ``rel`` (K, 4)."""
    r1x, r1y, r1z, n1 = rel[a, 0], rel[a, 1], rel[a, 2], rel[a, 3]
    r2x, r2y, r2z, n2 = rel[b, 0], rel[b, 1], rel[b, 2], rel[b, 3]
    cx = r1y * r2z - r1z * r2y
    cy = r1z * r2x - r1x * r2z
    cz = r1x * r2y - r1y * r2x
    c2 = cx * cx + cy * cy + cz * cz
    r0x, r0y, r0z = r1x - r2x, r1y - r2y, r1z - r2z
    if c2 <= (r0x * r0x + r0y * r0y + r0z * r0z) * core * core or n1 <= core or n2 <= core:
        return 0.0, 0.0, 0.0
    dot = r1x * r2x + r1y * r2y + r1z * r2z
    if dot >= 0.0:   # off the ends: the form without cancellation (:mod:`.reference`)
        k = (n1 + n2) / (FOUR_PI * n1 * n2 * (n1 * n2 + dot))
    else:
        k = (r0x * (r1x / n1 - r2x / n2) + r0y * (r1y / n1 - r2y / n2)
             + r0z * (r1z / n1 - r2z / n2)) / (FOUR_PI * c2)
    return cx * k, cy * k, cz * k


@njit(inline="always", **_OPTS)
def _semi_infinite(rel, a, dx, dy, dz, core):
    """Velocity of a unit semi-infinite vortex from row point a along (dx, dy, dz)."""
    r1x, r1y, r1z, n1 = rel[a, 0], rel[a, 1], rel[a, 2], rel[a, 3]
    along = r1x * dx + r1y * dy + r1z * dz
    cx, cy, cz = dy * r1z - dz * r1y, dz * r1x - dx * r1z, dx * r1y - dy * r1x
    h2 = cx * cx + cy * cy + cz * cz
    if h2 <= core * core or n1 <= core:
        return 0.0, 0.0, 0.0
    gap = h2 / (n1 + along) if along > 0.0 else n1 - along
    k = 1.0 / (FOUR_PI * n1 * gap)
    return cx * k, cy * k, cz * k


@njit(inline="always", **_OPTS)
def _seen_from(points, i, rows, is_te, after, order, d, core):
    """The row points seen from points[i]: (K, 4) offsets (point minus row point) and their
    lengths, and (K, 3) the velocity of each row point's tail (the segments along its row to
    the trailing edge, then the semi-infinite line along d), both for the points ``order``
    only (ascending), each tail one straight segment to the next bend ``after[q]``."""
    px, py, pz = points[i, 0], points[i, 1], points[i, 2]
    k = rows.shape[0]
    rel = np.empty((k, 4))
    for q in order:
        x, y, z = px - rows[q, 0], py - rows[q, 1], pz - rows[q, 2]
        rel[q, 0], rel[q, 1], rel[q, 2] = x, y, z
        rel[q, 3] = math.sqrt(x * x + y * y + z * z)
    tail = np.empty((k, 3))
    for t in range(order.shape[0] - 1, -1, -1):
        q = order[t]
        if is_te[q]:
            u, v, w = _semi_infinite(rel, q, d[0], d[1], d[2], core)
            tail[q, 0], tail[q, 1], tail[q, 2] = u, v, w
        else:
            e = after[q]
            u, v, w = _segment(rel, q, e, core)
            tail[q, 0] = u + tail[e, 0]
            tail[q, 1] = v + tail[e, 1]
            tail[q, 2] = w + tail[e, 2]
    return rel, tail


@njit(inline="always", **_OPTS)
def _horseshoe(rel, tail, qa, qb, core):
    """Unit horseshoe: in along the tail of row point qa, bound qa -> qb, out along qb's."""
    u, v, w = _segment(rel, qa, qb, core)
    return (u + tail[qb, 0] - tail[qa, 0], v + tail[qb, 1] - tail[qa, 1],
            w + tail[qb, 2] - tail[qa, 2])


@njit(parallel=True, **_OPTS)
def horseshoe_normalwash(points, normals, rows, is_te, after, order, at_a, at_b, d, core):
    """(M, N): normal velocity at points (along normals) of unit horseshoes (:mod:`.reference`)."""
    m, n = points.shape[0], at_a.shape[0]
    out = np.empty((m, n))
    for i in prange(m):
        nx, ny, nz = normals[i, 0], normals[i, 1], normals[i, 2]
        rel, tail = _seen_from(points, i, rows, is_te, after, order, d, core)
        for j in range(n):
            u, v, w = _horseshoe(rel, tail, at_a[j], at_b[j], core)
            out[i, j] = u * nx + v * ny + w * nz
    return out


@njit(parallel=True, **_OPTS)
def horseshoe_normalwash_pairs(points, normals, rows, is_te, after, order, at_a, at_b, d, core,
                               right, left):
    """(M, H) twice: the normalwash at points of horseshoe right[k] plus and minus that of its
    mirror image left[k]."""
    m, h = points.shape[0], right.shape[0]
    even = np.empty((m, h))
    odd = np.empty((m, h))
    for i in prange(m):
        nx, ny, nz = normals[i, 0], normals[i, 1], normals[i, 2]
        rel, tail = _seen_from(points, i, rows, is_te, after, order, d, core)
        for k in range(h):
            u, v, w = _horseshoe(rel, tail, at_a[right[k]], at_b[right[k]], core)
            wr = u * nx + v * ny + w * nz
            u, v, w = _horseshoe(rel, tail, at_a[left[k]], at_b[left[k]], core)
            wl = u * nx + v * ny + w * nz
            even[i, k], odd[i, k] = wr + wl, wr - wl
    return even, odd


@njit(parallel=True, **_OPTS)
def horseshoe_velocity_matrix(points, rows, is_te, after, order, at_a, at_b, d, core):
    """(3, M, N): the velocity components at points of unit horseshoes."""
    m, n = points.shape[0], at_a.shape[0]
    out = np.empty((3, m, n))
    for i in prange(m):
        rel, tail = _seen_from(points, i, rows, is_te, after, order, d, core)
        for j in range(n):
            u, v, w = _horseshoe(rel, tail, at_a[j], at_b[j], core)
            out[0, i, j], out[1, i, j], out[2, i, j] = u, v, w
    return out


@njit(parallel=True, **_OPTS)
def horseshoe_velocity_pairs(points, rows, is_te, after, order, at_a, at_b, d, core, right,
                             left):
    """(3, M, H) twice: the velocity at points of horseshoe right[k] plus and minus that of its
    mirror image left[k]."""
    m, h = points.shape[0], right.shape[0]
    even = np.empty((3, m, h))
    odd = np.empty((3, m, h))
    for i in prange(m):
        rel, tail = _seen_from(points, i, rows, is_te, after, order, d, core)
        for k in range(h):
            ur, vr, wr = _horseshoe(rel, tail, at_a[right[k]], at_b[right[k]],
                                    core)
            ul, vl, wl = _horseshoe(rel, tail, at_a[left[k]], at_b[left[k]], core)
            even[0, i, k], even[1, i, k], even[2, i, k] = ur + ul, vr + vl, wr + wl
            odd[0, i, k], odd[1, i, k], odd[2, i, k] = ur - ul, vr - vl, wr - wl
    return even, odd


@njit(inline="always", **_OPTS)
def core_segment(px, py, pz, a, b, j, gamma, core):
    """Velocity at the point (px, py, pz) of regularized vortex segment j, a[j] -> b[j],
    circulation gamma[j], core radius core[j] [m] (:mod:`.reference`); zero on its line."""
    r1x, r1y, r1z = px - a[j, 0], py - a[j, 1], pz - a[j, 2]
    r2x, r2y, r2z = px - b[j, 0], py - b[j, 1], pz - b[j, 2]
    n1 = math.sqrt(r1x * r1x + r1y * r1y + r1z * r1z)
    n2 = math.sqrt(r2x * r2x + r2y * r2y + r2z * r2z)
    r0x, r0y, r0z = r1x - r2x, r1y - r2y, r1z - r2z
    den = (n1 * n2 * (n1 * n2 + r1x * r2x + r1y * r2y + r1z * r2z)
           + core[j] * core[j] * (r0x * r0x + r0y * r0y + r0z * r0z))
    if den <= 0.0:
        return 0.0, 0.0, 0.0
    k = gamma[j] * (n1 + n2) / (FOUR_PI * den)
    return (r1y * r2z - r1z * r2y) * k, (r1z * r2x - r1x * r2z) * k, \
        (r1x * r2y - r1y * r2x) * k


@njit(parallel=True, **_OPTS)
def core_segments_velocity(points, a, b, gamma, core):
    """(M, 3): velocity at points of regularized vortex segments a -> b (N, 3) with
    circulations gamma (N,), core radii ``core`` (N,) [m]."""
    m, n = points.shape[0], a.shape[0]
    out = np.zeros((m, 3))
    for i in prange(m):
        px, py, pz = points[i, 0], points[i, 1], points[i, 2]
        su = sv = sw = 0.0
        for j in range(n):
            u, v, w = core_segment(px, py, pz, a, b, j, gamma, core)
            su += u
            sv += v
            sw += w
        out[i, 0], out[i, 1], out[i, 2] = su, sv, sw
    return out


@njit(parallel=True, **_OPTS)
def core_sources_velocity(points, c, q, core):
    """(M, 3): velocity at points of regularized point sources at c (N, 3) with outflows q
    (N,), core radii ``core`` (N,) [m] (:mod:`.reference`)."""
    m, n = points.shape[0], c.shape[0]
    out = np.zeros((m, 3))
    for i in prange(m):
        px, py, pz = points[i, 0], points[i, 1], points[i, 2]
        su = sv = sw = 0.0
        for j in range(n):
            rx, ry, rz = px - c[j, 0], py - c[j, 1], pz - c[j, 2]
            r2 = rx * rx + ry * ry + rz * rz + core[j] * core[j]
            k = q[j] / (FOUR_PI * r2 * math.sqrt(r2))
            su += rx * k
            sv += ry * k
            sw += rz * k
        out[i, 0], out[i, 1], out[i, 2] = su, sv, sw
    return out


@njit(parallel=True, **_OPTS)
def horseshoe_velocity(points, rows, is_te, after, order, at_a, at_b, d, gamma, core):
    """(M, 3): velocity at points of horseshoes with circulations gamma (N,)."""
    m, n = points.shape[0], at_a.shape[0]
    out = np.zeros((m, 3))
    for i in prange(m):
        rel, tail = _seen_from(points, i, rows, is_te, after, order, d, core)
        su = sv = sw = 0.0
        for j in range(n):
            u, v, w = _horseshoe(rel, tail, at_a[j], at_b[j], core)
            su += gamma[j] * u
            sv += gamma[j] * v
            sw += gamma[j] * w
        out[i, 0], out[i, 1], out[i, 2] = su, sv, sw
    return out


@njit(inline="always", **_OPTS)
def _tri_solid_angle(r, n, a, b, c):
    """Solid angle of the triangle of points a, b, c, given as rows of r (K, 3) (corner minus
    point) with their lengths n (K,) (van Oosterom & Strackee)."""
    num = (r[a, 0] * (r[b, 1] * r[c, 2] - r[b, 2] * r[c, 1])
           + r[a, 1] * (r[b, 2] * r[c, 0] - r[b, 0] * r[c, 2])
           + r[a, 2] * (r[b, 0] * r[c, 1] - r[b, 1] * r[c, 0]))
    ab = r[a, 0] * r[b, 0] + r[a, 1] * r[b, 1] + r[a, 2] * r[b, 2]
    ac = r[a, 0] * r[c, 0] + r[a, 1] * r[c, 1] + r[a, 2] * r[c, 2]
    bc = r[b, 0] * r[c, 0] + r[b, 1] * r[c, 1] + r[b, 2] * r[c, 2]
    den = n[a] * n[b] * n[c] + ab * n[c] + ac * n[b] + bc * n[a]
    return -2.0 * math.atan2(num, den)


@njit(inline="always", **_OPTS)
def _is_far(i, j, branch_points, branch_centroid, branch_reach):
    """Whether point i takes panel j as a point singularity: beyond its reach (far x its
    diameter) in the layout that sets the branch."""
    rx = branch_points[i, 0] - branch_centroid[j, 0]
    ry = branch_points[i, 1] - branch_centroid[j, 1]
    rz = branch_points[i, 2] - branch_centroid[j, 2]
    return rx * rx + ry * ry + rz * rz > branch_reach[j] * branch_reach[j]


@njit(inline="always", **_OPTS)
def _panel_potentials(px, py, pz, j, corners, is_triangle, centroid, normal, area, proj,
                      edge_length, outward, far_field, rc, nc, rq, nq):
    """(doublet, source) potential at (px, py, pz) of unit panel j, as a point doublet and
    source where ``far_field``; rc, nc, rq, nq (4, 3), (4,): work space for the corners' and
    projected corners' offsets from the point and their lengths."""
    rx, ry, rz = px - centroid[j, 0], py - centroid[j, 1], pz - centroid[j, 2]
    nx, ny, nz = normal[j, 0], normal[j, 1], normal[j, 2]
    z = rx * nx + ry * ny + rz * nz
    if far_field:
        dist = math.sqrt(rx * rx + ry * ry + rz * rz)
        return area[j] * z / (FOUR_PI * dist * dist * dist), -area[j] / (FOUR_PI * dist)
    tri = is_triangle[j]
    k = 3 if tri else 4
    for e in range(k):
        ax, ay, az = corners[j, e, 0] - px, corners[j, e, 1] - py, corners[j, e, 2] - pz
        bx, by, bz = proj[j, e, 0] - px, proj[j, e, 1] - py, proj[j, e, 2] - pz
        rc[e, 0], rc[e, 1], rc[e, 2] = ax, ay, az
        rq[e, 0], rq[e, 1], rq[e, 2] = bx, by, bz
        nc[e] = math.sqrt(ax * ax + ay * ay + az * az)
        nq[e] = math.sqrt(bx * bx + by * by + bz * bz)
    omega = _tri_solid_angle(rc, nc, 0, 1, 2)
    omega_p = _tri_solid_angle(rq, nq, 0, 1, 2)
    if not tri:
        omega += _tri_solid_angle(rc, nc, 0, 2, 3)
        omega_p += _tri_solid_angle(rq, nq, 0, 2, 3)
    total = -z * omega_p
    for e in range(k):
        length = edge_length[j, e]
        if length == 0.0:
            continue
        f = (e + 1) % k
        d = rq[e, 0] * outward[j, e, 0] + rq[e, 1] * outward[j, e, 1] + rq[e, 2] * outward[j, e, 2]
        s = nq[e] + nq[f]
        if s - length > 1e-14 * length:
            total += d * math.log((s + length) / (s - length))
    return omega / FOUR_PI, -total / FOUR_PI


@njit(parallel=True, **_OPTS)
def panel_influence(points, corners, is_triangle, centroid, normal, area, proj, edge_length,
                    outward, branch_points, branch_centroid, branch_reach):
    """Doublet and source potential (M, N) of unit panels at points (see reference.influence);
    ``proj`` (N, 4, 3): corners projected on each panel's mean plane, ``edge_length`` (N, 4)
    and ``outward`` (N, 4, 3) its edges' lengths and in-plane outward unit normals; the
    far-field choice from ``branch_points`` (M, 3), ``branch_centroid`` (N, 3),
    ``branch_reach`` (N,)."""
    m, n = points.shape[0], corners.shape[0]
    dub = np.empty((m, n))
    src = np.empty((m, n))
    for i in prange(m):
        px, py, pz = points[i, 0], points[i, 1], points[i, 2]
        rc, rq, nc, nq = np.empty((4, 3)), np.empty((4, 3)), np.empty(4), np.empty(4)
        for j in range(n):
            far_field = _is_far(i, j, branch_points, branch_centroid, branch_reach)
            dub[i, j], src[i, j] = _panel_potentials(px, py, pz, j, corners, is_triangle,
                                                     centroid, normal, area, proj, edge_length,
                                                     outward, far_field, rc, nc, rq, nq)
    return dub, src


@njit(parallel=True, **_OPTS)
def doublet_potential(points, corners, strength, centroid, normal, area, reach):
    """(M,): the potential at points of quadrilateral doublet panels (N, 4, 3) of strengths
    (N,), each a point doublet beyond its ``reach`` (N,) [m] (see reference.influence)."""
    m, n = points.shape[0], corners.shape[0]
    out = np.zeros(m)
    for i in prange(m):
        px, py, pz = points[i, 0], points[i, 1], points[i, 2]
        rc, nc = np.empty((4, 3)), np.empty(4)
        total = 0.0
        for j in range(n):
            rx, ry, rz = px - centroid[j, 0], py - centroid[j, 1], pz - centroid[j, 2]
            d2 = rx * rx + ry * ry + rz * rz
            if d2 > reach[j] * reach[j]:
                z = rx * normal[j, 0] + ry * normal[j, 1] + rz * normal[j, 2]
                total += strength[j] * area[j] * z / (FOUR_PI * d2 * math.sqrt(d2))
                continue
            for e in range(4):
                ax, ay, az = corners[j, e, 0] - px, corners[j, e, 1] - py, corners[j, e, 2] - pz
                rc[e, 0], rc[e, 1], rc[e, 2] = ax, ay, az
                nc[e] = math.sqrt(ax * ax + ay * ay + az * az)
            omega = _tri_solid_angle(rc, nc, 0, 1, 2) + _tri_solid_angle(rc, nc, 0, 2, 3)
            total += strength[j] * omega / FOUR_PI
        out[i] = total
    return out


@njit(parallel=True, **_OPTS)
def panel_influence_pairs(points, own, corners, is_triangle, centroid, normal, area, proj,
                          edge_length, outward, branch_points, branch_centroid, branch_reach,
                          right, left):
    """(M, H) four times: the doublet potential at points of panel right[k] plus and minus
    that of its mirror image left[k], then the source potential likewise; a point's ``own``
    pair (-1: none) has its right member's doublet potential -1/2 (just inside the panel)."""
    m, h = points.shape[0], right.shape[0]
    dub_even, dub_odd = np.empty((m, h)), np.empty((m, h))
    src_even, src_odd = np.empty((m, h)), np.empty((m, h))
    for i in prange(m):
        px, py, pz = points[i, 0], points[i, 1], points[i, 2]
        rc, rq, nc, nq = np.empty((4, 3)), np.empty((4, 3)), np.empty(4), np.empty(4)
        for k in range(h):
            r, lf = right[k], left[k]
            dr, sr = _panel_potentials(px, py, pz, r, corners, is_triangle, centroid, normal,
                                       area, proj, edge_length, outward,
                                       _is_far(i, r, branch_points, branch_centroid,
                                               branch_reach), rc, nc, rq, nq)
            dl, sl = _panel_potentials(px, py, pz, lf, corners, is_triangle, centroid, normal,
                                       area, proj, edge_length, outward,
                                       _is_far(i, lf, branch_points, branch_centroid,
                                               branch_reach), rc, nc, rq, nq)
            if k == own[i]:
                dr = -0.5
            dub_even[i, k], dub_odd[i, k] = dr + dl, dr - dl
            src_even[i, k], src_odd[i, k] = sr + sl, sr - sl
    return dub_even, dub_odd, src_even, src_odd


@njit(parallel=True, **_OPTS)
def strong_entries(matrix, threshold):
    """(rows, cols, values) of the entries with |a_ij| >= threshold, row by row."""
    m, n = matrix.shape
    counts = np.zeros(m, dtype=np.int64)
    for i in prange(m):
        c = 0
        for j in range(n):
            if abs(matrix[i, j]) >= threshold:
                c += 1
        counts[i] = c
    start = np.zeros(m + 1, dtype=np.int64)
    for i in range(m):
        start[i + 1] = start[i] + counts[i]
    rows = np.empty(start[m], dtype=np.int64)
    cols = np.empty(start[m], dtype=np.int64)
    vals = np.empty(start[m])
    for i in prange(m):
        k = start[i]
        for j in range(n):
            if abs(matrix[i, j]) >= threshold:
                rows[k], cols[k], vals[k] = i, j, matrix[i, j]
                k += 1
    return rows, cols, vals
