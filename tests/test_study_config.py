"""Study files (study/config.py, issue 20 point 4): a user's flying wing with its own air,
conditions, mass cases and trims through ``tailless study --config``; the paper's study as
the shipped file; bad study files refused with the field and the value."""

from __future__ import annotations

import json
import math

import pytest
from typer.testing import CliRunner

import tailless as tl
from tailless.cli import app
from tailless.conditions import G0
from tailless.errors import SchemaError
from tailless.study.config import PAPER_STUDY_FILE, load_study, paper_study
from tests.test_simulation import WING_AVL, WING_MASS

runner = CliRunner()

WING_STUDY = """title: Flying wing, cruise and loaded
aircraft: wing.avl          # beside this file, with wing.mass
fidelity: vlm
air: {speed: 18.0, altitude: 0}
alpha_sweep_deg: "0:8:4"
conditions:
  cruise: {alpha_deg: 4, mass: balanced}   # weight = lift there
  high: {alpha_deg: 4, speed: 25, altitude: 2000}
mass_cases:
  payload: {scale: 1.2, mass: 2.6, cg: [0.15, 0, 0]}
trims:
  light: {}
  loaded: {mass: payload, speed: 20}
derivative_sweep_deg: [2, 6]
effectors: [aileron]
effector_deflection_deg: 10
levels: false
cross_check: false
vortex_lift: false
dynamic: null
"""


@pytest.fixture(scope="module")
def wing_study(tmp_path_factory):
    """(folder, study result): the wing's study file run by the command line, then by the
    API on the same folder (every case from the store)."""
    from tailless.study.run import run_study
    folder = tmp_path_factory.mktemp("wing-study")
    (folder / "wing.avl").write_text(WING_AVL)
    (folder / "wing.mass").write_text(WING_MASS)
    (folder / "wing-study.yaml").write_text(WING_STUDY)
    done = runner.invoke(app, ["study", "--config", str(folder / "wing-study.yaml"), "--out",
                               str(folder / "out"), "--quick"])
    assert done.exit_code == 0, done.output
    config = load_study(folder / "wing-study.yaml")
    result = run_study(tl.load_aircraft(config.aircraft), folder / "out", quick=True,
                       show_progress=False, config=config)
    assert result.reused == result.cases == 16
    return folder, result


def test_a_users_study_trims_each_mass_case_at_its_own_air(wing_study):
    _, result = wing_study
    assert set(result.analyses) == {"cruise", "high", "light", "loaded"}
    light, loaded = result.analyses["light"], result.analyses["loaded"]
    # each trim's lift is its own weight at its own speed (rho 1.225 at ISA sea level):
    # 2.0 kg at 18 m/s, 2.6 kg at 20 m/s on S = 0.6 m^2
    for analysis, mass, speed in ((light, 2.0, 18.0), (loaded, 2.6, 20.0)):
        weight_cl = mass * G0 / (0.5 * 1.225 * speed**2 * 0.6)
        assert analysis.derivatives.base["CL"] == pytest.approx(weight_cl, rel=1e-4)
        assert analysis.condition.V == speed and analysis.mass.mass == mass
    # the payload case: inertias scaled by 1.2, then mass and c.g. replaced; its moments are
    # about its own c.g., where the trim sets Cm to zero
    assert loaded.mass.Iyy == pytest.approx(1.2 * 0.05) and loaded.mass.cg == (0.15, 0, 0)
    assert abs(loaded.derivatives.base["Cm"]) < 1e-6
    # moving the c.g. 0.02 m forward adds CL_alpha 0.02 / c_ref to the stability: measured
    # -1.5289 at 0.17 m and -1.8509 at 0.15 m, predicted -1.8443 (the trims' alpha and elevon
    # differ: 3.6 and 4.5 deg); the neutral point, the aircraft's, stays within 0.6 mm
    der = result.derivative_sets
    moved = der["light"]["Cm_alpha"] - der["light"]["CL_alpha"] * 0.02 / 0.3
    assert der["loaded"]["Cm_alpha"] == pytest.approx(moved, rel=0.01)
    assert loaded.static.neutral_point_x == pytest.approx(light.static.neutral_point_x,
                                                          abs=0.003)
    # a balanced condition's mass is its lift's; the aircraft's own elsewhere
    cruise = result.analyses["cruise"]
    lift = cruise.derivatives.base["CL"] * 0.5 * 1.225 * 18.0**2 * 0.6
    assert cruise.mass.mass == pytest.approx(lift / G0, rel=1e-6)
    assert cruise.mass.Iyy == pytest.approx(0.05 * cruise.mass.mass / 2.0, rel=1e-6)
    assert result.analyses["high"].mass.mass == 2.0
    # a condition at its own altitude and speed: ISA at 2000 m, 1.00649 kg/m^3 (ICAO Doc 7488)
    high = result.analyses["high"].condition
    assert high.rho == pytest.approx(1.00649, rel=1e-5) and high.V == 25.0
    assert high.alpha == pytest.approx(math.radians(4.0))


