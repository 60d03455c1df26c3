"""Derivatives, linear model, modes, static criteria, trim and handling qualities."""

import math
import warnings

import numpy as np
import pytest

import tailless as tl
from tailless.dynamics.modes import Mode, ModeSet, _pairs

# Etkin & Reid, Dynamics of Flight: Stability and Control (3rd ed., 1996): the Boeing 747
# example of the longitudinal (ch. 6) and lateral (ch. 7) chapters, cruise at 40,000 ft
# (aircraft data from Heffley & Jewell, NASA CR-2144, 1972): stability-axis derivatives and mass
# data as below; the book's roots: short period -0.3719 +- 0.8875i, phugoid -0.0033 +- 0.0672i;
# roll -0.5633, spiral -0.00730, Dutch roll -0.0330 +- 0.9465i.
B747_REF = tl.Reference(area=511.0, chord=8.324, span=59.64)
B747_MASS = tl.MassProperties(mass=2.83176e6 / 9.81, Ixx=0.247e8, Iyy=0.449e8, Izz=0.673e8,
                              Ixz=-0.212e7)
B747_COND = tl.FlightCondition(speed=235.9, density=0.3045, temperature=216.65)
B747_CL = 2.83176e6 / (0.5 * 0.3045 * 235.9**2 * 511.0)
B747 = dict(CL=B747_CL, CD=0.043,
            CX_u=-0.1080, CX_alpha=0.2193, CZ_u=-0.1060, CZ_alpha=-4.920, CZ_q=-5.921,
            CZ_alphadot=5.896, Cm_u=0.1043, Cm_alpha=-1.023, Cm_q=-23.92, Cm_alphadot=-6.314,
            CY_beta=-0.8771, Cl_beta=-0.2797, Cl_p=-0.3295, Cl_r=0.3040, Cn_beta=0.1946,
            Cn_p=-0.04073, Cn_r=-0.2737)


def b747_model(**kw):
    # Etkin's C_xu = -0.1080 holds the jet's C_Tu = -2 C_T0 already
    der = tl.StabilityDerivatives.from_dict(B747, reference=B747_REF, axes="stability")
    return tl.linearize(der, B747_MASS, B747_COND, g=9.81, thrust="in_derivatives", **kw)


def test_boeing_747_eigenvalues_etkin():
    ms = b747_model().modes()
    published = {"short period": -0.3719 + 0.8875j, "phugoid": -0.0033 + 0.0672j,
                 "Dutch roll": -0.0330 + 0.9465j, "roll subsidence": -0.5633,
                 "spiral": -0.00730}
    for name, value in published.items():
        mode = ms.by_name(name)
        assert mode is not None, name
        assert abs(mode.eigenvalue - value) <= 0.01 * abs(value) + 5e-5, name
    assert ms.by_name("heading").neutral


@pytest.mark.parametrize("gamma", [0.0, 0.1])
def test_constant_thrust_gives_the_drag_damping(gamma):
    # Etkin sec. 4.9 / 6.2: with thrust independent of speed, X_u = -rho V S CD + rho V S CX_u / 2
    # whatever the climb angle (the thrust's coefficient C_T0 = CD + C_W sin gamma falls as
    # 1 / V^2); with the propulsion in CX_u, X_u = rho V S C_W sin gamma + rho V S CX_u / 2.
    # No alphadot term, so A[0, 0] = X_u / m exactly.
    d = dict(B747, CX_u=-0.02)
    der = tl.StabilityDerivatives.from_dict(d, reference=B747_REF, axes="stability")
    rho, v, s = B747_COND.rho, B747_COND.V, B747_REF.area
    m = B747_MASS.mass
    cw = m * 9.81 / (0.5 * rho * v * v * s)
    jet = tl.linearize(der, B747_MASS, B747_COND, gamma=gamma, g=9.81)
    given = tl.linearize(der, B747_MASS, B747_COND, gamma=gamma, g=9.81, thrust="in_derivatives")
    assert jet.longitudinal.A[0, 0] * m == pytest.approx(
        -rho * v * s * 0.043 + 0.5 * rho * v * s * -0.02, rel=1e-12)
    assert given.longitudinal.A[0, 0] * m == pytest.approx(
        rho * v * s * cw * math.sin(gamma) + 0.5 * rho * v * s * -0.02, rel=1e-12)
    with pytest.raises(tl.InputError, match="thrust: got 'rocket'"):
        tl.linearize(der, B747_MASS, B747_COND, thrust="rocket")


