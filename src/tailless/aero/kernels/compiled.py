"""numba-compiled, parallel influence kernels; the same formulas as :mod:`.reference`
(documented there), written as loops. Compiled on first use and cached on disk."""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

FOUR_PI = 4.0 * math.pi
_OPTS = dict(cache=True, fastmath=False, nogil=True)


@njit(inline="always", **_OPTS)
def _segment(px, py, pz, ax, ay, az, bx, by, bz, core):
    r1x, r1y, r1z = px - ax, py - ay, pz - az
    r2x, r2y, r2z = px - bx, py - by, pz - bz
    cx = r1y * r2z - r1z * r2y
    cy = r1z * r2x - r1x * r2z
    cz = r1x * r2y - r1y * r2x
    c2 = cx * cx + cy * cy + cz * cz
    n1 = math.sqrt(r1x * r1x + r1y * r1y + r1z * r1z)
    n2 = math.sqrt(r2x * r2x + r2y * r2y + r2z * r2z)
    r0x, r0y, r0z = bx - ax, by - ay, bz - az
    if c2 <= (r0x * r0x + r0y * r0y + r0z * r0z) * core * core or n1 <= core or n2 <= core:
        return 0.0, 0.0, 0.0
    k = (r0x * (r1x / n1 - r2x / n2) + r0y * (r1y / n1 - r2y / n2)
         + r0z * (r1z / n1 - r2z / n2)) / (FOUR_PI * c2)
    return cx * k, cy * k, cz * k


@njit(inline="always", **_OPTS)
def _semi_infinite(px, py, pz, ax, ay, az, dx, dy, dz, core):
    r1x, r1y, r1z = px - ax, py - ay, pz - az
    n1 = math.sqrt(r1x * r1x + r1y * r1y + r1z * r1z)
    along = r1x * dx + r1y * dy + r1z * dz
    h2 = n1 * n1 - along * along
    if h2 <= core * core or n1 <= core:
        return 0.0, 0.0, 0.0
    k = (1.0 + along / n1) / (FOUR_PI * h2)
    return ((dy * r1z - dz * r1y) * k, (dz * r1x - dx * r1z) * k, (dx * r1y - dy * r1x) * k)


@njit(inline="always", **_OPTS)
def _tails(px, py, pz, rows, is_te, d, core):
    """(K, 3) velocity of each row point's tail: the segments along its row to the trailing
    edge, then the semi-infinite line along d."""
    k = rows.shape[0]
    tail = np.empty((k, 3))
    for q in range(k - 1, -1, -1):
        if is_te[q]:
            u, v, w = _semi_infinite(px, py, pz, rows[q, 0], rows[q, 1], rows[q, 2],
                                     d[0], d[1], d[2], core)
            tail[q, 0], tail[q, 1], tail[q, 2] = u, v, w
        else:
            u, v, w = _segment(px, py, pz, rows[q, 0], rows[q, 1], rows[q, 2],
                               rows[q + 1, 0], rows[q + 1, 1], rows[q + 1, 2], core)
            tail[q, 0] = u + tail[q + 1, 0]
            tail[q, 1] = v + tail[q + 1, 1]
            tail[q, 2] = w + tail[q + 1, 2]
    return tail


@njit(inline="always", **_OPTS)
def _horseshoe(px, py, pz, rows, tail, qa, qb, core):
    """Unit horseshoe: in along the tail of row point qa, bound qa -> qb, out along qb's."""
    u, v, w = _segment(px, py, pz, rows[qa, 0], rows[qa, 1], rows[qa, 2], rows[qb, 0],
                       rows[qb, 1], rows[qb, 2], core)
    return (u + tail[qb, 0] - tail[qa, 0], v + tail[qb, 1] - tail[qa, 1],
            w + tail[qb, 2] - tail[qa, 2])


@njit(parallel=True, **_OPTS)
def horseshoe_normalwash(points, normals, rows, is_te, at_a, at_b, d, core):
    """(M, N): normal velocity at points (along normals) of unit horseshoes (:mod:`.reference`)."""
    m, n = points.shape[0], at_a.shape[0]
    out = np.empty((m, n))
    for i in prange(m):
        px, py, pz = points[i, 0], points[i, 1], points[i, 2]
        nx, ny, nz = normals[i, 0], normals[i, 1], normals[i, 2]
        tail = _tails(px, py, pz, rows, is_te, d, core)
        for j in range(n):
            u, v, w = _horseshoe(px, py, pz, rows, tail, at_a[j], at_b[j], core)
            out[i, j] = u * nx + v * ny + w * nz
    return out


