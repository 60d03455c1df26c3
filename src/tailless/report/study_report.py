"""The study report: index.html (self-contained: figures embedded, no scripts), report.md,
results.json, a CSV per table, the figures as PNG and the Table 2 surface as VTK."""

from __future__ import annotations

import base64
import dataclasses
import html
import io
import json
import math
import sys
import warnings
from dataclasses import dataclass
from datetime import datetime, timezone
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ..aero.potential.lift_check import LIFT_GAP  # noqa: E402
from ..aero.registry import get_fidelity  # noqa: E402
from ..derivatives.compute import control_caveats  # noqa: E402
from ..derivatives.fusion import (START, SWEEP_STARTS, fuse_adaptively,  # noqa: E402
                                  fuse_sweeps)
from ..derivatives.table import StabilityDerivatives  # noqa: E402
from ..dynamics.handling import DUTCH_ROLL, DUTCH_ROLL_L2, DUTCH_ROLL_L3, SP_ZETA  # noqa: E402
from ..dynamics.analysis import analyse  # noqa: E402
from ..dynamics.linear import MODEL_DERIVATIVES  # noqa: E402
from ..dynamics.modes import mode_shape  # noqa: E402
from ..atomic import json_safe, write_atomic  # noqa: E402
from ..geometry.aircraft import symmetric_pitch_controls  # noqa: E402
from ..io.mesh_files import write_mesh  # noqa: E402
from ..study.paper import PAPER, is_paper_aircraft, shows_paper  # noqa: E402
from ..study.plan import (DerivativeSet, DerivativeSweepPoint, EffectorPoint,  # noqa: E402
                          LevelPoint, SurfacePoint, SweepPoint)
from ..study.run import StudyResult  # noqa: E402
from ..tables import write_csv  # noqa: E402
from .planform import main_surface, mean_chord, planform_figure  # noqa: E402
from .render import lattice_figure, render_mesh  # noqa: E402
from ..version import __version__  # noqa: E402


class Report:
    """Collects tables and figures, then writes HTML and Markdown."""

    def __init__(self, out: Path, title: str):
        self.out, self.title = out, title
        self.blocks: list[tuple[str, object]] = []
        self.tables: dict[str, tuple[list, list]] = {}

    def text(self, markdown: str):
        self.blocks.append(("text", markdown))

    def heading(self, text: str):
        self.blocks.append(("heading", text))

    def table(self, name: str, caption: str, header: list, rows: list):
        self.tables[name] = (header, rows)
        self.blocks.append(("table", (name, caption)))
        write_csv(self.out / f"{name}.csv", header, rows)

    def figure(self, fig, name: str, caption: str):
        buffer = io.BytesIO()
        fig.savefig(buffer, format="png", dpi=100)
        write_atomic(self.out / f"{name}.png", buffer.getvalue())
        plt.close(fig)
        self.blocks.append(("figure", (name, caption)))

    def write(self):
        """report.md (its text with HTML's <, > and & escaped: an aircraft's name is the
        user's, and Markdown viewers pass HTML through) and index.html."""
        headings = [item for kind, item in self.blocks if kind == "heading"]
        md = [f"# {_md(self.title)}\n", "Contents: " + " · ".join(
            f"[{_md(h)}](#{_anchor(h)})" for h in headings) + "\n"]
        body = ["<nav><p>Contents: " + " · ".join(
            f'<a href="#{_anchor(h)}">{html.escape(h)}</a>' for h in headings) + "</p></nav>"]
        for kind, item in self.blocks:
            if kind == "heading":
                md.append(f"\n## {_md(item)}\n")
                body.append(f'<h2 id="{_anchor(item)}">{html.escape(item)}</h2>')
            elif kind == "text":
                md.append(_md(item) + "\n")
                body.append(f"<p>{html.escape(item)}</p>")
            elif kind == "table":
                name, caption = item
                header, rows = self.tables[name]
                md.append(f"**{_md(caption)}** (`{name}.csv`)\n")
                md.append("| " + " | ".join(_md(h) for h in header) + " |")
                md.append("|" + "---|" * len(header))
                md.extend("| " + " | ".join(_md(_fmt(v)) for v in r) + " |" for r in rows)
                md.append("")
                cells = "".join(f"<th>{html.escape(h)}</th>" for h in header)
                trs = "".join("<tr>" + "".join(f"<td>{html.escape(_fmt(v))}</td>" for v in r)
                              + "</tr>" for r in rows)
                body.append(f"<table><caption>{html.escape(caption)}</caption><tr>{cells}</tr>"
                            f"{trs}</table>")
            else:
                name, caption = item
                md.append(f"![{_md(caption)}]({name}.png)\n\n*{_md(caption)}*\n")
                data = base64.b64encode((self.out / f"{name}.png").read_bytes()).decode()
                body.append(f'<figure><img alt="{html.escape(name)}" '
                            f'src="data:image/png;base64,{data}"><figcaption>'
                            f'{html.escape(caption)}</figcaption></figure>')
        write_atomic(self.out / "report.md", "\n".join(md))
        style = ("body{font-family:sans-serif;max-width:1200px;margin:auto;padding:1em}"
                 "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;"
                 "padding:2px 6px;font-size:90%;text-align:right}caption{font-weight:bold;"
                 "text-align:left}img{max-width:100%}figcaption{font-style:italic}")
        write_atomic(
            self.out / "index.html",
            f"<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>"
            f"{html.escape(self.title)}</title><style>{style}</style></head><body>"
            f"<h1>{html.escape(self.title)}</h1>{''.join(body)}</body></html>")


def _anchor(heading: str) -> str:
    """The link target of a heading (GitHub's rule: lower case, spaces to '-', other
    punctuation dropped)."""
    return "".join(c for c in heading.lower().replace(" ", "-") if c.isalnum() or c in "-_")


def _md(text: str) -> str:
    """Text for report.md: HTML's special characters escaped, and a table's cell separator."""
    return html.escape(str(text), quote=False).replace("|", "\\|")


ZERO = 1e-10      # a table value this small is round-off of zero (printed "0")


def _fmt(v) -> str:
    """A table cell: numbers to four significant digits, round-off of zero (below ZERO) as
    0, "inf" for infinities, "-" for a value that does not exist (NaN: an infeasible trim's
    alpha); the CSV beside each table keeps every digit."""
    if isinstance(v, (float, np.floating)):
        if math.isinf(v):
            return "inf"
        if math.isnan(v):
            return "-"
        return "0" if abs(v) < ZERO else f"{v:.4g}"
    return str(v)


def _body(record_base: dict, alpha_deg: float) -> dict:
    """Body-axis CA, CN from a derivative record's stability-axis base."""
    a = math.radians(alpha_deg)
    cx = record_base["CX"] * math.cos(a) - record_base["CZ"] * math.sin(a)
    cz = record_base["CX"] * math.sin(a) + record_base["CZ"] * math.cos(a)
    return {"CA": -cx, "CN": -cz, "Cm": record_base["Cm"]}


def _solver_warnings(rep: Report, warnings_by_case: dict[str, tuple]) -> None:
    """The solvers' geometry warnings (wakes through surfaces, overlapping components, surfaces
    in a wake plane), each once with the cases that carried it; not the lift gaps (the mesh
    check) nor the control caveats (written with the control derivatives)."""
    seen: dict[str, list[str]] = {}
    for label, found in warnings_by_case.items():
        said = [w.message for w in found if w.code not in ("lift_gap", "control_caveat")]
        for text in dict.fromkeys(said):
            seen.setdefault(text, []).append(label)
    for text, labels in seen.items():
        where = ", ".join(labels[:4]) + (f" and {len(labels) - 4} more" if len(labels) > 4
                                          else "")
        rep.text(f"Solver warning ({len(labels)} case(s): {where}): {text}.")


