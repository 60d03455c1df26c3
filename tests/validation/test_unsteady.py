"""The unsteady vortex lattice (aero/vlm/unsteady.py), time marching and its frequency-domain
solve, against the exact 2-D results of Wagner and Theodorsen on a wing of aspect ratio 1000,
against each other, and against our steady lattice at the end of Katz & Plotkin's impulsive
starts."""

import dataclasses
import math
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import tailless as tl
from tailless.aero import kernels
from tailless.derivatives.compute import dynamic_derivatives
from tests.validation.wings import avl_flying_wing

SPEED = 10.0


def rectangle(aspect: float, n_chord: int, n_span: int, span_spacing=1.0) -> tl.Aircraft:
    """Flat rectangular wing, chord 1 m, equal chordwise panels, ``n_span`` strips a side
    (cosine spaced by default); moments about the quarter chord."""
    wing = tl.LiftingSurface(
        name="wing", mirrored=True, n_chord=n_chord, n_span=n_span, chord_spacing=0.0,
        span_spacing=span_spacing, sections=(tl.Section(leading_edge=(0, 0, 0), chord=1.0),
                                    tl.Section(leading_edge=(0, aspect / 2, 0), chord=1.0)))
    return tl.Aircraft(name=f"AR {aspect:g}", surfaces=(wing,),
                       reference=tl.Reference(area=aspect, chord=1.0, span=aspect,
                                              point=(0.25, 0.0, 0.0)))


@pytest.mark.parametrize("aspect", [4.0, 8.0])
def test_impulsive_start_ends_at_the_steady_lattice(aspect):
    # Katz & Plotkin, Low-Speed Aerodynamics (2nd ed.) sec. 13.12: rectangular wings, alpha
    # 5 deg, 4 x 13 panels, V dt / c = 1/16. After 20 chords of flight, with the wake along x
    # as the steady lattice lays its legs, the CL is the steady lattice's but for the starting
    # vortex 20 chords behind: measured 0.08 % (AR 4) and 0.22 % (AR 8) below
    wing = rectangle(aspect, 4, 13, span_spacing=0.0)
    fc = tl.FlightCondition(speed=SPEED, alpha=math.radians(5.0), altitude=0.0)
    run = tl.time_march(wing, tl.SteadyFlight(fc, wing.reference), fc, 320, wake="x")
    steady = tl.solve(wing, fc, "vlm")
    assert run["CL"][-1] == pytest.approx(steady.CL, rel=0.005)
    assert run["CL"][0] > 5 * steady.CL                  # the start's added-mass impulse
    assert run["CL"][16] < 0.92 * run["CL"][-1]           # a chord on, 0.91 and 0.84 of it
    assert run.circulation.shape == (320, 26) and run.settings["panels"] == 104


def test_wagner_impulsive_start():
    # Wagner's function phi(s) (Wagner 1925; R. T. Jones, NACA Report 681, 1940: 0.6006,
    # 0.6693, 0.7580, 0.8750, 0.9367 at s = Ut/b = 1, 2, 4, 10, 20), b the semichord; C_L(s) /
    # C_L(inf), C_L(inf) our steady lattice's. Measured, 24 panels a chord, V dt one panel:
    # +1.8, +0.9, +0.5, +0.3, +0.3 %
    wing = rectangle(1000.0, 24, 12)
    fc = tl.FlightCondition(speed=SPEED, alpha=math.radians(2.0), altitude=0.0)
    dt = 1.0 / (24 * SPEED)
    run = tl.time_march(wing, tl.SteadyFlight(fc, wing.reference), fc, 241, dt=dt, wake="x")
    s = 2.0 * SPEED * run.time / 1.0
    ratio = run["CL"] / tl.solve(wing, fc, "vlm").CL
    for s_at, phi in ((1, 0.6006), (2, 0.6693), (4, 0.7580), (10, 0.8750), (20, 0.9367)):
        assert np.interp(s_at, s, ratio) == pytest.approx(phi, rel=0.02), s_at


def oscillation(kind: str, k: float, n_chord: int, periods: int | None) -> tuple[complex, float]:
    """(C_L's first harmonic / (2 pi times the motion's angle), the two last periods' relative
    difference) of the AR-1000 wing in pitch about its quarter chord (1 deg) or plunge (0.01
    chord), V dt one chordwise panel: time marching over ``periods``, or (None) the
    frequency-domain solve (its change 0)."""
    wing = rectangle(1000.0, n_chord, 12)
    fc = tl.FlightCondition(speed=SPEED, alpha=0.0, altitude=0.0)
    amplitude = math.radians(1.0) if kind == "pitch" else 0.01
    motion = tl.Oscillation(fc, wing.reference, kind, amplitude, k)
    per_period = int(round(2 * math.pi / motion.omega * n_chord * SPEED))
    dt = 2 * math.pi / motion.omega / per_period
    if periods is None:
        c, change = tl.harmonic_response(wing, motion, fc, dt, wake="x")["CL"], 0.0
    else:
        run = tl.time_march(wing, motion, fc, periods * per_period, dt=dt, wake="x")
        c, change = tl.first_harmonic(run.time, run["CL"], motion.omega)
    # pitch: alpha = A sin(wt) = Re(-i A e^(iwt)); plunge: alpha = -hdot / V = Re(-A w/V e^(iwt))
    angle = -1j * amplitude if kind == "pitch" else -amplitude * motion.omega / SPEED
    return c / (2 * math.pi * angle), change


