"""Flight conditions: the atmosphere (ISA, or given density, temperature, pressure), speed as Mach
number or true airspeed, flow angles, body rates and control deflections.

ISA: ICAO Standard Atmosphere (ICAO Doc 7488/3, 1993) troposphere and lower stratosphere,
geopotential altitude 0 to 32 km: T0 288.15 K, p0 101325 Pa, lapse -6.5 K/km to 11 km,
isothermal to 20 km, +1.0 K/km to 32 km; R = 287.05287 J/(kg K), gamma 1.4, g0 9.80665 m/s^2.
Viscosity: Sutherland's law, mu = 1.458e-6 T^1.5 / (T + 110.4) Pa s.
"""

from __future__ import annotations

import math
from typing import Annotated

from pydantic import Field, model_validator

from .errors import InputError
from .schema import ANGLE, FrozenModel

GAMMA = 1.4
R_AIR = 287.05287       # J/(kg K)
G0 = 9.80665            # m/s^2
_ISA_LAYERS = ((0.0, 288.15, -0.0065), (11000.0, 216.65, 0.0), (20000.0, 216.65, 0.001),
               (32000.0, 228.65, None))


def isa(altitude: float) -> tuple[float, float, float]:
    """(density [kg/m^3], temperature [K], pressure [Pa]) at geopotential ``altitude`` [m]."""
    if not -500.0 <= altitude <= 32000.0:
        raise InputError("altitude", altitude, "a geopotential altitude in [-500, 32000] m (ISA)")
    p, t = 101325.0, 288.15
    for (h0, t0, lapse), (h1, _, _) in zip(_ISA_LAYERS[:-1], _ISA_LAYERS[1:]):
        top = min(altitude, h1) if altitude >= h0 else altitude
        dh = top - h0
        if lapse == 0.0:
            p_top = p * math.exp(-G0 * dh / (R_AIR * t0))
            t_top = t0
        else:
            t_top = t0 + lapse * dh
            p_top = p * (t_top / t0) ** (-G0 / (lapse * R_AIR))
        p, t = p_top, t_top
        if altitude <= h1:
            break
    return p / (R_AIR * t), t, p


def sutherland_viscosity(temperature: float) -> float:
    """Dynamic viscosity of air [Pa s] at ``temperature`` [K]."""
    return 1.458e-6 * temperature**1.5 / (temperature + 110.4)


class FlightCondition(FrozenModel):
    """A flight condition. Give ``mach`` or ``speed`` (true airspeed [m/s]); the atmosphere as
    ``altitude`` [m] (ISA) or ``density`` [kg/m^3] and ``temperature`` [K] (``pressure`` [Pa]
    optional, else rho R T); alpha, beta [rad]; body rates p, q, r [rad/s] (signs of
    docs/conventions.md);
    control deflections [rad] by name; ``reynolds_length`` [m] for the Reynolds number (default:
    the aircraft's reference chord, supplied by the solver).

    Example: the SARL tunnel condition of Park et al. (2017), Table 3:
    ``FlightCondition(mach=0.3, alpha=deg(3.76), density=1.10557, temperature=287.371)``.
    """

    mach: Annotated[float, Field(ge=0)] | None = None
    speed: Annotated[float, Field(gt=0)] | None = None
    alpha: Annotated[float, ANGLE] = 0.0
    beta: Annotated[float, ANGLE] = 0.0
    p: float = 0.0
    q: float = 0.0
    r: float = 0.0
    deflections: Annotated[dict[str, float], ANGLE] = {}
    altitude: float | None = None
    density: Annotated[float, Field(gt=0)] | None = None
    temperature: Annotated[float, Field(gt=0)] | None = None
    pressure: Annotated[float, Field(gt=0)] | None = None
    reynolds_length: Annotated[float, Field(gt=0)] | None = None

    @model_validator(mode="after")
    def _consistent(self):
        if (self.mach is None) == (self.speed is None):
            raise ValueError("give exactly one of 'mach' and 'speed'")
        if self.mach == 0.0:
            raise ValueError("mach must be > 0 (the coefficients need a dynamic pressure)")
        for name in ("alpha", "beta"):
            v = getattr(self, name)
            if not abs(v) <= math.pi / 2:
                raise ValueError(f"{name} = {math.degrees(v):.6g} deg is outside +-90 deg")
        if self.altitude is not None:
            if self.density is not None or self.temperature is not None:
                raise ValueError("give either 'altitude' (ISA) or 'density' and 'temperature'")
            isa(self.altitude)
        elif (self.density is None) != (self.temperature is None):
            raise ValueError("give both 'density' and 'temperature' (or 'altitude')")
        if self.pressure is not None and self.density is not None:
            ideal = self.density * R_AIR * self.temperature
            if abs(self.pressure / ideal - 1.0) > 0.02:
                raise ValueError(f"pressure {self.pressure} Pa is inconsistent with density and "
                                 f"temperature (rho R T = {ideal:.6g} Pa, more than 2 % apart)")
        return self

    # -- atmosphere ----------------------------------------------------------------------
    @property
    def atmosphere(self) -> tuple[float, float, float]:
        """(density [kg/m^3], temperature [K], pressure [Pa]); sea-level ISA if none given."""
        if self.density is not None:
            p = self.pressure if self.pressure is not None else \
                self.density * R_AIR * self.temperature
            return self.density, self.temperature, p
        return isa(self.altitude if self.altitude is not None else 0.0)

    @property
    def rho(self) -> float:
        return self.atmosphere[0]

    @property
    def speed_of_sound(self) -> float:
        """[m/s]"""
        return math.sqrt(GAMMA * R_AIR * self.atmosphere[1])

    @property
    def V(self) -> float:
        """True airspeed [m/s]."""
        return self.speed if self.speed is not None else self.mach * self.speed_of_sound

    @property
    def M(self) -> float:
        """Mach number."""
        return self.mach if self.mach is not None else self.speed / self.speed_of_sound

    @property
    def dynamic_pressure(self) -> float:
        """0.5 rho V^2 [Pa]."""
        return 0.5 * self.rho * self.V**2

    def reynolds(self, length: float | None = None) -> float:
        """Reynolds number on ``length`` [m] (or ``reynolds_length``)."""
        length = length or self.reynolds_length
        if length is None:
            raise InputError("reynolds length", None, "a length in m (or reynolds_length)")
        return self.rho * self.V * length / sutherland_viscosity(self.atmosphere[1])

    # -- convenience ---------------------------------------------------------------------
    def replace(self, **changes) -> "FlightCondition":
        """A copy with fields changed (validated again)."""
        data = self.model_dump()
        if "mach" in changes and "speed" not in changes:
            data["speed"] = None
        if "speed" in changes and "mach" not in changes:
            data["mach"] = None
        data.update(changes)
        return FlightCondition(**data)

    def nondimensional_rates(self, span: float, chord: float) -> tuple[float, float, float]:
        """(p b/2V, q c/2V, r b/2V)."""
        v2 = 2.0 * self.V
        return self.p * span / v2, self.q * chord / v2, self.r * span / v2
