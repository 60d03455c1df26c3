"""The aircraft model: reference values, lifting surfaces, control surfaces, mass properties.

All objects are immutable, validated value objects (:class:`~tailless.schema.FrozenModel`).
Positions are in the geometry frame (origin at the nose/apex, x aft, y right, z up) in metres;
angles in radians (degrees in files, as ``<field>_deg``).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import Annotated, Literal

import numpy as np
from pydantic import Field, field_validator, model_validator

from ..errors import InputError
from ..schema import ANGLE, FrozenModel
from .airfoils import Airfoil
from .spacing import MAX_CHORDWISE, MAX_SPANWISE

MAX_LENGTH = 1e4     # m: coordinates, chords and reference lengths (no aircraft is 10 km long;
MAX_AREA = 1e8       # beyond, 1e300 coordinates overflowed into NaN deep in the solvers)
MAX_MASS = 1e15      # kg and kg m^2
Coordinate = Annotated[float, Field(ge=-MAX_LENGTH, le=MAX_LENGTH)]
Vector3 = tuple[Coordinate, Coordinate, Coordinate]
Length = Annotated[float, Field(gt=0, le=MAX_LENGTH)]
MassValue = Annotated[float, Field(gt=0, le=MAX_MASS)]   # kg, or kg m^2
NonNegative = Annotated[float, Field(ge=0)]
Identifier = Annotated[str, Field(pattern=r"^[A-Za-z_][A-Za-z0-9_\-]*$")]


class Reference(FrozenModel):
    """Reference values for coefficients: area S [m^2], chord c (the MAC) [m], span b [m], and
    the moment reference point [m] in the geometry frame."""

    area: Annotated[float, Field(gt=0, le=MAX_AREA)]
    chord: Length
    span: Length
    point: Vector3 = (0.0, 0.0, 0.0)


class MassProperties(FrozenModel):
    """Mass [kg], moments of inertia [kg m^2] in body axes (x forward, z down) about the c.g.,
    and the c.g. position [m] in the geometry frame. Ixz is the product of inertia
    integral(x z dm) in body axes, positive when the inertia principal axis is nose-down."""

    mass: MassValue
    Ixx: MassValue
    Iyy: MassValue
    Izz: MassValue
    Ixz: Annotated[float, Field(ge=-MAX_MASS, le=MAX_MASS)] = 0.0
    cg: Vector3 = (0.0, 0.0, 0.0)

    @model_validator(mode="after")
    def _physical(self):
        # A real body has Ixx*Izz > Ixz^2 and the triangle inequalities of principal moments.
        if self.Ixx * self.Izz <= self.Ixz**2:
            raise ValueError(f"Ixz = {self.Ixz} makes the inertia tensor indefinite "
                             f"(need Ixz^2 < Ixx*Izz = {self.Ixx * self.Izz:g})")
        a, b, c = self.Ixx, self.Iyy, self.Izz
        if a + b < c or b + c < a or a + c < b:
            raise ValueError("moments of inertia violate the triangle inequality "
                             f"(Ixx={a}, Iyy={b}, Izz={c}): no real body has them")
        return self


class Section(FrozenModel):
    """A spanwise section: leading-edge point [m], chord [m] (0 for a pointed tip), twist
    (incidence) [rad] about the spanwise axis through the leading edge, positive nose up, and its
    airfoil. ``n_span``/``span_spacing`` optionally set the panels to the next section (AVL).
    ``lift_slope_factor``: AVL's CLAF, the section's thin-airfoil lift slope times this in the
    vortex lattice (its control points move as AVL's do); the panel method, which has the
    section's thickness, does not use it; above 1.5 the control points would leave their panels."""

    leading_edge: Vector3
    chord: Annotated[float, Field(ge=0, le=MAX_LENGTH)]
    twist: Annotated[float, ANGLE] = 0.0
    airfoil: Airfoil = Airfoil.flat()
    n_span: Annotated[int, Field(ge=1, le=MAX_SPANWISE)] | None = None
    span_spacing: Annotated[float, Field(ge=-3, le=3)] | None = None
    lift_slope_factor: Annotated[float, Field(gt=0, le=1.5)] = 1.0

    @field_validator("twist")
    @classmethod
    def _twist_range(cls, v):
        if not abs(v) < math.pi / 2:
            raise ValueError(f"twist {math.degrees(v):.6g} deg is outside +-90 deg (the section "
                             "would face backwards)")
        return v


class LiftingSurface(FrozenModel):
    """A wing, fin or tail from two or more sections ordered root to tip.

    ``mirrored`` adds the mirror image about the plane y = ``mirror_plane_y`` (AVL YDUPLICATE).
    ``dihedral`` [rad] raises each section by (y - y_root) tan(dihedral) on top of its own z.
    ``n_chord``/``chord_spacing`` and ``n_span``/``span_spacing`` are the default resolution
    (panels per side of the section, and per half span) with AVL's spacing parameter
    (1 cosine, 0 equal, +-2 sine, +-3 equal). ``span_nodes``: ``"intervals"`` shares n_span
    out over the section intervals by length, each spaced on its own (or as its section's
    n_span/span_spacing say); ``"whole"`` spaces n_span over the whole half span and moves the
    nearest nodes onto the sections, as AVL does with an Nspan on its SURFACE line (section
    counts are then not used).
    """

    name: Identifier
    sections: Annotated[tuple[Section, ...], Field(min_length=2)]
    mirrored: bool = False
    mirror_plane_y: Coordinate = 0.0
    dihedral: Annotated[float, ANGLE] = 0.0
    n_chord: Annotated[int, Field(ge=1, le=MAX_CHORDWISE)] = 12
    chord_spacing: Annotated[float, Field(ge=-3, le=3)] = 1.0
    n_span: Annotated[int, Field(ge=1, le=MAX_SPANWISE)] = 20
    span_spacing: Annotated[float, Field(ge=-3, le=3)] = 1.0
    span_nodes: Literal["intervals", "whole"] = "intervals"

    @model_validator(mode="after")
    def _sections_apart(self):
        s = self.span_coordinates()
        gaps = np.diff(s)
        if np.any(gaps <= 1e-9):
            k = int(np.argmin(gaps))
            raise ValueError(f"sections {k} and {k + 1} are at the same span position "
                             f"(distance in the y-z plane {gaps[k]:.3g} m); sections must be "
                             "ordered root to tip and apart")
        step = np.diff(self.leading_edges()[:, 1:], axis=0)   # each segment's (dy, dz)
        cos_turn = np.einsum("ij,ij->i", step[1:], step[:-1]) / (gaps[1:] * gaps[:-1])
        if np.any(cos_turn < -1e-9):
            k = int(np.argmin(cos_turn)) + 1
            turn = math.degrees(math.acos(max(-1.0, float(cos_turn[k - 1]))))
            raise ValueError(f"section {k + 1} turns back from sections {k - 1} to {k} by "
                             f"{turn:.1f} deg in the y-z plane (more than 90): sections must "
                             "be ordered root to tip; a surface that folds back needs to be "
                             "two surfaces")
        if self.mirrored and np.any(self.leading_edges()[:, 1] < self.mirror_plane_y - 1e-9):
            raise ValueError("a mirrored surface must lie on the +y side of its mirror plane")
        dy, dz = self.leading_edges()[-1, 1:] - self.leading_edges()[0, 1:]
        if dy < 0 and abs(dy) > abs(dz):
            warnings.warn(f"surface '{self.name}' runs from root to tip towards -y: its upper "
                          "side (the x axis crossed with the root-to-tip direction, as in AVL) "
                          "faces down, so its airfoils lie upside down and a positive flap "
                          "deflection raises the trailing edge; for a left wing, build the "
                          "right one and mirror it (mirrored, AVL's YDUPLICATE)", stacklevel=2)
        return self

    def mirror_image(self, points) -> np.ndarray:
        """A copy of ``points`` (..., 3) [m] mirrored in the plane y = ``mirror_plane_y``."""
        out = np.array(points, dtype=float, copy=True)
        out[..., 1] = 2.0 * self.mirror_plane_y - out[..., 1]
        return out

    def leading_edges(self) -> np.ndarray:
        """Leading-edge points (n, 3) [m], dihedral applied."""
        le = np.array([sec.leading_edge for sec in self.sections], dtype=float)
        le[:, 2] += (le[:, 1] - le[0, 1]) * math.tan(self.dihedral)
        return le

    def span_coordinates(self) -> np.ndarray:
        """Span coordinate of each section [m]: distance along the leading edge projected on the
        y-z plane, from the first section. Control-surface spans are given in it."""
        le = self.leading_edges()
        return np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(le[:, 1]), np.diff(le[:, 2])))])

    @property
    def semispan(self) -> float:
        """Span coordinate of the last section [m]."""
        return float(self.span_coordinates()[-1])