THEODORSEN = [("pitch", 0.1, 0.8476, -2.6), ("pitch", 0.5, 0.7292, 33.1),
              ("pitch", 1.0, 1.0168, 67.5), ("plunge", 0.2, 0.7330, -6.9),
              ("plunge", 0.5, 0.6061, 9.4)]


@pytest.mark.parametrize("kind, k, modulus, phase_deg", THEODORSEN)
def test_theodorsen_oscillations(kind, k, modulus, phase_deg):
    # Theodorsen (NACA Report 496, 1935): C_L / (2 pi theta_0) of pitch about the quarter chord
    # and of plunge (normalized by the effective angle -hdot/V), lift leading the motion by the
    # phase. The lattice converges at first order in its chordwise count (V dt one panel);
    # 12 and 16 panels a chord, extrapolated (H = (16 H16 - 12 H12) / 4), measured within
    # 0.42 % and 0.3 deg (k = 1: 1.0125 / 67.2 deg); the third period's first harmonic is
    # asserted within 0.5 % of the second's (the start has died away)
    (h12, _), (h16, change) = (oscillation(kind, k, n, 3) for n in (12, 16))
    h = (16 * h16 - 12 * h12) / 4
    assert abs(h) == pytest.approx(modulus, rel=0.01)
    assert math.degrees(np.angle(h)) == pytest.approx(phase_deg, abs=1.0)
    assert change < 0.005


@pytest.mark.parametrize("kind, k, modulus, phase_deg", THEODORSEN)
def test_theodorsen_by_the_frequency_domain_solve(kind, k, modulus, phase_deg):
    # the same, by one complex solve each (its wake six wavelengths long, tapered over the last,
    # its far lines lumped): 12 and 16 panels a chord extrapolated, measured within 0.23 % and
    # 0.14 deg (k = 0.5 pitch 0.7309 / 33.12 deg, k = 1 pitch 1.0178 / 67.36 deg); 0.25 s
    # against 5 to 50 s of time marching
    (h12, _), (h16, _) = (oscillation(kind, k, n, None) for n in (12, 16))
    h = (16 * h16 - 12 * h12) / 4
    assert abs(h) == pytest.approx(modulus, rel=0.01)
    assert math.degrees(np.angle(h)) == pytest.approx(phase_deg, abs=1.0)


@pytest.mark.parametrize("kind, k", [("pitch", 0.5), ("plunge", 0.3)])
def test_the_frequency_domain_solve_gives_time_marchings_harmonics(ice, kind, k):
    # the ICE 101 (368 vortices) at alpha 4 deg in small oscillations (0.5 deg, or 0.5 % of
    # its chord): the first harmonics of CL and Cm by one complex solve are those of four
    # periods of time marching (its last period) with the same wake spacing, measured within
    # 0.12 % and 0.035 deg (the time marching's dGamma/dt a second-order difference, the
    # frequency solve's exact)
    fc = tl.FlightCondition(speed=SPEED, alpha=math.radians(4.0), altitude=0.0)
    amplitude = math.radians(0.5) if kind == "pitch" else 0.005 * ice.reference.chord
    motion = tl.Oscillation(fc, ice.reference, kind, amplitude, k)
    per_period = int(round(2 * math.pi / motion.omega * 16 * SPEED / ice.reference.chord))
    dt = 2 * math.pi / motion.omega / per_period
    harmonic = tl.harmonic_response(ice, motion, fc, dt, panels=400)
    run = tl.time_march(ice, motion, fc, 4 * per_period, dt=dt, panels=400)
    for name in ("CL", "Cm"):
        marched, change = tl.first_harmonic(run.time, run[name], motion.omega)
        assert abs(harmonic[name] - marched) < 0.005 * abs(marched), name
        assert change < 0.005


def test_bad_input_is_refused_naming_the_field():
    wing = rectangle(4.0, 4, 4)
    fc = tl.FlightCondition(speed=SPEED, alpha=0.05, altitude=0.0)
    flight = tl.SteadyFlight(fc, wing.reference)
    for kwargs, field in ((dict(steps=0), "steps"), (dict(steps=2.5), "steps"),
                          (dict(steps=3, dt=-1.0), "dt"), (dict(steps=3, wake="curved"), "wake"),
                          (dict(steps=3, every=0), "every"), (dict(steps=3, core=0.1), "core"),
                          (dict(steps=3, wake="free", core=-1.0), "core"),
                          (dict(steps=3, wake="free", theta=1.5), "theta"),
                          (dict(steps=3, folder=__file__), "folder")):
        with pytest.raises(tl.InputError, match=field):
            tl.time_march(wing, flight, fc, **kwargs)
    with pytest.raises(tl.InputError, match="motion"):
        tl.time_march(wing, "pitch", fc, 3)
    for kwargs, field in ((dict(motion="pitch", steps=3), "motion"),
                          (dict(motion=flight, steps=0), "steps"),
                          (dict(motion=flight, steps=3, dt=0.0), "dt")):
        with pytest.raises(tl.InputError, match=field):
            tl.panel_time_march(wing, condition=fc, **kwargs)
    with pytest.raises(tl.InputError, match="kind"):
        tl.Oscillation(fc, wing.reference, "heave", 0.01, 0.5)
    with pytest.raises(tl.InputError, match="reduced_frequency"):
        tl.Oscillation(fc, wing.reference, "pitch", 0.01, 0.0)
    with pytest.raises(tl.InputError, match="amplitude"):     # its tips faster than the flight
        tl.time_march(wing, tl.Oscillation(fc, wing.reference, "roll", 1.0, 2.0), fc, 3)
    run = tl.time_march(wing, flight, fc, 4)
    with pytest.raises(tl.InputError, match="two periods"):
        tl.first_harmonic(run.time, run["CL"], 1.0)
    with pytest.raises(tl.InputError, match="motion"):
        tl.harmonic_response(wing, flight, fc)
    slow, fast = (tl.Oscillation(fc, wing.reference, "pitch", 0.01, k) for k in (0.1, 0.2))
    with pytest.raises(tl.InputError, match="one frequency"):
        tl.harmonic_responses(wing, [slow, fast], fc)
    with pytest.raises(tl.InputError, match="lumping"):
        tl.harmonic_responses(wing, [slow], fc, lumping=2.0)


