"""The vortex lattice's options."""

from __future__ import annotations

from dataclasses import dataclass

from ...errors import InputError
from ..base import option
from ..potential.options import PotentialFlowOptions


@dataclass(frozen=True)
class VortexLatticeOptions(PotentialFlowOptions):
    """Options of the vortex-lattice method (:mod:`.solver`)."""

    vortex_lift: bool = option(False, "the Polhamus leading-edge suction analogy: the vortex "
                                      "lift of sharp leading edges")
    trailing_legs: bool = option(True, "forces on the trailing legs' parts on the surface "
                                       "(AVL's T option); False loads the bound vortices "
                                       "alone, as AeroSandbox and AVL 3.40 by default do")

    def __post_init__(self):
        super().__post_init__()
        if self.viscous is True:
            raise InputError("viscous", True, "a dCD0 value for the VLM (the estimate needs "
                             "the wetted area of the panel mesh)")
