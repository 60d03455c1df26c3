"""The solver interface and the physics bookkeeping: signs (docs/conventions.md), moment transfer,
Goethert's rule, profile-drag correction, factorization reuse, and the errors."""

import math
import warnings

import numpy as np
import pytest

import tailless as tl
from tailless.aero.panel.wake import surface_in_wake
from tailless.io.avl import parse_avl
from tests.conftest import rectangular_wing
from tests.validation.wings import avl_flying_wing, avl_wing_and_tail


@pytest.fixture(scope="module")
def ice():
    return tl.ice101()


def fc(**kw):
    base = dict(mach=0.3, alpha=tl.deg(4.0), density=1.10557, temperature=287.371)
    base.update(kw)
    return tl.FlightCondition(**base)


@pytest.mark.parametrize("fidelity", ["vlm", "panel"])
def test_rotary_and_control_signs(ice, fidelity):
    kw = dict(n_chord=10, n_span=12)
    base = tl.solve(ice, fc(), fidelity, **kw)
    assert base.CN > 0 and base.CL > 0                      # lift up at positive alpha
    v = fc().V
    roll = tl.solve(ice, fc(p=0.1 * 2 * v / ice.reference.span), fidelity, **kw)
    assert roll.Cl < base.Cl - 1e-4                          # Cl_p < 0 (damping)
    pitch = tl.solve(ice, fc(q=0.05 * 2 * v / ice.reference.chord), fidelity, **kw)
    assert pitch.Cm < base.Cm - 1e-4                         # Cm_q < 0
    elevons = tl.solve(ice, fc(deflections={"elevon_left": tl.deg(10),
                                            "elevon_right": tl.deg(10)}), fidelity, **kw)
    assert elevons.CN > base.CN and elevons.Cm < base.Cm     # TE down: more lift, nose down
    right = tl.solve(ice, fc(deflections={"elevon_right": tl.deg(10)}), fidelity, **kw)
    assert right.Cl < base.Cl                                # right TE down: right wing up
    beta = tl.solve(ice, fc(beta=tl.deg(5)), fidelity, **kw)
    assert beta.Cl < 0                                       # Cl_beta < 0 (swept wing)


def test_span_loading_of_a_rolling_wing(rect_factory):
    # alpha 0, p > 0 (right wing down): the right wing meets the air at a larger angle, so the
    # loading is antisymmetric, positive on the right (+y), and its rolling moment
    # -sum(c cl y ds) / (S b) opposes the roll. The lattice's Kutta-Joukowski Cl is that same
    # sum (its loads act at the strips' centres); the panel method's wake gives its own
    # pressure-integrated Cl within 2 % (measured -0.04696 against -0.04779)
    ac = rect_factory(semispan=3.0, n_chord=8, n_span=16)
    cond = fc(alpha=0.0, p=0.1 * 2 * fc().V / ac.reference.span)
    ref = ac.reference
    vlm = tl.solve(ac, cond, "vlm")
    for res in (vlm, tl.solve(ac, cond, "panel")):
        loading = res.loading
        order = np.argsort(loading.y)
        assert np.allclose(loading.gamma[order], -loading.gamma[order[::-1]],
                           atol=1e-9 * np.abs(loading.gamma).max())
        assert np.all(loading.c_cl[loading.y > 0] > 0)
        cl_roll = -np.sum(loading.c_cl * loading.y * loading.width) / (ref.area * ref.span)
        assert cl_roll == pytest.approx(res.Cl, rel=1e-9 if res is vlm else 0.02)
    assert vlm.Cl < 0


def test_panel_lift_gap_warning(ice):
    # the ICE 101 at 3.76 deg: 6 x 6 panels a side (444 panels) give a pressure CL 12.4 % below
    # the wake's (warned); 16 x 24 agree within 1 % (no warning)
    coarse, fine = (tl.solve(ice, fc(alpha=tl.deg(3.76)), "panel", n_chord=nc, n_span=ns)
                    for nc, ns in ((6, 6), (16, 24)))
    gap = coarse.diagnostics.checks["lift_gap"]
    assert -0.14 < gap < -0.10 and [w.code for w in coarse.warnings] == ["lift_gap"]
    assert f"{100 * gap:+.1f} %" in coarse.warnings[0].message
    assert fine.warnings == ()
    assert abs(fine.diagnostics.checks["lift_gap"]) < 0.01
    der = tl.derivatives(ice, fc(alpha=tl.deg(3.76)), "panel", n_chord=6, n_span=6)
    assert any("Trefftz-plane CL" in w.message for w in der.warnings if w.code == "lift_gap")


