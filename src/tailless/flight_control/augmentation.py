"""Stability augmentation: feedback that closes the open-loop instabilities of a linear model
through its allocated effectors, with the closed-loop modes, their MIL-F-8785C levels and the
stability margins at the actuators.

The loops command moment coefficients (virtual controls: Cm for the longitudinal block, Cl and
Cn for the lateral one, stability axes), which the weighted pseudo-inverse of the effectors
(:func:`~.allocation.allocate`'s ``"pinv"``, its map P: deflections = P [Cl, Cm, Cn]) turns
into deflections, so the plant's virtual input matrix is B P. Designs (:func:`design_sas`):

- ``"lqr"``: linear-quadratic regulators on each block (python-control's ``lqr``), the
  weights by Bryson's rule: Q = diag(1 / x_max^2) with x_max u 0.1 V, w V sin 5 deg, q 10 deg/s,
  theta 10 deg; v V sin 5 deg, p 30 deg/s, r 10 deg/s, phi 10 deg (psi not fed back: the
  heading is left free), R = diag(1 / C_max^2), C_max the smallest pure moment of either sign
  the effectors reach on the axis (the attainable set), so that full authority costs as much
  as the largest state excursion.
- ``"dampers"``: the classical rate dampers, each loop alone (pitch rate to Cm, roll rate to
  Cl, yaw rate to Cn; gains in moment coefficient per rad/s), its gain the smallest on a
  logarithmic scan (SCAN: 1e-4 to 1 of the authority gain, the one that spends the axis's
  C_max at the rate's Bryson excursion) that brings its mode to the TARGETS damping (short
  period zeta 0.5, Dutch roll zeta 0.4, the roll mode's time constant 1 s), or none where no
  gain does (said in the design's notes: a rate damper cannot close a static instability).

Margins: the loop broken at each virtual channel's actuator (first order, ACTUATOR_BANDWIDTH
rad/s: Stevens & Lewis' 20.2 rad/s F-16 actuator rounded), the other loops closed:
python-control's ``stability_margins`` of the broken loop's return ratio (gain margin in dB,
phase margin in deg). The closed-loop modes and levels are those of the rigid airframe with the
feedback (the actuators' lag is in the margins, not in the modes).
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from dataclasses import dataclass

import numpy as np

from ..dynamics.handling import ROLL_TAU, handling_qualities
from ..dynamics.linear import LinearModel, StateSpaceBlock
from ..dynamics.modes import ModeSet, modes
from ..errors import InputError
from .allocation import AXES, Effectors, allocate, attainable_moments

ACTUATOR_BANDWIDTH = 20.0       # [rad/s] first-order actuator of every control
DESIGNS = ("lqr", "dampers")
TARGETS = {"short period": 0.5,   # zeta: a margin above MIL-F-8785C Level 1's 0.35 (SP_ZETA)
           "Dutch roll": 0.4,     # zeta: Table VI's Class IV, Category A, combat and attack
           "roll time constant": ROLL_TAU["A"][0]}   # [s] Level 1, Category A (Table VII)
SCAN = np.logspace(-4, 0, 81)   # damper gains tried, of the authority gain (module docstring)
# Bryson's largest excursions (module docstring): per state, as functions of the speed V
LONGITUDINAL_SCALE = {"u": lambda v: 0.1 * v, "w": lambda v: v * math.sin(math.radians(5)),
                      "q": lambda v: math.radians(10), "theta": lambda v: math.radians(10)}
LATERAL_SCALE = {"v": lambda v: v * math.sin(math.radians(5)), "p": lambda v: math.radians(30),
                 "r": lambda v: math.radians(10), "phi": lambda v: math.radians(10)}


@dataclass(frozen=True)
class Loop:
    """One feedback path: from ``state`` to the virtual control ``axis`` (Cl, Cm or Cn) with
    ``gain`` [moment coefficient per state unit: rad/s, m/s or rad], the command being minus
    gain times the state."""

    axis: str
    state: str
    gain: float


@dataclass(frozen=True)
class Margin:
    """The stability margins with the loop broken at ``axis``'s actuator: ``gain_db``,
    ``phase_deg`` (inf where the loop never crosses), at ``gain_crossover`` and
    ``phase_crossover`` [rad/s]."""

    axis: str
    gain_db: float
    phase_deg: float
    gain_crossover: float
    phase_crossover: float


@dataclass(frozen=True)
class SasDesign:
    """A stability augmentation design: its ``method``, the ``loops`` (nonzero gains), the
    gain matrices ``K_longitudinal`` (1, 4: Cm from u, w, q, theta) and ``K_lateral`` (2, 5:
    Cl, Cn from v, p, r, phi, psi), the ``allocation`` map P (m, 3) [rad per moment
    coefficient], the ``open_loop`` and ``closed_loop`` linear models and modes, the closed
    loop's MIL-F-8785C ``levels``, the ``margins`` per virtual channel, the ``effectors``
    (the rows of P), and ``notes``."""

    method: str
    loops: tuple[Loop, ...]
    K_longitudinal: np.ndarray
    K_lateral: np.ndarray
    allocation: np.ndarray
    open_loop: LinearModel
    closed_loop: LinearModel
    open_modes: ModeSet
    closed_modes: ModeSet
    levels: list
    margins: tuple[Margin, ...]
    effectors: tuple[str, ...] = ()
    notes: tuple[str, ...] = ()


def allocation_map(eff: Effectors) -> np.ndarray:
    """P (m, 3): the deflection increments of each unit moment command (columns Cl, Cm, Cn),
    by the weighted pseudo-inverse."""
    return np.array([list(allocate(eff, {axis: 1.0}, "pinv").increments.values())
                     for axis in AXES]).T


def _virtual_blocks(lin: LinearModel, eff: Effectors):
    """The longitudinal and lateral virtual input matrices (4, 1) and (5, 2)."""
    index = [lin.longitudinal.inputs.index(n) for n in eff.names]
    p = allocation_map(eff)
    b_lon = lin.longitudinal.B[:, index] @ p[:, [1]]
    b_lat = lin.lateral.B[:, index] @ p[:, [0, 2]]
    return b_lon, b_lat, p


def _closed(block: StateSpaceBlock, b_virtual: np.ndarray, k: np.ndarray) -> StateSpaceBlock:
    return dataclasses.replace(block, A=block.A - b_virtual @ k)


def _lqr_gains(lin: LinearModel, b_lon, b_lat, eff: Effectors):
    import control
    most = _authority(eff)
    if min(most.values()) <= 0:
        weak = [a for a, v in most.items() if v <= 0]
        raise InputError("effectors", eff.names, f"controls that reach both signs of "
                         f"{', '.join(weak)} (an LQR needs every axis it commands)")
    v = lin.speed
    q_lon = np.diag([1 / LONGITUDINAL_SCALE[s](v) ** 2 for s in ("u", "w", "q", "theta")])
    k_lon, _, _ = control.lqr(lin.longitudinal.A, b_lon, q_lon, np.diag([1 / most["Cm"] ** 2]))
    a_lat, b4 = lin.lateral.A[:4, :4], b_lat[:4]            # psi left out
    q_lat = np.diag([1 / LATERAL_SCALE[s](v) ** 2 for s in ("v", "p", "r", "phi")])
    k4, _, _ = control.lqr(a_lat, b4, q_lat, np.diag([1 / most["Cl"] ** 2, 1 / most["Cn"] ** 2]))
    return np.asarray(k_lon), np.hstack([np.asarray(k4), np.zeros((2, 1))])


def _authority(eff: Effectors) -> dict[str, float]:
    """The smallest pure moment of either sign each axis reaches (the attainable set)."""
    reach = attainable_moments(eff).pure
    return {axis: min(reach[axis + "+"], reach[axis + "-"]) for axis in AXES}


def _damper_gains(lin: LinearModel, b_lon, b_lat, eff: Effectors):
    """Each rate damper's smallest gain on SCAN that meets its TARGETS (module docstring)."""
    notes = []
    k_lon, k_lat = np.zeros((1, 4)), np.zeros((2, 5))
    most, v = _authority(eff), lin.speed

    def scan(set_gain, meets, what, axis, rate):
        top = most[axis] / rate
        set_gain(0.0)
        if meets():
            notes.append(f"{what}: its target is met without it; left open")
            return
        for g in SCAN * top:
            set_gain(g)
            if meets():
                return
        set_gain(0.0)
        notes.append(f"{what}: no gain up to {top:.3g} (the {axis} authority at "
                     f"{math.degrees(rate):g} deg/s) meets its target; left open")

    def short_period_damped():
        mode = modes(_model(lin, k_lon, k_lat, b_lon, b_lat)).by_name("short period")
        return mode is not None and mode.oscillatory and mode.damping_ratio >= TARGETS[
            "short period"]

    def dutch_roll_damped():
        mode = modes(_model(lin, k_lon, k_lat, b_lon, b_lat)).by_name("Dutch roll")
        return mode is None or mode.damping_ratio >= TARGETS["Dutch roll"]

    def roll_fast():
        mode = modes(_model(lin, k_lon, k_lat, b_lon, b_lat)).by_name("roll subsidence")
        return mode is not None and mode.stable and mode.time_constant <= TARGETS[
            "roll time constant"]

    q, p, r = (lin.longitudinal.states.index("q"), lin.lateral.states.index("p"),
               lin.lateral.states.index("r"))
    scan(lambda g: k_lon.__setitem__((0, q), g), short_period_damped, "pitch damper (q to Cm)",
         "Cm", LONGITUDINAL_SCALE["q"](v))
    scan(lambda g: k_lat.__setitem__((1, r), g), dutch_roll_damped, "yaw damper (r to Cn)",
         "Cn", LATERAL_SCALE["r"](v))
    scan(lambda g: k_lat.__setitem__((0, p), g), roll_fast, "roll damper (p to Cl)", "Cl",
         LATERAL_SCALE["p"](v))
    return k_lon, k_lat, notes


