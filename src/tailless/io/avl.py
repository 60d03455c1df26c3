"""Import of AVL geometry files (.avl; Drela & Youngren, AVL 3.x User Primer).

Read: the header (title; Mach; iYsym iZsym Zsym; Sref Cref Bref; Xref Yref Zref; optional CDp),
and SURFACE blocks with COMPONENT/INDEX (AVL's vortex core between components is not
modelled: a warning says so where there are several), YDUPLICATE, SCALE, TRANSLATE, ANGLE,
Nchord/Cspace[/Nspan/Sspace: laid over the whole surface, ``span_nodes="whole"``], SECTION (Xle
Yle Zle Chord Ainc [Nspan Sspace]: used, as by AVL, only where the SURFACE line has no Nspan),
NACA, AIRFOIL
(inline coordinates), AFILE (coordinate file relative to the .avl file), CONTROL (name gain
Xhinge XYZhvec SgnDup), and comments (``#`` or ``!``, whole-line or trailing). A section
without an airfoil is flat.

Mapping to the tailless model. iYsym = 1 mirrors every surface not lying in the plane y = 0
(iYsym = -1, antisymmetric flow, is refused). iZsym/Zsym are kept on the Aircraft. A control
listed on consecutive sections becomes one control part spanning them (one per stretch whose
hinge line is straight: AVL turns each section interval about its own), a flap for Xhinge > 0,
a leading-edge flap for Xhinge < 0 (hinge at |Xhinge|), an all-moving tip hinged at the
leading edge for Xhinge = 0 on every section of the run; parts on several surfaces share the
control's name, as in AVL. The hinge axis is the hinge line; AVL's positive deflection is the
right-hand rotation about the hinge vector (the hinge line, root to tip, when XYZhvec = 0), so
the gain's sign is set to give that same rotation under tailless's working-direction
convention. AVL puts no limits on deflections; imported controls get +-90 deg. BODY blocks
(slender bodies) and the keywords NOWAKE, NOALBE, NOLOAD, CDCL, DESIGN, BFILE are read past
with a warning: they do not change the geometry tailless meshes. CLAF becomes the section's
lift-slope factor (the vortex lattice's, as AVL's). The mass properties
come from an AVL mass file (:mod:`.avl_mass`), the one named or the ``.mass`` file of the same
name beside the ``.avl`` file, as AVL finds it.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import FileFormatError, SchemaError
from ..geometry.aircraft import (Aircraft, ControlSurface, LiftingSurface, MassProperties,
                                Reference, Section)
from ..geometry.airfoils import Airfoil
from ..schema import build, problem_text
from .airfoil_file import load_airfoil
from .avl_mass import read_avl_mass
from .text import read_text, strip_comment

_IGNORED = {"NOWA", "NOAL", "NOLO", "CDCL", "DESI", "BFIL"}
_KEYWORDS = {"SURF", "COMP", "INDE", "YDUP", "SCAL", "TRAN", "ANGL", "SECT", "NACA", "AIRF",
             "AFIL", "CONT", "CLAF", "BODY"} | _IGNORED


@dataclass
class _Line:
    number: int
    tokens: list[str]

    @property
    def keyword(self) -> str | None:
        word = self.tokens[0].upper()[:4]
        return word if word in _KEYWORDS else None


@dataclass
class _RawSection:
    values: list[float]
    line: int
    airfoil: Airfoil = field(default_factory=Airfoil.flat)
    claf: float = 1.0
    controls: list[tuple[str, float, float, tuple[float, float, float], float]] = \
        field(default_factory=list)


@dataclass
class _RawSurface:
    name: str
    line: int
    n_chord: int = 12
    chord_spacing: float = 1.0
    n_span: int | None = None
    span_spacing: float = 1.0
    ydup: float | None = None
    scale: tuple[float, float, float] = (1.0, 1.0, 1.0)
    translate: tuple[float, float, float] = (0.0, 0.0, 0.0)
    angle: float = 0.0
    component: int | None = None
    sections: list[_RawSection] = field(default_factory=list)


def read_avl(path: str | Path, mass: str | Path | None = None) -> Aircraft:
    """Import an AVL geometry file as an :class:`Aircraft` (mapping: module docstring), with
    the mass properties of the AVL mass file ``mass``, or of the ``.mass`` file of the same
    name beside it where there is one (AVL reads that one too); its Lunit scales the geometry
    to metres (:mod:`.avl_mass`)."""
    path = Path(path)
    text = read_text(path)
    mass_path = Path(mass) if mass is not None else path.with_suffix(".mass")
    properties, length = None, 1.0
    if mass is not None or mass_path.is_file():
        properties, length = read_avl_mass(mass_path)
    return parse_avl(text, source=str(path), base_dir=path.parent, length_unit=length,
                     mass=properties)


def parse_avl(text: str, source: str = "<avl>", base_dir: Path | None = None,
              length_unit: float = 1.0, mass: MassProperties | None = None) -> Aircraft:
    """Parse the text of an AVL geometry file (``base_dir`` resolves AFILE names); its lengths
    times ``length_unit`` are metres; ``mass``: the aircraft's mass properties."""
    raw = text.splitlines()
    first = _title_line(raw)
    title = raw[first - 1].strip() if first else ""
    lines = _tokenize(raw, source)
    if not title:
        raise FileFormatError(f"{source}: empty file")
    reader = _Reader(lines, source)
    mach = reader.numbers(1, "Mach")[0]
    iysym, izsym, zsym = reader.numbers(3, "iYsym iZsym Zsym")
    sref, cref, bref = reader.numbers(3, "Sref Cref Bref")
    xref = reader.numbers(3, "Xref Yref Zref")
    cdp = 0.0
    if reader.peek() is not None and reader.peek().keyword is None:
        cdp = reader.numbers(1, "CDp")[0]
    if iysym not in (-1, 0, 1) or izsym not in (-1, 0, 1):
        raise FileFormatError(f"{source}: iYsym/iZsym must be -1, 0 or 1, got "
                              f"{iysym:g} {izsym:g}")
    if iysym == -1:
        raise FileFormatError(f"{source}: iYsym = -1 (antisymmetric flow about y = 0) is not "
                              "supported; give the whole geometry (iYsym = 0) or iYsym = 1")
    surfaces = _surfaces(reader, source, base_dir or Path("."))
    _warn_components(surfaces, source)
    built, controls = [], []
    for s in surfaces:
        surface, parts = _build_surface(s, iysym == 1, source, length_unit)
        built.append(surface)
        controls.extend(parts)
    length = length_unit
    data = dict(name=title or "AVL aircraft", reference=Reference(
        area=sref * length**2, chord=cref * length, span=bref * length,
        point=tuple(length * np.asarray(xref))), surfaces=tuple(built),
        controls=tuple(controls), cdp=cdp, mach=mach, z_symmetry=int(izsym),
        z_symmetry_plane=zsym * length, mass=mass)
    try:
        return build(Aircraft, data, source)
    except SchemaError as err:
        raise FileFormatError(str(err)) from None