def test_lift_gap_near_zero_lift_is_scaled_by_the_lift_slope():
    # a cambered A = 10 wing (NACA 2412, 420 panels) near its zero-lift alpha, -2 deg: the two
    # lifts -0.0055 and -0.0016, 0.0039 apart (measured; at 2 deg 0.0006 of 0.3525); read
    # against a fixed 0.05 that was a 7.8 % gap, warned; against the lift of 2 deg at
    # Helmbold's slope for A = 10 (0.180) it is 2.2 %
    from tailless.aero.potential.lift_check import lift_gap_floor
    af = tl.Airfoil.naca4("2412")
    wing = tl.LiftingSurface(name="wing", mirrored=True, n_chord=10, n_span=10, sections=(
        tl.Section(leading_edge=(0, 0, 0), chord=0.3, airfoil=af),
        tl.Section(leading_edge=(0, 1.5, 0), chord=0.3, airfoil=af)))
    ac = tl.Aircraft(name="wing", surfaces=(wing,),
                     reference=tl.Reference(area=0.9, chord=0.3, span=3.0))
    assert lift_gap_floor(ac.reference) == pytest.approx(
        2 * math.pi * 10 / (2 + math.sqrt(104)) * math.radians(2), rel=1e-12)
    res = tl.solve(ac, tl.FlightCondition(speed=20.0, alpha=math.radians(-2.0), altitude=0.0),
                   "panel")
    assert abs(res.loading.CL) < 0.01 and res.warnings == ()


def test_panel_wake_along_the_freestream_or_x(ice):
    # at alpha 0 the two wakes coincide; at 20 deg the wake along the freestream (default)
    # carries more lift and a nose-down Cm where the wake along x gave nose-up, and its
    # pressure lift sits closer to its Trefftz lift (measured, 12 x 16 a side: CN 0.6769 /
    # 0.6499, Cm -0.0052 / +0.0030, gap -6.0 / -8.3 %)
    zero = [tl.solve(ice, fc(alpha=0.0), "panel", n_chord=12, n_span=16, wake=w)
            for w in ("freestream", "x")]
    assert zero[0].CN == zero[1].CN and zero[0].settings["wake"] == "flat, along 1, 0, 0"
    free, along_x = (tl.solve(ice, fc(alpha=tl.deg(20.0)), "panel", n_chord=12, n_span=16,
                              wake=w) for w in ("freestream", "x"))
    assert free.settings["wake"] == "flat, along 0.939693, 0, 0.34202"
    assert free.CN > along_x.CN * 1.03 and free.Cm < 0 < along_x.Cm
    gaps = [r.diagnostics.checks["lift_gap"] for r in (free, along_x)]
    assert abs(gaps[0]) < abs(gaps[1])
    with pytest.raises(tl.InputError, match="wake: got 'body'"):
        tl.solve(ice, fc(), "panel", wake="body")


def test_moment_reference_transfer(rect_factory):
    # moving the reference point aft by dx: Cm' = Cm + CN dx / c (lift now ahead of it)
    ac = rect_factory(n_chord=6, n_span=6)
    dx = 0.3
    moved = ac.model_copy(update={"reference": ac.reference.model_copy(
        update={"point": (dx, 0.0, 0.0)})})
    for fid in ("vlm", "panel"):
        a, b = tl.solve(ac, fc(), fid), tl.solve(moved, fc(), fid)
        assert b.Cm == pytest.approx(a.Cm + a.CN * dx / ac.reference.chord, abs=1e-10)
        assert b.CN == pytest.approx(a.CN, rel=1e-12)


