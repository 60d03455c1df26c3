"""Surface meshes: closure, orientation, quality checks, and convergence of area and volume
to the analytic values (sphere 4 pi r^2, 4/3 pi r^3; wing volume integral of the sections)."""

import math

import numpy as np
import pytest

import tailless as tl
from tailless.errors import MeshError
from tailless.geometry.mesh import SurfaceMesh
from tailless.geometry.spacing import lattice_chord_points, spaced


def observed_order(h, err):
    return np.polyfit(np.log(h), np.log(np.abs(err)), 1)[0]


def test_sphere_area_and_volume_converge_at_second_order():
    ns = [8, 16, 32]
    area_err, vol_err = [], []
    for n in ns:
        m = tl.sphere(1.5, n, 2 * n)
        area_err.append(m.wetted_area / (4 * math.pi * 1.5**2) - 1)
        vol_err.append(m.volume() / (4 / 3 * math.pi * 1.5**3) - 1)
    h = 1.0 / np.array(ns)
    assert observed_order(h, area_err) == pytest.approx(2.0, abs=0.1)
    assert observed_order(h, vol_err) == pytest.approx(2.0, abs=0.1)
    assert abs(area_err[-1]) < 0.003 and abs(vol_err[-1]) < 0.005


def test_ellipsoid_volume_and_normals():
    m = tl.ellipsoid(3.0, 0.5, 0.5, 48, 48)
    assert m.volume() == pytest.approx(4 / 3 * math.pi * 3 * 0.5 * 0.5, rel=0.005)
    # outward: the normal points away from the centre everywhere
    assert np.all(np.einsum("ij,ij->i", m.normals, m.centroids) > 0)
    assert m.n_triangles == 2 * 48


def _section_volume(ac):
    """Volume from the sections: sum over halves and segments of A_airfoil * int c(y)^2 dy,
    chord linear between sections; A_airfoil = int_0^1 2 t(x) dx (t half thickness)."""
    surf = ac.surfaces[0]
    x = 0.5 * (1 - np.cos(np.linspace(0, np.pi, 20001)))
    area = np.trapezoid(2 * surf.sections[0].airfoil.half_thickness(x), x)
    c = np.array([s.chord for s in surf.sections])
    dy = np.diff(surf.span_coordinates())
    return 2 * area * np.sum(dy * (c[:-1] ** 2 + c[:-1] * c[1:] + c[1:] ** 2) / 3)


@pytest.mark.parametrize("planform", ["ice101", "reference"])
def test_wing_volume_converges_to_section_volume(planform):
    ac = tl.ice101(planform)
    exact = _section_volume(ac)
    errs = [tl.panel_mesh(ac, n, 2 * n).volume() / exact - 1 for n in (8, 16, 32)]
    assert abs(errs[-1]) < 0.005
    assert abs(errs[2]) < abs(errs[1]) < abs(errs[0])


def test_ice101_mesh_is_closed_and_outward(ice):
    m = tl.panel_mesh(ice)  # check() runs inside and would raise
    assert m.volume() > 0 and len(m.component_names) == 1
    # normals of upper-surface panels point up, of lower-surface panels down
    upper = m.centroids[:, 2] > 0.01
    lower = m.centroids[:, 2] < -0.01
    assert np.all(m.normals[upper, 2] > 0) and np.all(m.normals[lower, 2] < 0)


def test_reference_triangle_closes_its_tip_with_triangles():
    m = tl.panel_mesh(tl.ice101("reference"), 8, 10)
    assert m.n_triangles == 2 * (2 * 8)     # the tip strip of each side: 2N triangles
    tip_nodes = np.isclose(np.abs(m.nodes[:, 1]), 5.715)
    assert tip_nodes.sum() == 2             # each tip is one node


def test_wake_edges_lie_on_the_trailing_edge(ice):
    m = tl.panel_mesh(ice, 12, 16)
    assert len(m.wake_edges) == len(tl.vortex_lattice(ice, 12, 16).surfaces[0].grid) - 1
    nodes = m.nodes[m.wake_edges.nodes]
    lattice_te = tl.vortex_lattice(ice, 12, 16).surfaces[0].grid[:, -1]
    assert np.allclose(np.sort(np.unique(nodes.reshape(-1, 3)[:, 1])), np.sort(lattice_te[:, 1]))
    up, lo = m.centroids[m.wake_edges.upper], m.centroids[m.wake_edges.lower]
    assert np.all(up[:, 2] > lo[:, 2])
    for (a, b), pu, pl in zip(m.wake_edges.nodes, m.wake_edges.upper, m.wake_edges.lower):
        assert {a, b} <= set(m.panels[pu]) and {a, b} <= set(m.panels[pl])


