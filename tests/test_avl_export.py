"""AVL export: the file read back by our AVL import gives the same lattice results, and AVL
itself (AVL 3.40 through optvl) agrees with our lattice on the exported ICE 101."""

import math
import warnings

import pytest

import tailless as tl
from tailless.io.avl import parse_avl
from tailless.io.avl_export import avl_text
from tests.test_avl import SAMPLE
from tests.validation.wings import run_avl

COND = tl.FlightCondition(mach=0.3, alpha=tl.deg(3.76), density=1.10557, temperature=287.371)


def export_and_read(aircraft, tmp_path):
    path = tmp_path / "exported.avl"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")      # spoilers are left out, with a warning
        tl.save_aircraft(aircraft, path)
    return path, tl.load_aircraft(path)


def test_ice101_round_trip(tmp_path):
    # the ICE 101's one-sided elevons make two AVL surfaces, its leading-edge flaps a negative
    # Xhinge and gain, its all-moving tips Xhinge 0 (read back hinged at the leading edge, so
    # left undeflected here); read back, the lattice gives the same forces. AVL files carry no
    # deflection limits, so the controls come back with +-90 deg and their blend zones with
    # more strips (5 for 2 or 3): measured 7e-5 relative in CL and 6e-5 in Cm undeflected,
    # 1.1 % in Cm with the elevon and the leading-edge flap deflected
    ice = tl.ice101()
    with pytest.warns(UserWarning) as record:
        text = avl_text(ice)
    assert sorted(str(w.message).split("'")[1] for w in record) == ["ssd_left", "ssd_right"]
    assert all("has no AVL counterpart" in str(w.message) for w in record)
    assert text.count("SURFACE") == 2 and "ssd_right" not in text
    assert text.count("COMPONENT\n1\n") == 2   # one component: no AVL core between them
    _, back = export_and_read(ice, tmp_path)
    deflected = COND.replace(deflections={"elevon_right": tl.deg(5.0), "dlef_left": tl.deg(10.0)})
    for cond, rel in ((COND, 3e-4), (COND.replace(beta=tl.deg(3.0), p=0.05), 3e-4),
                      (deflected, 0.02)):
        a, b = (tl.solve(ac, cond, "vlm") for ac in (ice, back))
        for name in ("CL", "CY", "Cl", "Cm", "Cn"):
            assert getattr(b, name) == pytest.approx(getattr(a, name), rel=rel, abs=1e-4), name


def test_mirrored_controls_round_trip(tmp_path):
    # AVL's sample: an aileron (SgnDup -1) and a flap on a YDUPLICATE wing stay one surface
    plane = parse_avl(SAMPLE)
    path, back = export_and_read(plane, tmp_path)
    assert "YDUPLICATE" in path.read_text()
    cond = tl.FlightCondition(speed=30.0, alpha=tl.deg(4.0), altitude=0.0,
                              deflections={"aileron": tl.deg(5.0), "flap": tl.deg(10.0)})
    a, b = (tl.solve(ac, cond, "vlm") for ac in (plane, back))
    # the sections the export adds at control and blend-zone edges between the NACA 2412 and
    # 0012 carry a 41-point blend of the two, whose camber differs slightly from the analytic
    # blend: measured 1e-5 relative in CL
    for name in ("CL", "Cl", "Cm", "Cn"):
        assert getattr(b, name) == pytest.approx(getattr(a, name), rel=1e-4, abs=1e-9), name


def test_a_control_in_two_parts_round_trips(tmp_path):
    # a flap over three sections whose hinge line bends is two parts of one control; the
    # export writes one CONTROL line per section with each part's own hinge (it had taken one
    # part's hinge line for both and written two lines at the shared section: CL 0.9346
    # against 0.9547 at 10 deg, measured)
    flap = "CONTROL\nflap 1.0 0.75 0.0 0.0 0.0 1.0\n"
    sections = "".join(f"SECTION\n{x} {y} 0.0 {c} 0.0\nNACA\n2412\n{flap}"
                       for x, y, c in ((0, 0, 0.3), (0.05, 0.8, 0.3), (0.15, 1.5, 0.2)))
    plane = parse_avl("cranked wing\n0.0\n0 0 0.0\n0.9 0.3 3.0\n0.1 0.0 0.0\nSURFACE\nwing\n"
                      "10 1.0 16 1.0\nYDUPLICATE\n0.0\n" + sections)
    path, back = export_and_read(plane, tmp_path)
    assert len(plane.controls) == len(back.controls) == 2
    cond = tl.FlightCondition(speed=20.0, alpha=tl.deg(4.0), altitude=0.0,
                              deflections={"flap": tl.deg(10.0)})
    a, b = (tl.solve(ac, cond, "vlm").CL for ac in (plane, back))
    assert b == pytest.approx(a, rel=1e-6)


