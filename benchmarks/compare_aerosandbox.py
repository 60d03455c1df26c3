"""Benchmark: tailless's vortex lattice beside AeroSandbox's (a VLM many of our users run).

The same planforms in both codes, flat or symmetric sections (so both lattices lie in the
plane), incompressible (10 m/s at sea level; AeroSandbox's VLM has no compressibility
correction), horseshoes along the body x axis in both, cosine chordwise spacing:

- elliptic wing AR 6.37 at alpha 5.71 deg (tests/validation), CL and Trefftz / near-field CDi;
- flat delta wing AR 1 at 10 deg (attached flow, no vortex lift), CL;
- ICE 101 planform at alpha 3.76 deg: CL, Cm, and derivatives by the same central differences
  in both codes (alpha, beta +-0.5 deg; p, q, r hat +-0.01), wind-axes CL and CY, body-axis
  moments about the moment reference point, per radian and per unit rate hat (docs/conventions.md);
- time for one condition, and for the 11 solves of a derivative set, at about 1,150 and 3,200
  vortices (tailless reuses one LU factorization over the conditions; AeroSandbox assembles
  and solves each run).

AeroSandbox puts forces on the bound vortices alone; ours also load the trailing legs' parts on
the surface (:mod:`tailless.aero.vlm.solver`), which changes the sideslip and yaw-rate derivatives, so
the ICE 101 table gives ours both ways and compares the bound-only figures.

AeroSandbox 4.2.10 applies the body rates about its geometry origin whatever ``xyz_ref`` says
(measured here: CL_q and Cl_r then differ from ours by 2 CL_alpha x_ref / c and
2 Cl_beta x_ref / b, x_ref = 7.415 m), so its model is built with the moment reference point
moved to its origin; the last column gives its figures without that shift.

Needs AeroSandbox (``pip install -e '.[compare]'``); says so and stops without it.
Run: ``python benchmarks/compare_aerosandbox.py``.
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np

import tailless as tl

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from tests.validation.wings import delta_wing, elliptic_wing  # noqa: E402
from timing import best_of  # noqa: E402

SPEED = 10.0                                   # [m/s]: M 0.03, incompressible in practice
STEPS = {"alpha": math.radians(0.5), "beta": math.radians(0.5), "p": 0.01, "q": 0.01,
         "r": 0.01}                            # angles [rad], rates nondimensional
DERIVATIVES = (("CL", "alpha"), ("Cm", "alpha"), ("CY", "beta"), ("Cl", "beta"),
               ("Cn", "beta"), ("Cl", "p"), ("Cn", "p"), ("CL", "q"), ("Cm", "q"),
               ("Cl", "r"), ("Cn", "r"))
COEFFICIENTS = ("CL", "CY", "Cl", "Cm", "Cn")
OURS = {"CY": "CYw"}         # AeroSandbox's CY is the wind-axes side force, our CYw


def to_aerosandbox(aircraft: tl.Aircraft, n_span: int, spacing, shift: bool = True) -> dict:
    """The planform of ``aircraft`` as an AeroSandbox Airplane with ``n_span`` strips between
    each pair of sections spaced by ``spacing`` (planar, symmetric-section surfaces only);
    ``shift``: with the moment reference point moved to the origin, where AeroSandbox takes the
    rotation. Returns the airplane, its strip settings and its vortex count per chordwise
    panel."""
    import aerosandbox as asb

    r = aircraft.reference
    origin = np.array(r.point) if shift else np.zeros(3)
    foil = asb.Airfoil("naca0005")
    wings = []
    for s in aircraft.surfaces:
        if s.dihedral or any(x.twist or np.abs(x.airfoil.camber(np.linspace(0, 1, 21))).max()
                              for x in s.sections):
            raise ValueError(f"surface {s.name}: the comparison takes planar, untwisted, "
                             "uncambered surfaces")
        wings.append(asb.Wing(name=s.name, symmetric=s.mirrored, xsecs=[
            asb.WingXSec(xyz_le=list(np.array(x.leading_edge) - origin), chord=x.chord,
                         airfoil=foil) for x in s.sections]))
    plane = asb.Airplane(wings=wings, xyz_ref=list(np.array(r.point) - origin), s_ref=r.area,
                         c_ref=r.chord, b_ref=r.span)
    strips = sum((len(s.sections) - 1) * (2 if s.mirrored else 1) for s in aircraft.surfaces)
    return {"plane": plane, "n_span": n_span, "spacing": spacing, "strips": strips * n_span}


def aerosandbox_solve(model: dict, n_chord: int, condition: dict):
    """One AeroSandbox VLM run: coefficients (CL, CY, Cl, Cm, Cn, CD)."""
    import aerosandbox as asb
    import aerosandbox.numpy as anp

    op = asb.OperatingPoint(velocity=SPEED, alpha=math.degrees(condition["alpha"]),
                            beta=math.degrees(condition["beta"]), p=condition["p"],
                            q=condition["q"], r=condition["r"])
    out = asb.VortexLatticeMethod(model["plane"], op, spanwise_resolution=model["n_span"],
                                  spanwise_spacing_function=model["spacing"],
                                  chordwise_resolution=n_chord,
                                  chordwise_spacing_function=anp.cosspace).run()
    return {k: float(np.squeeze(out[k])) for k in COEFFICIENTS + ("CD",)}


def rates(aircraft, hats: dict) -> dict:
    """Body rates [rad/s] from nondimensional ones at SPEED."""
    r = aircraft.reference
    return {"p": hats.get("p", 0.0) * 2 * SPEED / r.span,
            "q": hats.get("q", 0.0) * 2 * SPEED / r.chord,
            "r": hats.get("r", 0.0) * 2 * SPEED / r.span}


def perturbations(aircraft, alpha: float) -> list[dict]:
    """The base condition and the +- step of each variable, as plain dicts."""
    base = {"alpha": alpha, "beta": 0.0, "p": 0.0, "q": 0.0, "r": 0.0}
    cases = [base]
    for name, h in STEPS.items():
        for sign in (1, -1):
            c = dict(base)
            if name in ("alpha", "beta"):
                c[name] += sign * h
            else:
                c.update(rates(aircraft, {name: sign * h}))
            cases.append(c)
    return cases


def central_differences(results: list[dict]) -> dict:
    """{(coefficient, variable): derivative} from the results of ``perturbations``."""
    out = {}
    for k, name in enumerate(STEPS):
        plus, minus = results[1 + 2 * k], results[2 + 2 * k]
        for coef, var in DERIVATIVES:
            if var == name:
                out[coef, var] = (plus[coef] - minus[coef]) / (2 * STEPS[name])
    return out


def tailless_runs(aircraft, cases, n_chord, n_span, trailing_legs=True):
    """Our coefficients for the cases, and the first result; ``trailing_legs=False``: the
    lattice's forces on its bound vortices alone, as AeroSandbox computes them."""
    conds = [tl.FlightCondition(speed=SPEED, altitude=0.0, **c) for c in cases]
    res = tl.solve(aircraft, conds, "vlm", n_chord=n_chord, n_span=n_span,
                   trailing_legs=trailing_legs)
    return [{k: getattr(r, OURS.get(k, k)) for k in COEFFICIENTS + ("CD",)} for r in res], res[0]


