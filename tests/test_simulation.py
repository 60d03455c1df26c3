"""The aerodynamic database and the nonlinear six-degree-of-freedom simulation on it, checked
on a user's flying wing written as AVL files are (winglets as a surface of their own, washout,
cosine spacing, elevon and aileron mixed on one hinge to the tip), whose open loop is stable
but for a spiral doubling in 860 s: small doublets of the nonlinear simulation against
tailless's own linear model of the same aircraft (Etkin & Reid's small-perturbation equations;
the difference shrinks with the amplitude, as a nonlinearity's does)."""

import dataclasses
import json
import math

import numpy as np
import pytest

import tailless as tl
from tailless.conditions import G0

TABLED = 1e-3   # the secants of 1-deg cells against tangents: measured <= 8e-5 (a choice)

WING_AVL = """Swept flying wing with winglets
0.0                      ! Mach
0  0  0.0                ! iYsym iZsym Zsym
0.60  0.30  2.0          ! Sref Cref Bref
0.17  0.0  0.0           ! Xref Yref Zref (the c.g.)
0.02                     ! CDp
SURFACE
Wing
12  1.0  20  -2.0        ! Nchord Cspace Nspan Sspace
COMPONENT
1
YDUPLICATE
0.0
ANGLE
2.0
SECTION
0.0  0.0  0.0  0.40  0.0
NACA
2410
CONTROL
elevon  1.0  0.75  0.0 0.0 0.0  1.0
CONTROL
aileron  1.0  0.75  0.0 0.0 0.0  -1.0
SECTION
0.40 1.0  0.05  0.20  -4.0
NACA
2410
CONTROL
elevon  1.0  0.75  0.0 0.0 0.0  1.0
CONTROL
aileron  1.0  0.75  0.0 0.0 0.0  -1.0
SURFACE
Winglet
6  1.0  6  1.0
COMPONENT
1
YDUPLICATE
0.0
SECTION
0.40 1.0  0.05  0.20  0.0
NACA
0010
SECTION
0.55 1.05 0.25  0.10  0.0
NACA
0010
"""

WING_MASS = """Lunit = 1.0 m
Munit = 1.0 kg
Tunit = 1.0 s
#  mass   x     y     z    Ixx   Iyy   Izz  Ixy  Ixz  Iyz
   2.0   0.17  0.0   0.0   0.20  0.05  0.24  0.0  0.0  0.0
"""


@pytest.fixture(scope="module")
def wing_at_trim(tmp_path_factory):
    """(aircraft, trim, linear model, database): the wing trimmed by its elevon at 18 m/s
    by the lattice, and its database with the trim in the middle of a cell (so that the
    tables' slopes there are central differences of the solution)."""
    folder = tmp_path_factory.mktemp("wing")
    (folder / "wing.avl").write_text(WING_AVL)
    (folder / "wing.mass").write_text(WING_MASS)
    ac = tl.load_aircraft(folder / "wing.avl", mass=folder / "wing.mass").about_cg()
    fc = tl.FlightCondition(speed=18.0, alpha=math.radians(4.0), density=1.225,
                            temperature=288.15)
    trim = tl.trim(ac, fc)
    lin = tl.linearize(tl.derivatives(ac, trim.condition, "vlm"), ac.mass, trim.condition)
    a0, d0 = trim.condition.alpha, trim.deflections["elevon"]
    db = tl.database(ac, trim.condition, "vlm", alpha=a0 + np.radians(np.arange(-3.5, 3.6)),
                     beta=np.radians(np.arange(-2.5, 2.6)),
                     controls={"elevon": d0 + np.radians([-3.0, -1.0, 1.0, 3.0]),
                               "aileron": np.radians([-3.0, -1.0, 1.0, 3.0])})
    return ac, trim, lin, db


