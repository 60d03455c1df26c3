"""The unsteady lattice's free wake: vortex rings behind each trailing edge whose corners move
with the local flow, the relative wind plus the velocity that the body and the wake induce
there (force-free, to first order in the step).

Line 1 of the wake, SHED of a step's flight behind the trailing edge along the mean wind, is
fixed to the body (it closes the Kutta ring, trailing edge to line 1, whose influence is in the
body's factorized matrix); at the end of each step every line moves by its nodes' local
velocity times dt (explicit Euler, Katz & Plotkin sec. 13.12) and becomes the next line back,
and a new line 1 is laid. Ring r, between lines r and r + 1, has the trailing-edge circulation
shed r steps before; the oldest ring's back is the starting vortex. With the nodes moved by the
mean wind alone, the rings lie where the prescribed wake's lines lie and the run is the
prescribed wake's (``tests/validation/test_unsteady.py``, to round-off).

The wake's segments are regularized (van Garrel's core,
:func:`~..kernels.core_segments_velocity`, core radius ``core`` [m]), so that nodes passing
close to each other do not throw each other out. The sums over the body's and the wake's
segments go by the treecode (:mod:`..kernels.treecode`, opening ratio ``theta``; None: direct
sums, O(nodes x segments) a step).
Coordinates: nodes physical, the kernels in the lattice's Prandtl-Glauert-stretched frame, their
x velocities divided by beta.
"""

from __future__ import annotations

import numpy as np

from .. import kernels
from ..potential.compressibility import stretch

CORE = 0.25   # default core radius, in a step's flight: a quarter of the lines' first spacing
THETA = 0.25  # the treecode's opening ratio (cell radius over distance) at the wake's nodes:
              # on a 19,000-segment wavy sheet 8.6e-4 of the largest velocity, 13 times faster
              # than direct sums
THETA_BODY = 0.1   # and at the body's points, whose loads it sets (5.6e-5 there, 4 times
                   # faster; at 0.25 an AR-4 start's CL strays 0.3 % from direct sums, at 0.1
                   # 0.03 %)