@njit(parallel=True, **_OPTS)
def horseshoe_normalwash_pairs(points, normals, rows, is_te, at_a, at_b, d, core, right, left):
    """(M, H) twice: the normalwash at points of horseshoe right[k] plus and minus that of its
    mirror image left[k]."""
    m, h = points.shape[0], right.shape[0]
    even = np.empty((m, h))
    odd = np.empty((m, h))
    for i in prange(m):
        px, py, pz = points[i, 0], points[i, 1], points[i, 2]
        nx, ny, nz = normals[i, 0], normals[i, 1], normals[i, 2]
        tail = _tails(px, py, pz, rows, is_te, d, core)
        for k in range(h):
            u, v, w = _horseshoe(px, py, pz, rows, tail, at_a[right[k]], at_b[right[k]], core)
            wr = u * nx + v * ny + w * nz
            u, v, w = _horseshoe(px, py, pz, rows, tail, at_a[left[k]], at_b[left[k]], core)
            wl = u * nx + v * ny + w * nz
            even[i, k], odd[i, k] = wr + wl, wr - wl
    return even, odd


@njit(parallel=True, **_OPTS)
def horseshoe_velocity_matrix(points, rows, is_te, at_a, at_b, d, core):
    """(3, M, N): the velocity components at points of unit horseshoes."""
    m, n = points.shape[0], at_a.shape[0]
    out = np.empty((3, m, n))
    for i in prange(m):
        px, py, pz = points[i, 0], points[i, 1], points[i, 2]
        tail = _tails(px, py, pz, rows, is_te, d, core)
        for j in range(n):
            u, v, w = _horseshoe(px, py, pz, rows, tail, at_a[j], at_b[j], core)
            out[0, i, j], out[1, i, j], out[2, i, j] = u, v, w
    return out


@njit(parallel=True, **_OPTS)
def horseshoe_velocity_pairs(points, rows, is_te, at_a, at_b, d, core, right, left):
    """(3, M, H) twice: the velocity at points of horseshoe right[k] plus and minus that of its
    mirror image left[k]."""
    m, h = points.shape[0], right.shape[0]
    even = np.empty((3, m, h))
    odd = np.empty((3, m, h))
    for i in prange(m):
        px, py, pz = points[i, 0], points[i, 1], points[i, 2]
        tail = _tails(px, py, pz, rows, is_te, d, core)
        for k in range(h):
            ur, vr, wr = _horseshoe(px, py, pz, rows, tail, at_a[right[k]], at_b[right[k]],
                                    core)
            ul, vl, wl = _horseshoe(px, py, pz, rows, tail, at_a[left[k]], at_b[left[k]], core)
            even[0, i, k], even[1, i, k], even[2, i, k] = ur + ul, vr + vl, wr + wl
            odd[0, i, k], odd[1, i, k], odd[2, i, k] = ur - ul, vr - vl, wr - wl
    return even, odd


@njit(parallel=True, **_OPTS)
def horseshoe_velocity(points, rows, is_te, at_a, at_b, d, gamma, core):
    """(M, 3): velocity at points of horseshoes with circulations gamma (N,)."""
    m, n = points.shape[0], at_a.shape[0]
    out = np.zeros((m, 3))
    for i in prange(m):
        px, py, pz = points[i, 0], points[i, 1], points[i, 2]
        tail = _tails(px, py, pz, rows, is_te, d, core)
        su = sv = sw = 0.0
        for j in range(n):
            u, v, w = _horseshoe(px, py, pz, rows, tail, at_a[j], at_b[j], core)
            su += gamma[j] * u
            sv += gamma[j] * v
            sw += gamma[j] * w
        out[i, 0], out[i, 1], out[i, 2] = su, sv, sw
    return out


@njit(inline="always", **_OPTS)
def _tri_solid_angle(px, py, pz, c1, c2, c3):
    r1x, r1y, r1z = c1[0] - px, c1[1] - py, c1[2] - pz
    r2x, r2y, r2z = c2[0] - px, c2[1] - py, c2[2] - pz
    r3x, r3y, r3z = c3[0] - px, c3[1] - py, c3[2] - pz
    n1 = math.sqrt(r1x * r1x + r1y * r1y + r1z * r1z)
    n2 = math.sqrt(r2x * r2x + r2y * r2y + r2z * r2z)
    n3 = math.sqrt(r3x * r3x + r3y * r3y + r3z * r3z)
    num = (r1x * (r2y * r3z - r2z * r3y) + r1y * (r2z * r3x - r2x * r3z)
           + r1z * (r2x * r3y - r2y * r3x))
    den = (n1 * n2 * n3 + (r1x * r2x + r1y * r2y + r1z * r2z) * n3
           + (r1x * r3x + r1y * r3y + r1z * r3z) * n2 + (r2x * r3x + r2y * r3y + r2z * r3z) * n1)
    return -2.0 * math.atan2(num, den)


