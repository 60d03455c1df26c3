"""Benchmark: the unsteady vortex lattice (aero/vlm/unsteady.py) and panel method
(aero/panel/unsteady.py).

1. Time marching, seconds per step: the ICE 101 in harmonic pitch (1 deg, k = 0.1, M 0.3) at
   two lattice sizes, and the AR-1000 wing of Wagner's test (24 x 24 vortices).
2. The longitudinal dynamic derivatives of the ICE 101 (M 0.3, alpha 3.76 deg, k = 0.3) at
   about 1,000 vortices (panels=1200: 1,190) from pitch and plunge: by the frequency-domain
   solve (both motions on one factorization) and by three periods of time marching each (the
   last period's first harmonic), side by side, with their ratio of times and the values'
   largest difference (issue 17, point 6: <= 1 s, >= 20x faster, within 1 %).
3. All five oscillations (pitch, roll, yaw, plunge, sideslip) by the frequency solve, and the
   whole ``tl.derivatives(..., dynamic=0.3)`` set (static, rotary, Mach and 8 controls too).
4. The panel method's frequency solve of pitch and plunge (its longitudinal dynamic
   derivatives) on the ICE 101 at about 3,000 and 5,000 panels (issue 17, point 6: <= 10 s at
   5,000 panels), and beside its time marching at three steps.
5. The free wake: the ICE 101 pitching (as 1.) for 200 steps at 368 vortices, its sums direct
   and by the treecode (their CL and Cm apart), and at 4,914 vortices by the treecode (issue
   17, point 6: 200 steps at about 5,000 elements with the free wake in <= 120 s).
6. The panel method's free wake: the ICE 101 as 5. at about 5,000 panels, its prescribed and
   free wakes (the same point 6 target), and an AR-4 start by the treecode and direct sums.

Issue 17's anchors (their measurements on this machine; none of those codes is installed here
to run beside ours): VortexJE about 10 s a step at 5,000 panels with its free wake, DUST 1.7 s
a step at 1,200 thick panels, Ptera Software 9.6 s a step at 2,000 thin panels. Run:
``python benchmarks/unsteady.py``.
"""

from __future__ import annotations

import math
import time

import numpy as np

import tailless as tl

K = 0.3
PANELS = 1200


def ice101_pitch(panels: int, steps: int):
    ac = tl.ice101()
    fc = tl.FlightCondition(mach=0.3, alpha=math.radians(3.76), altitude=0.0)
    motion = tl.Oscillation(fc, ac.reference, "pitch", math.radians(1.0), 0.1)
    t0 = time.perf_counter()
    run = tl.time_march(ac, motion, fc, steps, panels=panels)
    return time.perf_counter() - t0, run


def per_step():
    print("case                                vortices  steps  time s  s/step")
    for panels, steps in ((400, 200), (PANELS, 200)):
        seconds, run = ice101_pitch(panels, steps)
        print(f"ICE 101 pitch k 0.1 (dt c/16V)      {run.settings['panels']:8d} {steps:6d} "
              f"{seconds:7.2f} {seconds / steps:7.4f}")
    wing = tl.Aircraft(name="AR 1000", reference=tl.Reference(area=1000.0, chord=1.0,
                                                                span=1000.0, point=(0.25, 0, 0)),
                       surfaces=(tl.LiftingSurface(
                           name="wing", mirrored=True, n_chord=24, n_span=12, chord_spacing=0.0,
                           span_spacing=1.0,
                           sections=(tl.Section(leading_edge=(0, 0, 0), chord=1.0),
                                     tl.Section(leading_edge=(0, 500, 0), chord=1.0))),))
    fc = tl.FlightCondition(speed=10.0, alpha=math.radians(2.0), altitude=0.0)
    t0 = time.perf_counter()
    run = tl.time_march(wing, tl.SteadyFlight(fc, wing.reference), fc, 241, dt=1 / 240, wake="x")
    seconds = time.perf_counter() - t0
    print(f"AR 1000 impulsive start (Wagner)    {run.settings['panels']:8d} {241:6d} "
          f"{seconds:7.2f} {seconds / 241:7.4f}")


def longitudinal(harmonics: dict, k: float) -> dict:
    """Cm and CZ's alpha-dot terms and damping sums from the first harmonics of a 1-rad pitch
    and a plunge of V / omega (as tailless.derivatives.compute.dynamic_derivatives)."""
    pitch, plunge = harmonics["pitch"], harmonics["plunge"]
    out = {}
    for c in ("Cm", "CZ"):
        out[f"{c}_alphadot"] = -plunge[c].imag / k
        out[f"{c}_q+alphadot"] = pitch[c].real / k
        out[f"{c}_alpha"] = -pitch[c].imag
    return out


