"""The solver interface: the fidelity registry, options objects, structured diagnostics, and
a fidelity with none of the potential solvers' capabilities (one solve per condition, no exact
sensitivities, as an external CFD engine) plugging into solve, derivatives, trim and the step
study unchanged."""

import dataclasses
import math

import numpy as np
import pytest

import tailless as tl
from tailless.aero import registry
from tailless.aero.panel.wake import Wake, prescribed_wake

ICE = tl.ice101()
FC = tl.FlightCondition(mach=0.3, alpha=tl.deg(3.76), density=1.10557, temperature=287.371)
VLM = tl.get_fidelity("vlm")


class OneAtATime(tl.Solver):
    """The vortex lattice's solver behind an interface without its capabilities: each
    condition is its own solve, and there are no exact sensitivities."""

    fidelity = "vlm-external"

    def __init__(self, inner):
        self.inner, self.solves = inner, 0

    @property
    def n_panels(self):
        return self.inner.n_panels

    def solve(self, conditions):
        self.solves += len(conditions)
        return [self.inner.solve_one(c) for c in conditions]


class External(tl.Fidelity):
    """A test fidelity: the vortex lattice, declared as an external engine would be."""

    name = "vlm-external"
    title = "the vortex lattice as an external engine (test)"
    level = 9
    elements = "vortices"
    Options = tl.VortexLatticeOptions
    capabilities = tl.Capabilities(batch=False, exact_sensitivities=False, external=True)
    study_resolution = VLM.study_resolution

    def prepare(self, aircraft, options):
        return VLM.prepare(aircraft, options)

    def build_solver(self, aircraft, condition, options, like=None):
        return OneAtATime(VLM.build_solver(aircraft, condition, options))


@pytest.fixture
def external():
    fidelity = tl.register_fidelity(External())
    yield fidelity
    registry._REGISTERED.pop(fidelity.name)


def test_the_registry_lists_each_fidelity_once_with_documented_options():
    assert [f.name for f in tl.fidelities()] == ["vlm", "panel", "euler", "rans"]
    for fid in tl.fidelities():
        assert tl.get_fidelity(fid.name) is fid
        assert fid.capabilities.exact_sensitivities != fid.capabilities.external
        options = fid.Options()
        with pytest.raises(dataclasses.FrozenInstanceError):
            options.panels = 100
        for f in fid.Options.fields():
            assert len(f.metadata["help"]) > 20, f.name          # each default documented
    with pytest.raises(tl.InputError, match="fidelity: got 'les'; expected one of vlm, "
                                            "panel, euler, rans"):
        tl.get_fidelity("les")
    with pytest.raises(tl.InputError, match="a name not registered yet"):
        tl.register_fidelity(VLM)


def test_options_objects_and_keywords_are_one_thing():
    by_keywords = tl.solve(ICE, FC, "panel", n_chord=6, n_span=6, wake="x")
    options = tl.PanelOptions(n_chord=6, n_span=6)
    by_object = tl.solve(ICE, FC, "panel", options, wake="x")
    assert by_object.CN == by_keywords.CN and by_object.settings["n_chord"] == 6
    with pytest.raises(tl.InputError, match=r"vortex_lift: got True; expected an option of "
                                            r"fidelity 'panel' \(its options: n_chord"):
        tl.solve(ICE, FC, "panel", vortex_lift=True)
    with pytest.raises(tl.InputError, match="options: got 'PanelOptions'; expected "
                                            "VortexLatticeOptions"):
        tl.solve(ICE, FC, "vlm", options)
    with pytest.raises(tl.InputError, match="wake_length: got -1"):
        tl.PanelOptions(wake_length=-1)
    # trim takes the same options as solve (the wake and the viscous correction included)
    t = tl.trim(ICE.about_cg(), FC, pitch={"elevon_left": 1, "elevon_right": 1},
                fidelity="panel", n_chord=6, n_span=6, wake="x", viscous=0.01)
    assert t.feasible