def test_goethert_rule_vlm(rect_factory):
    # CL(M) on a wing = CL(M -> 0) on the wing stretched by 1/beta in x, divided by beta
    ac = rect_factory(airfoil=None, n_chord=6, n_span=10)
    mach = 0.6
    b = math.sqrt(1 - mach**2)
    w = ac.surfaces[0]
    sections = tuple(s.model_copy(update={"chord": s.chord / b}) for s in w.sections)
    stretched = ac.model_copy(update={"surfaces": (w.model_copy(update={"sections": sections}),),
                                      "reference": ac.reference.model_copy(
                                          update={"area": ac.reference.area / b})})
    compressible = tl.solve(ac, fc(mach=mach), "vlm")
    incompressible = tl.solve(stretched, fc(mach=1e-9), "vlm")
    assert compressible.CL == pytest.approx(incompressible.CL / b, rel=1e-9)


def test_goethert_rule_panel():
    # Cp on a sphere at M = Cp on the x-stretched sphere (a = 1/beta) at M -> 0, over beta^2
    mach, r = 0.5, 1.0
    b = math.sqrt(1 - mach**2)
    ac = rectangular_wing()
    sphere, ellipsoid = tl.sphere(r, 12, 24), tl.ellipsoid(r / b, r, r, 12, 24)
    from tailless.aero.panel.steady import PanelSolver
    cond = fc(alpha=0.0)
    cp_m = PanelSolver(ac, sphere, mach).solve_one(cond).surface["cp"]
    cp_0 = PanelSolver(ac, ellipsoid, 0.0).solve_one(cond.replace(mach=1e-9)).surface["cp"]
    assert np.allclose(cp_m, cp_0 / b**2, atol=1e-9)


def test_viscous_correction_eqs_20_to_24(ice):
    dcd0 = 0.01
    a = tl.solve(ice, fc(), "vlm", n_chord=8, n_span=8)
    b = tl.solve(ice, fc(), "vlm", n_chord=8, n_span=8, viscous=dcd0)
    alpha = fc().alpha
    assert b.CA == pytest.approx(a.CA + dcd0 * math.cos(alpha), abs=1e-12)   # Eq. 21
    assert b.CN == pytest.approx(a.CN + dcd0 * math.sin(alpha), abs=1e-12)   # Eq. 20
    assert b.CD == pytest.approx(a.CD + dcd0, abs=1e-12)
    dz = float(b.mesh.corners[..., 2].mean()) - ice.reference.point[2]
    assert b.Cm == pytest.approx(a.Cm + dz / ice.reference.chord * dcd0 * math.cos(alpha),
                                 abs=1e-12)                                    # Eq. 24
    est = tl.solve(ice, fc(), "panel", n_chord=8, n_span=8, viscous=True)
    # turbulent flat plate at Re ~ 5.6e7 on the MAC: Cf ~ 0.0023, Swet/Sref ~ 2.0, FF ~ 1.1
    assert 0.004 < est.settings["dCD0"] < 0.006


def test_several_conditions_share_one_factorization(ice):
    # the wake along x: one factorization for every alpha
    conds = [fc(alpha=tl.deg(a)) for a in (0.0, 2.0, 4.0, 6.0)]
    many = tl.solve(ice, conds, "panel", n_chord=8, n_span=8, wake="x")
    assert [r.settings["linear_solver"] for r in many] == ["LU"] * 4
    one = tl.solve(ice, conds[2], "panel", n_chord=8, n_span=8, wake="x")
    assert one.settings["linear_solver"] == "GMRES"
    assert many[2].CN == pytest.approx(one.CN, rel=1e-8)
    # the default wake along the freestream: one per flow angle, shared by the rates
    rates = [fc(alpha=tl.deg(4.0), q=q) for q in (0.0, 0.05, 0.1)]
    many = tl.solve(ice, rates + conds[:2], "panel", n_chord=8, n_span=8)
    assert [r.settings["linear_solver"] for r in many] == ["LU"] * 3 + ["GMRES"] * 2
    assert many[0].CN == pytest.approx(tl.solve(ice, rates[0], "panel", n_chord=8,
                                                n_span=8).CN, rel=1e-8)
    calls = []      # progress: once per shared system, then done
    tl.solve(ice, rates + conds[:2], "panel", n_chord=8, n_span=8,
             progress=lambda *a: calls.append(a))
    assert [c[:2] for c in calls] == [(0, 3), (1, 3), (2, 3), (3, 3)] and calls[-1][2] == "done"
    vlm = tl.solve(ice, conds, "vlm", n_chord=8, n_span=8)
    assert np.allclose([r.CL for r in vlm],
                       [tl.solve(ice, c, "vlm", n_chord=8, n_span=8).CL for c in conds])


