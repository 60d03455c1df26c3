"""Modes of the linear model: eigenvalues, eigenvectors, and names read from the eigenvectors.

Each eigenvalue (a complex pair counted once) becomes a Mode with damping ratio, natural and
damped frequency, period, time to half (stable) or double (unstable) amplitude. Names come from
the eigenvector content in nondimensional form (u/V, alpha = w/V, q c/2V, theta; beta = v/V,
p b/2V, r b/2V, phi):

* longitudinal: the four roots make two modes, each a complex pair or two real roots (the
  real roots paired in order of |lambda|); the faster mode (|lambda|, or sqrt(|l1 l2|) of two
  real roots) is the short period, the slower the phugoid. Feedback and an aft c.g. turn the
  eigenvector content (the speed fraction |u/V| / (|u/V| + |alpha|), large in a phugoid) where
  the frequencies still part the modes; a mode whose content disagrees with its name says so,
  and the phugoid says when the two frequencies are within a factor COUPLED. A pair of real
  roots of opposite sign is a divergence (no damping ratio: zeta -1, as its unstable root).
* lateral: psi gives a zero root ("heading", neutral). The oscillatory pair with the most
  sideslip, |beta| > 0.15 |phi|, is the Dutch roll, an oscillatory pair with little sideslip
  the coupled roll-spiral mode; of two real roots the faster (with roll content) is the roll
  subsidence, the slower the spiral; of four real roots (the Dutch roll split: a directional
  divergence where one is unstable) the fastest with roll content is the roll subsidence, the
  slowest of the others the spiral, the two between the Dutch roll.

Where the roots do not fit these patterns (a block with other states, more oscillatory
modes than two) a root is "unclassified" and ``note`` says why: a mode is never given a wrong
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
    """Short period and phugoid (module docstring): the four roots in two modes, each a
    complex pair or two real roots (the real roots paired in order of |lambda|), the faster
    mode the short period."""
    scales = _scales(model, "longitudinal")[1]
    roots = _pairs(model.longitudinal.A)
    groups = [[r] for r in roots if abs(r[0].imag) > 1e-12]
    reals = sorted((r for r in roots if abs(r[0].imag) <= 1e-12), key=lambda r: -abs(r[0]))
    groups += [reals[k:k + 2] for k in range(0, len(reals), 2)]
    groups.sort(key=lambda g: -_frequency(g))
    out = []
    for k, group in enumerate(groups):
        name = ("short period", "phugoid")[k] if k < 2 else "unclassified"
        fraction = _speed_fraction(group, scales)
        notes = [] if k < 2 else [f"{len(roots)} longitudinal roots, expected 4"]
        if (name == "short period") == (fraction > 0.5):
            notes.append(f"speed fraction {fraction:.2f}: named by frequency")
        if k == 1 and _frequency(groups[0]) < COUPLED * _frequency(group):
            notes.append(f"within a factor {_frequency(groups[0]) / _frequency(group):.2g} of "
                         "the short period's frequency: the modes are coupled")
        out.append(_mode(name, group, "longitudinal", notes))
    return out


COUPLED = 3.0   # frequency ratio below which short period and phugoid are said coupled (a choice)


def _frequency(group) -> float:
    """|lambda| of a complex pair; sqrt(|l1 l2|) of two real roots, |l| of one."""
    return float(np.prod([abs(lam) for lam, _ in group]) ** (1.0 / len(group)))


def _speed_fraction(group, scales) -> float:
    """|u/V| / (|u/V| + |alpha|) of the mode's eigenvectors, summed over its roots."""
    n = sum(_nondimensional(vec, scales) for _, vec in group)
    return float(n[0] / (n[0] + n[1] + 1e-300))


def _mode(name: str, group, motion: str, notes: list[str]) -> Mode:
    """The Mode of a complex root or of two real roots (the unstable root first where there
    is one, it governs; else the faster), its note saying how it split."""
    if len(group) == 2:
        (l1, v1), (l2, _) = sorted(group, key=lambda r: r[0].real <= 0)
        kind = "real roots" + (", over-damped" if max(l1.real, l2.real) < 0 else
                               ", a divergence" if l1.real * l2.real < 0 else "")
        notes = [f"{kind}: {l1.real:+.5f}, {l2.real:+.5f}"] + notes
        return Mode(name, l1, v1, motion, "; ".join(notes), partner=l2)
    (lam, vec), = group
    return Mode(name, lam, vec, motion, "; ".join(notes))


def lateral_modes(model) -> list[Mode]:
    """Heading, Dutch roll, roll subsidence, spiral, or a coupled roll-spiral (module
    docstring): the oscillatory pair with the most sideslip is the Dutch roll (another the
    coupled roll-spiral); of two real roots the faster is the roll subsidence, the slower the
    spiral; of four, the fastest with roll content is the roll subsidence, the slowest left
    the spiral and the two between the Dutch roll split into real roots."""
    scales = _scales(model, "lateral")[1]
    out, oscillatory, reals = [], [], []
    for lam, vec in _pairs(model.lateral.A):
        n = _nondimensional(vec, scales)
        if abs(lam) < 1e-9 and n[4] > 0.99 and not out:
            out.append(Mode("heading", lam, vec, "lateral", "neutral: the heading does not "
                                                            "matter"))
        elif abs(lam.imag) > 1e-12:
            oscillatory.append((lam, vec, n[0] / max(n[3], 1e-300)))
        else:
            reals.append((lam, vec))
    oscillatory.sort(key=lambda o: -o[2])
    for k, (lam, vec, beta_phi) in enumerate(oscillatory):
        note = "" if abs(beta_phi - 0.15) > 0.05 else f"|beta/phi| {beta_phi:.2f}"
        name = ("Dutch roll" if k == 0 and beta_phi > 0.15 else
                "coupled roll-spiral" if k == len(oscillatory) - 1 else "unclassified")
        if name == "unclassified":
            note = f"{len(oscillatory)} oscillatory lateral modes, expected at most 2"
        out.append(Mode(name, lam, vec, "lateral", note))
    reals.sort(key=lambda r: -abs(r[0]))
    has_dutch_roll = any(m.name == "Dutch roll" for m in out)
    if len(reals) == 4 and not has_dutch_roll:
        with_roll = [r for r in reals if _rolls(r[1], scales)]
        roll = with_roll[0] if with_roll else reals[0]
        left = [r for r in reals if r is not roll]
        out.append(_mode("Dutch roll", left[:2], "lateral", []))
        reals = [roll, left[2]]
    if len(reals) == 2:
        (fast, fast_vec), (slow, slow_vec) = reals
        if _rolls(fast_vec, scales):
            out.append(Mode("roll subsidence", fast, fast_vec, "lateral"))
        else:
            out.append(Mode("unclassified", fast, fast_vec, "lateral",
                            "fastest real root without roll content"))
        out.append(Mode("spiral", slow, slow_vec, "lateral"))
    else:
        out.extend(Mode("unclassified", lam, vec, "lateral",
                        f"{len(reals)} real lateral roots, expected 2 or 4") for lam, vec in reals)
    return out


def _rolls(vec, scales) -> bool:
    """Whether a lateral eigenvector has roll content (p b/2V or phi at least 5 % of its
    largest state)."""
    n = _nondimensional(vec, scales)
    return n[1] >= 0.05 or n[3] >= 0.05


def modes(model) -> ModeSet:
    """All modes of a LinearModel, longitudinal first."""
    return ModeSet(longitudinal_modes(model) + lateral_modes(model))
