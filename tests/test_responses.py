"""Linear time responses (flight_control/responses.py) against the matrix exponential of the
ICE 101's linear model at its trim by the lattice, and the closed loop's against the open."""

import math

import numpy as np
import pytest
from scipy.linalg import expm

import tailless as tl
from tailless.flight_control.augmentation import design_sas


def test_initial_and_impulse_responses_are_the_matrix_exponential(ice101_at_trim):
    # x(t) = expm(A t) x0 at t = 1.5 s (to 1e-6 of the largest state): from w = 1 m/s, and
    # an elevon impulse of 0.01 rad s, which leaves x(0+) = B 0.01
    lin, _ = ice101_at_trim
    a_lon = lin.longitudinal.A
    run = tl.linear_response(lin, "initial", initial={"w": 1.0}, duration=3.0)
    k = int(np.searchsorted(run.time, 1.5))
    exact = expm(a_lon * run.time[k]) @ np.array([0.0, 1.0, 0.0, 0.0])
    got = np.array([run.states[s][k] for s in ("u", "w", "q", "theta")])
    assert got == pytest.approx(exact, abs=1e-6 * np.abs(exact).max())
    kick = tl.linear_response(lin, "impulse", "elevon_right", amplitude=0.01, duration=3.0)
    column = lin.lateral.B[:, lin.lateral.inputs.index("elevon_right")]
    exact = expm(lin.lateral.A * kick.time[k]) @ (0.01 * column)
    got = np.array([kick.states[s][k] for s in ("v", "p", "r", "phi", "psi")])
    assert got == pytest.approx(exact, abs=1e-6 * np.abs(exact).max())


def test_a_doublet_diverges_open_loop_and_settles_closed(ice101_at_trim):
    # an elevon doublet (1 deg, 1 s each way): the open loop's unstable short period and
    # Dutch roll grow; with the LQR design's loops the motion decays to a hundredth of its
    # peak within 20 s
    lin, eff = ice101_at_trim
    opened = tl.linear_response(lin, "doublet", "elevon_left", duration=20.0)
    closed = tl.linear_response(lin, "doublet", "elevon_left", duration=20.0,
                                sas=design_sas(lin, eff))
    assert opened.input.max() == pytest.approx(math.radians(1.0))
    assert opened.input[int(1.5 * 100)] == pytest.approx(-math.radians(1.0))
    for state in ("q", "p"):
        peak = np.abs(closed.states[state]).max()
        assert np.abs(closed.states[state][-100:]).max() < 0.01 * peak
        assert np.abs(opened.states[state][-100:]).max() > 10 * peak
    assert closed.closed_loop and not opened.closed_loop


def test_bad_response_input_is_refused(ice101_at_trim):
    lin, _ = ice101_at_trim
    for kwargs, field in (({"kind": "ramp", "control": "elevon_left"}, "kind"),
                          ({"kind": "step", "control": "rudder"}, "control"),
                          ({"kind": "initial"}, "initial"),
                          ({"kind": "initial", "initial": {"x": 1.0}}, "initial"),
                          ({"kind": "doublet", "control": "elevon_left", "width": 30.0},
                           "width")):
        with pytest.raises(tl.InputError, match=field):
            tl.linear_response(lin, **kwargs)


def test_mode_shapes_keep_the_kinematics(ice101_at_trim):
    # theta' = q and phi' = p + r tan(theta0) (0 in level flight): in each mode's shape
    # q c/2V / theta = lambda c / 2V and p b/2V / phi = lambda b / 2V, magnitude and phase
    from tailless.dynamics.modes import mode_shape
    lin, _ = ice101_at_trim
    ref = lin.derivatives.reference
    for mode in lin.modes():
        shape = mode_shape(mode, lin)
        assert max(m for m, _ in shape.values()) == pytest.approx(1.0)
        lam = mode.eigenvalue
        if mode.motion == "longitudinal":
            pair, scale = (shape["q c/2V"], shape["theta"]), ref.chord / (2 * lin.speed)
        elif mode.name != "heading":
            pair, scale = (shape["p b/2V"], shape["phi"]), ref.span / (2 * lin.speed)
        else:
            continue
        (m_rate, p_rate), (m_angle, p_angle) = pair
        assert m_rate == pytest.approx(abs(lam) * scale * m_angle, rel=1e-6)
        if abs(lam.imag) > 1e-9:
            turn = (p_rate - p_angle - math.degrees(np.angle(lam)) + 180) % 360 - 180
            assert turn == pytest.approx(0.0, abs=1e-6)