def wings_table():
    import aerosandbox.numpy as anp

    print("Wings (CL; CDi Trefftz for tailless, near-field for AeroSandbox)")
    print(f"{'case':<24} {'vortices':>8} {'tailless CL':>11} {'AeroSandbox CL':>14} "
          f"{'diff %':>7} {'tailless CDi':>12} {'ASB CDi':>9}")
    cases = (("elliptic AR 6.37, 5.71", elliptic_wing(), math.atan(0.1), 1, anp.linspace),
             ("delta AR 1, 10 deg", delta_wing(1.0), math.radians(10.0), 16, anp.cosspace))
    for label, ac, alpha, n_strips, spacing in cases:
        s = ac.surfaces[0]
        model = to_aerosandbox(ac, n_strips, spacing)
        base = {"alpha": alpha, "beta": 0.0, "p": 0.0, "q": 0.0, "r": 0.0}
        ours, res = tailless_runs(ac, [base], s.n_chord, s.n_span)
        theirs = aerosandbox_solve(model, s.n_chord, base)
        print(f"{label:<24} {res.mesh.n_panels:>8} {ours[0]['CL']:>11.4f} "
              f"{theirs['CL']:>14.4f} {100 * (ours[0]['CL'] / theirs['CL'] - 1):>+7.2f} "
              f"{res.CDi:>12.5f} {theirs['CD']:>9.5f}")