def frequency_against_time_marching():
    ac = tl.ice101()
    fc = tl.FlightCondition(mach=0.3, alpha=math.radians(3.76), altitude=0.0)
    unit = tl.Oscillation(fc, ac.reference, "pitch", 1.0, K)
    per = int(round(2 * math.pi / unit.omega / (ac.reference.chord / (16 * fc.V))))
    dt = 2 * math.pi / unit.omega / per
    small = math.radians(0.5)                    # time marching's amplitude, scaled to 1 rad
    sizes = {"pitch": 1.0, "plunge": fc.V / unit.omega}
    t0 = time.perf_counter()
    motions = [tl.Oscillation(fc, ac.reference, kind, size, K) for kind, size in sizes.items()]
    found = tl.harmonic_responses(ac, motions, fc, dt, panels=PANELS)
    frequency_s = time.perf_counter() - t0
    frequency = longitudinal(dict(zip(sizes, found)), K)
    marched_h, march_s, vortices = {}, 0.0, 0
    for kind, size in sizes.items():
        motion = tl.Oscillation(fc, ac.reference, kind, small * size, K)
        t0 = time.perf_counter()
        run = tl.time_march(ac, motion, fc, 3 * per, dt=dt, panels=PANELS)
        march_s += time.perf_counter() - t0
        vortices = run.settings["panels"]
        marched_h[kind] = {c: tl.first_harmonic(run.time, run[c], motion.omega)[0] / small
                           for c in ("Cm", "CZ")}
    marched = longitudinal(marched_h, K)
    print(f"\nICE 101 longitudinal dynamic derivatives, k {K}, M 0.3, alpha 3.76 deg, "
          f"{vortices} vortices")
    print("derivative          frequency solve  time marching  difference")
    worst = 0.0
    for name in frequency:
        gap = abs(frequency[name] - marched[name]) / abs(marched[name])
        worst = max(worst, gap)
        print(f"{name:18s} {frequency[name]:15.5f} {marched[name]:14.5f} {100 * gap:9.3f} %")
    ratio = march_s / frequency_s
    print(f"time s             {frequency_s:15.2f} {march_s:14.2f}   ratio {ratio:.0f}x  "
          f"(pitch + plunge; time marching 3 periods of {per} steps each)")
    print(f"largest difference {100 * worst:.3f} %")


def whole_sets():
    ac = tl.ice101()
    fc = tl.FlightCondition(mach=0.3, alpha=math.radians(3.76), altitude=0.0)
    motions = [tl.Oscillation(fc, ac.reference, kind, 1.0, K) for kind in tl.Oscillation.KINDS]
    t0 = time.perf_counter()
    tl.harmonic_responses(ac, motions, fc, panels=PANELS)
    five = time.perf_counter() - t0
    t0 = time.perf_counter()
    tl.derivatives(ac, fc, "vlm", panels=PANELS)
    steady = time.perf_counter() - t0
    t0 = time.perf_counter()
    der = tl.derivatives(ac, fc, "vlm", panels=PANELS, dynamic=K)
    dynamic = time.perf_counter() - t0
    print(f"\nfive oscillations by the frequency solve ({der.notes['panels']} vortices)  "
          f"{five:6.2f} s")
    print(f"tl.derivatives, steady set (8 controls)             {steady:6.2f} s")
    print(f"tl.derivatives, with dynamic=k (alpha-dot, beta-dot)  {dynamic:6.2f} s")


def free_wake():
    ac = tl.ice101()
    fc = tl.FlightCondition(mach=0.3, alpha=math.radians(3.76), altitude=0.0)
    motion = tl.Oscillation(fc, ac.reference, "pitch", math.radians(1.0), 0.1)
    print("\nICE 101 pitch k 0.1, free wake, 200 steps   vortices  time s  CL[-1]     Cm[-1]")
    runs = {}
    for label, panels, theta in (("direct sums", 400, None), ("treecode", 400, 0.25),
                                 ("treecode", 5000, 0.25)):
        t0 = time.perf_counter()
        run = tl.time_march(ac, motion, fc, 200, panels=panels, wake="free", theta=theta)
        seconds = time.perf_counter() - t0
        runs[(panels, theta)] = run
        print(f"  {label:12s}                          {run.settings['panels']:8d} "
              f"{seconds:7.1f}  {run['CL'][-1]:.5f}  {run['Cm'][-1]:+.6f}")
    direct, tree = runs[(400, None)], runs[(400, 0.25)]
    cl = np.abs(tree["CL"] - direct["CL"]).max() / abs(direct["CL"][-1])
    cm = np.abs(tree["Cm"] - direct["Cm"]).max() / np.abs(direct["Cm"]).max()
    print(f"  treecode against direct sums (368): CL {cl:.2e}, Cm {cm:.2e} (largest over the "
          "run, of the final CL and of the largest Cm)")