def test_the_database_holds_the_solves_at_its_nodes(wing_at_trim, tmp_path):
    # at a node the tables give the solve there (static, and a control's increment);
    # rates and Mach add the derivative set's slopes; a JSON round trip changes nothing
    ac, trim, _, db = wing_at_trim
    a, b, d = db.alpha[2], db.beta[1], db.controls["elevon"][0][3]
    solved = tl.solve(ac, trim.condition.replace(alpha=float(a), beta=float(b)), "vlm")
    got = db.coefficients(a, b)
    for k in ("CX", "CY", "CZ", "Cl", "Cm", "Cn"):
        assert got[k] == pytest.approx(getattr(solved.coefficients, k), abs=1e-12)
    flat = trim.condition.replace(alpha=float(a))
    moved = tl.solve(ac, flat.replace(deflections={"elevon": float(d)}), "vlm").coefficients
    base = tl.solve(ac, flat, "vlm").coefficients
    increment = db.coefficients(a, 0.0, deflections={"elevon": d})["Cm"] - db.coefficients(a)["Cm"]
    assert increment == pytest.approx(moved.Cm - base.Cm, rel=1e-9)
    body = tl.derivatives(ac, flat, "vlm", controls=()).body
    assert (db.coefficients(a, q=0.01)["Cm"] - db.coefficients(a)["Cm"]) / 0.01 == \
        pytest.approx(body["Cm_q"], rel=1e-9)
    again = tl.AeroDatabase.load(db.save(tmp_path / "wing.json"))
    assert again.coefficients(a + 0.001, b, 0.01, 0.02, 0.03, db.mach + 0.01,
                              {"elevon": d, "aileron": 0.01}) == \
        db.coefficients(a + 0.001, b, 0.01, 0.02, 0.03, db.mach + 0.01,
                        {"elevon": d, "aileron": 0.01})
    assert again.pitch_controls == {"elevon": 1.0}


def test_the_database_refuses_what_it_does_not_hold(wing_at_trim):
    ac, trim, _, db = wing_at_trim
    with pytest.raises(tl.OutsideDatabase, match="alpha 30 deg is outside"):
        db.coefficients(math.radians(30.0))
    with pytest.raises(tl.OutsideDatabase, match="deflection of aileron 10 deg"):
        db.coefficients(db.alpha[0], deflections={"aileron": math.radians(10.0)})
    with pytest.raises(tl.InputError, match="deflections.*flap"):
        db.coefficients(db.alpha[0], deflections={"flap": 0.0})
    with pytest.raises(tl.InputError, match="alpha.*increasing"):
        tl.database(ac, trim.condition, alpha=[0.1, 0.0])
    with pytest.raises(tl.InputError, match="controls\\['elevon'\\].*limits"):
        tl.database(ac, trim.condition, controls={"elevon": [math.radians(100.0)]})


def _worst(nonlinear, linear, states) -> dict:
    """{state: the largest difference over the response / the linear response's largest}."""
    return {s: float(np.abs(nonlinear.states[s] - linear.states[s]).max()
                     / np.abs(linear.states[s]).max()) for s in states}


LONGITUDINAL, LATERAL = ("u", "w", "q", "theta"), ("v", "p", "r", "phi")


@pytest.mark.parametrize("control, amplitude_deg, width, duration, states", [
    ("elevon", 0.1, 1.0, 20.0, LONGITUDINAL), ("aileron", 0.2, 0.5, 10.0, LATERAL)])
def test_a_small_doublet_flies_as_the_linear_model(wing_at_trim, control, amplitude_deg,
                                                   width, duration, states):
    # issue 19: within 2 % of each state's largest excursion (measured: elevon 0.1 deg,
    # width 1 s: u 1.6 %, w 0.40 %, q 0.27 %, theta 0.85 %; aileron 0.2 deg: v 0.22 %,
    # p 0.11 %, r 0.15 %, phi 0.06 %); the symmetric elevon leaves the lateral axis at rest
    # (a roll disturbs the longitudinal one to second order: 1.2e-3 m/s here)
    _, trim, lin, db = wing_at_trim
    args = ("doublet", control, math.radians(amplitude_deg), width, duration)
    nonlinear = tl.nonlinear_response(db, lin.mass, trim.condition, *args)
    linear = tl.linear_response(lin, *args)
    assert max(_worst(nonlinear, linear, states).values()) < 0.02
    if control == "elevon":
        assert max(np.abs(nonlinear.states[s]).max() for s in LATERAL) < 1e-9
    assert nonlinear.time == pytest.approx(linear.time)


@pytest.mark.parametrize("initial, duration, states", [
    ({"w": 0.05, "q": 0.02}, 10.0, LONGITUDINAL), ({"theta": 0.005, "u": 0.2}, 20.0, LONGITUDINAL),
    ({"p": 0.02, "phi": 0.01, "v": 0.05, "r": 0.01}, 10.0, LATERAL)])
