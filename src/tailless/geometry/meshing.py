"""Mesh builders: aircraft -> closed surface panel mesh, and aircraft -> camber vortex lattice.

Each lifting surface is sampled by :func:`~tailless.geometry.stations.sample_surface`, its
controls deflected by :mod:`~tailless.geometry.deflect`, and mirrored where asked; a mirrored
surface whose root lies on its mirror plane becomes one piece across the span, otherwise each
half is a piece of its own; pieces that continue one another meet as :mod:`.joints` says.
Every piece of the panel mesh is a closed component: a ring of
nodes (trailing edge, lower surface to the leading edge, upper surface back) per span station,
quadrilaterals between stations, and caps (quadrilaterals, triangles at leading and trailing
edge) at open ends; stations of zero chord collapse to a point and close the surface with
triangles.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from ..errors import InputError, MeshError
from .aircraft import Aircraft, LiftingSurface
from .deflect import check_deflections, deflect_grid, half_deflections
from .joints import Part, check_unjoined_ends, join_end_to_end, share_joint_rows
from .mesh import EdgeSet, Lattice, LatticeSurface, SurfaceMesh
from .spacing import MAX_CHORDWISE, MAX_SPANWISE, is_count
from .stations import Side, SurfaceStations, sample_surface, span_stations

_MERGE_TOL = 1e-9  # nodes closer than this times the piece size are one node
PINCH = 1.0  # a free tip's thickness, in widths of the strip beside it, below which it closes
             # (a threshold chosen here: cap panels no thinner than the mesh beside them)


def check_counts(n_chord, n_span) -> None:
    """Refuse panel counts that are not None (the surfaces' own) or whole numbers from 1 to
    MAX_CHORDWISE (n_chord) or MAX_SPANWISE (n_span)."""
    for name, n, most in (("n_chord", n_chord, MAX_CHORDWISE), ("n_span", n_span, MAX_SPANWISE)):
        if n is not None and not (is_count(n) and n <= most):
            raise InputError(name, n, f"a whole number from 1 to {most}, or None for the "
                             "surfaces' own count")


@dataclass(frozen=True)
class _Piece:
    name: str
    grids: dict  # side -> (M, N + 1, 3)
    rest: dict   # the same grids undeflected (where pieces join is read from these)
    strip_centre: np.ndarray  # (M - 1,) as SurfaceStations.strip_centre, in the piece's order
    chord_fractions: tuple    # (vortex (N,), control (M - 1, N)) as SurfaceStations
    camber: np.ndarray | None  # (M - 1, N) :func:`camber_angles` for a lattice, else None
    tips: tuple[bool, bool] = (False, True)   # whether the first and last rows are free tips


def _pieces(aircraft: Aircraft, surface: LiftingSurface, sides: tuple[Side, ...],
            n_chord: int | None, n_span: int | None, halves: Mapping,
            lattice: bool = False) -> list[_Piece]:
    """The contiguous pieces of one surface, each as grids (M, N + 1, 3) per side;
    ``lattice``: sampled for a vortex lattice (:func:`~tailless.geometry.stations.
    sample_surface`)."""
    st, undeflected = _sampled(aircraft, surface.name, sides, n_chord, n_span, lattice)
    vortex, control = st.vortex_fraction, st.control_fraction   # (N,), (strips, N)
    right = {s: deflect_grid(st, undeflected[s], s, aircraft.controls, halves["right"])
             for s in sides}
    centre = st.strip_centre

    def camber(grid, centres, controls):
        """The camber's turn at the control points, of the undeflected surface: a deflection
        turns the panels rigidly (:func:`camber_angles`)."""
        return camber_angles(grid, centres, controls) if lattice else None
    if not surface.mirrored:
        return [_Piece(surface.name, right, undeflected, centre, (vortex, control),
                       camber(undeflected.get("camber"), centre, control))]
    mirrored = surface.mirror_image
    left = {s: mirrored(deflect_grid(st, undeflected[s], s, aircraft.controls, halves["left"]))
            for s in sides}
    left_rest = {s: mirrored(g) for s, g in undeflected.items()}
    if abs(st.leading_edge[0, 1] - surface.mirror_plane_y) < 1e-9:
        joined = {s: _join(left[s], right[s]) for s in sides}
        rest = {s: _join(left_rest[s], undeflected[s]) for s in sides}
        centres = np.concatenate([1.0 - centre[::-1], centre])
        controls = np.concatenate([control[::-1], control])
        return [_Piece(surface.name, joined, rest, centres, (vortex, controls),
                       camber(rest.get("camber"), centres, controls), (True, True))]
    strips = camber(undeflected.get("camber"), centre, control)
    return [_Piece(f"{surface.name}_left", {s: g[::-1] for s, g in left.items()},
                   {s: g[::-1] for s, g in left_rest.items()}, 1.0 - centre[::-1],
                   (vortex, control[::-1]), None if strips is None else strips[::-1],
                   (True, False)),
            _Piece(f"{surface.name}_right", right, undeflected, centre, (vortex, control),
                   strips)]


@lru_cache(maxsize=16)
def _sampled(aircraft: Aircraft, name: str, sides: tuple[Side, ...], n_chord: int | None,
             n_span: int | None, lattice: bool) -> tuple[SurfaceStations, dict]:
    """(stations, undeflected grids per side, read-only) of surface ``name``: what every
    deflection of one mesh shares, sampled once (a derivative set or a trim builds the same
    mesh with other deflections many times)."""
    surface = aircraft.surface(name)
    junctions = lattice_junctions(aircraft, name) if lattice else aircraft.junctions(name)
    st = sample_surface(surface, aircraft.controls, n_chord, n_span, lattice, junctions,
                        aircraft.joint_directions(name))
    undeflected = {s: st.grid(s) for s in sides}
    for grid in undeflected.values():
        grid.setflags(write=False)
    return st, undeflected


def lattice_junctions(aircraft: Aircraft, name: str) -> tuple:
    """:meth:`~tailless.geometry.aircraft.Aircraft.junctions` of surface ``name`` as the
    vortex lattice takes them: where the rows at a joint are shared (matched ends), none, so
    that a control needs no ramp there."""
    return tuple(None if matched else end for end, matched in
                 zip(aircraft.junctions(name), aircraft.matched_ends(name)))


def _join(left: np.ndarray, right: np.ndarray) -> np.ndarray:
    """One grid across the mirror plane from a half's mirror image and the half (both from the
    root), the root row their mean."""
    root = 0.5 * (left[0] + right[0])
    return np.concatenate([left[:0:-1], root[None], right[1:]])


def _rings(grids: dict, n: int) -> np.ndarray:
    """A piece's upper and lower grids (M, N + 1, 3) as rings (M, 2N, 3)."""
    return np.concatenate([grids["lower"][:, ::-1], grids["upper"][:, 1:n]], axis=1)


