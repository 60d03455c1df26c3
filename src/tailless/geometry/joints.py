"""Joints: where one surface continues another (an AVL file's inner and outer wing, a winglet
built as a surface of its own, a left and a right wing from one root).

Such ends are found on the undeflected geometry (an end section of each, the same node for
node; :meth:`~tailless.geometry.aircraft.Aircraft.joint_directions` lays the two in one
plane). The panel mesh joins the two pieces into one closed component, without the two end
caps that would stand face to face there, and refuses ends that meet but differ; the vortex
lattice lays the two end rows on one line (their mean where they are equal node for node, the
flat chord faded into each surface where they differ), so that the trailing legs laid along
them coincide, and keeps each surface's own normals (:func:`share_joint_rows`).
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import combinations, permutations, product

import numpy as np

from ..errors import MeshError

JOINT_TOL = 1e-9   # end nodes closer than this times the two pieces' size are one
BLEND = 10.0        # a joint's shared rows fade into each surface over this many times the
FADE_CHORDS = 0.25  # distance they move undeflected, and over this many chords at least (so
                    # that what a deflection moves fades over a length of its own: linear in it)


@dataclass(frozen=True)
class Part:
    """One closed piece of the panel mesh: rings (M, 2N, 3) of nodes per span station
    (trailing edge, lower surface to the leading edge, upper surface back), the same
    undeflected, N, the leading edge's index in a ring, and whether its first and last rings
    are free tips (not a surface's root, where it may stand on another)."""

    name: str
    rings: np.ndarray
    rest: np.ndarray
    n: int
    tips: tuple[bool, bool] = (True, True)


def join_end_to_end(parts: list[Part]) -> list[Part]:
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


def check_unjoined_ends(parts: list[Part]) -> None:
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
    return JOINT_TOL * max(np.ptp(ra.reshape(-1, 3), axis=0).max(),
                            np.ptp(rb.reshape(-1, 3), axis=0).max())


def _continued(a: Part, b: Part) -> Part | None:
    """a and b as one piece where an end ring of a is an end ring of b, else None."""
    if a.n != b.n or a.rest.shape[1] != b.rest.shape[1]:
        return None
    tol = _pair_tolerance(a.rest, b.rest)
    for step_a, step_b in ((1, 1), (1, -1), (-1, 1)):   # which ends meet: tip-root, tip-tip,
        first, second = a.rest[::step_a], b.rest[::step_b]              # root-root
        if np.ptp(first[-1], axis=0).max() > tol and np.abs(first[-1] - second[0]).max() <= tol:
            one, two = a.rings[::step_a], b.rings[::step_b]
            seam = 0.5 * (one[-1] + two[0])
            return Part(f"{a.name}+{b.name}", np.concatenate([one[:-1], seam[None], two[1:]]),
                        np.concatenate([first, second[1:]]), a.n,
                        (a.tips[::step_a][0], b.tips[::step_b][-1]))
    return None


def share_joint_rows(grids: list[np.ndarray], rests: list[np.ndarray]
                     ) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """Camber grids (M, N + 1, 3) of which an end row meets another's, undeflected (``rests``:
    the leading-edge nodes together and the chords equal, a surface continuing another), laid
    so that the trailing legs laid along the two end rows coincide. Where the two rows are
    equal node for node (a surface continuing another), both take their mean, deflected (a flap
    continued over a dihedral break turns about two hinge axes), as one surface would. Where
    they differ (other sections or chordwise panels), each end row becomes the flat chord from
    the common leading edge along +x (AVL's lattice, which keeps twist, camber and deflections
    in its normals alone), whatever the two sections' twists, camber lines or deflections.
    Each surface's move from its own row fades linearly to nothing along the span from the
    joint, over BLEND times its size undeflected and at least FADE_CHORDS chords (at most half
    the surface's span); each moves along its own normal (its camber's height, its twist),
    which bends a surface where a move along its span would squeeze its end strip. The lattice
    takes its panels' normals from the surfaces' own grids
    (:class:`~tailless.geometry.mesh.LatticeSurface` ``own_grid``), so that the shared rows
    move the vortices, not the flow-tangency condition: returned are the shared grids and the
    surfaces' own (equal sections' means in, the flat chords not).
    A twisted, reflexed wing tip beside a flat winglet root parts by 4 mm, more than the 2 mm of
    a cosine-spaced tip strip: their mean in the end rows alone turned that strip on edge (a
    Zagi-style wing: CL_alpha 0.16 against AVL's 4.38 /rad), and the mean faded into both moved
    the winglet's root strip up its span onto the wing's legs (CL 479).
    Apart, two surfaces' legs at a joint of different camber lines (other airfoils, or a left
    wing built towards -y, whose 'up' is down) part by up to the camber's height: a cambered
    right wing beside a symmetric left one, the two built from their common root, had CL
    0.3634 apart against AVL's 0.3744 (0.3751 with the rows' mean)."""
    moved = [np.zeros_like(g) for g in grids]    # the means of equal sections
    flattened = [np.zeros_like(g) for g in grids]
    for (a, end_a), (b, end_b) in combinations([(g, e) for g in range(len(grids))
                                                for e in (0, -1)], 2):
        rest_a, rest_b = rests[a][end_a], rests[b][end_b]
        tol = _pair_tolerance(rests[a], rests[b])
        chords = [np.linalg.norm(r[-1] - r[0]) for r in (rest_a, rest_b)]
        if (a == b or np.ptp(rest_a, axis=0).max() <= tol
                or np.abs(rest_a[0] - rest_b[0]).max() > tol or abs(chords[0] - chords[1]) > tol):
            continue
        if rest_a.shape == rest_b.shape and np.abs(rest_a - rest_b).max() <= tol:
            # rows equal node for node: their mean, deflected, in the end rows alone (as one
            # surface would be)
            row_a, row_b = grids[a][end_a], grids[b][end_b]
            moved[a][end_a] += 0.5 * (_at_fractions(row_b, _chord_fractions(row_a)) - row_a)
            moved[b][end_b] += 0.5 * (_at_fractions(row_a, _chord_fractions(row_b)) - row_b)
            continue
        for k, end, rest in ((a, end_a, rest_a), (b, end_b, rest_b)):
            flat = rest[0] + np.outer(_chord_fractions(rest) * chords[0], [1.0, 0.0, 0.0])
            size = np.linalg.norm(flat - rest, axis=1).max()
            span_first = grids[k][::-1] if end == -1 else grids[k]
            fade = _fade(span_first, max(BLEND * size, FADE_CHORDS * chords[0]))
            flattened[k] += ((fade[::-1] if end == -1 else fade)[:, None, None]
                             * (flat - grids[k][end])[None])
    own = [g + m for g, m in zip(grids, moved)]
    return [g + f for g, f in zip(own, flattened)], own


def _fade(grid: np.ndarray, length: float) -> np.ndarray:
    """(M,) 1 at the grid's first row, falling linearly to 0 at ``length`` [m] along the span
    (the leading edge's path from that row; at most half that path) and 0 beyond."""
    le = grid[:, 0]
    along = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(le, axis=0), axis=1))])
    length = min(length, 0.5 * along[-1])
    if length <= 0.0:
        return (along == 0.0).astype(float)
    return np.clip(1.0 - along / length, 0.0, 1.0)


def _chord_fractions(row: np.ndarray) -> np.ndarray:
    """(K,) each point's position along the row's chord, leading edge 0, trailing edge 1."""
    chord = row[-1] - row[0]
    return (row - row[0]) @ chord / (chord @ chord)


def _at_fractions(row: np.ndarray, fractions: np.ndarray) -> np.ndarray:
    """(K', 3) the row's polyline at chord ``fractions`` (K',)."""
    own = _chord_fractions(row)
    return np.column_stack([np.interp(fractions, own, row[:, k]) for k in range(3)])