def test_a_small_initial_disturbance_dies_out_as_in_the_linear_model(wing_at_trim, initial,
                                                                      duration, states):
    # perturbations of the stability-axis states (measured: within 0.93 % for the phugoid's
    # start, 0.53 % for the short period's, 0.02 % laterally)
    _, trim, lin, db = wing_at_trim
    nonlinear = tl.nonlinear_response(db, lin.mass, trim.condition, "initial", initial=initial,
                                      duration=duration)
    linear = tl.linear_response(lin, "initial", initial=initial, duration=duration)
    assert max(_worst(nonlinear, linear, states).values()) < 0.015
    for state, value in initial.items():
        assert nonlinear.states[state][0] == pytest.approx(value, rel=1e-9)


def test_the_difference_is_the_nonlinearity(wing_at_trim):
    # halving the elevon doublet shrinks the worst relative difference (what is left of it at
    # zero amplitude is the tables' resolution: 1 deg cells; measured 1.6 % -> 1.0 %)
    _, trim, lin, db = wing_at_trim
    worst = []
    for amplitude in (0.2, 0.1):
        args = ("doublet", "elevon", math.radians(amplitude), 1.0, 20.0)
        worst.append(max(_worst(tl.nonlinear_response(db, lin.mass, trim.condition, *args),
                                tl.linear_response(lin, *args), LONGITUDINAL).values()))
    assert worst[1] < 0.7 * worst[0]


def test_a_simulation_refuses_bad_input(wing_at_trim):
    _, trim, lin, db = wing_at_trim
    with pytest.raises(tl.InputError, match="kind.*nonlinear"):
        tl.nonlinear_response(db, lin.mass, trim.condition, "impulse", "elevon")
    with pytest.raises(tl.InputError, match="control.*elevon, aileron"):
        tl.nonlinear_response(db, lin.mass, trim.condition, "doublet", "rudder")
    with pytest.raises(tl.InputError, match="mass.cg"):
        moved = lin.mass.model_copy(update={"cg": (0.2, 0.0, 0.0)})
        tl.nonlinear_response(db, moved, trim.condition, "doublet", "elevon")
    with pytest.raises(tl.OutsideDatabase, match="at t = 0 s: deflection of elevon"):
        tl.nonlinear_response(db, lin.mass, trim.condition, "doublet", "elevon",
                              math.radians(5.0), 1.0, 20.0)      # beyond the tables


@pytest.fixture(scope="module")
def ice101_cracked():
    """(trim, linear model, LQR design, database) of the ICE 101 (moments about its c.g.) at M
    0.3 in the SARL tunnel's air with its split drag rudders cracked 8 deg and its tips 5
    deg open, so that these one-sided yaw effectors move both ways, trimmed by its elevons, by
    the lattice; the database's cells 0.25 deg beside the base deflections."""
    ac = tl.ice101().about_cg()
    crack = {"ssd_left": math.radians(8.0), "ssd_right": math.radians(8.0),
             "amt_left": math.radians(5.0), "amt_right": math.radians(5.0)}
    fc = tl.FlightCondition(mach=0.3, alpha=math.radians(8.0), density=1.10557,
                            temperature=287.371, deflections=crack)
    pitch = {"elevon_left": 1.0, "elevon_right": 1.0}
    trim = tl.trim(ac, fc, pitch=pitch)
    der = tl.derivatives(ac, trim.condition, "vlm")
    lin = tl.linearize(der, ac.mass, trim.condition)
    sas = tl.design_sas(lin, tl.effectors(der, ac, trim.condition.deflections), "lqr")
    offsets = np.radians([-3.0, -1.0, -0.25, 0.25, 1.0, 3.0])
    controls = {n: np.clip(trim.condition.deflections.get(n, 0.0) + offsets,
                           *ac.control_limits(n)) for n in ac.control_names}
    a0 = trim.condition.alpha
    db = tl.database(ac, trim.condition, "vlm", alpha=a0 + np.radians(np.arange(-3.5, 3.6)),
                     beta=np.radians(np.arange(-2.5, 2.6)), controls=controls, pitch=pitch)
    return trim, lin, sas, db