def test_wake_length_does_not_matter(ice):
    a = tl.solve(ice, fc(), "panel", n_chord=8, n_span=8, wake_length=50)
    b = tl.solve(ice, fc(), "panel", n_chord=8, n_span=8, wake_length=200)
    assert b.CN == pytest.approx(a.CN, rel=1e-3)


def test_panels_target_and_result_contents(ice):
    res = tl.solve(ice, fc(), "panel", panels=2500)
    assert 2000 < res.settings["panels"] < 3000
    for key in ("cp", "velocity", "doublet", "source"):
        assert len(res.surface[key]) == res.mesh.n_panels
    # flow tangency: the surface velocity has no normal component (to the gradient's accuracy)
    vn = np.einsum("ij,ij->i", res.surface["velocity"], res.mesh.normals)
    assert np.abs(vn).max() < 0.02 * fc().V
    assert res.CN == res.coefficients.CN and res.coefficients.to_dict()["CA"] == res.CA
    lat = tl.solve(ice, fc(), "vlm", panels=1152)
    assert abs(lat.settings["panels"] - 1152) < 80


@pytest.mark.parametrize("bad, message", [
    (dict(fidelity="cfd"), "fidelity: got 'cfd'"),
    (dict(fidelity="les"), "fidelity: got 'les'; expected one of vlm, panel, euler, rans"),
    (dict(fidelity="panel", vortex_lift=True), "vortex_lift"),
    (dict(panels=3, fidelity="vlm"), "panels: got 3"),
    (dict(panels=500, n_chord=4), "not both"),
    (dict(viscous=-1.0), "viscous"),
    (dict(n_chord=0), "n_chord: got 0; expected a whole number from 1 to 400"),
    (dict(n_span=2.5), "n_span: got 2.5"),
    (dict(n_chord="8"), "n_chord: got '8'"),
    (dict(fidelity="panel", n_chord=6, n_span=6, wake_length=0.0), "wake_length: got 0.0"),
    # a dense system larger than any machine's memory (24 N^2 bytes): refused before meshing
    (dict(panels=10**9), r"panels: got 1000000000; expected at most [\d,]+ unknowns"),
    (dict(n_chord=10**5, n_span=10**5),
     r"n_chord: got 100000; expected a whole number from 1 to 400"),
    (dict(n_chord=400, n_span=2000), r"n_chord 400 x n_span 2000: got \d+; expected at most"),
])
def test_solver_errors(ice, bad, message):
    kw = dict(fidelity="vlm")
    kw.update(bad)
    fid = kw.pop("fidelity")
    with pytest.raises(tl.InputError, match=message):
        tl.solve(ice, fc(), fid, **kw)


def test_mach_and_control_errors(ice):
    with pytest.raises(tl.InputError, match="mach: got 0.95; expected a subsonic"):
        tl.solve(ice, fc(mach=0.95), "panel", n_chord=6, n_span=6)
    with pytest.raises(tl.InputError, match="mach: got 1.2"):
        tl.solve(ice, fc(mach=1.2), "vlm")
    with pytest.raises(tl.InputError, match="control: got 'rudder'"):
        tl.solve(ice, fc(deflections={"rudder": 0.1}), "vlm")
    with pytest.raises(tl.InputError, match="condition"):
        tl.solve(ice, "alpha=3", "vlm")


def test_rates_and_aircraft_errors(ice):
    # at q = 20 rad/s (q c / 2V = 0.86) the foremost control points of this 6 x 6 mesh, 5.7 m
    # ahead of the reference point, move at 1.1 times the flight speed (102 m/s)
    for fid in ("vlm", "panel"):
        with pytest.raises(tl.InputError, match=r"body rates \(p, q, r\): got \(0.0, 20.0, "
                                                r"0.0\); expected .* up to 1.1\d* times"):
            tl.solve(ice, fc(q=20.0), fid, n_chord=6, n_span=6)
    assert tl.solve(ice, fc(q=1.0), "vlm", n_chord=6, n_span=6).Cm < 0   # a damped rate passes
    with pytest.raises(tl.InputError, match="aircraft: got 'NoneType'; expected an Aircraft"):
        tl.solve(None, fc(), "vlm")
    with pytest.raises(tl.InputError, match="n_span: got -1"):
        tl.vortex_lattice(ice, 6, -1)


