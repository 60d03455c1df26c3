"""Control deflections as geometry, against the rigid rotations they must be (analytic), with
The signs of docs/conventions.md: flap trailing edge down, leading-edge flap leading edge down, spoiler up,
all-moving tip trailing edge down, all for positive deflection."""

import math

import numpy as np
import pytest

import tailless as tl
from tailless.geometry.stations import BLEND_FRACTION, continued_ends, control_weight
from tailless.io.avl import parse_avl
from tests.conftest import rectangular_wing
from tests.validation.wings import avl_flying_wing

D = math.radians(20.0)


def wing_with(kind, span, hinge, side="right", **kw):
    c = tl.ControlSurface(name="c", kind=kind, surface="wing", span=span, hinge=hinge,
                          side=side, limits=(-math.radians(60), math.radians(60)), **kw)
    return rectangular_wing(controls=[c], n_chord=10, n_span=16)


def station(grid, y):
    """Index of the lattice/ring station nearest y."""
    return int(np.argmin(np.abs(grid[:, 0, 1] - y)))


def test_flap_rotates_trailing_edge_down():
    ac = wing_with("flap", (0.5, 1.5), (0.7, 0.7))
    g = tl.vortex_lattice(ac, deflections={"c": D}).surfaces[0].grid
    j = station(g, 1.0)
    assert g[j, -1] == pytest.approx([0.7 + 0.3 * math.cos(D), g[j, -1, 1], -0.3 * math.sin(D)])
    hinge = np.isclose(tl.vortex_lattice(ac).surfaces[0].grid[j, :, 0], 0.7)
    assert hinge.sum() == 1 and np.allclose(g[j, hinge, 2], 0.0)       # a node on the hinge
    # the left half is untouched (side = right)
    jl = station(g, -1.0)
    assert np.allclose(g[jl, :, 2], 0.0)


def test_flap_on_a_fin_turns_right_about_its_root_to_tip_hinge():
    # a vertical surface has no "down": positive deflection is the right-hand rotation about
    # the hinge line taken root to tip (the wing's "trailing edge down", and AVL's rule). A fin
    # built upward turns its trailing edge to the right (+y), one built downward to the left
    for tip_z, side in ((1.0, 1.0), (-1.0, -1.0)):
        fin = tl.LiftingSurface(name="fin", n_chord=10, n_span=6, sections=(
            tl.Section(leading_edge=(0, 0, 0), chord=1.0),
            tl.Section(leading_edge=(0, 0, tip_z), chord=1.0)))
        ac = tl.Aircraft(name="fin", reference=tl.Reference(area=1.0, chord=1.0, span=1.0),
                         surfaces=(fin,), controls=(tl.ControlSurface(
                             name="rudder", kind="flap", surface="fin", span=(0.0, 1.0),
                             hinge=(0.7, 0.7)),))
        g = tl.vortex_lattice(ac, deflections={"rudder": D}).surfaces[0].grid
        assert g[3, -1, 1] == pytest.approx(side * 0.3 * math.sin(D))
        assert g[3, -1, 0] == pytest.approx(0.7 + 0.3 * math.cos(D))


def test_leading_edge_flap_droops():
    ac = wing_with("leading_edge_flap", (0.5, 1.5), (0.2, 0.2))
    g = tl.vortex_lattice(ac, deflections={"c": D}).surfaces[0].grid
    j = station(g, 1.0)
    assert g[j, 0, 0] == pytest.approx(0.2 - 0.2 * math.cos(D))
    assert g[j, 0, 2] == pytest.approx(-0.2 * math.sin(D))
    assert np.allclose(g[j, -1], tl.vortex_lattice(ac).surfaces[0].grid[j, -1])


def test_all_moving_tip_rotates_whole():
    ac = wing_with("all_moving_tip", (1.5, 2.0), (0.5, 0.5))
    g = tl.vortex_lattice(ac, deflections={"c": D}).surfaces[0].grid
    tip = g[-1]
    assert tip[-1, 2] == pytest.approx(-0.5 * math.sin(D))   # trailing edge down
    assert tip[0, 2] == pytest.approx(0.5 * math.sin(D))     # leading edge up
    assert np.allclose(np.linalg.norm(tip[-1] - tip[0]), 1.0)  # rigid


