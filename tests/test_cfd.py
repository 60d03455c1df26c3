"""The Euler and RANS fidelities through OpenFOAM (aero/cfd/): their dictionaries, coarse
end-to-end cases of a flat delta against Polhamus' data, the lattice fused with a few Euler
points against an Euler sweep, a derivative set on one mesh (its
rotary derivatives in a rotating frame), a finished case read back, failures
reported with their folder, reason and log, and bad settings refused. The engine's tests skip,
with the reason, where OpenFOAM is not installed (.ci/run installs it)."""

import json
import math
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import tailless as tl
from tailless.aero.cfd.case import rotating_frame, write_case
from tailless.aero.cfd.convergence import residuals
from tailless.aero.cfd.dictionary import dictionary_text
from tailless.aero.cfd.engine import engine_missing, run_case
from tailless.aero.cfd.options import EulerOptions, RansOptions
from tailless.aero.motion import freestream_geometry, rates_geometry
from tailless.cli import app
from tests.validation.polhamus import DATA as POLHAMUS
from tests.validation.polhamus import lift_slope_at_5_deg
from tests.validation.wings import delta_wing

MISSING = engine_missing()
needs_engine = pytest.mark.skipif(MISSING is not None, reason=MISSING or "")


def delta() -> tl.Aircraft:
    """Polhamus' sharp-edged flat delta of aspect ratio 1 as a closed body (NACA 0004, root
    chord 1 m, 16 x 16 panels a side)."""
    return delta_wing(1.0, n_chord=16, n_span=16, airfoil="0004")


def coarse_delta(fidelity: str, folder: Path) -> tuple:
    """(condition, result) of the delta at 10 deg on the coarse mesh by ``fidelity``, its CL
    checked against Polhamus' within 6 %: the mean of his two points there."""
    fc = tl.FlightCondition(mach=0.3, alpha=math.radians(10.0), altitude=0.0)
    result = tl.solve(delta(), fc, fidelity, mesh_level="coarse", cases=str(folder))
    measured = [p["CL"] for p in POLHAMUS["by_aspect_ratio"]["1.0"]
                if 9.9 <= p["alpha_deg"] <= 10.1]
    assert result.CL == pytest.approx(sum(measured) / len(measured), rel=0.06)
    return fc, result


def test_dictionaries_are_openfoam_text():
    text = dictionary_text({"a": 1, "b": {"c": (1.5, -2, True), "d": "Gauss linear"}})
    assert text == "a 1;\nb\n{\n    c (1.5 -2 true);\n    d Gauss linear;\n}\n"
    actions = dictionary_text({"actions": ({"name": "all", "sourceInfo": {"box": "(0 0 0)"}},)})
    assert actions == "actions ({ name all; sourceInfo { box (0 0 0); }; });\n"


def test_a_force_history_read_while_it_is_written(tmp_path):
    # the solver appends a line while the watch reads the file: a last line without its
    # newline, or a line short of its numbers, is not an iteration (yet)
    from tailless.aero.cfd.engine import _history
    run = tmp_path / "postProcessing" / "forces" / "0"
    run.mkdir(parents=True)
    done = "# Time total pressure\n1 (1 2 3) (1 2 3)\n2 (1.5 2 3) (1.5 2 3)\n"
    for partial in ("", "3 (1.6 2", "3 (1.6 2 3) (1.6 2", "3\n"):
        (run / "force.dat").write_text(done + partial)
        assert _history(tmp_path, "force").tolist() == [[1, 2, 3], [1.5, 2, 3]], partial


