"""The panel method marched in time: a rigid aircraft in a prescribed motion with a prescribed
wake, in the body frame.

The wake is the steady solver's sheet along its direction (:mod:`.steady`), cut into rows a
step's flight (V dt) long, fixed to the body: row 0, from the trailing edge to SHED of a step
behind it, carries this step's jump mu_upper - mu_lower (the Kutta condition, folded into the
body's matrix, which is assembled with that short row and factorized once a run); row r the
jump of r steps before (Katz & Plotkin, Low-Speed Aerodynamics, 2nd ed., sec. 13.12, their wake
carried downstream a panel a step), so that the vorticity shed in a step, at the rows' edges,
lies where its middle was shed. Each row's influence at the collocation points is computed once, when first
needed, and kept while the rows fit in BANK_BYTES. Pressures by the unsteady Bernoulli
equation in the body frame, Cp = (|W|^2 - |q|^2) / V^2 - 2 (d phi / dt) / V^2 (phi = mu /
beta the perturbation potential on the surface, d/dt by the second-order backward difference,
first order at the first step), the surface velocity q as the steady solver's; compressibility
quasi-steady (Goethert's rule at the mean Mach number). The frequency-domain solve
(:mod:`.harmonic`) gives its first harmonics at small amplitude in one solve.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ...conditions import FlightCondition
from ...errors import InputError
from ...geometry.aircraft import Aircraft
from .. import kernels
from ..coefficients import HARMONIC, coefficients
from ..history import UnsteadyHistory, check_run, time_step
from ..motion import Motion
from ..potential.compressibility import stretch
from .body import PanelBody
from .options import PanelOptions
from .wake import Wake, prescribed_wake

SHED = 0.5                # row 0's length, in a step's flight (rows r >= 1 a step long behind
                          # it): the vorticity shed in a step then lies at its mean place
BANK_BYTES = 2**32        # the most memory [bytes] the rows' kept influence may take


def time_march(aircraft: Aircraft, motion: Motion, condition: FlightCondition, steps: int,
               dt: float | None = None, options: PanelOptions | None = None, *,
               progress: Callable[[int, int, str], None] | None = None,
               **settings) -> UnsteadyHistory:
    """March the panel method of ``aircraft`` (its mesh at the fidelity 'panel' options, as
    :func:`tailless.solve` takes them) through ``steps`` steps of ``dt`` [s] (default: the
    flight of 1/16 reference chord) in ``motion`` (a :class:`~tailless.aero.motion.Motion`)
    from rest: an impulsive start into the motion at t = dt; ``condition`` the mean flight
    condition (speed, density, Mach number, the wake's direction and the wind axes of CL).
    ``progress(done, total, step)`` is called every 10 steps. The history's ``circulation``
    holds the wake's jumps (T, W) [m^2/s]."""
    from ..registry import get_fidelity
    check_run(motion, steps)
    if aircraft.z_symmetry:
        raise InputError("z_symmetry", aircraft.z_symmetry, "0: the panel method's time "
                         "marching has no image plane yet")
    dt = time_step(aircraft, condition, dt)
    ref = aircraft.reference
    panel = get_fidelity("panel")
    solver = panel.build_solver(aircraft, condition, panel.setup(aircraft, options, **settings))
    mesh, b = solver.mesh, solver.beta
    step = condition.V * dt
    body = PanelBody(aircraft, mesh, condition.M, prescribed_wake(mesh, SHED * step,
                                                                  solver.wake.direction))
    rows = _Rows(mesh, solver.wake.direction, step, body.centroids_s, b, steps)
    lateral = np.array([1.0, b, b])
    jumps = np.zeros((steps + 1, len(rows.wake)))
    before = np.zeros((2, mesh.n_panels))
    values = np.zeros((len(HARMONIC), steps))
    up, low = rows.wake.upper, rows.wake.lower
    for n in range(1, steps + 1):
        t = n * dt
        wind_s = motion.relative_wind(mesh.centroids, t) * lateral
        sigma = -np.einsum("ij,ij->i", wind_s, body.normals_s)
        rhs = -body.source.matvec(sigma) - rows.potential(jumps, n)
        mu = body.system.solve(rhs[None], direct=True)[0][0]
        jumps[n] = mu[up] - mu[low]
        rate = ((mu - before[0]) if n == 1 else
                (1.5 * mu - 2.0 * before[0] + 0.5 * before[1])) / dt
        before = np.stack([mu, before[0]])
        cp, _ = solver._surface_flow(mu, wind_s, condition)
        cp = cp - 2.0 * (rate / b) / condition.V**2
        force = -(condition.dynamic_pressure * cp)[:, None] * mesh.vector_areas
        moment = np.cross(mesh.centroids - np.asarray(ref.point), force)
        c = coefficients(force.sum(0), moment.sum(0), condition, ref, cdi=0.0)
        values[:, n - 1] = [getattr(c, k) for k in HARMONIC]
        if progress and (n % 10 == 0 or n == steps):
            progress(n, steps, f"t = {t:.4g} s")
    settings_out = {"panels": mesh.n_panels, "wake_panels": len(rows.wake), "dt": dt,
                    "mach": condition.M, "steps": steps}
    return UnsteadyHistory(np.arange(1, steps + 1) * dt,
                           {k: values[i] for i, k in enumerate(HARMONIC)}, jumps[1:] / b,
                           settings_out)


class _Rows:
    """The wake's rows behind row 0, row r from r - 1 + SHED to r + SHED steps' flight
    ``step`` [m] behind the trailing edge along ``direction``, and their doublet potential at the stretched
    collocation points per unit strength, computed when first needed and kept while it fits
    in BANK_BYTES."""

    def __init__(self, mesh, direction, step: float, centroids_s, beta: float, steps: int):
        self.wake = Wake.behind(mesh, direction)
        for r in range(steps):
            self.wake.extend(self.wake.nodes[0] + (r + SHED) * step * self.wake.direction)
        self.centroids_s, self.beta = centroids_s, beta
        size = steps * len(centroids_s) * len(self.wake) * 8
        self.kept: dict[int, np.ndarray] | None = {} if size <= BANK_BYTES else None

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

    def potential(self, jumps: np.ndarray, n: int) -> np.ndarray:
        """(N,) the potential of rows 1 .. n - 1 at step n, row r with the jump of step n - r
        (``jumps`` (steps + 1, W))."""
        total = np.zeros(len(self.centroids_s))
        for r in range(1, n):
            total += self.influence(r) @ jumps[n - r]
        return total
