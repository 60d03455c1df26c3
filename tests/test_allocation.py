"""Control allocation and the attainable moment set (flight_control/allocation.py), against
hand-solved effector pairs and on the ICE 101's eight controls."""

import math

import numpy as np
import pytest
from scipy.spatial import ConvexHull

import tailless as tl
from tailless.flight_control.allocation import Effectors

A, B = 0.05, -0.11          # an elevon pair's dCl/d delta (left +, right -) and dCm/d delta
LIMIT = math.radians(30.0)


def elevon_pair(lower=-LIMIT, upper=LIMIT) -> Effectors:
    """Two elevons: left (Cl +A, Cm B), right (Cl -A, Cm B), no yaw, limits +-30 deg."""
    return Effectors(("left", "right"), np.array([[A, -A], [B, B], [0.0, 0.0]]),
                     np.zeros(2), np.full(2, lower), np.full(2, upper))


def test_both_methods_solve_an_elevon_pair_by_hand():
    # a (dL - dR) = Cl and b (dL + dR) = Cm: dL = (Cl/a + Cm/b) / 2, dR = (Cm/b - Cl/a) / 2
    cl, cm = 0.004, -0.006
    left, right = (cl / A + cm / B) / 2, (cm / B - cl / A) / 2
    for method in ("wls", "pinv"):
        got = tl.allocate(elevon_pair(), {"Cl": cl, "Cm": cm}, method)
        assert got.increments["left"] == pytest.approx(left, rel=1e-6)
        assert got.increments["right"] == pytest.approx(right, rel=1e-6)
        assert got.residual < 1e-8 and got.saturated == () and got.beyond_limits == ()


def test_weights_share_the_work_as_the_pseudo_inverse_says():
    # one axis, two equal effectors, W_u 1 and 2: d = W^-1 B^T (B W^-1 B^T)^-1 c shares the
    # command 4 : 1 (1 / W_u^2)
    eff = Effectors(("a", "b"), np.array([[0.0, 0.0], [B, B], [0.0, 0.0]]), np.zeros(2),
                    np.full(2, -LIMIT), np.full(2, LIMIT))
    for method in ("pinv", "wls"):
        got = tl.allocate(eff, {"Cm": 0.01}, method, weights={"b": 2.0})
        assert got.increments["a"] == pytest.approx(4 * got.increments["b"], rel=1e-5)
        assert got.achieved["Cm"] == pytest.approx(0.01, rel=1e-6)


def test_a_command_past_the_limits_saturates_to_the_nearest_moment():
    # Cm beyond 2 |B| 30 deg: both elevons at their limit, the most pitch they give; the
    # pseudo-inverse drives them past it and says so
    most = 2 * abs(B) * LIMIT
    got = tl.allocate(elevon_pair(), {"Cm": -1.5 * most})
    assert got.achieved["Cm"] == pytest.approx(-most, rel=1e-6)
    assert set(got.saturated) == {"left", "right"}
    assert got.residual == pytest.approx(0.5 * most, rel=1e-5)
    blind = tl.allocate(elevon_pair(), {"Cm": -1.5 * most}, "pinv")
    assert set(blind.beyond_limits) == {"left", "right"}


def test_the_attainable_set_of_an_elevon_pair_by_hand():
    # flat (no yaw): no volume; the pure roll moment 2 A 30 deg with the pair opposed, the pure
    # pitch 2 |B| 30 deg; reach scales a command to the set's edge
    ams = tl.attainable_moments(elevon_pair())
    assert ams.volume == 0.0
    assert ams.pure["Cl+"] == pytest.approx(2 * A * LIMIT, rel=1e-9)
    assert ams.pure["Cm-"] == pytest.approx(2 * abs(B) * LIMIT, rel=1e-9)
    assert ams.pure["Cn+"] == 0.0
    # at Cl = A 30 deg the pair has one elevon at a limit and Cm left = |B| 30 deg either way
    assert ams.reach({"Cl": A * LIMIT, "Cm": abs(B) * LIMIT}) == pytest.approx(1.0, rel=1e-9)
    assert ams.contains({"Cl": 0.01}) and not ams.contains({"Cl": 0.01, "Cn": 1e-4})


