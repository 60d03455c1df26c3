"""Stability augmentation (flight_control/augmentation.py) on the ICE 101 at its trim by the
lattice, whose open loop has an unstable short period (split into real roots), Dutch roll and
spiral: the LQR gains against an independent Riccati solution, the closed loop's roots and
levels, and the margins' loop against the closed loop with its actuators."""

import math

import control
import numpy as np
import pytest
from scipy.linalg import solve_continuous_are

import tailless as tl
from tailless.flight_control.augmentation import (ACTUATOR_BANDWIDTH, _authority,
                                                  _virtual_blocks, design_sas)


def test_lqr_closes_the_open_loop_instabilities(ice101_at_trim):
    lin, eff = ice101_at_trim
    sas = design_sas(lin, eff, "lqr")
    opened = [m.eigenvalue.real for m in sas.open_modes]
    assert max(opened) > 0.2          # the unstable short period's root (+0.305 measured)
    for mode in sas.closed_modes:
        if mode.name != "heading":
            assert mode.eigenvalue.real < -0.05, mode
    # the gains are the Riccati solution's, K = R^-1 B^T P (scipy, independently), with
    # Bryson's weights: the longitudinal block
    b_lon, b_lat, _ = _virtual_blocks(lin, eff)
    v = lin.speed
    q = np.diag([1 / (0.1 * v) ** 2, 1 / (v * math.sin(math.radians(5))) ** 2,
                 1 / math.radians(10) ** 2, 1 / math.radians(10) ** 2])
    r = np.diag([1 / _authority(eff)["Cm"] ** 2])
    riccati = solve_continuous_are(lin.longitudinal.A, b_lon, q, r)
    assert sas.K_longitudinal == pytest.approx(np.linalg.solve(r, b_lon.T @ riccati), rel=1e-6)
    assert sas.K_lateral[:, 4] == pytest.approx(np.zeros(2))     # the heading is left free
    levels = {v.item: v.level for v in sas.levels}
    assert levels["roll-mode time constant"] == 1 and levels["spiral time to double"] == 1


def test_margins_are_of_the_loop_broken_at_each_actuator(ice101_at_trim):
    # closing the broken loop with unit negative feedback must give the poles of the whole
    # closed loop with its actuators (built here directly), so the return ratio is the right
    # one; the LQR's phase margins are positive
    lin, eff = ice101_at_trim
    sas = design_sas(lin, eff, "lqr")
    b_lon, b_lat, _ = _virtual_blocks(lin, eff)
    w = ACTUATOR_BANDWIDTH
    a, b, k = lin.lateral.A, b_lat, sas.K_lateral
    whole = np.block([[a, b], [-w * k, -w * np.eye(2)]])
    others = k.copy()
    others[1] = 0.0
    broken = control.ss(np.block([[a, b], [-w * others, -w * np.eye(2)]]),
                        np.vstack([np.zeros((5, 1)), [[0.0], [w]]]),
                        np.hstack([k[[1]], np.zeros((1, 2))]), 0)
    closed = control.feedback(broken, 1)
    assert np.sort_complex(closed.poles()) == pytest.approx(
        np.sort_complex(np.linalg.eigvals(whole)), abs=1e-8)
    for margin in sas.margins:
        assert margin.phase_deg > 20.0, margin


def test_dampers_say_what_they_cannot_do(ice101_at_trim):
    # a pitch-rate damper cannot stabilize a statically unstable short period, and the
    # lattice's yaw authority (largest pure Cn 6e-4) cannot damp the Dutch roll: both left
    # open, with the reason; the roll mode's time constant meets its target without a damper
    lin, eff = ice101_at_trim
    sas = design_sas(lin, eff, "dampers")
    assert sas.loops == ()
    text = " ".join(sas.notes)
    assert "pitch damper (q to Cm): no gain" in text and "yaw damper (r to Cn): no gain" in text
    assert "roll damper (p to Cl): its target is met without it" in text
    with pytest.raises(tl.InputError, match="method"):
        design_sas(lin, eff, "pid")


def test_the_sas_command():
    # the CLI trims the built-in ICE 101, designs the LQR and prints its loops, both sets of
    # modes and the margins at the three virtual channels' actuators
    from typer.testing import CliRunner

    from tailless.cli import app
    result = CliRunner().invoke(app, ["sas"])
    assert result.exit_code == 0, result.output
    assert "lqr design" in result.output and "q -> Cm: gain" in result.output
    assert result.output.count("margins at the") == 3
    assert "closed Dutch roll" in result.output and "open   Dutch roll" in result.output


def test_root_locus_of_one_loop(ice101_at_trim):
    # gain 0 gives the open loop's roots; the roots' sum is the closed block's trace, which
    # falls linearly with the gain: trace(A) - g b_q for the pitch-rate loop (exact)
    from tailless.flight_control.augmentation import root_locus
    lin, eff = ice101_at_trim
    gains = np.linspace(0.0, 0.5, 6)
    locus = root_locus(lin, eff, "q", "Cm", gains)
    assert locus.shape == (6, 4)
    assert locus[0] == pytest.approx(np.sort_complex(np.linalg.eigvals(lin.longitudinal.A)))
    b_lon = _virtual_blocks(lin, eff)[0]
    q = lin.longitudinal.states.index("q")
    trace = np.trace(lin.longitudinal.A) - gains * b_lon[q, 0]
    assert locus.sum(axis=1).real == pytest.approx(trace, rel=1e-9, abs=1e-12)
    for bad, field in ((("theta", "Cl"), "state"), (("q", "CX"), "axis")):
        with pytest.raises(tl.InputError, match=field):
            root_locus(lin, eff, *bad, gains)