def panel_mesh(aircraft: Aircraft, n_chord: int | None = None, n_span: int | None = None,
               deflections: Mapping[str, float] | None = None,
               leading_edge_separation: bool = False, check: bool = True) -> SurfaceMesh:
    """The closed surface panel mesh of ``aircraft``.

    n_chord: panels per side (upper, lower) chordwise; n_span: panels per half span (both
    override the surfaces' own counts); deflections: control name -> angle [rad];
    leading_edge_separation: also list the leading edges as wake-shedding edges.
    """
    check_counts(n_chord, n_span)
    halves = half_deflections(aircraft, check_deflections(aircraft, deflections))
    for surface in aircraft.surfaces:
        thin = [k for k, sec in enumerate(surface.sections) if sec.airfoil.thickness_ratio <= 0]
        if thin:
            raise MeshError(f"surface '{surface.name}': section(s) {thin} have zero thickness "
                            f"(airfoil '{surface.sections[thin[0]].airfoil.name}'); a closed "
                            "panel mesh needs thick sections: give them an airfoil, or use the "
                            "vortex lattice (fidelity 'vlm')")
        if (n_chord or surface.n_chord) < 2:
            raise MeshError(f"surface '{surface.name}': a panel mesh needs n_chord >= 2")
    parts = []
    for surface in aircraft.surfaces:
        for piece in _pieces(aircraft, surface, ("upper", "lower"), n_chord, n_span, halves):
            n = piece.grids["lower"].shape[1] - 1
            parts.append(Part(piece.name, _rings(piece.grids, n), _rings(piece.rest, n), n,
                              piece.tips))
    parts = join_end_to_end(parts)
    check_unjoined_ends(parts)
    return _assemble(parts, leading_edge_separation, check)


