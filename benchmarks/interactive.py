"""Benchmark: what users run, beside AVL itself on the same files in the same run, as ratios
to the targets of issue 15.

1. Load + every stability and control derivative (vortex lattice) of the ICE 101 reference
   triangle at 24 x 24 vortices with a full-span elevon (hinge at 80 % chord), written as an AVL
   file: AVL's run with its stability and control derivatives (optvl) against ``load_aircraft``
   + ``tl.derivatives`` (flow, rates, Mach, the elevon). Target <= 0.25 x AVL.
2. Level-flight trim + eigenmodes from that ``.avl`` and its ``.mass`` (the ICE 101's mass at
   100 m/s, sea level): AVL's C1 trim with the elevon for Cm = 0 and its eigenmode calculation
   against ``tl.trim`` + derivatives at the trim + ``linearize(...).modes()``. Target <= 1 x AVL.
3. The ICE 101's panel derivative set at ~3,000 panels (flow, rates, Mach, all 8 controls)
   against one steady solve through the public call at the same mesh. Target <= 3 solves.
4. The steady panel solve at ~5,000 panels through the public call (meshing included) against
   an LU factorization of a dense matrix of the same size (scipy). Target <= 1 x.
5. ``tailless study`` (the README's main command) from scratch. Target <= 60 s.

Each time is the best of three after a warm-up (the study: one run). Run:
``python benchmarks/interactive.py`` (``--no-study`` skips item 5).
"""

from __future__ import annotations

import math
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from scipy.linalg import lu_factor

import tailless as tl

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from tests.validation.wings import avl_level_trim_modes  # noqa: E402
from timing import best_of  # noqa: E402

SPEED, RHO, G = 100.0, 1.225, 9.81
TEMPERATURE = 288.15
ALPHA_DEG = 4.0


def triangle_files(folder: Path) -> Path:
    """The reference triangle at 24 x 24 with a full-span elevon, as .avl and .mass."""
    ac = tl.ice101("reference", n_chord=24, n_span=24)
    wing = ac.surfaces[0]
    elevon = tl.ControlSurface(name="elevon", kind="flap", surface=wing.name,
                               span=(0.0, wing.span_coordinates()[-1]), hinge=(0.8, 0.8),
                               side="both", duplicate_sign=1)
    return tl.save_aircraft(ac.model_copy(update={"controls": (elevon,)}),
                            folder / "triangle.avl")


def condition() -> tl.FlightCondition:
    return tl.FlightCondition(speed=SPEED, density=RHO, temperature=TEMPERATURE,
                              alpha=math.radians(ALPHA_DEG))


def avl_derivatives(path: Path):
    import optvl
    avl = optvl.OVLSolver(geo_file=str(path))
    avl.set_variable("alpha", ALPHA_DEG)
    avl.set_parameter("Mach", condition().M)
    avl.execute_run()
    return avl.get_stab_derivs(), avl.get_control_stab_derivs()


def our_derivatives(path: Path):
    return tl.derivatives(tl.load_aircraft(path), condition(), "vlm")


def avl_trim_modes(path: Path):
    avl = avl_level_trim_modes(path, SPEED, RHO, G, "elevon", mach=condition().M)
    return avl.get_variable("alpha"), avl.get_eigenvalues()


def our_trim_modes(path: Path):
    ac = tl.load_aircraft(path)
    trim = tl.trim(ac, condition(), pitch={"elevon": 1.0}, g=G)
    der = tl.derivatives(ac.about_cg(), trim.condition, "vlm")
    return math.degrees(trim.alpha), tl.linearize(der, ac.mass, trim.condition, g=G).modes()


def line(label: str, ours: float, theirs: float, unit: str, target: float) -> str:
    ratio = ours / theirs
    verdict = "met" if ratio <= target else "NOT met"
    return (f"{label:<58} {ours:8.3f} s / {theirs:8.3f} {unit:<14} = {ratio:5.2f} "
            f"(target <= {target:g}: {verdict})")


def main():
    folder = Path(tempfile.mkdtemp())
    try:
        path = triangle_files(folder)
        have_avl = True
        try:
            import optvl  # noqa: F401
        except ImportError:
            have_avl = False
            print("optvl is not installed (pip install -e '.[test]'): items 1 and 2 skipped")
        ice, fc = tl.ice101(), tl.FlightCondition(mach=0.3, alpha=math.radians(ALPHA_DEG),
                                                  altitude=0.0)
        tl.derivatives(ice, fc, "panel", panels=300)          # load the compiled kernels
        rows = []
        if have_avl:
            our_derivatives(path), our_trim_modes(path)
            t_avl, _ = best_of(lambda: avl_derivatives(path))
            t_ours, der = best_of(lambda: our_derivatives(path))
            rows.append(line(f"1. vlm derivatives, {der.notes['panels']} vortices", t_ours,
                             t_avl, "AVL", 0.25))
            t_avl, (alpha_avl, _) = best_of(lambda: avl_trim_modes(path))
            t_ours, (alpha_ours, modes) = best_of(lambda: our_trim_modes(path))
            rows.append(line(f"2. trim + modes (alpha {alpha_ours:.3f} / {alpha_avl:.3f} deg)",
                             t_ours, t_avl, "AVL", 1.0))
        t_solve, solved = best_of(lambda: tl.solve(ice, fc, "panel", panels=3000))
        t_set, _ = best_of(lambda: tl.derivatives(ice, fc, "panel", panels=3000))
        rows.append(line(f"3. panel derivative set, {solved.settings['panels']} panels", t_set,
                         t_solve, "steady solve", 3.0))
        t_solve, solved = best_of(lambda: tl.solve(ice, fc, "panel", panels=5000))
        n = solved.settings["panels"]
        matrix = np.random.default_rng(0).normal(size=(n, n))
        t_lu, _ = best_of(lambda: lu_factor(matrix))
        rows.append(line(f"4. public panel solve, {n} panels", t_solve, t_lu, "dense LU", 1.0))
        if "--no-study" not in sys.argv:
            out = folder / "study"
            t0 = time.perf_counter()
            subprocess.run([sys.executable, "-m", "tailless.cli", "study", "--out", str(out)],
                           check=True, stdout=subprocess.DEVNULL)
            rows.append(line("5. tailless study from scratch", time.perf_counter() - t0, 60.0,
                             "s (target)", 1.0))
        print("\n".join(rows))
    finally:
        shutil.rmtree(folder, ignore_errors=True)


if __name__ == "__main__":
    main()
