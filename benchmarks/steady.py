"""Benchmark: steady ICE 101 solves (M 0.3, alpha 3.76 deg, SARL atmosphere).

Panel method at about 1,000 / 2,500 / 5,000 / 8,000 panels (one condition, the wake along its
freestream as tl.solve lays it: assembly of the influence matrices, the GMRES solve, forces)
and the VLM at 1,152 and 3,200 vortices (assembly with the LU factorization, then one
condition on that factorization). The times are the solvers' own (``AeroResult.timings``);
total is the wall time of the solver's construction and one solve, meshing excluded. The
compiled kernels are loaded from numba's cache by a small warm-up solve first, and each figure
is the best of three runs, so the figures are steady-state.
Run: ``python benchmarks/steady.py``.
"""

from __future__ import annotations

import time

import tailless as tl
from tailless.aero.motion import freestream_geometry
from tailless.aero.panel.steady import PanelSolver
from tailless.aero.vlm.solver import VortexLatticeSolver
from timing import best_of

CONDITION = tl.FlightCondition(mach=0.3, alpha=tl.deg(3.76), density=1.10557,
                               temperature=287.371)
WAKE = freestream_geometry(CONDITION) / CONDITION.V     # tl.solve's default panel wake


def main():
    ac = tl.ice101()
    tl.solve(ac, CONDITION, "panel", n_chord=6, n_span=6)      # warm-up: load compiled kernels
    tl.solve(ac, CONDITION, "vlm", n_chord=6, n_span=6)
    print(f"{'method':<6} {'panels':>7} {'assembly s':>10} {'solve s':>8} {'forces s':>8} "
          f"{'total s':>8} {'CN':>9} {'linear solver'}")
    panel, vlm = tl.get_fidelity("panel"), tl.get_fidelity("vlm")
    for target in (1000, 2500, 5000, 8000):
        options = panel.setup(ac, panels=target)
        mesh = tl.panel_mesh(ac, options.n_chord, options.n_span)
        wall, res = best_of(lambda: PanelSolver(ac, mesh, CONDITION.M, options,
                                                wake_direction=WAKE).solve_one(CONDITION))
        t = res.timings
        print(f"{'panel':<6} {mesh.n_panels:>7} {t['assembly']:>10.3f} {t['solve']:>8.3f} "
              f"{t['forces']:>8.3f} {wall:>8.3f} {res.CN:>9.5f} "
              f"GMRES {res.diagnostics.iterations} it")
    for target in (1152, 3200):
        options = vlm.setup(ac, panels=target)
        lattice = tl.vortex_lattice(ac, options.n_chord, options.n_span)

        def vlm_run():
            solver = VortexLatticeSolver(ac, lattice, CONDITION.M, options)
            t1 = time.perf_counter()
            return solver.solve_one(CONDITION), time.perf_counter() - t1
        wall, (res, on_lu) = best_of(vlm_run)
        t = res.timings
        print(f"{'vlm':<6} {lattice.n_panels:>7} {t['assembly']:>10.3f} {t['solve']:>8.4f} "
              f"{t['forces']:>8.3f} {wall:>8.3f} {res.CN:>9.5f} LU (one condition on it: "
              f"{on_lu:.3f} s)")
    # the linear-solver choice at about 5,000 panels (wake along x: one matrix for all alphas)
    options = panel.setup(ac, panels=5000)
    solver = PanelSolver(ac, tl.panel_mesh(ac, options.n_chord, options.n_span), CONDITION.M,
                         options)
    t0 = time.perf_counter()
    solver.solve([CONDITION])
    t1 = time.perf_counter()
    solver.solve([CONDITION.replace(alpha=tl.deg(a)) for a in (-4, 0, 4, 8, 12, 16, 20, 24)])
    t2 = time.perf_counter()
    print(f"\n{solver.n_panels} panels: one condition by GMRES {t1 - t0:.3f} s; eight "
          f"conditions (wake along x) by one LU {t2 - t1:.3f} s ({(t2 - t1) / 8:.3f} s each), "
          "forces included")


if __name__ == "__main__":
    main()