def test_a_reference_flight_out_of_balance_is_warned_of():
    # the linear model's reference flight is steady only where lift carries the weight: the
    # 747's CL 5 % off is warned of (and kept in the model's info); the book's is not
    off = tl.StabilityDerivatives.from_dict(dict(B747, CL=1.05 * B747_CL), reference=B747_REF)
    with pytest.warns(UserWarning, match=r"linear model: CL 0.6868 at the reference condition, "
                                         r"but steady flight of 2.887e\+05 kg .* needs 0.6541"):
        lin = tl.linearize(off, B747_MASS, B747_COND, g=9.81, thrust="in_derivatives")
    assert len(lin.info["warnings"]) == 1
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert b747_model().info["warnings"] == []


def test_paper_form_and_statespace():
    std, paper = b747_model(), b747_model(form="paper")
    assert paper.longitudinal.states == ("u", "w", "q", "alpha")
    assert np.allclose(std.longitudinal.A, paper.longitudinal.A)
    lon, lat = std.to_statespace()
    assert np.allclose(np.sort_complex(np.asarray(lon.poles())),
                       np.sort_complex(np.linalg.eigvals(std.longitudinal.A)))
    assert lat.nstates == 5


@pytest.mark.parametrize("zeta, omega", [(0.3, 2.0), (0.05, 0.1), (0.9, 7.0)])
def test_second_order_system_recovered(zeta, omega):
    a = np.array([[0.0, 1.0], [-omega**2, -2 * zeta * omega]])
    (lam, vec), = _pairs(a)
    mode = Mode("test", lam, vec, "test")
    assert mode.damping_ratio == pytest.approx(zeta, rel=1e-12)
    assert mode.natural_frequency == pytest.approx(omega, rel=1e-12)
    assert mode.damped_frequency == pytest.approx(omega * math.sqrt(1 - zeta**2), rel=1e-12)
    assert mode.time_to_half_or_double == pytest.approx(math.log(2) / (zeta * omega), rel=1e-12)


def test_split_real_roots_keep_their_pair():
    zeta, omega = 1.6, 3.0   # over-damped: two real roots of one mode
    roots = np.roots([1, 2 * zeta * omega, omega**2])
    mode = Mode("short period", complex(roots[0]), np.ones(2), "longitudinal",
                partner=complex(roots[1]))
    assert mode.damping_ratio == pytest.approx(zeta) and mode.natural_frequency == \
        pytest.approx(omega)


def test_real_roots_of_opposite_sign_are_a_divergence_without_damping():
    # lambda^2 + 2 zeta wn lambda + wn^2 with roots -0.04695, +0.04392 (the ICE 101's phugoid at
    # the paper's trim) has wn^2 < 0: no damping ratio; it diverges as its unstable root does
    # (before: zeta 0.033 from the pair's sum, which passed the phugoid's Level 2 "zeta >= 0")
    mode = Mode("phugoid", complex(-0.04695), np.ones(4), "longitudinal",
                partner=complex(0.04392))
    assert mode.divergence and not mode.stable
    assert mode.damping_ratio == -1.0 and mode.natural_frequency == pytest.approx(0.04392)
    assert mode.time_to_half_or_double == pytest.approx(math.log(2) / 0.04392)
    verdict = {v.item: v for v in tl.handling_qualities(ModeSet([mode]), "A")}
    assert verdict["phugoid damping"].level == 4     # T2 15.8 s < 55 s (MIL-F-8785C 3.2.1.2)
    slow = Mode("phugoid", complex(-0.04695), np.ones(4), "longitudinal",
                partner=complex(0.01))               # T2 69 s >= 55 s: Level 3
    assert {v.item: v for v in tl.handling_qualities(ModeSet([slow]), "A")}[
        "phugoid damping"].level == 3
    # the 747 made statically unstable (Cm_alpha +0.5 per rad, its static margin negative): the
    # short period splits into a real root pair of opposite sign; the unstable root is shown
    der = tl.StabilityDerivatives.from_dict(dict(B747, Cm_alpha=0.5), reference=B747_REF)
    lin = tl.linearize(der, B747_MASS, B747_COND, g=9.81, thrust="in_derivatives")
    sp = lin.modes().by_name("short period")
    roots = np.linalg.eigvals(lin.longitudinal.A)
    assert sp.divergence and sp.eigenvalue.real == pytest.approx(roots.real.max())
    assert {v.item: v for v in tl.handling_qualities(lin.modes(), "A")}[
        "short-period damping"].level == 4