def test_a_straight_hinge_on_a_twisted_wing_stays_one_part(tmp_path):
    # the export writes Xhinge as our hinge fraction of the chord's x extent; the import read
    # the hinge points as |Xhinge| chord along x, so on twisted sections a straight hinge line
    # seemed to bend (by chord (1 - cos twist)) and came back cut into parts, each with blend
    # zones of its own: the lattice changed
    af = tl.Airfoil.naca4("2412")
    wing = tl.LiftingSurface(name="wing", mirrored=True, n_chord=10, n_span=12, sections=tuple(
        tl.Section(leading_edge=(x, y, 0.0), chord=c, twist=math.radians(t), airfoil=af)
        for x, y, c, t in ((0.0, 0.0, 1.0, 2.0), (0.6, 2.0, 0.5, -3.0))))
    flap = tl.ControlSurface(name="flap", kind="flap", surface="wing", span=(0.4, 1.6),
                             hinge=(0.7, 0.75), side="both", limits=(-1.5, 1.5))
    plane = tl.Aircraft(name="twisted", surfaces=(wing,), controls=(flap,),
                        reference=tl.Reference(area=3.0, chord=0.75, span=4.0))
    _, back = export_and_read(plane, tmp_path)
    assert len(back.controls) == 1
    cond = tl.FlightCondition(speed=20.0, alpha=tl.deg(4.0), altitude=0.0,
                              deflections={"flap": tl.deg(10.0)})
    a, b = (tl.solve(ac, cond, "vlm").CL for ac in (plane, back))
    assert b == pytest.approx(a, rel=1e-4)


def test_an_elevon_at_a_winglet_round_trips(tmp_path):
    # the export lays its SECTIONs at the stations of our lattice, which at a matched joint
    # (the winglet on the wing tip) has no ramp for the elevon reaching it; the export had
    # sampled the panel mesh's stations, with the ramp's blend zone, and the lattice read back
    # had other strips
    from tests.validation.wings import avl_flying_wing
    plane = parse_avl(avl_flying_wing()[0])
    _, back = export_and_read(plane, tmp_path)
    cond = tl.FlightCondition(speed=30.0, alpha=tl.deg(4.0), altitude=0.0,
                              deflections={"elevon": tl.deg(5.0)})
    lattices = [tl.vortex_lattice(ac) for ac in (plane, back)]
    assert [s.shape for s in lattices[0].surfaces] == [s.shape for s in lattices[1].surfaces]
    a, b = (tl.solve(ac, cond, "vlm") for ac in (plane, back))
    assert b.CL == pytest.approx(a.CL, rel=1e-4) and b.Cm == pytest.approx(a.Cm, rel=1e-4)


def test_lift_slope_factors_round_trip(tmp_path):
    # CLAF is written where it is not 1, at the added sections as the airfoils blend, so the
    # lattice read back is the same (measured: CL equal to 1e-5)
    plane = parse_avl(SAMPLE.replace("0012\nCONTROL\naileron", "0012\nCLAF\n1.2\nCONTROL\n"
                                     "aileron"))
    path, back = export_and_read(plane, tmp_path)
    assert "CLAF" in path.read_text()
    assert back.surface("Wing").sections[-1].lift_slope_factor == pytest.approx(1.2)
    cond = tl.FlightCondition(speed=30.0, alpha=tl.deg(4.0), altitude=0.0)
    a, b = (tl.solve(ac, cond, "vlm").CL for ac in (plane, back))
    assert b == pytest.approx(a, rel=1e-4)
    assert a > tl.solve(parse_avl(SAMPLE), cond, "vlm").CL    # the factor counts


def test_avl_agrees_on_the_exported_ice101(tmp_path):
    # AVL 3.40 (optvl) on our export against our lattice without trailing-leg forces (AVL 3.40's
    # default); measured: CL 0.13353 / 0.13338, CL_alpha 2.0251 / 2.0224, Cl_beta -0.04160 /
    # -0.04176, Cl_p -0.14045 / -0.14039, Cl_r 0.03047 / 0.03045, Cm_q -0.5397 / -0.5407 (-0.5373
    # before the lattice took AVL's chordwise rule)
    pytest.importorskip("optvl", reason="optvl (AVL) is in the 'test' extra")
    ice = tl.ice101()
    path, _ = export_and_read(ice, tmp_path)
    avl = run_avl(path, 3.76, 0.3)
    theirs, derivs = avl.get_total_forces(), avl.get_stab_derivs()
    controls = ("elevon_right", "amt_right", "dlef_right")
    ours = tl.derivatives(ice, COND, "vlm", controls=controls, trailing_legs=False)
    assert ours.base["CL"] == pytest.approx(theirs["CL"], rel=2e-3)
    # Trefftz-plane drag, measured 0.0032987 / 0.0032909 (its CDff)
    assert ours.base["CD"] == pytest.approx(theirs["CDff"], rel=5e-3)
    for name, key in (("CL_alpha", "dCL/dalpha"), ("Cl_beta", "dCl'/dbeta"),
                      ("Cl_p", "dCl'/dp'"), ("CL_q", "dCL/dq'"), ("Cl_r", "dCl'/dr'")):
        assert ours[name] == pytest.approx(derivs[key], rel=5e-3), name
    for name, key in (("Cn_beta", "dCn'/dbeta"), ("Cn_p", "dCn'/dp'"), ("Cm_alpha", "dCm/dalpha")):
        assert ours[name] == pytest.approx(derivs[key], abs=1e-3), name
    assert ours["Cm_q"] == pytest.approx(derivs["dCm/dq'"], rel=0.005)
    # control derivatives (AVL's per degree): measured, ours / AVL, elevon CL 0.3599 / 0.3582,
    # Cl -0.05207 / -0.05194; all-moving tip CL 0.04502 / 0.04473; leading-edge flap CL
    # -0.00254 / -0.00253. With blend zones on the fixed side of each edge ours were 11, 18
    # and 12 % higher (geometry/stations.py)
    per_rad = 180.0 / math.pi
    avl_controls = avl.get_control_stab_derivs()
    for control, rel in (("elevon_right", 0.01), ("amt_right", 0.015), ("dlef_right", 0.03)):
        for coef, key in (("CL", "dCL"), ("Cm", "dCm"), ("Cl", "dCl'")):
            theirs_d = avl_controls[f"{key}/d{control}"] * per_rad
            assert ours[f"{coef}_{control}"] == pytest.approx(theirs_d, rel=rel, abs=2e-5), \
                (control, coef)


