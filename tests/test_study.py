"""The study layer: results store, reuse, resume after Ctrl-C and SIGKILL, executors giving
identical results, and the report (loaded in headless Chromium when one is installed)."""

import dataclasses
import json
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import tailless as tl
from tailless.study import executor
from tailless.study.cases import Case, run_case
from tailless.study.executor import run_cases
from tailless.study.plan import SweepPoint
from tailless.study.store import ResultsStore

ICE = tl.ice101()
DATA = ICE.to_file_dict()


def strip(results):
    """Results without their timings (which differ from run to run)."""
    return json.dumps({k.label: {**v, "timings": None} for k, v in results.items()},
                      sort_keys=True)


def small_cases(n=6):
    return [Case.make(SweepPoint(a), "solve", tl.FlightCondition(mach=0.3, alpha=tl.deg(a),
                                                                 altitude=0.0), "vlm",
                      {"n_chord": 6, "n_span": 6}) for a in range(n)]


def test_store_round_trip_and_atomic_rows(tmp_path):
    store = ResultsStore(tmp_path / "r.sqlite")
    assert store.get("k") is None
    store.put("k", "label", "solve", {"CL": 0.5})
    assert store.get("k") == {"CL": 0.5} and len(store) == 1
    store.close()
    assert ResultsStore(tmp_path / "r.sqlite").get("k") == {"CL": 0.5}


def test_keys_depend_on_everything_that_matters():
    a, b = small_cases(2)
    assert a.key(DATA) != b.key(DATA)
    other = ICE.model_copy(update={"cdp": 0.01}).to_file_dict()
    assert a.key(DATA) != a.key(other)
    relabelled = Case(SweepPoint(99.0), a.kind, a.condition, a.fidelity, a.options)
    assert relabelled.key(DATA) == a.key(DATA)


def test_keys_change_with_the_code(monkeypatch):
    # a store written by other solver code is not reused
    from tailless.study import cases
    a = small_cases(1)[0]
    before = a.key(DATA)
    assert len(cases.code_fingerprint()) == 64
    monkeypatch.setattr(cases, "code_fingerprint", lambda: "0" * 64)
    assert a.key(DATA) != before


def package_copy(tmp_path):
    from tailless.study.fingerprint import PACKAGE
    copy = tmp_path / "tailless"
    shutil.copytree(PACKAGE, copy, ignore=shutil.ignore_patterns("__pycache__"))
    return copy


def test_fingerprint_ignores_documentation_and_sees_code(tmp_path):
    from tailless.study.fingerprint import PACKAGE, fingerprint_of
    copy = package_copy(tmp_path)
    base = fingerprint_of(copy)
    assert base == fingerprint_of(PACKAGE)
    module = copy / "conditions.py"
    text = module.read_text()
    assert text.count("GAMMA = 1.4\n") == 1 and '"""sqrt(1 - M^2)' not in text
    # a module docstring reworded, a function's docstring removed, a comment added
    docs = (text.replace('"""Flight conditions:', '"""Flight conditions (reworded):', 1)
            .replace('        """0.5 rho V^2 [Pa]."""\n', "")
            .replace("GAMMA = 1.4\n", "GAMMA = 1.4  # ratio of specific heats\n"))
    assert docs != text
    module.write_text(docs)
    (copy / "report" / "study_report.py").write_text("# the report does not compute\n")
    assert fingerprint_of(copy) == base
    module.write_text(docs.replace("GAMMA = 1.4", "GAMMA = 1.41"))
    assert fingerprint_of(copy) != base
    module.write_text(docs.replace("return 0.5 * self.rho", "return 0.50 * self.rho"))
    assert fingerprint_of(copy) == base                       # the same tree
    module.write_text(docs.replace("def dynamic_pressure(self)", "def dynamic_pressure(me)")
                      .replace("0.5 * self.rho * self.V**2", "0.5 * me.rho * me.V**2"))
    assert fingerprint_of(copy) != base                       # a renamed variable


def test_stored_results_survive_a_documentation_change_only(tmp_path, monkeypatch):
    from tailless.study import cases
    from tailless.study.fingerprint import fingerprint_of
    copy = package_copy(tmp_path)
    monkeypatch.setattr(cases, "code_fingerprint", lambda: fingerprint_of(copy))
    run_cases(DATA, small_cases(3), ResultsStore(tmp_path / "r.sqlite"), workers=1,
              show_progress=False)
    module = copy / "aero" / "result.py"
    text = module.read_text()
    module.write_text(text.replace('"""', '"""Reworded. ', 1) + "\n# a comment\n")
    store = ResultsStore(tmp_path / "r.sqlite")
    run_cases(DATA, small_cases(3), store, workers=1, show_progress=False)
    assert store.hits == 3
    module.write_text(text + "\nCHANGED = 1\n")
    store = ResultsStore(tmp_path / "r.sqlite")
    run_cases(DATA, small_cases(3), store, workers=1, show_progress=False)
    assert store.hits == 0 and len(store) == 6