def test_unstable_spiral_and_coupled_roll_spiral_are_named():
    import dataclasses
    # less dihedral effect and yaw damping: the 747's spiral diverges, still named spiral
    d = dict(B747, Cl_beta=-0.02)
    der = tl.StabilityDerivatives.from_dict(d, reference=B747_REF)
    ms = tl.linearize(der, B747_MASS, B747_COND, g=9.81, thrust="in_derivatives").modes()
    assert not ms.by_name("spiral").stable and ms.by_name("Dutch roll") is not None
    # a lateral system whose roll and spiral roots have merged into an oscillation in (p, phi)
    # beside a Dutch roll in (v, r): states (v, p, r, phi, psi)
    v = B747_COND.V
    a = np.zeros((5, 5))
    a[0, 0], a[0, 2], a[2, 0], a[2, 2] = -0.1, -v, 0.01, -0.1     # Dutch roll in v, r
    a[1, 1], a[1, 3], a[3, 1] = -0.5, -0.3, 1.0                    # p, phi oscillation
    a[4, 2] = 1.0
    model = b747_model()
    coupled = dataclasses.replace(model, lateral=dataclasses.replace(model.lateral, A=a))
    names = sorted(m.name for m in tl.modes(coupled) if m.motion == "lateral")
    assert names == ["Dutch roll", "coupled roll-spiral", "heading"]


def test_from_dict_forms_and_missing():
    ref = B747_REF
    a = tl.StabilityDerivatives.from_dict({"CL": 0.5, "CD": 0.03, "CL_alpha": 5.0,
                                           "CD_alpha": 0.2, "Cm_alpha": -1.0}, reference=ref)
    b = tl.StabilityDerivatives.from_dict({"CL": 0.5, "CD": 0.03, "CZ_alpha": -5.03,
                                           "CX_alpha": 0.3, "Cm_alpha": -1.0}, reference=ref)
    for name in ("CZ_alpha", "CX_alpha", "CL_alpha", "CD_alpha"):
        assert a[name] == pytest.approx(b[name], abs=1e-12)
    assert "Cm_q" in a.missing and "CZ_alpha" not in a.missing and a["Cm_q"] == 0.0
    body = tl.StabilityDerivatives.from_dict({"CN_alpha": 2.0, "CA_alpha": 0.1}, reference=ref,
                                             axes="body", alpha0=0.1)
    assert body.body["CN_alpha"] == pytest.approx(2.0) and body.body["CA_alpha"] == \
        pytest.approx(0.1)
    with pytest.raises(tl.InputError, match="variable"):
        tl.StabilityDerivatives.from_dict({"CL_gamma": 1.0}, reference=ref)
    with pytest.raises(tl.InputError, match="one entry per coefficient"):
        tl.StabilityDerivatives.from_dict({"CL_alpha": 5.0, "CZ_alpha": -5.0}, reference=ref)
    with pytest.raises(tl.InputError, match="coefficient"):
        tl.StabilityDerivatives.from_dict({"CQ_alpha": 5.0}, reference=ref)


ICE = tl.ice101()
ICE_COND = tl.FlightCondition(mach=0.3, alpha=tl.deg(3.76), density=1.10557, temperature=287.371)


@pytest.mark.parametrize("fidelity, res", [("vlm", dict(n_chord=10, n_span=12)),
                                           ("panel", dict(n_chord=8, n_span=10))])
