"""Benchmark: time marching of the unsteady vortex lattice (aero/vlm/unsteady.py), seconds per
step, on the ICE 101 in harmonic pitch (1 deg, k = 0.1, M 0.3) at two lattice sizes, and the
AR-1000 wing of Wagner's test (24 x 24 vortices); and the frequency-domain solve of the ICE 101's
pitch at k = 0.1 (368 and 1,190 vortices) beside three periods of time marching to the same
first harmonic (368). Issue 17's anchors: VortexJE about 10 s a
step at 5,000 panels with its free wake, DUST 1.7 s a step at 1,200 thick panels, Ptera
Software 9.6 s a step at 2,000 thin panels. Run: ``python benchmarks/unsteady.py``.
"""

from __future__ import annotations

import math
import time

import tailless as tl


def ice101_pitch(panels: int, steps: int):
    ac = tl.ice101()
    fc = tl.FlightCondition(mach=0.3, alpha=math.radians(3.76), altitude=0.0)
    motion = tl.Oscillation(fc, ac.reference, "pitch", math.radians(1.0), 0.1)
    t0 = time.perf_counter()
    run = tl.time_march(ac, motion, fc, steps, panels=panels)
    return time.perf_counter() - t0, run


def main():
    print("case                                vortices  steps  time s  s/step")
    for panels, steps in ((400, 200), (1200, 200)):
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
    print("\nICE 101 pitch k 0.1, Cm's first harmonic   time s  Cm_1")
    ac = tl.ice101()
    fc = tl.FlightCondition(mach=0.3, alpha=math.radians(3.76), altitude=0.0)
    motion = tl.Oscillation(fc, ac.reference, "pitch", math.radians(1.0), 0.1)
    per = int(round(2 * math.pi / motion.omega / (ac.reference.chord / (16 * fc.V))))
    dt = 2 * math.pi / motion.omega / per
    for panels in (400, 1200):
        t0 = time.perf_counter()
        harmonic = tl.harmonic_response(ac, motion, fc, dt, panels=panels)["Cm"]
        print(f"  frequency domain, one complex solve       "
              f"{time.perf_counter() - t0:7.2f}  {harmonic:.5f}  (panels={panels})")
    t0 = time.perf_counter()
    run = tl.time_march(ac, motion, fc, 3 * per, dt=dt, panels=400)
    marched = tl.first_harmonic(run.time, run["Cm"], motion.omega)[0]
    print(f"  time marching, 3 periods ({3 * per} steps)    "
          f"{time.perf_counter() - t0:7.2f}  {marched:.5f}  (panels=400)")


if __name__ == "__main__":
    main()
