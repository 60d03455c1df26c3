"""A fused aerodynamic database (study/fused_database.py, issue 21 points 2 and 3): the vortex
lattice's static table corrected by a few panel-method solves on a thick delta (NACA 0012,
A = 1.5), the panel points chosen where the fused table is least certain, measured at points
held out of the fit; stored and resumable; from the command line. (The Euler case, CN(alpha)
of a sharp delta against its Euler sweep, is in test_cfd.py.)"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from typer.testing import CliRunner

import tailless as tl
from tailless.cli import app
from tailless.study.fused_database import fused_database
from tests.validation.wings import delta_wing

HELD = [(math.radians(a), math.radians(b)) for a, b in ((5, 2), (11, -2), (15, 0))]


def thick_delta() -> tl.Aircraft:
    return delta_wing(1.5, n_chord=10, n_span=10, airfoil="0012")


@pytest.fixture(scope="module")
def fused(tmp_path_factory):
    """(cheap, fused, folder): the lattice's 9 x 3 table and its fusion with six panel
    points, three more held out."""
    folder = tmp_path_factory.mktemp("fused")
    fc = tl.FlightCondition(mach=0.2, alpha=0.0, altitude=0.0)
    cheap = tl.database(thick_delta(), fc, "vlm", alpha=np.radians(np.arange(0, 16.1, 2.0)),
                        beta=np.radians([-4.0, 0.0, 4.0]), controls={})
    return cheap, fused_database(cheap, thick_delta(), fc, folder, "panel", 6, held_out=HELD,
                                 show_progress=False), folder


def test_six_panel_points_correct_the_lattice_where_it_was_held_out(fused):
    # at the three held-out points the fused table's CX, CZ and Cm are far nearer the panel
    # method than the lattice is (measured largest errors: CZ 3.1e-3 fused, 0.0247 lattice;
    # Cm 3.7e-3 and 0.0305; CX 5.9e-5 and 7.4e-4): the thickness the lattice lacks; and each
    # error is within the fused table's own standard deviation there (CZ 3.7e-3, Cm 4.5e-3)
    cheap, db, _ = fused
    fusion = db.notes["fusion"]
    assert db.fidelity == "vlm+panel" and len(fusion["points_deg"]) == 6
    for k in ("CX", "CZ", "Cm"):
        check = fusion["held_out"][k]
        lattice = [cheap.coefficients(a, b)[k] for a, b in HELD]
        cheap_error = np.max(np.abs(np.array(lattice) - check["expensive"]))
        assert check["max_abs_error"] < 0.2 * cheap_error, k
        assert check["max_abs_error"] < 1.5 * max(check["std"]), k
    # the roll moment is what six points in alpha and beta cannot pin down: fused, it is
    # worse than the lattice (measured 1.7e-3 against 5.6e-4), and its standard deviation
    # says so (2.7e-3); the lattice's CY and Cn are zero on a flat sheet: kept, not fused
    cl = fusion["held_out"]["Cl"]
    assert cl["max_abs_error"] < max(cl["std"])
    assert fusion["fused"] == ["CX", "CZ", "Cl", "Cm"] and "CY, Cn" in fusion["cheap_only"]


def test_the_fused_table_passes_through_its_expensive_points(fused):
    _, db, _ = fused
    fusion = db.notes["fusion"]
    std = np.asarray(fusion["std"]["CZ"])
    for alpha, beta in fusion["points_deg"]:
        i = int(np.argmin(np.abs(np.degrees(db.alpha) - alpha)))
        j = int(np.argmin(np.abs(np.degrees(db.beta) - beta)))
        panel = tl.solve(thick_delta(), tl.FlightCondition(
            mach=0.2, alpha=math.radians(alpha), beta=math.radians(beta), altitude=0.0),
            "panel").coefficients
        assert db.static["CZ"][i, j] == pytest.approx(panel.CZ, abs=1e-5)
        assert std[i, j] < 1e-4 * np.ptp(db.static["CZ"])
    assert std.max() > 10 * std.min()     # certain at its points, less so between them
    assert fusion["cpu_hours"] > 0 and "rates" in fusion["cheap_only"]


def test_a_larger_budget_runs_only_the_new_points(fused):
    cheap, db, folder = fused
    fc = tl.FlightCondition(mach=0.2, alpha=0.0, altitude=0.0)
    more = fused_database(cheap, thick_delta(), fc, folder, "panel", 7, held_out=HELD,
                          show_progress=False)
    fusion = more.notes["fusion"]
    assert fusion["points_deg"][:6] == db.notes["fusion"]["points_deg"]
    assert fusion["reused"] == 6 + len(HELD)   # one new solve


def test_bad_fusions_are_refused(fused):
    cheap, _, folder = fused
    fc = tl.FlightCondition(mach=0.2, alpha=0.0, altitude=0.0)
    with pytest.raises(tl.InputError, match="expensive: got 'vlm'; expected a fidelity "
                                            "dearer than the cheap database's vlm"):
        fused_database(cheap, thick_delta(), fc, folder, "vlm", 4)
    with pytest.raises(tl.InputError, match="condition.mach: got 0.3"):
        fused_database(cheap, thick_delta(), fc.replace(mach=0.3), folder, "panel", 4)
    with pytest.raises(tl.InputError, match="budget: got 2"):
        fused_database(cheap, thick_delta(), fc, folder, "panel", 2)


def test_the_database_command_fuses_and_writes_the_uncertainty(tmp_path):
    runner = CliRunner()
    aircraft = tmp_path / "delta.yaml"
    tl.save_aircraft(thick_delta(), aircraft)
    done = runner.invoke(app, ["database", "-a", str(aircraft), "--mach", "0.2", "--alpha",
                               "0:12:4", "--beta", "0:0:1", "--fuse-with", "panel",
                               "--budget", "3", "--hold-out", "6", "--out", str(tmp_path / "db")])
    assert done.exit_code == 0, done.output
    assert "fused with panel at 3 alpha-beta points [deg] chosen by uncertainty: (0, 0), " \
        "(8, 0), (12, 0)" in done.output and "held out (1 points): CZ largest error" in done.output
    data = json.loads((tmp_path / "db" / "database.json").read_text())
    assert data["fidelity"] == "vlm+panel"
    rows = (tmp_path / "db" / "static_std.csv").read_text().splitlines()
    assert rows[0].startswith("alpha_deg,beta_deg,CX") and len(rows) == 1 + 4
    bad = runner.invoke(app, ["database", "--fuse-with", "panel", "--hold-out", "six"])
    assert bad.exit_code == 2 and "expected ALPHA or ALPHA,BETA in degrees" in bad.output
    rated = runner.invoke(app, ["database", "-a", str(aircraft), "--mach", "0.2", "--alpha",
                                "0:12:4", "--beta", "0:0:1", "--fuse-with", "panel",
                                "--budget", "3", "--rate-budget", "3", "--out",
                                str(tmp_path / "db")])
    assert rated.exit_code == 0 and "rates from its derivative sets at alpha 0, 8, 12 deg" in \
        rated.output, rated.output
    massless = runner.invoke(app, ["database", "-a", str(aircraft), "--fuse-with", "panel",
                                   "--modes-at", "7"])
    assert massless.exit_code == 2 and "the aircraft has no mass properties" in massless.output


def test_points_chosen_for_the_modes_pin_the_short_period_down(tmp_path):
    # a thick delta about x = 0.55 m (ahead of its neutral point) with a mass: the modes at
    # alpha 7 deg come from the table's cell 6-8 deg; chosen for the modes, the fourth panel
    # point is (6, 0) deg (the start has (8, 0)), and the fused table's short period equals
    # that of the lattice's table with the panel method's coefficients at those two nodes
    # (the rates stay the lattice's) to 1e-8; chosen by the largest uncertainty instead, the
    # fourth point is (0, 4) deg and the short period is off it by 5.6 % (the lattice alone
    # 10.9 %; measured)
    import dataclasses
    wing = thick_delta()
    ac = wing.model_copy(update={"reference": wing.reference.model_copy(
        update={"point": (0.55, 0.0, 0.0)})})
    fc = tl.FlightCondition(mach=0.2, alpha=0.0, altitude=0.0)
    cheap = tl.database(ac, fc, "vlm", alpha=np.radians(np.arange(0, 16.1, 2.0)),
                        beta=np.radians([-4.0, 0.0, 4.0]), controls={})
    at = fc.replace(alpha=math.radians(7.0))
    mass = tl.MassProperties(mass=23.4, Ixx=2.0, Iyy=4.0, Izz=5.5, cg=(0.55, 0.0, 0.0))
    static = {k: v.copy() for k, v in cheap.static.items()}
    for i, alpha in ((3, 6.0), (4, 8.0)):
        panel = tl.solve(ac, fc.replace(alpha=math.radians(alpha)), "panel").coefficients
        for k in static:
            static[k][i, 1] = getattr(panel, k)

    def short_period(db):
        found = tl.analyse(db.derivatives_at(at.alpha), mass, at).modes
        return found.by_name("short period").eigenvalue

    exact = short_period(dataclasses.replace(cheap, static=static))
    off = {}
    for chosen_by, modes_at in (("uncertainty", ()), ("mode effect", (at,))):
        db = fused_database(cheap, ac, fc, tmp_path, "panel", 4, modes_at=modes_at, mass=mass,
                            show_progress=False)
        fusion = db.notes["fusion"]
        assert fusion["chosen_by"] == chosen_by
        off[chosen_by] = abs(short_period(db) - exact) / abs(exact)
    assert fusion["points_deg"][3] == pytest.approx([6.0, 0.0])
    assert off["mode effect"] < 1e-8 and off["uncertainty"] > 0.02
    assert abs(short_period(cheap) - exact) / abs(exact) > 0.05
    (mode_notes,) = fusion["modes"]
    assert [m[0] for m in mode_notes["fused"]][0] == "short period"
    assert complex(*mode_notes["fused"][0][1:]) == pytest.approx(short_period(db))
    with pytest.raises(tl.InputError, match="mass: got None"):
        fused_database(cheap, ac, fc, tmp_path, "panel", 4, modes_at=(at,))
    fused_model, cheap_model = (tl.export_jsbsim(t, mass, at, tmp_path / name).read_text()
                                for t, name in ((db, "fused"), (cheap, "cheap")))
    assert "<aerodynamics>" in fused_model and fused_model != cheap_model   # a simulator's


def test_a_few_panel_derivative_sets_correct_the_rate_tables(tmp_path):
    # the lattice's rate and Mach tables (9 alphas, body axes) fused with four panel
    # derivative sets (0, 8, 16, then 6 deg), against the panel method's own sets at 5 and
    # 11 deg, held out (measured: Cm_q within 5e-5 of the panel's where the lattice is 0.7 %
    # and 2.5 % off; Cl_p 6e-5 against 4.2 % and 6.0 %; CZ_mach 0.28 % and 0.34 %, the
    # lattice 0.08 % and 6.8 %): every one within 0.5 %, their sum a fifth of the lattice's
    wing = thick_delta()
    fc = tl.FlightCondition(mach=0.2, alpha=0.0, altitude=0.0)
    cheap = tl.database(wing, fc, "vlm", alpha=np.radians(np.arange(0, 16.1, 2.0)),
                        beta=np.radians([0.0]), controls={})
    db = fused_database(cheap, wing, fc, tmp_path, "panel", 3, rate_budget=4,
                        show_progress=False)
    fusion = db.notes["fusion"]
    assert fusion["rate_points_deg"] == pytest.approx([0.0, 8.0, 16.0, 6.0])
    assert "rates" not in fusion["cheap_only"] and "Cn_r" in fusion["cheap_only"]
    off = {"fused": 0.0, "alone": 0.0}
    for alpha in (5.0, 11.0):
        panel = tl.derivatives(wing, fc.replace(alpha=math.radians(alpha)), "panel",
                               controls=()).body
        for rate, k in (("q", "Cm"), ("q", "CZ"), ("p", "Cl"), ("p", "Cn"), ("mach", "CZ")):
            exact = panel[f"{k}_{rate}"]
            fused, alone = (np.interp(math.radians(alpha), t.alpha, t.rates[rate][k])
                            for t in (db, cheap))
            assert abs(fused - exact) < 0.005 * abs(exact), (alpha, k, rate)
            off["fused"] += abs(fused - exact) / abs(exact)
            off["alone"] += abs(alone - exact) / abs(exact)
    assert off["fused"] < 0.2 * off["alone"]
    with pytest.raises(tl.InputError, match="rate_budget: got 2"):
        fused_database(cheap, wing, fc, tmp_path, "panel", 3, rate_budget=2)