def test_a_surface_in_another_wake_plane_is_warned_of():
    # a tail in its wing's wake plane: the wing's trailing legs pass beside the tail's control
    # points and the forces depend on where the strips fall (measured Cm_alpha -2.594 / -2.266 /
    # -1.382 with 7 / 9 / 20 tail strips a side); 0.1 m (a fifth of the tail chord) above it the
    # lattice converges and nothing is said
    cond = tl.FlightCondition(mach=0.02, alpha=tl.deg(4.0), altitude=0.0)
    with pytest.warns(UserWarning, match=r"control point\(s\) of 'tail' lie in the wake of "
                                         r"'wing', within 0.25 strip widths"):
        res = tl.solve(parse_avl(avl_wing_and_tail(9, 0.0)), cond, "vlm")
    assert [w.code for w in res.warnings] == ["wake_plane"]
    assert res.warnings[0].surfaces == ("tail", "wing") and len(res.warnings[0].panels) > 0
    cm_alpha = []
    for strips in (7, 13):
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            der = tl.derivatives(parse_avl(avl_wing_and_tail(strips, 0.1)), cond, "vlm",
                                 controls=())
        cm_alpha.append(der["Cm_alpha"])
    assert cm_alpha[0] == pytest.approx(cm_alpha[1], rel=2e-3)   # measured -2.6099 / -2.6110


def test_a_wake_through_another_surface_is_warned_of(ice):
    # the AVL sample's wing (2 deg incidence) and its fin behind it: at alpha 4 deg the wing's
    # wake along the freestream cuts the fin (measured CY_beta -0.377 against -0.317 with the
    # wake along x, which passes below it; CL at 2 deg 0.461 / 0.494), so with a surface
    # behind another's trailing edge the default wake is along x; the ICE 101, with its tips
    # and elevons deflected, never meets its own wake, and keeps the freestream's
    from tests.test_avl import SAMPLE
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        plane = parse_avl(SAMPLE)
    assert surface_in_wake(plane) == ("Wing", "Fin") and surface_in_wake(ice) is None
    cond = tl.FlightCondition(mach=0.2, alpha=tl.deg(4.0), altitude=0.0)
    with pytest.warns(UserWarning, match=r"the wake of 'Wing' passes through or along \d+ "
                                         r"panel\(s\) of 'Fin'"):
        crossed = tl.solve(plane, cond, "panel", wake="freestream")
    crossings = [w for w in crossed.warnings if w.code == "wake_crossing"]
    assert crossings and crossings[0].surfaces == ("Wing", "Fin")
    assert "passes through" in crossings[0].message
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        default = tl.solve(plane, cond, "panel")
    assert default.settings["wake"] == "flat, along 1, 0, 0"
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        tl.solve(ice, fc(alpha=tl.deg(20.0), deflections={"amt_right": tl.deg(30.0),
                                                          "elevon_left": tl.deg(-30.0)}),
                 "panel", n_chord=8, n_span=10)


def wing_and_fin(x: float, z: float = 0.0) -> tl.Aircraft:
    """A 12 % wing (chord 1 to 0.6 m, span 4 m) and a centreline fin with its root leading edge
    at (x, 0, z)."""
    wing = tl.LiftingSurface(name="wing", mirrored=True, n_chord=8, n_span=8, sections=(
        tl.Section(leading_edge=(0, 0, 0), chord=1.0, airfoil="NACA 0012"),
        tl.Section(leading_edge=(0.3, 2, 0), chord=0.6, airfoil="NACA 0012")))
    fin = tl.LiftingSurface(name="fin", n_chord=6, n_span=4, sections=(
        tl.Section(leading_edge=(x, 0, z), chord=0.6, airfoil="NACA 0010"),
        tl.Section(leading_edge=(x + 0.3, 0, z + 0.8), chord=0.4, airfoil="NACA 0010")))
    return tl.Aircraft(name="t", surfaces=(wing, fin),
                       reference=tl.Reference(area=3.2, chord=0.8, span=4.0))


