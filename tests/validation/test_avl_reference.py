"""The vortex lattice against AVL itself.

Reference: AVL 3.40 (M. Drela and H. Youngren, Athena Vortex Lattice), run through optvl 2.5
(its Python interface to a compiled, modified AVL; https://github.com/joanibal/OptVL).
Both codes read the same AVL input file (ours through its AVL import), at the same lattice
(chordwise and spanwise counts and spacings) and Mach number; derivatives in stability axes, rates
p' q' r' (AVL's p b / 2V, q c / 2V, r b / 2V). AVL 3.40 by default puts no force on its trailing
legs, so ours run with ``trailing_legs=False``; with AVL's ``T`` option on (its LTRFORCE flag) both
load the legs' parts on the surface. AVL keeps its lattice flat and turns twist into tilted normals;
ours lies on the twisted surface, which adds the sideslip terms of the warped surface (its normals'
y components) that AVL leaves out, so sideslip derivatives are compared on untwisted wings only.
"""

import math

import pytest

import tailless as tl
from tests.validation.wings import (AVL_DERIVATIVES, avl_cambered, avl_flying_wing,
                                    avl_level_trim_modes, avl_rectangle, avl_swept,
                                    avl_with_vertical_surfaces, elliptic_wing, run_avl)

pytest.importorskip("optvl", reason="optvl (AVL) is in the 'test' extra")


def both(tmp_path, text, alpha_deg, mach, trailing_legs=False):
    """(AVL's CL and derivatives, ours) for one AVL file at alpha, Mach, with or without the
    forces on the trailing legs in both."""
    path = tmp_path / "wing.avl"
    path.write_text(text)
    avl = run_avl(path, alpha_deg, mach, trailing_legs)
    forces = avl.get_total_forces()
    theirs = {"CL": float(forces["CL"]), "CDi": float(forces["CDff"]), "Cm": float(forces["Cm"])}
    theirs.update({k: float(avl.get_stab_derivs()[v]) for k, v in AVL_DERIVATIVES.items()})
    ours = tl.derivatives(tl.load_aircraft(path),
                          tl.FlightCondition(mach=max(mach, 0.02), alpha=math.radians(alpha_deg),
                                             altitude=0.0), "vlm", controls=(),
                          trailing_legs=trailing_legs)
    return theirs, {"CL": ours.base["CL"], "CDi": ours.base["CD"], "Cm": ours.base["Cm"],
                    **{k: ours[k] for k in AVL_DERIVATIVES}}


@pytest.mark.parametrize("mach", [0.0, 0.5])
def test_rectangle_against_avl(tmp_path, mach):
    # measured at M 0: CL 0.25163 / 0.25161, CL_alpha 3.5885 / 3.5880, Cl_p -0.33376 / -0.33374,
    # Cl_r 0.05626 / 0.05626, Cm_q -0.66911 / -0.66900 (ours / AVL; -0.6649 before the lattice
    # took AVL's chordwise rule); ours at M 0.02. At M 0.5 Cm_q -0.75526 / -0.75526
    text = avl_rectangle()
    theirs, ours = both(tmp_path, text, 4.0, mach)
    for name in ("CL", "CL_alpha", "Cm_alpha", "Cl_p", "Cn_p", "CL_q", "Cm_q", "Cl_r", "Cn_r"):
        assert ours[name] == pytest.approx(theirs[name], rel=2e-3, abs=1e-5), name


def test_swept_tapered_dihedral_wing_against_avl(tmp_path):
    # measured: CL 0.27995 / 0.27992, Cl_beta -0.08447 / -0.08446, Cm_q -3.21970 / -3.21928,
    # Cn_p -0.01424 / -0.01424 (ours / AVL)
    text = avl_swept()
    theirs, ours = both(tmp_path, text, 4.0, 0.0)
    for name in ("CL", "CL_alpha", "Cm_alpha", "CY_beta", "Cl_beta", "Cl_p", "Cl_r", "CY_r",
                 "CL_q", "Cm_q"):
        assert ours[name] == pytest.approx(theirs[name], rel=2e-3, abs=2e-5), name
    for name in ("Cn_beta", "Cn_p", "Cn_r", "CY_p"):
        assert ours[name] == pytest.approx(theirs[name], rel=2e-3, abs=5e-5), name


