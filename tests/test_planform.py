"""The planform view and the mean aerodynamic chord (issue 20 point 3)."""

import math

import pytest

import tailless as tl
from tailless.report.planform import main_surface, mean_chord, planform_figure


def tapered_wing(root=0.4, tip=0.2, semispan=1.0, sweep_le=0.4):
    sections = (tl.Section(leading_edge=(0.0, 0.0, 0.0), chord=root),
                tl.Section(leading_edge=(sweep_le, semispan, 0.0), chord=tip))
    wing = tl.LiftingSurface(name="wing", sections=sections, mirrored=True)
    fin = tl.LiftingSurface(name="fin", sections=(
        tl.Section(leading_edge=(0.3, 0.0, 0.0), chord=0.1),
        tl.Section(leading_edge=(0.35, 0.0, 0.15), chord=0.05)))
    flap = tl.ControlSurface(name="elevon", kind="flap", surface="wing", span=(0.2, 1.0),
                             hinge=(0.75, 0.75), side="both")
    return tl.Aircraft(name="taper", reference=tl.Reference(area=0.6, chord=0.3, span=2.0),
                       surfaces=(wing, fin), controls=(flap,),
                       mass=tl.MassProperties(mass=2.0, Ixx=0.2, Iyy=0.05, Izz=0.24,
                                              cg=(0.17, 0.0, 0.0)))


def test_the_mean_chord_of_a_tapered_wing_is_raymers():
    # Raymer (Aircraft Design, sec. 7.5): c_bar = 2/3 c_r (1 + l + l^2) / (1 + l), at
    # y_bar = b/6 (1 + 2 l) / (1 + l), its leading edge on the swept leading edge there;
    # the main surface is the wing, not the (larger-chord but vertical) fin
    ac = tapered_wing()
    taper = 0.5
    mac = mean_chord(main_surface(ac))
    assert main_surface(ac).name == "wing"
    assert mac.chord == pytest.approx(2 / 3 * 0.4 * (1 + taper + taper**2) / (1 + taper),
                                      rel=1e-5)
    assert mac.y == pytest.approx(2.0 / 6 * (1 + 2 * taper) / (1 + taper), rel=1e-5)
    assert mac.x == pytest.approx(0.4 * mac.y, rel=1e-5)


def test_the_planform_marks_the_cg_the_neutral_point_and_the_controls():
    fig = planform_figure(tapered_wing(), neutral_point_x=0.2675)
    labels = fig.axes[0].get_legend_handles_labels()[1]
    assert "elevon" in labels and "c.g. x 0.17 m" in labels
    assert "neutral point x 0.2675 m" in labels
    assert any(label.startswith("MAC 0.3111") for label in labels)
    assert fig.axes[0].get_xlabel() == "y [m] (right)" and math.isfinite(
        fig.axes[0].get_ylim()[0])


def test_chordwise_cp_cuts_show_the_suction_side_on_top():
    # issue 20 point 3: upper and lower Cp at three span stations of the ICE 101 at 3.76 deg
    # (a coarse panel mesh): one strip each, the upper surface's suction peak below the lower
    # surface's Cp (the lift), both ends of each cut at the same trailing-edge Cp within 0.05
    import numpy as np

    from tailless.report.study_report import CUTS, _cp_cuts
    res = tl.solve(tl.ice101(), tl.FlightCondition(mach=0.3, alpha=math.radians(3.76)),
                   "panel", panels=800)
    fig = _cp_cuts(res.mesh, np.asarray(res.surface["cp"]))
    assert len(fig.axes) == len(CUTS)
    for ax in fig.axes:
        upper, lower = (line.get_ydata() for line in ax.get_lines())
        assert upper.min() < lower.min() and len(upper) == len(lower)
        assert abs(upper[-1] - lower[-1]) < 0.05
