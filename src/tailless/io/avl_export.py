"""Export of an aircraft to an AVL geometry file (.avl; Drela & Youngren, AVL 3.x User Primer),
so that AVL itself can check our numbers on the same lattice.

Written: the header (title; Mach; iYsym 0, iZsym, Zsym; Sref Cref Bref; Xref Yref Zref; CDp) and a
SURFACE per surface (Nchord Cspace; all in COMPONENT 1, see :func:`_surface`), a SECTION at every
section, control edge and blend-zone edge of our own spanwise sampling with that interval's Nspan
Sspace (so AVL lays the same strips as our lattice), NACA or inline AIRFOIL coordinates (a section
inserted between two different airfoils gets their blend), CLAF where a section's lift-slope
factor is not 1, and CONTROL lines. A mirrored surface
whose controls all act on both sides is written once with YDUPLICATE (SgnDup = the duplicate sign);
one with one-sided controls (the ICE 101's elevons) as two SURFACEs, the left half listed from tip
to root so that its hinge vectors point along +y like the right half's (AVL deflects positively
about the hinge vector by the right-hand rule: trailing edge down on both halves, as tailless).
Kinds: a flap is AVL's Xhinge > 0; a leading-edge flap Xhinge < 0 with the gain's sign turned
(tailless puts its leading edge down for positive deflection, AVL up); an all-moving tip Xhinge = 0
with our hinge axis as XYZhvec (AVL tilts the normals of the whole chord about it, which is how its
linear model moves an all-moving surface). Spoilers have no AVL counterpart and are left out with a
warning. Limits are not AVL input. Mass properties go to the AVL mass file beside it.
"""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np

from ..atomic import write_atomic
from ..geometry.aircraft import Aircraft, ControlSurface
from ..geometry.airfoils import Airfoil
from ..geometry.meshing import lattice_junctions
from ..geometry.stations import (SurfaceStations, lift_slope_factors, sample_surface,
                        span_intervals)
from .avl_mass import avl_mass_text

_COORDINATES = 0.5 * (1.0 - np.cos(np.linspace(0.0, math.pi, 41)))   # blended-airfoil x/c


def avl_text(aircraft: Aircraft) -> str:
    """The AVL input file of ``aircraft`` (module docstring)."""
    ref = aircraft.reference
    lines = [aircraft.name, "#Mach", f"{aircraft.mach:g}", "#IYsym IZsym Zsym",
             f"0 {aircraft.z_symmetry} {aircraft.z_symmetry_plane:g}", "#Sref Cref Bref",
             f"{ref.area:.9g} {ref.chord:.9g} {ref.span:.9g}", "#Xref Yref Zref",
             " ".join(f"{v:.9g}" for v in ref.point), "#CDp", f"{aircraft.cdp:g}"]
    for control in aircraft.controls:
        if control.kind == "spoiler":
            warnings.warn(f"AVL export: spoiler '{control.name}' has no AVL counterpart; left "
                          "out", stacklevel=2)
    for surface in aircraft.surfaces:
        controls = [c for c in aircraft.controls
                    if c.surface == surface.name and c.kind != "spoiler"]
        one_sided = any(c.side != "both" for c in controls)
        # our lattice's stations and their intervals (spoiler edges among them), which the
        # SECTIONs reproduce
        junctions = lattice_junctions(aircraft, surface.name)
        stations = sample_surface(surface, aircraft.controls, junctions=junctions)
        intervals = span_intervals(surface, tuple(c for c in aircraft.controls
                                                  if c.surface == surface.name),
                                   junctions=junctions)
        halves = ((("right", surface.name), ("left", f"{surface.name}_left"))
                  if surface.mirrored and one_sided else
                  (("both" if surface.mirrored else "right", surface.name),))
        for half, name in halves:
            lines += _surface(stations, intervals, controls, half, name)
    return "\n".join(lines) + "\n"


