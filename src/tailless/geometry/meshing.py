"""Mesh builders: aircraft -> closed surface panel mesh, and aircraft -> camber vortex lattice.

Each lifting surface is sampled by :func:`~tailless.geometry.stations.sample_surface`, its
controls deflected by :mod:`~tailless.geometry.deflect`, and mirrored where asked; a mirrored
surface whose root lies on its mirror plane becomes one piece across the span, otherwise each
half is a piece of its own; pieces of the panel mesh that continue one another (equal rings
of nodes at a joint: an inner and an outer wing) become one. Every piece of the panel mesh is
a closed component: a ring of
nodes (trailing edge, lower surface to the leading edge, upper surface back) per span station,
quadrilaterals between stations, and caps (quadrilaterals, triangles at leading and trailing
edge) at open ends; stations of zero chord collapse to a point and close the surface with
triangles.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from itertools import combinations, permutations, product

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from ..errors import InputError, MeshError
from .aircraft import Aircraft, LiftingSurface
from .deflect import check_deflections, deflect_grid, half_deflections
from .mesh import EdgeSet, Lattice, LatticeSurface, SurfaceMesh
from .spacing import is_count
from .stations import Side, sample_surface

_MERGE_TOL = 1e-9  # nodes closer than this times the piece size are one node


def check_counts(n_chord, n_span) -> None:
    """Refuse panel counts that are not None (the surfaces' own) or whole numbers >= 1."""
    for name, n in (("n_chord", n_chord), ("n_span", n_span)):
        if n is not None and not is_count(n):
            raise InputError(name, n, "a whole number >= 1, or None for the surfaces' own count")


@dataclass(frozen=True)
class _Piece:
    name: str
    grids: dict  # side -> (M, N + 1, 3)
    rest: dict   # the same grids undeflected (where pieces join is read from these)
    strip_centre: np.ndarray  # (M - 1,) as SurfaceStations.strip_centre, in the piece's order
    chord_fractions: tuple    # (vortex (N,), control (M - 1, N)) as SurfaceStations
    camber: np.ndarray | None  # (M - 1, N) :func:`camber_angles` for a lattice, else None


def _pieces(aircraft: Aircraft, surface: LiftingSurface, sides: tuple[Side, ...],
            n_chord: int | None, n_span: int | None, halves: Mapping,
            lattice: bool = False) -> list[_Piece]:
    """The contiguous pieces of one surface, each as grids (M, N + 1, 3) per side;
    ``lattice``: sampled for a vortex lattice (:func:`~tailless.geometry.stations.
    sample_surface`)."""
    st = sample_surface(surface, aircraft.controls, n_chord, n_span, lattice,
                        aircraft.junctions(surface.name), aircraft.joint_directions(surface.name))
    vortex, control = st.vortex_fraction, st.control_fraction   # (N,), (strips, N)
    undeflected = {s: st.grid(s) for s in sides}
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
                       camber(rest.get("camber"), centres, controls))]
    strips = camber(undeflected.get("camber"), centre, control)
    return [_Piece(f"{surface.name}_left", {s: g[::-1] for s, g in left.items()},
                   {s: g[::-1] for s, g in left_rest.items()}, 1.0 - centre[::-1],
                   (vortex, control[::-1]), None if strips is None else strips[::-1]),
            _Piece(f"{surface.name}_right", right, undeflected, centre, (vortex, control),
                   strips)]


def _join(left: np.ndarray, right: np.ndarray) -> np.ndarray:
    """One grid across the mirror plane from a half's mirror image and the half (both from the
    root), the root row their mean."""
    root = 0.5 * (left[0] + right[0])
    return np.concatenate([left[:0:-1], root[None], right[1:]])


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
            parts.append(_Part(piece.name, _rings(piece.grids, n), _rings(piece.rest, n), n))
    parts = join_end_to_end(parts)
    check_unjoined_ends(parts)
    return _assemble(parts, leading_edge_separation, check)


@dataclass(frozen=True)
class _Part:
    """One closed piece of the panel mesh: rings (M, 2N, 3) of nodes per span station
    (trailing edge, lower surface to the leading edge, upper surface back), the same
    undeflected, and N, the leading edge's index in a ring."""

    name: str
    rings: np.ndarray
    rest: np.ndarray
    n: int


def _rings(grids: dict, n: int) -> np.ndarray:
    """A piece's upper and lower grids (M, N + 1, 3) as rings (M, 2N, 3)."""
    return np.concatenate([grids["lower"][:, ::-1], grids["upper"][:, 1:n]], axis=1)