def test_fd_agrees_with_linear_on_the_ice101(fidelity, res):
    lin = tl.derivatives(ICE, ICE_COND, fidelity, "linear", controls=(), **res).body
    fd = tl.derivatives(ICE, ICE_COND, fidelity, "fd", controls=(), **res).body
    for var in ("alpha", "beta", "p", "q", "r"):
        for coef in ("CX", "CY", "CZ", "Cl", "Cm", "Cn"):
            a, b = lin[f"{coef}_{var}"], fd[f"{coef}_{var}"]
            scale = max(abs(a), 1e-3 * max(abs(lin[f"CZ_{v}"]) for v in ("alpha", "q")))
            assert abs(a - b) <= 1e-4 * scale, (coef, var, a, b)


def test_expected_signs_on_the_ice101():
    der = tl.derivatives(ICE, ICE_COND, "vlm", n_chord=10, n_span=12,
                         controls=("elevon_right", "amt_right", "ssd_right"))
    assert der["CL_alpha"] > 0 and der["Cm_q"] < 0 and der["Cl_p"] < 0
    assert der["Cl_beta"] < 0                                # swept wing: dihedral effect
    assert der["Cl_elevon_right"] < 0 and der["Cm_elevon_right"] < 0
    assert der["Cl_amt_right"] < 0                           # right tip TE down: right wing up
    caveats = [w for w in der.warnings if w.code == "control_caveat"]
    assert any("ssd_right" in w.controls for w in caveats)
    assert any("amt_right" in w.controls and "Cn" in w.message for w in caveats)
    assert "C*_alphadot" in der.missing
    text = der.table()
    assert "CL_alpha" not in text and "alpha" in text and "warning" in text


def test_moment_reference_transfer():
    """Moving the moment reference aft by dx (k = dx / c), body axes:
    Cm_alpha' = Cm_alpha - k CZ_alpha (the force's arm), and a pitch rate about the new point is
    the rate about the old one plus a translation dw = -q dx, i.e. per unit q^ the change
    -2k C_w with C_w = cos(a) C_alpha + sin(a) (C_u + 2 C_0) (the 2 C_0: the dynamic pressure
    follows the speed), so CZ_q' = CZ_q - 2k CZ_w, Cm_q' = Cm_q - 2k Cm_w - k CZ_q'."""
    cond = ICE_COND
    dx = 0.8
    moved = ICE.model_copy(update={"reference": ICE.reference.model_copy(
        update={"point": (ICE.reference.point[0] + dx, 0.0, ICE.reference.point[2])})})
    da = tl.derivatives(ICE, cond, "vlm", n_chord=8, n_span=10, controls=())
    a, b = da.body, tl.derivatives(moved, cond, "vlm", n_chord=8, n_span=10, controls=()).body
    base = {"CZ": da.base["CX"] * math.sin(cond.alpha) + da.base["CZ"] * math.cos(cond.alpha),
            "Cm": da.base["Cm"]}
    k, al = dx / ICE.reference.chord, cond.alpha

    def per_w(c):
        return math.cos(al) * a[f"{c}_alpha"] + math.sin(al) * (a[f"{c}_u"] + 2 * base[c])
    assert b["Cm_alpha"] == pytest.approx(a["Cm_alpha"] - k * a["CZ_alpha"], abs=1e-9)
    cz_q = a["CZ_q"] - 2 * k * per_w("CZ")
    # measured residual 4e-5 (3e-5 relative; without the 2 C_0 term it is 3.6e-3); the speed
    # derivative is a central difference in Mach
    assert b["CZ_q"] == pytest.approx(cz_q, abs=1e-4)
    assert b["Cm_q"] == pytest.approx(a["Cm_q"] - 2 * k * per_w("Cm") - k * cz_q, abs=1e-4)


def test_step_study_shows_a_plateau():
    study = tl.step_study(ICE, ICE_COND, "alpha", fidelity="vlm", n_chord=8, n_span=8)
    errors = np.abs(np.array(study["fd"]["CZ"]) - study["exact"]["CZ"])
    steps = np.array(study["steps"])
    mid = (steps > 1e-6) & (steps < 1e-3)
    assert errors[mid].max() < 1e-6 * abs(study["exact"]["CZ"])
    assert errors[steps > 0.1].min() > errors[mid].max()      # truncation at large steps