def _warn_components(surfaces: list[_RawSurface], source: str) -> None:
    """Warn where AVL would see several components (a SURFACE without COMPONENT is its own):
    AVL smooths one component's vortices seen from another with a core (two strip widths by
    default), tailless does not, so the two differ where a surface joins another or lies in
    its wake (a winglet on its own component: CL 6 % below the joined lattice, in
    tests/validation/test_avl_reference.py)."""
    groups: dict[int, list[str]] = {}
    for k, s in enumerate(surfaces, start=1):
        groups.setdefault(s.component if s.component is not None else k, []).append(s.name)
    if len(groups) > 1:
        listed = "; ".join(", ".join(names) for names in groups.values())
        warnings.warn(f"{source}: the surfaces lie in {len(groups)} AVL components ({listed}); "
                      "tailless joins them all (no vortex core between surfaces), so AVL "
                      "itself gives this file other numbers where a surface meets another or "
                      "its wake: put them in one COMPONENT to compare", stacklevel=3)


def _title_line(raw: list[str]) -> int:
    """The title's line number (1-based; 0: none): the first line neither blank nor a comment
    (AVL skips comment lines before its title too)."""
    return next((i + 1 for i, ln in enumerate(raw)
                 if strip_comment(ln, "!#%").strip()), 0)