def test_pitch_minus_plunge_gives_the_steady_pitch_damping_and_the_alphadot_terms(ice):
    # tl.derivatives(..., dynamic=k): the ICE 101 (368 vortices) at the paper's alpha 3.76 deg,
    # k = 0.1 by the frequency-domain solve. Pitch gives C_q + C_alphadot, plunge C_alphadot;
    # their difference is the steady lattice's C_q (issue 17: pitch minus plunge at low k gives
    # the steady Cm_q within 2 %): measured Cm_q -0.5360 against -0.5354, CZ_q
    # -1.8489 against -1.8519 (k = 0.05: -0.5363, -1.8534). Cm_alphadot -0.171, a quarter of the
    # pitch damping Cm_q + Cm_alphadot (-0.707), as the issue expects of this planform
    fc = tl.FlightCondition(mach=0.3, alpha=math.radians(3.76), altitude=0.0)
    steady = tl.derivatives(ice, fc, "vlm", panels=400, controls=())
    dynamic = tl.derivatives(ice, fc, "vlm", panels=400, controls=(), dynamic=0.1)
    notes = dynamic.notes["dynamic"]
    assert notes["k"] == 0.1
    assert notes["q"]["Cm"] == pytest.approx(steady.body["Cm_q"], rel=0.02)
    assert notes["q"]["CZ"] == pytest.approx(steady.body["CZ_q"], rel=0.02)
    assert notes["alpha"]["Cm"] == pytest.approx(steady.body["Cm_alpha"], abs=0.003)
    share = dynamic.body["Cm_alphadot"] / notes["q_plus_alphadot"]["Cm"]
    assert 0.2 < share < 0.3 and steady.body["Cm_alphadot"] == 0.0
    assert dynamic.body["Cm_q"] == steady.body["Cm_q"]          # the q slots stay the steady
    mass = ice.mass
    a_steady = tl.linearize(steady, mass, fc).longitudinal.A
    a_dynamic = tl.linearize(dynamic, mass, fc).longitudinal.A
    assert np.abs(a_dynamic - a_steady).max() > 0.01 * np.abs(a_steady).max()
    lattice = tl.get_fidelity("vlm")

    class SteadyOnly(type(lattice)):
        name = "steady only"
        capabilities = dataclasses.replace(lattice.capabilities, unsteady=False)
    with pytest.raises(tl.InputError, match="dynamic.*'vlm', 'panel' have"):
        tl.derivatives(ice, fc, SteadyOnly(), panels=300, controls=(), dynamic=0.1)
    with pytest.raises(tl.InputError, match="dynamic"):
        tl.derivatives(ice, fc, "vlm", panels=300, controls=(), dynamic=-1.0)


@pytest.fixture(scope="module")
def flying_wing(tmp_path_factory):
    """A user's tailless aircraft as an AVL file: swept, tapered, 5 deg of dihedral, elevons to
    the tip and a winglet there, a SURFACE of its own (tests/validation/wings.py)."""
    path = tmp_path_factory.mktemp("fw") / "flying_wing.avl"
    path.write_text(avl_flying_wing()[0])
    return tl.load_aircraft(path)


def test_the_five_oscillations_at_low_frequency_give_the_steady_lattice(flying_wing):
    # Forced oscillation's quasi-steady limit: at k = 0.005, with the wake along x as the
    # steady lattice lays its legs, pitch, roll and yaw less their alpha-dot and beta-dot
    # parts (from plunge and sideslip) give the steady rate derivatives, and plunge's and
    # sideslip's in-phase parts the steady alpha and beta derivatives (752 vortices, alpha
    # 4 deg): measured within 2.7e-4 (CZ_q -5.5215 / -5.5230), Cn_p -0.02619 / -0.02619, CY_r
    # 0.19732 / 0.19732. With the default wake along the freestream, Cn_p is 4 % off at k 0.02
    fc = tl.FlightCondition(speed=30.0, alpha=math.radians(4.0), altitude=0.0)
    steady = tl.derivatives(flying_wing, fc, "vlm", controls=()).body
    _, betadot, notes = dynamic_derivatives(
        lambda motions: tl.harmonic_responses(flying_wing, motions, fc, wake="x"),
        flying_wing, fc, 0.005)
    notes = notes["dynamic"]
    for variable, names in (("p", ("CY", "Cl", "Cn")), ("r", ("CY", "Cl", "Cn")),
                            ("q", ("CZ", "Cm")), ("beta", ("CY", "Cl", "Cn")),
                            ("alpha", ("CZ", "Cm"))):
        for name in names:
            assert notes[variable][name] == pytest.approx(steady[f"{name}_{variable}"],
                                                          rel=1e-3), (name, variable)
    assert abs(betadot["CY"]) > 1e-3          # the winglets' sidewash lags the sideslip


