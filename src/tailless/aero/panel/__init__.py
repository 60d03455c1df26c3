"""The panel-method fidelity ("panel")."""

from .fidelity import FIDELITY

__all__ = ["FIDELITY"]