def test_static_criteria_and_neutral_point():
    der = tl.StabilityDerivatives.from_dict(B747, reference=B747_REF)
    st = tl.static_stability(der, cm_zero_lift=0.05, cg_x=0.0)
    assert st.stable and all(c.satisfied for c in st.criteria)
    # the neutral point: Cm_alpha = 0 about it
    ice = tl.derivatives(ICE, ICE_COND, "vlm", n_chord=8, n_span=8, controls=())
    x_np = tl.static_stability(ice).neutral_point_x
    at_np = ICE.model_copy(update={"reference": ICE.reference.model_copy(
        update={"point": (x_np, 0.0, ICE.reference.point[2])})})
    d = tl.derivatives(at_np, ICE_COND, "vlm", n_chord=8, n_span=8, controls=())
    assert abs(d.body["Cm_alpha"]) < 1e-9


def test_trim_level_and_infeasible():
    cond = tl.FlightCondition(mach=0.3, density=1.10557, temperature=287.371)
    pitch = {"elevon_left": 1.0, "elevon_right": 1.0}
    t = tl.trim(ICE, cond, pitch=pitch, n_chord=8, n_span=10)
    assert t.feasible
    w_over_qs = ICE.mass.mass * 9.80665 / (cond.dynamic_pressure * ICE.reference.area)
    assert t.CL == pytest.approx(w_over_qs, abs=1e-6) and abs(t.Cm) < 1e-6
    climb = tl.trim(ICE, cond, pitch=pitch, gamma=tl.deg(10), n_chord=8, n_span=10)
    assert climb.CL == pytest.approx(w_over_qs * math.cos(tl.deg(10)), abs=1e-6)
    slow = tl.trim(ICE, cond.replace(mach=0.12), pitch=pitch, n_chord=8, n_span=10)
    assert not slow.feasible and "outside" in slow.reason
    # without pitch controls the trim takes the elevons, as the command line does
    default = tl.trim(ICE, cond, n_chord=8, n_span=10)
    assert set(default.deflections) == set(pitch) and default.CL == pytest.approx(t.CL)
    bare = ICE.model_copy(update={"controls": ()})
    with pytest.raises(tl.InputError, match="pitch: got None"):
        tl.trim(bare, cond)
    with pytest.raises(tl.InputError, match="pitch: got {}; expected at least one control"):
        tl.trim(ICE, cond, pitch={})
    der = tl.derivatives(ICE, t.condition, "vlm", n_chord=8, n_span=10)
    # the balance is linear in beta, so a sideslip either way needs opposite deflections; the
    # right AMT deflects one way only (0 to 60 deg), so it holds one of the two sideslips and
    # the other is infeasible, for the reason of its limits
    sides = [tl.sideslip_trim(ICE, der, beta, roll={"elevon_right": 1, "elevon_left": -1},
                              yaw={"amt_right": 1}, condition=t.condition)
             for beta in (tl.deg(1), tl.deg(-1))]
    for side, beta in zip(sides, (tl.deg(1), tl.deg(-1))):
        for coef in ("Cl", "Cn"):
            total = der[f"{coef}_beta"] * beta + sum(der[f"{coef}_{k}"] * v
                                                     for k, v in side.deflections.items())
            assert abs(total) < 1e-12
        assert side.feasible == (side.deflections["amt_right"] >= 0)
    assert all(sides[0].deflections[k] == pytest.approx(-v, rel=1e-12)
               for k, v in sides[1].deflections.items())
    blocked = [s for s in sides if not s.feasible]
    assert len(blocked) == 1 and "amt_right" in blocked[0].reason and \
        "outside its limits" in blocked[0].reason


