"""What an unsteady run gives at each step (both potential methods' time marching)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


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
