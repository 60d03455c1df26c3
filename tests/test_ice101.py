"""The built-in ICE 101 against Park et al. (2017) Table 1 with its MAC and LEMAC
entries swapped back (src/tailless/geometry/ice101.py)
(S 75.125 m^2, b 11.43 m, MAC 8.763 m, LEMAC 4.085 m), and the reference triangle exactly."""

import math

import numpy as np
import pytest

import tailless as tl
from tailless.geometry import ice101 as ice_module

TABLE1 = {"area": 75.125, "span": 11.43, "mac": 8.763, "x_lemac": 4.085}


@pytest.mark.parametrize("n_chord, n_span", [(8, 10), (16, 24), (24, 40)])
def test_meshed_planform_matches_table1(n_chord, n_span):
    ac = tl.ice101()
    planform = tl.vortex_lattice(ac, n_chord, n_span).planform()
    for key, value in TABLE1.items():
        assert planform[key] == pytest.approx(value, rel=0.005), key
    # the closed panel mesh: its upward-facing panels project onto the same planform area
    mesh = tl.panel_mesh(ac, n_chord, n_span)
    up = mesh.vector_areas[:, 2] > 0
    assert mesh.vector_areas[up, 2].sum() == pytest.approx(TABLE1["area"], rel=0.005)
    assert np.ptp(mesh.nodes[:, 1]) == pytest.approx(TABLE1["span"], rel=1e-12)


def test_reference_triangle_exact():
    ac = tl.ice101("reference")
    p = tl.vortex_lattice(ac).planform()
    # triangle: area = root chord x semispan, MAC = 2/3 root chord at y = s/3, LEMAC there
    assert p["area"] == pytest.approx(13.145 * 5.715, rel=1e-12)
    assert round(p["area"], 2) == 75.12
    assert p["mac"] == pytest.approx(2 / 3 * 13.145, rel=1e-12) and round(p["mac"], 3) == 8.763
    assert p["y_mac"] == pytest.approx(5.715 / 3, rel=1e-12)
    assert p["x_lemac"] == pytest.approx(5.715 / 3 * math.tan(math.radians(65)), rel=1e-12)
    assert ac.controls == ()


def test_sawtooth_keeps_area_and_mac_station():
    # the computed notches make the chord perturbation orthogonal to 1 and y (module docstring)
    dc = ice_module.sawtooth_chord_offsets()
    y = np.linspace(0, ice_module.SEMISPAN, 200001)
    d = np.interp(y, ice_module.TE_KNOTS_Y, dc)
    assert abs(np.trapezoid(d, y)) < 1e-8 and abs(np.trapezoid(d * y, y)) < 1e-8
    assert dc[2] == ice_module.TOOTH and dc[1] < 0 and dc[3] < 0  # notch, tooth, notch


def test_reference_values_mass_and_controls(ice):
    r = ice.reference
    assert (r.area, r.chord, r.span) == (75.125, 8.763, 11.43)
    assert r.point == pytest.approx((4.085 + 0.38 * 8.763, 0.0, 0.357))
    m = ice.mass
    assert (m.mass, m.Ixx, m.Iyy, m.Izz, m.Ixz) == (14855.0, 48103.0, 106365.0, 149990.0,
                                                     -712.0)
    assert set(ice.control_names) == {f"{k}_{s}" for k in ("amt", "dlef", "ssd", "elevon")
                                      for s in ("left", "right")}
    kinds = {c.name: c.kind for c in ice.controls}
    assert kinds["amt_left"] == "all_moving_tip" and kinds["ssd_right"] == "spoiler"
    assert kinds["dlef_right"] == "leading_edge_flap" and kinds["elevon_left"] == "flap"
    le = ice.surfaces[0].leading_edges()
    sweep = np.degrees(np.arctan2(np.diff(le[:, 0]), np.diff(le[:, 1])))
    assert np.allclose(sweep, 65.0)
    assert ice.surfaces[0].sections[0].chord == 13.145
    assert ice.surfaces[0].sections[0].airfoil.thickness_ratio == pytest.approx(0.05, abs=2e-4)


def test_bad_planform_name():
    with pytest.raises(tl.InputError, match="planform: got 'delta'"):
        tl.ice101("delta")