def ice101_table():
    import aerosandbox.numpy as anp

    ac = tl.ice101()
    alpha = math.radians(3.76)
    cases = perturbations(ac, alpha)
    print("\nICE 101 planform, alpha 3.76 deg: derivatives (per rad, per unit rate hat)")
    for target, n_chord, n_per_segment in ((1152, 12, 12), (3200, 20, 20)):
        counts = tl.get_fidelity("vlm").setup(ac, panels=target)
        n_c, n_s = counts.n_chord, counts.n_span
        model = to_aerosandbox(ac, n_per_segment, anp.cosspace)
        unshifted_model = to_aerosandbox(ac, n_per_segment, anp.cosspace, shift=False)
        t_ours, (ours, res) = best_of(lambda: tailless_runs(ac, cases, n_c, n_s))
        t_one, _ = best_of(lambda: tailless_runs(ac, cases[:1], n_c, n_s))
        bound, _ = tailless_runs(ac, cases, n_c, n_s, trailing_legs=False)
        t0 = time.perf_counter()
        theirs = [aerosandbox_solve(model, n_chord, c) for c in cases]
        t_theirs = time.perf_counter() - t0
        unshifted = [aerosandbox_solve(unshifted_model, n_chord, c) for c in cases]
        d_ours, d_bound, d_theirs, d_unshifted = (central_differences(x) for x in
                                                  (ours, bound, theirs, unshifted))
        print(f"\n{res.mesh.n_panels} vortices (tailless), "
              f"{model['strips'] * n_chord} (AeroSandbox); diff: bound vortices only - ASB")
        print(f"{'':<10} {'tailless':>10} {'bound only':>10} {'AeroSandbox':>11} {'diff':>9} "
              f"{'ASB unshifted':>13}")
        rows = [(k, ours[0][k], bound[0][k], theirs[0][k], unshifted[0][k]) for k in ("CL", "Cm")]
        rows += [(f"{c}_{v}", d_ours[c, v], d_bound[c, v], d_theirs[c, v], d_unshifted[c, v])
                 for c, v in DERIVATIVES]
        for label, a, a0, b, c in rows:
            print(f"{label:<10} {a:>10.4f} {a0:>10.4f} {b:>11.4f} {a0 - b:>+9.4f} {c:>13.4f}")
        print(f"time, one condition: tailless {t_one:.3f} s, AeroSandbox "
              f"{t_theirs / len(cases):.3f} s")
        print(f"time, {len(cases)} solves: tailless {t_ours:.3f} s, AeroSandbox {t_theirs:.3f} s")


def main():
    try:
        import aerosandbox
    except ImportError:
        print("AeroSandbox is not installed: pip install -e '.[compare]' (skipped)")
        return
    print(f"AeroSandbox {aerosandbox.__version__}")
    tl.solve(tl.ice101(), tl.FlightCondition(speed=SPEED, altitude=0.0), "vlm", n_chord=8,
             n_span=8)                                           # load the compiled kernels
    wings_table()
    ice101_table()


if __name__ == "__main__":
    main()
