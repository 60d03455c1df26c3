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

Run: ``python benchmarks/cfd.py`` (each case in a temporary folder; about 10 minutes here).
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
from tests.validation.wings import delta_wing  # noqa: E402

DATA = Path(__file__).parents[1] / "tests" / "validation" / "data" / "polhamus_1966_fig12.json"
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
    points = json.loads(DATA.read_text())["by_aspect_ratio"]["1.0"]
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


def main():
    points = json.loads(DATA.read_text())["by_aspect_ratio"]["1.0"]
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


if __name__ == "__main__":
    main()