def _model(lin: LinearModel, k_lon, k_lat, b_lon, b_lat) -> LinearModel:
    return dataclasses.replace(lin, longitudinal=_closed(lin.longitudinal, b_lon, k_lon),
                               lateral=_closed(lin.lateral, b_lat, k_lat))


def _margins(lin: LinearModel, k_lon, k_lat, b_lon, b_lat) -> tuple[Margin, ...]:
    """Loop-at-a-time margins at each virtual channel's actuator (module docstring)."""
    import control
    out = []
    for axis, a, b, k, row in (("Cm", lin.longitudinal.A, b_lon, k_lon, 0),
                               ("Cl", lin.lateral.A, b_lat, k_lat, 0),
                               ("Cn", lin.lateral.A, b_lat, k_lat, 1)):
        if not np.any(k[row]):
            out.append(Margin(axis, math.inf, math.inf, math.nan, math.nan))
            continue
        n, m = a.shape[0], b.shape[1]
        w = ACTUATOR_BANDWIDTH
        others = k.copy()         # the other channels' loops closed, this one broken
        others[row] = 0.0
        # states: the airframe's x and the actuators' outputs z: x' = A x + B z,
        # z' = w (-K_others x + e_row r - z); the return ratio is K_row x / r
        big_a = np.block([[a, b], [-w * others, -w * np.eye(m)]])
        big_b = np.zeros((n + m, 1))
        big_b[n + row, 0] = w
        big_c = np.hstack([k[[row]], np.zeros((1, m))])
        loop = control.ss(big_a, big_b, big_c, np.zeros((1, 1)))
        with warnings.catch_warnings():     # python-control compares NaN phases of
            warnings.simplefilter("ignore", RuntimeWarning)   # loops that never cross
            gm, pm, _, wpc, wgc, _ = control.stability_margins(loop)
        out.append(Margin(axis, 20 * math.log10(gm) if gm > 0 and math.isfinite(gm) else
                          math.inf, float(pm), float(wgc), float(wpc)))
    return tuple(out)


