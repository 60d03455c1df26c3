"""Flight conditions and the atmosphere. ISA values: ICAO Doc 7488/3 (1993) tables."""

import math

import pytest

import tailless as tl
from tailless.conditions import isa, sutherland_viscosity


@pytest.mark.parametrize("h, rho, t, p", [
    (0.0, 1.2250, 288.15, 101325.0),
    (5000.0, 0.73612, 255.65, 54019.9),
    (11000.0, 0.36392, 216.65, 22632.0),
    (20000.0, 0.088035, 216.65, 5474.89),
    (30000.0, 0.018012, 226.65, 1171.87),
])
def test_isa_table(h, rho, t, p):
    r, temp, pres = isa(h)
    assert r == pytest.approx(rho, rel=2e-4)
    assert temp == pytest.approx(t, abs=1e-9)
    assert pres == pytest.approx(p, rel=2e-5)


def test_sarl_condition_of_table3():
    # Park et al. (2017) Table 3: M 0.3, rho 1.10557, T 287.371 -> q 5745.63 Pa (Table 3 prints V
    # 101.851 m/s, 0.1 % below M a(T) = 101.95 m/s; its q matches the latter)
    fc = tl.FlightCondition(mach=0.3, alpha=tl.deg(3.76), density=1.10557, temperature=287.371)
    assert fc.dynamic_pressure == pytest.approx(5745.63, rel=1e-4)
    assert fc.V == pytest.approx(101.95, rel=1e-4)
    assert fc.reynolds(1.0) == pytest.approx(6.2336e6, rel=0.02)   # Sutherland vs the table
    assert sutherland_viscosity(288.15) == pytest.approx(1.7894e-5, rel=1e-3)


def test_speed_or_mach_and_replace():
    fc = tl.FlightCondition(speed=100.0, altitude=0.0)
    assert fc.M == pytest.approx(100.0 / 340.294, rel=1e-4)
    fc2 = fc.replace(mach=0.5)
    assert fc2.speed is None and fc2.V == pytest.approx(0.5 * 340.294, rel=1e-4)
    assert fc.nondimensional_rates(10, 2) == (0.0, 0.0, 0.0)
    fc3 = fc.replace(p=0.2, q=0.1, r=-0.2)
    assert fc3.nondimensional_rates(10.0, 2.0) == pytest.approx((0.01, 0.001, -0.01))


@pytest.mark.parametrize("kwargs, message", [
    (dict(altitude=0), "exactly one of 'mach' and 'speed'"),
    (dict(mach=0.3, speed=100, altitude=0), "exactly one"),
    (dict(mach=0.3, alpha_deg=95, altitude=0), "alpha = 95 deg is outside"),
    (dict(mach=0.3, density=-1.0, temperature=288), "density"),
    (dict(mach=0.3, density=1.2), "both 'density' and 'temperature'"),
    (dict(mach=0.3, altitude=40000), "altitude"),
    (dict(mach=0.3, altitude=0, density=1.2, temperature=288), "either 'altitude'"),
    (dict(mach=0.3, density=1.2, temperature=288, pressure=80000), "inconsistent"),
    (dict(mach=0.0, altitude=0), "mach must be > 0"),
])
def test_bad_conditions_name_the_field(kwargs, message):
    with pytest.raises(ValueError, match=message):
        tl.FlightCondition(**kwargs)


def test_reynolds_needs_a_length():
    with pytest.raises(tl.InputError, match="reynolds length"):
        tl.FlightCondition(mach=0.2, altitude=0).reynolds()
    assert math.isfinite(tl.FlightCondition(mach=0.2, altitude=0, reynolds_length=2).reynolds())


def test_non_finite_numbers_are_refused():
    with pytest.raises(ValueError, match="speed"):
        tl.FlightCondition(speed=float("inf"), altitude=0)
    with pytest.raises(ValueError, match="chord"):
        tl.Section(leading_edge=(0, 0, 0), chord=float("nan"))
