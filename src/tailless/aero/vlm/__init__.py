"""The vortex-lattice fidelity ("vlm")."""

from .fidelity import FIDELITY

__all__ = ["FIDELITY"]
