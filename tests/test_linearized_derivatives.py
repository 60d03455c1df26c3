"""Mach and control derivatives from the linearized solve on one factorization (method
"linear") against the geometric finite differences of deflected meshes (method "fd") and
against central differences of the same smooth branch, Richardson-extrapolated (the
reference: truncation O(h^4), no far-field switch between its solves)."""

import math

import numpy as np
import pytest

import tailless as tl
from tailless.aero.potential.symmetry import Mirror
from tailless.aero.potential.system import InfluenceSystem, updated
from tailless.aero.registry import get_fidelity
from tailless.derivatives.compute import _body, _mach_condition
from tests.validation.test_wings import swept_wing

ICE = tl.ice101()
FC = tl.FlightCondition(mach=0.3, alpha=math.radians(5.0), altitude=0.0)
KEYS = ("CX", "CY", "CZ", "Cl", "Cm", "Cn")
MESH = {"vlm": {"panels": 600}, "panel": {"panels": 800}}


def branch_reference(fidelity, aircraft, condition, settings, perturb, lower=None):
    """The central (one-sided second-order where ``lower`` limits the deflection at 0)
    differences of ``perturb(base, x)`` at 2e-3 and 1e-3, Richardson-extrapolated: every solve
    built like the base solver (the same far-field branch), so the function is smooth."""
    fid = get_fidelity(fidelity)
    options = fid.setup(aircraft, None, **settings)
    base = fid.build_solver(aircraft, condition, options)
    base.flow_sensitivities(condition)
    b0 = _body(base.solve_one(condition))

    def f(x):
        return perturb(fid, options, base, x)

    estimates = []
    for h in (2e-3, 1e-3):
        if lower is None:
            p, q = f(h), f(-h)
            estimates.append({k: (p[k] - q[k]) / (2 * h) for k in KEYS})
        else:
            p, q = f(h), f(2 * h)
            estimates.append({k: (-3 * b0[k] + 4 * p[k] - q[k]) / (2 * h) for k in KEYS})
    return {k: (4 * estimates[1][k] - estimates[0][k]) / 3 for k in KEYS}


def deflect(aircraft, condition, name):
    def perturb(fid, options, base, x):
        c = condition.replace(deflections={name: x})
        return _body(fid.build_solver(aircraft, c, options, base).solve_one(c))
    return perturb


@pytest.mark.parametrize("fidelity", ["vlm", "panel"])
def test_every_ice101_control_linearized_matches_the_geometric_derivative(fidelity):
    # the linearized control derivatives against the deflected meshes' central (one-sided at
    # the spoilers' and tips' 0 limit) differences at 0.5 deg: within 1 % where a value is
    # above 1e-4 per rad (measured worst: 0.5 %, the 0.5-deg step's truncation and the
    # far-field switch between the geometric solves); and against the smooth branch's
    # Richardson value within 1e-4 (measured worst 3e-5) where above 1e-5, the geometric
    # one farther off (up to 3e-3 on the spoilers' side force)
    lin = tl.derivatives(ICE, FC, fidelity, **MESH[fidelity])
    fd = tl.derivatives(ICE, FC, fidelity, method="fd", **MESH[fidelity])
    assert lin.method == "linear" and fd.method == "fd"
    for name in ICE.control_names:
        for k in KEYS:
            a, b = lin.body[f"{k}_{name}"], fd.body[f"{k}_{name}"]
            assert abs(a - b) <= 0.01 * max(abs(b), 1e-4), (name, k, a, b)
    for name in ("elevon_left", "ssd_right", "amt_left", "dlef_right"):
        limit = ICE.control_parts(name)[0].limits[0]
        ref = branch_reference(fidelity, ICE, FC, MESH[fidelity], deflect(ICE, FC, name),
                               lower=0.0 if limit == 0.0 else None)
        for k in KEYS:
            a = lin.body[f"{k}_{name}"]
            assert abs(a - ref[k]) <= 1e-4 * max(abs(ref[k]), 1e-5), (name, k, a, ref[k])


@pytest.mark.parametrize("fidelity", ["vlm", "panel"])
def test_mirrored_controls_give_mirrored_derivatives(fidelity):
    # in a flow symmetric about y = 0 on a mirror-symmetric geometry the right control's
    # derivatives are the left one's, lateral ones (CY, Cl, Cn) with their signs changed: the
    # set takes them so (half the controls' solves); computed on their own they agree to the
    # linearization's round-off (the coefficients' 1e-15 over the 1e-6-rad step: 1e-8 per
    # rad; measured 9e-10)
    both = tl.derivatives(ICE, FC, fidelity, **MESH[fidelity])
    for side in ("elevon", "dlef", "ssd", "amt"):
        alone = tl.derivatives(ICE, FC, fidelity, controls=(f"{side}_right",),
                               **MESH[fidelity])
        for k in KEYS:
            sign = -1.0 if k in ("CY", "Cl", "Cn") else 1.0
            left, right = both.body[f"{k}_{side}_left"], both.body[f"{k}_{side}_right"]
            assert right == sign * left, (side, k)
            assert abs(alone.body[f"{k}_{side}_right"] - right) <= 1e-8, (side, k)


