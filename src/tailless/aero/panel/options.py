"""The panel method's options."""

from __future__ import annotations

import math
from dataclasses import dataclass

from ...errors import InputError
from ..base import option
from ..potential.options import PotentialFlowOptions

WAKES = ("freestream", "x")


@dataclass(frozen=True)
class PanelOptions(PotentialFlowOptions):
    """Options of the source-doublet panel method (:mod:`.steady`)."""

    wake: str | None = option(None, "direction of the prescribed wake: 'freestream' (the "
                                    "steady limit of a shed wake) or 'x' (the geometry x axis: "
                                    "one factorization for every alpha and beta); None: along "
                                    "the freestream, but along x over a z image plane and "
                                    "where a surface stands behind another's trailing edge",
                              choices=WAKES)
    wake_length: float = option(50.0, "length of the prescribed wake [reference spans]; its "
                                      "far end then changes CL below 1e-3")

    def __post_init__(self):
        super().__post_init__()
        if self.wake is not None and self.wake not in WAKES:
            raise InputError("wake", self.wake, f"one of {', '.join(WAKES)}")
        if not (isinstance(self.wake_length, (int, float)) and math.isfinite(self.wake_length)
                and self.wake_length > 0):
            raise InputError("wake_length", self.wake_length, "a positive length in reference "
                             "spans (default 50: its far end then changes CL below 1e-3)")
