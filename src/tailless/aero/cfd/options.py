"""The Euler fidelity's options."""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from typing import ClassVar

from ...errors import InputError
from ..base import SolverOptions, option

MESH_LEVELS = {"coarse": 3, "medium": 4, "fine": 5}   # snappyHexMesh's surface refinement level
                                                      # (cells halve per level from a background
                                                      # of half the body's length)
FAILURES = ("stop", "retry", "skip")
CAUTION = 0.5           # a retried case's relaxation factors, of the first run's


@dataclass(frozen=True)
class EulerOptions(SolverOptions):
    """Options of the Euler fidelity (:mod:`.case`, :mod:`.engine`)."""

    resolution = ("mesh_level",)
    model: ClassVar[str] = "euler"      # the flow model its cases are written for

    mesh_level: str = option("medium", "the mesh's resolution: coarse, medium or fine (surface "
                                       "cells 1/16, 1/32, 1/64 of the body's length, twice as "
                                       "fine along its edges)", choices=tuple(MESH_LEVELS))
    ranks: int | None = option(None, "MPI ranks of one case (default: the machine's cores)")
    iterations: int = option(1500, "the solver's most iterations")
    time_limit: float = option(3600.0, "the most seconds one case (mesh and solve) may run")
    cases: str = option("tailless-cfd", "the folder where each case is written in a folder of "
                                        "its own, kept to open, rerun, or reuse")
    domain: float = option(5.0, "the far field's distance from the body [body lengths]")
    failures: str = option("stop", "what a failed case does: stop (raise CaseFailed), retry "
                                   "(run once more, cautiously: CAUTION's relaxation, twice "
                                   "the iterations) or skip (a derivative that needs it is "
                                   "left out, reported missing with the reason)",
                           choices=FAILURES)

    def __post_init__(self):
        if self.failures not in FAILURES:
            raise InputError("failures", self.failures, f"one of {', '.join(FAILURES)}")
        if self.mesh_level not in MESH_LEVELS:
            raise InputError("mesh_level", self.mesh_level, f"one of {', '.join(MESH_LEVELS)}")
        if self.ranks is not None and (isinstance(self.ranks, bool) or not isinstance(
                self.ranks, int) or not 1 <= self.ranks <= 1024):
            raise InputError("ranks", self.ranks, "a whole number of MPI ranks from 1 to 1024")
        if isinstance(self.iterations, bool) or not isinstance(self.iterations, int) or not (
                10 <= self.iterations <= 100_000):
            raise InputError("iterations", self.iterations, "a whole number from 10 to 100,000")
        for name in ("time_limit", "domain"):
            value = getattr(self, name)
            if isinstance(value, bool) or not (isinstance(value, (int, float))
                                               and math.isfinite(value) and value > 0):
                raise InputError(name, value, "a positive number")
        if self.domain < 2.0:
            raise InputError("domain", self.domain, ">= 2 body lengths (a nearer far field "
                             "reflects the body's flow back onto it)")

    @property
    def rank_count(self) -> int:
        """The ranks a case runs on."""
        return self.ranks or os.cpu_count() or 1


@dataclass(frozen=True)
class RansOptions(EulerOptions):
    """Options of the RANS fidelity: the Euler fidelity's, and the boundary layer's prism
    layers."""

    model: ClassVar[str] = "rans"

    layers: int = option(3, "prism layers snappyHexMesh adds on the body (their growth 1.2, the "
                            "outermost half the surface cell)")

    def __post_init__(self):
        super().__post_init__()
        if isinstance(self.layers, bool) or not isinstance(self.layers, int) or not (
                1 <= self.layers <= 20):
            raise InputError("layers", self.layers, "a whole number of prism layers from 1 to 20")
