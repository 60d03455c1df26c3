"""Handling-quality levels of MIL-F-8785C (1980) for Class IV aircraft (high manoeuvrability).

Flight-phase categories: A (non-terminal, rapid manoeuvring, precision tracking), B
(non-terminal, gradual manoeuvres), C (terminal: take-off, approach, landing). The bounds, with
their paragraphs:

* short period damping ratio (3.2.2.1.2, Table IV): A and C: Level 1 0.35-1.30, Level 2
  0.25-2.00, Level 3 >= 0.15; B: Level 1 0.30-2.00, Level 2 0.20-2.00, Level 3 >= 0.15.
* control anticipation parameter CAP = omega_sp^2 / (n/alpha) [1/(g s^2)] (3.2.2.1.1,
  Figs. 1-3, Class IV): A: Level 1 0.28-3.6 with omega_sp >= 1.0 rad/s, Level 2 0.16-10 with
  omega_sp >= 0.6; B: Level 1 0.085-3.6, Level 2 0.038-10; C: Level 1 0.16-3.6 with
  omega_sp >= 0.87, Level 2 0.096-10 with omega_sp >= 0.6.
* phugoid (3.2.1.2): Level 1 zeta >= 0.04, Level 2 zeta >= 0, Level 3 time to double >= 55 s.
* Dutch roll (3.3.1.1, Table VI, Class IV): A: Level 1 zeta >= 0.19, zeta omega >= 0.35,
  omega >= 1.0; B: Level 1 zeta >= 0.08, zeta omega >= 0.15, omega >= 0.4; C: Level 1
  zeta >= 0.08, zeta omega >= 0.15, omega >= 1.0; Level 2 (all): zeta >= 0.02,
  zeta omega >= 0.05, omega >= 0.4; Level 3: zeta >= 0, omega >= 0.4.
* roll-mode time constant (3.3.1.2, Table VII, Class IV), maximum: A: 1.0 / 1.4 / 10 s;
  B: 1.4 / 3.0 / 10 s; C: 1.0 / 1.4 / 10 s (Levels 1 / 2 / 3).
* spiral, minimum time to double amplitude (3.3.1.3, Table VIII): A and C: 12 / 8 / 4 s;
  B: 20 / 8 / 4 s. A stable spiral meets Level 1.

A mode the model does not have (unclassified or coupled) gets no level, with the reason.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import InputError
from .modes import ModeSet

CATEGORIES = ("A", "B", "C")   # MIL-F-8785C flight phases: nonterminal precision, nonterminal
                               # gradual, terminal

SP_ZETA = {"A": ((0.35, 1.30), (0.25, 2.00), (0.15, math.inf)),
           "B": ((0.30, 2.00), (0.20, 2.00), (0.15, math.inf)),
           "C": ((0.35, 1.30), (0.25, 2.00), (0.15, math.inf))}
CAP = {"A": ((0.28, 3.6, 1.0), (0.16, 10.0, 0.6)), "B": ((0.085, 3.6, 0.0), (0.038, 10.0, 0.0)),
       "C": ((0.16, 3.6, 0.87), (0.096, 10.0, 0.6))}
DUTCH_ROLL = {"A": (0.19, 0.35, 1.0), "B": (0.08, 0.15, 0.4), "C": (0.08, 0.15, 1.0)}
DUTCH_ROLL_L2, DUTCH_ROLL_L3 = (0.02, 0.05, 0.4), (0.0, -math.inf, 0.4)
ROLL_TAU = {"A": (1.0, 1.4, 10.0), "B": (1.4, 3.0, 10.0), "C": (1.0, 1.4, 10.0)}
SPIRAL_T2 = {"A": (12.0, 8.0, 4.0), "B": (20.0, 8.0, 4.0), "C": (12.0, 8.0, 4.0)}


@dataclass(frozen=True)
class Verdict:
    """A handling-quality verdict: the quantity, its value, the level (1, 2, 3; 4 beyond
    Level 3; None when not assessable) and the bound that decided it."""

    item: str
    value: str
    level: int | None
    bound: str

    @property
    def level_text(self) -> str:
        """The level in words, the same everywhere: "Level 1" to "Level 3", "worse than Level
        3", or "-" (not assessed)."""
        if self.level is None:
            return "-"
        return f"Level {self.level}" if self.level < 4 else "worse than Level 3"

    def __str__(self) -> str:
        return f"{self.item:<26}{self.value:<40}{self.level_text:<20}{self.bound}"


def _first(levels):
    """The best level whose test passes, else 4."""
    for level, ok in enumerate(levels, start=1):
        if ok:
            return level
    return 4


