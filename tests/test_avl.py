"""AVL import (format: Drela & Youngren, AVL 3.x User Primer). The sample files are written
here, modelled on the classic AVL samples (header, YDUPLICATE wing with CONTROLs, a fin)."""

import math
import warnings

import numpy as np
import pytest

import tailless as tl
from tailless.errors import FileFormatError, MeshError
from tailless.io.avl import parse_avl

SAMPLE = """Test plane   # the title keeps its hash
#Mach
0.2
#IYsym   IZsym   Zsym
 0       0       0.0
#Sref    Cref    Bref
12.0     1.0     12.0
#Xref    Yref    Zref
0.25     0.0     0.0
0.02   ! CDp
#==============================================
SURFACE
Wing
8  1.0  12  1.0
COMPONENT
1
YDUPLICATE
0.0
ANGLE
2.0
SCALE
1.0 1.0 1.0
TRANSLATE
0.1 0.0 0.0
#----------------------------------------------
SECTION
0.0  0.0  0.0  1.2  0.0
NACA
2412
CONTROL
flap  1.0  0.7  0. 0. 0.  1
SECTION
!Xle  Yle  Zle  Chord Ainc  Nspan Sspace
0.2  3.0  0.3  1.0  0.0   6  -2.0
NACA
2412
CONTROL
flap  1.0  0.7  0. 0. 0.  1
CONTROL
aileron 1.0 0.75 0 1 0 -1
SECTION
0.5  6.0  0.6  0.6  -1.0
NACA
0012
CONTROL
aileron 1.0 0.75 0 1 0 -1
#==============================================
SURFACE
Fin
6 1.0 5 1.0
TRANSLATE
4.0 0.0 0.0
SECTION
0.0 0.0 0.0 1.0 0.0
NACA
0010
CONTROL
rudder 1.0 0.6 0 0 1 1
SECTION
0.5 0.0 1.5 0.6 0.0
NACA
0010
CONTROL
rudder 1.0 0.6 0 0 1 1
"""


def test_header_reference_values():
    ac = parse_avl(SAMPLE)
    assert ac.name == "Test plane   # the title keeps its hash"
    assert ac.mach == 0.2 and ac.cdp == 0.02 and ac.z_symmetry == 0
    assert ac.reference == tl.Reference(area=12.0, chord=1.0, span=12.0, point=(0.25, 0, 0))


def test_section_geometry():
    ac = parse_avl(SAMPLE)
    wing, fin = ac.surfaces
    assert wing.mirrored and wing.mirror_plane_y == 0.0 and not fin.mirrored
    assert wing.n_chord == 8 and wing.n_span == 12 and fin.n_chord == 6
    le = [s.leading_edge for s in wing.sections]
    assert le == [(0.1, 0.0, 0.0), (0.30000000000000004, 3.0, 0.3), (0.6, 6.0, 0.6)]
    assert [s.chord for s in wing.sections] == [1.2, 1.0, 0.6]
    # Ainc plus the surface ANGLE, in radians inside
    assert [round(math.degrees(s.twist), 12) for s in wing.sections] == [2.0, 2.0, 1.0]
    # the SURFACE line gives Nspan, so AVL ignores the section's "6 -2.0"; without it the
    # section's count and spacing hold for its interval
    assert wing.sections[1].n_span is None
    own = parse_avl(SAMPLE.replace("8  1.0  12  1.0", "8  1.0")).surfaces[0]
    assert own.sections[1].n_span == 6 and own.sections[1].span_spacing == -2.0
    assert wing.sections[2].airfoil.naca == "0012"
    assert fin.sections[1].leading_edge == (4.5, 0.0, 1.5)


def test_controls():
    ac = parse_avl(SAMPLE)
    flap, aileron, rudder = ac.controls
    seg = math.hypot(3.0, 0.3)
    assert flap.kind == "flap" and flap.side == "both" and flap.duplicate_sign == 1
    assert flap.span == pytest.approx((0.0, seg)) and flap.hinge == (0.7, 0.7)
    assert aileron.duplicate_sign == -1 and aileron.span == pytest.approx((seg, 2 * seg))
    assert rudder.surface == "Fin" and rudder.side == "right" and rudder.span == (0.0, 1.5)


