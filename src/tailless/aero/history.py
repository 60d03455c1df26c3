"""What an unsteady run takes and gives (both potential methods' time marching): its checked
time step, its state between steps (to store and resume), and its history, step by step."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..conditions import FlightCondition
from ..errors import InputError
from ..geometry.aircraft import Aircraft
from .coefficients import HARMONIC
from .motion import Motion
from .run_folder import step_digest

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


def check_free_wake(free: bool, core, theta) -> None:
    """Refuse a ``core`` radius that is not > 0 [m] or given without a ``free`` wake, and an
    opening ratio ``theta`` outside (0, 1) (None: direct sums)."""
    if core is not None and (not free or isinstance(core, bool) or not (
            isinstance(core, (int, float)) and math.isfinite(core) and core > 0)):
        raise InputError("core", core, "a core radius > 0 [m] of a free wake (wake='free')")
    if theta is not None and (isinstance(theta, bool) or not (
            isinstance(theta, (int, float)) and 0 < theta < 1)):
        raise InputError("theta", theta, "an opening ratio from 0 to 1, or None (direct sums)")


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


class RunState:
    """A time-marching run's state between steps, to store and resume (:mod:`.run_folder`):
    the trailing-edge strengths shed after each step ``shed`` (steps + 1, S), the surface's
    strengths one and two steps back ``before`` (2, P) (for d/dt), the coefficients so far
    ``values``, each step's digest of the winds the motion gave, the largest induced speed at a
    free wake's node a step; ``dt`` [s]. :meth:`extra` and :meth:`take` carry a method's own."""

    def __init__(self, motion, steps: int, strips: int, surface: int, dt: float):
        self.motion, self.dt = motion, dt
        self.shed = np.zeros((steps + 1, strips))
        self.before = np.zeros((2, surface))
        self.values = np.zeros((len(HARMONIC), steps))
        self.digests = np.zeros((steps, 16), dtype=np.uint8)
        self.wake_speed = np.zeros(steps)
        self.done = 0

    def winds(self, n: int) -> tuple:
        """The relative winds of step ``n`` (a method's points), their digest kept."""
        raise NotImplementedError

    def digest(self, n: int, *winds) -> None:
        self.digests[n - 1] = np.frombuffer(step_digest(*winds), dtype=np.uint8)

    def record(self, n: int, c) -> None:
        self.values[:, n - 1] = [getattr(c, k) for k in HARMONIC]
        self.done = n

    def extra(self) -> dict:
        """A method's own arrays to store (none)."""
        return {}

    def take(self, state: dict) -> None:
        """Take a method's own arrays back from a stored ``state`` (none)."""

    def state(self, n: int) -> dict:
        return {"step": np.array(n), "shed": self.shed[:n + 1], "before": self.before,
                "values": self.values[:, :n], "digests": self.digests[:n],
                "wake_speed": self.wake_speed[:n], **self.extra()}

    def resume(self, state: dict | None, where) -> int:
        """Take a stored ``state`` (None: none) after checking that this motion gives the
        winds it was given; the step to go on from."""
        if state is None:
            return 0
        n = min(int(state["step"]), self.values.shape[1])
        for k in range(1, n + 1):
            self.winds(k)
        if not np.array_equal(self.digests[:n], state["digests"][:n]):
            raise InputError("motion", type(self.motion).__name__, f"the motion of the run "
                             f"stored in {where}, or a new folder")
        self.shed[:n + 1] = state["shed"][:n + 1]
        self.values[:, :n] = state["values"][:, :n]
        self.wake_speed[:n] = state["wake_speed"][:n]
        self.before = state["before"]
        self.take(state)
        self.done = n
        return n

    def history(self, settings: dict, scale: float = 1.0) -> UnsteadyHistory:
        """The history so far, its circulation the shed strengths over ``scale``."""
        n = self.done
        return UnsteadyHistory(np.arange(1, n + 1) * self.dt,
                               {k: self.values[i, :n].copy() for i, k in enumerate(HARMONIC)},
                               self.shed[1:n + 1] / scale, settings, self.wake_speed[:n].copy())
