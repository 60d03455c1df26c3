"""Variable-fidelity fusion of one coefficient: the cheap level everywhere, corrected by a few
points of an expensive one, with its uncertainty (issue 21).

The model is the autoregressive co-kriging of Kennedy & O'Hagan (Biometrika 87, 2000),
y_expensive(x) = rho y_cheap(x) + delta(x), each level a Gaussian process, as the Surrogate
Modeling Toolbox's multi-fidelity kriging (smt, ``MFK``; Le Gratiet's recursive form) fits it
by maximum likelihood. :func:`fuse` fits it to given points; :func:`fuse_adaptively` spends a
budget of expensive points one at a time where the fused prediction is least certain (its
largest standard deviation among the candidates), from a start of three (the model's trend
and rho need them).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..errors import InputError

START = 3      # expensive points before the adaptive choice (MFK's trend + rho need > 2)


@dataclass(frozen=True)
class FusedModel:
    """A fitted two-level model: the ``cheap`` and ``expensive`` points ((n, d) x, (n,) y)
    it was fitted to, and ``predict`` (x (m, d) -> mean (m,), standard deviation (m,))."""

    cheap_x: np.ndarray
    cheap_y: np.ndarray
    expensive_x: np.ndarray
    expensive_y: np.ndarray
    _model: object

    def predict(self, x) -> tuple[np.ndarray, np.ndarray]:
        x = _points("x", x, self.cheap_x.shape[1])
        mean = self._model.predict_values(x)[:, 0]
        var = self._model.predict_variances(x)[:, 0]
        return mean, np.sqrt(np.maximum(var, 0.0))


def _points(name: str, x, dims: int | None = None) -> np.ndarray:
    x = np.asarray(x, dtype=float)
    x = x[:, None] if x.ndim == 1 else x
    if x.ndim != 2 or not np.all(np.isfinite(x)) or (dims is not None and x.shape[1] != dims):
        raise InputError(name, f"shape {x.shape}", "finite points (n,) or (n, d)"
                         + (f" with d = {dims}" if dims else ""))
    return x


def fuse(cheap_x, cheap_y, expensive_x, expensive_y) -> FusedModel:
    """The co-kriging model (module docstring) of the cheap points and the expensive ones
    (at least START; the expensive points among the cheap ones or not)."""
    from smt.applications import MFK
    xc, xe = _points("cheap_x", cheap_x), _points("expensive_x", expensive_x)
    yc, ye = np.asarray(cheap_y, dtype=float), np.asarray(expensive_y, dtype=float)
    if len(yc) != len(xc) or len(ye) != len(xe) or xe.shape[1] != xc.shape[1]:
        raise InputError("points", f"{len(xc)} cheap x, {len(yc)} y; {len(xe)} expensive x, "
                         f"{len(ye)} y", "as many values as points, one dimension count")
    if len(xe) < START:
        raise InputError("expensive_x", len(xe), f"at least {START} expensive points")
    model = MFK(theta0=[1.0] * xc.shape[1], print_global=False)
    model.set_training_values(xc, yc[:, None], name=0)
    model.set_training_values(xe, ye[:, None])
    model.train()
    return FusedModel(xc, yc, xe, ye, model)


def fuse_adaptively(candidates, cheap: Callable, expensive: Callable, budget: int,
                    start: list[int] | None = None) -> tuple[FusedModel, list[int]]:
    """(model, the candidates chosen for the expensive level, in order): the cheap level at
    every candidate (``cheap(x)`` for x (n, d)), the expensive (``expensive(x)`` for one
    point x (d,)) at ``start`` (default: the first, middle and last candidates) and then,
    one at a time up to ``budget`` points, at the candidate of the largest predicted
    standard deviation."""
    x = _points("candidates", candidates)
    if not START <= budget <= len(x):
        raise InputError("budget", budget, f"from {START} to the {len(x)} candidates")
    chosen = list(start) if start is not None else [0, len(x) // 2, len(x) - 1]
    cheap_y = np.asarray(cheap(x), dtype=float)
    values = {k: float(expensive(x[k])) for k in chosen}
    while True:
        model = fuse(x, cheap_y, x[chosen], [values[k] for k in chosen])
        if len(chosen) >= budget:
            return model, chosen
        _, std = model.predict(x)
        std[chosen] = -np.inf
        pick = int(np.argmax(std))
        values[pick] = float(expensive(x[pick]))
        chosen.append(pick)