@pytest.mark.parametrize("kind", ["roll", "sideslip"])
def test_lateral_oscillations_by_the_frequency_domain_solve_and_by_time_marching(flying_wing,
                                                                                  kind):
    # the flying wing (312 vortices) at alpha 4 deg rolling 0.5 deg, or moving sideways 0.5 %
    # of its chord, at k = 0.3: the frequency solve's first harmonics of CY, Cl and Cn are those
    # of three periods of time marching, measured within 0.13 % and 0.02 deg (four periods;
    # yaw the same, within 0.02 %)
    fc = tl.FlightCondition(speed=SPEED, alpha=math.radians(4.0), altitude=0.0)
    chord = flying_wing.reference.chord
    amplitude = math.radians(0.5) if kind == "roll" else 0.005 * chord
    motion = tl.Oscillation(fc, flying_wing.reference, kind, amplitude, 0.3)
    per_period = int(round(2 * math.pi / motion.omega * 16 * SPEED / chord))
    dt = 2 * math.pi / motion.omega / per_period
    harmonic = tl.harmonic_response(flying_wing, motion, fc, dt, panels=300)
    run = tl.time_march(flying_wing, motion, fc, 3 * per_period, dt=dt, panels=300)
    for name in ("CY", "Cl", "Cn"):
        marched, change = tl.first_harmonic(run.time, run[name], motion.omega)
        assert abs(harmonic[name] - marched) < 0.005 * abs(marched), name
        assert change < 0.01


def test_the_far_wake_lumped_and_tapered(ice):
    # the frequency solve's wake: its far lines lumped (a group at most 0.1 of its distance
    # behind the trailing edge, an eighth of a wavelength) against every line summed, on the
    # ICE 101 (368 vortices) at k = 0.1 in pitch and roll: measured within 6.9e-6 of the
    # largest harmonic (1,190 vortices, five motions: 2.3e-5, 0.9 s against 16 s). The taper
    # over the wake's last wavelength makes its length matter little: 3 and 12 wavelengths
    # within 7e-7
    fc = tl.FlightCondition(mach=0.3, alpha=math.radians(3.76), altitude=0.0)
    motions = [tl.Oscillation(fc, ice.reference, kind, 1.0, 0.1) for kind in ("pitch", "roll")]
    lumped = tl.harmonic_responses(ice, motions, fc, panels=400)
    every = tl.harmonic_responses(ice, motions, fc, panels=400, lumping=0.0)
    short = tl.harmonic_responses(ice, motions, fc, panels=400, wavelengths=3)
    long = tl.harmonic_responses(ice, motions, fc, panels=400, wavelengths=12)
    for names, index in ((("CL", "Cm"), 0), (("Cl", "Cn"), 1)):
        scale = max(abs(every[index][n]) for n in names)
        for name in names:
            assert abs(lumped[index][name] - every[index][name]) < 1e-4 * scale, name
            assert abs(short[index][name] - long[index][name]) < 1e-5 * scale, name


def stopped_and_resumed(march, folder, steps: int, stop: int, *args, **kwargs) -> tuple:
    """(the whole run, the run stopped by Ctrl-C at step ``stop`` and then run again) of
    ``march(*args, steps, ...)`` with the run's ``folder``."""
    whole = march(*args, steps, **kwargs)

    def ctrl_c(done, total, label):
        if done == stop:
            raise KeyboardInterrupt
    with pytest.raises(KeyboardInterrupt):
        march(*args, steps, folder=folder, progress=ctrl_c, **kwargs)
    return whole, march(*args, steps, folder=folder, **kwargs)


def test_a_stopped_run_resumes_from_its_folder(ice, tmp_path):
    # a run given a folder keeps its state every `every` steps (and at its end): stopped by
    # Ctrl-C at step 70, it goes on from step 50 and ends bit for bit as the uninterrupted run;
    # a shorter run is read from the store; another motion or lattice is refused, never
    # continued. Its snapshots (body and wake rings, their circulation) form a ParaView series
    fc = tl.FlightCondition(speed=SPEED, alpha=math.radians(4.0), altitude=0.0)
    motion = tl.Oscillation(fc, ice.reference, "pitch", math.radians(0.5), 0.5)
    whole, again = stopped_and_resumed(tl.time_march, tmp_path, 130, 70, ice, motion, fc,
                                       panels=400)
    assert again.settings["resumed_at"] == 50 and whole.settings["resumed_at"] == 0
    assert np.array_equal(again["Cm"], whole["Cm"])
    assert np.array_equal(again.circulation, whole.circulation)
    short = tl.time_march(ice, motion, fc, 60, panels=400, folder=tmp_path)
    assert short.settings["resumed_at"] == 60 and np.array_equal(short["CL"], whole["CL"][:60])
    series = [(float(d.get("timestep")), d.get("file"))
              for d in ET.parse(tmp_path / "run.pvd").getroot().iter("DataSet")]
    assert [f for _, f in series] == [f"snapshot_{n:06d}.vtp" for n in (50, 100, 130)]
    assert series[-1][0] == pytest.approx(whole.time[-1])
    root = ET.parse(tmp_path / "snapshot_000130.vtp").getroot()
    arrays = {a.get("Name"): a for a in root.iter("DataArray")}
    circulation = np.array(arrays["circulation"].text.split(), dtype=float)
    strips, panels = whole.circulation.shape[1], whole.settings["panels"]
    assert len(circulation) == panels + 130 * strips
    # the ring behind the trailing edge has this step's circulation, the last the first's
    wake = circulation[panels:].reshape(130, strips)
    assert np.allclose(wake[0], whole.circulation[-1]) and np.allclose(wake[-1],
                                                                     whole.circulation[0])
    other = tl.Oscillation(fc, ice.reference, "pitch", math.radians(0.6), 0.5)
    with pytest.raises(tl.InputError, match="motion"):
        tl.time_march(ice, other, fc, 130, panels=400, folder=tmp_path)
    with pytest.raises(tl.InputError, match="folder"):
        tl.time_march(ice, motion, fc, 130, panels=300, folder=tmp_path)