def test_spoiler_rises_from_the_upper_surface():
    ac = wing_with("spoiler", (0.5, 1.5), (0.5, 0.5), extent=0.1)
    m0 = tl.panel_mesh(ac)
    m = tl.panel_mesh(ac, deflections={"c": D})
    moved = np.linalg.norm(m.nodes - m0.nodes, axis=1) > 1e-12
    p = m0.nodes[moved]
    assert np.all(p[:, 2] > 0)                               # upper surface only
    assert np.allclose(p[:, 0], 0.6)                          # the plate's trailing edge
    t = tl.Airfoil.naca4("0010")
    hinge = np.array([0.5, 0.0, t.half_thickness(0.5)])
    rel = np.array([0.1, 0.0, t.half_thickness(0.6) - t.half_thickness(0.5)])
    c, s = math.cos(-D), math.sin(-D)                         # rotation -delta about +y
    expected = hinge + [rel[0] * c + rel[2] * s, 0.0, -rel[0] * s + rel[2] * c]
    full = np.abs(p[:, 1] - 1.0) < 0.5 - BLEND_FRACTION * 2.0 / 2 - 1e-9   # beyond the blend
    got = m.nodes[moved][full]
    assert np.allclose(got[:, [0, 2]], expected[[0, 2]], atol=1e-12)
    assert np.all(got[:, 2] > p[full][:, 2] + 0.1 * math.sin(D) * 0.9)


def test_mirror_sides_are_mirror_symmetric():
    flaps = [tl.ControlSurface(name=f"f_{s}", kind="flap", surface="wing", side=s,
                               span=(0.5, 1.5), hinge=(0.7, 0.7)) for s in ("left", "right")]
    ac = rectangular_wing(controls=flaps)
    g = tl.vortex_lattice(ac, deflections={"f_left": D, "f_right": D}).surfaces[0].grid
    assert np.allclose(g, g[::-1] * [1.0, -1.0, 1.0], atol=1e-12)
    g_left = tl.vortex_lattice(ac, deflections={"f_left": D}).surfaces[0].grid
    j = station(g_left, -1.0)
    assert g_left[j, -1, 2] == pytest.approx(-0.3 * math.sin(D))  # left trailing edge down too


def test_blend_zone_ramps_to_zero():
    ac = wing_with("flap", (0.5, 1.5), (0.7, 0.7))
    g = tl.vortex_lattice(ac, deflections={"c": D}).surfaces[0].grid
    # the zone is centred on the side edge: full deflection from half its width inside, none
    # from half its width outside, half at the edge, so the deflected span is the nominal one
    half = BLEND_FRACTION * 2.0 / 2
    y, dz = g[:, -1, 1], g[:, -1, 2]
    full = -0.3 * math.sin(D)
    assert np.allclose(dz[(y > 0.5 + half - 1e-9) & (y < 1.5 - half + 1e-9)], full)
    outside = (y < 0.5 - half - 1e-9) | (y > 1.5 + half + 1e-9)
    assert np.all(dz[outside] == 0.0)
    blend = (y > 0.5 - half + 1e-9) & (y < 0.5 + half - 1e-9)
    assert blend.sum() >= 2 and np.all((dz[blend] < 0) & (dz[blend] > full))
    w = control_weight(ac.controls[0], np.array([0.5 - half, 0.5, 0.5 + half, 1.0]), 2.0)
    assert np.allclose(w, [0.0, 0.5, 1.0, 1.0])


def test_two_parts_of_one_control_meet_without_a_blend_zone():
    # one flap in two parts (an AVL CONTROL over three sections whose hinge line bends): no
    # blend zone at the edge they share, each station turned once, by the part starting there
    parts = [tl.ControlSurface(name="c", kind="flap", surface="wing", span=span, hinge=hinge,
                               limits=(-1.0, 1.0))
             for span, hinge in (((0.5, 1.0), (0.7, 0.7)), ((1.0, 1.5), (0.7, 0.8)))]
    ac = rectangular_wing(controls=parts, n_chord=10, n_span=16)
    assert continued_ends(parts[0], parts) == (False, True)
    assert continued_ends(parts[1], parts) == (True, False)
    s = np.array([0.9, 1.0 - 1e-6, 1.0, 1.0 + 1e-6])
    assert np.allclose(control_weight(parts[0], s, 2.0, continued=(False, True)), [1, 1, 0, 0])
    assert np.allclose(control_weight(parts[1], s, 2.0, continued=(True, False)), [0, 0, 1, 1])
    g = tl.vortex_lattice(ac, deflections={"c": D}).surfaces[0].grid
    y, dz = g[:, -1, 1], g[:, -1, 2]
    near = (y > 1.0 - BLEND_FRACTION) & (y < 1.0 + BLEND_FRACTION)   # the shared edge
    assert near.any() and np.allclose(dz[near], -0.3 * math.sin(D), rtol=0.05)


