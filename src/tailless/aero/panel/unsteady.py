"""The panel method marched in time: a rigid aircraft in a prescribed motion with a prescribed
or a free wake (:mod:`.free_wake`), in the body frame.

The prescribed wake is the steady solver's sheet along its direction (:mod:`.steady`), cut into
rows a step's flight (V dt) long, fixed to the body: row 0, from the trailing edge to SHED of a step
behind it, carries this step's jump mu_upper - mu_lower (the Kutta condition, folded into the
body's matrix, which is assembled with that short row and factorized once a run); row r the
jump of r steps before (Katz & Plotkin, Low-Speed Aerodynamics, 2nd ed., sec. 13.12, their wake
carried downstream a panel a step), so that the vorticity shed in a step, at the rows' edges,
lies where its middle was shed. Each row's influence at the collocation points is computed
once, when first needed, and kept while the rows fit in BANK_BYTES. A run given a folder keeps
its state and ParaView snapshots there, to resume (:mod:`..run_folder`). Pressures by the
unsteady Bernoulli equation in the body frame, Cp = (|W|^2 - |q|^2) / V^2 - 2 (d phi / dt) /
V^2 (phi = mu / beta the perturbation potential on the surface, d/dt by the second-order
backward difference, first order at the first step), the surface velocity q as the steady
solver's; compressibility quasi-steady (Goethert's rule at the mean Mach number). The
frequency-domain solve
(:mod:`.harmonic`) gives its first harmonics at small amplitude in one solve.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from pathlib import Path

import numpy as np

from ...conditions import FlightCondition
from ...errors import InputError
from ...geometry.aircraft import Aircraft
from .. import kernels
from ..coefficients import coefficients
from ..history import RunState, UnsteadyHistory, check_free_wake, check_run, time_step
from ..motion import Motion
from ..potential.compressibility import stretch
from ..run_folder import RunFolder, run_key
from ...geometry.mesh import SurfaceMesh
from .body import PanelBody
from .free_wake import THETA, PanelFreeWake
from .options import PanelOptions
from .wake import Wake, prescribed_wake

WAKES = ("prescribed", "free")   # "free": .free_wake
STORE_EVERY = 50          # steps between a run's stored states and snapshots (its folder)
SHED = 0.5                # row 0's length, in a step's flight (rows r >= 1 a step long behind
                          # it): the vorticity shed in a step then lies at its mean place
BANK_BYTES = 2**32        # the most memory [bytes] the rows' kept influence may take


def time_march(aircraft: Aircraft, motion: Motion, condition: FlightCondition, steps: int,
               dt: float | None = None, options: PanelOptions | None = None, *,
               progress: Callable[[int, int, str], None] | None = None,
               folder: str | Path | None = None, every: int = STORE_EVERY,
               wake: str = "prescribed", core: float | None = None,
               theta: float | None = THETA, **settings) -> UnsteadyHistory:
    """March the panel method of ``aircraft`` (its mesh at the fidelity 'panel' options, as
    :func:`tailless.solve` takes them) through ``steps`` steps of ``dt`` [s] (default: the
    flight of 1/16 reference chord) in ``motion`` (a :class:`~tailless.aero.motion.Motion`)
    from rest: an impulsive start into the motion at t = dt; ``condition`` the mean flight
    condition (speed, density, Mach number, the wake's direction and the wind axes of CL).
    ``progress(done, total, step)`` is called every 10 steps. ``folder``: where the run keeps
    its state and its snapshots (the surface with Cp and mu, the wake's rows with their
    strengths) every ``every`` steps and at the end, a killed or shorter run of the same
    settings and motion going on from its last stored step (:mod:`..run_folder`). The
    history's ``circulation`` holds the wake's jumps (T, W) [m^2/s]. ``wake``: "prescribed"
    (the rows fixed to the body along the steady wake's direction) or "free"
    (:mod:`.free_wake`: its segments' core radius ``core`` [m], its sums by the treecode with
    opening ratio ``theta``, None: direct sums)."""
    from ..registry import get_fidelity
    check_run(motion, steps)
    if isinstance(every, bool) or not isinstance(every, int) or not 1 <= every <= 100_000:
        raise InputError("every", every, "a whole number from 1 to 100,000")
    if wake not in WAKES:
        raise InputError("wake", wake, " or ".join(repr(w) for w in WAKES))
    check_free_wake(wake == "free", core, theta)
    if aircraft.z_symmetry:
        raise InputError("z_symmetry", aircraft.z_symmetry, "0: the panel method's time "
                         "marching has no image plane yet")
    dt = time_step(aircraft, condition, dt)
    ref = aircraft.reference
    panel = get_fidelity("panel")
    prepared = panel.setup(aircraft, options, **settings)
    solver = panel.build_solver(aircraft, condition, prepared)
    mesh, b = solver.mesh, solver.beta
    step = condition.V * dt
    lateral = np.array([1.0, b, b])
    body = PanelBody(aircraft, mesh, condition.M, prescribed_wake(mesh, SHED * step,
                                                                  solver.wake.direction))
    rows = _Rows(mesh, solver.wake.direction, step, body.centroids_s, b, steps,
                 kept=wake == "prescribed")
    free = (PanelFreeWake(rows, body, step, dt, ref.chord, core, theta) if wake == "free"
            else None)
    run = _Run(motion, steps, mesh, dt, len(solver.wake), rows.wake if free else None)
    store = None if folder is None else RunFolder(folder)
    key = run_key(aircraft=aircraft.to_file_dict(), condition=condition.to_file_dict(),
                  options=dataclasses.asdict(prepared), dt=dt, method="panel",
                  **({} if free is None else {"wake": wake, "core": free.core,
                                              "theta": free.theta}))
    start = 0 if store is None else run.resume(store.load(key), store.path)
    settings_out = {"panels": mesh.n_panels, "wake_panels": len(solver.wake), "dt": dt,
                    "mach": condition.M, "steps": steps, "resumed_at": start, "wake": wake}
    if start >= steps:
        return run.history(settings_out, b)
    up, low = rows.wake.upper, rows.wake.lower
    for n in range(start + 1, steps + 1):
        t = n * dt
        wind_s = run.winds(n)[0] * lateral
        sigma = -np.einsum("ij,ij->i", wind_s, body.normals_s)
        rhs = -body.source.matvec(sigma) - (free or rows).potential(run.shed, n)
        mu = body.system.solve(rhs[None], direct=True)[0][0]
        run.shed[n] = mu[up] - mu[low]
        before = run.before
        rate = ((mu - before[0]) if n == 1 else
                (1.5 * mu - 2.0 * before[0] + 0.5 * before[1])) / dt
        run.before = np.stack([mu, before[0]])
        cp, _ = solver._surface_flow(mu, wind_s, condition)
        cp = cp - 2.0 * (rate / b) / condition.V**2
        force = -(condition.dynamic_pressure * cp)[:, None] * mesh.vector_areas
        moment = np.cross(mesh.centroids - np.asarray(ref.point), force)
        run.record(n, coefficients(force.sum(0), moment.sum(0), condition, ref, cdi=0.0))
        stored = store is not None and (n % every == 0 or n == steps)
        if stored:
            store.snapshot(n, t, *rows.snapshot(mesh, cp, mu / b, run.shed, n))
        if free is not None:
            run.wake_speed[n - 1] = free.convect(
                mu, sigma, run.shed, n, lambda points: motion.relative_wind(points, t))
        if stored:
            store.save(key, **run.state(n))
        if progress and (n % 10 == 0 or n == steps):
            progress(n, steps, f"t = {t:.4g} s")
    return run.history(settings_out, b)


class _Run(RunState):
    """The panel method's run state (:class:`~..history.RunState`): the wake's jumps as the
    shed strengths, mu one and two steps back, and a free wake's node rows (``free``: its
    :class:`.wake.Wake`, or None)."""

    def __init__(self, motion, steps: int, mesh, dt: float, edges: int, free: Wake | None):
        super().__init__(motion, steps, edges, mesh.n_panels, dt)
        self.mesh, self.free = mesh, free

    def extra(self) -> dict:
        return {} if self.free is None else {"wake_nodes": self.free.nodes}

    def take(self, state: dict) -> None:
        if self.free is not None:
            self.free.nodes[:] = state["wake_nodes"]

    def winds(self, n: int) -> tuple[np.ndarray]:
        """The relative wind at step ``n`` at the panels' centroids."""
        wind = self.motion.relative_wind(self.mesh.centroids, n * self.dt)
        self.digest(n, wind)
        return (wind,)


class _Rows:
    """The wake's rows: row 0 from the trailing edge to SHED steps' flight ``step`` [m] behind
    it along ``direction``, row r from r - 1 + SHED to r + SHED (one row more than ``steps``,
    where a free wake moves its last); and their doublet potential at the stretched collocation
    points per unit strength, computed when needed and (``kept``: rows fixed to the body) kept
    while it fits in BANK_BYTES."""

    def __init__(self, mesh, direction, step: float, centroids_s, beta: float, steps: int,
                 kept: bool = True):
        self.wake = Wake.behind(mesh, direction)
        for r in range(steps + 1):
            self.wake.extend(self.wake.nodes[0] + (r + SHED) * step * self.wake.direction)
        self.centroids_s, self.beta = centroids_s, beta
        size = steps * len(centroids_s) * len(self.wake) * 8
        self.kept: dict[int, np.ndarray] | None = {} if kept and size <= BANK_BYTES else None

    def influence(self, r: int) -> np.ndarray:
        """(N, W) the doublet potential of row r's panels per unit strength."""
        if self.kept is not None and r in self.kept:
            return self.kept[r]
        plain = np.zeros(len(self.wake), dtype=bool)
        out, _ = kernels.panel_influence(self.centroids_s,
                                         stretch(self.wake.corners(r), self.beta), plain)
        if self.kept is not None:
            self.kept[r] = out
        return out

    def snapshot(self, mesh, cp, mu, jumps: np.ndarray, n: int) -> tuple:
        """(mesh, cell data) of the surface (its Cp and physical doublet ``mu``) and the wake
        rows 0 .. n - 1 at step ``n`` (row r with the jump of step n - r, over beta: the
        strengths of ``jumps``, stretched), component 0 the body, 1 the wake."""
        corners = np.concatenate([mesh.corners, self.wake.corners(slice(0, n))])
        panels = np.arange(4 * len(corners)).reshape(-1, 4)
        panels[:mesh.n_panels][mesh.is_triangle, 3] = -1
        wake = jumps[n - np.arange(n)].ravel() / self.beta
        out = SurfaceMesh(corners.reshape(-1, 3), panels,
                          np.r_[np.zeros(mesh.n_panels, dtype=int), np.ones(len(wake), dtype=int)],
                          ("body", "wake"))
        return out, {"doublet": np.r_[mu, wake], "Cp": np.r_[cp, np.zeros(len(wake))]}

    def potential(self, jumps: np.ndarray, n: int) -> np.ndarray:
        """(N,) the potential of rows 1 .. n - 1 at step n, row r with the jump of step n - r
        (``jumps`` (steps + 1, W))."""
        total = np.zeros(len(self.centroids_s))
        for r in range(1, n):
            total += self.influence(r) @ jumps[n - r]
        return total
