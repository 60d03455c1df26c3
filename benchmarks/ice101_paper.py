"""The ICE 101 beside Park et al. (2017): Table 2 (M 0.3, alpha 3.76 deg) and an alpha sweep
-4 to 30 deg of CN, CA, Cm with and without vortex lift (the paper's Fig. 22 quantities).

Writes ``benchmarks/ice101_alpha_sweep.png`` and prints the tables recorded in RESULTS.md.
Run: ``python benchmarks/ice101_paper.py``.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import tailless as tl  # noqa: E402

SARL = dict(mach=0.3, density=1.10557, temperature=287.371)      # Park et al. (2017) Table 3
PAPER_TABLE2 = {"panel": (0.122787, -0.0005133), "Euler": (0.122184, -0.0044026),
                "RANS": (0.123002, 0.0030484)}
PANELS, VORTICES = 5000, 1152
ALPHAS = np.arange(-4.0, 30.1, 2.0)


def main():
    ac = tl.ice101()
    cond = tl.FlightCondition(alpha=tl.deg(3.76), **SARL)
    rows = {"tailless panel": tl.solve(ac, cond, "panel", panels=PANELS),
            "tailless panel + dCD0 est.": tl.solve(ac, cond, "panel", panels=PANELS,
                                                   viscous=True),
            "tailless VLM": tl.solve(ac, cond, "vlm", panels=VORTICES),
            "tailless VLM + vortex lift": tl.solve(ac, cond, "vlm", panels=VORTICES,
                                                   vortex_lift=True)}
    print("| method | panels | CN | CA | Cm |\n|---|---:|---:|---:|---:|")
    for name, res in rows.items():
        print(f"| {name} | {res.settings['panels']} | {res.CN:.6f} | {res.CA:.7f} | "
              f"{res.Cm:.6f} |")
    for name, (cn, ca) in PAPER_TABLE2.items():
        print(f"| Park et al. {name} | | {cn:.6f} | {ca:.7f} | - |")

    conds = [tl.FlightCondition(alpha=tl.deg(a), **SARL) for a in ALPHAS]
    sweeps = {"panel": tl.solve(ac, conds, "panel", panels=PANELS),
              "VLM": tl.solve(ac, conds, "vlm", panels=VORTICES),
              "VLM + vortex lift": tl.solve(ac, conds, "vlm", panels=VORTICES,
                                            vortex_lift=True)}
    print("\n| alpha deg | " + " | ".join(f"CN {k}" for k in sweeps) + " | "
          + " | ".join(f"CA {k}" for k in sweeps) + " | "
          + " | ".join(f"Cm {k}" for k in sweeps) + " |")
    print("|---:|" + "---:|" * (3 * len(sweeps)))
    for i, a in enumerate(ALPHAS):
        vals = [r[i].CN for r in sweeps.values()] + [r[i].CA for r in sweeps.values()] + \
               [r[i].Cm for r in sweeps.values()]
        print(f"| {a:.0f} | " + " | ".join(f"{v:.4f}" for v in vals) + " |")

    fig, axes = plt.subplots(1, 3, figsize=(15, 4.5))
    for ax, coef in zip(axes, ("CN", "CA", "Cm")):
        for name, results in sweeps.items():
            ax.plot(ALPHAS, [getattr(r, coef) for r in results], "o-", ms=3, label=name)
        ax.set_xlabel("alpha [deg]")
        ax.set_ylabel(coef)
        ax.grid(True, alpha=0.3)
    axes[0].plot([3.76], [PAPER_TABLE2["panel"][0]], "k*", ms=10, label="Park et al. panel")
    axes[1].plot([3.76], [PAPER_TABLE2["panel"][1]], "k*", ms=10)
    axes[0].legend()
    fig.suptitle(f"ICE 101 (tailless built-in, wing only), M 0.3, SARL atmosphere: panel "
                 f"{sweeps['panel'][0].settings['panels']} panels, VLM "
                 f"{sweeps['VLM'][0].settings['panels']} vortices; moments about 38 % MAC")
    fig.tight_layout()
    out = Path(__file__).parent / "ice101_alpha_sweep.png"
    fig.savefig(out, dpi=110)
    print(f"\nwrote {out}")


if __name__ == "__main__":
    main()
