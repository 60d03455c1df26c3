"""Aircraft model validation: every bad input names the field, the value and what is expected."""

import math

import pytest

import tailless as tl
from tailless.errors import InputError
from tests.conftest import rectangular_wing


def sec(y, chord=1.0):
    return tl.Section(leading_edge=(0, y, 0), chord=chord, airfoil="naca0010")


def test_negative_chord_names_field():
    with pytest.raises(ValueError) as err:
        tl.Section(leading_edge=(0, 0, 0), chord=-1.0)
    assert "chord" in str(err.value) and "-1" in str(err.value)


def test_sections_at_same_span_position():
    with pytest.raises(ValueError, match="same span position"):
        tl.LiftingSurface(name="w", sections=(sec(0), sec(0)))


def test_sections_out_of_span_order():
    # a section listed out of order folds the surface back on itself (an AVL file with its
    # sections at y 0, 1.5, 0.6 gave CL -33 at alpha 4 deg before this check); a 90-deg turn
    # (wing to winglet) is a surface, a sharper one is refused
    with pytest.raises(ValueError, match=r"section 2 turns back from sections 0 to 1 by 180.0"):
        tl.LiftingSurface(name="w", sections=(sec(0), sec(1.5), sec(0.6)))
    winglet = tl.Section(leading_edge=(0, 1.5, 0.5), chord=0.5, airfoil="naca0010")
    assert tl.LiftingSurface(name="w", sections=(sec(0), sec(1.5), winglet)).semispan == 2.0


def test_mirrored_surface_on_wrong_side():
    with pytest.raises(ValueError, match=r"\+y side"):
        tl.LiftingSurface(name="w", sections=(sec(-1), sec(-2)), mirrored=True)


def test_a_surface_built_towards_minus_y_is_warned_to_be_upside_down():
    # AVL's convention, which ours follows: a surface's upper side is the x axis crossed with
    # its root-to-tip direction (AVL 3.40 gives a NACA 2412 left wing so built the lift of an
    # inverted one: tests/validation/test_avl_reference.py)
    sections = (tl.Section(leading_edge=(0, 0, 0), chord=1.0),
                tl.Section(leading_edge=(0.2, -2.0, 0.1), chord=0.6))
    with pytest.warns(UserWarning, match=r"surface 'left' runs from root to tip towards -y"):
        tl.LiftingSurface(name="left", sections=sections)
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("error")   # a right wing, and a fin built downwards: no warning
        tl.LiftingSurface(name="right", sections=tuple(
            sec.model_copy(update={"leading_edge": (sec.leading_edge[0], -sec.leading_edge[1],
                                                    sec.leading_edge[2])}) for sec in sections))
        tl.LiftingSurface(name="ventral", sections=(
            tl.Section(leading_edge=(0, 0, 0), chord=1.0),
            tl.Section(leading_edge=(0.3, 0.0, -1.0), chord=0.6)))


def test_control_on_unknown_surface_and_beyond_span():
    flap = dict(name="f", kind="flap", span=(0.0, 1.0), hinge=(0.7, 0.7))
    with pytest.raises(ValueError, match="does not exist"):
        rectangular_wing(controls=[tl.ControlSurface(surface="tail", **flap)])
    with pytest.raises(ValueError, match="beyond the end"):
        rectangular_wing(controls=[tl.ControlSurface(surface="wing", **{**flap,
                                                                         "span": (0, 3.0)})])
    with pytest.raises(ValueError, match="not mirrored"):
        rectangular_wing(mirrored=False,
                         controls=[tl.ControlSurface(surface="wing", side="left", **flap)])


