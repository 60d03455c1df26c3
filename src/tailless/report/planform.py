"""The aircraft as an engineer first looks at it: its planform from above (geometry axes, x aft,
y right) with every control shaded, the c.g., the neutral point and the mean aerodynamic chord,
drawn from the aircraft's definition (sections and controls; no mesh), and the mean
aerodynamic chord itself.

The mean aerodynamic chord of a surface (Raymer, Aircraft Design, sec. 7.5): over its span y,
c_bar = int c^2 dy / int c dy, at y_bar = int c y dy / int c dy with its leading edge at
x_bar = int c x_le dy / int c dy, the chord taken along x (twist ignored, as a planform is).
"""

from __future__ import annotations

from dataclasses import dataclass

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Polygon  # noqa: E402
from scipy.integrate import trapezoid  # noqa: E402

from ..geometry.aircraft import Aircraft, ControlSurface, LiftingSurface  # noqa: E402

SAMPLES = 400      # span stations of the MAC integrals (trapezoidal; 1e-5 of c_bar on a taper)


@dataclass(frozen=True)
class MeanChord:
    """The mean aerodynamic chord of a surface: ``chord`` [m], the leading edge ``x`` [m] and
    the span station ``y`` [m] it lies at (one side)."""

    chord: float
    x: float
    y: float


def _stations(surface: LiftingSurface, s) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(x_le, y, chord) [m] at span coordinates ``s`` [m] of a surface (one side)."""
    span = surface.span_coordinates()
    le = surface.leading_edges()
    chord = np.array([sec.chord for sec in surface.sections])
    return (np.interp(s, span, le[:, 0]), np.interp(s, span, le[:, 1]),
            np.interp(s, span, chord))


def mean_chord(surface: LiftingSurface) -> MeanChord:
    """The surface's mean aerodynamic chord (module docstring), over its y extent."""
    x, y, c = _stations(surface, np.linspace(0.0, surface.semispan, SAMPLES))
    area = trapezoid(c, y)
    if abs(area) < 1e-12:      # a vertical surface: over its span instead
        y = np.linspace(0.0, surface.semispan, SAMPLES)
        area = trapezoid(c, y)
    return MeanChord(float(trapezoid(c * c, y) / area), float(trapezoid(c * x, y) / area),
                     float(trapezoid(c * y, y) / area))


def main_surface(aircraft: Aircraft) -> LiftingSurface:
    """The surface of the largest planform area (the wing)."""
    def area(surface):
        _, y, c = _stations(surface, np.linspace(0.0, surface.semispan, SAMPLES))
        return abs(trapezoid(c, y))
    return max(aircraft.surfaces, key=area)


def _outline(surface: LiftingSurface, s0: float, s1: float, f0, f1) -> np.ndarray:
    """(K, 2) points (y, x) of the band of chord fractions f0(s) to f1(s) between span
    coordinates s0 and s1, one side."""
    s = np.linspace(s0, s1, 24)
    x, y, c = _stations(surface, s)
    front, back = x + f0(s) * c, x + f1(s) * c
    return np.column_stack([np.concatenate([y, y[::-1]]), np.concatenate([front, back[::-1]])])


def _control_band(control: ControlSurface, surface: LiftingSurface) -> np.ndarray:
    """The outline of a control's moving part (one side, as defined)."""
    s0, s1 = control.span
    h0, h1 = control.hinge

    def hinge(s):
        return h0 + (h1 - h0) * (s - s0) / (s1 - s0)
    if control.kind == "flap":
        return _outline(surface, s0, s1, hinge, lambda s: np.ones_like(s))
    if control.kind == "leading_edge_flap":
        return _outline(surface, s0, s1, lambda s: np.zeros_like(s), hinge)
    if control.kind == "spoiler":
        return _outline(surface, s0, s1, hinge, lambda s: hinge(s) + control.extent)
    return _outline(surface, s0, s1, lambda s: np.zeros_like(s), lambda s: np.ones_like(s))


def _mirrored(surface: LiftingSurface, points: np.ndarray) -> np.ndarray:
    out = points.copy()
    out[:, 0] = 2.0 * surface.mirror_plane_y - out[:, 0]
    return out


def planform_figure(aircraft: Aircraft, neutral_point_x: float | None = None):
    """A matplotlib figure of the planform (module docstring): surfaces outlined, controls
    shaded by name, the c.g. (mass properties), the neutral point (``neutral_point_x`` [m],
    on the symmetry plane) and the main surface's mean aerodynamic chord on both sides."""
    fig, ax = plt.subplots(figsize=(8, 7))
    surfaces = {s.name: s for s in aircraft.surfaces}
    for surface in aircraft.surfaces:
        band = _outline(surface, 0.0, surface.semispan, lambda s: np.zeros_like(s),
                        lambda s: np.ones_like(s))
        for points in [band] + ([_mirrored(surface, band)] if surface.mirrored else []):
            ax.add_patch(Polygon(points, closed=True, fill=False, edgecolor="k", lw=1.0))
    colours = dict(zip(aircraft.control_names, plt.get_cmap("tab10").colors * 3))
    labelled = set()
    for control in aircraft.controls:
        surface = surfaces[control.surface]
        band = _control_band(control, surface)
        sides = {"right": [band], "left": [_mirrored(surface, band)],
                 "both": [band, _mirrored(surface, band)]}[control.side]
        for points in sides:
            label = control.name if control.name not in labelled else None
            labelled.add(control.name)
            ax.add_patch(Polygon(points, closed=True, alpha=0.45, color=colours[control.name],
                                 label=label))
    mac = mean_chord(main_surface(aircraft))
    for y in (mac.y, -mac.y):
        ax.plot([y, y], [mac.x, mac.x + mac.chord], "-", color="tab:purple", lw=2.5,
                label=f"MAC {mac.chord:.4g} m" if y > 0 else None)
    if aircraft.mass is not None:
        cg = aircraft.mass.cg
        ax.plot(cg[1], cg[0], "o", color="tab:red", ms=9, label=f"c.g. x {cg[0]:.4g} m")
    if neutral_point_x is not None:
        ax.plot(0.0, neutral_point_x, "^", color="tab:blue", ms=9,
                label=f"neutral point x {neutral_point_x:.4g} m")
    ax.autoscale_view()
    ax.set_aspect("equal")
    ax.invert_yaxis()
    ax.set_xlabel("y [m] (right)")
    ax.set_ylabel("x [m] (aft)")
    ax.set_title(f"{aircraft.name}: planform from above")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    return fig