def vortex_lattice(aircraft: Aircraft, n_chord: int | None = None, n_span: int | None = None,
                   deflections: Mapping[str, float] | None = None) -> Lattice:
    """The camber-surface lattice of ``aircraft`` (arguments as :func:`panel_mesh`)."""
    check_counts(n_chord, n_span)
    halves = half_deflections(aircraft, check_deflections(aircraft, deflections))
    pieces = [piece for surface in aircraft.surfaces
              for piece in _pieces(aircraft, surface, ("camber",), n_chord, n_span, halves,
                                   lattice=True)]
    grids, own = share_joint_rows([piece.grids["camber"] for piece in pieces],
                                  [piece.rest["camber"] for piece in pieces])
    return Lattice(tuple(LatticeSurface(piece.name, grid, piece.strip_centre,
                                        *piece.chord_fractions, piece.camber,
                                        None if np.array_equal(grid, mine) else mine)
                         for piece, grid, mine in zip(pieces, grids, own)))


def lattice_size(aircraft: Aircraft, n_chord: int | None = None,
                 n_span: int | None = None) -> int:
    """The number of panels :func:`vortex_lattice` gives (undeflected), from the surfaces'
    span stations alone: strips times chordwise panels, both halves of a mirrored surface."""
    check_counts(n_chord, n_span)
    total = 0
    for surface in aircraft.surfaces:
        stations, _ = span_stations(surface, tuple(c for c in aircraft.controls
                                                   if c.surface == surface.name),
                                    n_span, lattice_junctions(aircraft, surface.name))
        total += ((len(stations) - 1) * (n_chord or surface.n_chord)
                  * (2 if surface.mirrored else 1))
    return total


def camber_angles(grid: np.ndarray, strip_centre: np.ndarray, control_fraction: np.ndarray
                  ) -> np.ndarray:
    """(M - 1, N) [rad]: how far the camber line's tangent at each panel's control point turns
    from the panel's chord (positive towards the upper side), from the chordwise line of nodes
    (M, N + 1, 3) at each strip's centre, through a cubic spline (not-a-knot, as scipy's
    CubicSpline; all strips at once, :func:`not_a_knot_slopes`), at the control points'
    ``control_fraction`` (M - 1, N) of their panels. A panel's own normal is that
    of its chord, the mean slope over the panel; the tangent at the control point is what
    thin-airfoil theory asks (AVL's normals): with the chord's slope a NACA 2412 strip's
    camber lift would be 10 % low at 10 chordwise panels, converging at first order."""
    n_strips, n_chord = grid.shape[0] - 1, grid.shape[1] - 1
    out = np.zeros((n_strips, n_chord))
    if n_chord < 2:
        return out
    lines = (1.0 - strip_centre)[:, None, None] * grid[:-1] + strip_centre[:, None, None] * grid[1:]
    chord = lines[:, -1] - lines[:, 0]
    length = np.linalg.norm(chord, axis=1)
    upward = np.cross(chord, grid[1:, 0] - grid[:-1, 0])      # as the panels' normals
    ok = (length > 0.0) & (np.linalg.norm(upward, axis=1) > 0.0)
    e_c = chord[ok] / length[ok, None]
    e_n = upward[ok] - np.einsum("ij,ij->i", upward[ok], e_c)[:, None] * e_c
    e_n /= np.linalg.norm(e_n, axis=1, keepdims=True)
    rel = lines[ok] - lines[ok, :1]
    xi, eta = np.einsum("snk,sk->sn", rel, e_c), np.einsum("snk,sk->sn", rel, e_n)
    rising = np.all(np.diff(xi, axis=1) > 0.0, axis=1)
    strips = np.flatnonzero(ok)[rising]
    xi, eta, e_c, e_n = xi[rising], eta[rising], e_c[rising], e_n[rising]
    slopes = not_a_knot_slopes(xi, eta)
    h = np.diff(xi, axis=1)
    secant = np.diff(eta, axis=1) / h
    s0, s1 = slopes[:, :-1], slopes[:, 1:]
    u = control_fraction[strips] * h
    tangent = (3.0 * (s0 + s1 - 2.0 * secant) / h**2 * u
               + 2.0 * (3.0 * secant - 2.0 * s0 - s1) / h) * u + s0
    across = np.diff(lines[strips], axis=1)
    chordwise = np.einsum("snk,sk->sn", across, e_c)
    normalwise = np.einsum("snk,sk->sn", across, e_n)
    out[strips] = np.arctan(tangent) - np.arctan(normalwise / chordwise)
    return out