@pytest.mark.parametrize("text", [avl_rectangle(), avl_swept()])
def test_trailing_leg_forces_against_avl(tmp_path, text):
    # AVL's T option on, ours by default: the legs' loads in sideslip and in roll and yaw.
    # Measured (ours / AVL), rectangle: Cl_beta -0.04827 / -0.04826, CY_p 0.09654 / 0.09653,
    # Cn_p -0.01878 / -0.01877, Cl_r 0.06419 / 0.06419 (without the legs' forces -0, 0, -0.0108,
    # 0.0563); swept, tapered, dihedral: Cl_beta -0.11360 / -0.11359 (without -0.0845), CY_p
    # 0.00385 / 0.00385, Cn_p -0.02764 / -0.02764, Cl_r 0.10158 / 0.10157. Flat wings, where
    # AVL's legs along x lie where ours follow the lattice.
    theirs, ours = both(tmp_path, text, 4.0, 0.0, trailing_legs=True)
    for name in ("CL", "CL_alpha", "CY_beta", "Cl_beta", "Cl_p", "Cl_r", "CY_r", "CY_p"):
        assert ours[name] == pytest.approx(theirs[name], rel=2e-3, abs=2e-5), name
    for name in ("Cn_beta", "Cn_p", "Cn_r"):
        assert ours[name] == pytest.approx(theirs[name], rel=2e-3, abs=5e-5), name
    assert ours["Cm_q"] == pytest.approx(theirs["Cm_q"], rel=2e-3)


@pytest.mark.parametrize("text", [
    avl_rectangle(tip_twist=-2.0),
    avl_swept(tip_z=0.0, tip_twist=-2.0)])
def test_washed_out_wings_against_avl(tmp_path, text):
    # a 2-deg washout, the chord line ruled between sections as AVL lofts it; measured CL
    # 0.19693 / 0.19691 (rectangle) and 0.23789 / 0.23786 (swept, tapered) (ours / AVL)
    theirs, ours = both(tmp_path, text, 4.0, 0.0)
    for name in ("CL", "CL_alpha", "Cl_p"):
        assert ours[name] == pytest.approx(theirs[name], rel=2e-3), name


@pytest.mark.parametrize("kind", ["fin", "winglets"])
@pytest.mark.parametrize("trailing_legs", [False, True])
def test_vertical_surfaces_against_avl(tmp_path, kind, trailing_legs):
    # a centreline fin behind the wing, and winglets standing on its tips, in one AVL
    # COMPONENT (no vortex core between the surfaces, as ours). Measured (ours / AVL), fin
    # without the legs' forces: CY_beta -0.27331 / -0.27330, Cn_beta 0.07867 / 0.07868, CY_p
    # 0.09172 / 0.09171, CY_r 0.18244 / 0.18245; winglets: CL 0.30142 / 0.30139, CY_beta
    # -0.30998 / -0.30995, Cl_beta -0.13112 / -0.13110, CY_p -0.13507 / -0.13504 (with the legs'
    # forces as close). With each SURFACE its own component AVL's core (two strip widths) parts
    # the two: fin CY_beta -0.2768, CY_p 0.0842; winglets CL 0.2826 (6 % below), Cl_beta -0.0638
    theirs, ours = both(tmp_path, avl_with_vertical_surfaces(kind), 4.0, 0.0, trailing_legs)
    for name in ("CL", "CDi", "Cm", *AVL_DERIVATIVES):
        assert ours[name] == pytest.approx(theirs[name], rel=2e-3, abs=5e-5), name


def test_rudder_against_avl(tmp_path):
    # control derivatives of the fin's rudder at alpha 0, 40 chordwise panels on the fin,
    # measured (ours / AVL, per rad, stability axes): CY -0.19443 / -0.19429, Cl -0.01744 /
    # -0.01743, Cn 0.06136 / 0.06131. At 10 chordwise panels the two part by 1.1 % (the hinge
    # at 70 % chord between panels); at alpha 4 deg by 1.35 % at 40: our deflected fin moves in
    # the wing's flow field, where AVL tilts the normals of its flat lattice
    path = tmp_path / "fin.avl"
    path.write_text(avl_with_vertical_surfaces("fin", n_chord_fin=40))
    avl = run_avl(path, 0.0, 0.0).get_control_stab_derivs()
    ours = tl.derivatives(tl.load_aircraft(path),
                          tl.FlightCondition(mach=0.02, alpha=0.0, altitude=0.0), "vlm",
                          controls=("rudder",), trailing_legs=False)
    for name, key in (("CY", "dCY"), ("Cl", "dCl'"), ("Cn", "dCn'")):
        per_rad = float(avl[f"{key}/drudder"]) * 180.0 / math.pi   # AVL: per degree
        assert ours[f"{name}_rudder"] == pytest.approx(per_rad, rel=2e-3), name