def test_the_augmented_ice101_flies_as_its_closed_loop_linear_model(ice101_cracked):
    # the LQR design closes the split short period and the Dutch roll; a 0.1 deg left-elevon
    # doublet (both axes excited) of the nonlinear closed loop within 2 % of each state's
    # largest excursion in the linear closed loop (measured: u 1.6 %, v 0.43 %, r 0.27 %,
    # phi 0.17 %, the others below 0.1 %), no actuator at a limit
    trim, lin, sas, db = ice101_cracked
    assert all(m.eigenvalue.real < 0 for m in sas.closed_modes if m.name != "heading")
    args = ("doublet", "elevon_left", math.radians(0.1), 0.5, 5.0)
    nonlinear = tl.nonlinear_response(db, lin.mass, trim.condition, *args, sas=sas)
    linear = tl.linear_response(lin, *args, sas=sas)
    assert nonlinear.closed_loop and not nonlinear.notes
    assert max(_worst(nonlinear, linear, LONGITUDINAL + LATERAL).values()) < 0.02


YAW_EFFECTORS = ("ssd_left", "ssd_right", "amt_left", "amt_right")


def test_an_actuator_at_its_limit_is_held_there(ice101_cracked):
    # the same design with the yaw effectors' lower limits at their base deflections (as shut
    # split drag rudders and tips at 0 deg are): the allocation's commands below them are held
    # there, the notes say so, and the closed loop is no longer the linear one (measured: phi
    # 17 % off where both are held, 0.16 % where only the rudders are)
    trim, lin, sas, db = ice101_cracked
    limits = {**db.limits, **{n: (db.base_deflections[n], db.limits[n][1])
                              for n in YAW_EFFECTORS}}
    held = dataclasses.replace(db, limits=limits)
    args = ("doublet", "elevon_left", math.radians(0.1), 0.5, 5.0)
    response = tl.nonlinear_response(held, lin.mass, trim.condition, *args, sas=sas)
    assert {note.split(" held")[0] for note in response.notes} == set(YAW_EFFECTORS)
    linear = tl.linear_response(lin, *args, sas=sas)
    assert max(_worst(response, linear, LATERAL).values()) > 0.05


def test_jsbsim_trims_and_flies_the_exported_wing_as_the_linear_model(wing_at_trim, tmp_path):
    # issue 19 point 5: JSBSim 1.3 (the jsbsim package) loads the exported model, trims it
    # itself (alpha 0.0067 deg from tailless's trim), and flies elevon and aileron doublets
    # within 5 % of each state's largest excursion in tailless's linear model (measured: u
    # 2.2 %, w 1.1 %, q 1.3 %, theta 0.84 %; v 1.2 %, p 0.83 %, r 1.5 %, phi 0.26 %; against
    # tailless's nonlinear flight on the same tables 0.24-1.5 %), with a product of inertia
    # whose sign changes the linear yaw-rate response by 117 % (Ixz +-0.03 kg m^2)
    pytest.importorskip("jsbsim")
    from tailless.flight_control.jsbsim_export import export_jsbsim
    from tailless.flight_control.jsbsim_flight import jsbsim_response
    _, trim, lin, db = wing_at_trim
    mass = lin.mass.model_copy(update={"Ixz": 0.03})
    lin = tl.linearize(lin.derivatives, mass, trim.condition)
    path = export_jsbsim(db, mass, trim.condition, tmp_path, "wing")
    assert path == tmp_path / "aircraft" / "wing" / "wing.xml"
    for control, amplitude, width, duration, states in (
            ("elevon", 0.1, 1.0, 20.0, LONGITUDINAL), ("aileron", 0.2, 0.5, 10.0, LATERAL)):
        args = ("doublet", control, math.radians(amplitude), width, duration)
        flown = jsbsim_response(tmp_path, "wing", *args)
        trimmed = float(flown.notes[0].split("alpha ")[1].split(" deg")[0])
        assert trimmed == pytest.approx(math.degrees(trim.condition.alpha), abs=0.01)
        assert max(_worst(flown, tl.linear_response(lin, *args), states).values()) < 0.05