def test_rerun_reuses_finished_cases(tmp_path, monkeypatch):
    store = ResultsStore(tmp_path / "r.sqlite")
    first = run_cases(DATA, small_cases(), store, workers=1, show_progress=False)
    calls = []
    monkeypatch.setattr(executor, "run_case", lambda *a: calls.append(a) or run_case(*a))
    second = run_cases(DATA, small_cases(), store, workers=1, show_progress=False)
    assert calls == [] and second == first
    assert store.hits == len(small_cases())          # the first run found nothing stored
    # rows of other cases (other code, other options) are in the file but not counted as reused
    store.put("a case of other code", "x", "solve", {})
    again = ResultsStore(store.path)
    run_cases(DATA, small_cases(), again, workers=1, show_progress=False)
    assert again.hits == len(small_cases()) and len(again) == len(small_cases()) + 1


SCRIPT = """
import signal, sys, time
import tailless as tl
signal.signal(signal.SIGINT, signal.default_int_handler)   # Ctrl-C as in a terminal, even
                                                           # where started with SIGINT ignored
from tailless.study import executor
from tailless.study.store import ResultsStore
from tests.test_study import DATA, small_cases
real = executor.run_case
def slow(*a):
    time.sleep(0.4)
    return real(*a)
executor.run_case = slow
executor.run_cases(DATA, small_cases(24), ResultsStore(sys.argv[1]), workers=1,
                   show_progress=False)
"""


@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGINT])
def test_killed_study_resumes_without_recomputing(tmp_path, monkeypatch, sig):
    db = tmp_path / "r.sqlite"
    proc = subprocess.Popen([sys.executable, "-c", SCRIPT, str(db)], cwd=Path(__file__).parents[1],
                            env={**os.environ, "PYTHONPATH": str(Path(__file__).parents[1])})
    deadline = time.time() + 60
    while time.time() < deadline:
        if db.exists():
            try:
                if len(ResultsStore(db)) >= 3:
                    break
            except Exception:
                pass
        time.sleep(0.1)
    proc.send_signal(sig)
    proc.wait(timeout=30)
    store = ResultsStore(db)
    finished = len(store)
    assert 3 <= finished < 24    # 24 cases of 0.4 s at least: it stops after the third
    calls = []
    monkeypatch.setattr(executor, "run_case", lambda *a: calls.append(a) or run_case(*a))
    results = run_cases(DATA, small_cases(24), store, workers=1, show_progress=False)
    assert len(results) == 24 and len(calls) == 24 - finished
    fresh = run_cases(DATA, small_cases(24), ResultsStore(tmp_path / "fresh.sqlite"),
                      workers=1, show_progress=False)
    assert strip(results) == strip(fresh)


LONG_CASES = """
import signal, sys
import tailless as tl, tailless.cli as cli
from tailless.study.cases import Case
from tailless.study.executor import run_cases
from tailless.study.plan import SweepPoint
from tailless.study.store import ResultsStore
from tests.test_study import DATA
signal.signal(signal.SIGTERM, cli._interrupt)
cases = [Case.make(SweepPoint(a), "solve", tl.FlightCondition(mach=0.3, alpha=tl.deg(a),
                   altitude=0.0), "vlm", {"n_chord": 60, "n_span": 80}) for a in range(4)]
run_cases(DATA, cases, ResultsStore(sys.argv[1]), workers=2, show_progress=False)
"""


def _children(pid: int) -> list[int]:
    """The live processes whose parent is ``pid`` (from /proc: no ps on a minimal machine)."""
    found = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            found.append(int(stat.parent.name))
    return found


def _command(pid: int) -> str:
    try:
        return Path(f"/proc/{pid}/cmdline").read_text(errors="replace")
    except OSError:
        return ""