@needs_engine
def test_a_coarse_delta_beside_polhamus(tmp_path):
    # Polhamus' measured CL of the A = 1 delta at 10 deg (TN D-3767 Fig. 12: 0.2983 at 9.95
    # deg, 0.3052 at 10.09): the coarse Euler case (11,820 cells, 16 s on 2 ranks) measured
    # 0.2930, 2.9 % below their mean (medium 0.2951, fine 0.2945: benchmarks/cfd.py); the flow
    # symmetric in y within the mesh's asymmetry (CY, Cl, Cn measured below 3.3e-4, the STL's
    # quads split along one diagonal on both sides); the force normal to the flat body, so
    # that CD is CL tan(alpha) within 5 % (measured 0.05206 against 0.05166: no leading-edge
    # suction); a second solve of the same case reads its folder's result back
    fc, result = coarse_delta("euler", tmp_path)
    assert max(abs(result.CY), abs(result.Cl), abs(result.Cn)) < 1e-3
    assert result.CD == pytest.approx(result.CL * math.tan(fc.alpha), rel=0.05)
    cp = result.surface["cp"]      # on the panels, each the nearest face's: their normal
    mesh = result.mesh             # force -sum Cp n_z A / S measured 0.2786, 6.4 % below the
    normal_force = -(cp * mesh.vector_areas[:, 2]).sum() / 0.25   # case's own (coarse faces)
    assert len(cp) == mesh.n_panels and cp.min() < -0.5 < 0.2 < cp.max()
    assert normal_force == pytest.approx(result.CN, rel=0.1)
    case = Path(result.settings["case"])
    assert (case / "Allrun").exists() and (case / "log.rhoSimpleFoam").exists()
    assert (case / "convergence.png").stat().st_size > 10_000
    fields = residuals(case)                   # every field's initial residual went below
    assert set(fields) >= {"Ux", "p", "e"}     # the residual control at the end
    assert all(values[-1] < 1e-5 < values[0] for values in fields.values())
    again = tl.solve(delta(), fc, "euler", mesh_level="coarse", cases=str(tmp_path))
    assert again.CL == result.CL and again.timings["total"] < 1.0


@needs_engine
def test_a_coarse_rans_delta_beside_polhamus(tmp_path):
    # the same delta by RANS (Spalart-Allmaras, wall functions, 3 prism layers asked: 1.7 laid
    # on average on the coarse mesh, 12,576 cells, 12 s): CL measured 0.3023, 0.2 % above
    # Polhamus' mean at 10 deg; the skin friction adds drag beyond the normal force's
    # CL tan(alpha) (measured CD 0.0606 against 0.0533)
    fc, result = coarse_delta("rans", tmp_path)
    assert result.CD > 1.05 * result.CL * math.tan(fc.alpha)
    assert result.settings["layers"] > 1.0 and result.fidelity == "rans"
    assert "Spalart-Allmaras" in result.settings["engine"]


@needs_engine
def test_four_euler_points_fuse_the_lattice_to_the_euler_sweep(tmp_path):
    # issue 21 point 3: CN(alpha) of the sharp delta to 20 deg, the lattice with the Polhamus
    # vortex lift everywhere (16 alphas, 0 to 22.5 deg) fused with 4 Euler points (a quarter;
    # chosen: 0, 12, 22.5, then 4.5 deg), against the Euler sweep at all 16 (coarse mesh):
    # measured within 2.8 % at every alpha from 1.5 to 19.5 deg, where the lattice alone
    # is 11.5 % off (the attached lattice, fused the same way, comes to 7.7 % from 45.8 %: it
    # lacks the vortex lift's curvature that 4 points cannot restore). Measured here: the
    # sweep 139 s (one call, each case from the last one's mesh and flow), the fusion 52 s
    from tailless.study.fused_database import fused_database
    fc = tl.FlightCondition(mach=0.3, alpha=0.0, altitude=0.0)
    alphas = np.radians(np.arange(0.0, 22.6, 1.5))
    euler = tl.solve(delta(), [fc.replace(alpha=float(a)) for a in alphas], "euler",
                     mesh_level="coarse", cases=str(tmp_path / "sweep"))
    expensive = np.array([-r.coefficients.CZ for r in euler])
    cheap = tl.database(delta(), fc, "vlm", alpha=alphas, beta=[0.0], controls={},
                        vortex_lift=True)
    fused = fused_database(cheap, delta(), fc, tmp_path / "fused", "euler", 4,
                           show_progress=False, mesh_level="coarse",
                           cases=str(tmp_path / "fusion"))
    assert len(fused.notes["fusion"]["points_deg"]) == 4 == len(alphas) // 4
    to_20 = (alphas > 0) & (alphas <= math.radians(20.0))
    lattice = -cheap.static["CZ"][:, 0]
    fused_cn = -fused.static["CZ"][:, 0]
    assert np.max(np.abs(fused_cn - expensive)[to_20] / expensive[to_20]) < 0.05
    assert np.max(np.abs(lattice - expensive)[to_20] / expensive[to_20]) > 0.10