def test_aileron_deflects_antisymmetrically():
    ac = parse_avl(SAMPLE)
    plus = tl.vortex_lattice(ac, deflections={"aileron": math.radians(10)}).surfaces[0].grid
    minus = tl.vortex_lattice(ac, deflections={"aileron": math.radians(-10)}).surfaces[0].grid
    base = tl.vortex_lattice(ac).surfaces[0].grid
    mid = base.shape[0] // 2
    # SgnDup = -1: the left half at +delta is the mirror image of the right half at -delta
    mirrored = minus[mid:][::-1] * np.array([1.0, -1.0, 1.0])
    assert np.allclose(plus[: mid + 1], mirrored, atol=1e-12)
    # and the right outboard trailing edge goes down for +delta
    assert plus[-2, -1, 2] < base[-2, -1, 2] - 1e-3


def test_leading_edge_flap_sign_follows_avl():
    # Xhinge < 0: a leading-edge flap; AVL's +deflection about +y raises the leading edge
    text = SAMPLE.replace("flap  1.0  0.7  0. 0. 0.  1", "slat  1.0  -0.2  0. 1. 0.  1")
    ac = parse_avl(text)
    slat = ac.control_parts("slat")[0]
    assert slat.kind == "leading_edge_flap" and slat.hinge == (0.2, 0.2) and slat.gain == -1.0
    base = tl.vortex_lattice(ac).surfaces[0].grid
    up = tl.vortex_lattice(ac, deflections={"slat": math.radians(10)}).surfaces[0].grid
    j = base.shape[0] // 2 + 2   # a right-wing station inside the slat
    assert up[j, 0, 2] > base[j, 0, 2] + 1e-3


def test_afile_and_inline_airfoil(tmp_path):
    x = 0.5 * (1 - np.cos(np.linspace(0, np.pi, 41)))
    af = tl.Airfoil.naca4("0010")
    up = np.column_stack([x, af.half_thickness(x)])
    lo = np.column_stack([x, -af.half_thickness(x)])
    pts = np.vstack([up[::-1], lo[1:]])
    (tmp_path / "foils").mkdir()
    (tmp_path / "foils" / "n10.dat").write_text(
        "n10\n" + "\n".join(f"{a:.7f} {b:.7f}" for a, b in pts))
    inline = "\n".join(f"{a:.7f} {b:.7f}" for a, b in pts)
    text = f"""Foils
0.0
0 0 0
1 1 2
0 0 0
SURFACE
W
4 1.0 4 1.0
SECTION
0 0 0 1 0
AFILE
foils/n10.dat
SECTION
0 1 0 1 0
AIRFOIL
{inline}
"""
    path = tmp_path / "foils.avl"
    path.write_text(text)
    ac = tl.load_aircraft(path)
    a0, a1 = (s.airfoil for s in ac.surfaces[0].sections)
    assert a0.kind == a1.kind == "coordinates"
    for a in (a0, a1):
        assert a.thickness_ratio == pytest.approx(0.10, abs=5e-4)


def test_flat_when_no_airfoil():
    text = SAMPLE.replace("NACA\n2412\n", "").replace("NACA\n0012\n", "")
    ac = parse_avl(text)
    assert ac.surfaces[0].sections[0].airfoil.kind == "flat"
    assert tl.vortex_lattice(ac).n_panels > 0
    with pytest.raises(MeshError, match="zero thickness"):
        tl.panel_mesh(ac)


def test_yduplicate_plane_is_not_translated():
    # AVL reflects about y = Ydupl as given, whatever TRANSLATE moves the surface by
    text = SAMPLE.replace("TRANSLATE\n0.1 0.0 0.0", "TRANSLATE\n0.1 1.0 0.0")
    wing = parse_avl(text).surfaces[0]
    assert wing.mirror_plane_y == 0.0 and wing.sections[0].leading_edge[1] == 1.0


def test_iysym_mirrors_off_plane_surfaces():
    text = SAMPLE.replace(" 0       0       0.0", " 1       0       0.0").replace(
        "YDUPLICATE\n0.0\n", "")
    ac = parse_avl(text)
    assert ac.surfaces[0].mirrored and not ac.surfaces[1].mirrored  # the fin is in y = 0


