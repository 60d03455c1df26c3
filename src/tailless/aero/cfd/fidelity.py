"""Euler and RANS through OpenFOAM as registered fidelities: each condition one case
(:mod:`.case`), run by :mod:`.engine`, in a folder of its own under the options' ``cases``
folder, named after the aircraft, the flow angles and a digest of everything that sets the
answer, so that a later solve of the same case (a study that stopped, a derivative's base
point) reads it back. A solver's later cases take its first case's mesh.

The coefficients come from the surface's pressure forces: ``CD`` is their drag
(``CD_nearfield``; no Trefftz plane, ``CDi`` 0). The result carries tailless's panel mesh and,
on its panels, the case's surface pressure coefficient (``surface["cp"]``, each panel the
nearest body face's), for the report and the VTK files as the other fidelities' Cp. Rates
(p, q, r) are refused (the rotating frame is not built yet), as are Mach numbers of 0.9 and
above (the pressure-based solver is set up for subsonic flow).
"""

from __future__ import annotations

import dataclasses
import math
import re
import time
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

from ...conditions import FlightCondition
from ...errors import CaseFailed, InputError
from ...geometry.aircraft import Aircraft
from ...geometry.meshing import panel_mesh
from ..base import Capabilities, Fidelity, Solver
from ..coefficients import coefficients
from ..diagnostics import Diagnostics
from ..result import AeroResult
from ..run_folder import run_key
from .case import write_case
from .engine import run_case
from .options import EulerOptions, RansOptions

MAX_MACH = 0.9
NEAREST = 8      # body faces a panel's Cp is chosen among (panel_cp)
RUN_OPTIONS = ("ranks", "time_limit", "cases")   # the options that do not change the answer


class CfdSolver(Solver):
    """The cases of ``aircraft`` with one set of deflections and one Mach number, for the flow
    model of its ``options`` (Euler or RANS)."""

    fidelity = "euler"

    def __init__(self, aircraft: Aircraft, condition: FlightCondition, options: EulerOptions):
        self.fidelity = options.model
        self.aircraft, self.options, self.mach = aircraft, options, condition.M
        self.deflections = dict(condition.deflections)
        self.cells = 0
        self.base: Path | None = None      # its first finished case, whose mesh the others take

    @property
    def n_panels(self) -> int:
        return self.cells

    def folder(self, condition: FlightCondition) -> Path:
        """The case folder of ``condition``."""
        key = run_key(aircraft=self.aircraft.to_file_dict(), condition=condition.to_file_dict(),
                      options={f.name: getattr(self.options, f.name)
                               for f in self.options.fields() if f.name not in RUN_OPTIONS},
                      engine=f"rhoSimpleFoam-{self.options.model}-1")
        name = re.sub(r"[^A-Za-z0-9_.-]+", "-", self.aircraft.name).strip("-") or "aircraft"
        angles = (f"M{condition.M:.3f}-a{math.degrees(condition.alpha):+.2f}-"
                  f"b{math.degrees(condition.beta):+.2f}")
        return Path(self.options.cases) / f"{name}-{angles}-{key[:12]}"

    def solve(self, conditions: Sequence[FlightCondition]) -> list[AeroResult]:
        return [self._solve(c) for c in conditions]

    def _solve(self, condition: FlightCondition) -> AeroResult:
        if any((condition.p, condition.q, condition.r)):
            raise InputError("rates", (condition.p, condition.q, condition.r), "0 for the "
                             "CFD fidelities (their rotating frame is not built yet)")
        if condition.M >= MAX_MACH:
            raise InputError("mach", condition.M, f"below {MAX_MACH} for the CFD fidelities' "
                             "pressure-based solver")
        if dict(condition.deflections) != self.deflections:
            raise InputError("deflections", dict(condition.deflections), f"the solver's "
                             f"{self.deflections} (build one per deflection)")
        folder = self.folder(condition)
        t0 = time.perf_counter()
        mesh_from = None
        if not (folder / "result.json").exists():
            mesh_from = self.base
            write_case(folder, self.aircraft, condition, self.options, mesh_from=mesh_from)
        case = run_case(folder, self.options, mesh_from=mesh_from)
        self.cells, self.base = case.cells, self.base or folder
        ref = self.aircraft.reference
        c = coefficients(case.force, case.moment, condition, ref, cdi=0.0)
        c = dataclasses.replace(c, CD=c.CD_nearfield)
        mesh = panel_mesh(self.aircraft, deflections=condition.deflections)
        settings = {"cells": case.cells, "layers": case.layers,
                    "mesh_level": self.options.mesh_level,
                    "ranks": self.options.rank_count, "iterations": case.iterations,
                    "case": str(folder), "engine": ENGINES[self.options.model],
                    "mesh_from": None if mesh_from is None else str(mesh_from)}
        surface = {"cp": panel_cp(folder, mesh, condition)}
        return AeroResult(c, condition, self.fidelity, mesh, surface=surface, settings=settings,
                          timings={"mesh": case.mesh_seconds, "solve": case.solve_seconds,
                                   "total": time.perf_counter() - t0},
                          diagnostics=Diagnostics(converged=True, iterations=case.iterations,
                                                  checks={"converged_by_" + case.converged: 1.0}))


