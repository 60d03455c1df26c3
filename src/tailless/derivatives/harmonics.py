"""First harmonics of a forced oscillation's response: what dynamic derivatives are read from.

A coefficient C(t) answering a motion x(t) = A sin(w t) is, once the start has died away,
C0 + Re(c e^(i w t)) + higher harmonics; its first harmonic c (complex) is the discrete Fourier
coefficient over the last whole period. :func:`first_harmonic` also returns c's relative change
from the period before, small once the start has died away.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InputError


def first_harmonic(time: np.ndarray, values: np.ndarray, omega: float) -> tuple[complex, float]:
    """(c, change): the first harmonic c of ``values`` (T,) at ``time`` (T,) [s], equally spaced,
    over the last period 2 pi / ``omega`` [rad/s], values = Re(c e^(i omega t)) + ..., and
    |c - c_before| / |c| with c_before that of the period before (the periods' agreement)."""
    time, values = np.asarray(time, dtype=float), np.asarray(values, dtype=float)
    if time.shape != values.shape or time.ndim != 1 or len(time) < 2:
        raise InputError("values", values.shape, f"one value per time ({time.shape})")
    dt = time[1] - time[0]
    per = int(round(2 * math.pi / (omega * dt)))
    if len(time) < 2 * per:
        raise InputError("time", f"{len(time)} steps", f"at least two periods ({2 * per} steps "
                         f"of {dt:.4g} s at omega {omega:.4g} rad/s)")

    def over(part: slice) -> complex:
        return complex(2.0 / per * np.sum(values[part] * np.exp(-1j * omega * time[part])))
    last, before = over(slice(len(time) - per, None)), over(slice(len(time) - 2 * per,
                                                                  len(time) - per))
    return last, abs(last - before) / max(abs(last), 1e-300)
