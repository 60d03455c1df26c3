"""Linear time responses of a linear model (open loop, or closed by a stability augmentation
design): a control's step, impulse or doublet, or an initial condition, by python-control's
simulation of the longitudinal and lateral blocks (``forced_response``: the input linear
between the time points, 1 / STEPS_PER_SECOND apart, so a doublet's switches take one step; an
impulse is the response from the state it leaves, x(0+) = B times its area). States as the
linear model names them (u, w [m/s], q [rad/s], theta [rad]; v [m/s], p, r [rad/s], phi, psi
[rad]), small perturbations about the reference flight.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..dynamics.linear import LinearModel, StateSpaceBlock
from ..errors import InputError

KINDS = ("step", "impulse", "doublet", "initial")
STEPS_PER_SECOND = 100


@dataclass(frozen=True)
class Response:
    """A time response: ``time`` (n,) [s], ``states`` {name: (n,)} of both blocks, the
    ``input`` (n,) [rad] of ``control`` (zero for an initial-condition response), what it
    was (``kind``, ``closed_loop``) and ``notes`` (a nonlinear run's saturated actuators)."""

    time: np.ndarray
    states: dict[str, np.ndarray]
    input: np.ndarray
    control: str | None
    kind: str
    closed_loop: bool
    notes: tuple[str, ...] = ()


def input_signal(kind: str, time: np.ndarray, amplitude: float, width: float) -> np.ndarray:
    """The input [rad] of a step or doublet at ``time`` (n,) [s] (zero otherwise)."""
    if kind == "step":
        return np.full_like(time, amplitude)
    if kind == "doublet":      # +amplitude for ``width`` seconds, then -amplitude as long
        return amplitude * ((time < width).astype(float) - ((time >= width) &
                                                            (time < 2 * width)))
    return np.zeros_like(time)     # an impulse acts through the initial state (_simulate)


def input_gains(control: str | dict | None) -> dict[str, float]:
    """{control: gain} of an input on ``control``: one control (gain 1), or several moved
    together ({"elevon_left": 1, "elevon_right": 1} a pitch input, -1 and 1 a roll input)."""
    if control is None:
        return {}
    if isinstance(control, str):
        return {control: 1.0}
    return {str(name): float(gain) for name, gain in dict(control).items()}


def linear_response(lin: LinearModel, kind: str = "doublet",
                    control: str | dict | None = None,
                    amplitude: float = np.radians(1.0), width: float = 1.0,
                    duration: float = 20.0, initial: dict[str, float] | None = None,
                    sas=None) -> Response:
    """The response of ``lin`` (or of ``sas.closed_loop``, a
    :class:`~.augmentation.SasDesign` of it) to a ``kind`` of input on ``control``
    (a control's name, or {name: gain} for several moved together, :func:`input_gains`;
    ``amplitude`` [rad], an impulse's area [rad s]; a doublet's half ``width`` [s]), or from
    the ``initial`` state perturbations ({state: value}) for ``kind="initial"``, over
    ``duration`` [s]."""
    model = sas.closed_loop if sas is not None else lin
    check_response_input(kind, control, duration, width, initial, model.longitudinal.inputs)
    time = np.linspace(0.0, duration, int(round(duration * STEPS_PER_SECOND)) + 1)
    signal = input_signal(kind, time, float(amplitude), width)
    states = {}
    for block in (model.longitudinal, model.lateral):
        kick = float(amplitude) if kind == "impulse" else 0.0
        states.update(_simulate(block, input_gains(control), signal, time, initial or {},
                                kick))
    unknown = [k for k in (initial or {}) if k not in states]
    if unknown:
        raise InputError("initial", unknown[0], "a state among " + ", ".join(states))
    return Response(time, states, signal, control, kind, sas is not None)


def check_response_input(kind: str, control: str | dict | None, duration: float,
                         width: float, initial: dict | None, controls) -> None:
    """Refuse an unknown ``kind``, a ``control`` (or one of several) not among ``controls``,
    a gain that is not finite, an initial-condition
    response without ``initial``, a ``duration`` [s] not from 0 to 3600 s or a doublet wider
    than half of it."""
    if kind not in KINDS:
        raise InputError("kind", kind, f"one of {', '.join(KINDS)}")
    if kind == "initial":
        if not initial:
            raise InputError("initial", initial, "state perturbations, e.g. {'w': 1.0}")
    else:
        gains = input_gains(control) if control is not None else {None: 1.0}
        for name, gain in gains.items():
            if name not in controls:
                raise InputError("control", name, "one of the model's controls: "
                                 + ", ".join(controls))
            if not math.isfinite(gain):
                raise InputError(f"control[{name!r}]", gain, "a finite gain")
    if not (np.isfinite(duration) and 0 < duration <= 3600):
        raise InputError("duration", duration, "a time from 0 to 3600 s")
    if kind == "doublet" and not (np.isfinite(width) and 0 < 2 * width <= duration):
        raise InputError("width", width, f"a half width up to half the duration ({duration} s)")


def _simulate(block: StateSpaceBlock, gains: dict[str, float], signal: np.ndarray,
              time: np.ndarray, initial: dict[str, float], kick: float
              ) -> dict[str, np.ndarray]:
    import control as ct
    column = np.zeros((len(block.states), 1))
    for name, gain in gains.items():
        column[:, 0] += gain * block.B[:, block.inputs.index(name)]
    system = ct.ss(block.A, column, np.eye(len(block.states)),
                   np.zeros((len(block.states), 1)))
    x0 = np.array([float(initial.get(s, 0.0)) for s in block.states]) + kick * column[:, 0]
    out = ct.forced_response(system, time, signal, X0=x0)
    return {name: np.asarray(out.states[k]) for k, name in enumerate(block.states)}