@needs_engine
def test_the_solve_command_at_euler(tmp_path):
    # tailless solve --fidelity euler: the case's coefficients (CL as the API's), its Cp on the
    # panels written as VTK; a span loading, which only the potential methods give, refused
    aircraft = tmp_path / "delta.json"
    aircraft.write_text(json.dumps(delta().to_file_dict()))
    args = ["solve", "--aircraft", str(aircraft), "--fidelity", "euler", "--mesh-level",
            "coarse", "--alpha", "10", "--cases", str(tmp_path / "cases"), "--json"]
    result = CliRunner().invoke(app, args + ["--out", str(tmp_path / "cp.vtp")])
    assert result.exit_code == 0, result.output
    report = json.loads(result.output[result.output.index("{"):])
    assert 0.28 < report["coefficients"]["CL"] < 0.31 and "CL_trefftz" not in \
        report["coefficients"]
    assert (tmp_path / "cp.vtp").stat().st_size > 10_000
    result = CliRunner().invoke(app, args + ["--loading", str(tmp_path / "loading.csv")])
    assert result.exit_code == 2 and "gives no span loading" in result.output


@needs_engine
def test_later_cases_take_the_first_cases_mesh(tmp_path):
    # 10 and 12 deg in one call: the 12-deg case takes the 10-deg case's mesh (not meshed
    # again: measured 2.9 s of meshing saved of 11 s), the same cells as a case meshed on its
    # own (snappyHexMesh is deterministic)
    conditions = [tl.FlightCondition(mach=0.3, alpha=math.radians(a), altitude=0.0)
                  for a in (10.0, 12.0)]
    first, second = tl.solve(delta(), conditions, "euler", mesh_level="coarse",
                             cases=str(tmp_path / "sweep"))
    alone = tl.solve(delta(), conditions[1], "euler", mesh_level="coarse",
                     cases=str(tmp_path / "alone"))
    assert second.settings["mesh_from"] == first.settings["case"]
    assert second.timings["mesh"] < 0.1 * first.timings["mesh"]
    assert second.settings["cells"] == alone.settings["cells"]
    # and starts from the 10-deg flow (2 steps of FD_STEPS away), stopped once its forces
    # settled: CL within 3.5e-5 of the case's run alone from rest (measured)
    assert second.settings["start_from"] == first.settings["case"]
    assert alone.settings["start_from"] is None
    assert second.CL == pytest.approx(alone.CL, rel=1e-4)
    print("iterations from 10 deg's flow", second.settings["iterations"], "from rest",
          alone.settings["iterations"])
    assert not (Path(second.settings["case"]) / "log.snappyHexMesh").exists()


def test_the_rotating_frame_gives_the_quasi_steady_wind():
    # relative to the body at rest in the frame, the wind at a point r is the frame's
    # far-field velocity less omega x (r - origin): it must be the turned freestream less
    # omega x (r - r_ref), as the potential-flow methods take it (wind_derivatives), for a
    # rate along the flight path (roll at alpha 12 deg, beta 4 deg: a screw) as for one across
    fc = tl.FlightCondition(mach=0.3, alpha=math.radians(12.0), beta=math.radians(4.0),
                            p=0.7, q=-0.4, r=0.3, altitude=0.0)
    ac = delta()
    origin, omega, far = rotating_frame(ac, fc)
    assert np.cross(far, omega) == pytest.approx(np.zeros(3), abs=1e-9)   # along the axis
    points = np.random.default_rng(3).normal(size=(5, 3))
    frame_wind = far - np.cross(omega, points - origin)
    wind = freestream_geometry(fc) - np.cross(rates_geometry(fc),
                                              points - np.asarray(ac.reference.point))
    assert frame_wind == pytest.approx(wind, abs=1e-9)
    assert rotating_frame(ac, fc.replace(p=0.0, q=0.0, r=0.0)) is None


