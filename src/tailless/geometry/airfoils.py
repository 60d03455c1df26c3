"""Airfoil sections: thickness and camber as functions of the chord fraction x/c.

Three families: ``flat`` (zero thickness, zero camber), ``naca4`` (NACA four-digit, closed
trailing edge) and ``coordinates`` (a Selig- or Lednicer-ordered point list, e.g. from an AVL
``AFILE``). Every section is closed at the trailing edge so that upper and lower surfaces meet in
one node there; a coordinate section with a finite trailing-edge gap is closed by removing a
linear thickness ramp (the gap times x/c), which changes the thickness by at most half the gap.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Literal

import numpy as np
from pydantic import field_validator, model_validator
from scipy.interpolate import PchipInterpolator

from ..schema import FrozenModel

# NACA four-digit half-thickness polynomial, closed-trailing-edge variant (last coefficient
# -0.1036 instead of -0.1015), Abbott & von Doenhoff, Theory of Wing Sections, sec. 6.4.
_NACA_T = (0.2969, -0.1260, -0.3516, 0.2843, -0.1036)


class Airfoil(FrozenModel):
    """A wing section, dimensionless (chord 1).

    kind: ``flat`` | ``naca4`` | ``coordinates``; ``naca``: four digits for ``naca4``;
    ``points``: (x, y) pairs for ``coordinates``, any chord length, ordered around the section
    from the trailing edge over either surface to the leading edge and back.
    """

    kind: Literal["flat", "naca4", "coordinates"] = "flat"
    naca: str | None = None
    points: tuple[tuple[float, float], ...] | None = None
    name: str = ""

    @model_validator(mode="before")
    @classmethod
    def _from_string(cls, data):
        """Accept the shorthands 'flat' and 'NACA 2412' / 'naca2412' in files."""
        if isinstance(data, str):
            text = data.strip().lower().replace(" ", "")
            if text == "flat":
                return {"kind": "flat", "name": "flat plate"}
            if text.startswith("naca"):
                return {"kind": "naca4", "naca": text[4:], "name": f"NACA {text[4:]}"}
            raise ValueError("expected 'flat', 'NACA xxxx' or a mapping with 'kind'")
        return data

    @field_validator("naca")
    @classmethod
    def _four_digits(cls, v):
        if v is not None and (len(v) != 4 or not v.isdigit()):
            raise ValueError("expected four digits such as '0012' or '2412'")
        return v

    @model_validator(mode="after")
    def _consistent(self):
        if self.kind == "naca4" and self.naca is None:
            raise ValueError("kind 'naca4' needs 'naca' (four digits)")
        if self.kind == "coordinates":
            if not self.points or len(self.points) < 5:
                raise ValueError("kind 'coordinates' needs at least 5 points")
            points = np.asarray(self.points, dtype=float)
            if not np.ptp(points[:, 1]) <= np.ptp(points[:, 0]):
                raise ValueError(f"points span {np.ptp(points[:, 1]):.3g} in y over a chord of "
                                 f"{np.ptp(points[:, 0]):.3g} in x: not a wing section")
            _split_surfaces(points)  # raises on bad ordering
        return self

    # -- constructors ---------------------------------------------------------------------
    @classmethod
    def flat(cls) -> "Airfoil":
        return cls(kind="flat", name="flat plate")

    @classmethod
    def naca4(cls, digits: str) -> "Airfoil":
        return cls(kind="naca4", naca=digits, name=f"NACA {digits}")

    # -- geometry -------------------------------------------------------------------------
    @property
    def thickness_ratio(self) -> float:
        """Maximum thickness / chord."""
        x = np.linspace(0.0, 1.0, 2001)
        return float(2.0 * self.half_thickness(x).max())

    def camber(self, xc) -> np.ndarray:
        """Camber-line height z/c at chord fractions ``xc`` (array-like in [0, 1])."""
        xc = np.clip(np.asarray(xc, dtype=float), 0.0, 1.0)
        if self.kind == "naca4":
            m, p = int(self.naca[0]) / 100.0, int(self.naca[1]) / 10.0
            if m == 0.0 or p == 0.0:
                return np.zeros_like(xc)
            return np.where(xc < p, m / p**2 * (2 * p * xc - xc**2),
                            m / (1 - p) ** 2 * ((1 - 2 * p) + 2 * p * xc - xc**2))
        if self.kind == "coordinates":
            return _interpolants(self.points)[0](xc)
        return np.zeros_like(xc)

    def half_thickness(self, xc) -> np.ndarray:
        """Half thickness t/(2c) normal to the chord at ``xc`` (array-like in [0, 1])."""
        xc = np.clip(np.asarray(xc, dtype=float), 0.0, 1.0)
        if self.kind == "naca4":
            t = int(self.naca[2:]) / 100.0
            a0, a1, a2, a3, a4 = _NACA_T
            return 5 * t * (a0 * np.sqrt(xc) + xc * (a1 + xc * (a2 + xc * (a3 + xc * a4))))
        if self.kind == "coordinates":
            return _interpolants(self.points)[1](xc)
        return np.zeros_like(xc)

@lru_cache(maxsize=64)
def _interpolants(points: tuple[tuple[float, float], ...]):
    """(camber, half-thickness) interpolants of a coordinate section, TE closed."""
    upper, lower = _split_surfaces(np.asarray(points, dtype=float))
    xs = 0.5 * (1 - np.cos(np.linspace(0, np.pi, 201)))
    yu = PchipInterpolator(upper[:, 0], upper[:, 1])(xs)
    yl = PchipInterpolator(lower[:, 0], lower[:, 1])(xs)
    camber = 0.5 * (yu + yl)
    half = 0.5 * (yu - yl)
    half = np.maximum(half - xs * half[-1], 0.0)  # close the trailing edge (module docstring)
    return PchipInterpolator(xs, camber), PchipInterpolator(xs, half)


def _split_surfaces(pts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Normalize to unit chord and split at the leading edge into (upper, lower), x ascending."""
    i_le = int(np.argmin(pts[:, 0]))
    x0, x1 = pts[i_le, 0], pts[:, 0].max()
    if x1 - x0 <= 0:
        raise ValueError("airfoil points have no chord length")
    pts = (pts - pts[i_le]) / (x1 - x0)
    first, second = pts[: i_le + 1][::-1], pts[i_le:]
    for branch in (first, second):
        if len(branch) < 2 or np.any(np.diff(branch[:, 0]) <= 0):
            raise ValueError("airfoil points must run from the trailing edge round the leading "
                             "edge and back, with x strictly monotonic on each surface")
    if first[:, 1].mean() >= second[:, 1].mean():
        return first, second
    return second, first