def not_a_knot_slopes(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """(S, n) first derivatives at the knots of S not-a-knot cubic splines through
    (x, y) (S, n), n >= 3, x rising along each row: the equations of scipy's CubicSpline
    (a parabola for n = 3), solved for all splines at once."""
    s_count, n = x.shape
    dx = np.diff(x, axis=1)
    slope = np.diff(y, axis=1) / dx
    a = np.zeros((s_count, n, n))
    b = np.empty((s_count, n))
    rows = np.arange(1, n - 1)
    a[:, rows, rows] = 2.0 * (dx[:, :-1] + dx[:, 1:])
    a[:, rows, rows + 1] = dx[:, :-1]
    a[:, rows, rows - 1] = dx[:, 1:]
    b[:, 1:-1] = 3.0 * (dx[:, 1:] * slope[:, :-1] + dx[:, :-1] * slope[:, 1:])
    if n == 3:
        a[:, 0, :2] = 1.0
        a[:, 2, 1:] = 1.0
        b[:, 0], b[:, 2] = 2.0 * slope[:, 0], 2.0 * slope[:, 1]
    else:
        d0, d1 = x[:, 2] - x[:, 0], x[:, -1] - x[:, -3]
        a[:, 0, 0], a[:, 0, 1] = dx[:, 1], d0
        b[:, 0] = ((dx[:, 0] + 2.0 * d0) * dx[:, 1] * slope[:, 0]
                   + dx[:, 0]**2 * slope[:, 1]) / d0
        a[:, -1, -1], a[:, -1, -2] = dx[:, -2], d1
        b[:, -1] = ((dx[:, -1]**2 * slope[:, -2]
                     + (2.0 * d1 + dx[:, -1]) * dx[:, -2] * slope[:, -1]) / d1)
    return np.linalg.solve(a, b[..., None])[..., 0]


# -- assembly of ring grids into a closed mesh --------------------------------------------------
def ring_panels(rings: np.ndarray, caps: bool) -> tuple[np.ndarray, np.ndarray]:
    """Structured quads of a ring grid (M, K, 3), ring closed in k, plus end caps when ``caps``
    (K = 2N rings of a wing: node k pairs with node 2N - k). Returns (nodes (M*K, 3), quads
    (P, 4) as node ids, a triangle repeating its last node); side quads come first, j-major."""
    m, k_count, _ = rings.shape
    j, k = np.meshgrid(np.arange(m - 1), np.arange(k_count), indexing="ij")
    k1 = (k + 1) % k_count
    quads = [np.stack([j * k_count + k, j * k_count + k1, (j + 1) * k_count + k1,
                       (j + 1) * k_count + k], axis=-1).reshape(-1, 4)]
    if caps:
        n = k_count // 2
        size = np.ptp(rings.reshape(-1, 3), axis=0).max()
        for row, reverse in ((0, True), (m - 1, False)):
            if np.ptp(rings[row], axis=0).max() <= _MERGE_TOL * size:
                continue  # collapsed station: no cap
            kk = np.arange(1, n - 1)
            cap = [np.stack([kk, kk + 1, 2 * n - kk - 1, 2 * n - kk], axis=-1),
                   np.array([[0, 1, 2 * n - 1, 2 * n - 1], [n - 1, n, n + 1, n + 1]])]
            cap = np.concatenate(cap) + row * k_count
            quads.append(cap[:, ::-1] if reverse else cap)
    return rings.reshape(-1, 3), np.concatenate(quads)


def pinched_ends(rings: np.ndarray, n: int, tips: tuple[bool, bool]) -> np.ndarray:
    """The rings (M, 2N, 3) with each free tip's (``tips``: of the first and last ring) upper
    and lower nodes joined at their mean (the section's thickness there taken to zero) at
    every chord station where the tip's thickness is below PINCH times the width of the strip
    beside it. Near a sharp trailing edge (and a thin leading edge) a flat cap's panels are
    thinner than the mesh resolves, and the potential's jump across them (the tip strip's
    circulation) over a vanishing height gives them a Cp of order -10^4 (ICE 101, 3,160
    panels: -29,000 on a 2e-7 m^2 triangle) and the cap a side force that grows with each
    refinement of the trailing edge. A surface's root keeps its cap: the wall where it stands
    on another."""
    out = rings.copy()
    k = np.arange(1, n)
    for end, beside, tip in ((0, 1, tips[0]), (-1, -2, tips[1])):
        if len(rings) < 2 or not tip:
            continue
        upper, lower = rings[end, k], rings[end, 2 * n - k]
        thickness = np.linalg.norm(upper - lower, axis=1)
        width = 0.5 * (np.linalg.norm(upper - rings[beside, k], axis=1)
                       + np.linalg.norm(lower - rings[beside, 2 * n - k], axis=1))
        thin = k[thickness < PINCH * width]
        mean = 0.5 * (rings[end, thin] + rings[end, 2 * n - thin])
        out[end, thin] = out[end, 2 * n - thin] = mean
    return out


def merge_nodes(nodes: np.ndarray, quads: np.ndarray):
    """Merge coincident nodes and reduce collapsed quads: returns (nodes, panels (P', 4) with -1
    for triangles, index in ``quads`` of each kept panel, new index of every old node)."""
    size = max(np.ptp(nodes, axis=0).max(), 1e-300)
    pairs = cKDTree(nodes).query_pairs(_MERGE_TOL * size, output_type="ndarray")
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])),
                       shape=(len(nodes), len(nodes)))
    _, label = connected_components(graph, directed=False)
    _, first = np.unique(label, return_index=True)
    merged = nodes[first]
    q = label[quads]
    repeat = q == np.roll(q, -1, axis=1)
    n_distinct = 4 - repeat.sum(axis=1)
    keep = n_distinct >= 3
    panels = q.copy()
    tri = np.flatnonzero(n_distinct == 3)
    for p in tri:
        ids = q[p][~repeat[p]]
        panels[p] = (*ids, -1)
    return merged, panels[keep], np.flatnonzero(keep), label