@pytest.mark.parametrize("text", [avl_rectangle(), avl_swept()])
@pytest.mark.parametrize("iz, z_plane, legs", [(0, 0.0, False), (1, -0.5, False),
                                               (1, -0.25, False), (-1, -0.5, False),
                                               (1, -0.5, True)])
def test_ground_effect_and_induced_drag_against_avl(tmp_path, text, iz, z_plane, legs):
    # AVL's z image plane (iZsym 1: ground effect, -1: a free surface) at 0.5 and 0.25 chords
    # below the wing, and the Trefftz-plane drag against AVL's CDff. Measured (ours / AVL),
    # rectangle: CL 0.25163 / 0.25161 free, 0.31942 / 0.31938 and 0.40691 / 0.40684 over the
    # ground, 0.20701 / 0.20699 under the free surface; CDi 0.005084 / 0.005083 free, 0.004925 /
    # 0.004923 and 0.005677 / 0.005674 over the ground. Before the wash was taken at AVL's strip
    # centres (at the strips' geometric mid-points) the free rectangle's CDi was 0.004935,
    # 2.9 % low, converging at first order in the strips (span efficiency 1.024 at 24 strips a
    # side, 1.002 at 96; now 0.9938 at 12 and at 96). With the legs' forces (AVL's T) as close
    theirs, ours = both(tmp_path, text.replace("0 0 0.0\n", f"0 {iz} {z_plane}\n", 1), 4.0,
                        0.0, trailing_legs=legs)
    for name in ("CL", "CDi", "Cm", *AVL_DERIVATIVES):
        assert ours[name] == pytest.approx(theirs[name], rel=2e-3, abs=5e-5), name


def cambered_cl(path, text: str):
    """(ours, AVL's) CL and Cm of an AVL file at alpha 0."""
    path.write_text(text)
    forces = run_avl(path, 0.0, 0.0).get_total_forces()
    ours = tl.solve(tl.load_aircraft(path), tl.FlightCondition(mach=0.02, alpha=0.0,
                                                                    altitude=0.0),
                    "vlm", trailing_legs=False)
    return (ours.CL, ours.Cm), (float(forces["CL"]), float(forces["Cm"]))


@pytest.mark.parametrize("tip_chord, tip_airfoil", [(1.0, "2412"), (0.5, "2412"),
                                                    (0.5, "0012")])
def test_cambered_wings_against_avl(tmp_path, tip_chord, tip_airfoil):
    # camber at alpha 0, 10 chordwise panels (AVL tilts its normals by the camber slope at each
    # control point and blends two sections' slopes weighted by their chords). Measured (ours
    # / AVL): CL 0.13941 / 0.13931 untapered, 0.15603 / 0.15589 tapered to half the chord,
    # 0.10546 / 0.10531 tapered and from NACA 2412 to 0012. Before our normals took the camber
    # line's tangent at the control point (they had the panel chord's slope) the first was
    # 10 % low; before the airfoils blended by chord, as on a ruled surface, the last was 17 %
    (ours_cl, ours_cm), (avl_cl, avl_cm) = cambered_cl(
        tmp_path / "wing.avl", avl_cambered(10, 16, tip_chord=tip_chord, tip_airfoil=tip_airfoil))
    assert ours_cl == pytest.approx(avl_cl, rel=2e-3)
    assert ours_cm == pytest.approx(avl_cm, rel=1e-2)