def root_locus(lin: LinearModel, eff: Effectors, state: str, axis: str,
               gains) -> np.ndarray:
    """(len(gains), n) the eigenvalues of the block of ``state`` closed by the one loop
    ``axis`` = -gain ``state`` (a moment coefficient per state unit) through the allocated
    effectors, each row for one of ``gains``; columns sorted by real part then imaginary."""
    b_lon, b_lat, _ = _virtual_blocks(lin, eff)
    blocks = {"Cm": (lin.longitudinal, b_lon, 0), "Cl": (lin.lateral, b_lat, 0),
              "Cn": (lin.lateral, b_lat, 1)}
    if axis not in blocks:
        raise InputError("axis", axis, "Cl, Cm or Cn")
    block, b, column = blocks[axis]
    if state not in block.states:
        raise InputError("state", state, f"a state of the {axis} loop's block: "
                         + ", ".join(block.states))
    pick = np.zeros(len(block.states))
    pick[block.states.index(state)] = 1.0
    gains = np.atleast_1d(np.asarray(gains, dtype=float))
    if not np.isfinite(gains).all():
        raise InputError("gains", gains.tolist(), "finite gains")
    return np.array([np.sort_complex(np.linalg.eigvals(block.A - g * np.outer(b[:, column],
                                                                             pick)))
                     for g in gains])


def design_sas(lin: LinearModel, eff: Effectors, method: str = "lqr",
               category: str = "A") -> SasDesign:
    """A stability augmentation of ``lin`` through the effectors ``eff`` (their derivatives
    and limits at lin's condition) by ``method`` (module docstring), with its closed-loop
    modes, MIL-F-8785C ``category`` levels and margins."""
    if method not in DESIGNS:
        raise InputError("method", method, " or ".join(f"'{d}'" for d in DESIGNS))
    missing = [n for n in eff.names if n not in lin.longitudinal.inputs]
    if missing:
        raise InputError("effectors", missing[0], "controls of the linear model")
    b_lon, b_lat, p = _virtual_blocks(lin, eff)
    notes: list[str] = []
    if method == "lqr":
        k_lon, k_lat = _lqr_gains(lin, b_lon, b_lat, eff)
    else:
        k_lon, k_lat, notes = _damper_gains(lin, b_lon, b_lat, eff)
    closed = _model(lin, k_lon, k_lat, b_lon, b_lat)
    states = {"Cm": lin.longitudinal.states, "Cl": lin.lateral.states,
              "Cn": lin.lateral.states}
    loops = tuple(Loop(axis, state, float(g))
                  for axis, row in (("Cm", k_lon[0]), ("Cl", k_lat[0]), ("Cn", k_lat[1]))
                  for state, g in zip(states[axis], row) if g != 0.0)
    closed_modes = modes(closed)
    return SasDesign(method, loops, k_lon, k_lat, p, lin, closed, modes(lin), closed_modes,
                     handling_qualities(closed_modes, category),
                     _margins(lin, k_lon, k_lat, b_lon, b_lat), tuple(eff.names), tuple(notes))
