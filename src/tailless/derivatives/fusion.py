"""Variable-fidelity fusion of one coefficient: the cheap level everywhere, corrected by a few
points of an expensive one, with its uncertainty (issue 21).

The model is the autoregressive co-kriging of Kennedy & O'Hagan (Biometrika 87, 2000),
y_expensive(x) = rho y_cheap(x) + delta(x), each level a Gaussian process, as the Surrogate
Modeling Toolbox's multi-fidelity kriging (smt, ``MFK``; Le Gratiet's recursive form) fits it
by maximum likelihood. :func:`fuse` fits it to given points; :func:`fuse_adaptively` spends a
budget of expensive points one at a time where a score of the fused models is largest, by
default where the prediction is least certain (:func:`uncertainty`: its largest standard
deviation among the candidates, of any of several outputs over that output's range), from a
start of three (the model's trend and rho need them).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..errors import InputError, TaillessError
from .table import StabilityDerivatives

START = 3      # expensive points before the adaptive choice (MFK's trend + rho need > 2)
TINY = 1e-12   # a spread of values below this is none (a coefficient zero by symmetry)
NUGGETS = (1e-10, 1e-6, 1e-3)   # the kriging's diagonal regularization, of the fit's values
                # of order 1, tried in turn: smt's 2.2e-14 leaves its likelihood optimizer
                # failing on smooth sweeps of 13 points, whose fit then misses its own points
                # by 1 %; noise (a coefficient zero by symmetry, the CFD's 1e-4) needs more
                # (a choice)
STARTS = 10   # the likelihood's optimizer's starting points (smt's default): one alone misses
              # (the ICE 101's fused Cm_alpha 74 % off the fit from ten)
SWEEP_STARTS = 3   # those of a derivative sweep's one-dimensional fits: within 1.1e-7 of ten's
                   # on the ICE 101's (lattice by panel method, 20 derivatives), a third of
                   # the time (a choice)
THETA_BOUNDS = [0.01, 10.0]   # correlation parameters on the [0, 1] box: lengths from about
                # a third of it to 7 times it, so that 3 or 4 expensive points cannot make
                # the correction a spike or a wiggle (smt's default reaches 1e-6 to 20; a
                # choice, measured on the sharp delta's CN below)


class FusionFailed(TaillessError):
    """The co-kriging could not be fitted to the points (its likelihood has no optimum)."""


@dataclass(frozen=True)
class FusedModel:
    """A fitted two-level model: the ``cheap`` and ``expensive`` points ((n, d) x, (n,) y)
    it was fitted to, and ``predict`` (x (m, d) -> mean (m,), standard deviation (m,))."""

    cheap_x: np.ndarray
    cheap_y: np.ndarray
    expensive_x: np.ndarray
    expensive_y: np.ndarray
    _model: object
    _centre: float = 0.0     # the fit's values are (y - centre) / scale: all the points'
    _scale: float = 1.0      # mean and standard deviation (a coefficient of 1e-3 is fitted
    _low: np.ndarray | float = 0.0     # as one of order 1); its points (x - low) / span:
    _span: np.ndarray | float = 1.0    # the cheap points' box as [0, 1]

    def predict(self, x) -> tuple[np.ndarray, np.ndarray]:
        x = (_points("x", x, self.cheap_x.shape[1]) - self._low) / self._span
        mean = self._model.predict_values(x)[:, 0]
        var = self._model.predict_variances(x)[:, 0]
        return self._centre + self._scale * mean, self._scale * np.sqrt(np.maximum(var, 0.0))


def _points(name: str, x, dims: int | None = None) -> np.ndarray:
    x = np.asarray(x, dtype=float)
    x = x[:, None] if x.ndim == 1 else x
    if x.ndim != 2 or not np.all(np.isfinite(x)) or (dims is not None and x.shape[1] != dims):
        raise InputError(name, f"shape {x.shape}", "finite points (n,) or (n, d)"
                         + (f" with d = {dims}" if dims else ""))
    return x


def fuse(cheap_x, cheap_y, expensive_x, expensive_y, starts: int = STARTS) -> FusedModel:
    """The co-kriging model (module docstring) of the cheap points and the expensive ones
    (at least START; the expensive points among the cheap ones or not), its likelihood
    maximized from ``starts`` points; the cheap values must vary."""
    from smt.applications import MFK
    xc, xe = _points("cheap_x", cheap_x), _points("expensive_x", expensive_x)
    yc, ye = np.asarray(cheap_y, dtype=float), np.asarray(expensive_y, dtype=float)
    if len(yc) != len(xc) or len(ye) != len(xe) or xe.shape[1] != xc.shape[1]:
        raise InputError("points", f"{len(xc)} cheap x, {len(yc)} y; {len(xe)} expensive x, "
                         f"{len(ye)} y", "as many values as points, one dimension count")
    if len(xe) < START:
        raise InputError("expensive_x", len(xe), f"at least {START} expensive points")
    every = np.concatenate([yc, ye])
    centre, scale = float(np.mean(every)), float(np.std(every))
    scale = scale if scale > TINY else 1.0
    low, span = xc.min(axis=0), np.ptp(xc, axis=0)
    span = np.where(span > 0, span, 1.0)
    if not np.ptp(yc) > TINY * scale:
        raise InputError("cheap_y", f"values from {yc.min():.4g} to {yc.max():.4g}",
                         "values that vary (a cheap level that does not vary, such as a "
                         "coefficient zero by symmetry, has nothing to fuse)")
    for nugget in NUGGETS:    # a larger one where the likelihood's optimizer finds nothing
        model = MFK(theta0=[1.0] * xc.shape[1], theta_bounds=THETA_BOUNDS, nugget=nugget,
                    n_start=starts, print_global=False)
        model.set_training_values((xc - low) / span, ((yc - centre) / scale)[:, None], name=0)
        model.set_training_values((xe - low) / span, ((ye - centre) / scale)[:, None])
        try:
            model.train()
            return FusedModel(xc, yc, xe, ye, model, centre, scale, low, span)
        except ValueError:
            continue
    raise FusionFailed(f"the co-kriging's likelihood has no optimum with nuggets {NUGGETS} "
                       f"({len(xe)} expensive values from {ye.min():.4g} to {ye.max():.4g})")


def fuse_adaptively(candidates, cheap: Callable, expensive: Callable, budget: int,
                    start: list[int] | None = None,
                    spent: Callable[[], bool] | None = None,
                    score: Callable[[list[FusedModel]], np.ndarray] | None = None,
                    starts: int = STARTS) -> tuple[list[FusedModel], list[int]]:
    """(a model per output, the candidates chosen for the expensive level, in order): the
    cheap level at every candidate (``cheap(x)`` for x (n, d): (n,) or (n, m) outputs), the
    expensive (``expensive(x)`` for one point x (d,): a value or (m,)) at ``start`` (default:
    the first, middle and last candidates) and then, one at a time up to ``budget`` points
    or until ``spent()`` (a time budget, say) is true, at the candidate where ``score(models)``
    (n,) is largest, by default :func:`uncertainty`; each fit from ``starts`` points."""
    x = _points("candidates", candidates)
    if not START <= budget <= len(x):
        raise InputError("budget", budget, f"from {START} to the {len(x)} candidates")
    chosen = list(start) if start is not None else [0, len(x) // 2, len(x) - 1]
    cheap_y = np.asarray(cheap(x), dtype=float).reshape(len(x), -1)
    values = {k: np.atleast_1d(np.asarray(expensive(x[k]), dtype=float)) for k in chosen}
    while True:
        models = [fuse(x, cheap_y[:, j], x[chosen], [values[k][j] for k in chosen], starts)
                  for j in range(cheap_y.shape[1])]
        if len(chosen) >= budget or (spent is not None and spent()):
            return models, chosen
        every = np.vstack([cheap_y] + [values[k] for k in chosen])
        marks = (uncertainty(models, x, every) if score is None else
                 np.array(score(models), dtype=float))
        marks[chosen] = -np.inf
        pick = int(np.argmax(marks))
        values[pick] = np.atleast_1d(np.asarray(expensive(x[pick]), dtype=float))
        chosen.append(pick)


def uncertainty(models: list[FusedModel], x: np.ndarray, values: np.ndarray) -> np.ndarray:
    """At each of the points ``x`` the largest predicted standard deviation of an output over
    the range of that output's ``values`` (an output that does not vary does not count)."""
    spread = np.ptp(values, axis=0)
    return np.max([m.predict(x)[1] / s for m, s in zip(models, spread) if s > TINY]
                  or [np.zeros(len(x))], axis=0)


