"""Benchmark: the Euler and RANS fidelities through OpenFOAM (aero/cfd/), issue 18's points 4,
5 and 7.

1. A sharp-edged flat delta of aspect ratio 1 (NACA 0004 as its closed body, root chord 1 m,
   M 0.3) at alpha 10, 15 and 20 deg at the three mesh levels, beside Polhamus' measured CL
   (NASA TN D-3767 Fig. 12, the tests' data): cells, iterations, mesh s, solve s, tailless's own
   time (writing the case, reading the results: total less mesh and solve), CL, CD, Cm.
2. The same case (medium, 10 deg) on 1 and 2 MPI ranks: the parallel efficiency.
3. The ICE 101 (the built-in, wing only) at M 0.3, alpha 3.76 deg, coarse and medium, beside
   the paper's Table 2 Euler CN (0.122184) and our panel method at about 3,000 panels.
4. The delta of 1. by RANS at the coarse and medium levels.
5. A derivative set of the delta at 5 deg on the coarse mesh (13 cases on one mesh, the rotary
   ones in a rotating frame): cases, iterations, how each converged, seconds, and the
   derivatives beside Polhamus' measured lift slope and the panel method's.

Run: ``python benchmarks/cfd.py`` (each case in a temporary folder; about 13 minutes here), or
``python benchmarks/cfd.py derivatives`` for 5. alone.
"""

from __future__ import annotations

import json
import math
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import tailless as tl

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from tests.validation.polhamus import DATA as POLHAMUS  # noqa: E402
from tests.validation.polhamus import lift_slope_at_5_deg  # noqa: E402
from tests.validation.wings import delta_wing  # noqa: E402

PAPER_EULER_CN = 0.122184   # Park et al. 2017, Table 2: Euler, M 0.3, alpha 3.76 deg
SARL = dict(mach=0.3, density=1.10557, temperature=287.371)      # their Table 3


def delta() -> tl.Aircraft:
    """The tests' flat delta of aspect ratio 1 as a closed body (NACA 0004, 16 x 16 panels)."""
    return delta_wing(1.0, n_chord=16, n_span=16, airfoil="0004")


def row(label: str, result: tl.AeroResult, extra: str = "") -> str:
    t, s = result.timings, result.settings
    own = t["total"] - t["mesh"] - t["solve"]
    return (f"{label:26s} {s['cells']:7d} {s['iterations']:6d} {t['mesh']:7.1f} "
            f"{t['solve']:7.1f} {own:6.2f} {result.CL:8.4f} {result.CD:8.4f} "
            f"{result.Cm:+8.4f} {extra}")


def rans(folder: str) -> None:
    """4. The delta by RANS (Spalart-Allmaras, 3 prism layers asked) at the coarse and medium
    levels."""
    points = POLHAMUS["by_aspect_ratio"]["1.0"]
    alphas = np.array([p["alpha_deg"] for p in points])
    order = np.argsort(alphas)
    measured = np.array([p["CL"] for p in points])[order]
    print("\n4. flat delta A 1 by RANS (Spalart-Allmaras, wall functions)")
    for level in ("coarse", "medium"):
        for alpha in (10.0, 15.0, 20.0):
            fc = tl.FlightCondition(mach=0.3, alpha=math.radians(alpha), altitude=0.0)
            result = tl.solve(delta(), fc, "rans", mesh_level=level, cases=folder)
            data = float(np.interp(alpha, alphas[order], measured))
            print(row(f"rans {level} {alpha:4.1f} deg", result,
                      f"data {data:.4f} ({100 * (result.CL / data - 1):+.1f} %), layers "
                      f"{result.settings['layers']:.2f}"))