@pytest.mark.parametrize("fidelity, aircraft, condition, settings", [
    ("panel", swept_wing(45.0, "0004", n_chord=16, n_span=16),
     tl.FlightCondition(speed=10.0, alpha=math.radians(4.0), altitude=0.0), {}),
    ("panel", ICE, FC, MESH["panel"]),
    ("vlm", ICE, FC.replace(mach=0.8), MESH["vlm"]),
])
def test_mach_derivative_linearized_on_one_factorization(fidelity, aircraft, condition,
                                                         settings):
    # the Mach derivative by one assembly at M^2 + 1e-5 on the base factorization against the
    # smooth branch's Richardson value: 1e-4 relative where above 1e-4 of the largest
    # (measured worst 5e-5: CX of the ICE 101's panels; Cm of the swept wing at M 0.03
    # 3.4e-5, whose geometric central difference at dM 0.01 was 16 % off: the far-field
    # switch between its solves)
    lin = tl.derivatives(aircraft, condition, fidelity, controls=(), **settings)

    def perturb(fid, options, base, x):
        c = _mach_condition(condition, condition.M + x)
        return _body(fid.build_solver(aircraft, c, options, base).solve_one(condition))

    ref = branch_reference(fidelity, aircraft, condition, settings, perturb)
    scale = max(abs(v) for v in ref.values())
    for k in KEYS:
        a = lin.body[f"{k}_mach"]
        assert abs(a - ref[k]) <= 1e-4 * max(abs(ref[k]), 1e-4 * scale), (k, a, ref[k])


def test_near_solvers_share_the_base_factorization():
    # a deflected or Mach-shifted solver built like the base factorizes nothing of its own
    # and solves its own (assembled or updated) system to round-off: its result equals the
    # geometric solver's on the same far-field branch within 1e-12 of CL's size
    fid = get_fidelity("vlm")
    options = fid.setup(ICE, None, **MESH["vlm"])
    base = fid.build_solver(ICE, FC, options)
    for cond in (FC.replace(deflections={"elevon_left": 0.01}), _mach_condition(FC, 0.31)):
        near = fid.build_solver(ICE, cond, options, base)
        own = fid.build_solver(ICE, cond, options)
        assert not isinstance(near.influence.system, InfluenceSystem)
        a, b = near.solve_one(cond).coefficients, own.solve_one(cond).coefficients
        for k in ("CL", "Cm", "Cl", "Cn", "CD"):
            assert abs(getattr(a, k) - getattr(b, k)) < 1e-12, k


def test_updated_system_and_the_mirror_halves():
    # the whole matrix of a mirror-split system; an updated system (columns, then rows,
    # replaced) multiplies and solves as the explicit matrix does, by refinement on the base's
    # LU, and falls back to its own LU when too far from it
    rng = np.random.default_rng(3)
    h = 20
    right, left = np.arange(0, 2 * h, 2), np.arange(1, 2 * h, 2)
    mirror = Mirror(right, left, 2 * h)
    a = rng.normal(size=(h, h)) + 10 * np.eye(h)
    b = 0.3 * rng.normal(size=(h, h))
    whole = np.empty((2 * h, 2 * h))      # C[P(i), P(j)] = C[i, j]
    whole[np.ix_(right, right)] = whole[np.ix_(left, left)] = a
    whole[np.ix_(right, left)] = whole[np.ix_(left, right)] = b
    system = InfluenceSystem((a + b, a - b), mirror)
    assert np.allclose(system.dense(), whole, atol=1e-14)
    index = np.array([3, 0, 17, 22, 39])
    assert np.allclose(system.columns(index), whole[:, index], atol=1e-14)
    for size, method in ((1e-3, "LU of a near system, refined"), (3.0, "LU")):
        new_rows = whole[index] + size * rng.normal(size=(len(index), 2 * h))
        new_columns = whole[:, index] + size * rng.normal(size=(2 * h, len(index)))
        explicit = whole.copy()
        explicit[:, index] = new_columns
        explicit[index] = new_rows
        near = updated(system, index, new_rows, index, new_columns)
        x = rng.normal(size=(2, 2 * h))
        assert np.allclose(near.matvec(x), x @ explicit.T, atol=1e-12)
        solution, info = near.solve(x)
        assert info["method"] == method
        assert np.allclose(solution @ explicit.T, x, atol=1e-10)