def write_study_report(study: StudyResult, out: str | Path) -> Path:
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    ac, fid, t2, cfg = study.aircraft, study.fidelity, study.surface, study.config
    panels = _count(t2.settings)
    mesh_words = f"{fid} method, {panels} {_elements(fid)}"
    air, at = cfg.air.words(), cfg.surface_alpha
    rep = Report(out, f"tailless study: {ac.name}, {mesh_words}")
    paper = shows_paper(cfg, ac)
    rep.text(f"{cfg.title}: air {air} (where a condition gives none of its own), "
             f"{study.cases} cases, {study.elapsed_s:.1f} s. Coefficients in the conventions "
             f"of docs/conventions.md, moments about the c.g., {ac.reference.point} m. " +
             ("The paper's aircraft has its blended body; the built-in ICE 101 is a documented "
              "wing-only model, so differences are expected." if paper else
              f"The paper's numbers are its ICE 101's, not {ac.name}'s: they are left out, "
              "and the study file's conditions are the paper's, not this aircraft's flight "
              "envelope." if cfg.paper and not is_paper_aircraft(ac) else ""))
    written = datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    rep.text(f"tailless {__version__}, written {written}; command: "
             f"{' '.join(Path(sys.argv[0]).name if k == 0 else a for k, a in enumerate(sys.argv))}"
             f"; inputs: aircraft {ac.name!r}, study file {cfg.title!r} (all of it in "
             f"results.json), fidelity {fid}, solver options "
             f"{json.dumps(json_safe(study.options), default=str)}, category {study.category}.")
    solves = {case.label: r for case, r in _solves(study).items()}
    gaps = {k: r.diagnostics.checks["lift_gap"] for k, r in solves.items()
            if "lift_gap" in r.diagnostics.checks}
    if gaps:
        flagged = sorted((k for k in gaps if solves[k].diagnostics.has("lift_gap")),
                         key=lambda k: -abs(gaps[k]))
        listed = ", ".join(f"{k} ({100 * gaps[k]:+.1f} %)" for k in flagged[:6])
        more = f" and {len(flagged) - 6} more" if len(flagged) > 6 else ""
        loads = "pressure-integrated" if fid == "panel" else "surface loads'"
        rep.text(f"Mesh check: {len(flagged)} of {len(gaps)} solves have a {loads} "
                 f"CL more than {100 * LIFT_GAP:g} % (plus 1 - cos alpha) away "
                 "from the wake's Trefftz-plane CL" +
                 (f": {listed}{more}. The mesh does not resolve the flow there (thin leading "
                  "edges, deflected controls on few panels, joints of surfaces whose end "
                  "sections differ): refine it before trusting those numbers."
                  if flagged else "."))
    _solver_warnings(rep, _case_warnings(study))
    _aircraft_section(rep, study)

    rep.heading("Forces and moments")
    c = t2.coefficients
    rows = [[f"tailless {fid}", c.CN, c.CA, c.Cm]] + \
        [[f"Park et al. {k}", v["CN"], v["CA"], "-"] for k, v in PAPER["table2"].items()
         if paper]
    rep.table("forces", ("Paper Table 2: " if paper else "Forces and moments: ") +
              f"{air}, alpha {at:g} deg", ["method", "CN", "CA", "Cm"], rows)
    alphas = cfg.alpha_sweep_deg
    sweep = [study.sweep[a].coefficients for a in alphas]
    rep.table("alpha_sweep", f"alpha sweep, {air}", ["alpha deg", "CN", "CA", "Cm", "CL", "CD"],
              [[a, s.CN, s.CA, s.Cm, s.CL, s.CD] for a, s in zip(alphas, sweep)])
    fig, axes = plt.subplots(1, 3, figsize=(14, 4))
    for ax, key in zip(axes, ("CN", "CA", "Cm")):
        ax.plot(alphas, [getattr(s, key) for s in sweep], "o-", ms=3,
                label=f"tailless {fid}")
        if key in ("CN", "CA") and paper:
            for name, vals in PAPER["table2"].items():
                ax.plot([at], [vals[key]], "*", ms=9, label=f"Park et al. {name}")
        ax.set_xlabel("alpha [deg]")
        ax.set_ylabel(key)
        ax.grid(alpha=0.3)
    credible = _attached_limit(alphas, study.vortex_lift)
    if study.vortex_lift:
        for vortex, style, label in ((False, ":", "vortex lattice, attached"),
                                     (True, "--", "vortex lattice + Polhamus vortex lift")):
            axes[0].plot(alphas, [study.vortex_lift[vortex, a].coefficients.CN
                                  for a in alphas], style, label=label)
    if credible is not None:
        for ax in axes:
            ax.axvspan(credible, alphas[-1], color="gray", alpha=0.12)
    for ax, key in zip(axes, ("CN", "CA", "Cm")):
        ax.set_title(f"{key} against alpha", fontsize=9)
    axes[0].legend(fontsize=7)
    rep.figure(fig, "fig_alpha_sweep", "CN, CA, Cm against alpha" + (
               " (paper Fig. 22 quantities)" if paper else "") +
               f", {mesh_words}, {air}, beta 0" + ("; stars: the paper's Table 2" if paper
                                                  else "") + (
                   f"; shaded: beyond alpha {credible:g} deg, where the leading-edge vortex "
                   "adds more than " f"{100 * VORTEX_LIFT_SHARE:g} % to the attached normal "
                   "force" if credible is not None else ""))
    if study.vortex_lift:
        rep.text("Attached potential flow (the study's solves) is credible " + (
            f"up to about alpha {credible:g} deg on this planform: beyond it the Polhamus "
            "analogy's leading-edge vortex lift adds more than "
            f"{100 * VORTEX_LIFT_SHARE:g} % to the lattice's attached normal force, and the "
            "real flow separates from the leading edge (TN D-3767's deltas)."
            if credible is not None else
            f"over the whole sweep: the Polhamus analogy's vortex lift stays within "
            f"{100 * VORTEX_LIFT_SHARE:g} % of the lattice's attached normal force."))
    if t2.loading is not None:
        _loading_figure(rep, t2.loading, f"alpha {at:g} deg, {air}", mesh_words)

    rep.heading("Stability derivatives")
    dyn = study.analyses
    names = ["CL_alpha", "CD_alpha", "Cm_alpha", "CL_q", "Cm_q", "Cm_u", "CY_beta", "Cl_beta",
             "Cn_beta", "Cl_p", "Cn_p", "Cl_r", "Cn_r", "CY_p", "CY_r"]
    if paper:
        rep.text("The paper's Tables 8, 10 and 11 print derivatives whose units and signs "
                 "cannot be read back reliably from its text (e.g. dCN/dalpha = -0.038 at "
                 "trim), so they are not set beside ours here.")
    rep.table("conditions", "The conditions of the derivative sets and linear models",
              ["condition", "alpha deg", "beta deg", "air", "deflections deg", "mass kg"],
              [[n, math.degrees(d.condition.alpha), math.degrees(d.condition.beta),
                _air_words(d.condition), ", ".join(
                    f"{k} {math.degrees(v):.4g}" for k, v in d.condition.deflections.items())
                or "-", d.mass.mass] for n, d in dyn.items()])
    rep.table("derivatives", "Derivatives at each condition (stability axes, per rad and per "
              "unit p^ q^ r^)", ["derivative"] + list(dyn),
              [[n] + [d.derivatives[n] for d in dyn.values()] for n in names])
    controls = ac.control_names
    rep.table("control_derivatives", "Control derivatives (per rad) at each condition",
              ["derivative"] + list(dyn),
              [[f"{k}_{ctl}"] + [d.derivatives[f"{k}_{ctl}"] for d in dyn.values()]
               for ctl in controls for k in ("CL", "Cm", "Cl", "Cn")])
    _paired_controls_table(rep, study)
    caveats = control_caveats(ac, controls)
    if caveats:
        rep.text("Caveats at this fidelity: " + "; ".join(w.message for w in caveats) + ".")
    _cross_check_table(rep, study)
    if study.derivative_sweep:
        _derivative_sweep_figure(rep, study, f"{mesh_words}, {air}")
    if cfg.effectors and cfg.derivative_sweep_deg:
        _effector_figure(rep, study, f"{mesh_words}, {air}")
    else:
        rep.text("The study file deflects no effectors along a derivative sweep: no "
                 "control-effectiveness sweep.")
    _levels_table(rep, study)

    rep.heading("Trim, static stability, modes and handling qualities")
    rep.table("trim", "Trims of the study file's mass cases (symmetric pitch controls, level "
              "flight)", ["trim", "mass case", "air", "feasible", "alpha deg",
                          "pitch controls deg", "CL", "Cm", "reason"],
              [[name, cfg.trims[name].mass, cfg.trims[name].words(cfg.air), trim.feasible,
                math.degrees(trim.alpha),
                ", ".join(f"{k} {math.degrees(v):.3f}" for k, v in trim.deflections.items())
                or "-", trim.CL, trim.Cm, trim.reason or "-"]
               for name, trim in study.trims.items()])
    if paper:
        _paper_tables(rep, study)
    rep.table("static", "Static criteria and neutral point",
              ["condition", "criterion", "value", "requirement", "verdict"],
              [[n, c.name, c.value, c.requirement, c.verdict]
               for n, d in dyn.items() for c in d.static.criteria] +
              [[n, "neutral point x [m]", d.static.neutral_point_x, "", ""] for n, d in
               dyn.items()] +
              [[n, "static margin [MAC]", d.static.static_margin, "> 0",
                "stable" if d.static.static_margin > 0 else "unstable"] for n, d in
               dyn.items()])
    rows = []
    for n, d in dyn.items():
        for m in d.modes:
            rows.append([n, m.name, _eigenvalue(m), m.damping_ratio, m.natural_frequency, m.period,
                         m.time_to_half_or_double, "yes" if m.stable else
                         ("neutral" if m.neutral else "no"), m.note])
    balanced = [n for n, p in cfg.conditions.items() if p.mass == "balanced"]
    rep.text("Linear models in level flight about each condition's alpha" + (
        f"; at {', '.join(balanced)} the aircraft's mass and inertias are scaled so that "
        "weight equals lift there" + (" (the paper gives no mass)" if paper else "")
        if balanced else "") + "; masses: " +
        ", ".join(f"{n} {d.mass.mass:.4g} kg" for n, d in dyn.items()) + ". Moments about "
        "each mass case's c.g.; the thrust, along x through the c.g., balances the drag and "
        "does not change with speed (so the drag damps the phugoid, as in AVL's eigenmodes).")
    rep.table("modes", "Modes at each condition (level flight)",
              ["condition", "mode", "eigenvalue 1/s", "zeta", "omega_n rad/s", "period s",
               "t_half or t_double s", "stable", "note"], rows)
    trimmed = _first_trim(study)
    if trimmed is not None:
        _mode_shapes(rep, dyn[trimmed], trimmed)
    if paper:
        rep.table("paper_modes", "Modes reported by Park et al. (RANS derivatives; no mass "
                  "given)", ["condition", "reported"], [[k, v] for k, v in PAPER["modes"].items()])
    rep.table("handling", f"MIL-F-8785C Class IV, category {study.category}",
              ["condition", "item", "value", "level", "bound"],
              [[n, v.item, v.value, v.level_text, v.bound]
               for n, d in dyn.items() for v in d.handling])
    rep.figure(_eigenvalue_map({n: d.modes for n, d in dyn.items()}, study.category),
               "fig_eigenvalues",
               f"Eigenvalue map with MIL-F-8785C Class IV category {study.category} Level-1 "
               f"boundaries (short period and Dutch roll damping, Dutch roll zeta wn), "
               f"{mesh_words}")
    _dynamic_section(rep, study)
    _augmentation_section(rep, study)
    if t2.mesh is not None:
        write_mesh(t2.mesh, out / "surface_cp.vtp", {"Cp": t2.cp})
        path = render_mesh(t2.mesh, out / "fig_cp_tmp.png", t2.cp, "Cp",
                           f"Cp, {mesh_words}, {air}, alpha {at:g} deg")
        path.rename(out / "fig_cp.png")
        rep.blocks.append(("figure", ("fig_cp", f"The aircraft coloured by Cp at alpha "
                                                f"{at} deg, {mesh_words} (also "
                                                "surface_cp.vtp for ParaView)")))
    if t2.lattice is not None:
        rep.figure(lattice_figure(t2.lattice, t2.delta_cp, "delta Cp",
                                  f"The lattice, {mesh_words}, alpha {at:g} deg"),
                   "fig_lattice", f"The vortex lattice from above, each panel coloured by its "
                   f"loading delta Cp at alpha {at:g} deg, {mesh_words}")
    if t2.mesh is not None:
        rep.figure(_cp_cuts(t2.mesh, np.asarray(t2.cp)), "fig_cp_cuts",
                   f"Chordwise Cp of the upper and lower surfaces at {len(CUTS)} span stations, "
                   f"alpha {at:g} deg, {mesh_words} (the strip of panels nearest "
                   "each station)")
    summary = {"aircraft": ac.name, "study": cfg.model_dump(mode="json"), "fidelity": fid,
               "options": study.options, "elapsed_s": study.elapsed_s,
               "trims": {n: t.to_dict() for n, t in study.trims.items()},
               "cases": {case.label: {k: v for k, v in record.items()
                                      if k not in ("mesh", "lattice")}
                         for case, record in study.records.items()},
               "dynamics": {n: {"alpha_deg": math.degrees(d.condition.alpha),
                                "beta_deg": math.degrees(d.condition.beta),
                                "mass_kg": d.mass.mass,
                                "modes": [m.row() for m in d.modes],
                                "longitudinal": d.linear.longitudinal.to_dict(),
                                "lateral": d.linear.lateral.to_dict(),
                                "handling": [v.__dict__ for v in d.handling]}
                            for n, d in dyn.items()},
               "dynamic": {"fidelity": study.dynamic.fidelity,
                           "k": cfg.dynamic.k if cfg.dynamic else None,
                           "modes": {n: [m.row() for m in d.modes]
                                     for n, d in study.dynamic.analyses.items()}}}
    write_atomic(out / "results.json",
                 json.dumps(json_safe(summary), indent=1, default=str, allow_nan=False))
    rep.write()
    return out / "index.html"


