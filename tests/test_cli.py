"""The `tailless solve` command."""

import csv
import json
import xml.etree.ElementTree as ET

import pytest
from typer.testing import CliRunner

import tailless as tl
from tailless.cli import app

runner = CliRunner()


def test_solve_json_and_surface(tmp_path):
    out = tmp_path / "cp.vtp"
    result = runner.invoke(app, ["solve", "--fidelity", "panel", "--alpha", "4", "--n-chord",
                                 "8", "--n-span", "8", "--out", str(out), "--json",
                                 "--deflect", "amt_right=20"])
    assert result.exit_code == 0, result.output
    report = json.loads(result.output)
    assert report["coefficients"]["CN"] > 0.1
    assert report["condition"]["alpha_deg"] == 4.0
    assert report["condition"]["deflections_deg"] == {"amt_right": 20.0}
    names = {a.get("Name") for a in ET.parse(out).getroot().iter("DataArray")}
    assert "Cp" in names


def test_solve_writes_the_span_loading(tmp_path):
    path = tmp_path / "loading.csv"
    result = runner.invoke(app, ["solve", "--alpha", "4", "--n-chord", "8", "--n-span", "12",
                                 "--loading", str(path), "--json"])
    assert result.exit_code == 0, result.output
    report = json.loads(result.output)
    rows = list(csv.reader(path.open()))
    assert rows[0][:2] == ["y [m]", "z [m]"] and len(rows) > 24     # header, a row per strip
    ys = [float(r[0]) for r in rows[1:]]
    assert min(ys) < 0 < max(ys)                                   # both halves
    # ICE 101 at 4 deg: the lattice's Kutta-Joukowski CL and its Trefftz-plane CL agree
    c = report["coefficients"]
    assert abs(c["CL_trefftz"] / c["CL"] - 1) < 0.01 and str(path) in report["written"]
    # a path that cannot be written: a message naming it, exit status 2, no traceback
    blocked = tmp_path / "a file" / "loading.csv"
    (tmp_path / "a file").write_text("")
    result = runner.invoke(app, ["solve", "--n-chord", "8", "--n-span", "12", "--loading",
                                 str(blocked)])
    assert result.exit_code == 2 and "a file" in result.output and "Traceback" not in result.output


def test_solve_table_and_errors():
    result = runner.invoke(app, ["solve", "--alpha", "2", "--panels", "400"])
    assert result.exit_code == 0 and "CL" in result.output and "vlm" in result.output
    result = runner.invoke(app, ["solve", "--mach", "1.5"])
    assert result.exit_code == 2 and "mach: got 1.5" in result.output
    result = runner.invoke(app, ["solve", "--alpha", "120"])
    assert result.exit_code == 2 and "alpha = 120 deg is outside" in result.output
    result = runner.invoke(app, ["solve", "--out", "x.vtp"])
    assert result.exit_code == 2 and "needs --fidelity panel" in result.output