@pytest.mark.skipif(sys.platform != "linux", reason="parent-death signal and /proc: Linux")
@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGTERM])
def test_a_killed_study_leaves_no_workers(tmp_path, sig):
    # SIGKILL (or the OOM killer) left the pool's workers computing with PPID 1; SIGTERM was
    # not handled. Now workers end with their parent, and SIGTERM is Ctrl-C. The cases are
    # lattice solves of 9,600 vortices (tens of seconds each on this machine), so a worker
    # still alive 10 s after its parent is one left computing
    proc = subprocess.Popen([sys.executable, "-c", LONG_CASES, str(tmp_path / "r.sqlite")],
                            cwd=Path(__file__).parents[1],
                            env={**os.environ, "PYTHONPATH": str(Path(__file__).parents[1])},
                            stderr=subprocess.DEVNULL)
    deadline, workers = time.time() + 60, []
    while time.time() < deadline and len(workers) < 2:
        workers = [c for c in _children(proc.pid) if "spawn_main" in _command(c)]
        time.sleep(0.2)
    assert len(workers) == 2
    time.sleep(6.0)        # past their imports, into their first (60 s) cases
    proc.send_signal(sig)
    proc.wait(timeout=30)
    deadline = time.time() + 10
    while time.time() < deadline and any(Path(f"/proc/{w}").exists() for w in workers):
        time.sleep(0.1)
    assert not any(Path(f"/proc/{w}").exists() for w in workers)


def test_executors_give_identical_results(tmp_path):
    serial = run_cases(DATA, small_cases(4), ResultsStore(tmp_path / "a.sqlite"), workers=1,
                       show_progress=False)
    pool = run_cases(DATA, small_cases(4), ResultsStore(tmp_path / "b.sqlite"), workers=2,
                     show_progress=False)
    from distributed import LocalCluster
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster:
        dask = run_cases(DATA, small_cases(4), ResultsStore(tmp_path / "c.sqlite"),
                         scheduler=cluster.scheduler_address, show_progress=False)
    assert strip(serial) == strip(pool) == strip(dask)


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    from tailless.report.study_report import write_study_report
    from tailless.study.run import run_study
    out = tmp_path_factory.mktemp("study")
    result = run_study(ICE, out, "vlm", workers=1, quick=True, show_progress=False)
    return write_study_report(result, out), result


def test_report_files(report):
    page, result = report
    out = page.parent
    for name in ("index.html", "report.md", "results.json", "forces.csv", "modes.csv",
                 "handling.csv", "fig_alpha_sweep.png", "fig_eigenvalues.png", "fig_loading.png",
                 "aircraft.csv", "surfaces.csv", "controls.csv", "fig_planform.png",
                 "fig_lattice.png"):
        assert (out / name).stat().st_size > 100, name
    text = (out / "report.md").read_text()
    assert "Park et al." in text and "| 0.1228 |" in text and "Dutch roll" in text
    # issue 20 point 3: where attached flow stops being credible (the ICE 101's 65-deg
    # leading edge: the Polhamus vortex lift is 10 % of the attached normal force by 4 deg,
    # as K_v sin^2(a) cos(a) / (K_p sin(a) cos^2(a)) ~ pi / 2 tan(a) says), drawn beside
    assert len(result.vortex_lift) == 2 * len(result.sweep)
    assert "is credible up to about alpha 4 deg on this planform" in text
    # contents, the version and the command echoed, four digits, zero as 0
    assert text.splitlines()[2].startswith("Contents: [Forces and moments]") or \
        "[The aircraft](#the-aircraft)" in text.splitlines()[2]
    assert f"tailless {tl.__version__}, written " in text and "; command: " in text
    assert "Caveats at this fidelity:" in text
    assert all(f"{c}_left, {c}_right: potential flow" in text for c in ("amt", "ssd"))
    assert "Solver warning" not in text     # the ICE 101 meets no wake and no other surface
    assert set(result.analyses) == {"trim", "climb", "sideslip", "our trim"}
    # issue 20 point 3: the mirrored controls' pitch and roll combinations; at beta 0 the
    # symmetric pair has no roll and the antisymmetric none of pitch, so these are twice one
    # side's (the other half round-off)
    import csv
    with (out / "paired_control_derivatives.csv").open() as f:
        paired = {row["derivative"]: row for row in csv.DictReader(f)}
    assert len(paired) == 4 * 5      # elevon, dlef, ssd, amt: CL, Cm, CY, Cl, Cn
    trim = result.analyses["trim"].derivatives
    assert float(paired["Cm_elevon (both, pitch)"]["trim"]) == pytest.approx(
        2 * trim["Cm_elevon_right"], rel=1e-9)
    assert float(paired["Cl_elevon (right +, left -: roll)"]["trim"]) == pytest.approx(
        2 * trim["Cl_elevon_right"], rel=1e-9)
    data = json.loads((out / "results.json").read_text())
    assert data["trims"]["our trim"]["feasible"]
    # issue 20 points 4 and 5: the study file in full, every matrix with its states and inputs
    assert data["study"]["conditions"]["climb"]["alpha_deg"] == 9.97 and data["study"]["paper"]
    lateral = data["dynamics"]["sideslip"]["lateral"]
    assert lateral["states"] == ["v", "p", "r", "phi", "psi"] and len(lateral["B"]) == 5
    assert len(lateral["B"][0]) == len(lateral["inputs"]) == 8


