"""Steady 3-D panel method: constant-strength source and doublet panels, Dirichlet (Morino)
formulation (Katz & Plotkin, Low-Speed Aerodynamics, 2nd ed., ch. 12-13).

Unknowns: the doublet strength mu of every panel, equal to the perturbation potential on the
surface, with zero perturbation potential inside the body. At the collocation point just inside
each panel (its centroid, self influence -1/2):

    sum_j C_ij mu_j + sum_w C_iw (mu_upper(w) - mu_lower(w)) + sum_j B_ij sigma_j = 0,

with sigma_j = -n_j . V_rel(c_j) (flow tangency), C, B the doublet and source potential
influences (:mod:`.body`), and a prescribed wake (:mod:`.wake`) carrying the Kutta condition.
The steady solver is their composition: the body's system, factorized once, a one-row wake
along a fixed direction, and steady flight as the motion (:class:`~tailless.aero.motion.
SteadyFlight`). Surface velocity: the relative wind's tangential part plus the surface gradient
of mu (:mod:`.gradient`); Cp = (|V_rel|^2 - |q|^2) / V^2 (steady flow in the body frame, body
rates included); compressibility by Goethert's rule (:mod:`..potential.compressibility`).
Forces by pressure integration; induced drag from the Trefftz plane of the wake.

The wake's lift (the span loading's CL) is a check on the pressure-integrated one, which a mesh
too coarse for the flow gets wrong first (the ICE 101 with 6 x 6 panels a side: -12 %; 20 x 30:
-0.4 %): a result whose two lifts differ by more than LIFT_GAP (:mod:`..potential.lift_check`),
beyond the linear wake's own 1 - cos(alpha), carries a ``lift_gap`` warning in its diagnostics,
as does one whose prescribed wake passes through another surface (``wake_crossing``) or whose
components overlap (``overlap``; :mod:`.checks`).

Convergence: lift, moment and rate derivatives converge at first order in the chordwise panel
count (``benchmarks/panel_convergence.py``: AR-20 wing, 4 % section, Cm_q about c/4 -0.726 /
-0.762 / -0.780 and x_ac 0.244 / 0.248 / 0.250 c at 24 / 48 / 96 panels a side), against
second order for non-lifting flow (the sphere). The error comes from the few panels at the
trailing-edge wedge, which stay longer than the local thickness however fine the cosine
spacing; a 2-D code of the same method shows the same.
"""

from __future__ import annotations

import time
import warnings
from collections.abc import Sequence

import numpy as np

from ...conditions import FlightCondition
from ...errors import InputError
from ...geometry.aircraft import Aircraft
from ...geometry.mesh import SurfaceMesh
from .. import kernels
from ..base import FLOW_VARIABLES, Solver
from ..coefficients import coefficients
from ..diagnostics import Diagnostics
from ..loading import span_loading
from ..motion import SteadyFlight, wind_derivatives
from ..potential.images import image_plane
from ..potential.lift_check import lift_gap, lift_gap_floor, lift_gap_warning
from ..potential.range_checks import area_warnings, condition_warnings
from ..potential.sensitivity import body_coefficient_derivatives, directional
from ..potential.trefftz import trefftz_forces, trefftz_plane
from ..potential.viscous import ProfileDrag
from ..result import AeroResult
from .body import PanelBody
from .checks import wake_crossings
from .options import PanelOptions
from .wake import prescribed_wake


MESH_ADVICE = ("the mesh does not resolve the flow (thin leading edges and deflected controls "
               "need finer panels); refine it")