def test_overlapping_components_are_warned_of():
    # a fin whose root stands inside the wing: both volumes are held at zero potential, and
    # the solution is void (measured CL 0.238 at beta 0, against 0.208 with the fin behind)
    cond = tl.FlightCondition(mach=0.1, alpha=0.0, altitude=0.0)
    with pytest.warns(UserWarning) as record:
        buried = tl.solve(wing_and_fin(0.3), cond, "panel")
    said = [w for w in buried.warnings if w.code == "overlap"]
    assert said and "panel(s) of 'fin' lie inside 'wing'" in said[0].message
    assert said[0].surfaces == ("fin", "wing")
    assert np.all(buried.mesh.component[list(said[0].panels)] ==
                  buried.mesh.component_names.index("fin"))
    assert {str(w.message) for w in record} >= {w.message for w in said}
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        tl.solve(wing_and_fin(1.5, 0.01), cond, "panel", wake="x")


def test_surfaces_meeting_end_to_end_are_joined_or_refused_by_the_panel_method():
    # a winglet standing on a wing's tip as a surface of its own (AVL files are built so): at
    # equal chordwise counts the two end sections, each laid in the plane bisecting the two
    # surfaces' directions as one surface's interior section is, coincide node for node and the
    # two pieces mesh as one closed component. Before, each end section lay square to its own
    # surface: the two caps crossed along their mean lines and the influence matrix was
    # singular (scipy's "Factor is exactly singular")
    geometry = parse_avl(avl_flying_wing()[0])
    thick = geometry.model_copy(update={"surfaces": tuple(s.model_copy(update={
        "sections": tuple(sec.model_copy(update={"airfoil": tl.Airfoil.naca4("0010")})
                          for sec in s.sections)}) for s in geometry.surfaces)})
    at_4 = tl.FlightCondition(mach=0.1, alpha=math.radians(4.0), altitude=0.0)
    joined = tl.solve(thick, at_4, "panel", n_chord=12, n_span=20)
    assert joined.mesh.component_names == ("winglet_left+wing+winglet_right",)
    # the same winglets as sections of the wing's own surface (a 90-deg turn), measured:
    # CL 0.3160 (1,272 panels), the two surfaces joined 0.3185 (2,424 panels), the lattice
    # 0.3026 / 0.3023
    wing, winglet = thick.surfaces
    bent = thick.model_copy(update={"controls": (), "surfaces": (wing.model_copy(update={
        "sections": wing.sections + winglet.sections[1:], "n_span": 28}),)})
    assert joined.CL == pytest.approx(tl.solve(bent, at_4, "panel").CL, rel=0.02)
    assert joined.CL == pytest.approx(joined.loading.CL, rel=0.02)   # pressure against wake
    # at their own chordwise counts (12 and 8) the ends cannot be joined: refused, saying why
    with pytest.raises(tl.MeshError, match=r"'wing' and 'winglet_left' meet end to end .* "
                                            r"12 and 8 chordwise panels a side"):
        tl.solve(thick, at_4, "panel")
    assert tl.solve(thick, at_4, "vlm").CL > 0


def test_a_wing_of_two_surfaces_meshes_as_one():
    # a cambered wing built of an inner and an outer SURFACE with a dihedral break at the
    # joint (the common AVL layout) against the same wing as one surface. Before the end
    # sections took the joint's bisecting plane, measured: the lattice's CL 0.5272 against
    # 0.4951 as one surface (AVL 3.40, both in one COMPONENT: 0.4945), the panel method's
    # caps lay on each other (0.5264, 'overlapping components' warned)
    # With the same strips in both (8 per section interval) the two are the same to rounding.
    # A steeply raised, swept outer panel (43 deg) also had the default wake along x, not the
    # freestream: its mirror pair's trailing edge was interpolated across the gap between its
    # halves, and the inner wing's root found behind it
    from tailless.aero.panel.wake import surface_in_wake

    def wing(split: bool, kink=(0.05, 0.8, 0.0), tip=(0.15, 1.5, 0.1), chords=(0.3, 0.3, 0.2)):
        af = tl.Airfoil.naca4("2412")
        root, kink, tip = (tl.Section(leading_edge=le, chord=c, airfoil=af, n_span=8) for le, c
                           in zip(((0, 0, 0), kink, tip), chords))
        surfaces = ((("inner", (root, kink)), ("outer", (kink, tip))) if split else
                    (("wing", (root, kink, tip)),))
        return tl.Aircraft(name="wing", reference=tl.Reference(area=0.9, chord=0.3, span=3.0),
                           surfaces=tuple(tl.LiftingSurface(name=n, sections=secs, mirrored=True,
                                                            n_chord=10) for n, secs in surfaces))
    cond = tl.FlightCondition(speed=20.0, alpha=math.radians(4.0), altitude=0.0)
    for shape in ({}, {"kink": (0.26, 1.89, 0.02), "tip": (2.27, 2.53, 0.6),
                       "chords": (1.2, 0.65, 0.3)}):
        assert surface_in_wake(wing(True, **shape)) is None
        for fidelity in ("vlm", "panel"):
            one, two = (tl.solve(wing(split, **shape), cond, fidelity) for split in (False, True))
            assert two.CL == pytest.approx(one.CL, rel=1e-9) and \
                two.Cm == pytest.approx(one.Cm, rel=1e-9)
    assert two.mesh.component_names == ("outer_left+inner+outer_right",)


