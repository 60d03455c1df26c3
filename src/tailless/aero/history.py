"""What an unsteady run takes and gives (both potential methods' time marching): its checked
time step, and its history, step by step."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..conditions import FlightCondition
from ..errors import InputError
from ..geometry.aircraft import Aircraft
from .motion import Motion

STEPS_PER_CHORD = 16   # default time step: the flight of 1/16 reference chord (Katz & Plotkin's
                       # V dt / c for their impulsive starts)


def check_run(motion, steps) -> None:
    """Refuse a ``motion`` that is not a Motion and ``steps`` that are not a whole number from
    1 to 100,000."""
    if not isinstance(motion, Motion):
        raise InputError("motion", type(motion).__name__, "a tailless Motion (SteadyFlight, "
                         "Oscillation)")
    if isinstance(steps, bool) or not isinstance(steps, int) or not 1 <= steps <= 100_000:
        raise InputError("steps", steps, "a whole number from 1 to 100,000")


def time_step(aircraft: Aircraft, condition: FlightCondition, dt) -> float:
    """``dt`` [s] checked (> 0), or by default the flight of 1/STEPS_PER_CHORD reference chord
    at ``condition``'s speed."""
    dt = aircraft.reference.chord / (STEPS_PER_CHORD * condition.V) if dt is None else dt
    if isinstance(dt, bool) or not (isinstance(dt, (int, float)) and math.isfinite(dt)
                                    and dt > 0):
        raise InputError("dt", dt, "a time step > 0 [s]")
    return float(dt)


@dataclass(frozen=True)
class UnsteadyHistory:
    """What a run gives at each step: ``time`` (T,) [s] and ``coefficients`` {name: (T,)} (body
    and, about the mean condition's flow angles, wind axes: CL, CD_nearfield (the loads' drag)),
    ``circulation`` (T, S) [m^2/s] of the trailing-edge strips (the panel method's: its wake's
    jumps), the run's settings, and
    ``wake_speed`` (T,) [m/s], the largest velocity the body and the wake induce at a free
    wake's node (zero for a prescribed wake)."""

    time: np.ndarray
    coefficients: dict
    circulation: np.ndarray
    settings: dict = field(default_factory=dict)
    wake_speed: np.ndarray = field(default_factory=lambda: np.zeros(0))

    def __getitem__(self, name: str) -> np.ndarray:
        return self.coefficients[name]