def _tokenize(raw: list[str], source: str) -> list[_Line]:
    out = []
    first = _title_line(raw)
    for number, line in enumerate(raw, start=1):
        if number == first:  # the title line, read whole by parse_avl
            continue
        tokens = strip_comment(line, "!#%").split()
        if tokens:
            out.append(_Line(number, tokens))
    return out


class _Reader:
    def __init__(self, lines: list[_Line], source: str):
        self.lines, self.source, self.pos = lines, source, 0

    def peek(self) -> _Line | None:
        return self.lines[self.pos] if self.pos < len(self.lines) else None

    def next(self, what: str) -> _Line:
        line = self.peek()
        if line is None:
            raise FileFormatError(f"{self.source}: unexpected end of file; expected {what}")
        self.pos += 1
        return line

    def numbers(self, count: int, what: str, optional: int = 0) -> list[float]:
        """``count`` required numbers and up to ``optional`` more from the next line."""
        line = self.next(what)
        try:
            values = [_finite(t) for t in line.tokens[: count + optional]]
        except ValueError:
            raise FileFormatError(f"{self.source}: line {line.number}: expected {what} (numbers), "
                                  f"got '{' '.join(line.tokens)}'") from None
        if len(values) < count:
            raise FileFormatError(f"{self.source}: line {line.number}: expected {count} numbers "
                                  f"({what}), got {len(values)}")
        return values


def _surfaces(reader: _Reader, source: str, base_dir: Path) -> list[_RawSurface]:
    surfaces: list[_RawSurface] = []
    current: _RawSurface | None = None
    in_body = False
    while (line := reader.peek()) is not None:
        reader.pos += 1
        key = line.keyword
        if key is None:
            if in_body:
                continue
            raise FileFormatError(f"{source}: line {line.number}: unexpected '"
                                  f"{' '.join(line.tokens)}' (expected a keyword such as "
                                  "SURFACE, SECTION, CONTROL)")
        if key == "BODY":
            warnings.warn(f"{source}: line {line.number}: BODY blocks are not modelled; skipped",
                          stacklevel=2)
            in_body, current = True, None
            reader.next("body name")
            continue
        if key == "SURF":
            in_body = False
            name = " ".join(reader.next("surface name").tokens)
            current = _RawSurface(_identifier(name), line.number)
            vals = reader.numbers(2, "Nchord Cspace [Nspan Sspace]", optional=2)
            current.n_chord, current.chord_spacing = int(vals[0]), vals[1]
            if len(vals) >= 3:
                current.n_span = int(vals[2])
                current.span_spacing = vals[3] if len(vals) > 3 else 1.0
            surfaces.append(current)
            continue
        if in_body:
            if key in ("TRAN", "SCAL", "YDUP", "BFIL", "ANGL"):
                reader.pos += 1
            continue
        if current is None:
            raise FileFormatError(f"{source}: line {line.number}: {line.tokens[0]} before any "
                                  "SURFACE")
        _surface_keyword(key, line, reader, current, source, base_dir)
    if not surfaces:
        raise FileFormatError(f"{source}: no SURFACE found")
    return surfaces


