"""Shared fixtures: small aircraft built in code, so tests do not depend on files."""

import math

import pytest

import tailless as tl


def rectangular_wing(chord=1.0, semispan=2.0, airfoil="0010", controls=(), mirrored=True,
                     n_chord=10, n_span=8):
    """A straight rectangular wing, LE on the y axis, optional controls."""
    af = tl.Airfoil.flat() if airfoil is None else tl.Airfoil.naca4(airfoil)
    wing = tl.LiftingSurface(
        name="wing", mirrored=mirrored, n_chord=n_chord, n_span=n_span,
        sections=(tl.Section(leading_edge=(0, 0, 0), chord=chord, airfoil=af),
                  tl.Section(leading_edge=(0, semispan, 0), chord=chord, airfoil=af)))
    span = 2 * semispan if mirrored else semispan
    return tl.Aircraft(name="rect", reference=tl.Reference(area=chord * span, chord=chord,
                                                           span=span),
                       surfaces=(wing,), controls=tuple(controls))


@pytest.fixture
def rect_factory():
    return rectangular_wing


@pytest.fixture(scope="session")
def ice():
    return tl.ice101()


def deg(x):
    return math.radians(x)


@pytest.fixture(scope="session")
def ice101_at_trim():
    """(linear model, effectors) of the ICE 101 (moments about its c.g.) trimmed by its
    elevons at M 0.3 in the SARL tunnel's air, by the lattice: its open loop has an unstable
    short period (split into real roots), Dutch roll and spiral."""
    ac = tl.ice101().about_cg()
    fc = tl.FlightCondition(mach=0.3, alpha=math.radians(1.63), density=1.10557,
                            temperature=287.371)
    t = tl.trim(ac, fc, pitch={"elevon_left": 1, "elevon_right": 1})
    der = tl.derivatives(ac, t.condition, "vlm")
    return tl.linearize(der, ac.mass, t.condition), tl.effectors(der, ac, t.deflections)