ControlKind = Literal["flap", "leading_edge_flap", "all_moving_tip", "spoiler"]


class ControlSurface(FrozenModel):
    """A control effector on one lifting surface.

    kind: ``flap`` (trailing-edge flap, elevon, aileron, rudder: the part aft of the hinge
    rotates), ``leading_edge_flap`` (the part ahead of the hinge rotates), ``all_moving_tip`` (the
    whole surface between the span limits rotates about the hinge axis), ``spoiler`` (spoiler or
    spoiler-slot deflector: an upper-surface plate of chord ``extent`` (fraction of the local
    chord) hinged at its front edge rises). ``span``: (start, end) span coordinates [m] of the
    surface (see :meth:`LiftingSurface.span_coordinates`). ``hinge``: hinge-line chord fractions
    at the start and end; the hinge axis is the straight line between those two points on the
    camber surface (on the upper surface for a spoiler). ``side``: ``right`` (the surface as
    defined), ``left`` (its mirror image) or ``both``; on ``both`` the mirror side deflects
    ``duplicate_sign`` times the deflection (AVL SgnDup: +1 elevator, -1 aileron). ``gain``
    multiplies the commanded deflection (AVL gain). ``limits`` [rad] bound the deflection.
    Positive deflection is the working direction (docs/conventions.md): trailing edge down for
    flaps, leading edge down for leading-edge flaps, up for spoilers, tip trailing edge down for
    all-moving tips; "up" is the side of the normal, the x axis crossed with the root-to-tip
    direction, so on a fin built upward "down" is +y and a flap turns its trailing edge to +y (a
    rudder with the usual sign takes gain -1).
    """

    name: Identifier
    kind: ControlKind
    surface: Identifier
    span: tuple[Coordinate, Coordinate]
    hinge: tuple[float, float]
    side: Literal["right", "left", "both"] = "right"
    duplicate_sign: Literal[-1, 1] = 1
    gain: Annotated[float, Field(ge=-100, le=100)] = 1.0
    limits: Annotated[tuple[float, float], ANGLE] = (-math.radians(30), math.radians(30))
    extent: Annotated[float, Field(gt=0, le=1)] = 0.1

    @field_validator("span")
    @classmethod
    def _span_order(cls, v):
        if not (v[0] >= 0 and v[1] > v[0]):
            raise ValueError("expected (start, end) span coordinates with 0 <= start < end")
        return v

    @field_validator("hinge")
    @classmethod
    def _hinge_range(cls, v):
        if not all(0.0 <= h <= 1.0 for h in v):
            raise ValueError("expected hinge chord fractions in [0, 1]")
        return v

    @field_validator("limits")
    @classmethod
    def _limit_order(cls, v):
        if not v[0] <= v[1]:
            raise ValueError("expected (lower, upper) deflection limits with lower <= upper "
                             f"(here {math.degrees(v[0]):.6g}, {math.degrees(v[1]):.6g} deg)")
        return v

    @property
    def sides(self) -> frozenset[str]:
        """The sides it lies on: {"right"}, {"left"} or both."""
        return frozenset(("left", "right")) if self.side == "both" else frozenset((self.side,))

    @model_validator(mode="after")
    def _spoiler_fits(self):
        if self.kind == "spoiler" and max(self.hinge) + self.extent >= 1.0:
            raise ValueError(f"spoiler hinge {self.hinge} + extent {self.extent} reaches the "
                             "trailing edge (it must end ahead of it)")
        return self