def _assemble(parts: list[Part], leading_edge_separation: bool, check: bool) -> SurfaceMesh:
    nodes_all, panels_all, comp_all, wake, sep, folds = [], [], [], [], [], []
    offset_nodes = offset_panels = 0
    for c, part in enumerate(parts):
        rings, n = pinched_ends(part.rings, part.n, part.tips), part.n
        nodes, quads = ring_panels(rings, caps=True)
        nodes, panels, kept, label = merge_nodes(nodes, quads)
        panels = orient_outward(nodes, panels)
        index_of = np.full(len(quads), -1)
        index_of[kept] = np.arange(len(kept)) + offset_panels
        m, k_count = rings.shape[0], rings.shape[1]
        side = index_of[: (m - 1) * k_count].reshape(m - 1, k_count)
        node_of = label.reshape(m, k_count) + offset_nodes
        chord = np.linalg.norm(rings[:, n] - rings[:, 0], axis=1)   # LE node n, TE node 0
        wake.append(_edges(side, node_of, chord, node_col=0, upper_col=k_count - 1,
                           lower_col=0))
        folds.append(_folds(side, node_of, n))
        if leading_edge_separation:
            sep.append(_edges(side, node_of, chord, node_col=n, upper_col=n, lower_col=n - 1))
        nodes_all.append(nodes)
        panels_all.append(np.where(panels >= 0, panels + offset_nodes, -1))
        comp_all.append(np.full(len(panels), c))
        offset_nodes += len(nodes)
        offset_panels += len(panels)
    mesh = SurfaceMesh(np.concatenate(nodes_all), np.concatenate(panels_all),
                       np.concatenate(comp_all), tuple(p.name for p in parts),
                       _concat_edges(wake), _concat_edges(sep), np.concatenate(folds))
    return mesh.check() if check else mesh