def join_end_to_end(parts: list[_Part]) -> list[_Part]:
    """Pieces of which one's end ring is another's, node for node, undeflected (a surface
    continuing another: an inner and an outer wing whose sections, airfoils and chordwise
    panels are equal at the joint), become one piece, named 'a+b': one closed component
    without the two end caps that would stand face to face there. Deflected, the joint's ring
    is the mean of the two (a flap continued over a dihedral break turns about two hinge
    axes)."""
    parts = list(parts)
    while True:
        pairs = ((i, j, _continued(parts[i], parts[j]))
                 for i, j in permutations(range(len(parts)), 2))
        found = next(((i, j, joined) for i, j, joined in pairs if joined is not None), None)
        if found is None:
            return parts
        i, j, joined = found
        parts[i] = joined
        del parts[j]


def check_unjoined_ends(parts: list[_Part]) -> None:
    """Refuse pieces left with end rings that share their leading-edge node (surfaces meeting
    end to end whose sections there differ): their end caps would cross or lie on each other,
    and the panel method's solution is void or singular there."""
    for a, b in combinations(parts, 2):
        tol = _pair_tolerance(a.rest, b.rest)
        for ring_a, ring_b in product((a.rest[0], a.rest[-1]), (b.rest[0], b.rest[-1])):
            if (np.ptp(ring_a, axis=0).max() <= tol or np.ptp(ring_b, axis=0).max() <= tol
                    or np.abs(ring_a[a.n] - ring_b[b.n]).max() > tol):
                continue
            why = (f"{a.n} and {b.n} chordwise panels a side" if a.n != b.n else
                   "their sections there differ (chord, twist, airfoil or plane: nodes up to "
                   f"{np.abs(ring_a - ring_b).max():.3g} m apart)")
            raise MeshError(f"'{a.name}' and '{b.name}' meet end to end at "
                            f"{np.round(ring_a[a.n], 4).tolist()} but cannot be joined: {why}; "
                            "the panel method joins surfaces only where their end sections are "
                            "equal node for node (give both the same airfoil, chord and twist "
                            "there and the same n_chord and chord spacing, or the sections to "
                            "one surface), or use the vortex lattice (fidelity 'vlm')")


def _pair_tolerance(ra: np.ndarray, rb: np.ndarray) -> float:
    """Nodes of two pieces' rings closer than this [m] are one node."""
    return _MERGE_TOL * max(np.ptp(ra.reshape(-1, 3), axis=0).max(),
                            np.ptp(rb.reshape(-1, 3), axis=0).max())


def _continued(a: _Part, b: _Part) -> _Part | None:
    """a and b as one piece where an end ring of a is an end ring of b, else None."""
    if a.n != b.n or a.rest.shape[1] != b.rest.shape[1]:
        return None
    tol = _pair_tolerance(a.rest, b.rest)
    for step_a, step_b in ((1, 1), (1, -1), (-1, 1)):   # which ends meet: tip-root, tip-tip,
        first, second = a.rest[::step_a], b.rest[::step_b]              # root-root
        if np.ptp(first[-1], axis=0).max() > tol and np.abs(first[-1] - second[0]).max() <= tol:
            one, two = a.rings[::step_a], b.rings[::step_b]
            seam = 0.5 * (one[-1] + two[0])
            return _Part(f"{a.name}+{b.name}", np.concatenate([one[:-1], seam[None], two[1:]]),
                         np.concatenate([first, second[1:]]), a.n)
    return None


def vortex_lattice(aircraft: Aircraft, n_chord: int | None = None, n_span: int | None = None,
                   deflections: Mapping[str, float] | None = None) -> Lattice:
    """The camber-surface lattice of ``aircraft`` (arguments as :func:`panel_mesh`)."""
    check_counts(n_chord, n_span)
    halves = half_deflections(aircraft, check_deflections(aircraft, deflections))
    pieces = [piece for surface in aircraft.surfaces
              for piece in _pieces(aircraft, surface, ("camber",), n_chord, n_span, halves,
                                   lattice=True)]
    grids = share_joint_rows([piece.grids["camber"] for piece in pieces],
                             [piece.rest["camber"] for piece in pieces])
    return Lattice(tuple(LatticeSurface(piece.name, grid, piece.strip_centre,
                                        *piece.chord_fractions, piece.camber)
                         for piece, grid in zip(pieces, grids)))