def test_leading_edge_separation_edges(ice):
    m = tl.panel_mesh(ice, 12, 16, leading_edge_separation=True)
    assert len(m.separation_edges) == len(m.wake_edges)
    x = m.nodes[m.separation_edges.nodes][..., 0]
    y = m.nodes[m.separation_edges.nodes][..., 1]
    assert np.allclose(x, np.abs(y) * math.tan(math.radians(65)))


def _box():
    m = tl.ellipsoid(1, 1, 1, 6, 8)
    return m


def test_check_catches_open_mesh():
    m = _box()
    keep = np.arange(m.n_panels) != np.flatnonzero(~m.is_triangle)[0]   # remove one quad
    open_mesh = SurfaceMesh(m.nodes, m.panels[keep], m.component[keep], m.component_names)
    with pytest.raises(MeshError, match="not watertight: 4 open edges"):
        open_mesh.check()


def test_check_catches_flipped_panel_and_inward_normals():
    m = _box()
    flipped = m.panels.copy()
    q = np.flatnonzero(flipped[:, 3] >= 0)[0]
    flipped[q] = flipped[q][::-1]
    with pytest.raises(MeshError, match="inconsistent orientation"):
        SurfaceMesh(m.nodes, flipped, m.component, m.component_names).check()
    from tailless.geometry.meshing import _flip
    with pytest.raises(MeshError, match="pointing inward"):
        SurfaceMesh(m.nodes, _flip(m.panels), m.component, m.component_names).check()


def test_check_catches_degenerate_and_warped_panels():
    m = _box()
    nodes = m.nodes.copy()
    q = np.flatnonzero(m.panels[:, 3] >= 0)[5]
    nodes[m.panels[q, 2]] = nodes[m.panels[q, 0]] + 1e-14
    with pytest.raises(MeshError, match="degenerate"):
        SurfaceMesh(nodes, m.panels, m.component, m.component_names).check()
    nodes = m.nodes.copy()
    # lift one corner off the panel plane by the panel's diagonal: warp 0.2 > 0.1
    diag = np.linalg.norm(nodes[m.panels[q, 2]] - nodes[m.panels[q, 0]])
    nodes[m.panels[q, 2]] += diag * m.normals[q]
    assert SurfaceMesh(nodes, m.panels, m.component, m.component_names).warp()[q] > 0.1
    with pytest.raises(MeshError, match="warped"):
        SurfaceMesh(nodes, m.panels, m.component, m.component_names).check()


def test_thin_tips_close_by_pinching_not_by_slivers(rect_factory):
    # 128 cosine-spaced panels a side on a 4 % section: a flat tip cap's panels at the
    # trailing edge were 1e-9 m^2 triangles 1e-4 m high. A tip station thinner than the strip
    # beside it is pinched to its mean line (geometry/meshing.py pinched_ends): on 4 strips a
    # half span (0.75 m wide) the whole tip, on 40 cosine strips the cap keeps its middle,
    # every panel of it at least as high as the tip strip is wide; the upper and lower panels
    # meeting on a pinched edge are the mesh's folds
    coarse = tl.panel_mesh(rect_factory(semispan=3.0, airfoil="0004", n_chord=128, n_span=4))
    caps = np.abs(coarse.normals[:, 1]) > 0.9
    assert not caps.any() and coarse.n_triangles == 0 and len(coarse.folds) == 2 * 128
    for a, b in coarse.folds:       # each pair shares its tip edge (and the trailing edge)
        assert len(set(coarse.panels[a]) & set(coarse.panels[b]) - {-1}) >= 2
    fine = tl.panel_mesh(rect_factory(semispan=3.0, airfoil="0004", n_chord=128, n_span=40))
    caps = np.flatnonzero(np.abs(fine.normals[:, 1]) > 0.9)
    y = np.unique(np.round(fine.nodes[:, 1], 9))
    width = y[-1] - y[-2]
    assert len(caps) > 100 and 0 < len(fine.folds) < 2 * 128
    assert np.ptp(fine.corners[caps, :, 2], axis=1).min() >= width * (1 - 1e-9)


def test_zero_thickness_needs_vlm(rect_factory):
    with pytest.raises(MeshError, match="zero thickness"):
        tl.panel_mesh(rect_factory(airfoil=None))
    lat = tl.vortex_lattice(rect_factory(airfoil=None), 4, 3)
    assert lat.n_panels == 4 * 6 and lat.planform()["area"] == pytest.approx(4.0)


