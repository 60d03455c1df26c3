"""AVL mass files (.mass; Drela & Youngren, AVL 3.x User Primer, "Mass file"), read and written.

Read: ``Lunit``, ``Munit``, ``Tunit`` (a factor to SI and a unit name), ``g`` and ``rho``
(``name = value [unit]``); ``*`` lines of multipliers and ``+`` lines of adders for the columns
of the rows after them; rows of up to ten numbers, ``mass x y z [Ixx Iyy Izz Ixy Ixz Iyz]``
(missing columns are 0), each item's inertias about its own c.g.; comments after ``#`` or
``!``. The items are summed as AVL does: mass, c.g., and the inertias about the c.g. by the
parallel-axis rule, products as integrals (Ixz = integral x z dm). Lunit also scales the
lengths of the .avl file it goes with (:func:`~tailless.io.avl.read_avl`).

Mapping to :class:`~tailless.geometry.aircraft.MassProperties` (SI, body axes x forward, z
down): AVL's axes are the geometry frame (x aft, z up), and turning both x and z round leaves
integral x z dm as it is, so Ixz is AVL's. Ixy, Iyz and a c.g. off the plane y = 0 have no
place in the symmetric equations of motion: they are left out with a warning. ``g`` and ``rho``
are run-case defaults in AVL; tailless takes the atmosphere from the flight condition and
standard gravity, so they are read past.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np

from ..conditions import G0, isa
from ..errors import FileFormatError
from ..geometry.aircraft import MassProperties
from ..schema import problem_text
from .text import read_text, strip_comment

_COLUMNS = 10
_UNITS = ("Lunit", "Munit", "Tunit")
_READ_PAST = ("g", "rho")


def read_avl_mass(path: str | Path) -> tuple[MassProperties, float]:
    """(mass properties in SI, Lunit [m]) of an AVL mass file (module docstring)."""
    return parse_avl_mass(read_text(path), str(path))


def parse_avl_mass(text: str, source: str = "<mass>") -> tuple[MassProperties, float]:
    """(mass properties in SI, Lunit [m]) from the text of an AVL mass file."""
    units = {u: 1.0 for u in _UNITS}
    factor, adder = np.ones(_COLUMNS), np.zeros(_COLUMNS)
    rows = []
    for number, raw in enumerate(text.splitlines(), start=1):
        line = strip_comment(raw).strip()
        if not line:
            continue
        where = f"{source}: line {number}"
        if "=" in line:
            key, value = (p.strip() for p in line.split("=", 1))
            if key not in _UNITS + _READ_PAST:
                raise FileFormatError(f"{where}: unknown parameter '{key}'; expected one of "
                                      f"{', '.join(_UNITS + _READ_PAST)}")
            number_value = _numbers(value.split()[:1], where, f"{key} = value [unit]")[0]
            if key in _UNITS:
                if not number_value > 0:
                    raise FileFormatError(f"{where}: {key} must be positive, got {value}")
                units[key] = number_value
            continue
        if line[0] in "*+":
            values = _numbers(line[1:].split(), where, "up to ten numbers")
            target = factor if line[0] == "*" else adder
            target[:len(values)] = values
            continue
        values = _numbers(line.split(), where, "mass x y z [Ixx Iyy Izz Ixy Ixz Iyz]")
        row = np.zeros(_COLUMNS)
        row[:len(values)] = values
        rows.append(factor * row + adder)
    if not rows:
        raise FileFormatError(f"{source}: no mass rows (mass x y z [Ixx Iyy Izz Ixy Ixz Iyz])")
    return _total(np.array(rows), units, source), units["Lunit"]


def _numbers(tokens: list[str], where: str, expected: str) -> list[float]:
    try:
        values = [float(t) for t in tokens]
    except ValueError:
        raise FileFormatError(f"{where}: expected {expected}, got '{' '.join(tokens)}'") from None
    if not values or len(values) > _COLUMNS:
        raise FileFormatError(f"{where}: expected {expected}, got {len(values)} numbers")
    return values


def _total(rows: np.ndarray, units: dict, source: str) -> MassProperties:
    """The items' sum about their common c.g., in SI (module docstring)."""
    m, xyz, own = rows[:, 0], rows[:, 1:4], rows[:, 4:]
    total = m.sum()
    if not total > 0:
        raise FileFormatError(f"{source}: total mass {total:g}; expected a positive mass")
    cg = (m[:, None] * xyz).sum(0) / total
    d = xyz - cg
    second = np.einsum("i,ij,ik->jk", m, d, d)   # integral of (x_j x_k) dm about the c.g.
    ixx = own[:, 0].sum() + second[1, 1] + second[2, 2]
    iyy = own[:, 1].sum() + second[0, 0] + second[2, 2]
    izz = own[:, 2].sum() + second[0, 0] + second[1, 1]
    ixy, ixz, iyz = own[:, 3].sum() + second[0, 1], own[:, 4].sum() + second[0, 2], \
        own[:, 5].sum() + second[1, 2]
    length, mass_unit = units["Lunit"], units["Munit"]
    inertia = mass_unit * length**2
    scale = max(ixx, iyy, izz)
    left_out = [f"{name} = {value:.4g}" for name, value in (("Ixy", ixy), ("Iyz", iyz))
                if abs(value) > 1e-9 * scale]
    if abs(cg[1]) > 1e-9 * max(np.abs(xyz).max(), 1e-300):
        left_out.append(f"c.g. y = {cg[1]:.4g}")
    if left_out:
        warnings.warn(f"{source}: {', '.join(left_out)} (file units) left out: the equations "
                      "of motion are those of an aircraft symmetric about y = 0", stacklevel=3)
    try:
        return MassProperties(mass=total * mass_unit, Ixx=ixx * inertia, Iyy=iyy * inertia,
                              Izz=izz * inertia, Ixz=ixz * inertia,
                              cg=(cg[0] * length, 0.0, cg[2] * length))
    except ValueError as exc:
        raise FileFormatError(f"{source}: the items sum to mass properties no body has "
                              f"({problem_text(exc)})") from None


def avl_mass_text(mass: MassProperties, title: str) -> str:
    """An AVL mass file of one item: the whole aircraft at its c.g., SI units, with AVL's
    run-case defaults g (standard gravity) and rho (sea level, ISA), without which AVL's
    trim by velocity takes g = rho = 1 and trims another flight."""
    x, y, z = mass.cg
    return "\n".join([
        f"# {title}: mass properties written by tailless (SI units)",
        "Lunit = 1.0 m", "Munit = 1.0 kg", "Tunit = 1.0 s",
        f"g = {G0:.9g}", f"rho = {isa(0.0)[0]:.9g}",
        "#  mass  x  y  z  Ixx  Iyy  Izz  Ixy  Ixz  Iyz",
        f"{mass.mass:.9g} {x:.9g} {y:.9g} {z:.9g} {mass.Ixx:.9g} {mass.Iyy:.9g} "
        f"{mass.Izz:.9g} 0 {mass.Ixz:.9g} 0", ""])
