"""The result every solver returns."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..conditions import FlightCondition
from .coefficients import Coefficients
from .diagnostics import Diagnostics
from .loading import SpanLoading


@dataclass(frozen=True)
class AeroResult:
    """One solved case: coefficients, the condition, the fidelity's name, the mesh used,
    per-panel surface data (``surface``: name -> (N,) or (N, 3) array), solver ``settings``
    (plain values: counts, options, the linear solver), ``timings`` [s], the spanwise
    ``loading`` of the wake (:class:`~tailless.aero.loading.SpanLoading`) and the solve's
    ``diagnostics`` (convergence, self-checks, typed warnings)."""

    coefficients: Coefficients
    condition: FlightCondition
    fidelity: str
    mesh: Any
    surface: dict[str, np.ndarray] = field(default_factory=dict)
    settings: dict[str, Any] = field(default_factory=dict)
    timings: dict[str, float] = field(default_factory=dict)
    loading: SpanLoading | None = None
    diagnostics: Diagnostics = field(default_factory=Diagnostics)

    @property
    def warnings(self):
        """The diagnostics' warnings."""
        return self.diagnostics.warnings

    def __getattr__(self, name):  # res.CL as a shortcut for res.coefficients.CL
        if name.startswith("C"):
            return getattr(self.coefficients, name)
        raise AttributeError(name)