def test_a_flap_over_two_surfaces_with_a_tapering_hinge_meshes_closed():
    # the flap's hinge at 70 % of the inner wing's root chord, 75 % at the joint and on over
    # the outer wing: each surface had put the hinge line on the node nearest its own median
    # fraction, other nodes at the joint, and the two end rings could not be joined (refused)
    af = tl.Airfoil.naca4("0012")
    root, kink, tip = (tl.Section(leading_edge=le, chord=c, airfoil=af, n_span=8) for le, c in
                       (((0, 0, 0), 1.2), ((0.3, 1.5, 0.05), 0.8), ((0.8, 3.0, 0.2), 0.4)))
    surfaces = tuple(tl.LiftingSurface(name=n, sections=secs, mirrored=True, n_chord=10)
                     for n, secs in (("inner", (root, kink)), ("outer", (kink, tip))))
    flaps = tuple(tl.ControlSurface(name="flap", kind="flap", surface=n, span=span,
                                    hinge=hinge, side="both")
                  for n, span, hinge in (("inner", (0.3, surfaces[0].semispan), (0.7, 0.75)),
                                         ("outer", (0.0, 1.0), (0.75, 0.75))))
    plane = tl.Aircraft(name="two", surfaces=surfaces, controls=flaps,
                        reference=tl.Reference(area=3.6, chord=0.6, span=6.0))
    for angle in (0.0, 10.0):
        mesh = tl.panel_mesh(plane, deflections={"flap": math.radians(angle)})
        assert mesh.component_names == ("outer_left+inner+outer_right",)


def test_a_fin_standing_on_the_wake_sheet_is_warned_of():
    # the wing's wake along x lines the root cap of a fin standing on the wing's plane behind
    # it: measured CL 0.172 and CY_beta -0.54, against 0.2115 and -0.30 with the fin 0.01 m up
    cond = tl.FlightCondition(mach=0.1, alpha=0.05, altitude=0.0)
    with pytest.warns(UserWarning, match=r"the wake of 'wing' passes through or along \d+ "
                                         r"panel\(s\) of 'fin'"):
        tl.solve(wing_and_fin(1.5), cond, "panel", wake="x")


def test_image_plane(ice):
    # both solvers mirror the aircraft in AVL's z image plane (the lattice against AVL itself
    # in test_avl_reference.py): over the ground the ICE 101 lifts more and with less induced
    # drag; the panel method's wake then runs along x by default, and one along the freestream,
    # which would pass through the plane, is refused, as is a plane through the aircraft
    ground = ice.model_copy(update={"z_symmetry": 1, "z_symmetry_plane": -2.0})
    for fid in ("vlm", "panel"):
        free, near = (tl.solve(ac, fc(), fid, n_chord=6, n_span=6) for ac in (ice, ground))
        assert near.CL > free.CL * 1.05 and near.CDi / near.CL**2 < free.CDi / free.CL**2
    assert near.settings["wake"] == "flat, along 1, 0, 0"
    with pytest.raises(tl.InputError, match="wake: got 'along .*'; expected a wake along x"):
        tl.solve(ground, fc(), "panel", n_chord=6, n_span=6, wake="freestream")
    through = ice.model_copy(update={"z_symmetry": 1, "z_symmetry_plane": 0.0})
    for fid in ("vlm", "panel"):
        with pytest.raises(tl.InputError, match=r"z_symmetry_plane: got 0.0; expected a z "
                                                r"image plane with the whole aircraft on one"):
            tl.solve(through, fc(), fid, n_chord=6, n_span=6,
                     **({"wake": "x"} if fid == "panel" else {}))


