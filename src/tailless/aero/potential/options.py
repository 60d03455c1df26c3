"""Options the potential-flow fidelities share (the mesh resolution and the viscous
correction), the mesh counts for a budget of panels, and the memory check of a dense system."""

from __future__ import annotations

import functools
import math
import os
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ...errors import InputError, MeshError
from ...geometry.aircraft import Aircraft
from ...geometry.meshing import check_counts, lattice_size
from ...geometry.spacing import MAX_SPANWISE, is_count
from ..base import SolverOptions, option

SPAN_TRIES = 16     # spanwise counts tried up from one the sections cannot take
MIN_CHORDWISE = 6   # panels per side: room for the hinge lines of a control-rich station
DENSE_COPIES = 6    # N x N float64 arrays alive at the peak of a derivative set or trim (the base's
                    # influence matrices and LU, a nearby Mach number's or deflection's matrices
                    # on them; benchmarks/memory.py: 5.5 for the panel method and 5.0 for the
                    # lattice in sideslip, 3.0 and 5.1 mirrored, 1.4 for one mirrored solve);
                    # the panel method over an image plane adds its two image influences


@dataclass(frozen=True)
class PotentialFlowOptions(SolverOptions):
    """Resolution and viscous correction of a potential-flow solve."""

    resolution: ClassVar[tuple[str, ...]] = ("n_chord", "n_span", "panels")

    n_chord: int | None = option(None, "panels along each section's chord (per side for the "
                                       "panel method); None: each surface's own")
    n_span: int | None = option(None, "panels per half span; None: each surface's own")
    panels: int | None = option(None, "about this many panels in all (vortices for the "
                                      "lattice), the counts in the aircraft's own ratio; "
                                      "instead of n_chord and n_span")
    viscous: bool | float = option(False, "the zero-alpha drag correction of Park et al. "
                                          "(2017), Eqs. 20-24: False, True (estimated), or the "
                                          "drag increment dCD0 to add", flag="dcd0",
                                   type=float, flag_help="the drag increment dCD0 of the "
                                   "zero-alpha drag correction (Park et al. 2017, Eqs. 20-24)")

    def __post_init__(self):
        check_counts(self.n_chord, self.n_span)
        if self.panels is not None:
            if self.n_chord is not None or self.n_span is not None:
                raise InputError("panels", self.panels, "either panels or n_chord/n_span, not "
                                 "both")
            if not is_count(self.panels, 16):
                raise InputError("panels", self.panels, "an integer >= 16")
            check_system_size(self.panels, "panels")
        if not isinstance(self.viscous, bool) and self.viscous is not None:
            try:
                dcd0 = float(self.viscous)
            except (TypeError, ValueError):
                dcd0 = math.nan
            if not np.isfinite(dcd0) or dcd0 < 0:
                raise InputError("viscous", self.viscous, "True, False or a dCD0 >= 0")


def mesh_counts(aircraft: Aircraft, options: PotentialFlowOptions, per_strip: int
                ) -> tuple[int | None, int | None]:
    """(n_chord, n_span) of a solve: the counts given (None: the surfaces' own), or those for
    about ``options.panels`` panels, where each lattice panel makes ``per_strip`` of the
    solver's elements (2 for a closed panel mesh, 1 for a lattice); refuses a dense system
    that would not fit in memory."""
    n_chord, n_span = options.n_chord, options.n_span
    if n_chord is not None and n_span is not None:   # a lower bound, before meshing
        check_system_size(n_chord * n_span * per_strip,
                          f"panels of n_chord {n_chord} x n_span {n_span}")
    if options.panels is None:
        return n_chord, n_span
    return counts_for(aircraft, options.panels, per_strip)


def counts_for(aircraft: Aircraft, panels: int, per_strip: int) -> tuple[int, int]:
    """(n_chord, n_span) giving about ``panels`` elements, the chordwise count in the first
    surface's own ratio to the spanwise one (at least MIN_CHORDWISE). Spanwise counts the
    sections cannot take (AVL's surface-wide spacing putting two sections on one node: 5 strips
    over 5 sections, where 4 and 6 do) are stepped over."""
    surf = aircraft.surfaces[0]
    ratio = surf.n_chord / surf.n_span

    def chordwise(n_span: int) -> int:
        return max(MIN_CHORDWISE, int(round(ratio * n_span)))

    @functools.cache
    def count(n_span: int) -> tuple[int, int]:
        """(the first spanwise count from n_span up that the sections take, its panels)."""
        for n in range(n_span, n_span + SPAN_TRIES):
            try:
                return n, lattice_size(aircraft, chordwise(n), n) * per_strip
            except MeshError:
                continue
        raise InputError("panels", panels, f"a budget the sections allow: no spanwise count "
                         f"from {n_span} to {n_span + SPAN_TRIES - 1} reaches them all")

    lo, hi = 1, 2
    while count(hi)[1] < panels and hi < MAX_SPANWISE:
        lo, hi = hi, min(hi * 2, MAX_SPANWISE)
    while hi - lo > 1:
        mid = (lo + hi) // 2
        lo, hi = (mid, hi) if count(mid)[1] < panels else (lo, mid)
    best = min((count(lo), count(hi)), key=lambda c: abs(c[1] - panels))[0]
    return chordwise(best), best


def check_system_size(n: int, field: str, copies: int = DENSE_COPIES) -> None:
    """Refuse a dense system of ``n`` unknowns that would not fit in this machine's memory,
    ``copies`` N x N arrays at its peak."""
    try:
        memory = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (AttributeError, ValueError, OSError):
        return  # no sysconf (Windows): let numpy report it
    need = copies * 8 * n * n
    if need > memory:
        raise InputError(field, n, f"at most {math.isqrt(memory // (8 * copies)):,} "
                         f"unknowns on this machine: the dense system of {n:,} needs about "
                         f"{need / 1e9:.0f} GB, the machine has {memory / 1e9:.0f} GB")