def share_joint_rows(grids: list[np.ndarray], rests: list[np.ndarray]) -> list[np.ndarray]:
    """Camber grids (M, N + 1, 3) of which an end row meets another's, undeflected (``rests``:
    leading- and trailing-edge nodes together, a surface continuing another), take there the
    mean of the two rows, each at its own chord fractions, so that the trailing legs laid along
    them coincide, deflected too (a flap continued over a dihedral break turns about two hinge
    axes).
    Apart, two surfaces' legs at a joint of different camber lines (other airfoils, or a left
    wing built towards -y, whose 'up' is down) part by up to the camber's height: a cambered
    right wing beside a symmetric left one, the two built from their common root, had CL
    0.3634 against AVL's 0.3744 (AVL, with a flat lattice, 0.3616 with the roots 1 mm apart);
    shared, 0.3751."""
    grids = [g.copy() for g in grids]
    for (a, end_a), (b, end_b) in combinations([(g, e) for g in range(len(grids))
                                                for e in (0, -1)], 2):
        rest_a, rest_b = rests[a][end_a], rests[b][end_b]
        tol = _pair_tolerance(rests[a], rests[b])
        if (a == b or np.ptp(rest_a, axis=0).max() <= tol
                or np.abs(rest_a[[0, -1]] - rest_b[[0, -1]]).max() > tol):
            continue
        row_a, row_b = grids[a][end_a].copy(), grids[b][end_b].copy()
        grids[a][end_a] = 0.5 * (row_a + _at_fractions(row_b, _chord_fractions(row_a)))
        grids[b][end_b] = 0.5 * (row_b + _at_fractions(row_a, _chord_fractions(row_b)))
    return grids


def _chord_fractions(row: np.ndarray) -> np.ndarray:
    """(K,) each point's position along the row's chord, leading edge 0, trailing edge 1."""
    chord = row[-1] - row[0]
    return (row - row[0]) @ chord / (chord @ chord)


def _at_fractions(row: np.ndarray, fractions: np.ndarray) -> np.ndarray:
    """(K', 3) the row's polyline at chord ``fractions`` (K',)."""
    own = _chord_fractions(row)
    return np.column_stack([np.interp(fractions, own, row[:, k]) for k in range(3)])


def camber_angles(grid: np.ndarray, strip_centre: np.ndarray, control_fraction: np.ndarray
                  ) -> np.ndarray:
    """(M - 1, N) [rad]: how far the camber line's tangent at each panel's control point turns
    from the panel's chord (positive towards the upper side), from the chordwise line of nodes
    (M, N + 1, 3) at each strip's centre, through a cubic spline, at the control points'
    ``control_fraction`` (M - 1, N) of their panels. A panel's own normal is that
    of its chord, the mean slope over the panel; the tangent at the control point is what
    thin-airfoil theory asks (AVL's normals): with the chord's slope a NACA 2412 strip's
    camber lift was 10 % low at 10 chordwise panels, converging at first order."""
    n_strips, n_chord = grid.shape[0] - 1, grid.shape[1] - 1
    out = np.zeros((n_strips, n_chord))
    if n_chord < 2:
        return out
    lines = (1.0 - strip_centre)[:, None, None] * grid[:-1] + strip_centre[:, None, None] * grid[1:]
    for j, line in enumerate(lines):
        chord = line[-1] - line[0]
        length = np.linalg.norm(chord)
        across = line[1:] - line[:-1]
        upward = np.cross(chord, grid[j + 1, 0] - grid[j, 0])      # as the panels' normals
        if length == 0.0 or np.linalg.norm(upward) == 0.0:
            continue
        e_c = chord / length
        e_n = upward - np.dot(upward, e_c) * e_c
        e_n /= np.linalg.norm(e_n)
        xi, eta = (line - line[0]) @ e_c, (line - line[0]) @ e_n
        if np.any(np.diff(xi) <= 0.0):
            continue
        x_cp = xi[:-1] + control_fraction[j] * np.diff(xi)
        tangent = CubicSpline(xi, eta).derivative()(x_cp)
        out[j] = np.arctan(tangent) - np.arctan((across @ e_n) / (across @ e_c))
    return out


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


def _assemble(parts: list[_Part], leading_edge_separation: bool, check: bool) -> SurfaceMesh:
    nodes_all, panels_all, comp_all, wake, sep = [], [], [], [], []
    offset_nodes = offset_panels = 0
    for c, part in enumerate(parts):
        rings, n = part.rings, part.n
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
        if leading_edge_separation:
            sep.append(_edges(side, node_of, chord, node_col=n, upper_col=n, lower_col=n - 1))
        nodes_all.append(nodes)
        panels_all.append(np.where(panels >= 0, panels + offset_nodes, -1))
        comp_all.append(np.full(len(panels), c))
        offset_nodes += len(nodes)
        offset_panels += len(panels)
    mesh = SurfaceMesh(np.concatenate(nodes_all), np.concatenate(panels_all),
                       np.concatenate(comp_all), tuple(p.name for p in parts),
                       _concat_edges(wake), _concat_edges(sep))
    return mesh.check() if check else mesh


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