def test_the_free_wake_moved_by_the_mean_wind_is_the_prescribed_wake(monkeypatch):
    # the free wake's rings, with their nodes moved by the mean wind alone, lie where the
    # prescribed wake's lines lie: by direct sums the run is the prescribed one's (measured
    # 1.2e-14 apart), which checks the rings' segments, strengths and signs against the
    # horseshoe form; by the treecode (its default opening ratios) within 0.19 % of the CL
    from tailless.aero.motion import freestream_geometry
    from tailless.aero.vlm.free_wake import FreeWake
    wing = rectangle(4.0, 4, 13, span_spacing=0.0)
    fc = tl.FlightCondition(speed=SPEED, alpha=math.radians(5.0), altitude=0.0)
    flight = tl.SteadyFlight(fc, wing.reference)
    prescribed = tl.time_march(wing, flight, fc, 60)
    monkeypatch.setattr(FreeWake, "velocity", lambda self, nodes, *rest: (
        np.broadcast_to(freestream_geometry(fc), nodes.shape), np.zeros_like(nodes)))
    rigid = tl.time_march(wing, flight, fc, 60, wake="free", theta=None)
    assert np.abs(rigid["CL"] - prescribed["CL"]).max() < 1e-12 * abs(prescribed["CL"][-1])
    tree = tl.time_march(wing, flight, fc, 60, wake="free")
    assert np.abs(tree["CL"] - prescribed["CL"]).max() < 3e-3 * abs(prescribed["CL"][-1])


def test_the_free_wake_of_an_impulsive_start(tmp_path):
    # Katz & Plotkin's AR-4 wing (4 x 13 panels, alpha 5 deg, V dt = c / 16) started with a
    # free wake: after 10 chords its CL is the prescribed wake's (measured 0.9975 and 0.9980 of
    # the steady lattice's: free and rigid wakes give nearly the same lift, as K&P find), and
    # its sheet behind the wing's middle, 2.5 to 6 chords back, is turned down from the
    # freestream by 2.54 deg, 0.88 of the far-wake downwash 2 CL / (pi A) of lifting-line
    # theory; the tips' nodes roll up above the sheet; the largest induced velocity at a node
    # 0.20 U (at the starting vortex). The treecode's sums against direct ones: CL within
    # 2.7e-4 of its final value at every step (3.4 s against 12.7 s)
    wing = rectangle(4.0, 4, 13, span_spacing=0.0)
    fc = tl.FlightCondition(speed=SPEED, alpha=math.radians(5.0), altitude=0.0)
    flight = tl.SteadyFlight(fc, wing.reference)
    free = tl.time_march(wing, flight, fc, 160, wake="free", folder=tmp_path, every=160)
    prescribed = tl.time_march(wing, flight, fc, 160)
    assert free["CL"][-1] == pytest.approx(prescribed["CL"][-1], rel=0.003)
    direct = tl.time_march(wing, flight, fc, 160, wake="free", theta=None)
    assert np.abs(free["CL"] - direct["CL"]).max() < 1e-3 * direct["CL"][-1]
    with np.load(tmp_path / "state.npz") as state:
        lines = state["wake_0"]                                   # (lines, nodes, 3)
    mid = lines.shape[1] // 2
    slope = np.polyfit(lines[40:100, mid, 0], lines[40:100, mid, 2], 1)[0]
    downwash = 5.0 - math.degrees(math.atan(slope))
    lifting_line = math.degrees(2 * free["CL"][-1] / (math.pi * 4.0))
    assert 0.75 < downwash / lifting_line < 1.0
    assert lines[100, 0, 2] > lines[100, mid, 2] + 0.05     # the tip vortex, 0.05 chord up
    assert free.wake_speed.max() < 0.3 * SPEED and prescribed.wake_speed.max() == 0.0


def test_a_free_wake_at_high_alpha_does_not_blow_up():
    # a delta wing of aspect ratio 1 (4 x 4 panels a side) at alpha 20 deg, 500 steps (31
    # chords) of free wake: every coefficient finite and the largest velocity induced at a
    # wake node below 10 U (measured 1.36 U by direct sums); 10 s by the treecode (36 s direct)
    delta = tl.Aircraft(name="delta A1", reference=tl.Reference(area=1.0, chord=4 / 3, span=1.0,
                                                                point=(1.0, 0, 0)),
                        surfaces=(tl.LiftingSurface(
                            name="wing", mirrored=True, n_chord=4, n_span=4, chord_spacing=0.0,
                            span_spacing=0.0,
                            sections=(tl.Section(leading_edge=(0, 0, 0), chord=2.0),
                                      tl.Section(leading_edge=(2.0, 0.5, 0), chord=0.0))),))
    fc = tl.FlightCondition(speed=SPEED, alpha=math.radians(20.0), altitude=0.0)
    run = tl.time_march(delta, tl.SteadyFlight(fc, delta.reference), fc, 500, wake="free")
    assert all(np.isfinite(run[k]).all() for k in ("CL", "Cm", "Cl"))
    assert run.wake_speed.max() < 10 * SPEED


