"""Wing geometries of the validation cases (shared by the validation tests and benchmarks)."""

import math
from pathlib import Path

import numpy as np

import tailless as tl


def delta_wing(aspect_ratio: float, n_chord: int = 12, n_span: int = 16, airfoil=None):
    """Flat sharp-edged delta: apex at 0, root chord 1 m, straight trailing edge,
    span = aspect_ratio / 2 m; reference chord the MAC (2/3), area c b / 2."""
    c, b = 1.0, aspect_ratio / 2.0
    af = tl.Airfoil.flat() if airfoil is None else tl.Airfoil.naca4(airfoil)
    wing = tl.LiftingSurface(
        name="delta", mirrored=True, n_chord=n_chord, n_span=n_span,
        sections=(tl.Section(leading_edge=(0, 0, 0), chord=c, airfoil=af),
                  tl.Section(leading_edge=(c, b / 2, 0), chord=0.0, airfoil=af)))
    return tl.Aircraft(name=f"delta AR {aspect_ratio}", surfaces=(wing,),
                       reference=tl.Reference(area=c * b / 2, chord=2 * c / 3, span=b))


def elliptic_wing(aspect_ratio: float = 6.37, n_span: int = 24, n_chord: int = 12,
                  airfoil=None, chord_spacing: float = 1.0):
    """Elliptic planform, span 2 m, straight quarter-chord line, sections at equal steps of the
    eccentric angle (so strips are finer towards the tips), one panel between sections."""
    b = 2.0
    area = b * b / aspect_ratio
    c0 = 4 * area / (math.pi * b)
    af = tl.Airfoil.flat() if airfoil is None else tl.Airfoil.naca4(airfoil)
    sections = []
    for y in (b / 2) * np.sin(np.linspace(0, math.pi / 2, n_span + 1)):
        c = c0 * math.sqrt(max(0.0, 1 - (2 * y / b) ** 2))
        sections.append(tl.Section(leading_edge=((c0 - c) / 4, float(y), 0), chord=c,
                                   airfoil=af))
    wing = tl.LiftingSurface(name="elliptic", sections=tuple(sections), mirrored=True,
                             n_chord=n_chord, n_span=n_span, span_spacing=0.0,
                             chord_spacing=chord_spacing)
    return tl.Aircraft(name=f"elliptic AR {aspect_ratio}", surfaces=(wing,),
                       reference=tl.Reference(area=area, chord=area / b, span=b))


def swept_wing(sweep_deg: float, airfoil=None, n_chord: int = 16, n_span: int = 24):
    """Untapered wing of aspect ratio 4 (chord 1 m, span 4 m), leading edge swept by
    ``sweep_deg``, moments about the quarter chord of the mean chord."""
    af = tl.Airfoil.flat() if airfoil is None else tl.Airfoil.naca4(airfoil)
    x_tip = 2.0 * math.tan(math.radians(sweep_deg))
    wing = tl.LiftingSurface(
        name="wing", mirrored=True, n_chord=n_chord, n_span=n_span,
        sections=(tl.Section(leading_edge=(0, 0, 0), chord=1.0, airfoil=af),
                  tl.Section(leading_edge=(x_tip, 2.0, 0), chord=1.0, airfoil=af)))
    return tl.Aircraft(name=f"swept {sweep_deg:g}", surfaces=(wing,),
                       reference=tl.Reference(area=4.0, chord=1.0, span=4.0,
                                              point=(x_tip / 2 + 0.25, 0.0, 0.0)))


def avl_wing(title: str, reference: tuple, x_ref: float, tip: tuple, n_chord: int,
             n_span: int) -> str:
    """An AVL input file of a mirrored wing from a root section (LE at 0, chord 1 m) to ``tip``
    = (x_le, y_le, z_le, chord [m], twist [deg]); reference (S, c, b); cosine spacing both ways
    (tests/validation/test_avl_reference.py, benchmarks/compare_avl.py)."""
    area, chord, span = reference
    x, y, z, c, twist = tip
    return (f"{title}\n0.0\n0 0 0.0\n{area} {chord} {span}\n{x_ref} 0.0 0.0\n"
            f"SURFACE\nwing\n{n_chord} 1.0 {n_span} 1.0\nYDUPLICATE\n0.0\n"
            f"SECTION\n0.0 0.0 0.0 1.0 0.0\nSECTION\n{x} {y} {z} {c} {twist}\n")


