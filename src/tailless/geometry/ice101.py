"""The built-in ICE 101 (Lockheed Martin Innovative Control Effector 101) tailless aircraft.

Sources. Reference values: Park et al. (J. Aircraft 54(6), 2017) Table 1, with its MAC and
LEMAC entries swapped back (the table prints 4.085 m as the MAC: a triangle of root chord
13.145 m and semispan 5.715 m has MAC 2/3 x 13.145 = 8.763 m at y = 1.905 m, where the 65-deg
leading edge is at x = 4.085 m): S = 75.125 m^2, b = 11.43 m, MAC 8.763 m,
LEMAC 4.085 m, body length 13.145 m, leading-edge sweep 65 deg, moment reference at 38 % MAC
(x = 7.415 m) and waterline 100 (z = 0.357 m). Mass and inertia: 14,855 kg, Ixx 48,103,
Iyy 106,365, Izz 149,990, Ixz -712 kg m^2; these are second-hand public values quoted in the
ICE 101 flight-control literature (e.g. the simulation models derived from Dorsett & Mehl,
WL-TR-96-3043, 1996), not from Park et al., who give no mass data.

Documented choices (public data does not give these numbers):

* Wing only: the blended body, inlet and nozzle are not modelled; the section is a NACA 0005
  thickness form (5 % thick, symmetric) everywhere, without twist or camber.
* Planform: the 65-deg leading edge runs straight from the apex to the tip. The sawtooth
  trailing edge has knots at y = 0, 1.3, 2.6, 3.9 m and the tip (5.715 m); at y = 2.6 m it lies
  0.6 m aft of the reference triangle's trailing edge (the tooth) and the tip is cropped to a
  0.3 m chord (the tip of the all-moving tip). The knots at 1.3 and 3.9 m (the notches) are
  *computed* so that the chord perturbation from the triangle has zero area and zero first
  moment: the planform keeps Table 1's area, and the MAC station and so LEMAC exactly; the MAC
  grows by int(dc^2)/int(c^2), +0.12 %.
* Controls, each side (span coordinate = y): trailing-edge elevon 1.3-3.9 m, hinge at 80 %
  chord, +-30 deg; differential leading-edge flap (DLEF) 2.6-4.6 m, hinge at 15 % chord,
  -10/+40 deg; spoiler-slot deflector (SSD) 2.6-3.9 m, upper surface, hinge at 55 % chord,
  plate 10 % chord, 0-60 deg; all-moving tip (AMT) outboard of 4.6 m, rotating about the axis at
  50 % of the local chord, 0-60 deg (the ICE AMT deflects trailing edge down only). Positive
  deflections are the working directions of docs/conventions.md.
* c.g. at the moment reference point.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np

from ..errors import InputError
from .aircraft import (Aircraft, ControlSurface, LiftingSurface, MassProperties, Reference,
                       Section)
from .airfoils import Airfoil

SWEEP = math.radians(65.0)
ROOT_CHORD = 13.145          # m, body length (Table 1)
SEMISPAN = 11.43 / 2         # m
AREA = 75.125                # m^2
MAC = 8.763                  # m
LEMAC = 4.085                # m
MOMENT_REFERENCE = (LEMAC + 0.38 * MAC, 0.0, 0.357)   # m, 38 % MAC, waterline 100

TE_KNOTS_Y = (0.0, 1.3, 2.6, 3.9, SEMISPAN)   # m, sawtooth knots (choice)
TOOTH = 0.6                                    # m, trailing edge aft of the triangle at 2.6 m
TIP_CHORD = 0.3                                # m, cropped tip
AMT_ROOT_Y = 4.6                               # m

MASS = MassProperties(mass=14855.0, Ixx=48103.0, Iyy=106365.0, Izz=149990.0, Ixz=-712.0,
                      cg=MOMENT_REFERENCE)
REFERENCE = Reference(area=AREA, chord=MAC, span=2 * SEMISPAN, point=MOMENT_REFERENCE)
AIRFOIL = Airfoil.naca4("0005")


def _triangle_te(y):
    """Trailing edge x [m] of the reference triangle (root chord 13.145 m, pointed tip)."""
    return ROOT_CHORD + (SEMISPAN * math.tan(SWEEP) - ROOT_CHORD) * np.asarray(y) / SEMISPAN


def sawtooth_chord_offsets() -> np.ndarray:
    """Chord offsets from the triangle at the trailing-edge knots [m]: the notch values solve
    int(dc dy) = 0 and int(y dc dy) = 0 over the half span for a piecewise-linear dc."""
    y = np.asarray(TE_KNOTS_Y)

    def moments(values):  # exact integrals of a piecewise-linear function times 1 and y
        a, b = values[:-1], values[1:]
        h, ya, yb = np.diff(y), y[:-1], y[1:]
        m0 = np.sum(h * (a + b) / 2)
        m1 = np.sum(h * (2 * a * ya + a * yb + b * ya + 2 * b * yb) / 6)
        return np.array([m0, m1])

    fixed = np.array([0.0, 0.0, TOOTH, 0.0, TIP_CHORD])
    basis = [np.eye(5)[1], np.eye(5)[3]]
    notches = np.linalg.solve(np.column_stack([moments(e) for e in basis]), -moments(fixed))
    return fixed + notches[0] * basis[0] + notches[1] * basis[1]


def _section(y: float, chord: float) -> Section:
    return Section(leading_edge=(y * math.tan(SWEEP), y, 0.0), chord=chord, airfoil=AIRFOIL)


def _controls() -> tuple[ControlSurface, ...]:
    d = math.radians
    out = []
    for side in ("left", "right"):
        out += [
            ControlSurface(name=f"elevon_{side}", kind="flap", surface="wing", side=side,
                           span=(1.3, 3.9), hinge=(0.80, 0.80), limits=(d(-30), d(30))),
            ControlSurface(name=f"dlef_{side}", kind="leading_edge_flap", surface="wing",
                           side=side, span=(2.6, AMT_ROOT_Y), hinge=(0.15, 0.15),
                           limits=(d(-10), d(40))),
            ControlSurface(name=f"ssd_{side}", kind="spoiler", surface="wing", side=side,
                           span=(2.6, 3.9), hinge=(0.55, 0.55), extent=0.10,
                           limits=(0.0, d(60))),
            ControlSurface(name=f"amt_{side}", kind="all_moving_tip", surface="wing", side=side,
                           span=(AMT_ROOT_Y, SEMISPAN), hinge=(0.5, 0.5), limits=(0.0, d(60))),
        ]
    return tuple(out)


def ice101(planform: Literal["ice101", "reference"] = "ice101", n_chord: int = 16,
           n_span: int = 24) -> Aircraft:
    """The ICE 101 (see the module docstring for sources and choices).

    planform: ``ice101`` (sawtooth trailing edge, cropped tips, controls AMT, DLEF, SSD and
    elevons, left and right) or ``reference`` (the reference triangle: apex at 0, root chord
    13.145 m, semispan 5.715 m, 65 deg sweep, pointed tip, no controls), the planform every peer
    code can model identically. n_chord, n_span: default panel counts (per side, per half span).
    """
    if planform == "reference":
        sections = (_section(0.0, ROOT_CHORD), _section(SEMISPAN, 0.0))
        controls: tuple[ControlSurface, ...] = ()
        name = "ICE 101 reference triangle"
    elif planform == "ice101":
        y = np.asarray(TE_KNOTS_Y)
        te = _triangle_te(y) + sawtooth_chord_offsets()
        sections = tuple(_section(float(yk), float(xk - yk * math.tan(SWEEP)))
                         for yk, xk in zip(y, te))
        controls = _controls()
        name = "ICE 101"
    else:
        raise InputError("planform", planform, "'ice101' or 'reference'")
    wing = LiftingSurface(name="wing", sections=sections, mirrored=True, n_chord=n_chord,
                          n_span=n_span)
    return Aircraft(name=name, reference=REFERENCE, surfaces=(wing,), controls=controls,
                    mass=MASS, mach=0.3)
