"""A derivative set as an AVL stability-derivative file (the layout of AVL's ``ST`` command
output, Drela & Youngren, AVL 3.x): AVL's names and conventions, so that scripts that read AVL's
``.st`` files read ours.

AVL's conventions, which this file follows: stability axes at the reference alpha (x' along
the projected wind, z' down), rolling and yawing moments Cl', Cn' about them; flow derivatives
per radian (``CLa``, ``CLb``), rate derivatives per nondimensional stability-axis rate p' b/2V,
q c/2V, r' b/2V (``CLp``, ``CLq``, ``CLr``); control derivatives per DEGREE (``CLd01``; AVL's
controls are in degrees), the controls numbered d01, d02, ... in the set's order and named in
the header. The base coefficients are the set's own (``CLtot``, ``CDtot``, ...); the Trefftz
plane's entries and the neutral point, which a derivative set does not carry, are left out.
"""

from __future__ import annotations

import math
from pathlib import Path

from .table import StabilityDerivatives

COEFFICIENTS = (("z' force CL ", "CL"), ("y  force CY ", "CY"), ("x' mom.  Cl'", "Cl"),
                ("y  mom.  Cm ", "Cm"), ("z' mom.  Cn'", "Cn"))
FLOW = (("alpha", "a"), ("beta", "b"))
RATES = (("p", "p", "roll rate  p'"), ("q", "q", "pitch rate  q'"), ("r", "r", "yaw rate  r'"))


def _row(label: str, entries: list[tuple[str, float]]) -> str:
    """One line of derivatives, those that print as zero at 6 decimals without a sign."""
    return f" {label}|" + "".join(f"    {name:<6}= {value if abs(value) >= 5e-7 else 0.0:12.6f}"
                                  for name, value in entries)


def st_text(der: StabilityDerivatives, title: str = "tailless") -> str:
    """The text of the file (module docstring)."""
    st, base, ref = der.stability, der.base, der.reference
    point = ref.point
    lines = [" " + "-" * 63, f" tailless stability derivatives ({der.fidelity} {der.method}), "
             "in the layout of AVL's ST output", "", f" Configuration: {title}", "",
             f"  Sref = {ref.area:12.5f}   Cref = {ref.chord:12.5f}   Bref = {ref.span:12.5f}",
             f"  Xref = {point[0]:12.5f}   Yref = {point[1]:12.5f}   Zref = {point[2]:12.5f}",
             "", " Stability axes, X' along the projected wind, Z' down", "",
             f"  Alpha = {math.degrees(der.alpha0):10.5f}     Mach = "
             f"{der.notes.get('mach', float('nan')):10.5f}", "",
             f"  CXtot = {base['CX']:10.5f}     Cltot = {base['Cl']:10.5f}",
             f"  CYtot = {base['CY']:10.5f}     Cmtot = {base['Cm']:10.5f}",
             f"  CZtot = {base['CZ']:10.5f}     Cntot = {base['Cn']:10.5f}", "",
             f"  CLtot = {base['CL']:10.5f}", f"  CDtot = {base['CD']:10.5f}", "",
             " " + "-" * 63, "", " Stability-axis derivatives...", "",
             "                             alpha                beta",
             "                  ----------------    ----------------"]
    for label, coef in COEFFICIENTS:
        lines.append(_row(label, [(f"{coef}{s}", st[f"{coef}_{v}"]) for v, s in FLOW]))
    lines += ["", "                     " + "      ".join(h for _, _, h in RATES),
              "                  " + "    ".join(["----------------"] * 3)]
    for label, coef in COEFFICIENTS:
        lines.append(_row(label, [(f"{coef}{s}", st[f"{coef}_{v}"]) for v, s, _ in RATES]))
    if der.controls:
        numbers = [f"d{k + 1:02d}" for k in range(len(der.controls))]
        lines += ["", "                  " + "".join(f"{name:<16}{d}   " for name, d in
                                                      zip(der.controls, numbers))]
        per_degree = math.pi / 180.0
        for label, coef in COEFFICIENTS + ((" x' force CD", "CD"),):
            lines.append(_row(label, [(f"{coef}{d}", st[f"{coef}_{name}"] * per_degree)
                                      for name, d in zip(der.controls, numbers)]))
    if der.missing:
        lines += ["", " not available (zero here): " + ", ".join(der.missing)]
    return "\n".join(lines) + "\n"


def write_st(der: StabilityDerivatives, path: str | Path, title: str = "tailless") -> Path:
    """Write :func:`st_text` to ``path``."""
    path = Path(path)
    path.write_text(st_text(der, title))
    return path