def avl_rectangle(n_chord: int = 16, n_span: int = 24, tip_twist: float = 0.0) -> str:
    """Rectangle, AR 4, moments about the quarter chord."""
    return avl_wing("rectangle AR 4", (4.0, 1.0, 4.0), 0.25, (0.0, 2.0, 0.0, 1.0, tip_twist),
                    n_chord, n_span)


def avl_swept(n_chord: int = 12, n_span: int = 20, tip_z: float = 0.175,
              tip_twist: float = 0.0) -> str:
    """Swept (leading edge 26.6 deg), tapered (0.5) wing, AR 5.33, tip raised by ``tip_z``
    (0.175 m: 5 deg of dihedral)."""
    return avl_wing("swept tapered wing", (3.0, 0.75, 4.0), 0.4, (1.0, 2.0, tip_z, 0.5, tip_twist),
                    n_chord, n_span)


def avl_cambered(n_chord: int = 10, n_span: int = 16, semispan: float = 2.0,
                 tip_chord: float = 1.0, tip_airfoil: str = "2412") -> str:
    """A mirrored wing from a NACA 2412 root (chord 1 m) to ``tip_airfoil`` at the tip (chord
    ``tip_chord``), straight leading edge, moments about 0.25 m; Sref the trapezoid's area,
    Cref its mean chord."""
    area = semispan * (1.0 + tip_chord)
    return (f"cambered wing\n0.0\n0 0 0.0\n{area} {area / (2 * semispan)} {2 * semispan}\n"
            f"0.25 0.0 0.0\nSURFACE\nwing\n{n_chord} 1.0 {n_span} 1.0\nCOMPONENT\n1\n"
            f"YDUPLICATE\n0.0\nSECTION\n0.0 0.0 0.0 1.0 0.0\nNACA\n2412\n"
            f"SECTION\n0.0 {semispan} 0.0 {tip_chord} 0.0\nNACA\n{tip_airfoil}\n")


def avl_with_vertical_surfaces(kind: str, n_chord_fin: int = 10, one_component: bool = True
                               ) -> str:
    """The swept, tapered wing of :func:`avl_swept` (flat) with vertical surfaces: ``"fin"``, a
    centreline fin behind the wing (0.8 m high, leading edge swept 26.6 deg, taper 0.58) with a
    full-span rudder aft of 70 % chord; ``"winglets"``, a winglet (0.5 m high, chord 0.5 to
    0.3 m) standing on each tip. ``one_component``: every SURFACE in AVL's COMPONENT 1 (else each
    its own, where AVL smooths the others' vortices with a core)."""
    text = avl_swept(tip_z=0.0).replace("wing\n12 1.0 20 1.0\n", "wing\n12 1.0 20 1.0\n"
                                        + ("COMPONENT\n1\n" if one_component else ""))
    component = "COMPONENT\n1\n" if one_component else ""
    if kind == "fin":
        rudder = "CONTROL\nrudder 1.0 0.7 0.0 0.0 0.0 1.0\n"
        return (text + f"SURFACE\nfin\n{n_chord_fin} 1.0 12 1.0\n{component}"
                f"SECTION\n1.2 0.0 0.0 0.6 0.0\n{rudder}SECTION\n1.6 0.0 0.8 0.35 0.0\n{rudder}")
    if kind == "winglets":
        return (text + f"SURFACE\nwinglet\n8 1.0 8 1.0\n{component}YDUPLICATE\n0.0\n"
                "SECTION\n1.0 2.0 0.0 0.5 0.0\nSECTION\n1.3 2.0 0.5 0.3 0.0\n")
    raise ValueError(kind)