def _paper_tables(rep: Report, study: StudyResult) -> None:
    """The paper's Tables 7 and 9 (coefficients at trim and climb) and 6 (static criteria at
    trim) beside ours."""
    dyn, rows = study.analyses, []
    for name, table in (("trim", "table7_trim_rans"), ("climb", "table9_climb_rans")):
        alpha_deg = math.degrees(dyn[name].condition.alpha)
        ours, theirs = _body(dyn[name].derivatives.base, alpha_deg), PAPER[table]
        rows.append([f"{name} (alpha {alpha_deg:.4g} deg) tailless", ours["CA"], ours["CN"],
                     ours["Cm"]])
        rows.append([f"{name} Park et al. RANS", theirs["CA"], theirs["CN"], theirs["Cm"]])
    rep.table("tables7_9", "Paper Tables 7 and 9: coefficients at trim and climb",
              ["case", "CA", "CN", "Cm"], rows)
    st = dyn["trim"].static
    rep.table("table6", "Paper Table 6: longitudinal static criteria at trim (alpha "
              f"{math.degrees(dyn['trim'].condition.alpha):.4g} deg)",
              ["method", "Cm at zero lift", "dCm/dalpha per rad", "dCm/dalpha per deg"],
              [[f"tailless {study.fidelity}", st.criteria[0].value, st.criteria[1].value,
                st.criteria[1].value * math.pi / 180]] +
              [[f"Park et al. {k}", v["Cm_zero_lift"], "-", v["Cm_alpha"]]
               for k, v in PAPER["table6"].items()])


def _first_trim(study: StudyResult) -> str | None:
    """The name of the study file's first feasible trim (None: none is)."""
    return next((n for n, t in study.trims.items() if t.feasible), None)


def _air_words(cond) -> str:
    """A condition's speed and air: 'V 102.1 m/s, rho 1.106 kg/m^3'."""
    return f"V {cond.V:.4g} m/s, M {cond.M:.4g}, rho {cond.rho:.4g} kg/m^3"


SHAPE_LABELLED = 0.1   # the smallest magnitude a phasor figure draws (of the largest, 1)


CUTS = (0.25, 0.5, 0.75)   # span stations of the chordwise Cp cuts, fractions of the semispan


