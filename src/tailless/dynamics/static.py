"""Static stability criteria (Park et al. 2017 sec. II.C) and the neutral point.

Longitudinal: Cm at zero lift > 0 and Cm_alpha < 0 (at trim); directional: Cn_beta > 0;
lateral: Cl_beta < 0 (stability axes). Neutral point: the moment reference about which
Cm_alpha = 0, x_np = x_ref - c Cm_alpha / CN_alpha along the body x axis (geometry x aft), with
CN_alpha the body-axis normal-force slope (so the normal force's moment arm is exact); static
margin (x_np - x_cg) / c.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..derivatives.table import StabilityDerivatives


NEUTRAL = {"Cm at zero lift": 1e-4, "Cn_beta": 1e-4, "Cl_beta": 1e-4}   # per rad; choices
NEUTRAL_MARGIN = 1e-3   # Cm_alpha within this margin [MAC] times CL_alpha: neutral (a choice)


@dataclass(frozen=True)
class Criterion:
    """One criterion: its value, the requirement, whether it is met (strictly) and the
    ``tolerance`` within which the value counts as zero (a neutral verdict, not a flip on
    round-off)."""

    name: str
    value: float
    requirement: str
    satisfied: bool
    tolerance: float = 0.0

    @property
    def verdict(self) -> str:
        """"met", "NOT met", or "neutral" where |value| is within the tolerance."""
        if abs(self.value) <= self.tolerance:
            return f"neutral (|value| <= {self.tolerance:.1g})"
        return "met" if self.satisfied else "NOT met"

    def __str__(self) -> str:
        return f"{self.name:<28}{self.value:>+14.6f}   {self.requirement:<6} {self.verdict}"


@dataclass(frozen=True)
class StaticStability:
    criteria: tuple[Criterion, ...]
    neutral_point_x: float
    static_margin: float | None

    @property
    def stable(self) -> bool:
        return all(c.satisfied for c in self.criteria)

    def table(self) -> str:
        rows = [str(c) for c in self.criteria]
        rows.append(f"{'neutral point x [m]':<28}{self.neutral_point_x:>+14.4f}")
        if self.static_margin is not None:
            rows.append(f"{'static margin [MAC]':<28}{self.static_margin:>+14.4f}")
        return "\n".join(rows)


def static_stability(derivatives: StabilityDerivatives, cm_zero_lift: float | None = None,
                     cg_x: float | None = None) -> StaticStability:
    """The criteria at the derivatives' condition. ``cm_zero_lift``: Cm at zero lift (default:
    extrapolated linearly, Cm0 - Cm_alpha CL0 / CL_alpha); ``cg_x``: c.g. x [m] (geometry) for
    the static margin."""
    st, body = derivatives.stability, derivatives.body
    cl_alpha = st["CL_alpha"]
    if cm_zero_lift is None:
        cm_zero_lift = derivatives.base["Cm"] - st["Cm_alpha"] * derivatives.base["CL"] / cl_alpha
    crit = (Criterion("Cm at zero lift", cm_zero_lift, "> 0", cm_zero_lift > 0,
                      NEUTRAL["Cm at zero lift"]),
            Criterion("Cm_alpha", st["Cm_alpha"], "< 0", st["Cm_alpha"] < 0,
                      NEUTRAL_MARGIN * abs(cl_alpha)),
            Criterion("Cn_beta", st["Cn_beta"], "> 0", st["Cn_beta"] > 0, NEUTRAL["Cn_beta"]),
            Criterion("Cl_beta", st["Cl_beta"], "< 0", st["Cl_beta"] < 0, NEUTRAL["Cl_beta"]))
    ref = derivatives.reference
    x_np = ref.point[0] - ref.chord * body["Cm_alpha"] / body["CN_alpha"]
    margin = None if cg_x is None else (x_np - cg_x) / ref.chord
    return StaticStability(crit, x_np, margin)