def test_a_free_wake_in_a_small_oscillation_gives_the_prescribed_wakes_harmonics(ice):
    # at small amplitude the free wake barely leaves the prescribed one's place: the ICE 101
    # (228 vortices) pitching 0.5 deg at k = 0.5, alpha 4 deg, over two periods: the first
    # harmonics of CL and Cm with the free wake (the treecode's sums) within 0.02 % and 0.03 %
    # of the prescribed wake's, 0.005 and 0.013 deg (three periods)
    fc = tl.FlightCondition(speed=SPEED, alpha=math.radians(4.0), altitude=0.0)
    motion = tl.Oscillation(fc, ice.reference, "pitch", math.radians(0.5), 0.5)
    per_period = int(round(2 * math.pi / motion.omega * 16 * SPEED / ice.reference.chord))
    dt = 2 * math.pi / motion.omega / per_period
    runs = [tl.time_march(ice, motion, fc, 2 * per_period, dt=dt, panels=200, wake=wake)
            for wake in ("freestream", "free")]
    for name in ("CL", "Cm"):
        prescribed, free = (tl.first_harmonic(r.time, r[name], motion.omega)[0] for r in runs)
        assert abs(free - prescribed) < 0.002 * abs(prescribed), name


def thin_rectangle(n_chord: int) -> tl.Aircraft:
    """The AR-1000 wing of the Theodorsen tests with a NACA 0002 section, for the panel
    method (``n_chord`` panels a side of the chord, cosine spaced)."""
    section = tl.Airfoil.naca4("0002")
    wing = tl.LiftingSurface(
        name="wing", mirrored=True, n_chord=n_chord, n_span=12, span_spacing=1.0,
        sections=(tl.Section(leading_edge=(0, 0, 0), chord=1.0, airfoil=section),
                  tl.Section(leading_edge=(0, 500.0, 0), chord=1.0, airfoil=section)))
    return tl.Aircraft(name="AR 1000, 2 %", surfaces=(wing,),
                       reference=tl.Reference(area=1000.0, chord=1.0, span=1000.0,
                                              point=(0.25, 0.0, 0.0)))


def test_theodorsen_by_the_panel_methods_frequency_domain_solve():
    # Theodorsen (as above) by the panel method's frequency-domain solve on a 2 % thick
    # section, C_L's first harmonic over 2 pi times the motion's angle divided by the same
    # mesh's steady lift slope over 2 pi (the section's thickness lifts both: 1.0062 and 1.0075
    # at 24 and 48 panels a side): both converge at first order in the chordwise count, so 24
    # and 48 are extrapolated (2 H48 - H24); measured within 0.78 % and 0.17 deg (k = 1 pitch
    # +0.78 %, +0.01 deg; 24 panels alone up to 6.7 % and 2.4 deg). 8 s
    panel = tl.get_fidelity("panel")
    fc = tl.FlightCondition(speed=SPEED, alpha=0.0, altitude=0.0)
    found = {}
    for n_chord in (24, 48):
        wing = thin_rectangle(n_chord)
        options = panel.setup(wing, None, wake="x")
        slope = tl.solve(wing, fc.replace(alpha=math.radians(1.0)), "panel", wake="x",
                         n_chord=options.n_chord, n_span=options.n_span).CL / (
            2 * math.pi * math.radians(1.0))
        for kind, k, _, _ in THEODORSEN:
            motion = tl.Oscillation(fc, wing.reference, kind, 1.0, k)
            c = panel.harmonic_responses(wing, [motion], fc, options)[0]["CL"]
            angle = -1j if kind == "pitch" else -motion.omega / SPEED
            found[(n_chord, kind, k)] = c / (2 * math.pi * angle * slope)
    for kind, k, modulus, phase_deg in THEODORSEN:
        h = 2 * found[(48, kind, k)] - found[(24, kind, k)]
        assert abs(h) == pytest.approx(modulus, rel=0.01), (kind, k)
        assert math.degrees(np.angle(h)) == pytest.approx(phase_deg, abs=1.0), (kind, k)


def test_the_panel_methods_five_oscillations_at_low_frequency_give_its_steady_derivatives(ice):
    # the panel method's frequency-domain solve (ICE 101, 800 panels, alpha 3.76 deg, M 0.3)
    # at k = 0.005: pitch, roll and yaw less their alpha-dot and beta-dot parts give the
    # steady solver's exact rate derivatives, plunge and sideslip its alpha and beta ones,
    # measured within 9e-4 (Cm_q -0.45777 / -0.45817; the small Cm_alpha -0.01026 / -0.01073)
    fc = tl.FlightCondition(mach=0.3, alpha=math.radians(3.76), altitude=0.0)
    steady = tl.derivatives(ice, fc, "panel", panels=800, controls=()).body
    notes = tl.derivatives(ice, fc, "panel", panels=800, controls=(),
                           dynamic=0.005).notes["dynamic"]
    for variable, names in (("p", ("CY", "Cl", "Cn")), ("r", ("CY", "Cl", "Cn")),
                            ("q", ("CZ", "Cm")), ("beta", ("CY", "Cl", "Cn")),
                            ("alpha", ("CZ", "Cm"))):
        for name in names:
            assert notes[variable][name] == pytest.approx(steady[f"{name}_{variable}"],
                                                          rel=2e-3, abs=1e-3), (name, variable)