def test_report_dynamic_derivatives(report):
    # the alpha-dot and beta-dot terms by the lattice's forced oscillation at the four
    # conditions and along k at trim; the modes with them beside those without. Measured (368
    # vortices, k 0.05): Cm_alphadot -0.170 at trim, Cm_q by pitch minus plunge -0.5370
    # against the steady -0.5369; the short period's real root -5.30 without, -7.15 with
    page, result = report
    out, dynamic = page.parent, result.dynamic
    assert dynamic.fidelity == "vlm" and set(dynamic.sets) == set(result.analyses)
    trim = dynamic.sets["trim"]
    assert trim.notes["dynamic"]["k"] == 0.05 and trim["Cm_alphadot"] < -0.1
    assert trim.notes["dynamic"]["q"]["Cm"] == pytest.approx(
        result.derivative_sets["trim"]["Cm_q"], rel=0.02)
    with_terms = dynamic.analyses["trim"].derivatives
    assert with_terms["Cm_alphadot"] == trim["Cm_alphadot"]
    assert with_terms["Cm_q"] == result.derivative_sets["trim"]["Cm_q"]
    assert with_terms.notes["unsteady"] == {"fidelity": "vlm", "method": "linear", "k": 0.05}
    assert sorted(dynamic.sweep) == [0.02, 0.05, 0.1, 0.2, 0.5, 1.0]
    for name in ("modes_dynamic.csv", "dynamic_derivatives.csv", "fig_pitch_damping.png"):
        assert (out / name).stat().st_size > 100, name
    text = (out / "report.md").read_text()
    assert "Dynamic derivatives (forced oscillation)" in text and "k = w c / 2V = 0.05" in text
    data = json.loads((out / "results.json").read_text())
    assert set(data["dynamic"]["modes"]) == set(result.analyses)


def test_a_stored_solve_keeps_its_surface(tmp_path):
    # the Table 2 record keeps the mesh and Cp, so the report draws the surface it was solved
    # on; the JSON round trip gives the same numbers to the last bit
    from tailless.study.records import SolveRecord
    res = tl.solve(ICE, tl.FlightCondition(mach=0.3, alpha=0.05, altitude=0.0), "panel",
                   n_chord=6, n_span=6)
    back = SolveRecord.from_dict(json.loads(json.dumps(SolveRecord.of(res, True).to_dict())))
    assert np.array_equal(back.mesh.nodes, res.mesh.nodes)
    assert np.array_equal(back.mesh.panels, res.mesh.panels)
    assert np.array_equal(back.mesh.normals, res.mesh.normals)
    assert np.array_equal(back.cp, res.surface["cp"]) and back.coefficients == res.coefficients
    assert back.diagnostics == res.diagnostics
    assert "mesh" not in SolveRecord.of(res, True).to_dict(with_mesh=False)
    assert SolveRecord.of(res).mesh is None


def test_report_mesh_check(report, tmp_path):
    # a panel-method study lists the solves whose pressure CL strays from the wake's CL, worst
    # first (the flags themselves are tested in test_aero.py; here two are set by hand)
    from tailless.aero.potential.lift_check import lift_gap_warning
    from tailless.report.study_report import write_study_report
    _, result = report
    sweep = dict(result.sweep)
    for alpha, gap in ((8, 0.02), (10, 0.09), (12, -0.12)):
        flags = lift_gap_warning(gap, 0.5 * (1 + gap), 0.5, math.radians(alpha), "refine it")
        sweep[alpha] = dataclasses.replace(sweep[alpha], diagnostics=tl.Diagnostics(
            checks={"lift_gap": gap}, warnings=tuple(flags)))
    study = dataclasses.replace(result, fidelity="panel", sweep=sweep)
    text = (write_study_report(study, tmp_path).parent / "report.md").read_text()
    # the fixture's lattice solves carry their own check (one, the 30-deg SSD at 368 vortices,
    # parts by -3.2 %): all are counted, the two set here first
    flagged, counted = map(int, re.search(r"Mesh check: (\d+) of (\d+) solves", text).groups())
    assert flagged >= 2 and counted > 3
    assert "Trefftz-plane CL: sweep alpha 12 (-12.0 %), sweep alpha 10 (+9.0 %)" in text
    assert "Solver warning" not in text     # the lift gaps are the mesh check's, not repeated