def _cp_cuts(mesh, cp: np.ndarray):
    """Cp against x/c on the upper (normal up) and lower surfaces of the right wing at CUTS of
    its semispan: the panels of the strip nearest each station."""
    centres, normals = mesh.centroids, mesh.normals
    right = centres[:, 1] > 0
    semispan = float(centres[right, 1].max())
    fig, axes = plt.subplots(1, len(CUTS), figsize=(13, 4), squeeze=False)
    width = _strip_width(centres[right, 1])
    for ax, fraction in zip(axes[0], CUTS):
        target = fraction * semispan
        y = centres[right, 1][np.argmin(np.abs(centres[right, 1] - target))]   # its strip
        strip = right & (np.abs(centres[:, 1] - y) <= 0.25 * width)
        x = centres[strip, 0]
        chord = x.max() - x.min() if x.max() > x.min() else 1.0
        for side, style, label in ((normals[strip, 2] >= 0, "o-", "upper"),
                                   (normals[strip, 2] < 0, "s--", "lower")):
            order = np.argsort(x[side])
            ax.plot(((x[side] - x.min()) / chord)[order], cp[strip][side][order], style, ms=3,
                    label=label)
        ax.invert_yaxis()
        ax.set_xlabel("x/c (local)")
        ax.set_ylabel("Cp")
        ax.set_title(f"y = {y:.3g} m ({100 * fraction:g} % semispan)", fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    return fig


def _strip_width(y: np.ndarray) -> float:
    """The typical spanwise spacing of panel centroids at ``y`` (the median gap between the
    distinct stations)."""
    stations = np.unique(np.round(y, 9))
    return float(np.median(np.diff(stations))) if len(stations) > 1 else 0.0


def _aircraft_section(rep: Report, study: StudyResult) -> None:
    """The aircraft: reference data, mass, surfaces and controls in tables, and its planform
    with the controls, c.g., neutral point (at the first feasible trim, else the first
    condition) and MAC."""
    ac = study.aircraft
    rep.heading("The aircraft")
    ref, mass = ac.reference, ac.mass
    mac = mean_chord(main_surface(ac))
    rows = [["reference area S", ref.area, "m^2"], ["reference span b", ref.span, "m"],
            ["reference chord c", ref.chord, "m"],
            ["moment reference point (the c.g.)", _point(ref.point), "m"],
            [f"mean aerodynamic chord of {main_surface(ac).name}", mac.chord, "m"],
            ["its leading edge x, span station y", _point((mac.x, mac.y)), "m"]]
    if mass is not None:
        rows += [["mass", mass.mass, "kg"], ["c.g.", _point(mass.cg), "m"],
                 ["Ixx, Iyy, Izz, Ixz (body axes, about the c.g.)",
                  _point((mass.Ixx, mass.Iyy, mass.Izz, mass.Ixz)), "kg m^2"]]
    rep.table("aircraft", f"{ac.name}: reference data and mass properties (geometry axes: x "
              "aft, y right, z up)", ["quantity", "value", "unit"], rows)
    rep.table("surfaces", "Lifting surfaces", ["surface", "sections", "semispan m",
              "mirrored", "root chord m", "tip chord m"],
              [[s.name, len(s.sections), s.semispan, s.mirrored, s.sections[0].chord,
                s.sections[-1].chord] for s in ac.surfaces])
    rep.table("controls", "Controls (span coordinates along the surface; hinge chord "
              "fractions at the span ends)", ["control", "kind", "surface", "span m",
              "hinge", "side", "limits deg"],
              [[c.name, c.kind, c.surface, _point(c.span), _point(c.hinge), c.side,
                _point(np.degrees(c.limits))] for c in ac.controls])
    at = _first_trim(study) or next(iter(study.analyses), None)
    neutral = study.analyses[at].static.neutral_point_x if at else None
    rep.figure(planform_figure(ac, neutral), "fig_planform", "Planform from above with the "
               "controls, the c.g., the mean aerodynamic chord" + (
                   f" and the neutral point at {at} ({neutral:.4g} m)" if at else ""))


def control_pairs(aircraft) -> list[tuple[str, str]]:
    """(right, left) names of the controls that are each other's mirror images."""
    pairs = []
    for control in aircraft.controls:
        image = aircraft.mirror_control(control.name)
        if control.side == "right" and image is not None and (control.name, image) not in pairs:
            pairs.append((control.name, image))
    return pairs


def _paired_controls_table(rep: Report, study: StudyResult) -> None:
    """The mirrored controls' symmetric (both together: pitch) and antisymmetric (right +,
    left -: roll) combinations, as a tailless designer reads them."""
    pairs = control_pairs(study.aircraft)
    if not pairs:
        return
    dyn = study.analyses
    rows = []
    for right, left in pairs:
        stem = right.removesuffix("_right")
        for k in ("CL", "Cm"):
            rows.append([f"{k}_{stem} (both, pitch)"] + [
                d.derivatives[f"{k}_{right}"] + d.derivatives[f"{k}_{left}"]
                for d in dyn.values()])
        for k in ("CY", "Cl", "Cn"):
            rows.append([f"{k}_{stem} (right +, left -: roll)"] + [
                d.derivatives[f"{k}_{right}"] - d.derivatives[f"{k}_{left}"]
                for d in dyn.values()])
    rep.table("paired_control_derivatives", "Mirrored controls together (per rad of both): "
              "the symmetric combination's CL and Cm, the antisymmetric one's CY, Cl and Cn",
              ["derivative"] + list(dyn), rows)


def _point(values) -> str:
    """A tuple of numbers for a table cell, to four significant digits."""
    return "(" + ", ".join(f"{float(v):.4g}" for v in values) + ")"


def _mode_shapes(rep: Report, analysis, name: str) -> None:
    """The eigenvectors of the modes at the trim ``name``: a table and a phasor figure
    (nondimensional states, each mode's largest 1 at phase 0)."""
    modes = [m for m in analysis.modes if not m.neutral]
    shapes = {m.name + (f" {k}" if [x.name for x in modes].count(m.name) > 1 else ""):
              (m, mode_shape(m, analysis.linear)) for k, m in enumerate(modes)}
    rep.table("mode_shapes", f"Mode shapes at {name}: each nondimensional state's magnitude "
              "(the largest 1) and phase (deg, a state leading by a positive one)",
              ["mode", "state", "magnitude", "phase deg"],
              [[label, state, mag, phase] for label, (_, shape) in shapes.items()
               for state, (mag, phase) in shape.items()])
    fig, axes = plt.subplots(1, len(shapes), figsize=(3.2 * len(shapes), 3.6),
                             subplot_kw={"projection": "polar"}, squeeze=False)
    for ax, (label, (mode, shape)) in zip(axes[0], shapes.items()):
        for state, (mag, phase) in shape.items():
            if mag < SHAPE_LABELLED:     # too short to draw apart (the table has it)
                continue
            ax.annotate("", xy=(math.radians(phase), mag), xytext=(0.0, 0.0),
                        arrowprops={"arrowstyle": "->", "lw": 1.2})
            ax.text(math.radians(phase), mag + 0.12, state, fontsize=8, ha="center")
        ax.set_rmax(1.3)
        ax.set_rticks([0.5, 1.0])
        ax.set_title(f"{label}\n{_eigenvalue(mode)} 1/s", fontsize=8)
    fig.tight_layout()
    rep.figure(fig, "fig_mode_shapes", f"Phasors of the mode shapes at {name} (magnitude "
               "radially, phase as the angle from the largest state, counter-clockwise leading; "
               f"states below {SHAPE_LABELLED} of the largest not drawn)")


def _augmentation_section(rep: Report, study: StudyResult) -> None:
    """The LQR stability augmentation at the first feasible trim: loops, gains, open against
    closed modes, levels and margins."""
    at = study.augmentation.trim or "the trim"
    rep.heading(f"Stability augmentation at {at}")
    sas = study.augmentation.design
    if sas is None:
        rep.text(f"No stability augmentation: {study.augmentation.error}.")
        return
    rep.text("Linear-quadratic regulators (Bryson's weights) on the longitudinal and lateral "
             f"models at {at}, commanding Cm, and Cl and Cn, which the weighted "
             "pseudo-inverse of every control turns into deflections (flight_control/"
             "augmentation.py). Gains in moment coefficient per state unit (m/s, rad/s, rad); "
             "the command is minus the gain times the state.")
    rep.table("sas_loops", "Feedback loops and gains (LQR)", ["state", "to", "gain"],
              [[loop.state, loop.axis, loop.gain] for loop in sas.loops])
    rows = [["open", m.name, _eigenvalue(m), m.damping_ratio, m.natural_frequency]
            for m in sas.open_modes] + [["closed", m.name, _eigenvalue(m), m.damping_ratio,
                                         m.natural_frequency] for m in sas.closed_modes]
    rep.table("sas_modes", "Modes without and with the loops", ["loop", "mode",
              "eigenvalue 1/s", "zeta", "omega_n rad/s"], rows)
    rep.table("sas_levels", f"Closed-loop MIL-F-8785C Class IV, category {study.category}",
              ["item", "value", "level", "bound"],
              [[v.item, v.value, v.level_text, v.bound]
               for v in sas.levels])
    rep.table("sas_margins", "Stability margins, each loop broken at its actuator (first "
              "order, 20 rad/s), the others closed", ["channel", "gain margin dB",
              "phase margin deg", "gain crossover rad/s"],
              [[m.axis, m.gain_db, m.phase_deg, m.gain_crossover] for m in sas.margins])
    if study.augmentation.responses:
        _responses_figure(rep, study.augmentation.responses, at)


RESPONSE_PLOTS = {"pitch": (("q", "pitch rate q [deg/s]"), ("theta", "pitch angle theta [deg]")),
                  "roll": (("p", "roll rate p [deg/s]"), ("phi", "bank angle phi [deg]"))}


def _responses_figure(rep: Report, responses: dict, at: str) -> None:
    """Pitch and roll doublets of the linear model, open against closed loop."""
    inputs = [name for name in RESPONSE_PLOTS if (name, "open") in responses]
    fig, axes = plt.subplots(len(inputs), 2, figsize=(12, 3.6 * len(inputs)), squeeze=False)
    for row, name in zip(axes, inputs):
        for ax, (state, label) in zip(row, RESPONSE_PLOTS[name]):
            for loop, style in (("open", "--"), ("closed", "-")):
                run = responses[name, loop]
                ax.plot(run.time, np.degrees(run.states[state]), style, label=f"{loop} loop")
            gains = ", ".join(f"{g:+g} {n}" for n, g in responses[name, "open"].control.items())
            ax.set_title(f"{name} doublet ({gains})", fontsize=9)
            ax.set_xlabel("time [s]")
            ax.set_ylabel(label)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8)
    fig.tight_layout()
    rep.figure(fig, "fig_doublets", "Doublets of 1 deg, 0.5 s each way, on the linear model at "
               f"{at} without and with the LQR loops (python-control; small perturbations "
               "about the trimmed flight)")