def derivative_set(folder: str) -> None:
    """5. The delta's derivative set at 5 deg, coarse, beside the references."""
    slope = lift_slope_at_5_deg()      # Polhamus' points, 0-10 deg, the parabola's slope
    fc = tl.FlightCondition(mach=0.3, alpha=math.radians(5.0), altitude=0.0)
    t0 = time.perf_counter()
    der = tl.derivatives(delta(), fc, "euler", mesh_level="coarse", cases=folder, controls=())
    seconds = time.perf_counter() - t0
    results = [json.loads(f.read_text()) for f in Path(folder).glob("*/result.json")]
    how = {k: sum(r["converged"] == k for r in results) for k in ("residuals", "settled")}
    print(f"\n5. flat delta A 1 at 5 deg, coarse: {len(results)} cases in {seconds:.0f} s, "
          f"iterations {min(r['iterations'] for r in results)}-"
          f"{max(r['iterations'] for r in results)}, converged by residuals {how['residuals']}, "
          f"settled {how['settled']}")
    panel = tl.derivatives(delta(), fc, "panel", controls=()).stability
    st = der.stability
    print(f"{'derivative':12s} {'euler':>9s} {'panel':>9s}")
    for name in ("CL_alpha", "Cm_alpha", "CL_q", "Cm_q", "CY_beta", "Cl_beta", "Cn_beta",
                 "Cl_p", "Cn_p", "Cl_r", "Cn_r", "CL_mach"):
        print(f"{name:12s} {st[name]:9.4f} {panel[name]:9.4f}")
    print(f"Polhamus' measured CL_alpha at 5 deg {slope:.3f}: euler "
          f"{100 * (st['CL_alpha'] / slope - 1):+.1f} %; CL_q / CL_alpha "
          f"{st['CL_q'] / st['CL_alpha']:.3f} (panel {panel['CL_q'] / panel['CL_alpha']:.3f}), "
          f"Cm_q / Cm_alpha {st['Cm_q'] / st['Cm_alpha']:.3f} (panel "
          f"{panel['Cm_q'] / panel['Cm_alpha']:.3f}); the pairs' mean CL less the base's: "
          + ", ".join(f"{k} {100 * v:+.2f} %" for k, v in der.notes["pair_offsets"].items()))


def main():
    if sys.argv[1:] == ["derivatives"]:
        with tempfile.TemporaryDirectory() as folder:
            derivative_set(folder)
        return
    points = POLHAMUS["by_aspect_ratio"]["1.0"]
    alphas, measured = np.array([p["alpha_deg"] for p in points]), [p["CL"] for p in points]
    order = np.argsort(alphas)
    header = (f"{'case':26s} {'cells':>7s} {'iters':>6s} {'mesh s':>7s} {'solve s':>7s} "
              f"{'own s':>6s} {'CL':>8s} {'CD':>8s} {'Cm':>8s}")
    with tempfile.TemporaryDirectory() as folder:
        print("1. flat delta A 1, M 0.3, beside Polhamus' measured CL\n" + header)
        for level in ("coarse", "medium", "fine"):
            for alpha in (10.0, 15.0, 20.0):
                fc = tl.FlightCondition(mach=0.3, alpha=math.radians(alpha), altitude=0.0)
                result = tl.solve(delta(), fc, "euler", mesh_level=level, cases=folder)
                data = float(np.interp(alpha, alphas[order], np.array(measured)[order]))
                print(row(f"{level} {alpha:4.1f} deg", result,
                          f"data {data:.4f} ({100 * (result.CL / data - 1):+.1f} %)"))
        print("\n2. medium, 10 deg, on 1 and 2 ranks")
        fc = tl.FlightCondition(mach=0.3, alpha=math.radians(10.0), altitude=0.0)
        times = {}
        for ranks in (1, 2):
            result = tl.solve(delta(), fc, "euler", mesh_level="medium", ranks=ranks,
                              cases=str(Path(folder) / f"ranks{ranks}"))
            times[ranks] = result.timings["solve"]
            print(row(f"{ranks} rank{'s' if ranks > 1 else ''}", result))
        print(f"parallel efficiency on 2 ranks: {times[1] / (2 * times[2]):.0%} (solve only)")
        print("\n3. ICE 101, M 0.3, alpha 3.76 deg, beside the paper's Euler CN "
              f"{PAPER_EULER_CN}\n" + header + "  CN")
        ice = tl.ice101()
        fc = tl.FlightCondition(alpha=math.radians(3.76), **SARL)
        for level in ("coarse", "medium"):
            result = tl.solve(ice, fc, "euler", mesh_level=level, cases=folder)
            print(row(f"ICE 101 {level}", result, f"{result.CN:.4f} "
                      f"({100 * (result.CN / PAPER_EULER_CN - 1):+.1f} %)"))
        t0 = time.perf_counter()
        panel = tl.solve(ice, fc, "panel", panels=3000)
        print(f"{'panel method':26s} {panel.settings['panels']:7d} {'':6s} {'':7s} "
              f"{time.perf_counter() - t0:7.1f} {'':6s} {panel.CL:8.4f} {panel.CD:8.4f} "
              f"{panel.Cm:+8.4f} {panel.CN:.4f}")
        rans(folder)
    with tempfile.TemporaryDirectory() as folder:
        derivative_set(folder)


if __name__ == "__main__":
    main()
