"""The stability-derivative table (docs/conventions.md: per rad, per unit nondimensional rate).

Canonical storage is the stability axes of the reference condition (x along the projection of
the velocity on the symmetry plane, z down; fixed at the reference alpha0, as Etkin & Reid):
force components CX, CY, CZ and moments Cl, Cm, Cn, differentiated with respect to

    u (u^ = dV / V at constant alpha: the speed derivative), alpha, beta, p, q, r (p^ = p b/2V,
    q^ = q c/2V, r^ = r b/2V, stability-axis rates), alphadot, betadot (alphadot c/2V,
    betadot b/2V), mach, and every control (per rad).

Views: ``der["CL_alpha"]`` and ``der.stability`` give stability axes with the lift/drag forms
CL_x = -CZ_x, CD_x = -CX_x, except CL_alpha = -CZ_alpha - CD0 and CD_alpha = CL0 - CX_alpha
(Etkin & Reid sec. 4.4: the axes stay put while the wind turns). ``der.body`` gives the body
axes (x forward along the body): CX, CY, CZ, CA, CN, Cl, Cm, Cn with body-axis rates.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

from ..aero.diagnostics import SolverWarning
from ..errors import InputError
from ..geometry.aircraft import Reference

FORCES = ("CX", "CY", "CZ")
MOMENTS = ("Cl", "Cm", "Cn")
COEFFICIENTS = FORCES + MOMENTS
VARIABLES = ("u", "alpha", "beta", "p", "q", "r", "alphadot", "betadot", "mach")
BASE = ("CX", "CY", "CZ", "Cl", "Cm", "Cn", "CL", "CD")


def _rotate_outputs(d: dict, a: float, inverse: bool) -> dict:
    """Force and moment components between body and stability axes (rotation about y)."""
    c, s = math.cos(a), math.sin(a)
    s = -s if inverse else s
    out = dict(d)
    out["CX"], out["CZ"] = d["CX"] * c + d["CZ"] * s, -d["CX"] * s + d["CZ"] * c
    out["Cl"], out["Cn"] = d["Cl"] * c + d["Cn"] * s, -d["Cl"] * s + d["Cn"] * c
    return out


@dataclass(frozen=True)
class StabilityDerivatives:
    """Derivatives in the reference condition's stability axes (see module docstring).

    values: {(coefficient, variable): value}; base: reference coefficients (stability axes,
    with CL and CD); reference: Reference; alpha0 [rad]; controls: control names; missing: names
    of derivatives not available (zero); method, fidelity: how they were obtained; notes: the
    mesh and steps; warnings: the base solve's and the fidelity's caveats on its controls.
    """

    values: dict
    base: dict
    reference: Reference
    alpha0: float = 0.0
    controls: tuple[str, ...] = ()
    missing: tuple[str, ...] = ()
    method: str = ""
    fidelity: str = ""
    notes: dict = field(default_factory=dict)
    warnings: tuple[SolverWarning, ...] = ()

    # -- access ---------------------------------------------------------------------------
    @property
    def variables(self) -> tuple[str, ...]:
        return VARIABLES + self.controls

    def __getitem__(self, name: str) -> float:
        return self.stability[name] if "_" in name else self.base[name]

    def value(self, coefficient: str, variable: str) -> float:
        return self.values.get((coefficient, variable), 0.0)

    @property
    def stability(self) -> dict[str, float]:
        """Stability-axis derivatives by name, with the CL/CD forms."""
        out = {}
        cl0, cd0 = self.base.get("CL", 0.0), self.base.get("CD", 0.0)
        for var in self.variables:
            for coef in COEFFICIENTS:
                out[f"{coef}_{var}"] = self.value(coef, var)
            out[f"CL_{var}"] = -self.value("CZ", var) - (cd0 if var == "alpha" else 0.0)
            out[f"CD_{var}"] = -self.value("CX", var) + (cl0 if var == "alpha" else 0.0)
        return out

    @property
    def body(self) -> dict[str, float]:
        """Body-axis derivatives by name (rates about body axes), with CA = -CX, CN = -CZ."""
        a, c, s = self.alpha0, math.cos(self.alpha0), math.sin(self.alpha0)
        per_var = {}
        for var in self.variables:
            per_var[var] = _rotate_outputs({k: self.value(k, var) for k in COEFFICIENTS}, a,
                                           inverse=True)
        # body rates: d/dp = c d/dp_s - s d/dr_s, d/dr = s d/dp_s + c d/dr_s
        p_s, r_s = per_var["p"], per_var["r"]
        per_var["p"] = {k: c * p_s[k] - s * r_s[k] for k in COEFFICIENTS}
        per_var["r"] = {k: s * p_s[k] + c * r_s[k] for k in COEFFICIENTS}
        out = {}
        for var, d in per_var.items():
            for coef in COEFFICIENTS:
                out[f"{coef}_{var}"] = d[coef]
            out[f"CA_{var}"], out[f"CN_{var}"] = -d["CX"], -d["CZ"]
        return out

    def to_dict(self) -> dict:
        """Plain data: base coefficients, stability- and body-axis derivatives, metadata."""
        return {"base": dict(self.base), "stability": self.stability, "body": self.body,
                "alpha0_deg": math.degrees(self.alpha0), "controls": list(self.controls),
                "missing": list(self.missing), "method": self.method, "fidelity": self.fidelity,
                "reference": self.reference.model_dump(), "notes": dict(self.notes),
                "warnings": [w.to_dict() for w in self.warnings]}

    def to_dataframe(self):
        """Stability-axis derivatives as a pandas DataFrame (rows: coefficients, columns:
        variables); needs pandas."""
        try:
            import pandas as pd
        except ImportError:
            raise InputError("to_dataframe", "pandas", "pandas installed "
                             "(pip install pandas)") from None
        st = self.stability
        rows = ("CL", "CD") + COEFFICIENTS
        return pd.DataFrame([[st[f"{r}_{v}"] for v in self.variables] for r in rows],
                            index=rows, columns=self.variables)

    def table(self) -> str:
        """Text table in AVL's spirit: stability axes, then controls."""
        st = self.stability
        rows = ("CL", "CD", "CY", "Cl", "Cm", "Cn")
        out = [f"Stability-axis derivatives ({self.fidelity} {self.method}, alpha0 = "
               f"{math.degrees(self.alpha0):.3f} deg; per rad, rates p^ q^ r^ in stability axes)",
               "base: " + "  ".join(f"{k} = {self.base.get(k, 0.0):+.6f}" for k in BASE)]
        for group in (VARIABLES, self.controls):
            for start in range(0, len(group), 5):
                cols = group[start:start + 5]
                if not cols:
                    continue
                out.append(" " * 6 + "".join(f"{c:>16}" for c in cols))
                for r in rows:
                    out.append(f"{r:<6}" + "".join(f"{st[f'{r}_{c}']:>16.6f}" for c in cols))
        if self.missing:
            out.append("not available (zero): " + ", ".join(self.missing))
        for warning in self.warnings:
            out.append(f"warning: {warning}")
        return "\n".join(out)

    def __str__(self) -> str:
        return self.table()

    # -- construction -----------------------------------------------------------------------
    @classmethod
    def from_body(cls, derivatives: dict, base: dict, reference: Reference, alpha0: float,
                  **meta) -> "StabilityDerivatives":
        """From body-axis derivatives {variable: {coefficient: value}} (body-axis rates) and
        body-axis base coefficients (with CL, CD)."""
        c, s = math.cos(alpha0), math.sin(alpha0)
        rotated = {v: _rotate_outputs(d, alpha0, inverse=False) for v, d in derivatives.items()}
        if "p" in rotated and "r" in rotated:
            p_b, r_b = rotated["p"], rotated["r"]
            rotated["p"] = {k: c * p_b[k] + s * r_b[k] for k in COEFFICIENTS}
            rotated["r"] = {k: -s * p_b[k] + c * r_b[k] for k in COEFFICIENTS}
        values = {(k, v): float(d[k]) for v, d in rotated.items() for k in COEFFICIENTS}
        base_s = _rotate_outputs({k: base[k] for k in COEFFICIENTS}, alpha0, inverse=False)
        base_s.update(CL=base["CL"], CD=base["CD"])
        controls = tuple(v for v in derivatives if v not in VARIABLES)
        missing = tuple(f"C*_{v}" for v in VARIABLES if v not in derivatives)
        return cls(values, base_s, reference, alpha0, controls, missing, **meta)

    @classmethod
    def from_dict(cls, data: dict, reference: Reference, axes: str = "stability",
                  alpha0: float = 0.0, controls=()) -> "StabilityDerivatives":
        """From a textbook table: names ``<coefficient>_<variable>`` with coefficient CX, CY,
        CZ, Cl, Cm, Cn, or CL, CD (stability axes), or CA, CN (body axes); variables as in the
        module docstring plus the given ``controls``; base values CL, CD, Cm (or CX, CZ, ...).
        Missing entries are zero and listed in ``missing``."""
        if axes not in ("stability", "body"):
            raise InputError("axes", axes, "'stability' or 'body'")
        controls = tuple(controls)
        known = VARIABLES + controls
        given = dict(data)
        base = {k: float(given.pop(k)) for k in list(given) if "_" not in k}
        bad_base = [k for k in base if k not in BASE + ("CA", "CN")]
        if bad_base:
            raise InputError("base coefficient", bad_base[0], f"one of {', '.join(BASE)}")
        if "CA" in base:
            base["CX"] = -base.pop("CA")
        if "CN" in base:
            base["CZ"] = -base.pop("CN")
        cl0, cd0 = base.get("CL", 0.0), base.get("CD", 0.0)
        if axes == "stability":
            base.setdefault("CX", -cd0)
            base.setdefault("CZ", -cl0)
        table: dict = {v: {} for v in known}
        for name, value in given.items():
            coef, _, var = name.partition("_")
            if var not in known:
                raise InputError(f"derivative '{name}'", value,
                                 f"a variable among {', '.join(known)}")
            value = float(value)
            if coef in ("CL", "CD"):
                if axes != "stability":
                    raise InputError(f"derivative '{name}'", value, "CX/CZ (or CA/CN) names in "
                                     "body axes; CL and CD forms are stability-axis forms")
                target = "CZ" if coef == "CL" else "CX"
                if var == "alpha":
                    value = -value - cd0 if coef == "CL" else -value + cl0
                else:
                    value = -value
                coef = target
            elif coef in ("CA", "CN"):
                value, coef = -value, ("CX" if coef == "CA" else "CZ")
            elif coef not in COEFFICIENTS:
                raise InputError(f"derivative '{name}'", value,
                                 "a coefficient among CX, CY, CZ, Cl, Cm, Cn, CL, CD, CA, CN")
            if coef in table[var]:
                raise InputError(f"derivative '{name}'", value, "one entry per coefficient "
                                 "(it was also given in another form)")
            table[var][coef] = value
        missing = tuple(f"{c}_{v}" for v in known for c in COEFFICIENTS if c not in table[v])
        filled = {v: {c: table[v].get(c, 0.0) for c in COEFFICIENTS} for v in known}
        full_base = {k: base.get(k, 0.0) for k in BASE}
        if axes == "body":
            return cls.from_body(filled, full_base, reference, alpha0, method="given",
                                 fidelity="table").with_missing(missing)
        values = {(c, v): filled[v][c] for v in known for c in COEFFICIENTS}
        return cls(values, full_base, reference, alpha0, controls, missing, method="given",
                   fidelity="table")

    @classmethod
    def from_record(cls, record: dict) -> "StabilityDerivatives":
        """Rebuild from :meth:`to_dict` output (as stored by a study)."""
        controls = tuple(record["controls"])
        st = record["stability"]
        values = {(c, v): float(st[f"{c}_{v}"]) for v in VARIABLES + controls
                  for c in COEFFICIENTS}
        return cls(values, {k: float(v) for k, v in record["base"].items()},
                   Reference(**record["reference"]), math.radians(record["alpha0_deg"]),
                   controls, tuple(record["missing"]), record["method"], record["fidelity"],
                   dict(record["notes"]),
                   tuple(SolverWarning.from_dict(w) for w in record["warnings"]))

    def with_missing(self, missing) -> "StabilityDerivatives":
        return dataclasses.replace(self, missing=tuple(missing))

    def with_unsteady(self, other: "StabilityDerivatives") -> "StabilityDerivatives":
        """This table with its alphadot and betadot derivatives taken from ``other`` (a set at
        the same alpha0 with them, e.g. by forced oscillation at another fidelity), which its
        notes name ("unsteady": fidelity, method, k)."""
        unsteady = ("alphadot", "betadot")
        lacking = [f"C*_{v}" for v in unsteady if f"C*_{v}" in other.missing]
        if lacking or not math.isclose(self.alpha0, other.alpha0, abs_tol=1e-9):
            raise InputError("other", f"{other.fidelity} at alpha "
                             f"{math.degrees(other.alpha0):.4g} deg, missing {lacking}",
                             f"alpha-dot and beta-dot derivatives at alpha "
                             f"{math.degrees(self.alpha0):.4g} deg")
        values = {**self.values, **{(c, v): other.value(c, v) for v in unsteady
                                    for c in COEFFICIENTS}}
        source = {"fidelity": other.fidelity, "method": other.method,
                  "k": other.notes.get("dynamic", {}).get("k")}
        return dataclasses.replace(self, values=values,
                                   missing=tuple(m for m in self.missing
                                                 if m not in {f"C*_{v}" for v in unsteady}),
                                   notes={**self.notes, "unsteady": source})