def test_the_jsbsim_command_exports_a_model_at_the_trim(tmp_path):
    # `tailless jsbsim` on the user's AVL files: trims, tabulates (11 x 5 alpha-beta points
    # and both controls by default), writes the JSBSim root and the database, and the
    # model's reset00 is the trimmed flight that JSBSim trims again to within 0.01 deg
    from typer.testing import CliRunner

    from tailless.cli import app
    from tailless.flight_control.jsbsim_flight import jsbsim_response
    (tmp_path / "wing.avl").write_text(WING_AVL)
    (tmp_path / "wing.mass").write_text(WING_MASS)
    out = tmp_path / "jsbsim"
    result = CliRunner().invoke(app, ["jsbsim", "--aircraft", str(tmp_path / "wing.avl"),
                                      "--speed", "18", "--altitude", "0", "--out", str(out),
                                      "--name", "wing"])
    assert result.exit_code == 0, result.output
    assert "trimmed at alpha +3.741 deg, 11 x 5 alpha-beta points, 2 controls" in result.output
    db = tl.AeroDatabase.load(out / "wing-database.json")
    assert set(db.controls) == {"elevon", "aileron"} and db.pitch_controls == {"elevon": 1.0}
    pytest.importorskip("jsbsim")
    flown = jsbsim_response(out, "wing", "step", "elevon", math.radians(0.1), 1.0, 1.0, 2)
    assert float(flown.notes[0].split("alpha ")[1].split(" deg")[0]) == pytest.approx(3.741,
                                                                                      abs=0.01)
    bad = CliRunner().invoke(app, ["jsbsim", "--aircraft", str(tmp_path / "wing.avl"),
                                   "--speed", "18", "--alpha", "6:10:1", "--out", str(out)])
    assert bad.exit_code != 0 and "outside the grid" in bad.output


def test_controls_moved_together_are_one_input(ice101_cracked):
    # {name: gain}: the elevons together (pitch) and apart (roll), linear and nonlinear; the
    # linear response to the pair is the sum of the two (superposition), and the nonlinear
    # one follows it (the symmetric pair leaves the lateral axis at rest)
    trim, lin, _, db = ice101_cracked
    args = (math.radians(0.1), 0.5, 5.0)
    pitch = {"elevon_left": 1.0, "elevon_right": 1.0}
    pair = tl.linear_response(lin, "doublet", pitch, *args)
    left, right = (tl.linear_response(lin, "doublet", n, *args) for n in pitch)
    for s in LONGITUDINAL:
        assert pair.states[s] == pytest.approx(left.states[s] + right.states[s], abs=1e-12)
    nonlinear = tl.nonlinear_response(db, lin.mass, trim.condition, "doublet", pitch, *args)
    assert max(_worst(nonlinear, pair, LONGITUDINAL).values()) < 0.02
    assert max(np.abs(nonlinear.states[s]).max() for s in LATERAL) < 1e-6
    roll = {"elevon_left": -1.0, "elevon_right": 1.0}
    nonlinear = tl.nonlinear_response(db, lin.mass, trim.condition, "doublet", roll, *args)
    assert max(_worst(nonlinear, tl.linear_response(lin, "doublet", roll, *args),
                      LATERAL).values()) < 0.02
    with pytest.raises(tl.InputError, match="control.*rudder"):
        tl.linear_response(lin, "doublet", {"rudder": 1.0})