def test_a_cambered_wing_of_two_surfaces_with_a_dihedral_break_against_avl(tmp_path):
    # the common AVL layout: an inner and an outer SURFACE (one COMPONENT), NACA 2412, an 8-deg
    # dihedral break at the joint, alpha 4 deg. Measured (ours / AVL): CL 0.49451 / 0.49450,
    # Cm -0.08128 / -0.08124; before the end sections took the joint's bisecting plane ours
    # was 0.51459 (their camber lines stood apart at the joint)
    section = "SECTION\n{} {} {} {} 0.0\nNACA\n2412\n"
    surface = "SURFACE\n{}\n10 1.0 8 1.0\nCOMPONENT\n1\nYDUPLICATE\n0.0\n"
    path = tmp_path / "two.avl"
    path.write_text("two-piece wing\n0.0\n0 0 0.0\n0.9 0.3 3.0\n0.1 0.0 0.0\n"
                    + surface.format("inner") + section.format(0, 0, 0, 0.3)
                    + section.format(0.05, 0.8, 0, 0.3) + surface.format("outer")
                    + section.format(0.05, 0.8, 0, 0.3) + section.format(0.15, 1.5, 0.1, 0.2))
    forces = run_avl(path, 4.0, 0.0).get_total_forces()
    ours = tl.solve(tl.load_aircraft(path), tl.FlightCondition(
        mach=0.02, alpha=math.radians(4.0), altitude=0.0), "vlm", trailing_legs=False)
    assert ours.CL == pytest.approx(float(forces["CL"]), rel=3e-3)
    assert ours.Cm == pytest.approx(float(forces["Cm"]), rel=1e-2)


@pytest.mark.parametrize("tip_z", [0.0, 0.1])
def test_a_flap_continued_over_two_surfaces_against_avl(tmp_path, tip_z):
    # the inner and outer wing of the test above (flat, or with its 8-deg dihedral break), a
    # flap aft of 75 % chord on both (one control), 10 deg: each surface turns it about its own
    # hinge line, and the joint's rows (the panel mesh's ring) take the mean of the two turns.
    # Measured, lattice / AVL: CL 0.95432 / 0.95608 flat, 0.95994 / 0.96045 with the break;
    # the panel method 0.97686 / 0.98335 (before, the deflected ends did not meet: refused)
    flap = "CONTROL\nflap 1.0 0.75 0.0 0.0 0.0 1.0\n"
    section = "SECTION\n{} {} {} {} 0.0\nNACA\n2412\n" + flap
    surface = "SURFACE\n{}\n10 1.0 8 1.0\nCOMPONENT\n1\nYDUPLICATE\n0.0\n"
    path = tmp_path / "two.avl"
    path.write_text("two-piece wing\n0.0\n0 0 0.0\n0.9 0.3 3.0\n0.1 0.0 0.0\n"
                    + surface.format("inner") + section.format(0, 0, 0, 0.3)
                    + section.format(0.05, 0.8, 0, 0.3) + surface.format("outer")
                    + section.format(0.05, 0.8, 0, 0.3)
                    + section.format(0.15, 1.5, tip_z, 0.2))
    avl = run_avl(path, 4.0, 0.0)
    avl.set_control_deflection("flap", 10.0)
    avl.execute_run()
    ac = tl.load_aircraft(path)
    cond = tl.FlightCondition(mach=0.02, alpha=math.radians(4.0), altitude=0.0,
                              deflections={"flap": math.radians(10.0)})
    lattice = tl.solve(ac, cond, "vlm", trailing_legs=False)
    assert lattice.CL == pytest.approx(float(avl.get_total_forces()["CL"]), rel=3e-3)
    panel = tl.solve(ac, cond, "panel")
    assert panel.mesh.component_names == ("outer_left+inner+outer_right",)
    assert panel.CL == pytest.approx(lattice.CL, rel=0.05)


def test_a_flap_over_a_crank_against_avl(tmp_path):
    # the flat two-piece wing above as one SURFACE, the flap over its three sections: its hinge
    # line (75 % chord) bends at the crank. AVL turns each section interval about its own hinge
    # line; our import made one straight axis from root to tip, which gave the flap more chord
    # at the crank: measured CL 0.97061 against AVL's 0.95643 at 10 deg; cut into two parts,
    # 0.95471
    flap = "CONTROL\nflap 1.0 0.75 0.0 0.0 0.0 1.0\n"
    sections = "".join(f"SECTION\n{x} {y} 0.0 {c} 0.0\nNACA\n2412\n{flap}"
                       for x, y, c in ((0, 0, 0.3), (0.05, 0.8, 0.3), (0.15, 1.5, 0.2)))
    path = tmp_path / "crank.avl"
    path.write_text("cranked wing\n0.0\n0 0 0.0\n0.9 0.3 3.0\n0.1 0.0 0.0\nSURFACE\nwing\n"
                    "10 1.0 16 1.0\nYDUPLICATE\n0.0\n" + sections)
    avl = run_avl(path, 4.0, 0.0)
    avl.set_control_deflection("flap", 10.0)
    avl.execute_run()
    ac = tl.load_aircraft(path)
    assert len(ac.controls) == 2
    ours = tl.solve(ac, tl.FlightCondition(mach=0.02, alpha=math.radians(4.0), altitude=0.0,
                                           deflections={"flap": math.radians(10.0)}),
                    "vlm", trailing_legs=False)
    assert ours.CL == pytest.approx(float(avl.get_total_forces()["CL"]), rel=3e-3)