def test_report_fidelity_cross_check(report, tmp_path):
    # a vlm study sets the panel method's flow derivatives at the paper's trim beside its own
    from tailless.report.study_report import write_study_report
    from tailless.study.config import paper_study
    page, result = report
    check, ours = result.cross_check, result.derivative_sets["trim"]
    direct = tl.derivatives(ICE, paper_study().flight_condition(1.63), "panel", controls=(),
                            **tl.get_fidelity("panel").study_resolution["quick"])
    assert check.fidelity == "panel"
    assert check.derivatives["Cl_beta"] == pytest.approx(direct["Cl_beta"], rel=1e-9)
    # the two methods agree on the dihedral effect once the lattice loads its trailing legs
    # (measured on these quick meshes: -0.0254 vlm, -0.0236 panel, the coarse panel mesh 7 %
    # short; -0.0180 without the legs; at the default meshes -0.0258 and -0.0260)
    assert ours["Cl_beta"] == pytest.approx(check.derivatives["Cl_beta"], rel=0.1)
    rows = (page.parent / "fidelity_cross_check.csv").read_text().splitlines()
    assert rows[0] == "derivative,vlm,panel,panel - vlm,% of the larger" and len(rows) == 12
    # a derivative near zero (below 0.01) is compared by its absolute difference only: no
    # "131 %" of nothing
    import csv
    for row in csv.DictReader(rows):
        small = max(abs(float(row["vlm"])), abs(float(row["panel"]))) < 0.01
        assert (row["% of the larger"] == "-") == small, row
    # where the other method refuses the aircraft, the report says why and goes on
    from tailless.study.run import CrossCheckResult
    study = dataclasses.replace(result, cross_check=CrossCheckResult("panel",
                                                                     error="no panels here"))
    text = (write_study_report(study, tmp_path).parent / "report.md").read_text()
    assert "the panel method could not run on this aircraft (no panels here)" in text