def test_spacing_parameter():
    assert np.allclose(spaced(4, 0.0), [0, 0.25, 0.5, 0.75, 1])
    assert np.allclose(spaced(4, 1.0), 0.5 * (1 - np.cos(np.pi * np.linspace(0, 1, 5))))
    s2, m2 = np.diff(spaced(10, 2.0)), np.diff(spaced(10, -2.0))
    assert s2[0] < s2[-1] and m2[0] > m2[-1]      # sine bunches at the start, -sine at the end
    assert np.allclose(spaced(6, 3.0), np.linspace(0, 1, 7))
    with pytest.raises(tl.InputError, match="spacing parameter: got 4"):
        spaced(4, 4.0)
    with pytest.raises(tl.InputError, match="panel count: got 0"):
        spaced(0)


@pytest.mark.parametrize("n", [2, 4, 8])
def test_lattice_chord_rule_is_exact_for_a_flat_plate(n):
    # 2-D thin-airfoil theory (Katz & Plotkin sec. 5.2): a flat plate at incidence has
    # cl = 2 pi alpha and no moment about c/4; one pitching about c/4 (normalwash q (x - c/4))
    # has cl = pi q c / V and cm = -pi/8 q c / V. Discrete vortices at AVL's chordwise points
    # with their control points give all four exactly, at any n >= 2 (measured to 1e-12; the
    # quarter and three-quarter points of cosine panels give cm -0.2945 at n = 2)
    nodes, vortex, control = lattice_chord_points(n, 1.0)
    assert nodes[0] == 0.0 and nodes[-1] == 1.0 and np.all(np.diff(nodes) > 0)
    assert np.all((nodes[:-1] < vortex) & (vortex < control) & (control < nodes[1:]))
    influence = 1.0 / (2 * np.pi * (control[:, None] - vortex[None, :]))
    for normalwash, cl, cm in ((np.ones(n), 2 * np.pi, 0.0),
                               (control - 0.25, np.pi, -np.pi / 8)):
        gamma = np.linalg.solve(influence, normalwash)
        assert 2 * gamma.sum() == pytest.approx(cl, rel=1e-12)
        assert -2 * (gamma * (vortex - 0.25)).sum() == pytest.approx(cm, abs=1e-12)


def test_lattice_chord_rule_equal_and_sine_spacing():
    # equal spacing: the classic quarter / three-quarter rule; sine bunches at the leading edge
    nodes, vortex, control = lattice_chord_points(4, 0.0)
    assert np.allclose(nodes, [0, 0.25, 0.5, 0.75, 1])
    assert np.allclose(vortex, nodes[:-1] + 0.0625) and np.allclose(control, nodes[:-1] + 0.1875)
    for parameter in (2.0, -2.0, 0.5, 2.5):
        nodes, vortex, control = lattice_chord_points(6, parameter)
        assert np.all((nodes[:-1] < vortex) & (vortex < control) & (control < nodes[1:]))
    step = np.diff(lattice_chord_points(6, 2.0)[0])
    assert step[0] < step[-1]
    with pytest.raises(tl.InputError, match="spacing parameter: got 4"):
        lattice_chord_points(4, 4.0)