def test_ground_images_are_the_mirrored_aircraft():
    # over the ground (iZsym 1) the flow is that about the aircraft and its mirror image in
    # the plane, at alpha 0 where the freestream is symmetric about it too: the same
    # circulation (lattice) and pressures (panel method) to rounding, and half the pair's drag
    def wing(z, twist, name):
        return tl.LiftingSurface(name=name, mirrored=True, n_chord=10, n_span=8, sections=(
            tl.Section(leading_edge=(0, 0, z), chord=1.0, twist=twist, airfoil="NACA 0012"),
            tl.Section(leading_edge=(0.3, 2, z), chord=0.6, twist=twist, airfoil="NACA 0012")))
    z0, twist, ref = -0.4, tl.deg(4.0), tl.Reference(area=3.2, chord=0.8, span=4.0)
    imaged = tl.Aircraft(name="over the ground", surfaces=(wing(0.0, twist, "wing"),),
                         reference=ref, z_symmetry=1, z_symmetry_plane=z0)
    pair = tl.Aircraft(name="and its mirror image", reference=ref, surfaces=(
        wing(0.0, twist, "wing"), wing(2 * z0, -twist, "mirror")))
    cond = tl.FlightCondition(speed=10.0, alpha=0.0, altitude=0.0)
    a, b = (tl.solve(ac, cond, "vlm") for ac in (imaged, pair))
    n = len(a.surface["gamma"])
    assert np.abs(a.surface["gamma"] - b.surface["gamma"][:n]).max() < 1e-12
    assert a.CDi == pytest.approx(b.CDi / 2, rel=1e-9)
    a, b = (tl.solve(ac, cond, "panel", wake="x") for ac in (imaged, pair))
    real = b.mesh.component == 0
    assert np.abs(a.surface["cp"] - b.surface["cp"][real]).max() < 1e-8   # measured 7.5e-10
    assert a.CDi == pytest.approx(b.CDi / 2, rel=1e-6)
    assert a.CL > 0.3 and abs(b.CZ) < 1e-10

def test_ice101_tips_carry_no_cp_spikes(ice):
    # the ICE 101 at the paper's trim (M 0.3, alpha 3.76 deg), 3,120 panels: its flat tip caps
    # had a 2e-7 m^2 triangle at the sharp trailing edge with Cp -29,013 (the tip strip's
    # potential jump over 0.2 mm) and quads of -1,454 and -286 beside it. Pinched where thinner
    # than the tip strip is wide, the lowest Cp is -5.7 (the tip strip's trailing-edge panel,
    # at the corner of tip and trailing edge); the highest stays the nose's 0.300, the surface
    # gradient not reaching across the folds (across them it gave 0.73 at the tip)
    res = tl.solve(ice, tl.FlightCondition(mach=0.3, alpha=math.radians(3.76), altitude=0.0),
                   "panel", panels=3000)
    cp = res.surface["cp"]
    assert res.settings["panels"] == 3120 and len(res.mesh.folds) > 0
    assert cp.min() > -10.0 and cp.max() < 0.35


def test_a_lattice_too_coarse_for_its_deflection_warns(ice):
    # the ICE 101's elevons at -30 deg, alpha 10 deg: on 322 vortices (2 chordwise panels on
    # the elevons) CL -0.026 against -0.050 on 2,958, and the elevons' strips take 43 % of the
    # wing's largest strip load from the induced velocity; on 1,190 vortices 18 % (no warning),
    # CL -0.044, Cm within 0.7 % of 2,958's
    cond = tl.FlightCondition(mach=0.12, alpha=math.radians(10.0), altitude=0.0,
                              deflections={"elevon_left": math.radians(-30.0),
                                           "elevon_right": math.radians(-30.0)})
    coarse, fine = (tl.solve(ice, cond, "vlm", panels=n) for n in (300, 1200))
    assert coarse.diagnostics.has("induced_share") and not fine.diagnostics.has("induced_share")
    assert coarse.diagnostics.checks["induced_share"] == pytest.approx(0.43, abs=0.01)
    assert fine.diagnostics.checks["induced_share"] == pytest.approx(0.18, abs=0.01)