def test_a_right_and_a_left_wing_from_one_root_against_avl(tmp_path):
    # a NACA 2412 right wing and a NACA 0012 left wing, each its own SURFACE built from their
    # common root (one COMPONENT), alpha 4 deg: the two camber lines part at the root by up to
    # the camber's height; the lattice's rows there take their mean (so the two surfaces' legs
    # coincide, as AVL's in its flat lattice). Measured (ours / AVL): CL 0.37506 / 0.37440;
    # 0.36338 before (AVL itself 0.36158 with the roots 1 mm apart)
    section = "SECTION\n{} {} {} {} 0.0\nNACA\n{}\n"
    surface = "SURFACE\n{}\n10 1.0 12 1.0\nCOMPONENT\n1\n"
    path = tmp_path / "lr.avl"
    path.write_text("left and right\n0.0\n0 0 0.0\n0.9 0.3 3.0\n0.1 0.0 0.0\n"
                    + surface.format("right") + section.format(0, 0, 0, 0.3, "2412")
                    + section.format(0.15, 1.5, 0.1, 0.2, "2412") + surface.format("left")
                    + section.format(0, 0, 0, 0.3, "0012")
                    + section.format(0.15, -1.5, 0.1, 0.2, "0012"))
    forces = run_avl(path, 4.0, 0.0).get_total_forces()
    with pytest.warns(UserWarning, match="towards -y"):
        ac = tl.load_aircraft(path)
    ours = tl.solve(ac, tl.FlightCondition(mach=0.02, alpha=math.radians(4.0), altitude=0.0),
                    "vlm", trailing_legs=False)
    assert ours.CL == pytest.approx(float(forces["CL"]), rel=3e-3)


def test_a_cambered_flying_wing_with_symmetric_winglets_against_avl(tmp_path):
    # the flying wing of avl_flying_wing with NACA 2412 sections and NACA 0008 winglets (each
    # its own SURFACE, one COMPONENT), alpha 4 deg. Measured (ours / AVL): CL 0.46558 /
    # 0.46565, Cm -0.12146 / -0.12133; before the joint's bisecting plane and shared rows
    # (the wing's tip section square to the wing, its camber line apart from the winglet's):
    # 0.48162 and -0.15942 (+31 %); with them, but the lattice's section planes turning from
    # the wing's to the joint's across the whole outer interval, 0.46147 and -0.11818
    def with_airfoil(text: str, naca: str) -> str:   # after every SECTION's data line
        lines = text.splitlines(keepends=True)
        return "".join(line + (f"NACA\n{naca}\n" if k and lines[k - 1] == "SECTION\n" else "")
                       for k, line in enumerate(lines))
    geometry = avl_flying_wing()[0]
    at = geometry.index("SURFACE\nwinglet")
    text = with_airfoil(geometry[:at], "2412") + with_airfoil(geometry[at:], "0008")
    assert text.count("NACA\n2412") == 3 and text.count("NACA\n0008") == 2
    path = tmp_path / "fw.avl"
    path.write_text(text)
    forces = run_avl(path, 4.0, 0.0).get_total_forces()
    ours = tl.solve(tl.load_aircraft(path), tl.FlightCondition(
        mach=0.02, alpha=math.radians(4.0), altitude=0.0), "vlm", trailing_legs=False)
    assert ours.CL == pytest.approx(float(forces["CL"]), rel=2e-3)
    assert ours.Cm == pytest.approx(float(forces["Cm"]), rel=5e-3)