def test_report_sets_the_cheaper_levels_beside_the_study(report, tmp_path):
    # the levels of a panel study (the lattice below, the panel method's own) at the Table 2
    # condition and the effectors at 4 deg, set beside the vlm study's own: the lattice's level
    # solve is the study's own case (the same numbers); the sentences read the signs off the
    # table
    from tailless.report.study_report import write_study_report
    from tailless.study.config import paper_study
    from tailless.study.plan import LevelPoint
    from tailless.study.run import _levels, _resolution, _Run
    from tailless.study.store import ResultsStore
    page, result = report
    store = ResultsStore(tmp_path / "levels.sqlite")
    levels = _levels(paper_study(), ICE.about_cg().to_file_dict(), "panel",
                     _resolution("panel", True), True, _Run(store, 1, None, False))
    store.close()
    assert levels.errors == {} and {p.fidelity for p in levels.solves} == {"vlm", "panel"}
    ours = levels.solves[LevelPoint("vlm", "", 3.76)].coefficients
    assert ours.CN == pytest.approx(result.surface.coefficients.CN, rel=1e-12)
    text = (write_study_report(dataclasses.replace(result, levels=levels), tmp_path)
            .parent / "report.md").read_text()
    rows = (tmp_path / "fidelity_levels.csv").read_text().splitlines()
    assert rows[0].startswith("quantity,panel,vlm,Park et al. panel")   # level order
    panel = levels.solves[LevelPoint("panel", "", 3.76)].coefficients
    cn = [float(v) for v in rows[1].split(",")[1:3]]
    assert cn[0] == pytest.approx(panel.CN, rel=1e-4) and cn[1] == pytest.approx(ours.CN)
    assert len(rows) == 1 + 2 + 3 * 4
    ssd = [levels.solves[LevelPoint(f, e, 4.0)].coefficients.CL for f in ("panel", "vlm")
           for e in ("ssd_right", "")]
    word = "loses" if ssd[0] < ssd[1] else "gains"
    assert f"ssd_right (spoiler) at 30 deg {word} lift at" in text
    assert "amt_right (all-moving tip) yaws the nose" in text
    # issue 21 point 4: each level's derivative set at the paper's trim, its wall time, the
    # modes it gives with the study's mass there and its deviation from the study's level
    import csv
    with (tmp_path / "fidelity_tradeoff.csv").open() as f:
        trade = {row["quantity"]: row for row in csv.DictReader(f)}
    assert list(next(iter(trade.values())))[1:] == ["panel", "panel off %", "vlm",
                                                    "panel fused", "panel fused off %"]
    ours = result.analyses["trim"]
    assert float(trade["Cm_q"]["vlm"]) == pytest.approx(ours.derivatives["Cm_q"], rel=1e-9)
    roll = next(m for m in ours.modes if m.name == "roll subsidence")
    assert float(trade["roll subsidence omega_n rad/s"]["vlm"]) == pytest.approx(
        roll.natural_frequency, rel=1e-9)
    sp = next(m for m in ours.modes if m.name == "short period")   # split into real roots
    assert sp.partner is None or trade["short period zeta"]["vlm"].startswith("split: ")
    panel_cm_q = levels.derivatives["panel"]["Cm_q"]
    assert float(trade["Cm_q"]["panel off %"]) == pytest.approx(
        100 * (panel_cm_q - ours.derivatives["Cm_q"]) / abs(ours.derivatives["Cm_q"]))
    assert float(trade["wall time s"]["panel"]) > 0
    # the fused set (below) as a level of its own: its modes and handling-quality levels
    # (measured: roll subsidence 0.009 % off the study's, the panel method alone 4.9 %; no
    # handling-quality item at another level, the panel method alone 2)
    roll_off = {lv: abs(float(trade["roll subsidence omega_n rad/s"][f"{lv} off %"]))
                for lv in ("panel", "panel fused")}
    assert roll_off["panel fused"] < 0.5 and roll_off["panel fused"] < 0.1 * roll_off["panel"]
    items = trade["handling-quality items at another level than the study's"]
    assert int(items["panel fused"]) <= int(items["panel"])
    # and each level's dynamic derivatives there (the lattice's the study's own; measured:
    # the panel method's Cm_alphadot -0.304 against the lattice's -0.170)
    assert float(trade["Cm_alphadot"]["vlm"]) == pytest.approx(
        result.dynamic.sets["trim"]["Cm_alphadot"], rel=1e-9)
    assert float(trade["Cm_alphadot"]["panel"]) == pytest.approx(
        levels.dynamic["panel"]["Cm_alphadot"])
    assert trade["Cm_alphadot"]["panel fused"] == trade["Cm_alphadot"]["panel"]   # its own
    assert float(trade["CL"]["vlm"]) == pytest.approx(ours.derivatives.base["CL"], rel=1e-9)
    assert abs(float(trade["CL"]["panel fused off %"])) < 0.25 * abs(
        float(trade["CL"]["panel off %"]))
    # and the other level's derivative sweep (8 alphas, 0-28 deg) fused with three of the
    # study's sets along alpha (at 0, 4 and 28 deg): at the paper's trim, 1.63 deg, measured
    # CL_alpha 0.004 % off the study's set (5.3 % alone), Cm_q 0.041 % (14.6 %), Cl_p 0.005 %
    # (4.1 %), Cl_beta 0.083 % (3.9 %)
    with (tmp_path / "fidelity_fused_derivatives.csv").open() as f:
        fused = {row["derivative"]: row for row in csv.DictReader(f)}
    for name in ("CL_alpha", "Cm_q", "Cl_p", "Cl_beta"):
        alone, joined = (abs(float(fused[name][f"panel {k} off %"])) for k in ("alone",
                                                                               "fused"))
        assert joined < 1.0 and joined < 0.25 * alone, name
    assert float(fused["Cm_q"]["vlm"]) == ours.derivatives["Cm_q"]


def test_report_augments_our_trim(report):
    # the LQR at our trim closes every open-loop instability there (the heading aside), and
    # the report lists its loops, both sets of modes and the margins
    page, result = report
    sas = result.augmentation.design
    assert sas is not None and any(m.eigenvalue.real > 0 for m in sas.open_modes)
    assert all(m.eigenvalue.real < 0 for m in sas.closed_modes if m.name != "heading")
    out = page.parent
    assert len((out / "sas_loops.csv").read_text().splitlines()) == 1 + len(sas.loops)
    assert len((out / "sas_margins.csv").read_text().splitlines()) == 4
    assert "Stability augmentation at our trim" in (out / "report.md").read_text()
    # issue 19: pitch (elevons together) and roll (apart) doublets, open and closed loop: the
    # open loop's divergence grows, the closed loop's response is back near trim at 5 s
    runs = result.augmentation.responses
    assert set(runs) == {(i, loop) for i in ("pitch", "roll") for loop in ("open", "closed")}
    assert runs["roll", "open"].control == {"elevon_left": -1.0, "elevon_right": 1.0}
    for name, state in (("pitch", "q"), ("roll", "p")):
        closed = np.abs(runs[name, "closed"].states[state])
        assert closed[-1] < 0.05 * closed.max()
    assert (out / "fig_doublets.png").stat().st_size > 1000
    # mode shapes at our trim: a table (four states a mode) and the phasors
    shapes = (out / "mode_shapes.csv").read_text().splitlines()
    modes = [m for m in result.analyses["our trim"].modes if not m.neutral]
    assert len(shapes) == 1 + sum(4 if m.motion == "longitudinal" else 5 for m in modes)
    assert (out / "fig_mode_shapes.png").stat().st_size > 1000