def test_derivatives_and_modes_commands(tmp_path):
    result = runner.invoke(app, ["derivatives", "--alpha", "4", "--panels", "300", "--json"])
    assert result.exit_code == 0, result.output
    start = result.output.index("{")
    data = json.loads(result.output[start:])
    assert data["stability"]["Cm_q"] < 0 and data["method"] == "linear"
    result = runner.invoke(app, ["modes", "--alpha", "9.4", "--panels", "300"])
    assert result.exit_code == 0, result.output
    for word in ("short period", "Dutch roll", "spiral", "Cn_beta", "MIL-F-8785C"):
        assert word in result.output
    # --dynamic k: the alpha-dot terms by forced oscillation (the frequency-domain solve),
    # which the modes then use; a reduced frequency of 0 refused
    result = runner.invoke(app, ["derivatives", "--alpha", "4", "--panels", "300", "--json",
                                 "--dynamic", "0.3"])
    assert result.exit_code == 0, result.output
    dynamic = json.loads(result.output[result.output.index("{"):])
    assert dynamic["stability"]["Cm_alphadot"] < 0 and data["stability"]["Cm_alphadot"] == 0
    assert "C*_betadot" in data["missing"] and dynamic["missing"] == []
    result = runner.invoke(app, ["modes", "--alpha", "9.4", "--panels", "300", "--json",
                                 "--dynamic", "0.3"])
    assert result.exit_code == 0, result.output
    result = runner.invoke(app, ["derivatives", "--fidelity", "panel", "--panels", "300",
                                 "--dynamic", "0.3", "--json"])      # the panel method's solve
    assert result.exit_code == 0, result.output
    assert json.loads(result.output[result.output.index("{"):])["missing"] == []
    result = runner.invoke(app, ["derivatives", "--panels", "300", "--dynamic", "0"])
    assert result.exit_code == 2 and "dynamic" in result.output
    # a bad category is refused before anything is computed (the study's after a minute)
    for command in (["modes", "--panels", "300"], ["study", "--out", str(tmp_path / "s")]):
        result = runner.invoke(app, command + ["--category", "Z"])
        assert result.exit_code == 2 and "'--category': got 'Z'" in result.output
    assert not (tmp_path / "s").exists()


