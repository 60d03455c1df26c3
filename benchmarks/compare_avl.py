"""Benchmark: tailless's vortex lattice beside AVL 3.40 itself (through optvl, in the 'test' extra),
on the AVL file of ``tests/validation/wings.py``: the swept, tapered wing with 5 deg of dihedral at
alpha 4 deg, M 0, at three lattice sizes. Printed: vortices, CL, the Trefftz-plane induced drag
(AVL's CDff) and the stability derivatives by both codes, without the forces on the trailing legs
(AVL 3.40's default; ours with ``trailing_legs=False``) and with them (AVL's ``T`` option; our
default), and the time for one run with its derivatives, without the legs' forces: AVL's ``x``
(set-up, its own LU and the derivative right-hand sides) and our ``tl.derivatives`` (lattice,
assembly, LU, the exact flow sensitivities, and the Mach derivative, which AVL does not give: two
more lattices at M +- 0.01). Both best of three, 2 cores. Then, once each, a cambered tapered
wing, a wing with a fin and with winglets, and a rectangle over the ground.
Run: ``python benchmarks/compare_avl.py``.
"""

from __future__ import annotations

import math
import sys
import tempfile
from pathlib import Path

import tailless as tl

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from tests.validation.wings import (AVL_DERIVATIVES, avl_cambered, avl_rectangle,  # noqa: E402
                                    avl_swept, avl_with_vertical_surfaces, run_avl)
from timing import best_of  # noqa: E402

SIZES = ((8, 12), (16, 24), (24, 48))                  # chordwise, half-span vortices
DERIVATIVES = {k: AVL_DERIVATIVES[k] for k in ("CL_alpha", "Cm_alpha", "Cl_beta", "Cn_beta",
                                               "CY_p", "Cl_p", "Cn_p", "CL_q", "Cm_q", "Cl_r",
                                               "Cn_r")}


def avl_figures(path: Path, trailing_legs: bool = False):
    solver = run_avl(path, 4.0, 0.0, trailing_legs)
    derivs = solver.get_stab_derivs()
    forces = solver.get_total_forces()
    return {"CL": float(forces["CL"]), "CDi": float(forces["CDff"]), "Cm": float(forces["Cm"]),
            **{k: float(derivs[v]) for k, v in DERIVATIVES.items()}}


def run_ours(path: Path, trailing_legs: bool = False):
    ac = tl.load_aircraft(path)
    der = tl.derivatives(ac, tl.FlightCondition(mach=0.02, alpha=math.radians(4.0),
                                                altitude=0.0),
                         "vlm", controls=(), trailing_legs=trailing_legs)
    return {"CL": der.base["CL"], "CDi": der.base["CD"], "Cm": der.base["Cm"],
            **{k: der[k] for k in DERIVATIVES}}


def main():
    try:
        import optvl  # noqa: F401
    except ImportError:
        print("optvl is not installed: pip install -e '.[test]' (skipped)")
        return
    run_ours_warm = Path(tempfile.mkdtemp()) / "warm.avl"
    run_ours_warm.write_text(avl_swept(4, 4))
    run_ours(run_ours_warm)                                # load the compiled kernels
    for n_chord, n_span in SIZES:
        path = Path(tempfile.mkdtemp()) / "swept.avl"
        path.write_text(avl_swept(n_chord, n_span))
        t_avl, avl = best_of(lambda: avl_figures(path))
        t_ours, ours = best_of(lambda: run_ours(path))
        ours_legs, avl_legs = run_ours(path, True), avl_figures(path, True)
        print(f"\n{2 * n_chord * n_span} vortices: AVL {t_avl:.3f} s, tailless {t_ours:.3f} s "
              "(one run with its derivatives)")
        print(f"{'':<10} {'tailless':>10} {'AVL':>10} {'diff':>9}   with the legs' forces:"
              f" {'tailless':>10} {'AVL':>10} {'diff':>9}")
        for k in ("CL", "CDi") + tuple(DERIVATIVES):
            d = 6 if k == "CDi" else 5
            print(f"{k:<10} {ours[k]:>10.{d}f} {avl[k]:>10.{d}f} {ours[k] - avl[k]:>+9.{d}f}"
                  f"{'':>25} {ours_legs[k]:>10.{d}f} {avl_legs[k]:>10.{d}f}"
                  f" {ours_legs[k] - avl_legs[k]:>+9.{d}f}")

    cases = {"cambered, tapered, 2412 to 0012": avl_cambered(10, 16, tip_chord=0.5,
                                                            tip_airfoil="0012"),
             "wing and centreline fin": avl_with_vertical_surfaces("fin"),
             "wing and winglets": avl_with_vertical_surfaces("winglets"),
             "rectangle 0.25 chords over the ground": avl_rectangle().replace(
                 "0 0 0.0\n", "0 1 -0.25\n", 1)}
    names = ("CL", "CDi", "Cm", "CL_alpha", "Cm_alpha", "Cl_beta", "Cn_beta", "Cl_p", "Cm_q")
    print("\nOther configurations, alpha 4 deg, without the legs' forces (tailless / AVL):")
    print(f"{'case':<40}" + "".join(f"{n:>19}" for n in names))
    for label, text in cases.items():
        path = Path(tempfile.mkdtemp()) / "case.avl"
        path.write_text(text)
        ours, avl = run_ours(path), avl_figures(path)
        print(f"{label:<40}" + "".join(f"{ours[n]:>9.5f}/{avl[n]:<9.5f}" for n in names))


if __name__ == "__main__":
    main()