def test_eigenvalue_map_frames_every_root_with_the_categorys_bounds():
    # the ICE 101's short period (-4.98, -3.04 1/s at the paper's trim) and roll root (-4.79)
    # had fallen outside a fixed -2.5 frame; the rays were category A's for every category
    import numpy as np

    from tailless.dynamics.modes import Mode
    from tailless.report.study_report import _eigenvalue_map
    modes = [Mode("short period", -4.97513 + 0j, np.ones(4), "longitudinal",
                  partner=-3.03584 + 0j),
             Mode("Dutch roll", 0.03 + 3.2j, np.ones(5), "lateral"),
             Mode("spiral", 1.4 + 0j, np.ones(5), "lateral")]
    fig = _eigenvalue_map({"trim": modes}, "B")
    longitudinal, lateral = fig.axes[:2]
    (x0, x1), (y0, y1) = longitudinal.get_xlim(), longitudinal.get_ylim()
    assert x0 < -4.97513 and x1 > 0
    (x0, x1), (y0, y1) = lateral.get_xlim(), lateral.get_ylim()
    assert x1 > 1.4 and y0 < -3.2 and y1 > 3.2
    labels = {t.get_text() for ax in fig.axes for t in ax.texts}
    # MIL-F-8785C category B: short period zeta >= 0.30 / 0.20 / 0.15 (Levels 1-3), Dutch
    # roll zeta >= 0.08 / 0.02, zeta wn >= 0.15 / 0.05
    assert {"zeta 0.3 (SP L1)", "zeta 0.2 (SP L2)", "zeta 0.15 (SP L3)", "zeta 0.08 (DR L1)",
            "zeta 0.02 (DR L2)", "zeta wn 0.15 (DR L1)", "zeta wn 0.05 (DR L2)"} <= labels
    legend = [t.get_text() for t in lateral.get_legend().get_texts()]
    assert "Dutch roll" in legend and "spiral" in legend and "trim" in legend


def test_report_cells_say_what_is_missing():
    # an infeasible trim (no pitch control) has no alpha: its cells read "-", not "nan"
    from tailless.report.study_report import _fmt
    assert [_fmt(v) for v in (float("nan"), math.inf, 0.1234567, "x")] == \
        ["-", "inf", "0.1235", "x"]
    # four significant digits, and round-off of zero (an antisymmetric coefficient at beta 0)
    # printed as zero; the CSV keeps every digit
    assert [_fmt(v) for v in (1.4e-14, -3e-11, 12345.678, np.float64(2.5e-7))] == \
        ["0", "0", "1.235e+04", "2.5e-07"]


def test_report_in_headless_chromium(report):
    browser = shutil.which("chromium") or shutil.which("chromium-browser")
    if browser is None:
        pytest.skip("no Chromium on this machine (Debian package 'chromium'; .ci/run installs "
                    "it)")
    playwright = pytest.importorskip("playwright.sync_api")
    page_path, _ = report
    flags = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
             "--disable-background-networking", "--disable-component-update", "--disable-sync"]
    with playwright.sync_playwright() as p:
        b = p.chromium.launch(executable_path=browser, args=flags)
        page = b.new_page()
        errors = []
        page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.goto(page_path.as_uri())
        shown = page.evaluate("Array.from(document.images).filter(i => i.complete && "
                              "i.naturalWidth > 0).length")
        total = page.evaluate("document.images.length")
        title = page.title()
        headings = page.evaluate("Array.from(document.querySelectorAll('h2')).map(h => "
                                 "h.textContent)")
        contents = page.evaluate("Array.from(document.querySelectorAll('nav a')).map(a => "
                                 "[a.textContent, !!document.getElementById("
                                 "a.getAttribute('href').slice(1))])")
        figures = page.evaluate("Array.from(document.images).map(i => i.alt)")
        b.close()
    assert errors == [] and total >= 4 and shown == total and "tailless study" in title
    # issue 20 point 7: every section the report is made of, each reachable from the contents,
    # and every figure, shown
    assert {"The aircraft", "Forces and moments", "Stability derivatives",
            "Trim, static stability, modes and handling qualities",
            "Stability augmentation at our trim", "Dynamic derivatives (forced oscillation)"
            } <= set(headings)
    assert [name for name, _ in contents] == headings and all(ok for _, ok in contents)
    assert {"fig_planform", "fig_alpha_sweep", "fig_derivatives", "fig_eigenvalues",
            "fig_mode_shapes", "fig_doublets", "fig_loading"} <= set(figures)