def test_control_ends_at_a_winglet_on_its_tip():
    # an elevon to the tip of a flying wing whose winglet stands there. Deflected to the tip
    # with nothing done at the joint, the edge's trailing legs had moved 4 mm off the winglet's
    # root, near its first control points: CL rose 0.0266 at +2 deg and fell 0.0554 at -2 deg
    # (AVL 3.40 on the same file: +0.03412 / -0.03409). A ramp to zero inside the control's
    # span at the junction kept the tip on the winglet's root: +-0.0335, linear to 1e-3. Where
    # the two end sections match (same leading edge and chord), as here, the lattice now
    # shares the two rows instead and needs no ramp: measured +0.03449 / -0.03436; with the
    # winglet's root twisted 2 deg +0.03469 / -0.03458 (AVL +0.03417 / -0.03414; ramped and
    # apart, as before, 0.0312). The panel mesh and unmatched junctions keep the ramp
    ac = parse_avl(avl_flying_wing()[0])
    assert ac.junctions("wing") == (None, frozenset()) and \
        ac.junctions("winglet") == (frozenset({"elevon"}), None)
    assert ac.matched_ends("wing") == (False, True)
    assert tl.ice101().junctions("wing") == (None, None)
    elevon, semispan = ac.controls[0], ac.surface("wing").semispan
    width = BLEND_FRACTION * semispan
    w = control_weight(elevon, np.array([semispan - width, semispan - width / 2, semispan]),
                       semispan, joined=(False, True))
    assert np.allclose(w, [1.0, 0.5, 0.0])
    cond = tl.FlightCondition(mach=0.05, alpha=math.radians(3.85), altitude=0.0)

    def elevon_lift(aircraft):
        cl = [tl.solve(aircraft, cond.replace(deflections={"elevon": math.radians(d)}), "vlm",
                       trailing_legs=False).CL for d in (-2.0, 0.0, 2.0)]
        return cl[2] - cl[1], cl[1] - cl[0]

    def winglet_root(**change):
        wing, winglet = ac.surfaces
        root = winglet.sections[0].model_copy(update=change)
        return ac.model_copy(update={"surfaces": (wing, winglet.model_copy(
            update={"sections": (root,) + winglet.sections[1:]}))})
    for plane, avl in ((ac, 0.03412), (winglet_root(twist=math.radians(2.0)), 0.03417)):
        up, down = elevon_lift(plane)
        assert up == pytest.approx(down, rel=5e-3) and up == pytest.approx(avl, rel=0.02)
    # the winglet's root chord 0.4 m against the tip's 0.5 m: unmatched, ramped (measured
    # +-0.03303 against AVL's +0.03346 / -0.03344)
    short = winglet_root(chord=0.4)
    assert short.matched_ends("wing") == (False, False)
    up, down = elevon_lift(short)
    assert up == pytest.approx(down, rel=1e-3) and up == pytest.approx(0.03346, rel=0.02)
    # the panel mesh (both surfaces at 12 chordwise panels, so joined into one closed
    # component: tests/test_aero.py) stays closed with the elevon deflected 20 deg
    mesh = tl.panel_mesh(ac.model_copy(update={"surfaces": tuple(
        s.model_copy(update={"sections": tuple(sec.model_copy(update={
            "airfoil": tl.Airfoil.naca4("0010")}) for sec in s.sections)})
        for s in ac.surfaces)}), n_chord=12, deflections={"elevon": math.radians(20)})
    assert mesh.component_names == ("winglet_left+wing+winglet_right",)   # check() inside


@pytest.mark.parametrize("resolution", [(8, 12), (16, 24)])
def test_ice101_meshes_stay_closed_at_the_limits(ice, resolution):
    every_limit = {c.name: (c.limits[1] if abs(c.limits[1]) >= abs(c.limits[0]) else
                            c.limits[0]) for c in ice.controls}
    m = tl.panel_mesh(ice, *resolution, deflections=every_limit)   # check() inside
    assert m.warp().max() < 0.1
    base = tl.panel_mesh(ice, *resolution)
    assert m.n_panels == base.n_panels                 # same topology: finite differences work
    # rigid rotations keep the sections' areas up to the crimp at the hinge line, which
    # shrinks with the chordwise spacing (measured: -0.25 % at (8, 12), -0.09 % at (16, 24) for
    # the leading-edge flap at 40 deg); spoilers add the wedge under their plates, so they are
    # left out of this comparison
    for name, angle in every_limit.items():
        if not name.startswith("ssd"):
            rotated = tl.panel_mesh(ice, *resolution, deflections={name: angle})
            assert rotated.volume() == pytest.approx(base.volume(), rel=0.003), name


def test_deflection_errors(ice):
    with pytest.raises(tl.InputError, match="deflection of 'amt_right': got '70 deg'; expected "
                                            r"a value within its limits \[0, 60\] deg"):
        tl.panel_mesh(ice, deflections={"amt_right": math.radians(70)})
    with pytest.raises(tl.InputError, match="control: got 'rudder'"):
        tl.vortex_lattice(ice, deflections={"rudder": 0.1})
    with pytest.raises(tl.InputError, match="a number"):
        tl.vortex_lattice(ice, deflections={"amt_left": "lots"})
    with pytest.raises(tl.InputError, match="nan deg"):
        tl.vortex_lattice(ice, deflections={"amt_left": float("nan")})
