"""Euler and RANS through OpenFOAM as registered fidelities: each condition one case
(:mod:`.case`), run by :mod:`.engine`, in a folder of its own under the options' ``cases``
folder, named after the aircraft, the flow angles and a digest of everything that sets the
answer, so that a later solve of the same case (a study that stopped, a derivative's base
point) reads it back. Each case records its mesh's key (the geometry with its deflections and
the mesh options) and its flow (``case.json``): a new case takes the mesh of a finished case of
the same key (the freestream turned, never the mesh), and starts from the final flow of the
nearest such case within RESTART_REACH steps (FD_STEPS) of its own where neither turns. Measured
on the A = 1 delta at 15 deg (coarse mesh): its alpha, beta and Mach neighbours, started from
it and stopped when their forces settled, took 210-390 iterations against its 418.

The coefficients come from the surface's pressure forces: ``CD`` is their drag
(``CD_nearfield``; no Trefftz plane, ``CDi`` 0). The result carries tailless's panel mesh and,
on its panels, the case's surface pressure coefficient (``surface["cp"]``, each panel the
nearest body face's), for the report and the VTK files as the other fidelities' Cp. Body rates
turn the case's frame (:func:`.case.rotating_frame`). Mach numbers of 0.9 and above are refused
(the pressure-based solver is set up for subsonic flow).

Derivatives (:func:`tailless.derivatives`, finite differences): the steps FD_STEPS (1 deg in
alpha and beta, 0.01 in p^, q^, r^, 0.02 in Mach, 2 deg of a control), large enough that the
cases' convergence (forces settled to 3e-5) costs below 0.2 % of a derivative, small enough
that the curvature of the vortex lift does too (the central difference's truncation h^2 f3 / 6
f1 is about 2e-4 at 1 deg).
"""

from __future__ import annotations

import dataclasses
import json
import math
import re
import shutil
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
from .options import CAUTION, EulerOptions, RansOptions

MAX_MACH = 0.9
NEAREST = 8      # body faces a panel's Cp is chosen among (panel_cp)
RUN_OPTIONS = ("ranks", "time_limit", "cases", "failures")   # those that do not change the
                                                              # answer
MESH_OPTIONS = ("mesh_level", "domain", "layers")  # those that change the mesh
FD_STEPS = {"alpha": math.radians(1.0), "beta": math.radians(1.0), "p": 0.01, "q": 0.01,
            "r": 0.01, "mach": 0.02, "control": math.radians(2.0)}   # (module docstring)
RESTART_REACH = 2.5     # a case starts from the finished case on its mesh whose flow is
                        # within this many steps (FD_STEPS) of its own, else from rest (and
                        # from rest where either turns: their velocities are in other frames)


