"""The CFD level: Euler through OpenFOAM (:mod:`.fidelity`)."""

from .fidelity import FIDELITY

__all__ = ["FIDELITY"]