def panel_cp(folder: Path, mesh, condition: FlightCondition) -> np.ndarray:
    """(N,) the pressure coefficient on the panels of ``mesh``, (p - p_inf) / q_inf: each
    panel's the nearest body face's of the case in ``folder`` (its ``surfaces`` output) among
    the NEAREST nearest on the panel's side (not behind it along its normal: on a thin wing
    the cells are thicker than the wing, and the other side's faces are as near)."""
    written = sorted((folder / "postProcessing" / "surface").glob("*/p_body.raw"),
                     key=lambda p: float(p.parent.name))
    if not written:
        raise CaseFailed(folder, "no surface pressure written (postProcessing/surface)")
    faces = np.loadtxt(written[-1], comments="#", ndmin=2)
    count = min(NEAREST, len(faces))
    distance, near = cKDTree(faces[:, :3]).query(mesh.centroids, k=count)
    near, distance = near.reshape(len(mesh.centroids), count), distance.reshape(near.shape)
    offset = faces[near, :3] - mesh.centroids[:, None]
    behind = np.einsum("pkj,pj->pk", offset, mesh.normals) < -0.25 * distance
    pick = np.where(behind.all(axis=1), 0, np.argmax(~behind, axis=1))
    chosen = near[np.arange(len(near)), pick]
    return (faces[chosen, 3] - condition.atmosphere[2]) / condition.dynamic_pressure


class Euler(Fidelity):
    """Euler (inviscid) flow by OpenFOAM's rhoSimpleFoam on a snappyHexMesh mesh (module
    docstring)."""

    name = "euler"
    title = "Euler (OpenFOAM)"
    level = 3
    elements = "cells"
    Options = EulerOptions
    capabilities = Capabilities(batch=False, exact_sensitivities=False, external=True,
                                rates=False)
    study_resolution = {"default": {"mesh_level": "medium"}, "quick": {"mesh_level": "coarse"}}

    def build_solver(self, aircraft: Aircraft, condition: FlightCondition,
                     options: EulerOptions, like: Solver | None = None) -> CfdSolver:
        """The cases of ``condition``'s deflections and Mach number."""
        return CfdSolver(aircraft, condition, options)


class Rans(Euler):
    """Reynolds-averaged Navier-Stokes flow (Spalart-Allmaras, wall functions, prism layers) by
    the same engine and cases (:mod:`.case`)."""

    name = "rans"
    title = "RANS, Spalart-Allmaras (OpenFOAM)"
    level = 4
    Options = RansOptions


ENGINES = {"euler": "OpenFOAM rhoSimpleFoam (inviscid: slip walls)",
           "rans": "OpenFOAM rhoSimpleFoam (Spalart-Allmaras, wall functions)"}
FIDELITY = Euler()
RANS = Rans()