def _folds(side: np.ndarray, node_of: np.ndarray, n: int) -> np.ndarray:
    """(F, 2) the lower and upper side panels of a piece's end strips that share their end
    edge, where :func:`pinched_ends` joined both of its nodes (``side``: panel ids (M - 1, 2N)
    by strip and ring column, -1 where dropped; ``node_of``: node ids (M, 2N))."""
    k = np.arange(n)
    mirror = 2 * n - 1 - k          # the upper column above lower column k
    pairs = []
    for strip, row in ((0, 0), (-1, -1)):
        nodes = node_of[row]
        shared = ((nodes[k] == nodes[(2 * n - k) % (2 * n)])
                  & (nodes[k + 1] == nodes[2 * n - k - 1]))
        pairs.append(np.column_stack([side[strip, k], side[strip, mirror]])[shared])
    out = np.concatenate(pairs)
    return out[np.all(out >= 0, axis=1)].astype(np.int64)


def _edges(side, node_of, chord, node_col: int, upper_col: int, lower_col: int) -> EdgeSet:
    """Edges along ring node ``node_col`` between stations, with the side quads of columns
    ``upper_col`` (above) and ``lower_col`` (below) and the mean ``chord`` of their two
    stations; collapsed edges and panels are skipped."""
    a, b = node_of[:-1, node_col], node_of[1:, node_col]
    up, lo = side[:, upper_col], side[:, lower_col]
    ok = (a != b) & (up >= 0) & (lo >= 0)
    strip_chord = 0.5 * (chord[:-1] + chord[1:])
    return EdgeSet(np.column_stack([a[ok], b[ok]]), up[ok], lo[ok], strip_chord[ok])


def _concat_edges(sets) -> EdgeSet:
    if not sets:
        return EdgeSet.empty()
    return EdgeSet(*(np.concatenate([getattr(s, f) for s in sets])
                     for f in ("nodes", "upper", "lower", "chord")))


def orient_outward(nodes: np.ndarray, panels: np.ndarray) -> np.ndarray:
    """Panels of one closed component, reversed if their enclosed volume is negative."""
    volume = SurfaceMesh(nodes, panels, np.zeros(len(panels), int), ("",)).volume()
    return _flip(panels) if volume < 0 else panels


def _flip(panels: np.ndarray) -> np.ndarray:
    """Reverse every panel's node order (quads and triangles)."""
    out = panels[:, ::-1].copy()
    tri = panels[:, 3] < 0
    out[tri] = np.column_stack([panels[tri, 2], panels[tri, 1], panels[tri, 0],
                                np.full(tri.sum(), -1)])
    return out
