"""Modes of the linear model: eigenvalues, eigenvectors, and names read from the eigenvectors.

Each eigenvalue (a complex pair counted once) becomes a Mode with damping ratio, natural and
damped frequency, period, time to half (stable) or double (unstable) amplitude. Names come from
the eigenvector content in nondimensional form (u/V, alpha = w/V, q c/2V, theta; beta = v/V,
p b/2V, r b/2V, phi):

* longitudinal: the speed fraction |u/V| / (|u/V| + |alpha|) separates the phugoid (speed and
  attitude at nearly constant alpha, fraction > 0.5) from the short period (alpha and pitch
  rate). Real roots (an over-damped short period, an aperiodic phugoid) are named the same way;
  a pair of them of opposite sign is a divergence (no damping ratio: zeta -1, as its unstable
  root).
* lateral: psi gives a zero root ("heading", neutral). An oscillatory pair with sideslip
  |beta| > 0.15 |phi| is the Dutch roll; an oscillatory pair with little sideslip is the
  coupled roll-spiral mode; real roots: the larger |lambda| with roll content is the roll
  subsidence, the smaller the spiral.

When the content does not settle a name (two candidates for one name, or fractions near the
boundary), the name says "unclassified" and ``note`` says why: a mode is never given a wrong
name silently.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Mode:
    """One mode. eigenvalue [1/s]; eigenvector (states of its block); name; note."""

    name: str
    eigenvalue: complex
    eigenvector: np.ndarray
    motion: str
    note: str = ""
    partner: complex | None = None   # the second real root of a mode split in two

    @property
    def oscillatory(self) -> bool:
        return abs(self.eigenvalue.imag) > 1e-12

    @property
    def divergence(self) -> bool:
        """A pair of real roots of opposite sign: lambda^2 + 2 zeta wn lambda + wn^2 with
        wn^2 = l1 l2 < 0, no damping ratio; the unstable root governs (a saddle)."""
        return self.partner is not None and self.eigenvalue.real * self.partner.real < 0

    @property
    def natural_frequency(self) -> float:
        """omega_n = |lambda| [rad/s]; sqrt(l1 l2) for a pair of real roots of one sign; the
        unstable root's |lambda| for a divergence."""
        if self.divergence:
            return max(self.eigenvalue.real, self.partner.real)
        if self.partner is not None:
            return math.sqrt(self.eigenvalue.real * self.partner.real)
        return abs(self.eigenvalue)

    @property
    def damping_ratio(self) -> float:
        """zeta = -Re(lambda) / |lambda| (a single real root: +1 stable, -1 unstable); for a
        pair of real roots l1, l2 of one sign, of lambda^2 + 2 zeta wn lambda + wn^2:
        -(l1 + l2) / (2 wn); -1 for a divergence (as its unstable root alone)."""
        wn = self.natural_frequency
        if wn == 0:
            return 0.0
        if self.divergence:
            return -1.0
        if self.partner is not None:
            return -(self.eigenvalue.real + self.partner.real) / (2 * wn)
        return -self.eigenvalue.real / wn

    @property
    def damped_frequency(self) -> float:
        """omega_d = |Im(lambda)| [rad/s]."""
        return abs(self.eigenvalue.imag)

    @property
    def period(self) -> float:
        """2 pi / omega_d [s] (inf for a real root)."""
        return 2 * math.pi / self.damped_frequency if self.oscillatory else math.inf

    @property
    def stable(self) -> bool:
        roots = [self.eigenvalue] + ([self.partner] if self.partner is not None else [])
        return all(r.real < -1e-12 for r in roots)

    @property
    def neutral(self) -> bool:
        return abs(self.eigenvalue.real) <= 1e-12

    @property
    def _sigma(self) -> float:
        """The governing |Re|: of the slower stable root, or of the unstable one."""
        roots = [self.eigenvalue.real] + ([self.partner.real] if self.partner is not None
                                          else [])
        unstable = [r for r in roots if r > 0]
        return max(unstable) if unstable else min(abs(r) for r in roots)

    @property
    def time_to_half_or_double(self) -> float:
        """ln 2 / |Re(lambda)| [s]: time to half amplitude if stable, to double if not."""
        sigma = self._sigma
        return math.log(2) / sigma if sigma > 0 else math.inf

    @property
    def time_constant(self) -> float:
        """1 / |Re(lambda)| [s]."""
        sigma = self._sigma
        return 1.0 / sigma if sigma > 0 else math.inf

    def row(self) -> dict:
        return {"mode": self.name, "motion": self.motion,
                "eigenvalue": f"{self.eigenvalue.real:+.5f}{self.eigenvalue.imag:+.5f}j",
                "zeta": self.damping_ratio, "omega_n [rad/s]": self.natural_frequency,
                "omega_d [rad/s]": self.damped_frequency, "period [s]": self.period,
                ("t_half [s]" if self.stable else "t_double [s]"): self.time_to_half_or_double,
                "stable": self.stable, "note": self.note}


class ModeSet(list):
    """The modes of a linear model; ``by_name(name)`` and a printable table."""

    def by_name(self, name: str) -> Mode | None:
        return next((m for m in self if m.name == name), None)

    def table(self) -> str:
        head = (f"{'mode':<24}{'eigenvalue [1/s]':>26}{'zeta':>9}{'omega_n':>10}{'period s':>10}"
                f"{'t1/2|t2 s':>11}  stable")
        rows = [head]
        for m in self:
            ev = f"{m.eigenvalue.real:+.5f} {m.eigenvalue.imag:+.5f}j"
            rows.append(f"{m.name:<24}{ev:>26}{m.damping_ratio:>9.4f}{m.natural_frequency:>10.4f}"
                        f"{m.period:>10.2f}{m.time_to_half_or_double:>11.2f}  "
                        f"{'yes' if m.stable else ('neutral' if m.neutral else 'NO')}"
                        + (f"  ({m.note})" if m.note else ""))
        return "\n".join(rows)

    def __str__(self) -> str:
        return self.table()


