"""Sampling of one lifting surface (the half as defined, before mirroring) at span stations.

The mesh builders and the control-surface deflection share this sampling: spanwise stations
(section breaks and control-surface edges always among them), the local leading edge, chord,
twist, spanwise and normal directions, and chordwise node fractions per station, with a node put
on every hinge line that crosses the station.

A point at chord fraction xc of station j lies at
``LE_j + R_j (xc c_j x + c_j z(xc) n_j)``, where x is the geometry x axis, n_j the section's
"up" direction (normal to the chord, in the plane normal to the span direction), z the
camber (camber surface) or camber +- half thickness (upper / lower surface), and R_j the twist
rotation about the span direction s_j (positive nose up). Thickness is laid off normal to the
chord, not to the camber line (the difference is second order in camber times thickness).

Control side edges. A deflected part cannot meet the fixed surface at one station without
folding the panels between (near a thin trailing edge the deflected upper surface drops below the
fixed lower one). So each side edge of a control that is not a root or tip has a blend zone of
width ``BLEND_FRACTION`` x semispan centred on the edge, meshed with equally spaced stations
(``blend_panels``: one per 20 deg of the control's largest deflection limit, at least 2; half
of them each side of the edge), across
which the deflection ramps smoothly from full to zero: a short fairing, watertight, with every
station a rigidly rotated section. :func:`control_weight` gives that ramp. Centred, it deflects
as much of the span as the nominal edge does (the ramp is antisymmetric about it): the
lattice's control derivatives of the ICE 101 lie within 0.7 % (elevon), 0.9 % (all-moving tip)
and 2 % (leading-edge flap) of AVL's, where a zone laid on the fixed side would add half its
width to every edge and 11, 18 and 12 %. A root or tip where another surface's end section
stands (a winglet on the tip: :meth:`~tailless.geometry.aircraft.Aircraft.junctions`) is such
an edge too, but with nothing beyond it: there the zone lies inside the control's span and the
ramp ends at zero on the junction, so the two surfaces stay joined (a flying wing's elevon
deflected to its tip would move its trailing legs 4 mm off the winglet's root, 1 to 2 mm from
the winglet's first control points, and halve Cm_delta against AVL's). The vortex lattice
ramps only where the two end sections differ in leading edge or chord; where they match it
gives the two end rows their mean (:mod:`~tailless.geometry.joints`), and the elevon's lift
stays within 1.1 % of AVL's. A control
the other surface continues (the same name up to the junction, as a flap over an inner and an
outer wing) is not ramped, nor is an edge where
another part of the same control continues it (:func:`continued_ends`: an AVL control whose
hinge line bends is one part per straight stretch); the station there takes the later part's
turn.

Joints. Each section is laid in the plane normal to its span direction: the surface's own at a
root or tip, the bisector of the two neighbouring segments at an interior section, and the
bisector of the two surfaces' directions at a junction with one other surface, so that the two
end sections coincide (the panel mesh then joins the surfaces into one closed piece; square to
each surface's own direction, the cambered end sections of an inner and an outer wing with a
dihedral break would stand apart, and the lattice's CL 6.6 % above AVL's). Between sections
the lattice's stations lie square to their interval (the bisector only at the section itself):
a cambered wing's lattice with a winglet at its tip is then within 0.02 % (CL) and 0.1 % (Cm)
of AVL's. The panel mesh's stations turn from the interval's plane to a section's within one
chord of it (half the interval at most), so that a thick surface turning 90 deg into a winglet
stays unfolded, and an AVL round trip, which adds sections, moves small lateral coefficients
of random wings by 5 % at most.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from ..errors import MeshError
from .aircraft import ControlSurface, LiftingSurface
from .spacing import lattice_chord_points, spaced

Side = Literal["camber", "upper", "lower"]
_X = np.array([1.0, 0.0, 0.0])
BLEND_FRACTION = 0.04   # blend-zone width / semispan at each interior control side edge
_TOL = 1e-9
BREAK_TOL = 1e-6   # span breaks closer than this times the half span are one
HINGE_TOL = 1e-9   # hinge lines at a station closer than this chord fraction are one


def blend_panels(control: ControlSurface) -> int:
    """Equal stations across one blend zone: one per 20 deg of the largest limit, >= 2."""
    return max(2, int(np.ceil(np.degrees(max(abs(v) for v in control.limits)) / 20.0)))


Joined = tuple[bool, bool]   # (root, tip): the control ramps to zero at a junction there
Junctions = tuple[frozenset | None, frozenset | None]   # Aircraft.junctions of a surface


def ramped_ends(control: ControlSurface, junctions: Junctions) -> Joined:
    """Whether ``control`` meets a junction at its surface's root and tip that it does not
    continue across (:meth:`~tailless.geometry.aircraft.Aircraft.junctions`)."""
    return tuple(end is not None and control.name not in end for end in junctions)


def continued_ends(control: ControlSurface, controls) -> Joined:
    """Whether another part of the same control on the same surface and side continues
    ``control`` from its start and from its end (an AVL CONTROL listed on three sections is
    two parts, one per section interval, each with its own straight hinge line)."""
    others = [c for c in controls if c is not control and c.name == control.name
              and c.surface == control.surface and c.sides & control.sides]
    return (any(abs(c.span[1] - control.span[0]) <= _TOL for c in others),
            any(abs(c.span[0] - control.span[1]) <= _TOL for c in others))


def blend_zones(control: ControlSurface, semispan: float, joined: Joined = (False, False),
                continued: Joined = (False, False)) -> list[tuple[float, float, float]]:
    """The (start, end) span intervals [m] of a control's blend zones and the share of the
    zone's stations each side of its edge holds (1/2 centred, 1 at a joined end; none at an
    end another part continues; module docstring)."""
    width = BLEND_FRACTION * semispan
    s0, s1 = control.span
    zones = []
    if s0 > _TOL and not continued[0]:
        zones.append((max(0.0, s0 - 0.5 * width), s0 + 0.5 * width, 0.5))
    elif joined[0] and not continued[0]:
        zones.append((s0, min(s1, s0 + width), 1.0))
    if s1 < semispan - _TOL and not continued[1]:
        zones.append((s1 - 0.5 * width, min(semispan, s1 + 0.5 * width), 0.5))
    elif joined[1] and not continued[1]:
        zones.append((max(s0, s1 - width), s1, 1.0))
    return zones


def control_weight(control: ControlSurface, s: np.ndarray, semispan: float,
                   joined: Joined = (False, False), continued: Joined = (False, False)
                   ) -> np.ndarray:
    """Fraction of the deflection applied at span coordinates ``s``: 1 on the control span
    away from its side edges, a cosine ramp from 1 to 0 across the blend zone centred on each
    interior side edge (1/2 at the edge) and inside a joined root or tip (0 there), 0
    elsewhere; at an end another part continues (``continued``), 1 up to the edge, which
    belongs to the part that starts there."""
    s = np.asarray(s, dtype=float)
    s0, s1 = control.span
    width = BLEND_FRACTION * semispan
    w = ((s >= s0 - _TOL) & ((s < s1 - _TOL) if continued[1] else (s <= s1 + _TOL))).astype(float)
    if s0 > _TOL and not continued[0]:
        w = np.where(np.abs(s - s0) < 0.5 * width, _ramp((s - s0) / width + 0.5), w)
    elif joined[0] and not continued[0]:
        w = np.where(s - s0 < width, np.minimum(w, _ramp((s - s0) / width)), w)
    if s1 < semispan - _TOL and not continued[1]:
        w = np.where(np.abs(s - s1) < 0.5 * width, np.minimum(w, _ramp((s1 - s) / width + 0.5)),
                     w)
    elif joined[1] and not continued[1]:
        w = np.where(s1 - s < width, np.minimum(w, _ramp((s1 - s) / width)), w)
    return w


def _ramp(t: np.ndarray) -> np.ndarray:
    """0 for t <= 0, 1 for t >= 1, a cosine between."""
    t = np.clip(t, 0.0, 1.0)
    return 0.5 * (1.0 - np.cos(np.pi * t))


def rotate(vectors: np.ndarray, axis: np.ndarray, angle) -> np.ndarray:
    """Rodrigues rotation of ``vectors`` (..., 3) about unit ``axis`` (..., 3) by ``angle`` [rad]
    (right-hand rule)."""
    angle = np.asarray(angle, dtype=float)[..., None]
    c, s = np.cos(angle), np.sin(angle)
    dot = np.sum(vectors * axis, axis=-1, keepdims=True)
    return vectors * c + np.cross(axis, vectors) * s + axis * dot * (1.0 - c)


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


@dataclass(frozen=True)
class SurfaceStations:
    """A half surface sampled at M span stations with N + 1 chordwise nodes each.

    s: (M,) span coordinate [m]; leading_edge: (M, 3) [m]; chord: (M,) [m]; twist: (M,) [rad];
    span_dir, normal_dir: (M, 3) unit vectors; xc: (M, N + 1) chord fractions, 0 at the leading
    edge and 1 at the trailing edge; section, weight: (M,) the section below each station and
    the next one's share of its airfoil (the blend of a surface ruled between them);
    strip_centre: (M - 1,) where across each strip (0 at its first station, 1 at its next) the
    vortex lattice puts its control point and bound-vortex midpoint: AVL's rule, the odd points
    of the same spacing with twice the panels (0.5 for equal spacing; the angular mid-point for
    cosine spacing, which makes the lattice converge fast along the span); vortex_fraction
    (N,), control_fraction (M - 1, N): where in each chordwise panel (0 at its leading node, 1
    at its trailing one) the vortex lattice puts its bound vortex and, strip by strip (the
    sections' lift-slope factors move them), its control point (AVL's chordwise rule,
    :func:`~tailless.geometry.spacing.lattice_chord_points`, for a lattice; 0.25 and 0.75 for
    a panel mesh, which has no use for them). Hinge lines move nodes, not these fractions.
    """

    surface: LiftingSurface
    s: np.ndarray
    leading_edge: np.ndarray
    chord: np.ndarray
    twist: np.ndarray
    span_dir: np.ndarray
    normal_dir: np.ndarray
    xc: np.ndarray
    section: np.ndarray
    weight: np.ndarray
    strip_centre: np.ndarray
    vortex_fraction: np.ndarray
    control_fraction: np.ndarray
    junctions: Junctions = (None, None)
    controls: tuple = ()   # the surface's control parts

    @property
    def n_stations(self) -> int:
        return len(self.s)

    def section_z(self, j: int, xc, side: Side) -> np.ndarray:
        """Dimensionless height z/c at fractions ``xc`` of station j (camber +- half thickness)."""
        secs = self.surface.sections
        k, f = self.section[j], self.weight[j]
        a, b = secs[k].airfoil, secs[min(k + 1, len(secs) - 1)].airfoil
        z = (1 - f) * a.camber(xc) + f * b.camber(xc)
        if side != "camber":
            t = (1 - f) * a.half_thickness(xc) + f * b.half_thickness(xc)
            z = z + t if side == "upper" else z - t
        return z

    def points(self, j: int, xc, side: Side) -> np.ndarray:
        """3-D points (len(xc), 3) [m] of station j at chord fractions ``xc``."""
        xc = np.atleast_1d(np.asarray(xc, dtype=float))
        c = self.chord[j]
        local = c * (xc[:, None] * _X + self.section_z(j, xc, side)[:, None] * self.normal_dir[j])
        axis = np.broadcast_to(self.span_dir[j], local.shape)
        return self.leading_edge[j] + rotate(local, axis, self.twist[j])

    def grid(self, side: Side) -> np.ndarray:
        """All nodes (M, N + 1, 3) [m] of one side, undeflected."""
        return np.stack([self.points(j, self.xc[j], side) for j in range(self.n_stations)])

    def control_weight(self, control: ControlSurface) -> np.ndarray:
        """(M,) the fraction of ``control``'s deflection each station takes
        (:func:`control_weight`, with this surface's junctions and the control's other parts)."""
        return control_weight(control, self.s, self.surface.semispan,
                              ramped_ends(control, self.junctions),
                              continued_ends(control, self.controls))

    def hinge_axis(self, control: ControlSurface) -> tuple[np.ndarray, np.ndarray]:
        """End points (2, 3) of a control's hinge axis [m] in this half's frame, and a function of
        the station index giving the hinge chord fraction there (NaN outside the control span)."""
        side: Side = "upper" if control.kind == "spoiler" else "camber"
        ends = np.array([self._point_at(control.span[i], control.hinge[i], side) for i in (0, 1)])
        return ends, self._hinge_fractions(control, ends)

    def _hinge_fractions(self, control: ControlSurface, ends: np.ndarray) -> np.ndarray:
        """Hinge chord fraction at every station (M,) the control moves (its span and blend
        zones; the axis line extended into the latter), NaN elsewhere."""
        s0, s1 = control.span
        out = np.full(self.n_stations, np.nan)
        inside = self.control_weight(control) > 0
        t = (self.s[inside] - s0) / (s1 - s0)
        x_axis = ends[0, 0] + t * (ends[1, 0] - ends[0, 0])
        c = self.chord[inside] * np.cos(self.twist[inside])
        with np.errstate(divide="ignore", invalid="ignore"):
            out[inside] = np.where(c > 0, (x_axis - self.leading_edge[inside, 0]) / c, np.nan)
        return out

    def _point_at(self, s: float, xc: float, side: Side) -> np.ndarray:
        """A surface point at span coordinate s (interpolated between stations)."""
        j = int(np.clip(np.searchsorted(self.s, s) - 1, 0, self.n_stations - 2))
        f = (s - self.s[j]) / (self.s[j + 1] - self.s[j])
        return (1 - f) * self.points(j, xc, side)[0] + f * self.points(j + 1, xc, side)[0]


def sample_surface(surface: LiftingSurface, controls: tuple[ControlSurface, ...],
                   n_chord: int | None = None, n_span: int | None = None,
                   lattice: bool = False, junctions: Junctions = (None, None),
                   joint_directions: tuple = (None, None)) -> SurfaceStations:
    """Sample ``surface`` (see module docstring). ``n_chord`` panels per side chordwise and
    ``n_span`` panels over the half span override the surface's own counts; ``lattice``: the
    chordwise nodes of a vortex lattice (AVL's rule) instead of a panel mesh's; ``junctions``:
    what stands on its root and tip (:meth:`~tailless.geometry.aircraft.Aircraft.junctions`);
    ``joint_directions``: the span directions of the surfaces continuing it there, if any
    (:meth:`~tailless.geometry.aircraft.Aircraft.joint_directions`), whose bisector the end
    section's plane takes."""
    controls = tuple(c for c in controls if c.surface == surface.name)
    s_sec = surface.span_coordinates()
    s_stations, centres = span_stations(surface, controls, n_span, junctions)
    le_sec = surface.leading_edges()

    k = np.clip(np.searchsorted(s_sec, s_stations, side="right") - 1, 0, len(s_sec) - 2)
    f = (s_stations - s_sec[k]) / (s_sec[k + 1] - s_sec[k])

    def lerp(a: np.ndarray) -> np.ndarray:
        """Section values (n,) or (n, 3) interpolated to the stations."""
        w = f[:, None] if a.ndim > 1 else f
        return (1 - w) * a[k] + w * a[k + 1]
    chords = np.array([sec.chord for sec in surface.sections])
    twists = np.array([sec.twist for sec in surface.sections])
    # the airfoils blend as on a surface ruled between the sections (AVL weights its camber
    # slopes so, by chord): the next section's share of the heights is f c1 / ((1 - f) c0 + f c1)
    # (by f alone, a wing tapering to half its chord and from NACA 2412 to 0012 would have 17 %
    # less camber lift than AVL's)
    ruled = (1 - f) * chords[k] + f * chords[k + 1]
    airfoil_weight = np.where(ruled > 0, f * chords[k + 1] / np.where(ruled > 0, ruled, 1.0), f)
    # the chord line is ruled between sections, as AVL interpolates it (its chord x and z
    # projections linearly): chord and twist at a station from the interpolated chord vector
    chord_x, chord_z = lerp(chords * np.cos(twists)), lerp(chords * np.sin(twists))
    station_chord = np.hypot(chord_x, chord_z)
    station_twist = np.arctan2(chord_z, chord_x)

    seg = np.diff(le_sec, axis=0) * np.array([0.0, 1.0, 1.0])
    seg = _unit(seg)
    root_dir, tip_dir = (seg[0] if joint_directions[0] is None else seg[0] + joint_directions[0],
                         seg[-1] if joint_directions[1] is None else seg[-1] + joint_directions[1])
    sec_dir = _unit(np.vstack([root_dir, seg[:-1] + seg[1:], tip_dir]))
    # from the interval's own plane to a section's within ``reach`` of it (module docstring):
    # a chord (half the interval at most) for the panel mesh, none for the lattice
    length = np.diff(s_sec)[k]
    reach = [np.zeros_like(length) if lattice else np.minimum(0.5 * length, chords[k + e])
             for e in (0, 1)]
    w0, w1 = (np.where(r > _TOL, np.clip(1 - d / np.maximum(r, _TOL), 0, 1), d <= _TOL)
              for r, d in zip(reach, (f * length, (1 - f) * length)))
    span_dir = _unit(seg[k] + w0[:, None] * (sec_dir[k] - seg[k])
                     + w1[:, None] * (sec_dir[k + 1] - seg[k]))
    normal_dir = _unit(np.cross(_X, span_dir))

    n = n_chord or surface.n_chord
    if lattice:
        # AVL's CLAF, taken at the strips' centres
        at_stations = lift_slope_factors(surface, k, airfoil_weight)
        at_strips = (1 - centres) * at_stations[:-1] + centres * at_stations[1:]
        base, vortex, control = lattice_chord_points(n, surface.chord_spacing, at_strips)
        width = np.diff(base)
        fractions = ((vortex - base[:-1]) / width, (control - base[:-1]) / width)
    else:
        base = spaced(n, surface.chord_spacing)
        fractions = (np.full(n, 0.25), np.full((len(s_stations) - 1, n), 0.75))
    stations = SurfaceStations(surface, s_stations, lerp(le_sec), station_chord, station_twist,
                               span_dir, normal_dir, np.tile(base, (len(s_stations), 1)), k,
                               airfoil_weight, centres, *fractions, junctions, controls)
    _snap_hinges(stations, controls)
    return stations


def lift_slope_factors(surface: LiftingSurface, section: np.ndarray, weight: np.ndarray
                       ) -> np.ndarray:
    """(M,) the sections' lift-slope factors (AVL's CLAF) at stations of ``section`` index and
    next-section ``weight`` (:class:`SurfaceStations`), blended as the airfoils are (AVL
    weights them by chord likewise)."""
    factors = np.array([sec.lift_slope_factor for sec in surface.sections])
    return (1 - weight) * factors[section] + weight * factors[np.minimum(section + 1,
                                                                         len(factors) - 1)]


def whole_span_layout(surface: LiftingSurface, n: int) -> list[tuple[int, np.ndarray]]:
    """AVL's spanwise nodes for a surface-wide Nspan (its MAKESURF): n strips spaced by the
    surface's span_spacing over the whole half span, nodes at the even points of the same
    spacing with 2n panels and strip centres at the odd ones; the node nearest each interior
    section is moved onto it, the nodes between stretched linearly. Per section interval:
    (strips, the 2 strips + 1 node and centre fractions of that interval, in order)."""
    s_sec = surface.span_coordinates()
    points = s_sec[-1] * spaced(2 * n, surface.span_spacing)
    nodes = points[::2]
    at = [0] + [int(np.argmin(np.abs(nodes - s))) for s in s_sec[1:-1]] + [n]
    if np.any(np.diff(at) < 1):
        raise MeshError(f"surface '{surface.name}': {n} spanwise strips cannot reach its "
                        f"{len(s_sec)} sections (AVL's surface-wide spacing puts two sections "
                        "on one node); give it more (n_span)")
    out = []
    for k in range(len(s_sec) - 1):
        part = points[2 * at[k]: 2 * at[k + 1] + 1]
        out.append((at[k + 1] - at[k], (part - part[0]) / (part[-1] - part[0])))
    return out


def span_intervals(surface: LiftingSurface, controls, n_span=None,
                   junctions: Junctions = (None, None)) -> list[tuple]:
    """The spanwise intervals the stations are laid in: (start, end [m] span coordinates, panel
    count, AVL spacing parameter, the interval's 2 count + 1 node and centre fractions or None
    where the spacing parameter lays them), between every section, control edge and
    blend-zone edge; panels spaced per interval (equally, and at least ``blend_panels``,
    inside blend zones), or as :func:`whole_span_layout` lays a section interval that no other
    edge cuts (``span_nodes="whole"``; one that is cut shares out its strips by length)."""
    s_sec = surface.span_coordinates()
    semispan = s_sec[-1]
    whole = (whole_span_layout(surface, n_span or surface.n_span)
             if surface.span_nodes == "whole" else None)
    # a centred zone is cut in two by its edge: each half gets half the zone's stations
    zones = [(a, b, int(np.ceil(share * blend_panels(c)))) for c in controls
             for a, b, share in blend_zones(c, semispan, ramped_ends(c, junctions),
                                            continued_ends(c, controls))]
    edges = [e for c in controls for e in c.span] + [e for z in zones for e in z[:2]]
    # an edge within BREAK_TOL of a section or of an edge already taken is that one (a
    # blend-zone edge 1e-8 m from a section, as an exported file has them, would make an
    # interval of that length with three strips in it: a singular lattice)
    tol = BREAK_TOL * semispan
    breaks = list(s_sec)
    for e in np.clip(edges, 0.0, semispan):
        if min(abs(e - b) for b in breaks) > tol:
            breaks.append(float(e))
    breaks = np.sort(breaks)
    total = n_span or surface.n_span
    out = []
    for a, b in zip(breaks[:-1], breaks[1:]):
        k = int(np.clip(np.searchsorted(s_sec, 0.5 * (a + b)) - 1, 0, len(s_sec) - 2))
        sec = surface.sections[k]
        fractions = None
        if whole is not None:
            n = whole[k][0] * (b - a) / (s_sec[k + 1] - s_sec[k])
            if abs(a - s_sec[k]) <= _TOL and abs(b - s_sec[k + 1]) <= _TOL:
                fractions = whole[k][1]
        elif n_span is None and sec.n_span is not None:
            n = sec.n_span * (b - a) / (s_sec[k + 1] - s_sec[k])
        else:
            n = total * (b - a) / semispan
        n = max(1, int(round(n)))
        spacing = surface.span_spacing
        if whole is None and sec.span_spacing is not None:
            spacing = sec.span_spacing
        in_zone = [m for za, zb, m in zones if za - tol <= a and b <= zb + tol]
        if in_zone:
            n, spacing, fractions = max(n, *in_zone), 0.0, None
        out.append((float(a), float(b), n, float(spacing), fractions))
    return out


def span_stations(surface, controls, n_span, junctions) -> tuple[np.ndarray, np.ndarray]:
    """Station span coordinates over :func:`span_intervals`, and each strip's centre fraction
    (:class:`SurfaceStations`)."""
    out, centres = [0.0], []
    for a, b, n, spacing, fractions in span_intervals(surface, controls, n_span, junctions):
        doubled = spaced(2 * n, spacing) if fractions is None else fractions
        nodes = doubled[::2]
        out.extend(a + (b - a) * nodes[1:])
        centres.extend((doubled[1::2] - nodes[:-1]) / np.diff(nodes))
    return np.array(out), np.array(centres)


def _snap_hinges(stations: SurfaceStations, controls) -> None:
    """Put a chordwise node on every hinge line (and spoiler plate end) crossing each station.

    Each line keeps one node index over all its stations (the base node nearest its median
    fraction), so hinge lines are mesh lines; where lines meet at a station the indices are
    pushed apart in order. The other nodes are remapped between these anchors so the base
    clustering is kept and order preserved.
    """
    base = stations.xc[0].copy()
    n = len(base) - 1
    required: list[list[tuple[float, int]]] = [[] for _ in range(stations.n_stations)]
    for control in controls:
        if control.kind == "all_moving_tip":
            continue
        _, h = stations.hinge_axis(control)
        lines = [h] if control.kind != "spoiler" else [h, h + control.extent]
        for frac in lines:
            rows = np.flatnonzero(~np.isnan(frac))
            bad = rows[(frac[rows] <= 0.0) | (frac[rows] >= 1.0)]
            if len(bad):
                j = bad[0]
                raise MeshError(f"control '{control.name}': its hinge line lies at chord "
                                f"fraction {frac[j]:.3f} at span {stations.s[j]:.4g} m of "
                                f"surface '{stations.surface.name}', outside the section")
            if not len(rows):
                continue
            # the line's node: nearest its fraction at a junction it reaches (so that the
            # surface continuing it there puts its node on the same index, and the two end
            # rings are one), else nearest its median fraction
            at_joint = [j for j, end in ((0, stations.junctions[0]), (-1, stations.junctions[1]))
                        if end is not None and not np.isnan(frac[j])]
            aim = frac[at_joint[0]] if at_joint else np.median(frac[rows])
            index = int(np.argmin(np.abs(base - aim)))
            for j in rows:
                required[j].append((float(frac[j]), index))
    for j, lines in enumerate(required):
        if not lines:
            continue
        # lines at one fraction (two controls meeting at a station, their hinge fractions
        # apart by rounding) are one node: kept apart, they made a panel of zero chord
        lines = sorted(lines)
        lines = [line for k, line in enumerate(lines)
                 if k == 0 or line[0] - lines[k - 1][0] > HINGE_TOL]
        if len(lines) > n - 1:
            raise MeshError(f"surface '{stations.surface.name}': {len(lines)} hinge lines cross "
                            f"span {stations.s[j]:.4g} m but there are only {n} chordwise panels; "
                            "use more chordwise panels")
        anchors_i, anchors_f, last = [0], [0.0], 0
        for k, (f, i) in enumerate(lines):
            i = min(max(i, last + 1), n - 1 - (len(lines) - 1 - k))
            anchors_i.append(i)
            anchors_f.append(f)
            last = i
        anchors_i.append(n)
        anchors_f.append(1.0)
        stations.xc[j] = np.interp(base, base[anchors_i], anchors_f)