def test_trim_and_linear_model_take_moments_at_the_cg():
    # an aircraft whose moment reference point is not its c.g. (here 0.5 m aft of it) trims
    # about the c.g., exactly as the same aircraft with its reference moved there; derivatives
    # about another point are refused by the linear model, not silently used
    cond = tl.FlightCondition(mach=0.3, density=1.10557, temperature=287.371)
    pitch = {"elevon_left": 1.0, "elevon_right": 1.0}
    cg = ICE.mass.cg
    aft = ICE.model_copy(update={"reference": ICE.reference.model_copy(
        update={"point": (cg[0] + 0.5, cg[1], cg[2])})})
    assert aft.about_cg().reference.point == ICE.reference.point
    ours, at_cg = (tl.trim(a, cond, pitch=pitch, n_chord=8, n_span=10) for a in (aft, ICE))
    assert ours.alpha == pytest.approx(at_cg.alpha, abs=1e-9)
    assert ours.command == pytest.approx(at_cg.command, abs=1e-9) and abs(ours.Cm) < 1e-6
    der = tl.derivatives(aft, ours.condition, "vlm", n_chord=8, n_span=10, controls=())
    with pytest.raises(tl.InputError, match=r"mass.cg: got .*0.5 m apart.*about_cg"):
        tl.linearize(der, aft.mass, ours.condition)
    no_mass = aft.model_copy(update={"mass": None})
    with pytest.raises(tl.InputError, match="mass: got None"):
        no_mass.about_cg()


def test_handling_qualities_levels_and_bounds():
    def mode(name, lam, partner=None):
        return Mode(name, complex(lam), np.ones(4), "x", partner=partner)
    good = ModeSet([mode("short period", -1.5 + 2.5j), mode("phugoid", -0.01 + 0.1j),
                    mode("Dutch roll", -0.6 + 1.5j), mode("roll subsidence", -2.0),
                    mode("spiral", -0.01)])
    verdicts = {v.item: v for v in tl.handling_qualities(good, "A", n_alpha=20.0)}
    assert verdicts["short-period damping"].level == 1          # zeta 0.51
    assert verdicts["Dutch roll"].level == 1 and verdicts["roll-mode time constant"].level == 1
    assert "L1 0.35-1.3" in verdicts["short-period damping"].bound
    bad = ModeSet([mode("short period", -0.25 + 1.0j), mode("phugoid", 0.01 + 0.1j),
                   mode("Dutch roll", -0.06 + 1.0j), mode("roll subsidence", -0.5),
                   mode("spiral", 0.1)])
    verdicts = {v.item: v for v in tl.handling_qualities(bad, "A")}
    assert verdicts["short-period damping"].level == 3           # zeta 0.243 < 0.25
    assert verdicts["phugoid damping"].level == 3                # unstable, T2 69 s >= 55
    assert verdicts["Dutch roll"].level == 2
    assert verdicts["roll-mode time constant"].level == 3        # tau 2 s
    assert verdicts["spiral time to double"].level == 3          # T2 6.9 s
    missing = {v.item: v for v in tl.handling_qualities(ModeSet([]), "C")}
    assert missing["Dutch roll"].level is None
    with pytest.raises(tl.InputError, match="category"):
        tl.handling_qualities(good, "D")


def test_dataframe_or_clear_error():
    der = tl.StabilityDerivatives.from_dict(B747, reference=B747_REF)
    try:
        import pandas  # noqa: F401
    except ImportError:
        with pytest.raises(tl.InputError, match="pandas"):
            der.to_dataframe()
    else:
        frame = der.to_dataframe()
        assert frame.loc["Cm", "q"] == pytest.approx(-23.92)
    assert der.to_dict()["stability"]["Cm_q"] == pytest.approx(-23.92)