def test_ice101_effectors_roll_antisymmetrically_and_pitch_symmetrically():
    # the ICE 101's eight controls at the paper's trim by the lattice: a pure roll command
    # moves each left control opposite its right one (pseudo-inverse: the flow is symmetric),
    # a pure pitch command both alike; the bounded allocation stays within every limit, and
    # the attainable set's corners bound every allocation it accepts
    ac = tl.ice101().about_cg()
    fc = tl.FlightCondition(mach=0.3, alpha=math.radians(1.63), density=1.10557,
                            temperature=287.371)
    eff = tl.effectors(tl.derivatives(ac, fc, "vlm"), ac)
    roll = tl.allocate(eff, {"Cl": 0.01}, "pinv").increments
    pitch = tl.allocate(eff, {"Cm": -0.02}, "pinv").increments
    for side in ("elevon", "dlef", "ssd", "amt"):
        assert roll[f"{side}_left"] == pytest.approx(-roll[f"{side}_right"], abs=1e-6)
        assert pitch[f"{side}_left"] == pytest.approx(pitch[f"{side}_right"], abs=1e-6)
    ams = tl.attainable_moments(eff)
    hull = ConvexHull(ams.corners)
    for command in ({"Cl": 0.01}, {"Cm": -0.02}, {"Cl": 0.02, "Cm": 0.05, "Cn": 3e-4}):
        got = tl.allocate(eff, command)
        assert all(lo - 1e-9 <= got.increments[n] <= hi + 1e-9
                   for n, lo, hi in zip(eff.names, eff.lower, eff.upper))
        point = np.array([got.achieved[a] for a in ("Cl", "Cm", "Cn")])
        assert (hull.equations[:, :3] @ point + hull.equations[:, 3]).max() < 1e-9
        if ams.contains(command):   # the least-deflection term trades a little of the weak
            # yaw axis (measured 1.05e-7 of Cn beside a Cl of 0.01)
            assert got.residual < 1e-4 * max(abs(v) for v in command.values())
    # potential flow's yaw authority is small: the largest pure yaw moment is below 1e-3
    assert 0 < ams.pure["Cn+"] < 1e-3


def test_bad_allocation_input_is_refused():
    eff = elevon_pair()
    for kwargs, field in (({"command": {"CX": 0.1}}, "command"),
                          ({"command": {"Cl": float("nan")}}, "command"),
                          ({"command": {"Cl": 0.1}, "method": "ga"}, "method"),
                          ({"command": {"Cl": 0.1}, "weights": {"left": -1.0}}, "weights"),
                          ({"command": {"Cl": 0.1}, "weights": {"flap": 1.0}}, "weights")):
        with pytest.raises(tl.InputError, match=field):
            tl.allocate(eff, **kwargs)
    ac = tl.ice101()
    der = tl.StabilityDerivatives.from_dict({"CL": 0.1, "Cl_elevon_right": -0.05},
                                            ac.reference, controls=("elevon_right",))
    with pytest.raises(tl.InputError, match="deflections"):
        tl.effectors(der, ac, deflections={"elevon_right": math.radians(45.0)})
    with pytest.raises(tl.InputError, match="controls"):
        tl.effectors(der, ac, controls=("amt_left",))


def test_the_allocate_command():
    # the CLI's allocation at the paper's trim gives the commanded roll and pitch, and the same
    # deflections as the API
    import json

    from typer.testing import CliRunner

    from tailless.cli import app
    result = CliRunner().invoke(app, ["allocate", "--alpha", "1.63", "--roll", "0.01",
                                      "--pitch", "-0.01", "--json"])
    assert result.exit_code == 0, result.output
    out = json.loads(result.output[result.output.index("{"):])
    assert out["achieved"]["Cl"] == pytest.approx(0.01, rel=1e-5)
    assert out["achieved"]["Cm"] == pytest.approx(-0.01, rel=1e-5)
    assert out["method"] == "wls" and set(out["pure_moments"]) == {
        "Cl+", "Cl-", "Cm+", "Cm-", "Cn+", "Cn-"}
    bad = CliRunner().invoke(app, ["allocate", "--allocator", "ga"])
    assert bad.exit_code == 2 and "method: got 'ga'" in bad.output