@needs_engine
def test_a_derivative_set_at_euler_on_one_mesh(tmp_path):
    # The delta at 5 deg: base, alpha, beta, p^, q^, r^ +- and Mach +- (13 cases, 139 s on 2
    # ranks), one mesh. Measured against references:
    # - CL_alpha 1.648 against Polhamus' measured slope 1.735 (-5.0 %; validation/polhamus.py);
    # - Cl_p -0.0881 against the panel method's -0.0818 (+7.7 %): roll damping, attached flow;
    # - the rotating frame (case.rotating_frame) against the turned freestream: CL_q / CL_alpha
    #   2.774 and Cm_q / Cm_alpha 3.068 against the panel method's 2.772 and 3.078: the pitch
    #   rate acts as the same camber on the vortex lift as on the attached flow;
    # - symmetry: the longitudinal derivatives in beta, p, r and the lateral ones in alpha below
    #   0.15 % of CL_alpha (the mesh's asymmetry); tolerance 0.5 %;
    # - the rotating cases' mean CL is 2.3-4.5 % above the base's (notes["pair_offsets"]), an
    #   offset of the rotating frame's numerics even in the rate, not of its physics: it stays
    #   at q^ = 1e-4 (3.0 %), is not the far field (an inletOutlet one without rotation moved
    #   CL 1e-4) nor the energy equation's density (a barotropic gas: 2.5 % left), and RANS's
    #   no-slip walls show it too (2.3 % for q); it cancels in the central difference, as the
    #   ratios above show (RANS, the same mesh: CL_q 4.557, Cm_q -4.725 against 4.572, -4.738).
    fc = tl.FlightCondition(mach=0.3, alpha=math.radians(5.0), altitude=0.0)
    cases = tmp_path / "cases"
    der = tl.derivatives(delta(), fc, "euler", mesh_level="coarse", cases=str(cases),
                         controls=())
    panel = tl.derivatives(delta(), fc, "panel", controls=()).stability
    st = der.stability
    assert st["CL_alpha"] == pytest.approx(lift_slope_at_5_deg(), rel=0.08)
    assert st["Cl_p"] == pytest.approx(panel["Cl_p"], rel=0.12)
    for ratio in (("CL_q", "CL_alpha"), ("Cm_q", "Cm_alpha")):
        assert st[ratio[0]] / st[ratio[1]] == pytest.approx(
            panel[ratio[0]] / panel[ratio[1]], rel=0.03)
    cross = [f"{c}_{v}" for c in ("CL", "CD", "Cm") for v in ("beta", "p", "r")] + [
        f"{c}_alpha" for c in ("CY", "Cl", "Cn")]
    assert max(abs(st[name]) for name in cross) < 0.005 * st["CL_alpha"]
    assert st["Cm_q"] < 0 and st["Cn_r"] < 0 and st["Cl_beta"] < 0
    offsets = der.notes["pair_offsets"]
    assert all(0.0 < offsets[rate] < 0.06 for rate in ("p", "q", "r"))
    assert der.missing == ("C*_alphadot", "C*_betadot") and der.notes["elements"] == "cells"
    assert der.notes["cpu_s"] > der.notes["elapsed_s"]   # the MPI ranks' CPU counted
    folders = [json.loads(f.read_text()) for f in cases.glob("*/case.json")]
    assert len(folders) == 13 and len({f["mesh"] for f in folders}) == 1
    assert len(list(cases.glob("*/log.snappyHexMesh"))) == 1     # meshed once
    rotating = list(cases.glob("*/constant/MRFProperties"))
    assert len(rotating) == 6 and len(list(cases.glob("*/log.topoSet"))) == 6
    started = [json.loads(f.read_text()) for f in cases.glob("*/result.json")]
    assert sum(r["converged"] == "settled" for r in started) >= 4
    again = tl.derivatives(delta(), fc, "euler", mesh_level="coarse", cases=str(cases),
                           controls=())
    assert again.stability == st


@needs_engine
def test_failures_name_the_folder_the_reason_and_the_log(tmp_path):
    fc = tl.FlightCondition(mach=0.3, alpha=math.radians(10.0), altitude=0.0)
    options = EulerOptions(mesh_level="coarse", iterations=10, ranks=1)
    folder = write_case(tmp_path / "short", delta(), fc, options)
    with pytest.raises(tl.CaseFailed, match="not converged in 10 iterations") as failed:
        run_case(folder, options)
    assert failed.value.folder == folder and "Time = 10" in failed.value.tail
    folder = write_case(tmp_path / "no-surface", delta(), fc, options)
    (folder / "constant" / "triSurface" / "body.stl").unlink()
    with pytest.raises(tl.CaseFailed, match="surfaceFeatureExtract exited") as failed:
        run_case(folder, options)
    assert "FOAM FATAL" in failed.value.tail
    quick = EulerOptions(mesh_level="coarse", time_limit=0.5, ranks=1)
    folder = write_case(tmp_path / "slow", delta(), fc, quick)
    with pytest.raises(tl.CaseFailed, match="time limit"):
        run_case(folder, quick)
    assert not (folder / "result.json").exists()


