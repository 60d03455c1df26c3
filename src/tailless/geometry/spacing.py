"""Node distributions on [0, 1] by AVL's spacing parameter.

 3 equal, 2 sine (nodes bunched at the start), 1 cosine (bunched at both ends), 0 equal,
-1 cosine, -2 -sine (bunched at the end), -3 equal; values in between blend the two neighbours
linearly, as in AVL (Drela & Youngren, AVL User Primer, "SURFACE" keyword).
"""

from __future__ import annotations

import numbers

import numpy as np

from ..errors import InputError


def spaced(n: int, parameter: float = 1.0) -> np.ndarray:
    """n + 1 increasing node fractions from 0 to 1 for n intervals."""
    _check(n, parameter)
    t = np.linspace(0.0, 1.0, int(n) + 1)
    equal = t
    cosine = 0.5 * (1.0 - np.cos(np.pi * t))
    sine = 1.0 - np.cos(0.5 * np.pi * t) if parameter >= 0 else np.sin(0.5 * np.pi * t)
    x = _blend(parameter, equal, cosine, sine)
    x[0], x[-1] = 0.0, 1.0
    return x


def lattice_chord_points(n: int, parameter: float = 1.0, lift_slope_factor=1.0
                         ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """AVL's chordwise rule for a vortex lattice of n panels (its CSPACER, AVL 3.40): the chord
    is cut into 4n sub-steps of equal, cosine or sine spacing (blended by ``parameter`` as in
    :func:`spaced`) and panel i has its leading node, bound vortex and control point at the
    sub-points 4i, 4i + 1 and 4i + 1 + 2 CLAF (4i + 3 for AVL's default CLAF 1). Cosine steps
    are equal steps pi / (4n + 2) in the angle theta of x = (1 - cos theta) / 2 starting one
    step in; in 2-D these make the lift and moment of a flat plate, inclined or pitching, exact
    at any n >= 2 (the pitching plate's moment about c/4 is -pi/8 = -0.3927; the quarter and
    three-quarter points of cosine-spaced panels give -0.2945 / -0.3555 / -0.3828 at n = 2 / 4
    / 8). Sine steps are (pi / 2) / (4n + 1) in x = 1 - cos theta (or sin theta for negative
    parameters).
    ``lift_slope_factor``: AVL's CLAF (a number, or an array of them, one per strip), which
    scales the lift slope: in 2-D a vortex with its control point a distance d behind gives
    c_l = 4 pi (d / c) alpha, 2 pi at AVL's d = c / 2. Returns (nodes (n + 1,) from 0 to 1,
    vortices (n,), control points (n,), or (..., n) for an array of factors) as chord
    fractions.
    """
    _check(n, parameter)
    i = np.arange(int(n), dtype=float)
    factor = np.asarray(lift_slope_factor, dtype=float)[..., None]

    def at(sub):
        """Chord fractions of sub-points ``sub`` (any shape)."""
        equal = sub / (4 * n)
        cosine = 0.5 * (1.0 - np.cos((sub + 1) * np.pi / (4 * n + 2)))
        step = 0.5 * np.pi / (4 * n + 1)
        sine = 1.0 - np.cos((sub + 1) * step) if parameter >= 0 else np.sin(sub * step)
        return _blend(parameter, equal, cosine, sine)
    nodes = np.append(at(4 * i), 1.0)
    nodes[0] = 0.0
    return nodes, at(4 * i + 1), at(4 * i + 1 + 2 * factor)


MAX_CHORDWISE = 400   # panels a side along a chord: beyond, a lattice or mesh of one surface is
MAX_SPANWISE = 2000   # past what any dense solve here takes (23,000 unknowns), so refused first


def is_count(n, minimum: int = 1) -> bool:
    """Whether ``n`` is a whole number (not a bool, string or NaN) of at least ``minimum``."""
    return (not isinstance(n, bool) and isinstance(n, numbers.Real) and bool(np.isfinite(n))
            and int(n) == n and n >= minimum)


def _check(n: int, parameter: float) -> None:
    if not is_count(n):
        raise InputError("panel count", n, "an integer >= 1")
    if not -3.0 <= parameter <= 3.0:
        raise InputError("spacing parameter", parameter, "a value in [-3, 3] (AVL convention)")


def _blend(parameter: float, equal, cosine, sine):
    """AVL's linear blend of the equal, cosine and sine distributions by |parameter|."""
    a = abs(parameter)
    if a <= 1.0:
        return (1 - a) * equal + a * cosine
    if a <= 2.0:
        return (2 - a) * cosine + (a - 1) * sine
    return (3 - a) * sine + (a - 2) * equal