def test_avl_with_trailing_leg_forces_agrees_on_the_exported_ice101(tmp_path):
    # AVL's T option on (forces on the trailing legs' parts on the surface) against our default;
    # measured, ours / AVL: Cl_beta -0.05931 / -0.05919, Cn_beta 0.00390 / 0.00389, CY_p
    # 0.09516 / 0.09424, Cn_p -0.02729 / -0.02728, Cl_r 0.04225 / 0.04221 (without the legs'
    # forces Cl_beta -0.0416, CY_p 0.1106, Cn_p -0.0206). The controls' side force and yawing
    # moment part with the legs (elevon CY 0.0031 / -0.0056, Cn 0.0012 / 0.0045 per rad; 0.0057
    # / 0.0053 and 0.0013 / 0.0014 without): AVL tilts the normals of a deflected control and
    # keeps its legs in the undeflected plane, ours lie on the deflected surface (our linear
    # derivative equals the finite difference of deflected lattices), so they are not compared.
    pytest.importorskip("optvl", reason="optvl (AVL) is in the 'test' extra")
    ice = tl.ice101()
    path, _ = export_and_read(ice, tmp_path)
    derivs = run_avl(path, 3.76, 0.3, trailing_legs=True).get_stab_derivs()
    ours = tl.derivatives(ice, COND, "vlm", controls=())
    for name, key in (("Cl_beta", "dCl'/dbeta"), ("CY_p", "dCY/dp'"), ("Cl_p", "dCl'/dp'"),
                      ("Cl_r", "dCl'/dr'"), ("CY_r", "dCY/dr'")):
        assert ours[name] == pytest.approx(derivs[key], rel=0.01), name
    for name, key in (("Cn_beta", "dCn'/dbeta"), ("Cn_p", "dCn'/dp'"), ("Cn_r", "dCn'/dr'")):
        assert ours[name] == pytest.approx(derivs[key], abs=2e-4), name


def test_a_control_to_a_pointed_tip_round_trips(tmp_path):
    # a full-span elevon on the reference triangle reaches its pointed tip, where the hinge
    # line has no chord to be a fraction of: the export wrote 'nan' there, which the reader
    # then passed to the control's validation (a pydantic traceback); the fraction is now the
    # control's own, and a non-finite number in a CONTROL line is refused naming the line
    tri = tl.ice101("reference", n_chord=8, n_span=8)
    wing = tri.surfaces[0]
    elevon = tl.ControlSurface(name="elevon", kind="flap", surface=wing.name,
                               span=(0.0, wing.span_coordinates()[-1]), hinge=(0.8, 0.8),
                               side="both")
    plane = tri.model_copy(update={"controls": (elevon,)})
    path, back = export_and_read(plane, tmp_path)
    assert "nan" not in path.read_text()
    assert [c.hinge for c in back.controls] == [pytest.approx((0.8, 0.8))]
    cond = COND.replace(deflections={"elevon": tl.deg(5.0)})
    a, b = (tl.solve(ac, cond, "vlm") for ac in (plane, back))
    assert b.CL == pytest.approx(a.CL, rel=1e-6) and b.Cm == pytest.approx(a.Cm, rel=1e-6)
    broken = path.read_text().replace("elevon 1 0.8", "elevon 1 nan", 1)
    assert broken != path.read_text()
    with pytest.raises(tl.FileFormatError, match=r"line \d+: CONTROL: expected .*finite "
                                                 r"numbers\), got 'elevon 1 nan"):
        parse_avl(broken)