def test_root_loci_against_speed_and_cg_are_trimmed_at_every_point(tmp_path):
    # each point its own trim: the short period's frequency grows as the speed (omega / V
    # 1.926-1.976 rad/m from 12 to 30 m/s: within 3 % of its mean), the phugoid's follows
    # Lanchester's sqrt(2) g / V (omega V 13.13-13.19 m/s^2, 5 % below 13.87), and moving
    # the c.g. aft lowers the short period's frequency until, behind the neutral point (0.27
    # m, static margin 0.33 c at 0.17 m), a root diverges
    from tailless.dynamics.loci import root_locus_of
    (tmp_path / "wing.avl").write_text(WING_AVL)
    (tmp_path / "wing.mass").write_text(WING_MASS)
    ac = tl.load_aircraft(tmp_path / "wing.avl", mass=tmp_path / "wing.mass")
    fc = tl.FlightCondition(speed=18.0, alpha=math.radians(4.0), density=1.225,
                            temperature=288.15)
    speeds = root_locus_of(ac, fc, "speed", [12.0, 18.0, 30.0])
    ratio = [p.modes.by_name("short period").natural_frequency / p.value for p in speeds]
    assert max(ratio) / min(ratio) < 1.03
    assert [math.degrees(p.alpha) for p in speeds] == sorted(
        (math.degrees(p.alpha) for p in speeds), reverse=True)
    for p in speeds:
        lanchester = math.sqrt(2.0) * G0 / p.value
        assert p.modes.by_name("phugoid").natural_frequency == pytest.approx(lanchester,
                                                                             rel=0.07)
    aft = root_locus_of(ac, fc, "cg_x", [0.12, 0.17, 0.21, 0.30])
    frequencies = [p.modes.by_name("short period").natural_frequency for p in aft[:3]]
    assert frequencies == sorted(frequencies, reverse=True)
    behind = aft[3]
    assert behind.modes is not None and max(m.eigenvalue.real for m in behind.modes
                                            if m.motion == "longitudinal") > 0
    with pytest.raises(tl.InputError, match="variable"):
        root_locus_of(ac, fc, "mass", [1.0])


def test_the_loci_command_prints_plots_and_refuses(tmp_path):
    from typer.testing import CliRunner

    from tailless.cli import app
    (tmp_path / "wing.avl").write_text(WING_AVL)
    (tmp_path / "wing.mass").write_text(WING_MASS)
    base = ["loci", "--aircraft", str(tmp_path / "wing.avl"), "--speed", "18", "--altitude",
            "0"]
    result = CliRunner().invoke(app, base + ["--vary", "speed", "--values", "12:30:9",
                                             "--plot", str(tmp_path / "loci.png"), "--json"])
    assert result.exit_code == 0, result.output
    points = json.loads(result.stdout)
    assert [p["value"] for p in points] == [12.0, 21.0, 30.0]
    assert (tmp_path / "loci.png").stat().st_size > 1000
    bad = CliRunner().invoke(app, base + ["--vary", "cg_x", "--values", "0.3:0.1:0.1"])
    assert bad.exit_code != 0 and "START:STOP:STEP" in bad.output


def test_a_mass_file_of_another_name_is_given_with_mass(tmp_path):
    # issue 20 point 6: --mass FILE (the .mass beside the .avl need not share its stem); the
    # heavier wing trims at a higher alpha; a missing file is named
    from typer.testing import CliRunner

    from tailless.cli import app
    (tmp_path / "wing.avl").write_text(WING_AVL)
    (tmp_path / "heavy.mass").write_text(WING_MASS.replace("   2.0   0.17", "   2.5   0.17"))
    base = ["trim", "--aircraft", str(tmp_path / "wing.avl"), "--speed", "18", "--altitude",
            "0", "--json"]
    alone = CliRunner().invoke(app, base)
    assert alone.exit_code != 0 and "no mass properties" in alone.output
    heavy = CliRunner().invoke(app, base + ["--mass", str(tmp_path / "heavy.mass")])
    assert heavy.exit_code == 0, heavy.output
    assert json.loads(heavy.stdout)["alpha_deg"] > 3.741 + 0.5
    missing = CliRunner().invoke(app, base + ["--mass", str(tmp_path / "none.mass")])
    assert missing.exit_code != 0 and "none.mass" in missing.output


def test_a_stored_database_is_the_same_and_resumes(wing_at_trim, tmp_path):
    # issue 21 point 1: every solve of the plan a case of the results store; the same tables
    # as the in-memory build (within 1e-10), a second build all from the store, the CSV
    # tables the JSON's numbers
    import csv

    from tailless.study.aero_database import stored_database
    ac, trim, _, db = wing_at_trim
    grids = dict(alpha=db.alpha[:3], beta=db.beta[:2],
                 controls={"elevon": db.controls["elevon"][0][:3]})
    memory = tl.database(ac, trim.condition, "vlm", **grids)
    stored = stored_database(ac, trim.condition, tmp_path, "vlm", show_progress=False, **grids)
    assert stored.notes["reused"] == 0 and stored.notes["cases"] == 3 + 6 + 9
    a, b, d = grids["alpha"][1], grids["beta"][1], grids["controls"]["elevon"][0]
    got, want = (x.coefficients(a, b, 0.01, 0.02, 0.03, x.mach + 0.01, {"elevon": d})
                 for x in (stored, memory))
    assert got == pytest.approx(want, rel=1e-10, abs=1e-14)
    again = stored_database(ac, trim.condition, tmp_path, "vlm", show_progress=False, **grids)
    assert again.notes["reused"] == again.notes["cases"] == 18
    files = stored.to_csv(tmp_path / "csv")
    assert [f.name for f in files] == ["static.csv", "rates.csv", "control_elevon.csv"]
    with files[0].open() as f:
        rows = list(csv.DictReader(f))
    assert float(rows[1]["Cm"]) == pytest.approx(stored.static["Cm"][0, 1], rel=1e-12)
    assert float(rows[1]["beta_deg"]) == pytest.approx(math.degrees(grids["beta"][1]))