@pytest.mark.parametrize("root, tip", [(1.1, 1.1), (1.0, 1.2)])
def test_lift_slope_factors_against_avl(tmp_path, root, tip):
    # AVL's CLAF moves each strip's control points to sub-point 4i + 1 + 2 CLAF of its chord
    # (CSPACER), the factor blended between sections by chord as the airfoils are: the cambered
    # wing of avl_cambered tapered to half its chord, NACA 2412 to 0012, alpha 4 deg. Measured
    # (ours / AVL): CL 0.42780 / 0.42769 and Cm 0.00710 / 0.00704 at CLAF 1.1 throughout,
    # 0.41199 / 0.41181 and 0.00054 / 0.00047 from 1.0 to 1.2; CL 0.39440 without the factors
    # (CLAF was read past with a warning)
    text = avl_cambered(10, 16, tip_chord=0.5, tip_airfoil="0012")
    text = text.replace("NACA\n2412\n", f"NACA\n2412\nCLAF\n{root}\n").replace(
        "NACA\n0012\n", f"NACA\n0012\nCLAF\n{tip}\n")
    theirs, ours = both(tmp_path, text, 4.0, 0.0)
    assert ours["CL"] == pytest.approx(theirs["CL"], rel=2e-3)
    assert ours["Cm"] == pytest.approx(theirs["Cm"], abs=2e-4)
    assert ours["CL_alpha"] == pytest.approx(theirs["CL_alpha"], rel=2e-3)


def test_cambered_lattice_converges_at_four_chordwise_panels(tmp_path):
    # with the camber tangent at the control points (a cubic spline through the lattice's
    # chordwise nodes) our CL at 4 chordwise panels is within 0.1 % of AVL's at 40 (measured
    # 0.13912 / 0.13948; ours at 40 0.13938; AVL's own at 4, 0.14133, is 1.3 % above it)
    (coarse, _), _ = cambered_cl(tmp_path / "coarse.avl", avl_cambered(4, 16))
    _, (fine, _) = cambered_cl(tmp_path / "fine.avl", avl_cambered(40, 16))
    assert coarse == pytest.approx(fine, rel=3e-3)


def test_elliptic_wing_against_avl(tmp_path):
    # the elliptic wing (AR 6.37, alpha = atan 0.1) exported to AVL: AVL's lattice
    # gives what ours does (measured 0.4481 / 0.4481, Trefftz 0.4491), not the 0.4765 of
    # lifting-line theory the issue quotes (van Garrel, ECN-C-03-079)
    wing = elliptic_wing()
    path = tmp_path / "elliptic.avl"
    tl.save_aircraft(wing, path)
    avl = run_avl(path, math.degrees(math.atan(0.1)), 0.0)
    ours = tl.solve(wing, tl.FlightCondition(speed=1.0, alpha=math.atan(0.1), altitude=0.0),
                    "vlm", trailing_legs=False)
    assert ours.CL == pytest.approx(float(avl.get_total_forces()["CL"]), rel=1e-3)
    assert ours.CL < 0.95 * 0.4765