def write_avl(aircraft: Aircraft, path: str | Path) -> Path:
    """Write :func:`avl_text` to ``path``, and the aircraft's mass properties, if it has them,
    to the AVL mass file of the same name beside it (where AVL looks for it)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    write_atomic(path, avl_text(aircraft))
    if aircraft.mass is not None:
        write_atomic(path.with_suffix(".mass"), avl_mass_text(aircraft.mass, aircraft.name))
    return path


def _surface(st: SurfaceStations, intervals: list, controls: list[ControlSurface], half: str,
             name: str) -> list[str]:
    """SURFACE block lines for one half ("right": as defined, "left": its mirror image) or both
    (YDUPLICATE), a SECTION at each end of the stations' ``intervals``. Every surface is
    COMPONENT 1: AVL smooths the vortices of one component seen from another with a core
    (two strip widths by default), which tailless does not; in one component AVL solves the
    lattice tailless solves (halves joined at their root, a winglet on its wing)."""
    surface = st.surface
    resolution = f"{surface.n_chord} {surface.chord_spacing:g}"
    ends = np.concatenate([[0], np.cumsum([iv[2] for iv in intervals])])
    if half != "left" and all(iv[4] is not None for iv in intervals):
        # AVL lays a surface-wide Nspan as our span_nodes="whole" does (its section counts
        # are then not read); a left half, listed tip to root, keeps per-interval counts
        resolution += f" {int(ends[-1])} {surface.span_spacing:g}"
    lines = ["", "#" + "=" * 60, "SURFACE", name, "#Nchord Cspace [Nspan Sspace]", resolution,
             "COMPONENT", "1"]
    if half == "both":
        lines += ["YDUPLICATE", f"{surface.mirror_plane_y:.9g}"]
    hinges = [_hinge_line(st, c) for c in controls]
    rows = []
    for k, j in enumerate(ends):
        le = surface.mirror_image(st.leading_edge[j]) if half == "left" else st.leading_edge[j]
        n, spacing = (intervals[k][2], intervals[k][3]) if k < len(intervals) else (0, 0.0)
        rows.append((j, le, n, spacing))
    if half == "left":   # tip to root: each interval's counts move to its new first section,
        # its spacing reversed (AVL's negative Sspace turns a sine spacing round)
        counts = [(r[2], -r[3] if r[3] else 0.0) for r in rows[:-1]][::-1] + [(0, 0.0)]
        rows = [r[:2] + c for r, c in zip(rows[::-1], counts)]
    for j, le, n, spacing in rows:
        lines += ["#Xle Yle Zle Chord Ainc Nspan Sspace", "SECTION",
                  f"{le[0]:.9g} {le[1]:.9g} {le[2]:.9g} {st.chord[j]:.9g} "
                  f"{math.degrees(st.twist[j]):.9g} {n} {spacing:g}"]
        lines += _airfoil(_station_airfoil(st, j))
        lines += _lift_slope_factor(st, j)
        here = {}   # one CONTROL line per control: parts of one meet at a shared section
        for c, hinge in zip(controls, hinges):
            if _acts(c, half) and c.span[0] - 1e-9 <= st.s[j] <= c.span[1] + 1e-9:
                here.setdefault(c.name, _control_line(c, hinge, j, half))
        lines += list(here.values())
    return lines


def _acts(control: ControlSurface, half: str) -> bool:
    return half == "both" or control.side in (half, "both")


def _station_airfoil(st: SurfaceStations, j: int) -> Airfoil:
    """The airfoil at station j: its section's, or between two different ones their blend as
    the stations blend it (camber and thickness interpolated)."""
    sections, k, f = st.surface.sections, st.section[j], st.weight[j]
    a, b = sections[k].airfoil, sections[min(k + 1, len(sections) - 1)].airfoil
    if f < 1e-12 or a == b:
        return a
    if f > 1 - 1e-12:
        return b
    x = _COORDINATES
    upper = np.column_stack([x, st.section_z(j, x, "upper")])[::-1]
    lower = np.column_stack([x, st.section_z(j, x, "lower")])[1:]
    return Airfoil(kind="coordinates", points=tuple(map(tuple, np.vstack([upper, lower]))),
                   name=f"{a.name} / {b.name} blend")


def _lift_slope_factor(st: SurfaceStations, j: int) -> list[str]:
    """CLAF at station j where it is not 1: its section's, or the blend of two as the lattice
    blends it (:func:`~tailless.geometry.stations.lift_slope_factors`)."""
    factor = float(lift_slope_factors(st.surface, st.section[j:j + 1], st.weight[j:j + 1])[0])
    return [] if abs(factor - 1.0) < 1e-12 else ["CLAF", f"{factor:.9g}"]


def _airfoil(airfoil: Airfoil) -> list[str]:
    if airfoil.kind == "flat":
        return []
    if airfoil.kind == "naca4":
        return ["NACA", airfoil.naca]
    return ["AIRFOIL"] + [f"{x:.7f} {y:.7f}" for x, y in airfoil.points]


def _hinge_line(st: SurfaceStations, control: ControlSurface):
    """(end points (2, 3) [m] of the control's hinge line on the chord lines at its span ends,
    the hinge chord fraction (M,) at every station along that straight line): AVL's Xhinge is
    a fraction of the chord line, and the control's hinge fractions are its values at the
    ends (and, at a pointed station, where the line has no chord to be a fraction of, the
    fraction between them)."""
    j0, j1 = (int(np.argmin(np.abs(st.s - e))) for e in control.span)
    ends = np.array([st.leading_edge[j] + [h * st.chord[j] * math.cos(st.twist[j]), 0.0, 0.0]
                     for j, h in zip((j0, j1), control.hinge)])
    t = (st.s - st.s[j0]) / (st.s[j1] - st.s[j0])
    x_axis = ends[0, 0] + t * (ends[1, 0] - ends[0, 0])
    length = st.chord * np.cos(st.twist)
    pointed = length <= 0.0
    between = control.hinge[0] + t * (control.hinge[1] - control.hinge[0])
    return ends, np.where(pointed, between, (x_axis - st.leading_edge[:, 0])
                          / np.where(pointed, 1.0, length))


def _control_line(control: ControlSurface, hinge, j: int, half: str) -> str:
    """CONTROL name gain Xhinge XYZhvec SgnDup at station j; ``hinge``: :func:`_hinge_line`."""
    ends, fractions = hinge
    gain = control.gain
    if half == "left" and control.side == "both":
        gain *= control.duplicate_sign
    axis = "0 0 0"
    if control.kind == "all_moving_tip":
        x_hinge = 0.0
        vector = ends[1] - ends[0]
        if half == "left":   # the mirrored axis, turned to point along +y as the right half's
            vector = vector * np.array([-1.0, 1.0, -1.0])
        axis = " ".join(f"{v:.9g}" for v in vector)
    else:
        x_hinge = float(fractions[j])
        if control.kind == "leading_edge_flap":
            x_hinge, gain = -x_hinge, -gain
    return f"CONTROL\n{control.name} {gain:.9g} {x_hinge:.9g} {axis} {control.duplicate_sign}"