DYNAMIC_DERIVATIVES = ("CL_alphadot", "Cm_alphadot", "CY_betadot", "Cl_betadot", "Cn_betadot")


def _dynamic_section(rep: Report, study: StudyResult) -> None:
    """The dynamic derivatives by forced oscillation, the modes without and with them, and the
    pitch damping against reduced frequency."""
    rep.heading("Dynamic derivatives (forced oscillation)")
    dynamic, fid, cfg = study.dynamic, study.fidelity, study.config
    if not dynamic.sets:
        rep.text(f"No dynamic derivatives ({dynamic.error}): the linear models have no "
                 "alpha-dot or beta-dot terms.")
        return
    words = (f"the {dynamic.fidelity} method's frequency-domain solve of small pitch, plunge, "
             f"roll, yaw and sideslip oscillations ({_elements_of(dynamic)})")
    rep.text(f"Alpha-dot and beta-dot derivatives by {words} at reduced frequency k = w c / 2V "
             f"= {cfg.dynamic.k:g}" + (" (the paper's short periods are k 0.02 to 0.07)"
                                       if shows_paper(cfg, study.aircraft) else "") +
             f"; the quasi-steady "
             f"derivatives of the linear models stay the study's ({fid} method). Pitch gives "
             "Cm_q + Cm_alphadot, plunge Cm_alphadot alone; 'Cm_q dynamic' is their difference, "
             f"beside the {fid} method's steady Cm_q.")
    sets = dynamic.sets
    rows = [[n] + [sets[c][n] for c in sets] for n in DYNAMIC_DERIVATIVES]
    rows.append(["Cm_q + Cm_alphadot"] + [sets[c].notes["dynamic"]["q_plus_alphadot"]["Cm"]
                                          for c in sets])
    rows.append(["Cm_q dynamic"] + [sets[c].notes["dynamic"]["q"]["Cm"] for c in sets])
    rows.append([f"Cm_q steady ({fid})"] + [study.derivative_sets[c]["Cm_q"] for c in sets])
    rep.table("dynamic_derivatives", f"Dynamic derivatives at k = {cfg.dynamic.k:g} (stability "
              "axes; per unit alphadot c/2V, betadot b/2V, q c/2V)", ["derivative"] + list(sets),
              rows)
    rows = []
    for name, with_terms in dynamic.analyses.items():
        for before, after in _paired(study.analyses[name].modes, with_terms.modes):
            rows.append([name] + _mode_cells(before) + _mode_cells(after))
    rep.table("modes_dynamic", "Modes without and with the alpha-dot and beta-dot terms (each "
              "mode beside the nearest root of the other model)",
              ["condition", "mode without", "eigenvalue without 1/s", "zeta without",
               "mode with", "eigenvalue with 1/s", "zeta with"], rows)
    ks = sorted(dynamic.sweep)
    notes = [dynamic.sweep[k].notes["dynamic"] for k in ks]
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.semilogx(ks, [n["q_plus_alphadot"]["Cm"] for n in notes], "o-",
                label="Cm_q + Cm_alphadot (pitch)")
    ax.semilogx(ks, [n["q"]["Cm"] for n in notes], "s-", label="Cm_q (pitch - plunge)")
    ax.semilogx(ks, [dynamic.sweep[k]["Cm_alphadot"] for k in ks], "^-",
                label="Cm_alphadot (plunge)")
    at = cfg.dynamic_sweep_condition
    ax.axhline(study.derivative_sets[at]["Cm_q"], color="gray", ls="--",
               label=f"Cm_q steady ({fid})")
    ax.set_xlabel("reduced frequency k = w c / 2V")
    ax.set_ylabel("per unit q c/2V or alphadot c/2V")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    alpha = math.degrees(study.analyses[at].condition.alpha)
    rep.figure(fig, "fig_pitch_damping", f"Pitch damping against reduced frequency at {at} "
               f"(alpha {alpha:.4g} deg, {_air_words(study.analyses[at].condition)}), by "
               f"{words}")


def _paired(without: list, with_terms: list) -> list[tuple]:
    """The modes of two models of one aircraft in pairs, each of ``without`` (in its order)
    with the nearest eigenvalue of the same motion (longitudinal, lateral) of ``with_terms``
    not taken yet (the terms can rename a mode: a short period split into real roots can join
    again); None on a side that has no mode left to pair."""
    left, pairs = list(with_terms), []
    for mode in without:
        same = [m for m in left if m.motion == mode.motion]
        nearest = min(same, key=lambda m: abs(m.eigenvalue - mode.eigenvalue)) if same else None
        if nearest is not None:
            left.remove(nearest)
        pairs.append((mode, nearest))
    return pairs + [(None, m) for m in left]   # a split pair counts as one mode, its joined
                                               # roots as two: the unmatched stand alone


def _mode_cells(mode) -> list:
    """A mode's name, eigenvalue and damping ratio for a table ("-" where there is none)."""
    if mode is None:
        return ["-", "-", "-"]
    return [mode.name, _eigenvalue(mode), mode.damping_ratio]


def _eigenvalue(mode) -> str:
    return f"{mode.eigenvalue.real:+.5f}{mode.eigenvalue.imag:+.5f}j"


def _elements_of(dynamic) -> str:
    """'N vortices' (or panels) of the dynamic derivatives' mesh."""
    any_set = next(iter(dynamic.sets.values()))
    return f"{any_set.notes['panels']} {_elements(dynamic.fidelity)}"


def _solves(study: StudyResult) -> dict:
    """The study's solves by case: the sweep, the surface solve and the effector solves."""
    return {**{SweepPoint(a): r for a, r in study.sweep.items()}, SurfacePoint(): study.surface,
            **{EffectorPoint(e, a): r for (e, a), r in study.effectors.items()}}


def _case_warnings(study: StudyResult) -> dict[str, tuple]:
    """Every case's typed warnings by its label (solves, derivative sets, the derivative
    sweep, the cross-check)."""
    out = {case.label: r.diagnostics.warnings for case, r in _solves(study).items()}
    out.update({DerivativeSet(n).label: d.warnings for n, d in study.derivative_sets.items()})
    out.update({DerivativeSweepPoint(a).label: d.warnings
                for a, d in study.derivative_sweep.items()})
    check = study.cross_check
    if check.derivatives is not None:
        out[f"{check.fidelity} cross-check"] = check.derivatives.warnings
    return out


def _count(settings: dict) -> int:
    """How many elements a solve's mesh had (panels, vortices or cells)."""
    return settings["panels"] if "panels" in settings else settings["cells"]