def test_control_field_checks():
    base = dict(name="f", kind="flap", surface="wing", span=(0.0, 1.0), hinge=(0.7, 0.7))
    with pytest.raises(ValueError, match="start < end"):
        tl.ControlSurface(**{**base, "span": (1.0, 0.5)})
    with pytest.raises(ValueError, match=r"\[0, 1\]"):
        tl.ControlSurface(**{**base, "hinge": (0.7, 1.2)})
    with pytest.raises(ValueError, match="lower <= upper"):
        tl.ControlSurface(**{**base, "limits": (0.5, -0.5)})
    with pytest.raises(ValueError, match="trailing edge"):
        tl.ControlSurface(**{**base, "kind": "spoiler", "hinge": (0.9, 0.9), "extent": 0.1})
    with pytest.raises(ValueError, match="kind"):
        tl.ControlSurface(**{**base, "kind": "canard"})


def test_twist_beyond_a_right_angle_is_refused():
    with pytest.raises(ValueError, match="twist 95 deg is outside"):
        tl.Section(leading_edge=(0, 0, 0), chord=1.0, twist=math.radians(95))


def test_a_control_may_not_deflect_one_region_twice():
    flap = dict(name="f", kind="flap", surface="wing", hinge=(0.7, 0.7))
    # one name over adjacent spans (as AVL files give it, a part per section pair) is fine,
    # and so are parts on opposite sides
    rectangular_wing(controls=[tl.ControlSurface(span=(0.0, 1.0), **flap),
                               tl.ControlSurface(span=(1.0, 1.5), **flap),
                               tl.ControlSurface(span=(0.0, 1.0), side="left", **flap)])
    with pytest.raises(ValueError, match=r"two parts on the same side .* overlap"):
        rectangular_wing(controls=[tl.ControlSurface(span=(0.0, 1.0), side="both", **flap),
                                   tl.ControlSurface(span=(0.5, 1.5), side="left", **flap)])


def test_mass_properties_must_be_physical():
    with pytest.raises(ValueError, match="indefinite"):
        tl.MassProperties(mass=1, Ixx=1, Iyy=2, Izz=2, Ixz=5)
    with pytest.raises(ValueError, match="triangle inequality"):
        tl.MassProperties(mass=1, Ixx=1, Iyy=1, Izz=5)
    with pytest.raises(ValueError, match="mass"):
        tl.MassProperties(mass=0, Ixx=1, Iyy=1, Izz=1)


def test_unknown_control_name_lists_known():
    ac = tl.ice101()
    with pytest.raises(InputError) as err:
        ac.control_parts("rudder")
    assert "rudder" in str(err.value) and "amt_right" in str(err.value)


def test_mirror_controls_pair_left_and_right():
    # the ICE 101's left and right controls are each other's mirror images; a control on
    # both sides, or one whose image differs in anything (here its hinge), has none
    ac = tl.ice101()
    assert {n: ac.mirror_control(n) for n in ("elevon_left", "amt_right", "ssd_left")} == {
        "elevon_left": "elevon_right", "amt_right": "amt_left", "ssd_left": "ssd_right"}
    right = next(c for c in ac.controls if c.name == "elevon_right")
    moved = tuple(c.model_copy(update={"hinge": (0.7, 0.7)}) if c is right else c
                  for c in ac.controls)
    assert ac.model_copy(update={"controls": moved}).mirror_control("elevon_left") is None
    both = tuple(c.model_copy(update={"side": "both"}) if c is right else c
                 for c in ac.controls)
    assert ac.model_copy(update={"controls": both}).mirror_control("elevon_right") is None


def test_unique_surface_names_and_unknown_field():
    wing = rectangular_wing().surfaces[0]
    with pytest.raises(ValueError, match="unique"):
        tl.Aircraft(reference=tl.Reference(area=1, chord=1, span=1), surfaces=(wing, wing))
    with pytest.raises(ValueError, match="Extra inputs"):
        tl.Reference(area=1, chord=1, span=1, sweep=3)


def test_value_objects_are_immutable_and_angles_in_radians():
    s = tl.Section(leading_edge=(0, 0, 0), chord=1.0, twist_deg=3.0)
    assert s.twist == pytest.approx(math.radians(3.0))
    with pytest.raises(ValueError):
        s.chord = 2.0
    with pytest.raises(ValueError, match="not both"):
        tl.Section(leading_edge=(0, 0, 0), chord=1.0, twist=0.1, twist_deg=3.0)
