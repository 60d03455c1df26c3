"""Variable-fidelity fusion of one coefficient: the cheap level everywhere, corrected by a few
points of an expensive one, with its uncertainty (issue 21).

The model is the autoregressive co-kriging of Kennedy & O'Hagan (Biometrika 87, 2000),
y_expensive(x) = rho y_cheap(x) + delta(x), each level a Gaussian process, as the Surrogate
Modeling Toolbox's multi-fidelity kriging (smt, ``MFK``; Le Gratiet's recursive form) fits it
by maximum likelihood. :func:`fuse` fits it to given points; :func:`fuse_adaptively` spends a
budget of expensive points one at a time where the fused prediction is least certain (its
largest standard deviation among the candidates, of any of several outputs over that output's
range), from a start of three (the model's trend and rho need them).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..errors import InputError

START = 3      # expensive points before the adaptive choice (MFK's trend + rho need > 2)
TINY = 1e-12   # a spread of values below this is none (a coefficient zero by symmetry)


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

    def predict(self, x) -> tuple[np.ndarray, np.ndarray]:      # as one of order 1)
        x = _points("x", x, self.cheap_x.shape[1])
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


def fuse(cheap_x, cheap_y, expensive_x, expensive_y) -> FusedModel:
    """The co-kriging model (module docstring) of the cheap points and the expensive ones
    (at least START; the expensive points among the cheap ones or not); where the cheap
    values do not vary, the kriging of the expensive ones alone."""
    from smt.applications import MFK
    from smt.surrogate_models import KRG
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
    if np.ptp(yc) > TINY * scale:
        model = MFK(theta0=[1.0] * xc.shape[1], print_global=False)
        model.set_training_values(xc, ((yc - centre) / scale)[:, None], name=0)
    else:   # the cheap level says nothing here (CY of a flat lattice): krige the dear points
        model = KRG(theta0=[1.0] * xc.shape[1], print_global=False)
    model.set_training_values(xe, ((ye - centre) / scale)[:, None])
    model.train()
    return FusedModel(xc, yc, xe, ye, model, centre, scale)


def fuse_adaptively(candidates, cheap: Callable, expensive: Callable, budget: int,
                    start: list[int] | None = None,
                    spent: Callable[[], bool] | None = None) -> tuple[list[FusedModel], list[int]]:
    """(a model per output, the candidates chosen for the expensive level, in order): the
    cheap level at every candidate (``cheap(x)`` for x (n, d): (n,) or (n, m) outputs), the
    expensive (``expensive(x)`` for one point x (d,): a value or (m,)) at ``start`` (default:
    the first, middle and last candidates) and then, one at a time up to ``budget`` points
    or until ``spent()`` (a time budget, say) is true, at the candidate where the largest
    predicted standard deviation of an output, over the range of that output's values so far
    (an output that does not vary does not count), is largest."""
    x = _points("candidates", candidates)
    if not START <= budget <= len(x):
        raise InputError("budget", budget, f"from {START} to the {len(x)} candidates")
    chosen = list(start) if start is not None else [0, len(x) // 2, len(x) - 1]
    cheap_y = np.asarray(cheap(x), dtype=float).reshape(len(x), -1)
    values = {k: np.atleast_1d(np.asarray(expensive(x[k]), dtype=float)) for k in chosen}
    while True:
        models = [fuse(x, cheap_y[:, j], x[chosen], [values[k][j] for k in chosen])
                  for j in range(cheap_y.shape[1])]
        if len(chosen) >= budget or (spent is not None and spent()):
            return models, chosen
        every = np.vstack([cheap_y] + [values[k] for k in chosen])
        spread = np.ptp(every, axis=0)
        score = np.max([m.predict(x)[1] / s for m, s in zip(models, spread) if s > TINY]
                       or [np.zeros(len(x))], axis=0)
        score[chosen] = -np.inf
        pick = int(np.argmax(score))
        values[pick] = np.atleast_1d(np.asarray(expensive(x[pick]), dtype=float))
        chosen.append(pick)
