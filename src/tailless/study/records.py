"""What the results store keeps of a solve and of a trim, as typed records with their plain
(JSON) form; a derivative set is stored as :meth:`~tailless.derivatives.table.
StabilityDerivatives.to_dict`."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field

import numpy as np

from ..aero.coefficients import Coefficients
from ..aero.diagnostics import Diagnostics
from ..aero.result import AeroResult
from ..dynamics.trim import TrimResult
from ..geometry.mesh import SurfaceMesh


@dataclass(frozen=True)
class SolveRecord:
    """A stored solve: its coefficients, the wake's Trefftz-plane lift ``CL_trefftz`` (None
    without a wake), the solver's settings, diagnostics and timings [s]; where the case kept
    its surface, the spanwise ``loading`` (y [m], cl, c cl / c_ref per wake strip; None
    without a wake) and, for a fidelity with surface pressures, the ``mesh`` and its
    per-panel ``cp``, or for the vortex lattice its panels' corners ``lattice`` (N, 4, 3) [m]
    and their ``delta_cp``."""

    coefficients: Coefficients
    CL_trefftz: float | None
    settings: dict
    diagnostics: Diagnostics
    timings: dict
    loading: dict | None = None
    cp: np.ndarray | None = None
    mesh: SurfaceMesh | None = None
    lattice: np.ndarray | None = None
    delta_cp: np.ndarray | None = None

    @classmethod
    def of(cls, result: AeroResult, keep_surface: bool = False) -> "SolveRecord":
        loading = cp = mesh = lattice = delta_cp = None
        wake = result.loading     # None where the fidelity has no wake (the CFD fidelities)
        if keep_surface:
            if wake is not None:
                loading = {k: getattr(wake, k) for k in ("y", "cl", "c_cl_cref")}
            if "cp" in result.surface:
                cp, mesh = result.surface["cp"], result.mesh
            elif "delta_cp" in result.surface:
                lattice, delta_cp = result.mesh.corners, result.surface["delta_cp"]
        return cls(result.coefficients, None if wake is None else wake.CL,
                   _plain(result.settings), result.diagnostics, dict(result.timings), loading,
                   cp, mesh, lattice, delta_cp)

    @property
    def cpu_seconds(self) -> float:
        """[s] The solve's CPU time: its wall time (an engine's total, else its steps')
        times the MPI ranks it ran on."""
        wall = self.timings.get("total", sum(self.timings.values()))
        return wall * (self.settings.get("ranks") or 1)

    def to_dict(self, with_mesh: bool = True) -> dict:
        """Plain data; ``with_mesh`` False leaves the mesh out (it is in surface_cp.vtp)."""
        out = {"coefficients": self.coefficients.to_dict(), "CL_trefftz": self.CL_trefftz,
               "settings": self.settings, "diagnostics": self.diagnostics.to_dict(),
               "timings": self.timings}
        if self.loading is not None:
            out["loading"] = {k: np.asarray(v).tolist() for k, v in self.loading.items()}
        if self.cp is not None:
            out["cp"] = np.asarray(self.cp).tolist()
        if self.delta_cp is not None:
            out["delta_cp"] = np.asarray(self.delta_cp).tolist()
            if with_mesh:
                out["lattice"] = np.asarray(self.lattice).tolist()
        if self.mesh is not None and with_mesh:
            m = self.mesh
            out["mesh"] = {"nodes": m.nodes.tolist(), "panels": m.panels.tolist(),
                           "component": m.component.tolist(),
                           "component_names": list(m.component_names)}
        return out

    @classmethod
    def from_dict(cls, data: dict) -> "SolveRecord":
        c = {k: v for k, v in data["coefficients"].items() if k not in ("CA", "CN")}
        mesh = data.get("mesh")
        if mesh is not None:
            mesh = SurfaceMesh(np.array(mesh["nodes"], dtype=float),
                               np.array(mesh["panels"], dtype=np.int64),
                               np.array(mesh["component"], dtype=np.int64),
                               tuple(mesh["component_names"]))
        cp, lattice, delta_cp = (data.get(k) for k in ("cp", "lattice", "delta_cp"))
        return cls(Coefficients(**c), data["CL_trefftz"], data["settings"],
                   Diagnostics.from_dict(data["diagnostics"]), data["timings"],
                   data.get("loading"), None if cp is None else np.array(cp), mesh,
                   None if lattice is None else np.array(lattice, dtype=float),
                   None if delta_cp is None else np.array(delta_cp, dtype=float))


@dataclass(frozen=True)
class TrimRecord:
    """A stored trim: ``feasible``, the ``reason`` where not, alpha [rad], the pitch
    controls' deflections [rad], CL, Cm and the Newton iterations."""

    feasible: bool
    reason: str
    alpha: float
    deflections: dict = field(default_factory=dict)
    CL: float = math.nan
    Cm: float = math.nan
    iterations: int = 0

    @classmethod
    def of(cls, result: TrimResult) -> "TrimRecord":
        return cls(result.feasible, result.reason, result.alpha, dict(result.deflections),
                   result.CL, result.Cm, result.iterations)

    def to_dict(self) -> dict:
        return {"feasible": self.feasible, "reason": self.reason, "alpha": self.alpha,
                "deflections": dict(self.deflections), "CL": self.CL, "Cm": self.Cm,
                "iterations": self.iterations}

    @classmethod
    def from_dict(cls, data: dict) -> "TrimRecord":
        return cls(**data)


def _plain(d: dict) -> dict:
    """``d`` as JSON would give it back (numpy scalars as numbers)."""
    return json.loads(json.dumps(d, default=lambda v: v.item() if hasattr(v, "item") else str(v)))
