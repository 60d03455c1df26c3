"""The CFD level: Euler and RANS through OpenFOAM (:mod:`.fidelity`)."""

from .fidelity import FIDELITY, RANS

FIDELITIES = (FIDELITY, RANS)

__all__ = ["FIDELITIES", "FIDELITY", "RANS"]