class FreeWake:
    """The free wake of ``body`` (a :class:`~.unsteady.RingLattice`), ``core`` [m] its
    segments' core radius (default CORE steps' flight), ``theta`` the treecode's opening ratio
    at its nodes (THETA_BODY / THETA of it at the body's points; None: direct sums)."""

    def __init__(self, body, core: float | None = None, theta: float | None = THETA):
        self.body, self.theta = body, theta
        self.theta_body = None if theta is None else THETA_BODY * theta / THETA
        self.core = CORE * float(np.linalg.norm(body.wake_step)) if core is None else core
        self.te = [surf.grid[:, -1].copy() for surf in body.lattice.surfaces]   # physical
        self.first = [te + body.first_offset * body.wake_step for te in self.te]
        self.lines = [line[None] for line in self.first]     # per surface (n, m + 1, 3)

    def segments(self, shed: np.ndarray, n: int, kutta: bool = False
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(a, b, gamma) stretched: the segments of the rings between the wake's lines at step
        ``n`` (lines 1 .. n), ring r with ``shed[n - r]`` (S,) (none at step 1); ``kutta``:
        with the Kutta rings' backs on line 1 (minus ``shed[n]``)."""
        starts, ends, strengths, strip = [], [], [], 0
        for lines in self.lines:
            count, nodes = lines.shape[0], lines.shape[1]
            m = nodes - 1
            rings = shed[n - np.arange(1, count), strip:strip + m]          # (count - 1, m)
            strip += m
            padded = np.zeros((count + 1, m))
            padded[1:count] = rings
            span = padded[1:] - padded[:-1]                                  # (count, m)
            if kutta:
                span[0] -= shed[n, strip - m:strip]
            side = np.zeros((count - 1, m + 2))
            side[:, 1:-1] = rings
            along = side[:, :-1] - side[:, 1:]                               # (count - 1, m + 1)
            starts += [lines[:, :-1].reshape(-1, 3), lines[:-1].reshape(-1, 3)]
            ends += [lines[:, 1:].reshape(-1, 3), lines[1:].reshape(-1, 3)]
            strengths += [span.ravel(), along.ravel()]
        beta = self.body.beta
        return (stretch(np.concatenate(starts), beta), stretch(np.concatenate(ends), beta),
                np.concatenate(strengths))

    def induced(self, points_s: np.ndarray, shed: np.ndarray, n: int, core: float = 0.0,
                kutta: bool = False, theta: float | None = None) -> np.ndarray:
        """(M, 3) stretched velocity the wake's rings at step ``n`` (``kutta``: with the Kutta
        rings' backs) induce at stretched points, regularized by ``core`` [m] (at the body's
        points unregularized, 0, as the body's matrix has line 1, where the first ring's front
        and the Kutta ring's back meet), summed by the treecode with opening ratio ``theta``
        (None: directly)."""
        a, b, gamma = self.segments(shed, n, kutta)
        if not len(gamma) or not gamma.any():
            return np.zeros((len(points_s), 3))
        return kernels.core_segments_velocity(points_s, a, b, gamma, core, theta)

    def convect(self, strength: np.ndarray, shed: np.ndarray, n: int, wind) -> float:
        """Move every line by its nodes' velocity (:meth:`velocity`) times dt, then lay a new
        line 1. Returns the largest induced speed at a node [m/s] (a blown-up wake shows in
        it)."""
        nodes = np.concatenate([lines.reshape(-1, 3) for lines in self.lines])
        flow, induced = self.velocity(nodes, strength, shed, n, wind)
        moved = nodes + flow * self.body.dt
        out, start = [], 0
        for first, lines in zip(self.first, self.lines):
            size = lines.shape[0] * lines.shape[1]
            out.append(np.concatenate([first[None], moved[start:start + size].reshape(
                lines.shape)]))
            start += size
        self.lines = out
        return float(np.sqrt((induced**2).sum(axis=1)).max(initial=0.0))

    def velocity(self, nodes: np.ndarray, strength: np.ndarray, shed: np.ndarray, n: int,
                 wind) -> tuple[np.ndarray, np.ndarray]:
        """(flow, induced) (N, 3) [m/s] at physical ``nodes`` at step ``n`` (after its solve:
        the body's bound strengths ``strength`` (P,), trailing-edge circulation ``shed[n]``):
        ``wind(points)`` the relative wind, plus the velocity induced by the body's rings and
        the Kutta rings' sides (the body's horseshoes less line 1's legs with the trailing-edge
        circulation: those legs cancel behind line 1, and the trailing edge carries no vortex,
        as it must) and by the wake's rings with the Kutta rings' backs, regularized: each
        segment of line 1 (the Kutta ring's back and the first ring's front) on one kernel."""
        at = stretch(nodes, self.body.beta)
        body, sides = self.body_segments(strength)
        wake = self.segments(shed, n, kutta=True)
        a, b, gamma = (np.concatenate([body[k], sides[k], wake[k]]) for k in range(3))
        core = np.r_[np.zeros(len(body[2])), np.full(len(sides[2]) + len(wake[2]), self.core)]
        induced = kernels.core_segments_velocity(at, a, b, gamma, core, self.theta)
        induced[:, 0] /= self.body.beta
        return wind(nodes) + induced, induced

    def body_segments(self, strength: np.ndarray) -> tuple[tuple, tuple]:
        """((a, b, gamma), (a, b, gamma)) stretched: the body's horseshoes with bound strengths
        ``strength`` (P,) as finite segments, and the Kutta rings' sides. The first: the
        bound vortices and the legs along the lattice's chordwise lines to the trailing edge
        (each segment the strengths of the horseshoes whose legs pass it: out aft from a bound
        vortex's end, in from aft to its start); the second: the legs on from each
        trailing-edge node to line 1, where line 1's horseshoes, whose legs would cancel them
        from there on, begin (the rest of the Kutta rings, their backs on line 1, are with the
        wake's segments)."""
        rows, is_te, at_a, at_b = self.body.legs
        passing = np.zeros(len(rows))
        np.add.at(passing, at_b, strength)
        np.add.at(passing, at_a, -strength)
        ends = np.flatnonzero(is_te)
        starts = np.r_[0, ends[:-1] + 1]
        carried = np.cumsum(passing)
        carried -= np.repeat(np.r_[0.0, carried[ends[:-1]]], ends - starts + 1)   # per line
        inner = np.flatnonzero(~is_te)
        body = (np.concatenate([rows[at_a], rows[inner]]),
                np.concatenate([rows[at_b], rows[inner + 1]]),
                np.concatenate([strength, carried[inner]]))
        first = stretch(np.concatenate(self.first), self.body.beta)    # the nodes of line 1
        return body, (rows[ends], first, carried[ends])

    def snapshot_lines(self) -> list[np.ndarray]:
        """The physical wake lines per surface, the trailing edge first (for the snapshots)."""
        return [np.concatenate([te[None], lines]) for te, lines in zip(self.te, self.lines)]