def _surface_keyword(key, line, reader, current, source, base_dir) -> None:
    section = current.sections[-1] if current.sections else None
    if key in ("COMP", "INDE"):
        current.component = int(reader.numbers(1, "component index")[0])
    elif key == "YDUP":
        current.ydup = reader.numbers(1, "Ydupl")[0]
    elif key == "SCAL":
        current.scale = tuple(reader.numbers(3, "Xscale Yscale Zscale"))
    elif key == "TRAN":
        current.translate = tuple(reader.numbers(3, "dX dY dZ"))
    elif key == "ANGL":
        current.angle = reader.numbers(1, "dAinc")[0]
    elif key == "SECT":
        vals = reader.numbers(5, "Xle Yle Zle Chord Ainc [Nspan Sspace]", optional=2)
        current.sections.append(_RawSection(vals, line.number))
    elif key in ("NACA", "AIRF", "AFIL", "CONT", "CLAF"):
        if section is None:
            raise FileFormatError(f"{source}: line {line.number}: {line.tokens[0]} before any "
                                  f"SECTION of surface '{current.name}'")
        if key == "NACA":
            digits = reader.next("NACA digits")
            if len(digits.tokens[0]) != 4 or not digits.tokens[0].isdigit():
                raise FileFormatError(f"{source}: line {digits.number}: NACA: got "
                                      f"'{digits.tokens[0]}'; expected four digits")
            section.airfoil = Airfoil.naca4(digits.tokens[0])
        elif key == "AIRF":
            points = []
            while (nxt := reader.peek()) is not None and nxt.keyword is None:
                reader.pos += 1
                try:
                    points.append((_finite(nxt.tokens[0]), _finite(nxt.tokens[1])))
                except (ValueError, IndexError):
                    raise FileFormatError(f"{source}: line {nxt.number}: AIRFOIL: expected "
                                          "'x y'") from None
            try:
                section.airfoil = Airfoil(kind="coordinates", points=tuple(points),
                                          name=f"{current.name} section {len(current.sections)}")
            except ValueError as exc:
                raise FileFormatError(f"{source}: line {line.number}: AIRFOIL: "
                                      f"{problem_text(exc)}") from None
        elif key == "AFIL":
            name = " ".join(reader.next("airfoil file name").tokens)
            section.airfoil = load_airfoil(base_dir / name)
        elif key == "CLAF":
            section.claf = reader.numbers(1, "CLAF (dCL/da factor)")[0]
            if not 0.0 < section.claf <= 1.5:
                raise FileFormatError(f"{source}: line {reader.lines[reader.pos - 1].number}: "
                                      f"CLAF: got {section.claf:g}; expected a factor in (0, 1.5] "
                                      "(above 1.5 AVL's control points leave their panels)")
        else:
            nxt = reader.next("control: name gain Xhinge XYZhvec SgnDup")
            try:
                name = nxt.tokens[0]
                gain, xhinge, hx, hy, hz, sgn = (_finite(t) for t in nxt.tokens[1:7])
            except (ValueError, IndexError):
                raise FileFormatError(f"{source}: line {nxt.number}: CONTROL: expected 'name gain "
                                      "Xhinge Xhvec Yhvec Zhvec SgnDup' (finite numbers), got "
                                      f"'{' '.join(nxt.tokens)}'") from None
            section.controls.append((_identifier(name), gain, xhinge, (hx, hy, hz), sgn))
    elif key in _IGNORED:
        warnings.warn(f"{source}: line {line.number}: {line.tokens[0]} is not modelled; ignored",
                      stacklevel=2)
        if key in ("CDCL", "DESI"):
            reader.pos += 1


def _finite(token: str) -> float:
    """The number ``token`` writes; ValueError where it is none or not finite (nan, inf)."""
    value = float(token)
    if not math.isfinite(value):
        raise ValueError(token)
    return value


def _identifier(name: str) -> str:
    out = "".join(ch if ch.isalnum() or ch in "_-" else "_" for ch in name.strip())
    return out if out and (out[0].isalpha() or out[0] == "_") else f"_{out}"


def _build_surface(s: _RawSurface, ysym: bool, source: str, length: float):
    """The surface (lengths times ``length`` [m]) and its control parts."""
    if len(s.sections) < 2:
        raise FileFormatError(f"{source}: line {s.line}: surface '{s.name}' has "
                              f"{len(s.sections)} SECTION(s); expected at least 2")
    sx, sy, sz = s.scale
    tx, ty, tz = s.translate
    sections = []
    for sec in s.sections:
        x, y, z, chord, ainc = sec.values[:5]
        extra = {}
        if len(sec.values) > 5 and sec.values[5] > 0 and s.n_span is None:
            # AVL ignores a section's Nspan Sspace where the SURFACE line gives Nspan
            extra["n_span"] = int(sec.values[5])
            if len(sec.values) > 6:
                extra["span_spacing"] = sec.values[6]
        sections.append(Section(leading_edge=(length * (x * sx + tx), length * (y * sy + ty),
                                              length * (z * sz + tz)),
                                chord=length * chord * sx, twist=math.radians(ainc + s.angle),
                                airfoil=sec.airfoil, lift_slope_factor=sec.claf, **extra))
    in_plane = all(abs(sec.leading_edge[1]) < 1e-12 for sec in sections)
    mirrored = s.ydup is not None or (ysym and not in_plane)
    plane = length * s.ydup if s.ydup is not None else 0.0   # AVL: not translated, not scaled
    counts = dict(n_chord=s.n_chord, chord_spacing=s.chord_spacing, span_spacing=s.span_spacing)
    if s.n_span is not None:   # AVL spaces a SURFACE line's Nspan over the whole surface
        counts.update(n_span=s.n_span, span_nodes="whole")
    try:
        surface = LiftingSurface(name=s.name, sections=tuple(sections), mirrored=mirrored,
                                 mirror_plane_y=plane, **counts)
    except ValueError as exc:
        raise FileFormatError(f"{source}: line {s.line}: surface '{s.name}': "
                              f"{problem_text(exc)}") from None
    return surface, _controls(s, surface, source)