class PanelSolver(Solver):
    """The assembled panel method for one mesh and Mach number.

    wake_direction: the prescribed wake's direction, geometry axes (the freestream of the
    condition it is built for, or the x axis); the Trefftz plane is normal to it.
    """

    fidelity = "panel"

    def __init__(self, aircraft: Aircraft, mesh: SurfaceMesh, mach: float,
                 options: PanelOptions = PanelOptions(), profile_drag: ProfileDrag | None = None,
                 wake_direction=(1.0, 0.0, 0.0), like: "PanelSolver | None" = None):
        """profile_drag: (CD0, arm [m] from the reference point in body axes) added to every
        result; default the aircraft's cdp at the reference point. ``like``: the solver of a
        nearby configuration (the same layout at another Mach number or with a few panels
        moved), whose factorization serves this one's solves (:class:`.body.PanelBody`)."""
        t0 = time.perf_counter()
        self.profile_drag = profile_drag or (aircraft.cdp, (0.0, 0.0, 0.0))
        self.aircraft, self.mesh, self.mach, self.options = aircraft, mesh, mach, options
        self.wake = prescribed_wake(mesh, options.wake_length * aircraft.reference.span,
                                    wake_direction)
        if image_plane(aircraft, mesh.nodes) and abs(self.wake.direction[2]) > 1e-12:
            raise InputError("wake", "along " + ", ".join(f"{v:.3g}" for v in self.wake.direction),
                             "a wake along x over a z image plane (wake='x'; one along the "
                             "freestream would pass through it)")
        self.body = PanelBody(aircraft, mesh, mach, self.wake,
                              like.body if like is not None else None)
        self.beta = self.body.beta
        # one built like another keeps its checks: its results serve derivatives and
        # iterations, whose reported results come from solvers of their own
        self.warnings = (list(like.warnings) if like is not None else
                         wake_crossings(mesh, self.wake) + self.body.warnings
                         + area_warnings(float(np.clip(mesh.vector_areas[:, 2], 0.0, None).sum()),
                                         aircraft.reference))
        self._trefftz_ends = [trefftz_plane(self.wake.edge[:, k], self.wake.direction)
                              for k in (0, 1)]
        for warning in self.warnings if like is None else ():
            warnings.warn(warning.message, stacklevel=2)
        self.assembly_time = time.perf_counter() - t0

    @property
    def n_panels(self) -> int:
        return self.mesh.n_panels

    @property
    def mirror_symmetric(self) -> bool:
        return self.body.mirror is not None

    def _stretched_wind(self, condition: FlightCondition) -> np.ndarray:
        """Relative wind at the panel centroids, lateral components scaled by beta (the
        stretched problem's kinematics)."""
        wind = SteadyFlight(condition, self.aircraft.reference).relative_wind(self.mesh.centroids)
        return wind * np.array([1.0, self.beta, self.beta])

    def _sources(self, winds) -> np.ndarray:
        """Source strengths (K, N) for flow tangency under each stretched wind (N, 3)."""
        return np.stack([-np.einsum("ij,ij->i", w, self.body.normals_s) for w in winds])

    def _doublets(self, sigma: np.ndarray, direct: bool = False) -> tuple[np.ndarray, dict]:
        """Doublet strengths (K, N) for source strengths (K, N) (:meth:`~tailless.aero.
        potential.system.InfluenceSystem.solve`)."""
        return self.body.system.solve(-self.body.source.matvec(sigma), direct)

    def solve(self, conditions: Sequence[FlightCondition]) -> list[AeroResult]:
        """One result per condition; up to two by GMRES, more by one LU
        (:mod:`..potential.system`)."""
        t0 = time.perf_counter()
        winds = [self._stretched_wind(c) for c in conditions]
        sigma = self._sources(winds)
        mu, info = self._doublets(sigma)
        t_solve = (time.perf_counter() - t0) / len(conditions)
        out = []
        for k, condition in enumerate(conditions):
            t1 = time.perf_counter()
            iterative = info["method"] == "GMRES"
            diagnostics = (info["iterations"][k], info["residuals"][k]) if iterative else \
                (None, None)
            result = self._result(condition, mu[k], sigma[k], winds[k], *diagnostics)
            result.timings.update(assembly=self.assembly_time, solve=t_solve,
                                  forces=time.perf_counter() - t1)
            result.settings.update(linear_solver=info["method"])
            out.append(result)
        return out

    def _surface_flow(self, mu, wind_s, condition):
        """(Cp, stretched surface velocity) on the panels; Cp is quadratic in (mu, wind)."""
        b, n = self.beta, self.body.normals_s
        tangential = wind_s - np.einsum("ij,ij->i", wind_s, n)[:, None] * n
        q_s = tangential + self.body.gradient(mu)
        cp = (np.sum(wind_s**2, axis=1) - np.sum(q_s**2, axis=1)) / (condition.V * b) ** 2
        return cp, q_s

    def _loads(self, mu, wind_s, condition, cp=None):
        """(force [N], moment about the reference [N m], Trefftz drag [N]), geometry axes;
        ``cp``: the pressure coefficients when already computed."""
        if cp is None:
            cp, _ = self._surface_flow(mu, wind_s, condition)
        force = -(condition.dynamic_pressure * cp)[:, None] * self.mesh.vector_areas
        moment = np.cross(self.mesh.centroids - np.asarray(self.aircraft.reference.point), force)
        mu_wake = (mu[self.wake.upper] - mu[self.wake.lower]) / self.beta
        drag = trefftz_forces(*self._trefftz_ends, mu_wake, condition.V, condition.rho,
                              self.body.image)[2]
        return force.sum(0), moment.sum(0), np.array(drag)

    def _result(self, condition, mu, sigma, wind_s, iterations=None, residual=None
                ) -> AeroResult:
        b, mesh, ref = self.beta, self.mesh, self.aircraft.reference
        cp, q_s = self._surface_flow(mu, wind_s, condition)
        # physical surface velocity: perturbation (u'/beta^2, v'/beta, w'/beta)
        pert = (q_s - wind_s) * np.array([1.0 / b**2, 1.0 / b, 1.0 / b])
        velocity = SteadyFlight(condition, ref).relative_wind(mesh.centroids) + pert
        force, moment, drag = self._loads(mu, wind_s, condition, cp)
        qinf = condition.dynamic_pressure
        coeffs = coefficients(force, moment, condition, ref,
                              cdi=float(drag) / (qinf * ref.area), cd0=self.profile_drag[0],
                              cd0_arm_body=self.profile_drag[1])
        surface = {"cp": cp, "velocity": velocity, "doublet": mu / b, "source": sigma / b,
                   "wake_doublet": (mu[self.wake.upper] - mu[self.wake.lower]) / b}
        w, options = self.wake, self.options
        loading = span_loading(*self._trefftz_ends, surface["wake_doublet"], w.chord,
                               condition.V, ref)
        gap = lift_gap(coeffs.CL, loading.CL, lift_gap_floor(ref))
        settings = {"panels": self.n_panels, "wake_panels": len(self.wake), "mach": self.mach,
                    "beta": b, "far_field": kernels.FAR_FIELD,
                    "wake": "flat, along " + ", ".join(f"{v + 0.0:.6g}" for v in w.direction),
                    "n_chord": options.n_chord, "n_span": options.n_span,
                    "viscous": options.viscous, "dCD0": self.profile_drag[0] - self.aircraft.cdp}
        diagnostics = Diagnostics(
            iterations=iterations, residual=residual, checks={"lift_gap": gap},
            warnings=tuple(self.warnings + condition_warnings(condition) + lift_gap_warning(
                gap, coeffs.CL, loading.CL, condition.alpha, MESH_ADVICE)))
        return AeroResult(coeffs, condition, "panel", mesh, surface, settings, {}, loading,
                          diagnostics)

    def flow_sensitivities(self, condition: FlightCondition) -> dict:
        """Exact d(body coefficients)/dx for the flow variables
        (:mod:`..potential.sensitivity`): the base and the five directions share one LU
        factorization."""
        ref, lateral = self.aircraft.reference, np.array([1.0, self.beta, self.beta])
        d_wind = {k: v * lateral for k, v in
                  wind_derivatives(self.mesh.centroids, condition, ref).items()}
        base_wind = self._stretched_wind(condition)
        winds = [base_wind] + [d_wind[v] for v in FLOW_VARIABLES]
        mus, _ = self._doublets(self._sources(winds), direct=True)
        out = {}
        for k, var in enumerate(FLOW_VARIABLES, start=1):
            df, dm, dd = directional(lambda m, w: self._loads(m, w, condition), mus[0], mus[k],
                                     base_wind, d_wind[var], quadratic=True)
            out[var] = body_coefficient_derivatives(df, dm, float(dd), condition, ref,
                                                    self.profile_drag, var)
        return out
