"""What a solve says about itself: convergence, iterations, residuals, self-checks and typed
warnings. Code downstream reads the warnings' codes and subjects, never their messages."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

# The warning codes solvers and derivative sets give, and what each means.
CODES = {
    "lift_gap": "the pressure-integrated lift parts from the wake's Trefftz-plane lift: the "
                "mesh does not resolve the flow",
    "wake_crossing": "a prescribed wake passes through or along another surface",
    "overlap": "closed components reach into one another",
    "wake_plane": "control points lie in another surface's wake plane, beside its trailing "
                  "legs",
    "induced_share": "a lattice strip takes much of its load from the induced velocity: "
                     "vortex lines pass closer to its bound vortices than the lattice resolves",
    "control_caveat": "what a control does is not physical at this fidelity",
    "flow_range": "the condition is beyond what potential flow represents (separation, "
                  "transonic flow)",
    "reference_area": "the geometry's planform area is far from the reference area",
}


@dataclass(frozen=True)
class SolverWarning:
    """A warning: its ``code`` (a key of :data:`CODES`), the ``message`` for people, and
    what it concerns: ``panels`` (indices into the result's mesh), ``surfaces`` (surface or
    component names) and ``controls`` (control names)."""

    code: str
    message: str
    panels: tuple[int, ...] = ()
    surfaces: tuple[str, ...] = ()
    controls: tuple[str, ...] = ()

    def __post_init__(self):
        if self.code not in CODES:
            raise ValueError(f"warning code: got {self.code!r}; expected one of "
                             f"{', '.join(CODES)}")

    def __str__(self) -> str:
        return self.message

    def to_dict(self) -> dict[str, Any]:
        return {"code": self.code, "message": self.message, "panels": list(self.panels),
                "surfaces": list(self.surfaces), "controls": list(self.controls)}

    @classmethod
    def from_dict(cls, data: dict) -> "SolverWarning":
        return cls(data["code"], data["message"], tuple(data.get("panels", ())),
                   tuple(data.get("surfaces", ())), tuple(data.get("controls", ())))


@dataclass(frozen=True)
class Diagnostics:
    """How a solve went: ``converged``; ``iterations`` and the final relative ``residual`` of
    an iterative solver (None for a direct one); ``checks``, the solver's self-checks by name
    (the panel method's ``lift_gap``: (pressure CL - wake CL) / |wake CL|); ``warnings``."""

    converged: bool = True
    iterations: int | None = None
    residual: float | None = None
    checks: dict[str, float] = field(default_factory=dict)
    warnings: tuple[SolverWarning, ...] = ()

    def has(self, code: str) -> bool:
        """Whether a warning of ``code`` was given."""
        return any(w.code == code for w in self.warnings)

    def to_dict(self) -> dict[str, Any]:
        return {"converged": self.converged, "iterations": self.iterations,
                "residual": self.residual, "checks": dict(self.checks),
                "warnings": [w.to_dict() for w in self.warnings]}

    @classmethod
    def from_dict(cls, data: dict) -> "Diagnostics":
        return cls(data["converged"], data["iterations"], data["residual"],
                   dict(data["checks"]), tuple(SolverWarning.from_dict(w)
                                               for w in data["warnings"]))
