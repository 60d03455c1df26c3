"""The horseshoe layout of the vortex lattice (AVL's): each panel's bound vortex on its
chordwise vortex point, its two trailing legs along the lattice's chordwise node lines to the
trailing edge and on along +x, and the normals that make the flow tangent to the camber line
at the control points."""

from __future__ import annotations

import numpy as np
from scipy.sparse import csr_matrix

from ...geometry.mesh import Lattice


def tangent_normals(normal, chord, angle) -> np.ndarray:
    """(P, 3) unit normals at the control points: each panel's ``normal`` (P, 3) turned in the
    plane of its ``chord`` direction (P, 3) by the camber ``angle`` (P,) [rad] (positive: the
    tangent turns towards the normal, the normal back towards -chord), so that the flow is made
    tangent to the camber line there rather than to the panel's chord."""
    n = normal / np.linalg.norm(normal, axis=1, keepdims=True)
    t = chord - np.einsum("ij,ij->i", chord, n)[:, None] * n
    t /= np.linalg.norm(t, axis=1, keepdims=True)
    return n * np.cos(angle)[:, None] - t * np.sin(angle)[:, None]


def vortex_rows(lattice: Lattice):
    """The lattice's chordwise lines as the horseshoes' legs run them: (rows (K, 3) [m], each
    node row from leading to trailing edge with the bound vortex's point on every panel edge
    between its nodes, surface after surface; is_te (K,), each row's last point; at_a, at_b
    (P,), the row points where each panel's bound vortex begins and ends, on rows j and
    j + 1)."""
    rows, is_te, at_a, at_b, offset = [], [], [], [], 0
    for surf in lattice.surfaces:
        g = surf.grid
        n_rows, n_chord = g.shape[0], g.shape[1] - 1
        bound = g[:, :-1] + surf.vortex_fraction[None, :, None] * (g[:, 1:] - g[:, :-1])
        line = np.empty((n_rows, 2 * n_chord + 1, 3))
        line[:, 0::2], line[:, 1::2] = g, bound
        rows.append(line.reshape(-1, 3))
        te = np.zeros((n_rows, 2 * n_chord + 1), dtype=bool)
        te[:, -1] = True
        is_te.append(te.ravel())
        j, i = np.meshgrid(np.arange(n_rows - 1), np.arange(n_chord), indexing="ij")
        at_a.append((offset + j * (2 * n_chord + 1) + 2 * i + 1).ravel())
        at_b.append((offset + (j + 1) * (2 * n_chord + 1) + 2 * i + 1).ravel())
        offset += n_rows * (2 * n_chord + 1)
    return (np.concatenate(rows), np.concatenate(is_te), np.concatenate(at_a),
            np.concatenate(at_b))


def moved_downstream(moved: np.ndarray, is_te: np.ndarray) -> np.ndarray:
    """(K,) for each row point, whether it or a point after it on its chordwise line moved
    (``moved`` (K,)): whether a leg that starts there moved."""
    line = np.concatenate([[0], np.cumsum(is_te[:-1])])
    last = np.flatnonzero(is_te)
    count = np.cumsum(moved)
    before = np.concatenate([[0], count[:-1]])
    return count[last[line]] - before > 0


def legs_of(legs, horseshoes):
    """The legs (rows, is_te, at_a, at_b) of the ``horseshoes`` (S,) alone, on the chordwise
    lines they run along (so a kernel's cost scales with them)."""
    rows, is_te, at_a, at_b = legs
    line = np.concatenate([[0], np.cumsum(is_te[:-1])])
    used = np.zeros(int(line[-1]) + 1, dtype=bool)
    used[line[at_a[horseshoes]]] = used[line[at_b[horseshoes]]] = True
    keep = used[line]
    index = np.cumsum(keep) - 1
    return rows[keep], is_te[keep], index[at_a[horseshoes]], index[at_b[horseshoes]]


def surface_legs(lattice: Lattice, rows, is_te, at_a, at_b, include: bool = True):
    """The horseshoes' legs on the surface as the straight pieces between consecutive points of
    :func:`vortex_rows`: (midpoints (L, 3) [m], vectors aft (L, 3) [m], the map (L, P) from the
    panels' circulations to each piece's: the circulation bound ahead of it in the strip on its
    far side less that in the strip on its near side); with ``include`` False, none."""
    n = len(at_a)
    if not include:
        return np.zeros((0, 3)), np.zeros((0, 3)), csr_matrix((0, n))
    piece = np.flatnonzero(~is_te)          # piece k runs from row point k to k + 1
    index = np.full(len(rows), -1)
    index[piece] = np.arange(len(piece))
    entries, row0, panel0 = [], 0, 0
    for surf in lattice.surfaces:
        n_strips, n_chord = surf.shape
        width = 2 * n_chord + 1
        e, k, i = np.meshgrid(np.arange(n_strips + 1), np.arange(width - 1),
                              np.arange(n_chord), indexing="ij")
        ahead = 2 * i + 1 <= k              # panel i's bound vortex starts before piece k
        e, k, i = e[ahead], k[ahead], i[ahead]
        for strip, sign in ((e - 1, 1.0), (e, -1.0)):   # legs out of b (aft), into a (forward)
            ok = (strip >= 0) & (strip < n_strips)
            entries.append((index[row0 + e[ok] * width + k[ok]],
                            panel0 + strip[ok] * n_chord + i[ok], np.full(ok.sum(), sign)))
        row0 += (n_strips + 1) * width
        panel0 += n_strips * n_chord
    r, c, v = (np.concatenate(x) for x in zip(*entries))
    circulation = csr_matrix((v, (r, c)), shape=(len(piece), n))
    start, end = rows[piece], rows[piece + 1]
    return 0.5 * (start + end), end - start, circulation