def avl_flying_wing() -> tuple[str, str]:
    """(AVL geometry, AVL mass file) of a tailless aircraft: the swept, tapered wing of
    :func:`avl_swept` (5 deg of dihedral) with an elevon aft of 75 % chord over its outer half,
    to the tip, where a winglet (0.5 m high, chord 0.5 to 0.3 m) stands, all in COMPONENT 1;
    1000 kg of four items with their c.g. at the geometry origin, the moment reference point
    (so that AVL, which takes its apparent inertia about the origin, takes it about the c.g.)."""
    elevon = "CONTROL\nelevon 1.0 0.75 0.0 0.0 0.0 1.0\n"
    geometry = ("flying wing\n0.05\n0 0 0.0\n3.0 0.75 4.0\n0.0 0.0 0.0\n"
                "SURFACE\nwing\n12 1.0\nCOMPONENT\n1\nYDUPLICATE\n0.0\n"
                "SECTION\n-0.55 0.0 0.0 1.0 0.0 10 1.0\n"
                f"SECTION\n-0.05 1.0 0.0875 0.75 0.0 10 1.0\n{elevon}"
                f"SECTION\n0.45 2.0 0.175 0.5 0.0\n{elevon}"
                "SURFACE\nwinglet\n8 1.0 8 1.0\nCOMPONENT\n1\nYDUPLICATE\n0.0\n"
                "SECTION\n0.45 2.0 0.175 0.5 0.0\nSECTION\n0.75 2.0 0.675 0.3 0.0\n")
    mass = ("Lunit = 1.0 m\nMunit = 1.0 kg\nTunit = 1.0 s\ng = 9.81\nrho = 1.225\n"
            "#  mass  x  y  z  Ixx  Iyy  Izz  Ixy  Ixz  Iyz\n"
            "600.0 -0.05 0.0 0.0 40.0 30.0 60.0 0 2.0 0   ! centre body\n"
            "150.0 0.10 1.2 0.05 5.0 10.0 12.0   ! right wing\n"
            "150.0 0.10 -1.2 0.05 5.0 10.0 12.0  ! left wing\n"
            "100.0 0.0 0.0 -0.15   ! payload\n")
    return geometry, mass


def avl_wing_and_tail(n_span_tail: int, z_tail: float) -> str:
    """The flat wing of :func:`avl_swept` and a horizontal tail (span 1.6 m, chord 0.5 to 0.35 m,
    leading edge 1.5 m behind the wing's root trailing edge) ``z_tail`` [m] above the wing's
    plane, ``n_span_tail`` strips a side, both in AVL's COMPONENT 1."""
    text = avl_swept(tip_z=0.0).replace("wing\n12 1.0 20 1.0\n",
                                        "wing\n12 1.0 20 1.0\nCOMPONENT\n1\n")
    return (text + f"SURFACE\ntail\n8 1.0 {n_span_tail} 1.0\nCOMPONENT\n1\nYDUPLICATE\n0.0\n"
            f"SECTION\n2.5 0.0 {z_tail} 0.5 0.0\nSECTION\n2.8 0.8 {z_tail} 0.35 0.0\n")


def run_avl(path, alpha_deg: float, mach: float, trailing_legs: bool = False):
    """AVL 3.40 (optvl's OVLSolver) run on the AVL file ``path`` at alpha [deg] and Mach: the
    solver, its forces and derivatives ready to read. ``trailing_legs``: AVL's ``T`` option
    (its LTRFORCE flag; off by default in AVL 3.40, on in 3.36), forces on the trailing legs'
    parts on the surface."""
    import optvl
    solver = optvl.OVLSolver(geo_file=str(path))
    solver.set_avl_fort_arr("PLOT_L", "LTRFORCE", trailing_legs)
    solver.set_variable("alpha", alpha_deg)
    solver.set_parameter("Mach", mach)
    solver.execute_run()
    return solver


def avl_level_trim_modes(path, speed: float, rho: float, g: float, control: str,
                         mach: float | None = None, trailing_legs: bool = False):
    """AVL 3.40 on the AVL file ``path`` with its .mass beside it: the C1 trim in level flight
    at ``speed`` [m/s], ``rho`` [kg/m^3], ``g`` [m/s^2] with ``control`` for Cm = 0 (the
    elevation angle set to the trimmed alpha, so that the flight path is level), then its
    eigenmode calculation: the solver, ready to read."""
    import optvl
    path = Path(path)
    avl = optvl.OVLSolver(geo_file=str(path), mass_file=str(path.with_suffix(".mass")))
    avl.set_avl_fort_arr("PLOT_L", "LTRFORCE", trailing_legs)
    if mach is not None:
        avl.set_parameter("Mach", mach)
    # the speed last: AVL's C1 setup keeps the CL and sets the speed again whenever the
    # density or g change (a mass file without them gives 1 and 1: 18 m/s became 51 m/s)
    for key, value in (("dens", rho), ("G", g), ("velocity", speed)):
        avl.set_trim_condition(key, value)
    # and alpha for the lift that speed needs
    mass = tl.load_aircraft(path).mass.mass
    area = tl.load_aircraft(path).reference.area
    avl.set_constraint("alpha", "CL", mass * g / (0.5 * rho * speed**2 * area))
    avl.set_constraint(control, "Cm", 0.0)
    avl.execute_run()
    avl.set_parameter("elevation", avl.get_variable("alpha"))
    avl.execute_run()
    assert abs(avl.get_parameter("velocity") / speed - 1.0) < 1e-3, "AVL trimmed another speed"
    avl.execute_eigen_mode_calc()
    return avl