def _levels_table(rep: Report, study: StudyResult) -> None:
    """The study's forces at the surface alpha and effector increments at the levels alpha
    beside every cheaper fidelity's (and the paper's Table 2), with what they say of the
    spoilers' lift and the all-moving tips' yaw."""
    levels, fid, cfg = study.levels, study.fidelity, study.config
    effectors, at, deflection = cfg.effectors, cfg.surface_alpha, cfg.effector_deflection_deg
    cheaper = sorted({point.fidelity for point in levels.solves} - {fid},
                     key=lambda name: get_fidelity(name).level)
    for name, error in levels.errors.items():
        rep.text(f"The {name} method could not run beside the study's: {error}")
    if not cheaper:
        return
    columns = cheaper + [fid]

    def solve(level: str, effector: str, alpha: float):
        return levels.solves[LevelPoint(level, effector, alpha)]

    paper = shows_paper(cfg, study.aircraft)
    extra = [f"Park et al. {k}" for k in PAPER["table2"]] if paper else []
    rows = [[f"{key} at alpha {at:g} deg"] +
            [getattr(solve(level, "", at).coefficients, key) for level in columns] +
            ([PAPER["table2"][k][key] for k in PAPER["table2"]] if paper else [])
            for key in ("CN", "CA")]
    increments = {}
    for effector in effectors:
        for key in ("CL", "Cm", "Cl", "Cn"):
            values = [getattr(solve(level, effector, cfg.levels_alpha).coefficients, key)
                      - getattr(solve(level, "", cfg.levels_alpha).coefficients, key)
                      for level in columns]
            increments[(effector, key)] = dict(zip(columns, values))
            rows.append([f"{effector} {deflection:g} deg: delta {key}"] + values
                        + ["-"] * len(extra))
    rep.heading("Fidelities side by side")
    rep.table("fidelity_levels", f"The study's {fid} method beside the cheaper ones: forces "
              f"at alpha {at:g} deg" + (" (Table 2)" if paper else "") + " and the effectors' "
              f"{deflection:g}-deg increments at alpha {cfg.levels_alpha:g} deg "
              f"({cfg.air.words()}, beta 0; each at its study resolution)",
              ["quantity"] + columns + extra, rows)
    kinds = {c.name: c.kind for c in study.aircraft.controls}
    said = []
    for effector in effectors:
        if kinds.get(effector) == "spoiler":
            change = increments[(effector, "CL")]
            said.append(f"{effector} (spoiler) at {deflection:g} deg " + ", ".join(
                f"{'loses' if v < 0 else 'gains'} lift at {level} ({v:+.4f})"
                for level, v in change.items()))
        if kinds.get(effector) == "all_moving_tip":
            yaw = increments[(effector, "Cn")]
            said.append(f"{effector} (all-moving tip) yaws the nose " + ", ".join(
                f"{'right' if v > 0 else 'left'} at {level} (delta Cn {v:+.5f})"
                for level, v in yaw.items()))
    if said:
        rep.text("; ".join(said) + ". Potential flow has no separated wake behind a deflected "
                 "spoiler or tip; where the levels disagree in sign, the CFD level is the one "
                 "that models it.")
    fused = _fused_set(study)
    _tradeoff_table(rep, study, columns, fused)
    _fused_derivatives_table(rep, study, fused)
    _fused_sweep_table(rep, study)


TRADEOFF_DERIVATIVES = ("CL_alpha", "Cm_alpha", "CL_q", "Cm_q", "Cn_beta", "Cl_beta", "Cl_p",
                        "Cn_r")
TRADEOFF_MODES = ("short period", "Dutch roll", "roll subsidence")
TRADEOFF_FORCES = ("CL", "CD", "Cm")
TRADEOFF_DYNAMIC = ("CL_alphadot", "Cm_alphadot", "CY_betadot", "Cl_betadot", "Cn_betadot")


@dataclass(frozen=True)
class FusedSet:
    """The cheapest level's derivative sweep fused with a few of the study's sets: the
    ``derivatives`` at the cross-check condition (its notes: the CPU time, the cheap mesh),
    the ``cheap`` level's name and the study's ``points`` [deg] it used."""

    derivatives: StabilityDerivatives
    cheap: str
    points: list[float]

    @property
    def label(self) -> str:
        return f"{self.cheap} fused"


