"""Benchmark: flying the aircraft (issue 19), on the ICE 101 trimmed by its elevons at M 0.3 in
the SARL tunnel's air, its split drag rudders cracked 8 deg and its tips 5 deg open:

1. ``tl.database`` by the vortex lattice and by the panel method (about 1,000 panels) over
   alpha (the trim +-3.5 deg, 1 deg cells), beta (-2.5 to 2.5 deg) and every control (the base
   +-0.25, 1, 3 deg): its solves and time;
2. 20 s of nonlinear six-degree-of-freedom flight on the lattice's tables with the LQR loops
   closed (100 Hz, fourth-order Runge-Kutta) against python-control's 20 s of the linear
   closed loop;
3. JSBSim (the ``jsbsim`` package): the export, and JSBSim's own trim and 20 s of flight at
   its 0.5 ms frame, beside tailless's nonlinear flight of the same tables.

Run: ``python benchmarks/simulation.py``. Printed: each time [s].
"""

from __future__ import annotations

import math
import tempfile
import time

import numpy as np

import tailless as tl
from tailless.flight_control.jsbsim_export import export_jsbsim
from tailless.flight_control.jsbsim_flight import jsbsim_response

CRACK = {"ssd_left": 8.0, "ssd_right": 8.0, "amt_left": 5.0, "amt_right": 5.0}   # [deg]
PITCH = {"elevon_left": 1.0, "elevon_right": 1.0}
DOUBLET = ("doublet", "elevon_left", math.radians(0.5), 0.5, 20.0)


def timed(work):
    start = time.perf_counter()
    out = work()
    return time.perf_counter() - start, out


def main():
    ac = tl.ice101().about_cg()
    fc = tl.FlightCondition(mach=0.3, alpha=math.radians(8.0), density=1.10557,
                            temperature=287.371,
                            deflections={k: math.radians(v) for k, v in CRACK.items()})
    trim = tl.trim(ac, fc, pitch=PITCH)
    der = tl.derivatives(ac, trim.condition, "vlm")
    lin = tl.linearize(der, ac.mass, trim.condition)
    sas = tl.design_sas(lin, tl.effectors(der, ac, trim.condition.deflections), "lqr")
    a0 = trim.condition.alpha
    offsets = np.radians([-3.0, -1.0, -0.25, 0.25, 1.0, 3.0])
    controls = {n: np.clip(trim.condition.deflections.get(n, 0.0) + offsets,
                           *ac.control_limits(n)) for n in ac.control_names}
    grids = dict(alpha=a0 + np.radians(np.arange(-3.5, 3.6)), beta=np.radians(
        np.arange(-2.5, 2.6)), controls=controls, pitch=PITCH)
    solves = len(grids["alpha"]) * (len(grids["beta"]) + sum(len(g) + 1 for g in
                                                              controls.values()))
    print(f"ICE 101 trimmed at alpha {math.degrees(a0):.3f} deg (SSD 8, AMT 5 deg open)")
    print(f"1. database: {len(grids['alpha'])} alphas x {len(grids['beta'])} betas, "
          f"{len(controls)} controls; {solves} solves and {len(grids['alpha'])} derivative "
          "sets")
    t_vlm, db = timed(lambda: tl.database(ac, trim.condition, "vlm", **grids))
    print(f"   vortex lattice ({der.notes['panels']} vortices):     {t_vlm:8.2f} s")
    t_panel, _ = timed(lambda: tl.database(ac, trim.condition, "panel", panels=1000, **grids))
    print(f"   panel method (~1,000 panels):            {t_panel:8.2f} s")
    t_nl, flown = timed(lambda: tl.nonlinear_response(db, ac.mass, trim.condition, *DOUBLET,
                                                      sas=sas))
    t_lin, linear = timed(lambda: tl.linear_response(lin, *DOUBLET, sas=sas))
    worst = max(float(np.abs(flown.states[s] - linear.states[s]).max()
                      / np.abs(linear.states[s]).max()) for s in ("w", "q", "p", "phi"))
    print(f"2. 20 s of closed-loop flight: nonlinear 6-DoF {t_nl:6.2f} s, linear "
          f"{t_lin:6.3f} s (largest difference in w, q, p, phi: {100 * worst:.2f} %)")
    folder = tempfile.mkdtemp()
    t_export, _ = timed(lambda: export_jsbsim(db, ac.mass, trim.condition, folder, "ice101"))
    open_loop = tl.nonlinear_response(db, ac.mass, trim.condition, *DOUBLET[:4], 5.0)
    t_jsb, jsb = timed(lambda: jsbsim_response(folder, "ice101", *DOUBLET[:4], 5.0))
    gap = max(float(np.abs(jsb.states[s] - open_loop.states[s]).max()
                    / np.abs(open_loop.states[s]).max()) for s in ("w", "q", "theta"))
    print(f"3. JSBSim: export {t_export:6.3f} s; trim + 5 s of open-loop flight at 0.5 ms "
          f"{t_jsb:6.2f} s (tailless on the same tables: within {100 * gap:.2f} % in w, q, "
          "theta)")


if __name__ == "__main__":
    main()