def test_diagnostics_say_how_the_solve_went():
    one = tl.solve(ICE, FC, "panel", n_chord=8, n_span=8)
    d = one.diagnostics
    assert d.converged and d.iterations > 5 and 0 < d.residual < 1e-10      # GMRES, rtol 1e-10
    assert one.settings["linear_solver"] == "GMRES" and "lift_gap" in d.checks
    many = tl.solve(ICE, [FC.replace(alpha=tl.deg(a)) for a in (0, 2, 4)], "panel",
                    n_chord=8, n_span=8, wake="x")
    assert all(r.diagnostics.iterations is None and r.settings["linear_solver"] == "LU"
               for r in many)
    assert tl.Diagnostics.from_dict(d.to_dict()) == d
    with pytest.raises(ValueError, match="warning code: got 'odd'"):
        tl.SolverWarning("odd", "a warning of no known kind")


def test_a_fidelity_without_exact_sensitivities_gets_finite_differences(external):
    # the derivatives module chooses its method from the capabilities: central differences of
    # one solve per condition, which match the lattice's exact sensitivities to the steps'
    # truncation (steps 1e-3: relative error ~1e-6 measured; tolerance 1e-4), and its
    # linearized control derivative to the 0.5-deg step's (2.4e-4 measured; tolerance 1e-3)
    fd = tl.derivatives(ICE, FC, "vlm-external", n_chord=6, n_span=6, controls=("elevon_left",))
    exact = tl.derivatives(ICE, FC, "vlm", n_chord=6, n_span=6, controls=("elevon_left",))
    assert fd.method == "fd" and exact.method == "linear" and fd.fidelity == "vlm-external"
    for name in ("CL_alpha", "Cm_alpha", "Cm_q", "Cl_p", "Cn_r", "Cl_beta"):
        assert fd[name] == pytest.approx(exact[name], rel=1e-4), name
    assert fd["Cm_elevon_left"] == pytest.approx(exact["Cm_elevon_left"], rel=1e-3)
    with pytest.raises(tl.InputError, match="method: got 'linear'; expected 'fd': fidelity "
                                            "'vlm-external' has no exact sensitivities"):
        tl.derivatives(ICE, FC, "vlm-external", method="linear", n_chord=6, n_span=6)
    study = tl.step_study(ICE, FC, "alpha", steps=[1e-3], fidelity="vlm-external", n_chord=6,
                          n_span=6)
    assert study["exact"] is None and len(study["fd"]["CZ"]) == 1
    # trim takes its alpha column by a central difference there
    pitch = {"elevon_left": 1, "elevon_right": 1}
    ours = tl.trim(ICE.about_cg(), FC, pitch=pitch, fidelity="vlm-external", n_chord=6,
                   n_span=6)
    theirs = tl.trim(ICE.about_cg(), FC, pitch=pitch, fidelity="vlm", n_chord=6, n_span=6)
    assert ours.feasible and ours.alpha == pytest.approx(theirs.alpha, abs=1e-7)
    # solve groups conditions as the fidelity says and hands each group to one solver
    results = tl.solve(ICE, [FC, FC.replace(alpha=0.0)], "vlm-external", n_chord=6, n_span=6)
    assert [r.CL for r in results] == [r.CL for r in tl.solve(
        ICE, [FC, FC.replace(alpha=0.0)], "vlm", n_chord=6, n_span=6)]


def test_the_wake_is_growable_arrays():
    mesh = tl.panel_mesh(ICE, 6, 6)
    wake = prescribed_wake(mesh, 100.0, (1.0, 0.0, 0.0))
    assert wake.rows == 1 and wake.nodes.shape == (2, len(np.unique(mesh.wake_edges.nodes)), 3)
    corners = wake.corners()
    assert corners.shape == (len(wake), 4, 3)
    assert np.allclose(corners[:, 2] - corners[:, 1], [100.0, 0.0, 0.0])   # along its direction
    # each panel's normal points to its edge's upper panel's side: mu_upper - mu_lower
    normal = np.cross(corners[:, 2] - corners[:, 0], corners[:, 3] - corners[:, 1])
    upward = mesh.normals[wake.upper] - mesh.normals[wake.lower]
    assert np.all(np.einsum("ij,ij->i", normal, upward) > 0)
    grown = Wake.behind(mesh, (1.0, 0.0, 0.0))
    for step in range(1, 6):            # a time-marching solver's shedding, row by row
        grown.extend(grown.nodes[0] + step * np.array([2.0, 0.0, 0.0]))
        grown.strength[-1] = step
    assert grown.rows == 5 and grown.corners().shape == (5 * len(wake), 4, 3)
    assert np.array_equal(grown.strength[:, 0], [1, 2, 3, 4, 5])
    assert np.allclose(grown.corners(4)[:, 2] - grown.corners(4)[:, 1], [2.0, 0.0, 0.0])