def check_category(category: str) -> None:
    """Refuse anything but MIL-F-8785C's flight-phase categories A, B and C."""
    if category not in CATEGORIES:
        raise InputError("category", category, "'A', 'B' or 'C' (MIL-F-8785C flight phases)")


def handling_qualities(modes: ModeSet, category: str = "A", n_alpha: float | None = None
                       ) -> list[Verdict]:
    """Levels for each mode (module docstring). ``n_alpha``: load factor per radian of alpha,
    n/alpha = q S CL_alpha / (m g) [g/rad], for the CAP criterion."""
    check_category(category)
    out = []
    sp = modes.by_name("short period")
    if sp is None:
        out.append(Verdict("short period", "not identified", None, "no mode named short period"))
    else:
        z = sp.damping_ratio
        bounds = SP_ZETA[category]
        level = _first([lo <= z <= hi for lo, hi in bounds]) if sp.stable else 4
        text = f"zeta {z:.3f}" + ("" if sp.oscillatory else " (real roots)") + \
            ("" if sp.stable else ", divergent")
        out.append(Verdict("short-period damping", text, level,
                           f"L1 {bounds[0][0]}-{bounds[0][1]}, L2 {bounds[1][0]}-{bounds[1][1]}"
                           f", L3 >= {bounds[2][0]} (cat. {category})"))
        if n_alpha is not None and sp.stable:
            cap = sp.natural_frequency**2 / n_alpha
            w = sp.natural_frequency
            (l1lo, l1hi, w1), (l2lo, l2hi, w2) = CAP[category]
            level = _first([l1lo <= cap <= l1hi and w >= w1, l2lo <= cap <= l2hi and w >= w2,
                            True])
            out.append(Verdict("CAP", f"{cap:.3f} 1/(g s^2), wn {w:.2f}", level,
                               f"L1 {l1lo}-{l1hi} (wn >= {w1}), L2 {l2lo}-{l2hi} (wn >= {w2})"))
    ph = modes.by_name("phugoid")
    if ph is None:
        out.append(Verdict("phugoid", "not identified", None, "no mode named phugoid"))
    else:
        z = ph.damping_ratio
        t2 = ph.time_to_half_or_double if not ph.stable else math.inf
        level = _first([z >= 0.04, z >= 0.0, t2 >= 55.0])
        out.append(Verdict("phugoid damping", f"zeta {z:.4f}" + ("" if ph.stable else
                                                                 f", T2 {t2:.1f} s"),
                           level, "L1 zeta >= 0.04, L2 zeta >= 0, L3 T2 >= 55 s"))
    dr = modes.by_name("Dutch roll")
    if dr is None:
        out.append(Verdict("Dutch roll", "not identified", None, "no oscillatory mode with "
                           "sideslip"))
    else:
        z, w = dr.damping_ratio, dr.natural_frequency
        checks = [DUTCH_ROLL[category], DUTCH_ROLL_L2, DUTCH_ROLL_L3]
        level = _first([z >= a and z * w >= b and w >= c for a, b, c in checks])
        zl, zwl, wl = DUTCH_ROLL[category]
        out.append(Verdict("Dutch roll", f"zeta {z:.3f}, zeta wn {z * w:.3f}, wn {w:.3f}",
                           level, f"L1 zeta >= {zl}, zeta wn >= {zwl}, wn >= {wl}; "
                                  "L2 0.02, 0.05, 0.4"))
    roll = modes.by_name("roll subsidence")
    if roll is None:
        out.append(Verdict("roll mode", "not identified", None,
                           "no real roll root (coupled roll-spiral?)"))
    else:
        tau = roll.time_constant if roll.stable else math.inf
        limits = ROLL_TAU[category]
        level = _first([tau <= t for t in limits])
        out.append(Verdict("roll-mode time constant", f"tau {tau:.3f} s" if roll.stable else
                           "unstable", level, f"max L1 {limits[0]}, L2 {limits[1]}, "
                                              f"L3 {limits[2]} s"))
    spiral = modes.by_name("spiral")
    if spiral is None:
        out.append(Verdict("spiral", "not identified", None, "no slow real lateral root"))
    else:
        t2 = math.inf if spiral.stable or spiral.neutral else spiral.time_to_half_or_double
        limits = SPIRAL_T2[category]
        level = _first([t2 >= t for t in limits])
        out.append(Verdict("spiral time to double", "stable" if math.isinf(t2) else
                           f"T2 {t2:.1f} s", level, f"min L1 {limits[0]}, L2 {limits[1]}, "
                                                    f"L3 {limits[2]} s"))
    return out