@pytest.mark.parametrize("edit, message", [
    (("0.2\n#IYsym", "abc\n#IYsym"), r"line 3: expected Mach"),
    ((" 0       0       0.0", " -1 0 0.0"), "antisymmetric"),
    (("2412\nCONTROL\nflap", "23012\nCONTROL\nflap"), "expected four digits"),
    (("SURFACE\nFin", "WINGLET\nFin"), "line 48: unexpected 'WINGLET'"),
    (("rudder 1.0 0.6 0 0 1 1\nSECTION", "rudder 1.0\nSECTION"), "CONTROL: expected"),
    (("0.5 0.0 1.5 0.6 0.0", "0.5 0.0"), "expected 5 numbers"),
    (("0012\nCONTROL\naileron", "0012\nCLAF\n1.8\nCONTROL\naileron"),
     r"line 46: CLAF: got 1.8; expected a factor in \(0, 1.5\]"),
    # the model's own check, in the schema's words (not pydantic's dump of the input)
    (("0.5  6.0  0.6  0.6  -1.0", "0.5  1.0  0.1  0.6  -1.0"),
     r"line 12: surface 'Wing': LiftingSurface: section 2 turns back from sections 0 to 1 by "
     r"180.0 deg[^\[]*$"),
])
def test_errors_name_the_line(edit, message):
    with pytest.raises(FileFormatError, match=message):
        parse_avl(SAMPLE.replace(*edit, 1))


def test_a_control_is_cut_where_its_hinge_line_bends():
    # the SAMPLE's flap runs over the root and middle sections (one straight stretch); listed
    # on the tip too, its hinge line bends at the middle section (the chord tapers from 1.0 to
    # 0.6 there and the leading edge sweeps): two parts, each straight, meeting there
    flap = {c.span: c.hinge for c in parse_avl(SAMPLE).controls if c.name == "flap"}
    assert len(flap) == 1
    bent = SAMPLE.replace("0012\nCONTROL\naileron", "0012\nCONTROL\nflap  1.0  0.7  0. 0. 0.  1"
                          "\nCONTROL\naileron")
    parts = [c for c in parse_avl(bent).controls if c.name == "flap"]
    assert len(parts) == 2 and parts[0].span[1] == pytest.approx(parts[1].span[0])
    assert all(c.hinge == (0.7, 0.7) for c in parts)


def test_claf_is_the_sections_lift_slope_factor():
    # AVL's CLAF (tested against AVL 3.40 in tests/validation/test_avl_reference.py)
    ac = parse_avl(SAMPLE.replace("0012\nCONTROL\naileron", "0012\nCLAF\n1.1\nCONTROL\naileron"))
    assert [sec.lift_slope_factor for sec in ac.surface("Wing").sections] == [1.0, 1.0, 1.1]


def test_single_section_surface_and_end_of_file():
    with pytest.raises(FileFormatError, match="expected at least 2"):
        parse_avl(SAMPLE.split("#===")[0] + "SURFACE\nW\n4 1\nSECTION\n0 0 0 1 0\n")
    with pytest.raises(FileFormatError, match="end of file"):
        parse_avl("title\n0.0\n0 0 0\n")


def test_body_is_skipped_with_a_warning():
    text = SAMPLE + "BODY\nFuse\n12 1.0\nTRANSLATE\n0 0 0\nBFILE\nfuse.dat\n"
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        ac = parse_avl(text)
    assert len(ac.surfaces) == 2 and any("BODY" in str(w.message) for w in caught)


def test_separate_components_are_warned_of():
    # AVL gives every SURFACE without COMPONENT its own component and smooths the vortices of
    # one component seen from another with a core; tailless joins them (validation:
    # test_vertical_surfaces_against_avl)
    with pytest.warns(UserWarning, match=r"2 AVL components \(Wing; Fin\)"):
        parse_avl(SAMPLE)
    joined = SAMPLE.replace("Fin\n6 1.0 5 1.0\n", "Fin\n6 1.0 5 1.0\nCOMPONENT\n1\n")
    assert joined != SAMPLE
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        parse_avl(joined)


def test_meshes_build_with_deflections():
    ac = parse_avl(SAMPLE)
    m = tl.panel_mesh(ac, deflections={"flap": math.radians(20), "rudder": math.radians(10)})
    assert m.component_names == ("Wing", "Fin")
    assert m.volume() > 0
