"""Control allocation for redundant effectors: from commanded moment coefficients (Cl, Cm, Cn,
stability axes as the derivative table's) to per-control deflections, and the set of moments
the effectors can reach.

The effectors are linear about a reference: the moment increment is B d (B the 3 x m matrix of
the controls' derivatives dCl/d delta, dCm/d delta, dCn/d delta per rad at the condition, d
the deflection increments from the reference deflections), each d_i bounded by its control's
position limits less the reference deflection.

Methods (:func:`allocate`):

- ``"wls"`` (the default): weighted least squares with the position limits, Harkegard's
  formulation (Harkegard, "Efficient active set algorithms for solving constrained least
  squares problems in aircraft control allocation", CDC 2002): minimize |W_v (B d - c)|^2 +
  gamma |W_u d|^2 subject to the limits, one bounded linear least-squares problem
  (scipy.optimize.lsq_linear), gamma taken relative to |W_v B|^2. ``gamma`` small (1e-8) puts
  reaching the command first and the least deflection second; where the command cannot be
  reached, the moment nearest to it in the W_v norm.
- ``"pinv"``: the weighted pseudo-inverse d = W^-1 B^T (B W^-1 B^T)^-1 c, W = W_u^2, blind to the
  limits: the classical reference, exact inside the limits, with the controls it drives past
  them listed (``beyond_limits``).

The attainable moment set (:func:`attainable_moments`; Durham, "Constrained control
allocation", J. Guidance 1993) is the zonotope {B d : d within its limits}: the convex hull of
the images of the 2^m corners of the box of limits. It says which commands can be reached
(:meth:`AttainableMoments.contains`), how far a command's direction can be pushed
(:meth:`AttainableMoments.reach`) and the largest pure roll, pitch and yaw moments of either
sign with the other two held at zero (:attr:`AttainableMoments.pure`, by linear programming).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import linprog, lsq_linear
from scipy.spatial import ConvexHull, QhullError

from ..derivatives.table import StabilityDerivatives
from ..errors import InputError
from ..geometry.aircraft import Aircraft

AXES = ("Cl", "Cm", "Cn")        # the moment coefficients allocated (stability axes)
METHODS = ("wls", "pinv")
MOST_CORNERS = 16                # effectors whose 2^m corners the attainable set is built of
TOLERANCE = 1e-9                 # [rad], [-]: what counts as at a limit or inside the set


@dataclass(frozen=True)
class Effectors:
    """The controls as effectors about a reference: ``names``; ``matrix`` (3, m) of their
    moment derivatives (rows Cl, Cm, Cn, stability axes) [1/rad]; ``reference`` (m,) the
    deflections there [rad]; ``lower``, ``upper`` (m,) the increments from it their limits
    allow [rad]."""

    names: tuple[str, ...]
    matrix: np.ndarray
    reference: np.ndarray
    lower: np.ndarray
    upper: np.ndarray


def effectors(derivatives: StabilityDerivatives, aircraft: Aircraft,
              deflections: dict[str, float] | None = None,
              controls: tuple[str, ...] | None = None) -> Effectors:
    """The ``controls`` of ``aircraft`` (default: every control the derivative set has) as
    effectors at ``deflections`` [rad] (default: the aircraft's controls at zero), with their
    moment derivatives from ``derivatives``."""
    names = tuple(derivatives.controls if controls is None else controls)
    if not names:
        raise InputError("controls", names, "at least one control with derivatives")
    unknown = [n for n in names if n not in derivatives.controls]
    if unknown:
        raise InputError("controls", unknown[0], "a control of the derivative set (one of "
                         f"{', '.join(derivatives.controls) or 'none'})")
    deflections = dict(deflections or {})
    for name in deflections:
        aircraft.control_parts(name)
    reference = np.array([float(deflections.get(n, 0.0)) for n in names])
    limits = np.array([aircraft.control_limits(n) for n in names])
    outside = [n for n, d, (lo, hi) in zip(names, reference, limits)
               if not lo - TOLERANCE <= d <= hi + TOLERANCE]
    if outside:
        raise InputError("deflections", {n: deflections[n] for n in outside},
                         "deflections within the controls' limits")
    matrix = np.array([[derivatives.value(axis, n) for n in names] for axis in AXES])
    return Effectors(names, matrix, reference, limits[:, 0] - reference,
                     limits[:, 1] - reference)


@dataclass(frozen=True)
class Allocation:
    """Deflections for a moment command: ``deflections`` (total, reference included) and
    ``increments`` by control [rad]; the ``commanded`` and ``achieved`` moment increments
    (Cl, Cm, Cn); the controls at a limit (``saturated``) and, for ``"pinv"``, past one
    (``beyond_limits``); the ``method``."""

    deflections: dict[str, float]
    increments: dict[str, float]
    commanded: dict[str, float]
    achieved: dict[str, float]
    saturated: tuple[str, ...]
    beyond_limits: tuple[str, ...]
    method: str

    @property
    def residual(self) -> float:
        """|achieved - commanded| (Euclidean, over Cl, Cm, Cn)."""
        return float(np.linalg.norm([self.achieved[a] - self.commanded[a] for a in AXES]))


def _command(command: dict[str, float]) -> np.ndarray:
    unknown = [k for k in command if k not in AXES]
    if unknown:
        raise InputError("command", unknown[0], f"moment coefficients among {', '.join(AXES)}")
    values = np.array([float(command.get(a, 0.0)) for a in AXES])
    if not np.isfinite(values).all():
        raise InputError("command", command, "finite moment coefficients")
    return values


def _weights(eff: Effectors, weights: dict[str, float] | None) -> np.ndarray:
    given = dict(weights or {})
    unknown = [k for k in given if k not in eff.names]
    if unknown:
        raise InputError("weights", unknown[0], f"a control among {', '.join(eff.names)}")
    w = np.array([float(given.get(n, 1.0)) for n in eff.names])
    if not (np.isfinite(w).all() and (w > 0).all()):
        raise InputError("weights", given, "positive weights")
    return w


def allocate(eff: Effectors, command: dict[str, float], method: str = "wls",
             weights: dict[str, float] | None = None, axis_weights: dict[str, float] | None
             = None, gamma: float = 1e-8) -> Allocation:
    """Deflection increments that give the moment increments ``command`` ({"Cl": .., "Cm":
    .., "Cn": ..}, missing axes 0) by ``method`` (module docstring). ``weights``: each
    control's W_u (default 1: a control of weight 2 moves half as far for the same share);
    ``axis_weights``: W_v per moment axis (default 1), which the command's shortfall is traded
    between where it cannot be reached (``"wls"``)."""
    if method not in METHODS:
        raise InputError("method", method, " or ".join(f"'{m}'" for m in METHODS))
    c = _command(command)
    w_u = _weights(eff, weights)
    given = dict(axis_weights or {})
    if any(k not in AXES for k in given):
        raise InputError("axis_weights", given, f"weights of {', '.join(AXES)}")
    w_v = np.array([float(given.get(a, 1.0)) for a in AXES])
    if not (np.isfinite(w_v).all() and (w_v > 0).all()):
        raise InputError("axis_weights", given, "positive weights")
    if not (np.isfinite(gamma) and gamma > 0):
        raise InputError("gamma", gamma, "a positive regularization weight")
    b = eff.matrix
    if method == "pinv":
        w_inv = 1.0 / (w_u * w_u)
        d = w_inv * (b.T @ np.linalg.lstsq((b * w_inv) @ b.T, c, rcond=None)[0])
    else:   # gamma relative to B's size, so that it weighs the same at any effectiveness
        scale = np.linalg.norm(w_v[:, None] * b) or 1.0
        a = np.vstack([w_v[:, None] * b, scale * np.sqrt(gamma) * np.diag(w_u)])
        rhs = np.concatenate([w_v * c, np.zeros(len(eff.names))])
        fixed = eff.upper - eff.lower <= TOLERANCE     # a control with no travel stays put
        lo, hi = eff.lower.copy(), eff.upper.copy()
        hi[fixed] = lo[fixed] + TOLERANCE
        d = lsq_linear(a, rhs, bounds=(lo, hi), method="bvls").x
    achieved = b @ d
    at_limit = (d <= eff.lower + TOLERANCE) | (d >= eff.upper - TOLERANCE)
    moved = (eff.upper - eff.lower) > TOLERANCE
    beyond = (d < eff.lower - TOLERANCE) | (d > eff.upper + TOLERANCE)
    return Allocation({n: float(r + x) for n, r, x in zip(eff.names, eff.reference, d)},
                      {n: float(x) for n, x in zip(eff.names, d)},
                      dict(zip(AXES, map(float, c))), dict(zip(AXES, map(float, achieved))),
                      tuple(n for n, s, m in zip(eff.names, at_limit & ~beyond, moved)
                            if s and m),
                      tuple(n for n, s in zip(eff.names, beyond) if s), method)


@dataclass(frozen=True)
class AttainableMoments:
    """The attainable moment set of some effectors (module docstring): its ``corners`` (the
    images of the box's corners that are the hull's vertices, (k, 3): Cl, Cm, Cn), its
    ``volume`` (0 where the effectors span fewer than three axes) and ``pure``: the largest
    pure moment of each axis and sign, {"Cl+": .., "Cl-": .., ...} (magnitudes)."""

    effectors: Effectors
    corners: np.ndarray
    volume: float
    pure: dict[str, float]

    def contains(self, command: dict[str, float]) -> bool:
        """Whether the moment increments ``command`` can be reached within the limits."""
        return self.reach(command) >= 1.0 - TOLERANCE

    def reach(self, command: dict[str, float]) -> float:
        """The largest k such that k times ``command`` is attainable (inf for a zero
        command)."""
        c = _command(command)
        if not c.any():
            return float("inf")
        return _largest_along(self.effectors, c)


def _largest_along(eff: Effectors, direction: np.ndarray) -> float:
    """max t such that B d = t direction with d within the limits (linear programming)."""
    m = len(eff.names)
    cost = np.zeros(m + 1)
    cost[-1] = -1.0
    equality = np.hstack([eff.matrix, -direction[:, None]])
    bounds = [(lo, hi) for lo, hi in zip(eff.lower, eff.upper)] + [(0.0, None)]
    solved = linprog(cost, A_eq=equality, b_eq=np.zeros(3), bounds=bounds, method="highs")
    if solved.status == 3:           # unbounded: a direction the effectors reach for free
        return float("inf")
    return float(solved.x[-1]) if solved.success else 0.0


def attainable_moments(eff: Effectors) -> AttainableMoments:
    """The attainable moment set of ``eff`` (at most MOST_CORNERS effectors)."""
    m = len(eff.names)
    if m > MOST_CORNERS:
        raise InputError("controls", m, f"at most {MOST_CORNERS} effectors for the attainable "
                         "moment set (it is built from the 2^m corners of their limits)")
    corner_box = np.array(np.meshgrid(*[(lo, hi) for lo, hi in zip(eff.lower, eff.upper)],
                                      indexing="ij")).reshape(m, -1).T
    images = corner_box @ eff.matrix.T
    try:
        hull = ConvexHull(images)
        corners, volume = images[hull.vertices], float(hull.volume)
    except QhullError:                # flat: the effectors span fewer than three axes
        corners, volume = np.unique(images.round(15), axis=0), 0.0
    pure = {}
    for k, axis in enumerate(AXES):
        for sign, label in ((1.0, "+"), (-1.0, "-")):
            direction = np.zeros(3)
            direction[k] = sign
            pure[axis + label] = _largest_along(eff, direction)
    return AttainableMoments(eff, corners, volume, pure)