def panel_frequency():
    """The panel method's frequency solve (aero/panel/harmonic.py): pitch and plunge of the
    ICE 101 at k 0.1 on its steady solver (assembly and LU included), at two mesh sizes."""
    ac = tl.ice101()
    fc = tl.FlightCondition(mach=0.3, alpha=math.radians(3.76), altitude=0.0)
    panel = tl.get_fidelity("panel")
    print("\nICE 101 panel method, pitch + plunge at k 0.1    panels  time s  Cm_alphadot")
    for panels in (3000, 5000):
        options = panel.setup(ac, None, panels=panels)
        unit = tl.Oscillation(fc, ac.reference, "pitch", 1.0, 0.1)
        motions = [unit, tl.Oscillation(fc, ac.reference, "plunge", fc.V / unit.omega, 0.1)]
        t0 = time.perf_counter()
        _, plunge = panel.harmonic_responses(ac, motions, fc, options)
        seconds = time.perf_counter() - t0
        count = panel.build_solver(ac, fc, options).n_panels
        print(f"  frequency domain, one solver and its LU          {count:6d} {seconds:7.2f}"
              f"  {-plunge['Cm'].imag / 0.1:+.4f}")
    print("\nICE 101 panel method (800 panels), pitch 0.5 deg at k 0.5, alpha 4 deg: Cm's first "
          "harmonic")
    fc = tl.FlightCondition(speed=10.0, alpha=math.radians(4.0), altitude=0.0)
    motion = tl.Oscillation(fc, ac.reference, "pitch", math.radians(0.5), 0.5)
    t0 = time.perf_counter()
    harmonic = panel.harmonic_responses(ac, [motion], fc, panel.setup(ac, None, panels=800))[0]
    seconds = time.perf_counter() - t0
    print(f"  frequency domain                         {seconds:7.2f} s  {harmonic['Cm']:.6f}")
    for per_chord in (16, 32, 64):
        per = int(round(2 * math.pi / motion.omega * per_chord * fc.V / ac.reference.chord))
        t0 = time.perf_counter()
        run = tl.panel_time_march(ac, motion, fc, 3 * per, dt=2 * math.pi / motion.omega / per,
                                  panels=800)
        marched = tl.first_harmonic(run.time, run["Cm"], motion.omega)[0]
        gap = abs(harmonic["Cm"] - marched) / abs(marched)
        print(f"  time marching, {per_chord:2d} steps a chord ({3 * per} steps) "
              f"{time.perf_counter() - t0:7.2f} s  {marched:.6f}  ({100 * gap:.2f} % apart)")


def panel_free_wake():
    """The panel method's free wake (aero/panel/free_wake.py): the ICE 101 pitching (as 5.)
    for 200 steps at about 5,000 panels beside its prescribed wake, and Katz & Plotkin's AR-4
    start (NACA 0012, 626 panels, 160 steps) by the treecode against direct sums."""
    ac = tl.ice101()
    fc = tl.FlightCondition(mach=0.3, alpha=math.radians(3.76), altitude=0.0)
    motion = tl.Oscillation(fc, ac.reference, "pitch", math.radians(1.0), 0.1)
    print("\nICE 101 panel method, pitch k 0.1, 200 steps   panels  time s  CL[-1]     Cm[-1]")
    for wake in ("prescribed", "free"):
        t0 = time.perf_counter()
        run = tl.panel_time_march(ac, motion, fc, 200, panels=5000, wake=wake)
        print(f"  {wake:10s} wake                          {run.settings['panels']:6d} "
              f"{time.perf_counter() - t0:7.1f}  {run['CL'][-1]:.5f}  {run['Cm'][-1]:+.6f}")
    wing = tl.LiftingSurface(
        name="wing", mirrored=True, n_chord=4, n_span=13, chord_spacing=0.0, span_spacing=0.0,
        sections=tuple(tl.Section(leading_edge=(0, y, 0), chord=1.0,
                                  airfoil=tl.Airfoil.naca4("0012")) for y in (0.0, 2.0)))
    ac = tl.Aircraft(name="AR 4", surfaces=(wing,), reference=tl.Reference(
        area=4.0, chord=1.0, span=4.0, point=(0.25, 0.0, 0.0)))
    fc = tl.FlightCondition(speed=10.0, alpha=math.radians(5.0), altitude=0.0)
    flight = tl.SteadyFlight(fc, ac.reference)
    runs = {}
    for theta in (None, 0.25):
        t0 = time.perf_counter()
        runs[theta] = tl.panel_time_march(ac, flight, fc, 160, panels=600, wake="free",
                                          theta=theta)
        print(f"  AR 4 start, {'direct sums' if theta is None else 'treecode':11s}     "
              f"{runs[theta].settings['panels']:6d} {time.perf_counter() - t0:7.1f}  "
              f"{runs[theta]['CL'][-1]:.5f}")
    gap = np.abs(runs[0.25]["CL"] - runs[None]["CL"]).max() / runs[None]["CL"][-1]
    print(f"  treecode against direct sums: CL within {gap:.1e} of the final CL at every step")


def main():
    per_step()
    frequency_against_time_marching()
    whole_sets()
    panel_frequency()
    free_wake()
    panel_free_wake()


if __name__ == "__main__":
    main()