def test_motion_gives_the_relative_wind_of_body_points():
    # steady flight: the freestream minus omega x r (rates about the reference point); a
    # point 2 m ahead of it rises at 2 q in a pitch-up rate and meets the air from above
    from tailless.aero.motion import SteadyFlight, freestream_geometry
    ref = ICE.reference
    q = 0.2
    motion = SteadyFlight(FC.replace(q=q), ref)
    ahead = np.array([[ref.point[0] - 2.0, 0.0, ref.point[2]]])
    wind = motion.relative_wind(ahead, t=5.0)
    assert np.allclose(wind, motion.relative_wind(ahead, t=0.0))
    assert wind[0, 2] - freestream_geometry(FC)[2] == pytest.approx(-q * 2.0, rel=1e-12)
    assert math.isclose(np.linalg.norm(freestream_geometry(FC)), FC.V, rel_tol=1e-12)


@pytest.mark.parametrize("limit_deg, feasible", [(0.4, True), (0.25, False)])
def test_a_trim_near_a_control_limit_probes_inside_it(external, limit_deg, feasible):
    # the trim at 90 m/s needs the elevons at +0.297 deg. Its central-difference probes
    # (+-0.5 deg) went past limits of +-0.4 deg and the trim failed with "deflection of
    # 'elevon_left': got '0.5 deg'" (a study on such an aircraft aborted); now a probe stays
    # inside the limits (one-sided, smaller), and a trim beyond them is "no trim", reason given
    ice = ICE.about_cg()
    tight = ice.model_copy(update={"controls": tuple(
        c.model_copy(update={"limits": (tl.deg(-limit_deg), tl.deg(limit_deg))})
        if c.name.startswith("elevon") else c for c in ice.controls)})
    fc = tl.FlightCondition(speed=90.0, alpha=0.0, altitude=0.0)
    pitch = {"elevon_left": 1, "elevon_right": 1}
    result = tl.trim(tight, fc, pitch=pitch, fidelity="vlm-external", n_chord=6, n_span=6)
    assert result.feasible == feasible
    if feasible:
        free = tl.trim(ice, fc, pitch=pitch, fidelity="vlm", n_chord=6, n_span=6)
        assert result.alpha == pytest.approx(free.alpha, abs=1e-7)
    else:
        assert "control 'elevon_left' needs 0.27 deg, outside its limits [-0.25, 0.25]" in \
            result.reason and "(not solved)" in str(result)


def test_a_fidelity_computes_on_its_blas_threads():
    # solve, derivatives, trim and the step study run in the fidelity's BLAS thread count
    # (the lattice: one, its short BLAS calls sitting between the compiled kernels), however
    # the fidelity is given, and leave the process's count as it was
    from threadpoolctl import threadpool_info

    def blas_threads():
        return {i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"}

    seen = []

    class Counting(External):
        name = "vlm-threads"
        blas_threads = 1

        def build_solver(self, aircraft, condition, options, like=None):
            seen.append(blas_threads())
            return super().build_solver(aircraft, condition, options, like)

    before = blas_threads()
    fidelity = tl.register_fidelity(Counting())
    try:
        tl.solve(ICE, FC, "vlm-threads", n_chord=8, n_span=8)
        tl.derivatives(ICE, FC, fidelity, n_chord=8, n_span=8, controls=())
        tl.step_study(ICE, FC, "alpha", [1e-4], fidelity="vlm-threads", n_chord=8, n_span=8)
        n = len(seen)
        tl.trim(ICE, FC, pitch={"elevon_left": 1.0, "elevon_right": 1.0},
                fidelity="vlm-threads", n_chord=8, n_span=8)
        assert len(seen) > n
    finally:
        registry._REGISTERED.pop(fidelity.name)
    assert len(seen) >= 3 and all(s == {1} for s in seen)
    assert blas_threads() == before
    assert VLM.blas_threads == 1 and tl.get_fidelity("panel").blas_threads is None