@dataclass(frozen=True)
class _End:
    """Another surface's end standing at one of a surface's ends: the controls it carries up
    to there, its span direction there in the first surface's root-to-tip sense, and whether
    its section there has the same leading edge and chord."""

    controls: frozenset
    direction: np.ndarray
    matched: bool


class Aircraft(FrozenModel):
    """A complete aircraft: reference values, lifting surfaces, controls, optional mass.

    ``cdp``: profile (parasite) drag coefficient added by solvers that ask for it (AVL CDp).
    ``mach``: the file's default Mach number (AVL header). ``z_symmetry``/``z_symmetry_plane``:
    AVL's iZsym/Zsym image plane (1 ground effect, -1 free-surface), which both solvers model
    (:mod:`tailless.aero.images`).
    """

    name: str = "aircraft"
    reference: Reference
    surfaces: Annotated[tuple[LiftingSurface, ...], Field(min_length=1)]
    controls: tuple[ControlSurface, ...] = ()
    mass: MassProperties | None = None
    cdp: NonNegative = 0.0
    mach: NonNegative = 0.0
    z_symmetry: Literal[-1, 0, 1] = 0
    z_symmetry_plane: Coordinate = 0.0

    @model_validator(mode="after")
    def _references_resolve(self):
        """Surfaces have unique names and every control part lies on a surface it fits."""
        names = [s.name for s in self.surfaces]
        if len(set(names)) != len(names):
            raise ValueError(f"surface names must be unique, got {names}")
        for c in self.controls:
            if c.surface not in names:
                raise ValueError(f"control '{c.name}' is on surface '{c.surface}', which does "
                                 f"not exist (surfaces: {names})")
            surf = self.surface(c.surface)
            if c.side != "right" and not surf.mirrored:
                raise ValueError(f"control '{c.name}' has side '{c.side}' but surface "
                                 f"'{surf.name}' is not mirrored")
            if c.span[1] > surf.semispan + 1e-9:
                raise ValueError(f"control '{c.name}' span ends at {c.span[1]} m, beyond the "
                                 f"end of surface '{surf.name}' ({surf.semispan:.6g} m)")
        for k, a in enumerate(self.controls):   # one name may move several parts, each once
            for b in self.controls[k + 1:]:
                if (a.name == b.name and a.surface == b.surface and a.sides & b.sides
                        and a.span[0] < b.span[1] and b.span[0] < a.span[1]):
                    raise ValueError(f"control '{a.name}' has two parts on the same side of "
                                     f"surface '{a.surface}' whose spans {a.span} and {b.span} "
                                     "overlap (that region would deflect twice)")
        return self

    def surface(self, name: str) -> LiftingSurface:
        for s in self.surfaces:
            if s.name == name:
                return s
        raise KeyError(name)

    def control_parts(self, name: str) -> tuple[ControlSurface, ...]:
        """Every part deflected by control ``name`` (several parts may share one name, as one
        AVL control variable may move surfaces of several SURFACE blocks)."""
        parts = tuple(c for c in self.controls if c.name == name)
        if not parts:
            known = ", ".join(self.control_names) or "none"
            raise InputError("control", name, f"one of this aircraft's controls ({known})")
        return parts

    def control_limits(self, name: str) -> tuple[float, float]:
        """(lower, upper) [rad]: the deflections of control ``name`` every part allows."""
        parts = self.control_parts(name)
        return max(p.limits[0] for p in parts), min(p.limits[1] for p in parts)

    def mirror_control(self, name: str) -> str | None:
        """The control whose parts are the mirror images in y = 0 of the parts of ``name``
        (the left elevon of the right one: the same surface, kind, span, hinge, gain, extent
        and limits on the other side of a mirrored surface); None where there is none."""
        def image(part: ControlSurface) -> tuple:
            side = {"left": "right", "right": "left"}.get(part.side)
            return (part.surface, part.kind, part.span, part.hinge, side, part.gain,
                    part.limits, part.extent)

        def own(part: ControlSurface) -> tuple:
            return (part.surface, part.kind, part.span, part.hinge, part.side, part.gain,
                    part.limits, part.extent)

        parts = self.control_parts(name)
        if any(p.side == "both" or not self.surface(p.surface).mirrored for p in parts):
            return None
        wanted = sorted(image(p) for p in parts)
        for other in self.control_names:
            if other != name and sorted(own(p) for p in self.control_parts(other)) == wanted:
                return other
        return None

    def junctions(self, name: str) -> tuple[frozenset[str] | None, frozenset[str] | None]:
        """At the root and at the tip of surface ``name``: None where no other surface's root
        or tip section stands there, else the names of the controls that surface carries up
        to the junction (a flap continued from an inner to an outer wing). Standing there: the
        leading edge at the same y and z (or its mirror image's), the chords overlapping along
        x (a winglet on a wing tip). A control reaching a junction that does not continue
        there ramps to zero at it (:mod:`~tailless.geometry.stations`)."""
        return tuple(None if not found else frozenset().union(*(end.controls for end in found))
                     for found in self._ends_meeting(name))

    def joint_directions(self, name: str) -> tuple[np.ndarray | None, np.ndarray | None]:
        """At the root and at the tip of surface ``name``, where exactly one other surface's
        end stands there (:meth:`junctions`): that surface's span direction at the joint
        (unit, in the y-z plane), pointing as this surface's root-to-tip direction would
        continue through the joint; else None. A section at a joint is laid in the plane
        bisecting the two directions, as an interior section of one surface is, so the two
        surfaces' end sections coincide (:mod:`~tailless.geometry.joints`)."""
        return tuple(found[0].direction if len(found) == 1 else None
                     for found in self._ends_meeting(name))

    def matched_ends(self, name: str) -> tuple[bool, bool]:
        """At the root and at the tip of surface ``name``: whether exactly one other surface's
        end stands there with the same leading edge and chord, so that the lattice can give
        the two end rows, laid in the joint's plane, their mean (:mod:`~tailless.geometry.
        joints`), and a control needs no ramp there."""
        return tuple(len(found) == 1 and found[0].matched for found in self._ends_meeting(name))

    def _ends_meeting(self, name: str) -> tuple[list[_End], list[_End]]:
        """For the root and the tip of surface ``name``: each other surface end (or its mirror
        image's) standing there (:meth:`junctions`)."""
        surface = self.surface(name)
        le = surface.leading_edges()
        size = max(surface.semispan, max(sec.chord for sec in surface.sections))
        ends = []   # (leading edge, section, controls, direction away from the end) of others
        for other in self.surfaces:
            if other.name == name:
                continue
            ole, span = other.leading_edges(), other.semispan
            for k, at in ((0, 0.0), (-1, span)):
                names = frozenset(c.name for c in self.controls if c.surface == other.name
                                  and abs(c.span[0 if k == 0 else 1] - at) <= 1e-9 * span)
                away = (ole[1] - ole[0]) if k == 0 else (ole[-2] - ole[-1])
                away = away * np.array([0.0, 1.0, 1.0])
                away = away / np.linalg.norm(away)
                ends.append((ole[k], other.sections[k], names, away))
                if other.mirrored:
                    ends.append((other.mirror_image(ole[k]), other.sections[k], names,
                                 away * np.array([1.0, -1.0, 1.0])))

        def meeting(k: int) -> list[_End]:
            own = surface.sections[k]
            inward = -1.0 if k == 0 else 1.0   # the other surface continues past our tip, or
            return [_End(names, inward * away,  # lies inboard of our root
                         abs(p[0] - le[k][0]) <= 1e-6 * size
                         and abs(sec.chord - own.chord) <= 1e-6 * size)
                    for p, sec, names, away in ends
                    if np.hypot(*(p[1:] - le[k][1:])) <= 1e-6 * size
                    and p[0] < le[k][0] + own.chord and le[k][0] < p[0] + sec.chord]
        return meeting(0), meeting(-1)

    def about_cg(self, mass: MassProperties | None = None) -> "Aircraft":
        """This aircraft with its moment reference point at the c.g. of ``mass`` (its own mass
        properties by default): trim and the equations of motion take moments there (AVL moves
        its reference to the mass file's c.g. likewise)."""
        mass = mass or self.mass
        if mass is None:
            raise InputError("mass", None, "mass properties (the c.g. is the moment reference "
                             "of trim and the equations of motion)")
        if tuple(self.reference.point) == tuple(mass.cg):
            return self
        return self.model_copy(update={"reference": self.reference.model_copy(
            update={"point": tuple(mass.cg)})})

    @property
    def control_names(self) -> tuple[str, ...]:
        """Distinct control names, in order of first appearance."""
        return tuple(dict.fromkeys(c.name for c in self.controls))