@needs_engine
def test_a_failed_case_is_retried_or_skipped_as_asked(tmp_path):
    # retry: the case run once more from rest with half the relaxation and twice the
    # iterations; failing again, both reasons are given and the first run is kept
    fc = tl.FlightCondition(mach=0.3, alpha=math.radians(10.0), altitude=0.0)
    with pytest.raises(tl.CaseFailed, match=r"not converged in 20 iterations.*retried after: "
                                            r"not converged in 10 iterations") as failed:
        tl.solve(delta(), fc, "euler", mesh_level="coarse", iterations=10, ranks=1,
                 failures="retry", cases=str(tmp_path / "retry"))
    kept = Path(str(failed.value.folder) + ".failed")
    assert (kept / "log.rhoSimpleFoam").exists()
    relaxed = (Path(failed.value.folder) / "system" / "fvSolution").read_text()
    assert "U 0.15;" in relaxed and "U 0.3;" in (kept / "system" / "fvSolution").read_text()
    # skip: the base solved, every neighbour stopped by the time limit: the derivatives that
    # need them are missing, with their folders and reasons, and nothing raises
    cases = str(tmp_path / "skip")
    tl.solve(delta(), fc, "euler", mesh_level="coarse", cases=cases)
    der = tl.derivatives(delta(), fc, "euler", mesh_level="coarse", cases=cases, controls=(),
                         time_limit=0.5, failures="skip")
    assert set(der.missing) >= {f"C*_{v}" for v in ("alpha", "beta", "p", "q", "r", "mach")}
    assert set(der.notes["failed"]) == {"alpha", "beta", "p", "q", "r", "mach"}
    assert all("time limit" in why for why in der.notes["failed"].values())
    assert der.base["CL"] > 0.25 and der.value("CZ", "alpha") == 0.0
    with pytest.raises(tl.CaseFailed, match="time limit"):
        tl.derivatives(delta(), fc, "euler", mesh_level="coarse", cases=cases, controls=(),
                       time_limit=0.5)


@needs_engine
def test_cfd_cases_run_on_a_dask_cluster_and_land_in_the_store(tmp_path):
    # two study cases of the delta (10 and 12 deg, coarse) handed to a Dask cluster's worker:
    # each its own OpenFOAM folder under the shared cases folder, their records in the store
    # the same as solved here (a rerun takes them from the store)
    from distributed import LocalCluster

    from tailless.study.cases import Case
    from tailless.study.executor import run_cases
    from tailless.study.plan import SweepPoint
    from tailless.study.store import ResultsStore
    options = {"mesh_level": "coarse", "cases": str(tmp_path / "cases")}
    cases = [Case.make(SweepPoint(a), "solve", tl.FlightCondition(
        mach=0.3, alpha=math.radians(a), altitude=0.0), "euler", options) for a in (10, 12)]
    data = delta().to_file_dict()
    store = ResultsStore(tmp_path / "store.sqlite")
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster:
        records = run_cases(data, cases, store, scheduler=cluster.scheduler_address,
                            show_progress=False)
    assert len(list((tmp_path / "cases").glob("*/result.json"))) == 2
    here = tl.solve(delta(), cases[0].flight_condition(), "euler", **options)
    assert records[cases[0].id]["coefficients"]["CL"] == pytest.approx(here.CL, rel=1e-12)
    again = run_cases(data, cases, store, workers=1, show_progress=False)
    assert store.hits == 2 and again == records


def test_bad_settings_are_refused():
    for field, value in (("mesh_level", "huge"), ("ranks", 0), ("domain", 1.0),
                         ("iterations", 5), ("time_limit", -1.0), ("failures", "ignore")):
        with pytest.raises(tl.InputError, match=field):
            EulerOptions(**{field: value})
    with pytest.raises(tl.InputError, match="layers"):
        RansOptions(layers=0)
    ac = delta()
    with pytest.raises(tl.InputError, match="mach"):
        tl.solve(ac, tl.FlightCondition(mach=0.92, altitude=0.0), "euler")