# our stability-axis derivative names -> AVL's (its rates p' q' r': p b/2V, q c/2V, r b/2V)
AVL_DERIVATIVES = {"CL_alpha": "dCL/dalpha", "Cm_alpha": "dCm/dalpha", "CY_beta": "dCY/dbeta",
                   "Cl_beta": "dCl'/dbeta", "Cn_beta": "dCn'/dbeta", "CY_p": "dCY/dp'",
                   "Cl_p": "dCl'/dp'", "Cn_p": "dCn'/dp'", "CL_q": "dCL/dq'", "Cm_q": "dCm/dq'",
                   "CY_r": "dCY/dr'", "Cl_r": "dCl'/dr'", "Cn_r": "dCn'/dr'"}


def reflexed_airfoil(camber: float = 0.02, thickness: float = 0.10) -> str:
    """An AVL ``AIRFOIL`` block (upper surface from the trailing edge, then the lower): NACA
    00xx thickness ``thickness`` about the reflexed camber line z ~ x (1 - x) (0.7 - x) scaled
    to a maximum of ``camber`` chords (down behind 70 % chord, as flying-wing sections are)."""
    x = 0.5 * (1.0 - np.cos(np.linspace(0.0, math.pi, 41)))
    zc = x * (1.0 - x) * (0.7 - x)
    zc *= camber / zc.max()
    t = 5.0 * thickness * (0.2969 * np.sqrt(x) - 0.1260 * x - 0.3516 * x**2 + 0.2843 * x**3
                           - 0.1036 * x**4)
    points = [(a, b + c) for a, b, c in zip(x, zc, t)][::-1] + \
        [(a, b - c) for a, b, c in zip(x, zc, t)][1:]
    return "AIRFOIL\n" + "".join(f"{a:.6f} {b:.6f}\n" for a, b in points)


def avl_user_flying_wing(sspace: float, twist: float = -2.0, reflexed: bool = True,
                         winglet_sspace: float = -2.0, winglet_top_down: bool = False,
                         cranked: bool = False) -> str:
    """A model flying wing written as AVL users write it (issue 16): span 1.2 m, root chord
    0.34 m, tip chord 0.18 m at 0.25 m of sweep, ``twist`` [deg] at the tip, the reflexed section
    of :func:`reflexed_airfoil` (or flat plates), elevons to the tip (``elevator`` and
    ``aileron`` hinged at 75 % chord), 12 chordwise panels (cosine: a node on the hinge) and 16
    strips a side spaced by ``sspace``; a winglet (0.12 m high, chord 0.18 to 0.10 m) as a
    SURFACE of its own on each tip, flat, 5 strips spaced by ``winglet_sspace``, its sections
    from the root up or (``winglet_top_down``) from its tip down; ``cranked``: a crank at
    half span (0.12 m back, chord 0.26 m, half the twist) with the elevons over it. Every
    SURFACE in COMPONENT 1; moments about x = 0.165 m (a static margin of about 6 %)."""
    section = reflexed_airfoil() if reflexed else ""
    controls = ("CONTROL\nelevator 1.0 0.75 0.0 0.0 0.0 1.0\n"
                "CONTROL\naileron 1.0 0.75 0.0 0.0 0.0 -1.0\n")
    crank = (f"SECTION\n0.12 0.30 0.0 0.26 {0.5 * twist}\n{section}{controls}"
             if cranked else "")
    winglet = ["SECTION\n0.25 0.60 0.0 0.18 0.0\n", "SECTION\n0.33 0.60 0.12 0.10 0.0\n"]
    if winglet_top_down:
        winglet.reverse()
    return ("user flying wing\n0.0\n0 0 0.0\n0.30 0.26 1.20\n0.165 0.0 0.0\n"
            f"SURFACE\nwing\n12 1.0 16 {sspace}\nCOMPONENT\n1\nYDUPLICATE\n0.0\n"
            f"SECTION\n0.0 0.0 0.0 0.34 0.0\n{section}{controls}{crank}"
            f"SECTION\n0.25 0.60 0.0 0.18 {twist}\n{section}{controls}"
            f"SURFACE\nwinglet\n8 1.0 5 {winglet_sspace}\nCOMPONENT\n1\nYDUPLICATE\n0.0\n"
            + "".join(winglet))