def test_modes_against_avl_eigenmodes(tmp_path):
    """The chain mass file -> trim -> derivatives -> linear model -> modes against AVL's own
    (its MODE menu: optvl's execute_eigen_mode_calc) on the flying wing of
    tests/validation/wings.py avl_flying_wing, both codes reading the same .avl and .mass
    files; level flight at 150 m/s, rho 1.225 kg/m^3, g 9.81 m/s^2 (AVL's C1 trim, elevon for
    Cm = 0, its elevation angle set to the trimmed alpha so that the flight path is level),
    the legs' forces in both. The speed of sound is raised (T = 22,395 K) so that the Mach
    number is the file's 0.05: at the true 0.44 our Mach derivatives would enter X_u and Z_u,
    which AVL's eigenmodes leave out. The speed is high so that AVL's apparent mass (strip
    masses rho pi c^2 / 4, their inertia about the geometry origin, added to the aircraft's;
    tailless has none) is small: here 0.2 % of the mass. On a 1.9 kg glider at 15 m/s it is
    not: AVL's roll mode -29.4 1/s against our -39.1, which AVL's apparent roll inertia
    0.040 kg m^2 (a quarter of Ixx) accounts for (-29.45 with it).

    Measured, AVL / ours: short period -1.9873 +- 19.0307i / -1.9819 +- 18.9539i, Dutch roll
    -0.1030 +- 4.1005i / -0.0951 +- 4.0281i, roll -2.2474 / -2.2527, phugoid -0.00096 +-
    0.09224i / -0.00086 +- 0.0923i; trim alpha 4.213 / 4.212 deg, elevon -4.74 / -4.69 deg
    (-4.90 when ours ramped the elevon to zero at the winglet; now the lattice gives the two
    matching end rows their mean, :mod:`tailless.geometry.joints`)."""
    import numpy as np
    pytest.importorskip("optvl")

    geometry, mass_text = avl_flying_wing()
    (tmp_path / "fw.avl").write_text(geometry)
    (tmp_path / "fw.mass").write_text(mass_text)
    speed, rho, g = 150.0, 1.225, 9.81
    avl = avl_level_trim_modes(tmp_path / "fw.avl", speed, rho, g, "elevon", trailing_legs=True)
    theirs = [complex(e) for e in avl.get_eigenvalues() if abs(e) > 1e-9 and e.imag >= 0]

    ac = tl.load_aircraft(tmp_path / "fw.avl")   # fw.mass beside it
    for ours, key in ((ac.mass.mass, "mass"), (ac.mass.Ixx, "Ixx"), (ac.mass.Iyy, "Iyy"),
                      (ac.mass.Izz, "Izz"), (-ac.mass.Ixz, "Izx"), (ac.mass.cg[0], "X cg")):
        assert ours == pytest.approx(float(avl.get_parameter(key)), rel=1e-6, abs=1e-9), key
    temperature = (speed / 0.05) ** 2 / (1.4 * 287.05)
    trim = tl.trim(ac, tl.FlightCondition(speed=speed, density=rho, temperature=temperature),
                   pitch={"elevon": 1.0}, g=g)
    assert math.degrees(trim.alpha) == pytest.approx(avl.get_variable("alpha"), abs=0.02)
    der = tl.derivatives(ac.about_cg(), trim.condition, "vlm")
    modes = tl.linearize(der, ac.mass, trim.condition, g=g).modes()
    for name in ("short period", "phugoid", "Dutch roll", "roll subsidence"):
        ours = modes.by_name(name).eigenvalue
        nearest = min(theirs, key=lambda e: abs(e - ours))
        assert abs(ours - nearest) <= 0.02 * abs(nearest), (name, ours, nearest)
        assert np.sign(ours.real) == np.sign(nearest.real), name


@pytest.mark.parametrize("surface_line, section_counts", [
    ("8 1.0 8 -2.0", " 1 0"), ("8 1.0 8 1.0", " 20 1.0"), ("8 1.0 8 1.0", ""),
    ("8 1.0", " 4 1.0")])
def test_spanwise_counts_as_avl_reads_them(tmp_path, surface_line, section_counts):
    # a SURFACE line with Nspan overrides its SECTIONs' Nspan Sspace in AVL (AVL's Supra sample
    # writes "1 0" on every section under a surface Nspan of 8 and 18): we had taken the
    # sections' counts, one strip per section interval there (4 strips against AVL's 16).
    # AVL spaces that Nspan over the whole surface and moves the nodes nearest the sections
    # onto them (span_nodes="whole"): our strip edges are AVL's to 1e-9, CL to 2e-4 (measured
    # 1.1e-4; we had spaced each interval, 0.3 % in CL on a cosine-spaced 3-section wing)
    import numpy as np

    path = tmp_path / "wing.avl"
    path.write_text("counts\n0.0\n0 0 0.0\n100.0 5.0 20.0\n0 0 0\nSURFACE\nwing\n"
                    f"{surface_line}\nYDUPLICATE\n0.0\n"
                    f"SECTION\n0 0 0 5 0{section_counts}\nSECTION\n1 5 0 5 0{section_counts}\n"
                    f"SECTION\n2 10 0 4 0{section_counts}\n")
    avl = run_avl(path, 4.0, 0.0)
    ac = tl.load_aircraft(path)
    lattice = tl.vortex_lattice(ac)
    assert sum(s.shape[0] for s in lattice.surfaces) == avl.get_num_strips() == 16
    edges = np.concatenate([[0.0], np.cumsum(avl.get_strip_forces()["wing"]["width"])])
    y = lattice.surfaces[0].grid[:, 0, 1]
    assert np.sort(y[y >= -1e-12]) == pytest.approx(edges, abs=1e-9)
    ours = tl.solve(ac, tl.FlightCondition(mach=0.02, alpha=math.radians(4.0), altitude=0.0),
                    "vlm", trailing_legs=False)
    assert ours.CL == pytest.approx(float(avl.get_total_forces()["CL"]), rel=2e-4)