@njit(inline="always", **_OPTS)
def _panel_potentials(px, py, pz, j, corners, is_triangle, centroid, normal, area, diam, proj,
                      far):
    """(doublet, source) potential at (px, py, pz) of unit panel j."""
    rx, ry, rz = px - centroid[j, 0], py - centroid[j, 1], pz - centroid[j, 2]
    dist = math.sqrt(rx * rx + ry * ry + rz * rz)
    nx, ny, nz = normal[j, 0], normal[j, 1], normal[j, 2]
    if dist > far * diam[j]:
        return (area[j] * (rx * nx + ry * ny + rz * nz) / (FOUR_PI * dist**3),
                -area[j] / (FOUR_PI * dist))
    c = corners[j]
    tri = is_triangle[j]
    omega = _tri_solid_angle(px, py, pz, c[0], c[1], c[2])
    if not tri:
        omega += _tri_solid_angle(px, py, pz, c[0], c[2], c[3])
    q = proj[j]
    z = rx * nx + ry * ny + rz * nz
    ppx, ppy, ppz = px - z * nx, py - z * ny, pz - z * nz
    omega_p = _tri_solid_angle(px, py, pz, q[0], q[1], q[2])
    k = 3 if tri else 4
    if not tri:
        omega_p += _tri_solid_angle(px, py, pz, q[0], q[2], q[3])
    total = -z * omega_p
    for e in range(k):
        f = (e + 1) % k
        ex, ey, ez = q[f, 0] - q[e, 0], q[f, 1] - q[e, 1], q[f, 2] - q[e, 2]
        length = math.sqrt(ex * ex + ey * ey + ez * ez)
        if length == 0.0:
            continue
        ox = (ey * nz - ez * ny) / length
        oy = (ez * nx - ex * nz) / length
        oz = (ex * ny - ey * nx) / length
        d = (q[e, 0] - ppx) * ox + (q[e, 1] - ppy) * oy + (q[e, 2] - ppz) * oz
        ra = math.sqrt((px - q[e, 0])**2 + (py - q[e, 1])**2 + (pz - q[e, 2])**2)
        rb = math.sqrt((px - q[f, 0])**2 + (py - q[f, 1])**2 + (pz - q[f, 2])**2)
        s = ra + rb
        if s - length > 1e-14 * length:
            total += d * math.log((s + length) / (s - length))
    return omega / FOUR_PI, -total / FOUR_PI


@njit(parallel=True, **_OPTS)
def panel_influence(points, corners, is_triangle, centroid, normal, area, diam, proj, far):
    """Doublet and source potential (M, N) of unit panels at points (see reference.influence);
    ``proj`` (N, 4, 3): corners projected on each panel's mean plane."""
    m, n = points.shape[0], corners.shape[0]
    dub = np.empty((m, n))
    src = np.empty((m, n))
    for i in prange(m):
        px, py, pz = points[i, 0], points[i, 1], points[i, 2]
        for j in range(n):
            dub[i, j], src[i, j] = _panel_potentials(px, py, pz, j, corners, is_triangle,
                                                     centroid, normal, area, diam, proj, far)
    return dub, src


@njit(parallel=True, **_OPTS)
def panel_influence_pairs(points, own, corners, is_triangle, centroid, normal, area, diam,
                          proj, far, right, left):
    """(M, H) four times: the doublet potential at points of panel right[k] plus and minus
    that of its mirror image left[k], then the source potential likewise; a point's ``own``
    pair (-1: none) has its right member's doublet potential -1/2 (just inside the panel)."""
    m, h = points.shape[0], right.shape[0]
    dub_even, dub_odd = np.empty((m, h)), np.empty((m, h))
    src_even, src_odd = np.empty((m, h)), np.empty((m, h))
    for i in prange(m):
        px, py, pz = points[i, 0], points[i, 1], points[i, 2]
        for k in range(h):
            dr, sr = _panel_potentials(px, py, pz, right[k], corners, is_triangle, centroid,
                                       normal, area, diam, proj, far)
            dl, sl = _panel_potentials(px, py, pz, left[k], corners, is_triangle, centroid,
                                       normal, area, diam, proj, far)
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