def test_trim_and_modes_at_the_trim(tmp_path):
    # 'tailless trim' gives what tl.trim gives (the ICE 101's elevons, M 0.3, sea level), and
    # 'modes --trim' works at that state; modes out of trim are warned of (CL against the
    # weight's), an aircraft without mass is refused before anything is computed
    ice = tl.ice101()
    cond = tl.FlightCondition(mach=0.3, altitude=0.0)
    expected = tl.trim(ice, cond, pitch={"elevon_left": 1, "elevon_right": 1}, panels=300)
    result = runner.invoke(app, ["trim", "--panels", "300", "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.output[result.output.index("{"):])
    assert data["feasible"] and data["alpha_deg"] == pytest.approx(tl.to_deg(expected.alpha),
                                                                   abs=1e-9)
    assert data["deflections_deg"]["elevon_left"] == pytest.approx(
        tl.to_deg(expected.deflections["elevon_left"]), abs=1e-9)
    result = runner.invoke(app, ["modes", "--trim", "--panels", "300"])
    assert result.exit_code == 0, result.output
    assert "trimmed: alpha" in result.output and "short period" in result.output
    assert "warning: linear model" not in result.output
    result = runner.invoke(app, ["modes", "--alpha", "2", "--panels", "300"])
    assert "warning: linear model: CL 0.0" in result.output
    slow = runner.invoke(app, ["trim", "--mach", "0.1", "--panels", "300"])
    assert slow.exit_code == 1 and "no trim at V" in slow.output
    bare = tmp_path / "bare.yaml"
    tl.save_aircraft(ice.model_copy(update={"mass": None}), bare)
    refused = runner.invoke(app, ["trim", "--aircraft", str(bare)])
    assert refused.exit_code == 2 and "no mass properties" in refused.output
    result = runner.invoke(app, ["trim", "--pitch", "elevon_left=one", "--panels", "300"])
    assert result.exit_code == 2 and "expected NAME=GAIN" in result.output


def test_trailing_legs_toggle():
    # AVL's T option: without the legs' forces the lattice's Cl_beta is the bound vortices'
    args = ["derivatives", "--alpha", "4", "--panels", "300", "--json"]
    outputs = (runner.invoke(app, args + flag).output for flag in ([], ["--no-trailing-legs"]))
    with_legs, without = (json.loads(out[out.index("{"):]) for out in outputs)
    expected = tl.derivatives(tl.ice101(), tl.FlightCondition(mach=0.3, alpha=tl.deg(4),
                                                              altitude=0.0),
                              "vlm", panels=300, trailing_legs=False)
    assert without["stability"]["Cl_beta"] == pytest.approx(expected["Cl_beta"], rel=1e-9)
    assert with_legs["stability"]["Cl_beta"] < without["stability"]["Cl_beta"] < 0
    result = runner.invoke(app, ["solve", "--fidelity", "panel", "--no-trailing-legs"])
    assert result.exit_code == 2 and "trailing_legs: got False" in result.output


def test_sweep_command(tmp_path):
    out = tmp_path / "sweep.csv"
    result = runner.invoke(app, ["sweep", "--alpha", "0:8:4", "--panels", "300", "--csv",
                                 str(out), "--json"])
    assert result.exit_code == 0, result.output
    rows = json.loads(result.output)
    assert [r["alpha_deg"] for r in rows] == [0.0, 4.0, 8.0]
    assert rows[0]["CL"] == 0.0 or abs(rows[0]["CL"]) < 1e-12
    assert rows[2]["CL"] > rows[1]["CL"] > 0 and out.read_text().startswith("alpha_deg,CL")
    result = runner.invoke(app, ["sweep", "--alpha", "5:1:1"])
    assert result.exit_code == 2 and "START:STOP:STEP" in result.output
    # a panel sweep on a mesh too coarse (444 panels) carries the lift-gap warning per alpha
    result = runner.invoke(app, ["sweep", "--fidelity", "panel", "--alpha", "4:8:4", "--panels",
                                 "444", "--json"])
    assert result.exit_code == 0, result.output
    assert all(r["warnings"][0]["code"] == "lift_gap" and
               "Trefftz-plane CL" in r["warnings"][0]["message"] for r in json.loads(result.output))


def test_help_shows_units():
    result = runner.invoke(app, ["solve", "--help"])
    assert result.exit_code == 0 and "[deg]" in result.output and "[m/s]" in result.output


def test_convert_to_avl(tmp_path):
    target = tmp_path / "ice101.avl"
    result = runner.invoke(app, ["convert", "ice101", str(target)])
    assert result.exit_code == 0, result.output
    assert "warning: AVL export: spoiler 'ssd_right' has no AVL counterpart" in result.output
    assert f"wrote {tmp_path / 'ice101.mass'} (the mass properties)" in result.output
    back = tl.load_aircraft(target)
    assert {c.name for c in back.controls} == {"elevon_left", "elevon_right", "amt_left",
                                               "amt_right", "dlef_left", "dlef_right"}
    assert back.mass.mass == pytest.approx(tl.ice101().mass.mass, rel=1e-8)


def test_fidelities_and_solver_options_come_from_the_registry():
    result = runner.invoke(app, ["fidelities"])
    assert result.exit_code == 0, result.output
    assert result.output.startswith("vlm: vortex-lattice method") and "\npanel: " in result.output
    assert "wake_length    default 50.0" in result.output
    # every solving command takes every fidelity's options; the chosen one refuses another's
    result = runner.invoke(app, ["solve", "--fidelity", "panel", "--n-chord", "6", "--n-span",
                                 "6", "--vortex-lift"])
    assert result.exit_code == 2
    assert "vortex_lift: got True; expected an option of fidelity 'panel'" in result.output
    result = runner.invoke(app, ["derivatives", "--fidelity", "les"])
    assert result.exit_code == 2 and "vlm" in result.output and "rans" in result.output
    result = runner.invoke(app, ["solve", "--fidelity", "euler", "--mesh-level", "huge"])
    assert result.exit_code == 2 and "'huge' is not one of 'coarse', 'medium'" in result.output
    result = runner.invoke(app, ["trim", "--n-chord", "6", "--n-span", "6", "--wake", "x",
                                 "--fidelity", "panel", "--dcd0", "0.01", "--json"])
    assert result.exit_code == 0, result.output
    assert json.loads(result.output)["feasible"]


def test_march_command(tmp_path):
    # tailless march: the rings marched in a forced pitch (k 1: 50.3 steps a period), the
    # coefficients at every step as CSV, the first harmonics over the last period, the run's
    # folder (its state and ParaView series), and a rerun read from it; another fidelity's
    # option refused by name
    args = ["march", "--motion", "pitch", "--amplitude", "0.5", "--k", "1", "--steps", "110",
            "--panels", "200", "--alpha", "4", "--out", str(tmp_path / "run"),
            "--csv", str(tmp_path / "run.csv"), "--json"]
    result = runner.invoke(app, args)
    assert result.exit_code == 0, result.output
    report = json.loads(result.output[result.output.index("{"):])
    assert report["settings"]["resumed_at"] == 0 and report["settings"]["panels"] == 228
    harmonic = report["first harmonic"]["Cm"]
    assert harmonic["amplitude"] > 0 and harmonic["change"] < 0.05
    lines = (tmp_path / "run.csv").read_text().splitlines()
    assert lines[0].startswith("time_s,CL,") and len(lines) == 111
    assert (tmp_path / "run" / "run.pvd").exists()
    rerun = runner.invoke(app, args).output
    again = json.loads(rerun[rerun.index("{"):])
    assert again["settings"]["resumed_at"] == 110 and again["last"] == report["last"]
    result = runner.invoke(app, ["march", "--steps", "5", "--wake", "x"])
    assert result.exit_code == 2 and "wake: options of another fidelity" in result.output


def test_march_command_of_the_panel_method():
    # tailless march --fidelity panel: the panel method's impulsive start with its free wake
    # (the steady solve's CL after the start's added-mass impulse is checked in
    # tests/validation); a lattice-only wake refused by name
    args = ["march", "--fidelity", "panel", "--wake-model", "free", "--steps", "12",
            "--panels", "300", "--alpha", "4", "--json"]
    result = runner.invoke(app, args)
    assert result.exit_code == 0, result.output
    report = json.loads(result.output[result.output.index("{"):])
    assert report["settings"]["wake"] == "free" and report["settings"]["panels"] > 250
    assert 0 < report["last"]["CL"] < 1
    result = runner.invoke(app, ["march", "--fidelity", "panel", "--wake-model", "x",
                                 "--steps", "5"])
    assert result.exit_code == 2 and "'x' for --fidelity panel" in result.output


def test_json_outputs_are_strict_json():
    # a divergent mode's time to half and similar non-finite numbers print as null, not as
    # 'Infinity' (which JSON parsers refuse)
    import json as strict
    result = CliRunner().invoke(app, ["modes", "--alpha", "1.63", "--json"])
    assert result.exit_code == 0, result.output
    text = result.stdout[result.stdout.index("{"):]     # (the warnings go to stderr)
    assert "Infinity" not in text and "NaN" not in text
    data = strict.loads(text, parse_constant=lambda name: pytest.fail(name))
    assert any(m["period [s]"] is None for m in data["modes"])     # a real root's period


def test_version():
    from tailless import __version__
    result = CliRunner().invoke(app, ["--version"])
    assert result.exit_code == 0 and result.output.strip() == f"tailless {__version__}"


def test_derivatives_and_modes_write_csv(tmp_path):
    # issue 20 point 5: CSV from `derivatives` (one row a derivative: axes, name, value) and
    # `modes` (one row a mode), the same numbers as their JSON
    import csv
    result = runner.invoke(app, ["derivatives", "--alpha", "3.76", "--csv",
                                 str(tmp_path / "d.csv"), "--json"])
    assert result.exit_code == 0, result.output
    rows = list(csv.DictReader((tmp_path / "d.csv").open()))
    data = json.loads(result.stdout)
    got = {(r["axes"], r["derivative"]): float(r["value"]) for r in rows}
    assert got["stability", "Cm_alpha"] == pytest.approx(data["stability"]["Cm_alpha"], rel=1e-12)
    assert got["body", "CN_alpha"] == pytest.approx(data["body"]["CN_alpha"], rel=1e-12)
    assert got["base", "CL"] == pytest.approx(data["base"]["CL"], rel=1e-12)
    result = runner.invoke(app, ["modes", "--trim", "--csv", str(tmp_path / "m.csv")])
    assert result.exit_code == 0, result.output
    modes = list(csv.DictReader((tmp_path / "m.csv").open()))
    assert {m["mode"] for m in modes} >= {"short period", "phugoid", "Dutch roll"}
    assert all(m["eigenvalue"].endswith("j") for m in modes)


def test_derivatives_and_sweep_take_every_condition_option():
    # issue 20 point 6: --speed, --deflect and the rates on `derivatives` and `sweep` as on
    # `solve`: the same base coefficients as `solve` at that condition
    options = ["--speed", "100", "--alpha", "4", "--deflect", "elevon_left=2", "--json"]
    der = json.loads(runner.invoke(app, ["derivatives", *options, "--q", "3"]).stdout)
    solved = json.loads(runner.invoke(app, ["solve", *options, "--q", "3"]).stdout)
    assert der["base"]["CL"] == pytest.approx(solved["coefficients"]["CL"], rel=1e-9)
    assert der["notes"]["mach"] == pytest.approx(100 / 340.294, rel=1e-4)   # ISA sea level
    rows = json.loads(runner.invoke(app, ["sweep", "--alpha", "4:4:1", *options[:2],
                                          *options[4:]]).stdout)
    assert rows[0]["CL"] == pytest.approx(
        json.loads(runner.invoke(app, ["solve", *options]).stdout)["coefficients"]["CL"],
        rel=1e-9)


def test_sweeps_over_beta_mach_speed_and_a_control():
    # issue 20 point 5: the one option given as START:STOP:STEP is swept (alpha by default),
    # each value the same as `solve` there; two ranges are refused
    def sweep(*args):
        result = runner.invoke(app, ["sweep", *args, "--json"])
        assert result.exit_code == 0, result.output
        return json.loads(result.stdout)

    def solved(*args):
        return json.loads(runner.invoke(app, ["solve", *args, "--json"]).stdout)["coefficients"]

    assert [r["alpha_deg"] for r in sweep()] == list(range(-4, 31, 2))
    rows = sweep("--alpha", "4", "--beta", "-4:4:4")
    assert [r["beta_deg"] for r in rows] == [-4.0, 0.0, 4.0]
    assert rows[0]["Cl"] == pytest.approx(solved("--alpha", "4", "--beta", "-4")["Cl"],
                                          rel=1e-9)
    rows = sweep("--alpha", "4", "--deflect", "elevon_left=-5:5:5", "--deflect", "amt_right=10")
    assert rows[2]["Cm"] == pytest.approx(solved("--alpha", "4", "--deflect", "elevon_left=5",
                                                 "--deflect", "amt_right=10")["Cm"], rel=1e-9)
    rows = sweep("--alpha", "3", "--speed", "60:120:30")
    assert [r["speed_m_s"] for r in rows] == [60.0, 90.0, 120.0]
    assert rows[1]["CL"] == pytest.approx(solved("--alpha", "3", "--speed", "90")["CL"],
                                          rel=1e-9)
    assert sweep("--alpha", "3", "--mach", "0.2:0.4:0.1")[2]["CL"] == pytest.approx(
        solved("--alpha", "3", "--mach", "0.4")["CL"], rel=1e-9)
    both = runner.invoke(app, ["sweep", "--mach", "0.2:0.4:0.1", "--beta", "1:2:1"])
    assert both.exit_code != 0 and "give one variable as START:STOP:STEP" in both.output


def test_batch_solves_the_cases_of_a_file(tmp_path):
    # issue 20 point 5: a CSV of cases (any condition column, deflect:NAME for a control, empty
    # cells the defaults), each the same as `solve` at it; a bad cell is named by line
    cases = tmp_path / "cases.csv"
    cases.write_text("alpha,beta,speed,deflect:elevon_left\n2,0,100,\n4,2,100,5\n6,,80,-5\n")
    result = runner.invoke(app, ["batch", str(cases), "--out", str(tmp_path / "out.csv"),
                                 "--json"])
    assert result.exit_code == 0, result.output
    rows = json.loads(result.stdout)
    assert rows[2]["beta"] is None and rows[1]["deflect:elevon_left"] == 5.0
    one = json.loads(runner.invoke(app, ["solve", "--alpha", "4", "--beta", "2", "--speed",
                                         "100", "--deflect", "elevon_left=5",
                                         "--json"]).stdout)["coefficients"]
    assert rows[1]["Cm"] == pytest.approx(one["Cm"], rel=1e-9)
    assert (tmp_path / "out.csv").read_text().splitlines()[0].endswith(",CL,CD,CY,CN,CA,Cm,Cl,Cn")
    cases.write_text("alpha,beta\n2,0\nx,1\n")
    bad = runner.invoke(app, ["batch", str(cases)])
    assert bad.exit_code != 0 and "line 3, column alpha: got 'x'" in bad.output
    cases.write_text("alpha,gamma\n2,0\n")
    bad = runner.invoke(app, ["batch", str(cases)])
    assert bad.exit_code != 0 and "unknown column 'gamma'" in bad.output


def test_modes_say_what_differs_from_avl_and_give_avls_modelling():
    # issue 20 point 1: without --avl-compatible the JSON lists the modelling choices that
    # differ from AVL and the modes AVL's choices give; with it, those are the modes
    plain = json.loads(runner.invoke(app, ["modes", "--trim", "--json"]).stdout)
    assert not plain["avl_compatible"] and len(plain["differences_from_avl"]) == 3
    avl = json.loads(runner.invoke(app, ["modes", "--trim", "--avl-compatible",
                                         "--json"]).stdout)
    assert avl["avl_compatible"] and "differences_from_avl" not in avl
    assert [m["eigenvalue"] for m in avl["modes"]] == \
        [m["eigenvalue"] for m in plain["avl_compatible_modes"]]
    assert [m["eigenvalue"] for m in avl["modes"]] != [m["eigenvalue"] for m in plain["modes"]]
    bad = runner.invoke(app, ["modes", "--avl-compatible", "--fidelity", "panel"])
    assert bad.exit_code != 0 and "--fidelity vlm" in bad.output


def test_the_database_command_writes_its_tables_and_resumes(tmp_path):
    out = tmp_path / "db"
    args = ["database", "--alpha", "0:4:2", "--beta", "0:0:1", "--out", str(out)]
    first = runner.invoke(app, args)
    assert first.exit_code == 0, first.output
    assert "(0 from the store)" in first.output
    second = runner.invoke(app, args)
    assert second.exit_code == 0 and "from the store)" in second.output
    cases = int(second.output.split(" cases (")[0].rsplit(" ", 1)[1])
    assert f"({cases} from the store)" in second.output
    db = tl.AeroDatabase.load(out / "database.json")
    assert len(db.controls) == 8 and (out / "control_amt_right.csv").exists()


def test_the_modes_json_has_numbers_and_named_matrices():
    # issue 20 point 5: complex numbers as real and imaginary numbers beside the text, every
    # matrix with its states and inputs, the levels in the one wording
    data = json.loads(runner.invoke(app, ["modes", "--trim", "--json"]).stdout)
    mode = data["modes"][0]
    assert isinstance(mode["eigenvalue_real"], float) and isinstance(mode["eigenvalue_imag"],
                                                                     float)
    assert mode["eigenvalue"].startswith(f"{mode['eigenvalue_real']:+.5f}")
    lon, lat = data["longitudinal"], data["lateral"]
    assert lon["states"] == ["u", "w", "q", "theta"]
    assert lat["states"] == ["v", "p", "r", "phi", "psi"]
    assert len(lon["B"]) == 4 and len(lon["B"][0]) == len(lon["inputs"]) == 8
    assert len(lat["A"]) == 5 and len(lat["A"][0]) == 5 and lat["inputs"] == lon["inputs"]
    assert all(v["level_text"].startswith(("Level", "worse", "-"))
               for v in data["handling_qualities"])