def test_every_root_is_named_where_feedback_turns_the_content(ice101_at_trim):
    # issue 20 point 2: the ICE 101's LQR closed loop at its trim, whose u and theta feedback
    # turns the eigenvectors (the slow pair's speed fraction 0.44: by content it was a second
    # "short period?"): named by frequency, the over-damped short period with both roots
    # (-23.46, -2.30: zeta 1.75 of lambda^2 + 2 zeta wn lambda + wn^2, MIL-F-8785C Table IV
    # Level 2: 0.25-2.00 for category A)
    lin, eff = ice101_at_trim
    closed = tl.design_sas(lin, eff, "lqr").closed_modes
    assert not [m for m in closed if "unclassified" in m.name]
    sp, ph = closed.by_name("short period"), closed.by_name("phugoid")
    assert not sp.oscillatory and sp.note.startswith("real roots, over-damped")
    assert sp.eigenvalue.real == pytest.approx(-23.459, abs=0.01)
    assert sp.partner.real == pytest.approx(-2.302, abs=0.01)
    assert sp.damping_ratio == pytest.approx(1.753, abs=0.01)
    assert ph.oscillatory and "named by frequency" in ph.note
    verdict = next(v for v in tl.handling_qualities(closed, "A")
                   if v.item == "short-period damping")
    assert verdict.level == 2 and verdict.level_text == "Level 2"


def test_a_directional_divergence_is_the_dutch_roll_split():
    # the 747 with Cn_beta -0.2 (Etkin's +0.1946 reversed): four real lateral roots, the
    # fastest with roll the roll subsidence, the slowest other the spiral, the two between
    # the Dutch roll as a divergence (+0.607, -0.350 1/s), worse than Level 3
    der = tl.StabilityDerivatives.from_dict(dict(B747, Cn_beta=-0.2), reference=B747_REF,
                                            axes="stability")
    found = tl.linearize(der, B747_MASS, B747_COND, g=9.81, thrust="in_derivatives").modes()
    dr = found.by_name("Dutch roll")
    assert dr.divergence and dr.note.startswith("real roots, a divergence")
    assert (dr.eigenvalue.real, dr.partner.real) == pytest.approx((0.6067, -0.3495), abs=1e-3)
    assert found.by_name("roll subsidence").eigenvalue.real == pytest.approx(-1.027, abs=1e-3)
    assert found.by_name("spiral").eigenvalue.real == pytest.approx(0.1334, abs=1e-3)
    verdict = next(v for v in tl.handling_qualities(found, "A") if v.item == "Dutch roll")
    assert verdict.level_text == "worse than Level 3"


def test_a_static_criterion_within_its_tolerance_is_neutral():
    # issue 20 point 3: Cm_alpha of 1e-5 (a static margin of 2e-6 MAC) is neither met nor
    # failed; the strict sign stays in `satisfied`
    ref = tl.Reference(area=1.0, chord=1.0, span=4.0)
    d = dict(CL=0.3, CL_alpha=5.0, Cm_alpha=1e-5, Cn_beta=0.05, Cl_beta=-0.04, Cm=0.0)
    found = tl.static_stability(tl.StabilityDerivatives.from_dict(d, reference=ref))
    cm = next(c for c in found.criteria if c.name == "Cm_alpha")
    assert cm.verdict.startswith("neutral") and not cm.satisfied
    assert next(c for c in found.criteria if c.name == "Cn_beta").verdict == "met"
    d["Cm_alpha"] = 0.01
    cm = next(c for c in tl.static_stability(tl.StabilityDerivatives.from_dict(
        d, reference=ref)).criteria if c.name == "Cm_alpha")
    assert cm.verdict == "NOT met"


def test_the_linear_model_reads_the_derivatives_it_names():
    # MODEL_DERIVATIVES (what a fused set must hold to give the modes) is what linearize
    # reads: moving any one of them moves A; moving any other flow derivative does not
    import dataclasses
    from tailless.derivatives.table import COEFFICIENTS, VARIABLES
    from tailless.dynamics.linear import MODEL_DERIVATIVES
    der = tl.StabilityDerivatives.from_dict(B747, reference=B747_REF)

    def a_of(key):
        values = {**der.values, key: der.value(*key) + 0.1}
        lin = tl.linearize(dataclasses.replace(der, values=values), B747_MASS, B747_COND,
                           g=9.81, thrust="in_derivatives")
        return np.concatenate([lin.longitudinal.A.ravel(), lin.lateral.A.ravel()])
    base = a_of(("CX", "mach"))          # mach: read through u, not itself
    for key in ((c, v) for c in COEFFICIENTS for v in VARIABLES):
        moved = np.max(np.abs(a_of(key) - base)) > 1e-9
        assert moved == (key in MODEL_DERIVATIVES), key
