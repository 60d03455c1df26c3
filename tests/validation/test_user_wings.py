"""Aircraft as users write them, against AVL itself (issue 16): twisted, reflexed flying wings
whose winglets are SURFACEs of their own, AVL's spanwise spacings, elevons to the tip, a crank
under the elevons. Where the wing's tip section (twisted, reflexed) meets the winglet's root
(flat), the lattice lays both end rows on the flat chord, faded into each surface, and keeps
each surface's own normals (:func:`tailless.geometry.joints.share_joint_rows`); before, the
two rows' mean was taken in the end rows alone, the 2 mm tip strip of AVL's sine spacing turned
on edge, and such files gave CL_alpha 0.16 against AVL's 4.38 /rad with no warning.

Reference: AVL 3.40 through optvl (tests/validation/test_avl_reference.py), the same file, alpha
4 deg, Mach 0.02, no trailing-leg forces. Tolerances: CL, CL_alpha and the control derivatives
within 2 % (measured worst 1.0 %); Cm_alpha within 2 % on flat sections (worst 1.5 %). On the
reflexed section our lattice, on the camber surface, and AVL's flat one part in Cm_alpha by
0.004-0.006 (2.0-3.1 % of it at this 6 % static margin) with or without the winglets, at 12 x 16
and at 24 x 32 panels alike, the two models' difference rather than the joint's: there the
neutral point is compared, within 0.2 % of the mean chord (worst 0.17 %), and a cosine-spaced
winglet (fine strips at the joint on both sides) within 0.3 % (worst 0.25 %, Cm_alpha 4.8 %).
"""

import math

import pytest

import tailless as tl
from tests.validation.wings import avl_user_flying_wing, run_avl

pytest.importorskip("optvl", reason="optvl (AVL) is in the 'test' extra")

ALPHA_DEG = 4.0
CONTROL_KEYS = (("CL", "dCL"), ("Cm", "dCm"), ("Cl", "dCl'"))


def compare(tmp_path, text):
    """(ours, AVL's, our solve's diagnostics): CL, CL_alpha, Cm_alpha and the elevator's and
    aileron's CL, Cm, Cl per rad."""
    path = tmp_path / "wing.avl"
    path.write_text(text)
    avl = run_avl(path, ALPHA_DEG, 0.0)
    stab, ctrl = avl.get_stab_derivs(), avl.get_control_stab_derivs()
    theirs = {"CL": float(avl.get_total_forces()["CL"]), "CL_alpha": float(stab["dCL/dalpha"]),
              "Cm_alpha": float(stab["dCm/dalpha"])}
    for control in ("elevator", "aileron"):
        for name, key in CONTROL_KEYS:
            theirs[f"{name}_{control}"] = float(ctrl[f"{key}/d{control}"]) * 180.0 / math.pi
    ac = tl.load_aircraft(path)
    fc = tl.FlightCondition(mach=0.02, alpha=math.radians(ALPHA_DEG), altitude=0.0)
    der = tl.derivatives(ac, fc, "vlm", trailing_legs=False)
    solved = tl.solve(ac, fc, "vlm", trailing_legs=False)
    ours = {"CL": solved.CL, **{k: der[k] for k in theirs if k != "CL"}}
    return ours, theirs, solved.diagnostics


# the derivatives a symmetric control or an antisymmetric one has (the others are zero)
COMPARED = ("CL", "CL_alpha", "CL_elevator", "Cm_elevator", "Cl_aileron")


@pytest.mark.parametrize("sspace", [1.0, -1.0, 2.0, -2.0, 3.0, -3.0])
@pytest.mark.parametrize("twist, reflexed", [(-2.0, True), (0.0, False), (-2.0, False)])
def test_user_flying_wings_with_winglets_against_avl(tmp_path, sspace, twist, reflexed):
    ours, theirs, diagnostics = compare(tmp_path, avl_user_flying_wing(sspace, twist, reflexed))
    for name in COMPARED:
        assert ours[name] == pytest.approx(theirs[name], rel=0.02), name
    assert_pitch_stability(ours, theirs, reflexed, 0.002)
    assert not diagnostics.has("lift_gap") and not diagnostics.has("induced_share")