def test_study_of_a_users_aircraft(tmp_path):
    """An AVL aircraft with mass: its symmetric flap trims it; no ICE controls needed."""
    from tailless.io.avl import parse_avl
    from tailless.report.study_report import write_study_report
    from tailless.study.run import run_study
    from tests.test_avl import SAMPLE
    # the fin moved forward onto the wing's root, where its root cap lies inside the wing
    fin_on_wing = SAMPLE.replace("TRANSLATE\n4.0 0.0 0.0", "TRANSLATE\n0.3 0.0 0.0")
    plane = parse_avl(fin_on_wing).model_copy(update={"mass": tl.MassProperties(
        mass=2500.0, Ixx=9000.0, Iyy=6000.0, Izz=14000.0, cg=(0.25, 0.0, 0.0))})
    result = run_study(plane, tmp_path, "vlm", workers=1, quick=True, show_progress=False)
    trim = result.trims["our trim"]
    assert trim.feasible and set(trim.deflections) == {"flap"}
    # the derivatives at our trim carry its flap deflection, so their lift is the weight's (the
    # flap left at 0 gave CL 1.294 against the 0.3556 the weight needs)
    ours = result.analyses["our trim"]
    assert ours.derivatives.base["CL"] == pytest.approx(ours.linear.info["C_W"], rel=1e-5)
    assert ours.linear.info["warnings"] == []
    page = write_study_report(result, tmp_path)
    assert "flap" in (tmp_path / "trim.csv").read_text() and page.exists()
    # the panel cross-check finds the fin's root inside the wing, and the report says so
    text = (tmp_path / "report.md").read_text()
    # the paper's numbers are the ICE 101's: not set beside another aircraft's
    assert "| Park et al. " not in text and "Modes reported by Park et al." not in text
    assert "The paper's numbers are its ICE 101's, not Test plane" in text and \
        "they are left out" in text
    assert "Solver warning (1 case(s): panel cross-check): panel method: " in text
    assert "panel(s) of 'Fin' lie inside 'Wing'" in text
    no_mass = parse_avl(SAMPLE)
    with pytest.raises(tl.InputError, match="mass"):
        run_study(no_mass, tmp_path / "x", "vlm", workers=1, quick=True, show_progress=False)


def test_report_fuses_the_lattice_with_a_quarter_of_the_study_sweep(report, tmp_path):
    # issue 21 point 4's forces: the lattice's sweeps (attached, with vortex lift) alone and
    # fused with a quarter of the study's points (to 20 deg: 13 alphas, 3 points), beside the
    # study's sweep. Set up so that the answer is known: a "panel" study whose sweep is the
    # lattice's own with vortex lift, so that lattice deviates by nothing, and the attached one,
    # which lacks the vortex lift (24 % of CN short at 20 deg), comes within a fifth of that
    # once fused
    import csv
    from tailless.report.study_report import Report, _fused_sweep_table
    _, result = report
    sweep = {a: result.vortex_lift[True, a] for a in result.config.alpha_sweep_deg}
    _fused_sweep_table(Report(tmp_path, "fusion"), dataclasses.replace(
        result, fidelity="panel", sweep=sweep))
    with (tmp_path / "fidelity_fusion.csv").open() as f:
        rows = list(csv.DictReader(f))
    deviation = {r["model"].split(" fused")[0] + (" fused" if "fused" in r["model"] else ""):
                 float(r["CN largest deviation %"]) for r in rows}
    assert deviation["vlm + vortex lift"] == pytest.approx(0.0, abs=1e-9)
    assert deviation["vlm + vortex lift fused"] < 1.0
    assert deviation["vlm (attached) fused"] < 0.2 * deviation["vlm (attached)"]
    assert [int(r["panel points"]) for r in rows] == [0, 3, 0, 3, 13]
