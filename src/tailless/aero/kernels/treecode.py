"""A Barnes-Hut treecode for the velocity of many vortex segments: O(M log N) instead of O(M N).

The segments are sorted into a binary tree (each cell split at the median of its segments'
midpoints along its longest side, down to LEAF segments). Seen from a point farther than
``radius / theta`` from a cell's centre X (radius: the farthest segment end from X), the cell
acts by its moments, the segments taken as vortex elements alpha_i = Gamma_i (b_i - a_i) at
their midpoints X + delta_i (a straight segment's first moment about its midpoint vanishes):
with R = x - X, r = |R|, A = sum alpha_i, C = sum alpha_i x delta_i and D = sum alpha_i (x)
delta_i,

    u = (A x R / r^3 - C / r^3 + 3 (D R) x R / r^5) / (4 pi),

the Biot-Savart sum expanded to first order in delta / r (its error second order in theta:
measured in ``tests/test_kernels.py``); nearer cells are opened, and a leaf's segments are
summed directly with the regularized kernel (:mod:`.reference`), each with its own core.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from .compiled import core_segment

FOUR_PI = 4.0 * math.pi
LEAF = 16        # most segments in a leaf cell
_OPTS = dict(cache=True, fastmath=False, nogil=True)


@njit(**_OPTS)
def build(a, b, gamma):
    """The tree of segments a -> b (N, 3) with circulations gamma (N,): (order, first, last,
    left, right, centre, radius, moments), cells in arrays, cell 0 the root; a leaf's children
    -1; moments (cells, 15): A (3), C (3), D (9, row-major)."""
    n = a.shape[0]
    mid = 0.5 * (a + b)
    alpha = np.empty((n, 3))
    for i in range(n):
        for k in range(3):
            alpha[i, k] = gamma[i] * (b[i, k] - a[i, k])
    order = np.arange(n)
    size = 2 * n + 1
    first, last = np.zeros(size, np.int64), np.zeros(size, np.int64)
    left, right = -np.ones(size, np.int64), -np.ones(size, np.int64)
    centre, radius = np.zeros((size, 3)), np.zeros(size)
    moments = np.zeros((size, 15))
    stack = np.zeros(size, np.int64)
    cells, top = 1, 0
    first[0], last[0] = 0, n
    while top >= 0:
        cell = stack[top]
        top -= 1
        lo, hi = first[cell], last[cell]
        for k in range(3):
            total = 0.0
            for j in range(lo, hi):
                total += mid[order[j], k]
            centre[cell, k] = total / max(hi - lo, 1)
        reach = 0.0
        for j in range(lo, hi):
            s = order[j]
            da = db = 0.0
            for k in range(3):
                da += (a[s, k] - centre[cell, k]) ** 2
                db += (b[s, k] - centre[cell, k]) ** 2
            reach = max(reach, da, db)
            delta = mid[s] - centre[cell]
            for k in range(3):
                moments[cell, k] += alpha[s, k]
                for m in range(3):
                    moments[cell, 6 + 3 * k + m] += alpha[s, k] * delta[m]
            moments[cell, 3] += alpha[s, 1] * delta[2] - alpha[s, 2] * delta[1]
            moments[cell, 4] += alpha[s, 2] * delta[0] - alpha[s, 0] * delta[2]
            moments[cell, 5] += alpha[s, 0] * delta[1] - alpha[s, 1] * delta[0]
        radius[cell] = math.sqrt(reach)
        if hi - lo <= LEAF:
            continue
        axis, widest = 0, -1.0
        for k in range(3):
            low, high = np.inf, -np.inf
            for j in range(lo, hi):
                low = min(low, mid[order[j], k])
                high = max(high, mid[order[j], k])
            if high - low > widest:
                axis, widest = k, high - low
        part = order[lo:hi].copy()
        keys = np.empty(hi - lo)
        for j in range(hi - lo):
            keys[j] = mid[part[j], axis]
        order[lo:hi] = part[np.argsort(keys)]
        half = (lo + hi) // 2
        first[cells], last[cells], left[cell] = lo, half, cells
        first[cells + 1], last[cells + 1], right[cell] = half, hi, cells + 1
        stack[top + 1], stack[top + 2] = cells, cells + 1
        top += 2
        cells += 2
    return (order, first[:cells], last[:cells], left[:cells], right[:cells], centre[:cells],
            radius[:cells], moments[:cells])


@njit(parallel=True, **_OPTS)
def velocity(points, a, b, gamma, core, tree, theta):
    """(M, 3): velocity at points of the segments of ``tree`` (:func:`build`), each with its
    core radius core (N,) [m], cells opened nearer than radius / theta."""
    order, first, last, left, right, centre, radius, moments = tree
    m = points.shape[0]
    out = np.zeros((m, 3))
    for i in prange(m):
        p = points[i]
        stack = np.zeros(128, np.int64)
        top = 0
        su = sv = sw = 0.0
        while top >= 0:
            cell = stack[top]
            top -= 1
            rx, ry, rz = p[0] - centre[cell, 0], p[1] - centre[cell, 1], p[2] - centre[cell, 2]
            r2 = rx * rx + ry * ry + rz * rz
            if radius[cell] * radius[cell] < theta * theta * r2:
                mo = moments[cell]
                r = math.sqrt(r2)
                k3, k5 = 1.0 / (FOUR_PI * r2 * r), 3.0 / (FOUR_PI * r2 * r2 * r)
                dx = mo[6] * rx + mo[7] * ry + mo[8] * rz
                dy = mo[9] * rx + mo[10] * ry + mo[11] * rz
                dz = mo[12] * rx + mo[13] * ry + mo[14] * rz
                su += k3 * (mo[1] * rz - mo[2] * ry - mo[3]) + k5 * (dy * rz - dz * ry)
                sv += k3 * (mo[2] * rx - mo[0] * rz - mo[4]) + k5 * (dz * rx - dx * rz)
                sw += k3 * (mo[0] * ry - mo[1] * rx - mo[5]) + k5 * (dx * ry - dy * rx)
            elif left[cell] < 0:
                for j in range(first[cell], last[cell]):
                    u, v, w = core_segment(p[0], p[1], p[2], a, b, order[j], gamma, core)
                    su += u
                    sv += v
                    sw += w
            else:
                top += 1
                stack[top] = left[cell]
                top += 1
                stack[top] = right[cell]
        out[i, 0], out[i, 1], out[i, 2] = su, sv, sw
    return out