def symmetric_pitch_controls(aircraft: Aircraft) -> dict[str, float] | None:
    """The pitch controls a trim uses by default, with gain 1: every trailing-edge flap that
    deflects symmetrically (``side`` both with duplicate sign +1), else every left/right
    one-sided flap (elevons: the ICE 101's elevon_left and elevon_right); None if none."""
    flaps = [c for c in aircraft.controls if c.kind == "flap"]
    symmetric = {c.name: 1.0 for c in flaps if c.side == "both" and c.duplicate_sign == 1}
    if symmetric:
        return symmetric
    return {c.name: 1.0 for c in flaps if c.side in ("left", "right")} or None


def antisymmetric_roll_controls(aircraft: Aircraft) -> dict[str, float] | None:
    """A roll input's controls with their gains: every trailing-edge flap deflecting
    antisymmetrically (``side`` both, duplicate sign -1: AVL's ailerons) with gain 1, else
    the left/right one-sided flaps, right +1 and left -1 (the ICE 101's elevons apart); None
    if none."""
    flaps = [c for c in aircraft.controls if c.kind == "flap"]
    both = {c.name: 1.0 for c in flaps if c.side == "both" and c.duplicate_sign == -1}
    if both:
        return both
    return {c.name: (1.0 if c.side == "right" else -1.0) for c in flaps
            if c.side in ("left", "right")} or None