def test_a_users_study_report_names_its_own_conditions(wing_study):
    folder, result = wing_study
    out = folder / "out"
    text = (out / "report.md").read_text()
    assert "Park et al." not in text and "Paper Table" not in text   # no paper numbers here
    assert "Flying wing, cruise and loaded: air V 18 m/s, h 0 m" in text
    assert "Forces and moments: V 18 m/s, h 0 m, alpha 4 deg" in text   # the first condition
    assert "## Stability augmentation at light" in text                # the first trim
    assert "No dynamic derivatives (the study file asks for none)" in text
    assert "Fidelity cross-check: none (the study file asks for none)" in text
    trims = (out / "trim.csv").read_text().splitlines()
    assert trims[1].startswith("light,aircraft,") and trims[2].startswith("loaded,payload,")
    assert len((out / "conditions.csv").read_text().splitlines()) == 1 + 4
    # the aileron's 10-deg increment along the derivative sweep, against its clean solve
    assert set(result.effectors) == {(e, a) for e in ("", "aileron") for a in (2.0, 6.0)}
    assert (out / "fig_controls.png").stat().st_size > 100
    data = json.loads((out / "results.json").read_text())
    assert data["study"]["trims"]["loaded"] == {"mach": None, "speed": 20.0, "altitude": None,
                                                "density": None, "temperature": None,
                                                "pressure": None, "mass": "payload"}
    assert data["dynamics"]["loaded"]["mass_kg"] == 2.6


def test_the_paper_study_is_the_shipped_file():
    config = paper_study()
    assert PAPER_STUDY_FILE.name == "park2017.yaml" and config.paper
    assert config.air.given() == {"mach": 0.3, "density": 1.10557, "temperature": 287.371}
    assert config.alpha_sweep_deg == tuple(float(a) for a in range(-4, 31, 2))
    assert {n: (p.alpha_deg, p.beta_deg) for n, p in config.conditions.items()} == {
        "trim": (1.63, 0.0), "climb": (9.97, 0.0), "sideslip": (3.76, 5.0)}
    assert config.surface_alpha == 3.76 and config.levels_alpha == 4.0


@pytest.mark.parametrize("change, words", [
    ({"trims": {"loaded": {"mass": "nobody"}}},
     "trims.loaded.mass: got 'nobody'; expected one of ['aircraft']"),
    ({"trims": {"trim": {}}}, "conditions and trims share the names ['trim']"),
    ({"air": {"mach": 0.3, "speed": 100.0}}, "mach"),
    ({"alpha_sweep_deg": "8:0:2"}, "alpha_sweep_deg: got '8:0:2'"),
    ({"alpha_sweep_deg": [0, 120]}, "alpha_sweep_deg.1: got 120"),
    ({"cross_check_at": "cruise"}, "cross_check_at: got 'cruise'; expected one of"),
    ({"paper": True}, "paper: the paper's numbers stand beside the conditions"),
    ({"mass_cases": {"x": {"scale": -1}}}, "mass_cases.x.scale: got -1"),
    ({"conditions": {}}, "conditions: got '{}'; Dictionary should have at least 1 item"),
    ({"fidelities": "vlm"}, "fidelities: got 'vlm'; Extra inputs are not permitted"),
])
def test_a_bad_study_file_names_the_field(tmp_path, change, words):
    base = {"air": {"speed": 18.0, "altitude": 0}, "alpha_sweep_deg": [0, 4],
            "conditions": {"trim": {"alpha_deg": 2}}}
    path = tmp_path / "bad.json"
    path.write_text(json.dumps({**base, **change}))
    with pytest.raises(SchemaError) as caught:
        load_study(path)
    assert words in str(caught.value) and str(path) in str(caught.value)


def test_the_command_line_refuses_a_study_file_it_cannot_use(tmp_path):
    missing = runner.invoke(app, ["study", "--config", str(tmp_path / "none.yaml")])
    assert missing.exit_code == 2 and "is not a file" in missing.output
    (tmp_path / "wing.avl").write_text(WING_AVL)
    (tmp_path / "wing.mass").write_text(WING_MASS)
    (tmp_path / "s.yaml").write_text(WING_STUDY.replace("[aileron]", "[rudder]"))
    wrong = runner.invoke(app, ["study", "--config", str(tmp_path / "s.yaml"), "--out",
                                str(tmp_path / "out")])
    assert wrong.exit_code == 2
    assert "effectors: got 'rudder'; expected a control of" in wrong.output
    (tmp_path / "t.yaml").write_text(WING_STUDY.replace("aircraft: wing.avl", ""))
    nameless = runner.invoke(app, ["study", "--config", str(tmp_path / "t.yaml")])
    assert nameless.exit_code == 2 and "the study file names no aircraft" in nameless.output


def test_the_documented_study_file_is_a_valid_one(tmp_path):
    # docs/study-files.md's example, as a user copies it
    import re
    from pathlib import Path
    text = (Path(__file__).parents[1] / "docs" / "study-files.md").read_text()
    (tmp_path / "mine.yaml").write_text(re.search(r"```yaml\n(.*?)```", text, re.S).group(1))
    config = load_study(tmp_path / "mine.yaml")
    assert list(config.trims) == ["light", "loaded"] and config.dynamic.at == "cruise"
    assert config.mass_cases["payload"].of(tl.MassProperties(
        mass=2.0, Ixx=0.2, Iyy=0.05, Izz=0.24, cg=(0.17, 0, 0))).Izz == pytest.approx(0.288)