def test_the_panel_methods_impulsive_start_ends_at_its_steady_solve(ice):
    # the panel method marched from rest (ICE 101, 800 panels, alpha 4 deg, V dt = c / 16):
    # the start's added-mass impulse, then after 10 chords the steady solver's CL but for the
    # starting vortex 10 chords behind (measured 0.13157 against 0.13166)
    fc = tl.FlightCondition(speed=SPEED, alpha=math.radians(4.0), altitude=0.0)
    run = tl.panel_time_march(ice, tl.SteadyFlight(fc, ice.reference), fc, 160, panels=800)
    steady = tl.solve(ice, fc, "panel", panels=800)
    assert run["CL"][-1] == pytest.approx(steady.CL, rel=0.002)
    assert run["CL"][0] > 5 * steady.CL and run["CL"][16] < run["CL"][-1]
    assert run.circulation.shape == (160, run.settings["wake_panels"])


def test_the_panel_methods_time_marching_converges_to_its_frequency_solve(ice):
    # the ICE 101 (400 panels) pitching 0.5 deg at k = 0.5, alpha 4 deg: the first harmonics of
    # CL and Cm over the third period of time marching approach the frequency-domain solve's as
    # the step shrinks, measured (800 panels) 1.0 / 0.40 / 0.14 % for CL and 2.5 / 1.0 / 0.36 %
    # for Cm at 16, 32 and 64 steps a chord; the frequency solve 0.26 s against 5.4 s at 32
    fc = tl.FlightCondition(speed=SPEED, alpha=math.radians(4.0), altitude=0.0)
    motion = tl.Oscillation(fc, ice.reference, "pitch", math.radians(0.5), 0.5)
    panel = tl.get_fidelity("panel")
    harmonic = panel.harmonic_responses(ice, [motion], fc, panel.setup(ice, None,
                                                                        panels=400))[0]
    per_period = int(round(2 * math.pi / motion.omega * 64 * SPEED / ice.reference.chord))
    dt = 2 * math.pi / motion.omega / per_period
    run = tl.panel_time_march(ice, motion, fc, 3 * per_period, dt=dt, panels=400)
    for name in ("CL", "Cm"):
        marched, change = tl.first_harmonic(run.time, run[name], motion.omega)
        assert abs(harmonic[name] - marched) < 0.005 * abs(marched), name
        assert abs(math.degrees(np.angle(harmonic[name] / marched))) < 0.2, name
        assert change < 0.005


def test_a_stopped_panel_run_resumes_from_its_folder(ice, tmp_path):
    # the panel method's run keeps its state and snapshots as the lattice's: stopped at step
    # 70, it goes on from step 50 and ends bit for bit as the uninterrupted run; its snapshot
    # holds the surface (Cp, doublet) and the wake's rows 0 .. n - 1, row 0 with this step's
    # jump
    fc = tl.FlightCondition(speed=SPEED, alpha=math.radians(4.0), altitude=0.0)
    motion = tl.Oscillation(fc, ice.reference, "pitch", math.radians(0.5), 0.5)
    whole, again = stopped_and_resumed(tl.panel_time_march, tmp_path, 120, 70, ice, motion, fc,
                                       panels=400)
    assert again.settings["resumed_at"] == 50 and np.array_equal(again["Cm"], whole["Cm"])
    root = ET.parse(tmp_path / "snapshot_000120.vtp").getroot()
    arrays = {a.get("Name"): a for a in root.iter("DataArray")}
    doublet = np.array(arrays["doublet"].text.split(), dtype=float)
    panels, rows = whole.settings["panels"], whole.circulation.shape[1]
    assert len(doublet) == panels + 120 * rows
    assert np.allclose(doublet[panels:panels + rows], whole.circulation[-1])
    with pytest.raises(tl.InputError, match="folder"):
        tl.panel_time_march(ice, motion, fc, 120, panels=800, folder=tmp_path)


def thick_rectangle(aspect: float) -> tl.Aircraft:
    """:func:`rectangle` (4 x 13 panels' layout) with a NACA 0012 section, for the panel
    method."""
    wing = rectangle(aspect, 4, 13, span_spacing=0.0)
    section = tl.Airfoil.naca4("0012")
    return wing.replace(surfaces=tuple(
        s.replace(sections=tuple(sec.replace(airfoil=section) for sec in s.sections))
        for s in wing.surfaces))


def test_the_panel_free_wake_moved_by_the_mean_wind_is_the_prescribed_wake(monkeypatch):
    # the panel method's free wake (aero/panel/free_wake.py), its nodes moved by the mean wind
    # and every row summed alone: the rows lie where the prescribed rows lie and the run is the
    # prescribed one's (measured 1.6e-15 apart), which checks the rows' bookkeeping; with its
    # far rows lumped (LUMPING 0.1) within 2.8e-4 of the CL at every step
    from tailless.aero.motion import freestream_geometry
    from tailless.aero.panel import free_wake
    wing = thick_rectangle(4.0)
    fc = tl.FlightCondition(speed=SPEED, alpha=math.radians(5.0), altitude=0.0)
    flight = tl.SteadyFlight(fc, wing.reference)
    prescribed = tl.panel_time_march(wing, flight, fc, 50, panels=600)
    monkeypatch.setattr(free_wake.PanelFreeWake, "velocity", lambda self, points, *rest: (
        np.broadcast_to(freestream_geometry(fc), points.shape), np.zeros_like(points)))
    lumped = tl.panel_time_march(wing, flight, fc, 50, panels=600, wake="free")
    monkeypatch.setattr(free_wake, "LUMPING", 0.0)
    rigid = tl.panel_time_march(wing, flight, fc, 50, panels=600, wake="free")
    assert np.abs(rigid["CL"] - prescribed["CL"]).max() < 1e-12 * prescribed["CL"][-1]
    assert np.abs(lumped["CL"] - prescribed["CL"]).max() < 1e-3 * prescribed["CL"][-1]
    assert rigid.settings["wake"] == "free" and prescribed.settings["wake"] == "prescribed"