def test_a_wing_in_two_translated_surfaces_against_avl(tmp_path):
    # AVL's Supra sample builds its wing of an inner and an outer SURFACE, the outer moved by
    # TRANSLATE to the inner's tip, both mirrored by YDUPLICATE 0.0 and the flap continued
    # across the junction. AVL mirrors about y = Ydupl as given (we had translated the plane
    # with the surface: the outer wing's mirror image lay on the inner wing), and a control
    # the next surface continues is not ramped at the junction. Measured, ours / AVL: CL
    # 0.34008 / 0.34000 at 4 deg; with the flap at 5 deg 0.60753 / 0.60587 (0.59676 before
    # the joint's sections took its bisecting plane and its rows their mean: the two
    # surfaces' legs there had stood apart)
    path = tmp_path / "two.avl"
    flap = "CONTROL\nflap 1.0 0.7 0 0 0 1\n"
    path.write_text(
        "two-piece wing\n0.0\n0 0 0.0\n10.0 1.0 10.0\n0.25 0.0 0.0\n"
        f"SURFACE\ninner\n8 1.0 6 1.0\nCOMPONENT\n1\nYDUPLICATE\n0.0\n"
        f"SECTION\n0.0 0.0 0.0 1.2 0.0 1 0\n{flap}SECTION\n0.1 2.0 0.1 1.1 0.0 1 0\n{flap}"
        f"SURFACE\nouter\n8 1.0 10 1.0\nCOMPONENT\n1\nYDUPLICATE\n0.0\nTRANSLATE\n0.1 2.0 0.1\n"
        f"SECTION\n0.0 0.0 0.0 1.1 0.0\n{flap}SECTION\n0.4 3.0 0.3 0.6 0.0\n{flap}")
    ac = tl.load_aircraft(path)
    assert [s.mirror_plane_y for s in ac.surfaces] == [0.0, 0.0]
    assert ac.junctions("inner") == (None, frozenset({"flap"}))
    for deflection, tolerance in ((0.0, 1e-3), (5.0, 5e-3)):
        avl = run_avl(path, 4.0, 0.0)
        avl.set_control_deflection("flap", deflection)
        avl.execute_run()
        ours = tl.solve(ac, tl.FlightCondition(mach=0.02, alpha=math.radians(4.0), altitude=0.0,
                                               deflections={"flap": math.radians(deflection)}),
                        "vlm", trailing_legs=False)
        assert ours.CL == pytest.approx(float(avl.get_total_forces()["CL"]), rel=tolerance)
        assert sum(s.shape[0] for s in ours.mesh.surfaces) == avl.get_num_strips() == 32


def test_whole_span_nodes_survive_the_export(tmp_path):
    # a surface with span_nodes="whole" is exported with its Nspan on the SURFACE line, so AVL
    # lays the strips ours has (a control edge between sections would cut an interval: there
    # the strips are shared out by length and the export keeps per-interval counts)
    import numpy as np

    source = tmp_path / "wing.avl"
    source.write_text("whole\n0.0\n0 0 0.0\n100.0 5.0 20.0\n0 0 0\nSURFACE\nwing\n8 1.0 9 -2.0\n"
                      "YDUPLICATE\n0.0\nSECTION\n0 0 0 5 0\nSECTION\n1 5 0 5 0\n"
                      "SECTION\n2 10 0 4 0\n")
    ac = tl.load_aircraft(source)
    assert ac.surfaces[0].span_nodes == "whole"
    exported = tmp_path / "exported.avl"
    tl.save_aircraft(ac, exported)
    assert "8 1 9 -2" in exported.read_text()
    avl = run_avl(exported, 4.0, 0.0)
    edges = np.concatenate([[0.0], np.cumsum(avl.get_strip_forces()["wing"]["width"])])
    y = tl.vortex_lattice(ac).surfaces[0].grid[:, 0, 1]
    assert np.sort(y[y >= -1e-12]) == pytest.approx(edges, abs=1e-9)