def fuse_sweeps(cheap: dict[float, StabilityDerivatives],
                expensive: dict[float, StabilityDerivatives], alpha_deg: float, budget: int,
                rest: StabilityDerivatives, keys=None, bases=None
                ) -> tuple[StabilityDerivatives, list[float]]:
    """(the derivative set at ``alpha_deg``, the expensive sweep's alphas used): the
    ``cheap`` sweep of derivative sets {alpha [deg]: set} fused along alpha with
    ``budget`` of the ``expensive`` sweep's sets at the same alphas (chosen by
    :func:`fuse_adaptively` from the sweep's ends and its alpha nearest ``alpha_deg``: at the
    ICE 101's trim, 1.63 deg, the panel method's CL, Cm_alpha and Cn_beta within 0.34, 2.2
    and 0.7 % from 0, 4 and 28 deg, against 1.7, 14 and 6 % from 0, 16 and 28; the cheap
    level's set at ``alpha_deg``, ``rest``, among the cheap points): the derivatives
    ``keys`` ((coefficient, variable); default every one both sweeps hold) and base
    coefficients ``bases`` (default every one) that the cheap sweep varies; everything else
    (a value zero by symmetry, the controls: the sweeps need none) is the cheap level's set
    at that alpha, ``rest``'s. Each fit from ``SWEEP_STARTS`` points."""
    alphas = sorted(set(cheap) & set(expensive))
    low, high = cheap[alphas[0]], expensive[alphas[0]]
    keys = [k for k in (low.values if keys is None else keys)
            if k in low.values and k in high.values]
    bases = [k for k in (low.base if bases is None else bases) if k in low.base and k in high.base]

    def row(d: StabilityDerivatives) -> list[float]:
        return [d.values.get(k, 0.0) for k in keys] + [d.base.get(k, 0.0) for k in bases]
    sets = {**cheap, alpha_deg: rest}                  # the cheap level known where asked too
    x = sorted(a for a in sets if a in alphas or a == alpha_deg)
    y = np.array([row(sets[a]) for a in x])
    varying = np.flatnonzero(np.ptp(y, axis=0) > TINY * np.maximum(1.0, np.abs(y).max(0)))
    dear = {a: np.array(row(expensive[a]))[varying] for a in alphas}
    own = np.array([a in dear for a in x])             # where the expensive sets are

    def score(models) -> np.ndarray:
        marks = uncertainty(models, np.array(x), y[:, varying])
        return np.where(own, marks, -np.inf)
    near = next((a for a in sorted(alphas, key=lambda a: abs(a - alpha_deg))
                 if a not in (alphas[0], alphas[-1])), alphas[0])
    start = [x.index(a) for a in (alphas[0], near, alphas[-1])]
    models, chosen = fuse_adaptively(np.array(x), lambda _: y[:, varying],
                                     lambda p: dear[float(p[0])], budget, start=start,
                                     score=score, starts=SWEEP_STARTS)
    names = [*keys, *bases]
    at = {names[j]: float(m.predict([alpha_deg])[0][0]) for j, m in zip(varying, models)}
    values = {**rest.values, **{k: at[k] for k in keys if k in at}}
    base = {**rest.base, **{k: at[k] for k in bases if k in at}}
    fused = StabilityDerivatives(
        values, base, rest.reference, math.radians(alpha_deg), rest.controls,
        tuple(sorted(set(rest.missing) | set(high.missing))), "fused",
        f"{low.fidelity}+{high.fidelity}")
    return fused, [x[j] for j in chosen]