def _controls(s: _RawSurface, surface: LiftingSurface, source: str) -> list[ControlSurface]:
    """Control parts from the runs of consecutive sections that list the same control."""
    span = surface.span_coordinates()
    le = surface.leading_edges()
    names = dict.fromkeys(c[0] for sec in s.sections for c in sec.controls)
    parts = []
    for name in names:
        present = [next((c for c in sec.controls if c[0] == name), None) for sec in s.sections]
        k = 0
        while k < len(present):
            if present[k] is None:
                k += 1
                continue
            start = k
            while k + 1 < len(present) and present[k + 1] is not None:
                k += 1
            if k == start:
                warnings.warn(f"{source}: control '{name}' on a single section of surface "
                              f"'{s.name}' spans nothing; ignored", stacklevel=2)
                k += 1
                continue
            if all(present[m][2] == 0.0 for m in range(start, k + 1)):
                kind = "all_moving_tip"          # the whole chord moves (our AVL export's AMT)
                pieces = [(start, k)]
            else:
                kind = "flap" if present[start][2] >= 0 else "leading_edge_flap"
                pieces = _straight_hinge_runs(present, surface, start, k)
            for a, b in pieces:
                _, gain, xh0, hvec, sgn = present[a]
                hv = np.asarray(hvec, dtype=float)
                sense = 1.0 if not hv.any() or float(hv @ (le[b] - le[a])) >= 0 else -1.0
                # tailless rotates a leading-edge flap by -delta (LE down); AVL by +delta
                gain = gain * sense * (-1.0 if kind == "leading_edge_flap" else 1.0)
                parts.append(ControlSurface(
                    name=name, kind=kind, surface=surface.name, span=(span[a], span[b]),
                    hinge=(abs(xh0), abs(present[b][2])),
                    side="both" if surface.mirrored else "right",
                    duplicate_sign=1 if sgn >= 0 else -1, gain=gain,
                    limits=(-math.pi / 2, math.pi / 2)))
            k += 1
    return parts


def _straight_hinge_runs(present: list, surface: LiftingSurface, start: int, end: int
                         ) -> list[tuple[int, int]]:
    """Sections start..end of a control's run cut where its hinge line bends: (first, last)
    section of each stretch whose hinge points (the leading edge plus |Xhinge| of the chord's
    x extent, as a control's hinge fraction is read, :class:`~tailless.geometry.aircraft.
    ControlSurface`) are in line. AVL turns each section interval about its own hinge line; one
    straight axis from end to end would give a flap over a crank in the trailing edge more
    chord at the crank (CL +1.6 % at 10 deg)."""
    le = surface.leading_edges()
    points = {m: le[m] + [abs(present[m][2]) * surface.sections[m].chord
                          * math.cos(surface.sections[m].twist), 0.0, 0.0]
              for m in range(start, end + 1)}
    size = max(1e-12, float(np.ptp(np.array(list(points.values())), axis=0).max()))
    out, a = [], start
    for b in range(start + 2, end + 1):
        line = points[b] - points[a]
        offsets = np.array([points[m] - points[a] for m in range(a + 1, b)])
        off_line = np.linalg.norm(np.cross(offsets, line), axis=1) / np.linalg.norm(line)
        if off_line.max() > 1e-6 * size:
            out.append((a, b - 1))
            a = b - 1
    return out + [(a, end)]