def test_the_panel_free_wakes_velocity_is_the_gradient_of_its_potential(monkeypatch):
    # at M 0.5 (Goethert's stretch), after 12 steps of an impulsive start: the velocity the free
    # wake moves its nodes with, at points 0.6 to 1.5 chords from the wing, is the gradient of
    # the physical perturbation potential phi = phi' / beta of the body's doublets and sources
    # and the wake's doublets (panel_influence, central differences): the doublet panels as
    # vortex rings of circulation minus their strength, the sources as points (their error
    # there: (panel size / distance)^2 of a small part); measured 1.2e-3 of the largest
    from tailless.aero.panel import free_wake
    from tailless.aero.potential.compressibility import stretch
    wing = thick_rectangle(4.0)
    fc = tl.FlightCondition(mach=0.5, alpha=math.radians(5.0), altitude=0.0)
    seen = {}
    convect = free_wake.PanelFreeWake.convect

    def keep(self, mu, sigma, jumps, n, wind):
        if n == 12:
            seen.update(wake=self, mu=mu.copy(), sigma=sigma.copy(), jumps=jumps.copy())
        return convect(self, mu, sigma, jumps, n, wind)
    monkeypatch.setattr(free_wake.PanelFreeWake, "convect", keep)
    monkeypatch.setattr(free_wake, "SOURCE_REACH", 1e9)
    tl.panel_time_march(wing, tl.SteadyFlight(fc, wing.reference), fc, 12, panels=600,
                        wake="free", theta=None, core=1e-9)
    wake, b = seen["wake"], seen["wake"].body.beta
    rng = np.random.default_rng(2)
    points = rng.uniform([-0.5, -2.5, 0.6], [2.5, 2.5, 1.5], size=(12, 3))
    points[::2, 2] *= -1.0
    _, induced = wake.velocity(points, seen["mu"], seen["sigma"], seen["jumps"], 12,
                               lambda p: np.zeros_like(p))
    body = wake.body
    rows = stretch(wake.rows.wake.corners(slice(0, 12)), b)
    jumps = seen["jumps"][12 - np.arange(12)].ravel()

    def potential(p):
        at = stretch(p, b)
        dub, src = kernels.panel_influence(at, body.corners_s, body.mesh.is_triangle)
        shed, _ = kernels.panel_influence(at, rows, np.zeros(len(rows), dtype=bool))
        return (dub @ seen["mu"] + src @ seen["sigma"] + shed @ jumps) / b
    h = 1e-5
    gradient = np.stack([(potential(points + h * e) - potential(points - h * e)) / (2 * h)
                         for e in np.eye(3)], axis=1)
    assert np.abs(induced - gradient).max() < 2.5e-3 * np.abs(gradient).max()


def test_the_panel_free_wake_of_an_impulsive_start(tmp_path):
    # Katz & Plotkin's AR-4 start (alpha 5 deg, V dt = c / 16) by the panel method, NACA 0012,
    # 626 panels, free wake: after 10 chords its CL is the prescribed wake's (measured 0.20 %
    # below, as the lattice's free wake 0.05 %), the largest velocity induced at a node 0.19 U
    # (the lattice's 0.20 U); the tips' nodes stay above the sheet's middle, which the downwash
    # lowers; a run stopped at step 70 goes on from its folder's step 50 and ends as the
    # uninterrupted run
    wing = thick_rectangle(4.0)
    fc = tl.FlightCondition(speed=SPEED, alpha=math.radians(5.0), altitude=0.0)
    flight = tl.SteadyFlight(fc, wing.reference)
    prescribed = tl.panel_time_march(wing, flight, fc, 160, panels=600)
    whole, again = stopped_and_resumed(tl.panel_time_march, tmp_path, 160, 70, wing, flight,
                                       fc, panels=600, wake="free")
    assert whole["CL"][-1] == pytest.approx(prescribed["CL"][-1], rel=0.005)
    assert again.settings["resumed_at"] == 50 and np.array_equal(again["CL"], whole["CL"])
    assert 0.05 * SPEED < whole.wake_speed.max() < 0.3 * SPEED
    with np.load(tmp_path / "state.npz") as state:
        nodes = state["wake_nodes"]                      # (steps + 2, K, 3)
    row = nodes[100]
    tip, middle = np.argmax(np.abs(row[:, 1])), np.argmin(np.abs(row[:, 1]))
    assert row[tip, 2] > row[middle, 2] + 0.1      # measured 0.27 chord, 6 chords back


def test_the_panel_free_wake_refuses_bad_settings(ice):
    fc = tl.FlightCondition(speed=SPEED, alpha=0.0, altitude=0.0)
    flight = tl.SteadyFlight(fc, ice.reference)
    with pytest.raises(tl.InputError, match="wake"):
        tl.panel_time_march(ice, flight, fc, 5, panels=300, wake="rigid")
    with pytest.raises(tl.InputError, match="core"):
        tl.panel_time_march(ice, flight, fc, 5, panels=300, core=0.01)
    with pytest.raises(tl.InputError, match="theta"):
        tl.panel_time_march(ice, flight, fc, 5, panels=300, wake="free", theta=1.5)