@pytest.mark.parametrize("case", [
    dict(sspace=-2.0, winglet_top_down=True, winglet_sspace=1.0),   # sections tip to root
    dict(sspace=-2.0, winglet_sspace=1.0),
    dict(sspace=2.0, cranked=True),                       # elevons over a crank
    dict(sspace=-2.0, cranked=True, winglet_top_down=True, winglet_sspace=1.0),
    dict(sspace=3.0, cranked=True, reflexed=False)])
def test_user_flying_wing_variants_against_avl(tmp_path, case):
    # the winglet written from its tip down (AVL's sine spacing, 5 strips): the two rows' mean
    # beside the twisted wing's 2 mm tip strip turned its normals along the span: CL 0.106
    # against AVL's 0.223, CL_alpha 0.157 against 4.376 /rad, silently. That layout is still
    # not resolved (below); with the winglet's strips cosine-spaced it is
    ours, theirs, diagnostics = compare(tmp_path, avl_user_flying_wing(**case))
    for name in COMPARED:
        assert ours[name] == pytest.approx(theirs[name], rel=0.02), name
    assert_pitch_stability(ours, theirs, case.get("reflexed", True),
                           0.003 if case.get("winglet_sspace") == 1.0 else 0.002)
    assert not diagnostics.has("lift_gap") and not diagnostics.has("induced_share")


def assert_pitch_stability(ours, theirs, reflexed, neutral_point):
    """Cm_alpha within 2 % on flat sections; on reflexed ones the neutral point within
    ``neutral_point`` of the mean chord (module docstring)."""
    if not reflexed:
        assert ours["Cm_alpha"] == pytest.approx(theirs["Cm_alpha"], rel=0.02)
        return
    np_ours = -ours["Cm_alpha"] / ours["CL_alpha"]
    np_theirs = -theirs["Cm_alpha"] / theirs["CL_alpha"]
    assert abs(np_ours - np_theirs) < neutral_point, (np_ours, np_theirs)


def test_an_unresolved_joint_warns(tmp_path):
    # the winglet from its tip down with 5 sine-spaced strips (a 37 mm strip at its free tip,
    # 6 mm at the joint) on the twisted, reflexed wing: our surface loads' CL 0.366 against the
    # wake's 0.202 and AVL's 0.222 (the lift gap); with 10 strips the same wing is within 3 %
    # of AVL. The same layout on the flat-sectioned twisted wing had its lift within 0.9 % of
    # the wake's and Cm_alpha -0.383 against AVL's -0.282 and the converged lattice's -0.270
    # (20 cosine winglet strips, 32 on the wing), silently: its joint strip takes 44 % of the
    # winglet's largest strip load from the induced velocity (the family above: at most 3 %)
    ours, theirs, diagnostics = compare(tmp_path, avl_user_flying_wing(-2.0, winglet_top_down=True))
    gap = [w for w in diagnostics.warnings if w.code == "lift_gap"]
    assert gap and set(gap[0].surfaces) >= {"wing", "winglet_right"}
    assert "joint" in gap[0].message and "Sspace" in gap[0].message
    ours, theirs, diagnostics = compare(tmp_path, avl_user_flying_wing(
        -2.0, twist=-2.0, reflexed=False, winglet_top_down=True))
    assert abs(ours["Cm_alpha"] / theirs["Cm_alpha"] - 1) > 0.3 and not diagnostics.has("lift_gap")
    strips = [w for w in diagnostics.warnings if w.code == "induced_share"]
    assert {w.surfaces for w in strips} == {("winglet_left",), ("winglet_right",)}
    assert "joint" in strips[0].message and "Sspace" in strips[0].message
    assert diagnostics.checks["induced_share"] == pytest.approx(0.44, abs=0.01)