def test_the_database_tabulates_the_dynamic_derivatives_over_frequency(wing_at_trim, tmp_path):
    # issue 21 point 1: alpha-dot and beta-dot columns at each reduced frequency asked for,
    # each the derivative set's at that alpha and k (forced oscillation, the lattice's
    # frequency-domain solve), in memory, stored and as CSV
    from tailless.study.aero_database import stored_database
    ac, trim, _, db = wing_at_trim
    grids = dict(alpha=db.alpha[2:4], beta=db.beta[:1], controls={}, dynamic=(0.05, 0.2))
    memory = tl.database(ac, trim.condition, "vlm", **grids)
    one = tl.derivatives(ac, trim.condition.replace(alpha=float(grids["alpha"][1])), "vlm",
                         controls=(), dynamic=0.2).body
    assert memory.dynamic[0.2]["alphadot"]["Cm"][1] == pytest.approx(one["Cm_alphadot"],
                                                                      rel=1e-12)
    assert memory.dynamic[0.2]["betadot"]["Cn"][1] == pytest.approx(one["Cn_betadot"],
                                                                     rel=1e-12)
    assert memory.dynamic[0.05]["alphadot"]["CZ"][0] != memory.dynamic[0.2]["alphadot"]["CZ"][0]
    stored = stored_database(ac, trim.condition, tmp_path, "vlm", show_progress=False, **grids)
    assert stored.dynamic[0.2]["alphadot"]["Cm"] == pytest.approx(
        memory.dynamic[0.2]["alphadot"]["Cm"], rel=1e-10)
    assert tl.AeroDatabase.from_dict(stored.to_dict()).dynamic[0.05]["betadot"]["Cl"] == \
        pytest.approx(stored.dynamic[0.05]["betadot"]["Cl"], rel=1e-15)
    assert "dynamic.csv" in [f.name for f in stored.to_csv(tmp_path / "csv")]
    with pytest.raises(tl.InputError, match="dynamic"):
        tl.database(ac, trim.condition, "vlm", dynamic=(20.0,))


def test_the_database_linear_model_is_the_derivative_set_s(wing_at_trim):
    # the tables' own derivatives at the trim (mid-cell: secants over 1 deg) against the
    # derivative set there (measured within 8e-5), and the modes of the two linear models
    # (within 1e-4 but the phugoid, 1.4e-3: its damping, the drag's, interpolated)
    ac, trim, lin, db = wing_at_trim
    tabled = db.derivatives_at(trim.condition.alpha, 0.0, trim.deflections)
    exact = lin.derivatives
    for name in ("CL_alpha", "Cm_alpha", "CD_alpha", "CY_beta", "Cl_beta", "Cn_beta", "Cm_q",
                 "CL_q", "Cl_p", "Cn_p", "Cl_r", "Cn_r", "Cm_elevon", "Cl_aileron"):
        assert tabled[name] == pytest.approx(exact[name], rel=TABLED, abs=1e-6), name
    assert tabled.base["CL"] == pytest.approx(exact.base["CL"], rel=1e-4)   # 1.7e-5
    modes = tl.analyse(tabled, ac.mass, trim.condition).modes
    for mode in ("short period", "Dutch roll", "roll subsidence", "phugoid"):
        assert modes.by_name(mode).eigenvalue == pytest.approx(    # phugoid: 1.4e-3
            lin.modes().by_name(mode).eigenvalue, rel=2 * TABLED), mode