class CfdSolver(Solver):
    """The cases of ``aircraft`` with one set of deflections and one Mach number, for the flow
    model of its ``options`` (Euler or RANS)."""

    fidelity = "euler"

    def __init__(self, aircraft: Aircraft, condition: FlightCondition, options: EulerOptions):
        self.fidelity = options.model
        self.aircraft, self.options, self.mach = aircraft, options, condition.M
        self.deflections = dict(condition.deflections)
        self.cells = 0
        self.mesh_key = run_key(aircraft=aircraft.to_file_dict(), deflections=self.deflections,
                                options={name: getattr(options, name, None)
                                         for name in MESH_OPTIONS}, model=options.model)

    @property
    def n_panels(self) -> int:
        return self.cells

    def folder(self, condition: FlightCondition) -> Path:
        """The case folder of ``condition``."""
        key = run_key(aircraft=self.aircraft.to_file_dict(), condition=condition.to_file_dict(),
                      options={f.name: getattr(self.options, f.name)
                               for f in self.options.fields() if f.name not in RUN_OPTIONS},
                      engine=f"rhoSimpleFoam-{self.options.model}-2")
        name = re.sub(r"[^A-Za-z0-9_.-]+", "-", self.aircraft.name).strip("-") or "aircraft"
        angles = (f"M{condition.M:.3f}-a{math.degrees(condition.alpha):+.2f}-"
                  f"b{math.degrees(condition.beta):+.2f}")
        return Path(self.options.cases) / f"{name}-{angles}-{key[:12]}"

    def flow_point(self, condition: FlightCondition) -> list[float]:
        """The condition's flow in units of the derivatives' steps (FD_STEPS): how near
        another case's flow is to it."""
        ref, v = self.aircraft.reference, condition.V
        rates = {"p": condition.p * ref.span, "q": condition.q * ref.chord,
                 "r": condition.r * ref.span}
        return [condition.alpha / FD_STEPS["alpha"], condition.beta / FD_STEPS["beta"],
                condition.M / FD_STEPS["mach"]] + [w / (2 * v) / FD_STEPS[k]
                                                    for k, w in rates.items()]

    def finished_cases(self) -> list[tuple[Path, list[float]]]:
        """The finished cases on this solver's mesh: (folder, flow point)."""
        out = []
        for record in sorted(Path(self.options.cases).glob("*/case.json")):
            data = json.loads(record.read_text())
            if data["mesh"] == self.mesh_key and (record.parent / "result.json").exists():
                out.append((record.parent, data["flow"]))
        return out

    def solve(self, conditions: Sequence[FlightCondition]) -> list[AeroResult]:
        return [self._solve(c) for c in conditions]

    def _solve(self, condition: FlightCondition) -> AeroResult:
        if condition.M >= MAX_MACH:
            raise InputError("mach", condition.M, f"below {MAX_MACH} for the CFD fidelities' "
                             "pressure-based solver")
        if dict(condition.deflections) != self.deflections:
            raise InputError("deflections", dict(condition.deflections), f"the solver's "
                             f"{self.deflections} (build one per deflection)")
        folder = self.folder(condition)
        t0 = time.perf_counter()
        mesh_from = start_from = retried = None
        if not (folder / "result.json").exists():
            point = self.flow_point(condition)
            finished = [(float(np.linalg.norm(np.subtract(flow, point))), case, any(flow[3:]))
                        for case, flow in self.finished_cases() if case != folder]
            if finished:
                distance, nearest, turns = min(finished)
                mesh_from = nearest
                if distance <= RESTART_REACH and not (turns or any(point[3:])):
                    start_from = nearest
            self._write(folder, condition, point, mesh_from, start_from)
        try:
            case = run_case(folder, self.options, mesh_from=mesh_from)
        except CaseFailed as failure:
            if self.options.failures != "retry":
                raise
            retried = failure.reason
            case = self._retry(folder, condition, mesh_from, failure)
        self.cells = case.cells
        ref = self.aircraft.reference
        c = coefficients(case.force, case.moment, condition, ref, cdi=0.0)
        c = dataclasses.replace(c, CD=c.CD_nearfield)
        mesh = panel_mesh(self.aircraft, deflections=condition.deflections)
        settings = {"cells": case.cells, "layers": case.layers,
                    "mesh_level": self.options.mesh_level,
                    "ranks": self.options.rank_count, "iterations": case.iterations,
                    "case": str(folder), "engine": ENGINES[self.options.model],
                    "mesh_from": None if mesh_from is None else str(mesh_from),
                    "start_from": None if start_from is None else str(start_from),
                    "retried": retried}
        surface = {"cp": panel_cp(folder, mesh, condition)}
        return AeroResult(c, condition, self.fidelity, mesh, surface=surface, settings=settings,
                          timings={"mesh": case.mesh_seconds, "solve": case.solve_seconds,
                                   "total": time.perf_counter() - t0},
                          diagnostics=Diagnostics(converged=True, iterations=case.iterations,
                                                  checks={"converged_by_" + case.converged: 1.0}))

    def _write(self, folder: Path, condition: FlightCondition, point: list[float],
               mesh_from: Path | None, start_from: Path | None, relaxation: float = 1.0,
               options: EulerOptions | None = None) -> None:
        write_case(folder, self.aircraft, condition, options or self.options,
                   mesh_from=mesh_from, start_from=start_from, relaxation=relaxation)
        (folder / "case.json").write_text(json.dumps({"mesh": self.mesh_key, "flow": point}))

    def _retry(self, folder: Path, condition: FlightCondition, mesh_from: Path | None,
               failure: CaseFailed):
        """The case run once more from rest, cautiously (CAUTION's relaxation, twice the
        iterations), the failed run kept beside it (``<folder>.failed``)."""
        kept = folder.with_name(folder.name + ".failed")
        shutil.rmtree(kept, ignore_errors=True)
        folder.rename(kept)
        cautious = self.options.replace(iterations=2 * self.options.iterations)
        self._write(folder, condition, self.flow_point(condition), mesh_from, None,
                    relaxation=CAUTION, options=cautious)
        try:
            return run_case(folder, cautious, mesh_from=mesh_from)
        except CaseFailed as again:
            raise CaseFailed(folder, f"{again.reason} (retried after: {failure.reason}; the "
                             f"first run kept in {kept})", again.tail) from None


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
    capabilities = Capabilities(batch=False, exact_sensitivities=False, external=True)
    fd_steps = FD_STEPS
    trim_tolerance = 1e-4    # ten times the CL and Cm its cases settle to (3e-5 of the force)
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
