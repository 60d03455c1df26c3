"""Panel method on closed bodies against analytic potential flow.

Sphere: Cp = 1 - 9/4 sin^2(theta), theta from the front stagnation point (Lamb, Hydrodynamics,
sec. 92). Prolate spheroid 6:1 in axial flow: maximum surface speed (1 + k) U with
k = a0 / (2 - a0), a0 = 2 (1 - e^2) / e^3 (atanh e - e) (Lamb sec. 105), so
Cp_min = 1 - (1 + k)^2 = -0.0924. The same spheroid at incidence: no force (d'Alembert) and the
Munk moment M = q V (k2 - k1) sin(2 alpha), nose up (M. M. Munk, "The aerodynamic forces on
airship hulls", NACA Report 184, 1924), with the inertia coefficients k1 = a0 / (2 - a0),
k2 = b0 / (2 - b0), b0 = 1/e^2 - (1 - e^2) / (2 e^3) ln((1 + e) / (1 - e)) (Lamb).
"""

import math

import numpy as np
import pytest

import tailless as tl
from tailless.aero.panel.steady import PanelSolver
from tests.conftest import rectangular_wing

REF = rectangular_wing()   # the solver needs reference values; a body has no lift anyway
LOW_SPEED = tl.FlightCondition(speed=1.0, altitude=0.0)


def sphere_cp_error(n):
    mesh = tl.sphere(1.0, n, 2 * n)
    cp = PanelSolver(REF, mesh, LOW_SPEED.M).solve_one(LOW_SPEED).surface["cp"]
    c = mesh.centroids
    theta = np.arccos(np.clip(-c[:, 0] / np.linalg.norm(c, axis=1), -1.0, 1.0))
    return mesh.n_panels, np.abs(cp - (1 - 2.25 * np.sin(theta) ** 2)).max()


def test_sphere_cp_and_order_of_convergence():
    results = [sphere_cp_error(n) for n in (16, 24, 32)]
    panels, errors = np.array(results).T
    assert panels[-1] == 2048 and errors[-1] <= 0.01           # <= 1 % at about 2,000 panels
    order = -np.polyfit(np.log(np.sqrt(panels)), np.log(errors), 1)[0]
    # measured: 512, 1152, 2048 panels -> max errors 0.0037, 0.0014, 0.0009: observed order
    # 2.08 in the panel size (a fourth level, 4,608 panels, gives 0.0007: the fit over all four
    # is 1.51; the least-squares gradient is first order on stretched meshes)
    assert 1.3 < order < 2.3


def test_prolate_spheroid_6_to_1():
    e = math.sqrt(1 - 1 / 36)
    a0 = 2 * (1 - e * e) / e**3 * (math.atanh(e) - e)
    cp_min_exact = 1 - (1 + a0 / (2 - a0)) ** 2
    assert cp_min_exact == pytest.approx(-0.0924, abs=5e-5)
    mesh = tl.ellipsoid(3.0, 0.5, 0.5, 48, 32)
    cp = PanelSolver(REF, mesh, LOW_SPEED.M).solve_one(LOW_SPEED).surface["cp"]
    assert cp.min() == pytest.approx(cp_min_exact, rel=0.02)


def test_prolate_spheroid_munk_moment():
    # measured at 10 deg: +0.30 % (768 panels), +0.16 % (1,536), +0.06 % (3,072)
    e = math.sqrt(1 - 1 / 36)
    log = math.log((1 + e) / (1 - e))
    a0 = 2 * (1 - e * e) / e**3 * (0.5 * log - e)
    b0 = 1 / e**2 - (1 - e * e) / (2 * e**3) * log
    k1, k2 = a0 / (2 - a0), b0 / (2 - b0)
    assert (k1, k2) == pytest.approx((0.0452, 0.9171), abs=1e-4)
    alpha = math.radians(10.0)
    volume = 4 / 3 * math.pi * 3.0 * 0.5 * 0.5
    ref = REF.reference
    munk = volume * (k2 - k1) * math.sin(2 * alpha) / (ref.area * ref.chord)
    res = PanelSolver(REF, tl.ellipsoid(3.0, 0.5, 0.5, 48, 32), 0.0).solve_one(
        LOW_SPEED.replace(alpha=alpha))
    assert res.Cm == pytest.approx(munk, rel=0.005) and res.Cm > 0        # nose up
    assert max(abs(res.CN), abs(res.CA), abs(res.CY)) < 1e-10