def _pairs(a: np.ndarray):
    """Eigenvalues with one of each complex-conjugate pair, and their eigenvectors."""
    values, vectors = np.linalg.eig(a)
    out = []
    for k in np.argsort(-np.abs(values)):
        lam = values[k]
        if lam.imag < -1e-12:
            continue
        out.append((complex(lam), vectors[:, k]))
    return out


def _nondimensional(vec, scales):
    v = np.abs(vec) * np.asarray(scales)
    return v / max(v.max(), 1e-300)


def _scales(model, motion: str) -> tuple[tuple[str, ...], tuple[float, ...]]:
    """The nondimensional states of a block (module docstring) and the factors that make
    them from the model's states."""
    v, ref = model.speed, model.derivatives.reference
    if motion == "longitudinal":
        return ("u/V", "alpha", "q c/2V", "theta"), (1 / v, 1 / v, ref.chord / (2 * v), 1.0)
    half = ref.span / (2 * v)
    return ("beta", "p b/2V", "r b/2V", "phi", "psi"), (1 / v, half, half, 1.0, 1.0)


def mode_shape(mode: Mode, model) -> dict[str, tuple[float, float]]:
    """The mode's eigenvector in nondimensional states: {state: (magnitude, phase [deg])},
    magnitudes of the largest 1, phases from the largest's (a state leads by a positive
    phase)."""
    names, scales = _scales(model, mode.motion)
    vec = np.asarray(mode.eigenvector) * np.asarray(scales)
    ref = vec[np.argmax(np.abs(vec))]
    rotated = vec / ref
    return {n: (float(abs(x)), float(np.degrees(np.angle(x)))) for n, x in zip(names, rotated)}


def longitudinal_modes(model) -> list[Mode]:
    """Short period and phugoid (module docstring)."""
    scales = _scales(model, "longitudinal")[1]
    modes = []
    for lam, vec in _pairs(model.longitudinal.A):
        n = _nondimensional(vec, scales)
        fraction = n[0] / (n[0] + n[1] + 1e-300)
        name = "phugoid" if fraction > 0.5 else "short period"
        note = "" if abs(fraction - 0.5) > 0.2 else f"speed fraction {fraction:.2f}, near 0.5"
        modes.append([name, lam, vec, note, fraction])
    return _settle(modes, "longitudinal", ("short period", "phugoid"))


def lateral_modes(model) -> list[Mode]:
    """Dutch roll, roll subsidence, spiral (or coupled roll-spiral), heading."""
    scales = _scales(model, "lateral")[1]
    candidates = []
    reals = []
    for lam, vec in _pairs(model.lateral.A):
        n = _nondimensional(vec, scales)
        if abs(lam) < 1e-9 and n[4] > 0.99:
            candidates.append(["heading", lam, vec, "neutral: the heading does not matter", 0])
            continue
        if abs(lam.imag) > 1e-12:
            beta_phi = n[0] / max(n[3], 1e-300)
            name = "Dutch roll" if beta_phi > 0.15 else "coupled roll-spiral"
            note = "" if abs(beta_phi - 0.15) > 0.05 else f"|beta/phi| {beta_phi:.2f}"
            candidates.append([name, lam, vec, note, beta_phi])
        else:
            reals.append([lam, vec])
    reals.sort(key=lambda r: -abs(r[0]))
    for k, (lam, vec) in enumerate(reals):
        n = _nondimensional(vec, scales)
        if len(reals) == 2:
            name, note = ("roll subsidence", "spiral")[k], ""
            if k == 0 and n[1] < 0.05 and n[3] < 0.05:
                name, note = "unclassified", "fastest real root without roll content"
        else:
            name, note = "unclassified", f"{len(reals)} real lateral roots, expected 2"
        candidates.append([name, lam, vec, note, 0])
    return _settle(candidates, "lateral", ("Dutch roll", "roll subsidence", "spiral",
                                           "coupled roll-spiral"))


def _settle(candidates, motion, unique_names) -> list[Mode]:
    """Build modes. A name claimed by exactly two real roots is one mode split into two real
    roots (an over-damped short period, an aperiodic phugoid, a divergence); any other name
    claimed twice is given to neither, silently or not."""
    out, done = [], set()
    for name, lam, vec, note, _ in candidates:
        claims = [c for c in candidates if c[0] == name]
        if name in unique_names and len(claims) > 1:
            if name in done:
                continue
            if len(claims) == 2 and all(abs(c[1].imag) <= 1e-12 for c in claims):
                done.add(name)
                # the unstable root first where there is one (it governs), else the faster
                (_, l1, v1, _, _), (_, l2, _, _, _) = sorted(claims, key=lambda c: c[1].real <= 0)
                kind = "real roots" + (", over-damped" if max(l1.real, l2.real) < 0 else
                                       ", a divergence" if l1.real * l2.real < 0 else "")
                out.append(Mode(name, l1, v1, motion, f"{kind}: {l1.real:+.5f}, {l2.real:+.5f}",
                                partner=l2))
                continue
            note = f"two modes look like the {name}" + (f"; {note}" if note else "")
            name = f"unclassified ({name}?)"
        out.append(Mode(name, lam, vec, motion, note))
    return out


def modes(model) -> ModeSet:
    """All modes of a LinearModel, longitudinal first."""
    return ModeSet(longitudinal_modes(model) + lateral_modes(model))