def _fused_set(study: StudyResult) -> FusedSet | None:
    """The cheapest level's sweep fused along alpha with a quarter (at least START) of the
    study's derivative sweep, at the cross-check condition: the derivatives the linear model
    reads, CL, CD and Cm; the rest (the controls: the sweeps have none; the dynamic
    derivatives) the cheapest level's own set's there; its time is what the cheap sweep, that
    set and the study's sets used took; none without a cheaper level or enough alphas."""
    sweeps, fid, cfg = study.levels.sweeps, study.fidelity, study.config
    cheap = next((lv for lv in sweeps if lv != fid), None)
    alphas = list(cfg.derivative_sweep_deg)
    if cheap is None or len(alphas) < START + 1 or fid not in study.levels.derivatives:
        return None
    alpha = math.degrees(study.analyses[cfg.cross_check_condition].condition.alpha)
    alone = study.levels.derivatives[cheap]
    fused, chosen = fuse_sweeps(sweeps[cheap], study.derivative_sweep, alpha,
                                max(START, len(alphas) // 4), alone, MODEL_DERIVATIVES,
                                ("CL", "CD", "Cm"))
    used = [*sweeps[cheap].values(), alone, *(study.derivative_sweep[a] for a in chosen)]
    notes = {k: sum(d.notes.get(k, math.nan) for d in used) for k in ("elapsed_s", "cpu_s")}
    notes["panels"] = alone.notes["panels"]
    return FusedSet(dataclasses.replace(fused, notes=notes), cheap, chosen)


def _tradeoff_table(rep: Report, study: StudyResult, columns: list[str],
                    fused: FusedSet | None) -> None:
    """The paper's trade-off, measured: each level's wall time and its derivatives, modes and
    handling-quality levels at the cross-check condition (the study's mass there) beside the
    study's, with their deviation from the study's level (the dearest run), and the same of
    the ``fused`` set."""
    sets, fid, at = study.levels.derivatives, study.fidelity, study.config.cross_check_condition
    if fid not in sets or len(sets) < 2:
        return
    sets = {**sets, **({fused.label: fused.derivatives} if fused else {})}
    columns = columns + ([fused.label] if fused else [])
    elements = {lv: _elements(lv) for lv in columns if lv in study.levels.derivatives}
    if fused:
        elements[fused.label] = elements[fused.cheap]
    mine = study.analyses[at]
    with warnings.catch_warnings():   # a cheaper level's lift does not balance that mass:
        warnings.simplefilter("ignore", UserWarning)       # the caption says so
        analyses = {level: analyse(sets[level], mine.mass, mine.condition,
                                   category=study.category, cg_x=mine.mass.cg[0])
                    for level in columns if level in sets}
    levels = list(analyses)

    def row(name: str, values: dict) -> list:
        ours = values[fid]
        out = [name]
        for level in levels:
            out.append(values[level])
            if level != fid:
                out.append(_deviation(values[level], ours))
        return out
    rows = [row(f"{clock} s", {lv: sets[lv].notes.get(key, math.nan) for lv in levels})
            for clock, key in (("wall time", "elapsed_s"), ("CPU time", "cpu_s"))]
    rows.append(row(f"mesh ({'/'.join(elements[lv] for lv in levels)})",
                    {lv: float(sets[lv].notes["panels"]) for lv in levels}))
    rows += [row(n, {lv: sets[lv][n] for lv in levels})
             for n in TRADEOFF_FORCES + TRADEOFF_DERIVATIVES]
    pitch = symmetric_pitch_controls(study.aircraft) or {}
    if pitch:
        rows.append(row("Cm per rad of the pitch controls together", {
            lv: sum(g * sets[lv][f"Cm_{c}"] for c, g in pitch.items()) for lv in levels}))
    dynamic = dict(study.levels.dynamic)
    if fused and fused.cheap in dynamic:      # the fused set's: the cheap level's
        dynamic[fused.label] = dynamic[fused.cheap]
    if fid in dynamic and len(dynamic) > 1:   # "-": a level without
        rows.append(row("dynamic derivatives: wall time s", {
            lv: dynamic[lv].notes.get("elapsed_s", math.nan) if lv in dynamic else "-"
            for lv in levels}))
        rows += [row(n, {lv: dynamic[lv][n] if lv in dynamic else "-" for lv in levels})
                 for n in TRADEOFF_DYNAMIC]
    for mode in TRADEOFF_MODES:
        found = {lv: next((m for m in analyses[lv].modes if m.name == mode), None)
                 for lv in levels}
        if all(m is not None for m in found.values()):   # a split pair: its roots, not compared
            rows.append(row(f"{mode} omega_n rad/s", {lv: _split_or(m, m.natural_frequency)
                                                      for lv, m in found.items()}))
            rows.append(row(f"{mode} zeta", {lv: _split_or(m, m.damping_ratio)
                                             for lv, m in found.items()}))
    study_levels = {v.item: v.level_text for v in analyses[fid].handling}
    rows.append(["handling-quality items at another level than the study's"] + [
        v for lv in levels for v in ([sum(x.level_text != study_levels.get(x.item)
                                          for x in analyses[lv].handling)] +
                                     ([] if lv == fid else ["-"]))])
    header = ["quantity"] + [h for lv in levels
                             for h in ([lv] + ([f"{lv} off %"] if lv != fid else []))]
    rep.table("fidelity_tradeoff", f"The trade-off between the levels, measured at {at} "
              f"(alpha {math.degrees(mine.condition.alpha):.4g} deg, the study's mass there): "
              "each level's full derivative set (wall and CPU time on this machine, the CPU "
              "time an engine's ranks' too), the modes and "
              "handling-quality levels it gives (the modes of its derivatives, as the paper "
              "compares them, though its lift need not balance that mass), and its deviation "
              f"in % of the study's {fid} method (the dearest level run)" + (
                  f"; {fused.label}: the {fused.cheap} method's derivative sweep fused with "
                  f"the {fid} method's sets at alpha "
                  + ", ".join(f"{a:g}" for a in fused.points) + " deg (its controls the "
                  f"{fused.cheap} method's, and so are its dynamic derivatives; its time "
                  "both sweeps' sets used)" if fused else "")
              + (f"; the dynamic derivatives at k {study.config.dynamic.k:g}, each level's "
                 "frequency-domain solve" if len(study.levels.dynamic) > 1 else ""),
              header, rows)


def _fused_derivatives_table(rep: Report, study: StudyResult, fused: FusedSet | None) -> None:
    """The flow derivatives at the cross-check condition by the cheapest level alone and
    ``fused``, beside the study's own set there: values, deviations, cost."""
    if fused is None:
        return
    fid, cheap, cfg = study.fidelity, fused.cheap, study.config
    at = cfg.cross_check_condition
    alpha = math.degrees(study.analyses[at].condition.alpha)
    ours, alone, joined = (study.derivative_sets[at], study.levels.derivatives[cheap],
                           fused.derivatives)
    rows = [[n, alone[n], joined[n], ours[n], _deviation(alone[n], ours[n]),
             _deviation(joined[n], ours[n])] for n in TRADEOFF_DERIVATIVES]
    rows.append([f"wall time s ({cheap} sweep and set + {len(fused.points)} {fid} sets)",
                 alone.notes.get("elapsed_s", math.nan), joined.notes["elapsed_s"],
                 ours.notes.get("elapsed_s", math.nan), "-", "-"])
    points = ", ".join(f"{a:g}" for a in fused.points)
    rep.table("fidelity_fused_derivatives", f"Flow derivatives at {at} (alpha {alpha:.4g} "
              f"deg): the {cheap} method alone, its derivative sweep "
              f"({len(cfg.derivative_sweep_deg)} alphas) fused with the {fid} method's sets "
              f"at alpha {points} deg (co-kriging along alpha, between the sweep's points: "
              f"the fused model holds the whole sweep's range), and the {fid} method's own "
              f"set there; deviations in % of the {fid} method's",
              ["derivative", f"{cheap} alone", f"{cheap} fused", fid, f"{cheap} alone off %",
               f"{cheap} fused off %"], rows)


FUSED_TO_DEG = 20.0   # the fused sweep is judged up to this alpha (issue 21's test)


def _fused_sweep_table(rep: Report, study: StudyResult) -> None:
    """CN and Cm along the alpha sweep (to FUSED_TO_DEG) by the lattice (attached, and with
    the Polhamus vortex lift), each alone and fused with a quarter of the study's own sweep
    points (co-kriging, the points chosen where it was least certain), beside the study's
    whole sweep: each one's largest deviation from it and its CPU time."""
    fid, lattice = study.fidelity, study.vortex_lift
    alphas = [a for a in study.config.alpha_sweep_deg if a <= FUSED_TO_DEG]
    budget = len(alphas) // 4
    if fid == "vlm" or not lattice or budget < START:
        return
    ours = {k: np.array([getattr(study.sweep[a].coefficients, k) for a in alphas])
            for k in ("CN", "Cm")}
    levels = {"vlm (attached)": False, "vlm + vortex lift": True}
    rows = []
    for name, vortex in levels.items():
        cheap = np.column_stack([[getattr(lattice[vortex, a].coefficients, k) for a in alphas]
                                 for k in ours])
        cost = sum(lattice[vortex, a].cpu_seconds for a in alphas)
        rows.append([name, 0, cost] + [_largest_deviation(cheap[:, j], ours[k])
                                       for j, k in enumerate(ours)])
        models, chosen = fuse_adaptively(np.array(alphas), lambda _: cheap,
                                         lambda x: [ours[k][alphas.index(x[0])] for k in ours],
                                         budget, starts=SWEEP_STARTS)
        rows.append([f"{name} fused with {fid} at "
                     + ", ".join(f"{alphas[j]:g}" for j in chosen) + " deg", len(chosen),
                     cost + sum(study.sweep[alphas[j]].cpu_seconds for j in chosen)] +
                    [_largest_deviation(m.predict(np.array(alphas))[0], ours[k])
                     for m, k in zip(models, ours)])
    rows.append([f"{fid} (the study's sweep)", len(alphas),
                 sum(study.sweep[a].cpu_seconds for a in alphas), 0.0, 0.0])
    rep.table("fidelity_fusion", f"CN and Cm along alpha {alphas[0]:g} to {alphas[-1]:g} deg "
              f"by each level, and by the lattice fused with a quarter of the {fid} points "
              f"(smt's co-kriging): the {fid} points each used, CPU seconds, and the largest "
              f"deviation from the {fid} sweep in % of its largest |value|",
              ["model", f"{fid} points", "CPU s", "CN largest deviation %",
               "Cm largest deviation %"], rows)


def _largest_deviation(values: np.ndarray, reference: np.ndarray) -> float:
    """The largest |values - reference| in % of the largest |reference|."""
    return float(100 * np.max(np.abs(values - reference)) / np.max(np.abs(reference)))


def _split_or(mode, value: float):
    """``value``, or for a mode split into two real roots the roots in words."""
    if mode.partner is None:
        return value
    return f"split: {mode.eigenvalue.real:+.4g}, {complex(mode.partner).real:+.4g}"


def _deviation(value, reference):
    """100 (value - reference) / |reference|, or "-" where the reference is near zero or
    either is not a number (a split mode's roots)."""
    if isinstance(value, str) or isinstance(reference, str) or abs(reference) < NEAR_ZERO \
            or not math.isfinite(value):
        return "-"
    return 100.0 * (value - reference) / abs(reference)


def _elements(fidelity: str) -> str:
    """What a fidelity's mesh is counted in."""
    return get_fidelity(fidelity).elements


CROSS_CHECK_DERIVATIVES = ("CL_alpha", "Cm_alpha", "CL_q", "Cm_q", "CY_beta", "Cl_beta",
                           "Cn_beta", "Cl_p", "Cn_p", "Cl_r", "Cn_r")


VORTEX_LIFT_SHARE = 0.10   # vortex lift beyond this share of attached CN: not attached (choice)


def _attached_limit(alphas, vortex_lift: dict) -> float | None:
    """The first of ``alphas`` [deg] where the lattice's CN with vortex lift exceeds its
    attached CN by more than VORTEX_LIFT_SHARE (of a positive attached CN); None where it
    never does (or there is no such sweep)."""
    for a in alphas:
        if (False, a) in vortex_lift:
            attached = vortex_lift[False, a].coefficients.CN
            extra = vortex_lift[True, a].coefficients.CN - attached
            if attached > 0 and extra > VORTEX_LIFT_SHARE * attached:
                return a
    return None


NEAR_ZERO = 0.01   # a derivative below this is compared by its absolute difference (a choice)


def _cross_check_table(rep: Report, study: StudyResult) -> None:
    """The study's flow derivatives at the cross-check condition beside the other
    fidelity's."""
    fid, check, at = study.fidelity, study.cross_check, study.config.cross_check_condition
    other, alpha = check.fidelity, math.degrees(study.analyses[at].condition.alpha)
    if check.derivatives is None:
        rep.text(f"Fidelity cross-check: none ({check.error})." if other is None else
                 f"Fidelity cross-check: the {other} method could not run on this aircraft "
                 f"({check.error}).")
        return
    ours, theirs = study.derivative_sets[at], check.derivatives
    rows = []
    for n in CROSS_CHECK_DERIVATIVES:
        larger = max(abs(ours[n]), abs(theirs[n]))
        rows.append([n, ours[n], theirs[n], theirs[n] - ours[n],
                     100 * (theirs[n] - ours[n]) / larger if larger >= NEAR_ZERO else "-"])
    rep.table("fidelity_cross_check", f"Fidelity cross-check at {at} (alpha "
              f"{alpha:.4g} deg): the study's {fid} method beside the {other} method "
              f"({check.panels} {_elements(other)}); the difference in % of the larger "
              f"where that is at least {NEAR_ZERO} (per rad or unit rate), else only absolute",
              ["derivative", fid, other, f"{other} - {fid}", "% of the larger"], rows)
    if get_fidelity(fid).capabilities.external or get_fidelity(other).capabilities.external:
        return
    rep.text("The two potential-flow methods model different surfaces and converge "
             "differently. The panel method has the sections' thickness, so its sideslip "
             "derivatives carry the thick centre section's destabilizing (Munk) yaw moment and "
             "side force, which the lattice's camber surface cannot have: a difference in "
             "Cn_beta or Cl_beta between them is mostly that, and persists on finer meshes. "
             "The panel method's lift, moments and rate derivatives converge at first order in "
             "chordwise panels (benchmarks/panel_convergence.py: an A = 20 wing's Cm_q at 24 "
             "panels a side is 6.9 % short of its value at 96), so a difference in CL_q or "
             "Cm_q shrinks with a finer panel mesh.")


def _loading_figure(rep: Report, loading: dict, where: str, mesh_words: str) -> None:
    """Spanwise local cl and c cl / c_ref of the wake strips at the surface solve (``where``:
    its alpha and air in words)."""
    order = np.argsort(loading["y"])
    y = np.asarray(loading["y"])[order]
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.plot(y, np.asarray(loading["cl"])[order], "o-", ms=3, label="local cl")
    ax.plot(y, np.asarray(loading["c_cl_cref"])[order], "s-", ms=3, label="c cl / c_ref")
    ax.set_xlabel("y [m]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    rep.figure(fig, "fig_loading", f"Spanwise loading at {where} "
               f"(wake strips, Trefftz plane), {mesh_words}: where the local cl peaks, a wing "
               "stalls first")


def _derivative_sweep_figure(rep: Report, study: StudyResult, words: str) -> None:
    """Six flow derivatives against alpha along the derivative sweep."""
    alphas = study.config.derivative_sweep_deg
    sweep_der = [study.derivative_sweep[a] for a in alphas]
    fig, axes = plt.subplots(2, 3, figsize=(14, 7))
    for ax, name in zip(axes.ravel(), ("CL_alpha", "Cm_alpha", "Cm_q", "Cl_beta", "Cn_beta",
                                       "Cl_p")):
        ax.plot(alphas, [d[name] for d in sweep_der], "o-", ms=3)
        ax.set_title(name)
        ax.set_xlabel("alpha [deg]")
        ax.set_ylabel(f"{name} [per rad or unit rate]")
        ax.grid(alpha=0.3)
    fig.tight_layout()
    rep.figure(fig, "fig_derivatives", "Derivatives against alpha (" + (
        "exact linear sensitivities" if sweep_der[0].method == "linear" else
        "central differences") + f"), {words}")


def _effector_figure(rep: Report, study: StudyResult, words: str) -> None:
    """Change of CL, Cm, Cl, Cn for the effector deflections against alpha."""
    cfg = study.config
    fig, axes = plt.subplots(1, 4, figsize=(16, 4))
    for effector in cfg.effectors:
        deltas = []
        for a in cfg.derivative_sweep_deg:
            on = study.effectors[(effector, a)].coefficients
            off = study.effectors[("", a)].coefficients
            deltas.append({k: getattr(on, k) - getattr(off, k) for k in ("CL", "Cm", "Cl",
                                                                         "Cn")})
        for ax, key in zip(axes, ("CL", "Cm", "Cl", "Cn")):
            ax.plot(cfg.derivative_sweep_deg, [d[key] for d in deltas], "o-", ms=3,
                    label=effector)
            ax.set_title(f"delta {key}")
            ax.set_xlabel("alpha [deg]")
            ax.set_ylabel(f"delta {key} (deflected - clean)")
            ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    rep.figure(fig, "fig_controls", f"Control effectiveness: change of CL, Cm, Cl, Cn for a "
               f"{cfg.effector_deflection_deg:g}-deg deflection of {', '.join(cfg.effectors)}, "
               f"{words} (potential flow: see the caveats under the control derivatives)")


MODE_MARKERS = {"short period": "o", "phugoid": "s", "Dutch roll": "D", "roll subsidence": "v",
                "spiral": "^", "coupled roll-spiral": "P"}


def _eigenvalue_map(modes: dict, category: str):
    """Every condition's eigenvalues (``modes``: condition name -> its modes; both roots of a
    split pair), longitudinal and lateral apart, each framed to show its roots: a colour per
    condition, a marker per mode, with the category's Level 1-3 damping rays (short period;
    Dutch roll) and the Dutch roll's zeta wn lines (MIL-F-8785C, dynamics/handling.py)."""
    fig, axes = plt.subplots(1, 2, figsize=(13, 6))
    colours = dict(zip(modes, plt.get_cmap("tab10").colors))
    sp = SP_ZETA[category]
    dr = (DUTCH_ROLL[category], DUTCH_ROLL_L2, DUTCH_ROLL_L3)
    bounds = {"longitudinal": [(sp[k][0], "--", f"zeta {sp[k][0]} (SP L{k + 1})")
                               for k in range(3)],
              "lateral": [(dr[k][0], ":", f"zeta {dr[k][0]} (DR L{k + 1})") for k in range(2)]}
    for ax, motion in zip(axes, ("longitudinal", "lateral")):
        every = []
        for n, found in modes.items():
            for m in found:
                if m.motion != motion or m.neutral:
                    continue
                ev = [m.eigenvalue] + ([complex(m.partner)] if m.partner is not None else [])
                ev = np.array(ev + [e.conjugate() for e in ev if abs(e.imag) > 1e-12])
                every.extend(ev)
                ax.plot(ev.real, ev.imag, MODE_MARKERS.get(m.name, "x"), color=colours[n],
                        ms=7, mfc="none" if m.name not in MODE_MARKERS else colours[n])
        every = np.array(every + [-2.5 + 2.5j, 1.0], dtype=complex)   # at least this frame
        lim = 1.1 * max(np.abs(every.real).max(), np.abs(every.imag).max())
        for zeta, style, text in bounds[motion]:
            s, w = -zeta * lim, math.sqrt(1 - zeta**2) * lim
            ax.plot([0, s], [0, w], style, color="gray", lw=0.9)
            ax.plot([0, s], [0, -w], style, color="gray", lw=0.9)
            ax.text(s, w, text, fontsize=7)
        if motion == "lateral":
            for k, (_, zeta_wn, _) in enumerate(dr[:2]):
                ax.axvline(-zeta_wn, color="gray", lw=0.8, ls="-." if k else "-")
                ax.text(-zeta_wn, -lim * 0.9, f"zeta wn {zeta_wn} (DR L{k + 1})", fontsize=7,
                        rotation=90)
        ax.axvline(0.0, color="k", lw=0.8)
        ax.set_xlim(-lim, 1.1 * every.real.max())
        ax.set_ylim(-lim, lim)
        ax.set_xlabel("real part [1/s]")
        ax.set_ylabel("imaginary part [rad/s]")
        ax.set_title(f"{motion} modes, MIL-F-8785C category {category} bounds", fontsize=9)
        ax.grid(alpha=0.3)
        names = [n for n in MODE_MARKERS if any(m.name == n and m.motion == motion
                                                for found in modes.values() for m in found)]
        handles = [plt.Line2D([], [], ls="", marker=MODE_MARKERS[n], color="k", label=n)
                   for n in names]
        handles += [plt.Line2D([], [], ls="", marker="o", color=c, label=n)
                    for n, c in colours.items()]
        ax.legend(handles=handles, fontsize=7)
    fig.tight_layout()
    return fig
