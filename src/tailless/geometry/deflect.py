"""Control-surface deflection applied to mesh nodes as real geometry.

Each control rotates a set of nodes of its surface rigidly about its hinge axis (see
:class:`~tailless.geometry.aircraft.ControlSurface`): a flap the nodes aft of the hinge line, a
leading-edge flap the nodes ahead of it, an all-moving tip every node between its span limits, a
spoiler the upper-surface nodes between its hinge line and hinge + extent. The panels next to the
control's side edges take up the shear, so the mesh stays closed; beyond each interior side
edge a short blend zone ramps the deflection to zero
(:func:`~tailless.geometry.stations.control_weight`) so that no panel folds. Positive deflection
is the working direction (docs/conventions.md): the rotation angle about
the root-to-tip hinge axis is +delta for flaps and all-moving tips (trailing edge down on a right
wing) and -delta for leading-edge flaps (leading edge down) and spoilers (plate up). The mirror
half is deflected in the defining half's frame and then reflected, so equal deflections on both
sides are mirror-symmetric.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from ..errors import InputError
from ..units import to_deg
from .aircraft import Aircraft, ControlSurface
from .stations import Side, SurfaceStations, rotate

_ROTATION_SIGN = {"flap": 1.0, "all_moving_tip": 1.0, "leading_edge_flap": -1.0, "spoiler": -1.0}
_TOL = 1e-9


def check_deflections(aircraft: Aircraft, deflections: Mapping[str, float] | None) -> dict:
    """Validate deflections [rad] by control name against the aircraft's controls and limits."""
    out = {}
    for name, angle in (deflections or {}).items():
        lo, hi = aircraft.control_limits(name)  # raises InputError naming the known controls
        try:
            angle = float(angle)
        except (TypeError, ValueError):
            raise InputError(f"deflection of '{name}'", angle, "a number (rad)") from None
        if not (np.isfinite(angle) and lo - 1e-12 <= angle <= hi + 1e-12):
            raise InputError(f"deflection of '{name}'", f"{to_deg(angle):.4g} deg",
                             f"a value within its limits [{to_deg(lo):.4g}, {to_deg(hi):.4g}] deg")
        out[name] = angle
    return out


def half_deflections(aircraft: Aircraft, deflections: Mapping[str, float]) -> dict[str, dict]:
    """Per-half rotation angles {"right": {part index: angle}, "left": {...}} [rad] for every
    control part, gains and AVL duplicate signs applied. ``deflections`` must have passed
    :func:`check_deflections`."""
    halves: dict[str, dict] = {"right": {}, "left": {}}
    for key, control in enumerate(aircraft.controls):
        if control.name not in deflections:
            continue
        delta = control.gain * deflections[control.name]
        if control.side in ("right", "both"):
            halves["right"][key] = delta
        if control.side == "left":
            halves["left"][key] = delta
        elif control.side == "both":
            halves["left"][key] = control.duplicate_sign * delta
    return halves


def deflect_grid(stations: SurfaceStations, grid: np.ndarray, side: Side,
                 controls: tuple[ControlSurface, ...], angles: Mapping[int, float]) -> np.ndarray:
    """Return ``grid`` (M, N + 1, 3) of one side of ``stations`` with the controls deflected
    by ``angles`` (index in ``controls`` -> angle [rad], in this half's frame)."""
    out = grid.copy()
    for key, control in enumerate(controls):
        angle = angles.get(key, 0.0)
        if control.surface != stations.surface.name or angle == 0.0:
            continue
        if control.kind == "spoiler" and side == "lower":
            continue
        ends, hinge = stations.hinge_axis(control)
        axis = (ends[1] - ends[0]) / np.linalg.norm(ends[1] - ends[0])
        theta = _ROTATION_SIGN[control.kind] * angle
        weight = stations.control_weight(control)
        for j in np.flatnonzero(weight > 0):
            moving = _moving_nodes(control, stations.xc[j], hinge[j])
            if moving.any():
                rel = out[j, moving] - ends[0]
                out[j, moving] = ends[0] + rotate(rel, np.broadcast_to(axis, rel.shape),
                                                  theta * weight[j])
    return out


def _moving_nodes(control: ControlSurface, xc: np.ndarray, h: float) -> np.ndarray:
    if control.kind == "all_moving_tip":
        return np.ones_like(xc, dtype=bool)
    if np.isnan(h):  # a pointed station (zero chord) inside a flap span: nothing to move
        return np.zeros_like(xc, dtype=bool)
    if control.kind == "flap":
        return xc >= h - _TOL
    if control.kind == "leading_edge_flap":
        return xc <= h + _TOL
    return (xc >= h - _TOL) & (xc <= h + control.extent + _TOL)