def test_cosine_clustering_at_edges_and_tips():
    grid = tl.vortex_lattice(tl.ice101("reference"), 16, 24).surfaces[0].grid
    dx = np.diff(grid[grid.shape[0] // 2, :, 0])
    assert dx[0] < dx[8] / 5 and dx[-1] < dx[8] / 5        # chordwise: LE and TE
    dy = np.diff(grid[:, 0, 1])
    assert dy[-1] < dy[len(dy) // 2 + 3] / 3                # spanwise: towards the tip


def test_whole_span_nodes_need_a_node_per_section():
    # AVL's surface-wide spacing moves the node nearest each section onto it; two sections on
    # one node is refused (AVL stops there too), saying what to give
    sections = tuple(tl.Section(leading_edge=(0, y, 0), chord=1.0) for y in (0.0, 0.1, 0.2, 2.0))
    wing = tl.LiftingSurface(name="w", sections=sections, n_span=3, span_nodes="whole")
    ac = tl.Aircraft(name="a", surfaces=(wing,), reference=tl.Reference(area=2, chord=1, span=2))
    with pytest.raises(tl.MeshError, match=r"surface 'w': 3 spanwise strips cannot reach its 4 "
                                           r"sections .*give it more \(n_span\)"):
        tl.vortex_lattice(ac)
    assert tl.vortex_lattice(ac, n_span=40).surfaces[0].shape[0] == 40


def _tapered_wing_with(controls, shift=(0.0, 0.0, 0.0)):
    """A swept, tapered, twisted wing with a kink section at 1.2 m, NACA 2412, moved by
    ``shift`` [m] (moment reference and mirror plane with it)."""
    af = tl.Airfoil.naca4("2412")
    dx, dy, dz = shift
    sections = tuple(tl.Section(leading_edge=(x + dx, y + dy, z + dz), chord=c,
                                twist=math.radians(t), airfoil=af)
                     for x, y, z, c, t in ((0, 0, 0, 1.2, 1.0), (0.5, 1.2, 0.06, 0.8, -1.0),
                                           (1.1, 2.5, 0.2, 0.4, -3.0)))
    wing = tl.LiftingSurface(name="wing", sections=sections, mirrored=True, mirror_plane_y=dy,
                             n_chord=10, n_span=16)
    return tl.Aircraft(name="tapered", surfaces=(wing,), controls=tuple(controls),
                       reference=tl.Reference(area=3.0, chord=0.8, span=5.0,
                                              point=(0.4 + dx, dy, dz)))


def test_a_moved_aircraft_gives_the_same_coefficients():
    # two controls meeting at a station, their hinge fractions equal up to the rounding of
    # absolute coordinates: a moved aircraft (in a random trial) had kept the two lines apart
    # there, a chordwise panel of zero chord (CL 7e-5 and Cm 1.5e-4 apart); now one node
    from tailless.geometry.stations import sample_surface
    parts = [tl.ControlSurface(name=name, kind="flap", surface="wing", span=span,
                               hinge=hinge, side="both", duplicate_sign=sign)
             for name, span, hinge, sign in (("flap", (0.3, 1.7), (0.75, 0.75), 1),
                                             ("aileron", (1.7, 2.5), (0.75 + 1e-13, 0.75), -1))]
    st = sample_surface(_tapered_wing_with(parts).surface("wing"), tuple(parts), lattice=True)
    assert np.diff(st.xc, axis=1).min() > 1e-3
    cond = tl.FlightCondition(speed=30.0, alpha=math.radians(5.0), beta=math.radians(3.0),
                              p=0.3, r=-0.2, altitude=0.0,
                              deflections={"flap": math.radians(10), "aileron": math.radians(5)})
    for shift in ((-1.45, -0.32, 1.26), (3.0, 7.0, -2.0)):
        for fidelity in ("vlm", "panel"):
            a, b = (tl.solve(_tapered_wing_with(parts, s), cond, fidelity)
                    for s in ((0.0, 0.0, 0.0), shift))
            for name in ("CL", "CY", "Cl", "Cm", "Cn"):
                assert getattr(b, name) == pytest.approx(getattr(a, name), rel=1e-9,
                                                         abs=1e-11), (fidelity, name)


def test_span_breaks_within_a_micron_of_a_section_are_the_section():
    # a flap whose blend zone ends 1e-8 m from the kink section (as an exported AVL file puts
    # a section on every blend-zone edge): that interval had been given strips of its own, of
    # 1e-8 m, and the lattice was singular (CL -51 for 0.97)
    from tailless.geometry.stations import BLEND_FRACTION, sample_surface
    plane = _tapered_wing_with([])
    kink = plane.surface("wing").span_coordinates()[1]
    start = kink + 0.5 * BLEND_FRACTION * plane.surface("wing").semispan + 1e-8
    flap = tl.ControlSurface(name="flap", kind="flap", surface="wing", span=(start, 2.2),
                             hinge=(0.75, 0.75), side="both")
    st = sample_surface(plane.surface("wing"), (flap,), lattice=True)
    assert np.diff(st.s).min() > 1e-3
    cond = tl.FlightCondition(speed=30.0, alpha=math.radians(4.0), altitude=0.0)
    with_flap = plane.model_copy(update={"controls": (flap,)})
    assert tl.solve(with_flap, cond, "vlm").CL == pytest.approx(
        tl.solve(plane, cond, "vlm").CL, rel=0.01)


def test_lattice_size_counts_without_building():
    # the count the panel budget searches over (panels=N) equals the lattice's own
    from tailless.geometry.meshing import lattice_size
    for ac in (tl.ice101(), tl.ice101("reference")):
        for n_chord, n_span in ((6, 4), (9, 17), (20, 30)):
            assert lattice_size(ac, n_chord, n_span) == tl.vortex_lattice(ac, n_chord,
                                                                           n_span).n_panels
