"""Steady 3-D panel method: constant-strength source and doublet panels, Dirichlet (Morino)
formulation (Katz & Plotkin, Low-Speed Aerodynamics, 2nd ed., ch. 12-13).

Unknowns: the doublet strength mu of every panel, equal to the perturbation potential on the
surface, with zero perturbation potential inside the body. At the collocation point just inside
each panel (its centroid, self influence -1/2):

    sum_j C_ij mu_j + sum_w C_iw (mu_upper(w) - mu_lower(w)) + sum_j B_ij sigma_j = 0,

with sigma_j = -n_j . V_rel(c_j) (flow tangency), C, B the doublet and source potential
influences (:mod:`tailless.aero.kernels`), and the wake (:mod:`.wake`) carrying the Kutta
condition. Surface velocity: the relative wind's tangential part plus the surface gradient of
mu (:mod:`.gradient`); Cp = (|V_rel|^2 - |q|^2) / V^2 (steady flow in the body frame, body rates
included); compressibility by Goethert's rule (:mod:`..compressibility`). Forces by pressure
integration; induced drag from the Trefftz plane of the wake. The wake's lift (the span
loading's CL) is a check on the pressure-integrated one, which a mesh too coarse for the flow
gets wrong first (the ICE 101 with 6 x 6 panels a side: -12 %; 20 x 30: -0.4 %): a result
whose two lifts differ by more than LIFT_GAP, beyond the linear wake's own 1 - cos(alpha),
carries a warning in ``settings["warnings"]``, as does one whose prescribed wake passes through
another surface (:func:`.wake.wake_crossings`) or whose components overlap
(:func:`overlap_warnings`).

Convergence: lift, moment and rate derivatives converge at first order in the chordwise panel
count (``benchmarks/panel_convergence.py``: AR-20 wing, 4 % section, Cm_q about c/4 -0.726 /
-0.762 / -0.780 and x_ac 0.244 / 0.248 / 0.250 c at 24 / 48 / 96 panels a side), against
second order for non-lifting flow (the sphere). The error comes from the few panels at the
trailing-edge wedge, which stay longer than the local thickness however fine the cosine
spacing; a 2-D code of the same method shows the same.

Linear algebra: the matrix depends only on the geometry and the Mach number. Up to two
conditions are solved by GMRES on the dense matrix, preconditioned by a sparse LU of its
strong entries (|a_ij| >= 0.01: the panel's own and its near neighbours' influence, about ten
a row); from three conditions on, one dense LU factorization is reused over the right-hand
sides. On the ICE 101 with 4,176 panels: Jacobi-preconditioned GMRES took 151 iterations
(0.78 s), the sparse-LU preconditioner 29 (0.28 s with its set-up), a dense LU 0.6 s.
"""

from __future__ import annotations

import math
import time
import warnings

import numpy as np
from scipy.linalg import lu_factor, lu_solve
from scipy.sparse import csc_matrix
from scipy.sparse.linalg import LinearOperator, gmres, splu
from scipy.spatial import cKDTree

from ...conditions import FlightCondition
from ...errors import InputError, MeshError, TaillessError
from ...geometry.aircraft import Aircraft
from ...geometry.mesh import SurfaceMesh
from .. import kernels
from ..compressibility import beta as pg_beta
from ..compressibility import stretch
from ..images import add_image, image_plane, reflect
from ..kinematics import coefficients, relative_wind
from ..loading import span_loading
from ..result import AeroResult
from ..sensitivity import (FLOW_VARIABLES, body_coefficient_derivatives, directional,
                           wind_derivatives)
from ..trefftz import trefftz_forces, trefftz_plane
from .gradient import SurfaceGradient, neighbours
from .wake import prescribed_wake, wake_crossings

LU_FROM = 3          # right-hand sides from which an LU factorization beats GMRES
GMRES_RTOL = 1e-10
PRECONDITIONER_THRESHOLD = 1e-2   # entries kept in the sparse preconditioner
LIFT_GAP = 0.05      # tolerated |CL / CL_trefftz - 1| on top of 1 - cos(alpha): a threshold
                     # chosen here (converged ICE 101 meshes stay within 1 % at low alpha)
LIFT_GAP_WORDS = "pressure-integrated CL"   # how a lift-gap warning begins


class PanelSolver:
    """Assembled panel-method system for one mesh and Mach number.

    wake_length: [reference spans]; the wake's far end then contributes below 1e-3 of CL.
    wake_direction: the wake's direction, geometry axes (the freestream of the condition it is
    built for, or the x axis); the Trefftz plane is normal to it.
    """

    def __init__(self, aircraft: Aircraft, mesh: SurfaceMesh, mach: float,
                 wake_length: float = 50.0, profile_drag=None,
                 wake_direction=(1.0, 0.0, 0.0)):
        """profile_drag: (CD0, arm [m] from the reference point in body axes) added to every
        result; default the aircraft's cdp at the reference point."""
        t0 = time.perf_counter()
        self.profile_drag = profile_drag or (aircraft.cdp, (0.0, 0.0, 0.0))
        if not (np.isfinite(wake_length) and wake_length > 0):
            raise InputError("wake_length", wake_length, "a positive length in reference spans "
                             "(default 50: its far end then changes CL below 1e-3)")
        check_coincident_panels(mesh)
        self.aircraft, self.mesh, self.mach = aircraft, mesh, mach
        self.beta = b = pg_beta(mach, "panel")
        self.wake = prescribed_wake(mesh, wake_length * aircraft.reference.span,
                                    wake_direction)
        self._image = image_plane(aircraft, mesh.nodes)
        if self._image and abs(self.wake.direction[2]) > 1e-12:
            raise InputError("wake", "along " + ", ".join(f"{v:.3g}" for v in self.wake.direction),
                             "a wake along x over a z image plane (wake='x'; one along the "
                             "freestream would pass through it)")
        self.warnings = wake_crossings(mesh, self.wake)
        self._trefftz_ends = [trefftz_plane(self.wake.edge[:, k], self.wake.direction)
                              for k in (0, 1)]
        corners = stretch(mesh.corners, b)
        is_tri = mesh.is_triangle
        self.centroids_s = stretch(mesh.centroids, b)
        va = 0.5 * np.cross(corners[:, 2] - corners[:, 0], corners[:, 3] - corners[:, 1])
        self.normals_s = va / np.linalg.norm(va, axis=1, keepdims=True)
        dub, src = kernels.panel_influence(self.centroids_s, corners, is_tri)
        np.fill_diagonal(dub, -0.5)
        self.warnings += overlap_warnings(mesh, dub)
        if self._image:   # the images carry iZsym times the panels' strengths
            image_dub, image_src = kernels.panel_influence(
                self.centroids_s, mirror_panels(corners, is_tri, self._image[0]), is_tri)
            add_image(dub, image_dub, self._image[1])
            add_image(src, image_src, self._image[1])
            del image_dub, image_src
        if len(self.wake):
            wake_corners = stretch(self.wake.corners, b)
            plain = np.zeros(len(self.wake), dtype=bool)
            wdub, _ = kernels.panel_influence(self.centroids_s, wake_corners, plain)
            if self._image:
                add_image(wdub, kernels.panel_influence(
                    self.centroids_s, mirror_panels(wake_corners, plain, self._image[0]),
                    plain)[0], self._image[1])
            np.add.at(dub.T, self.wake.upper, wdub.T)
            np.subtract.at(dub.T, self.wake.lower, wdub.T)
        self.matrix, self.source = dub, src
        for text in self.warnings:
            warnings.warn(text, stacklevel=2)
        self.gradient = SurfaceGradient(self.centroids_s, self.normals_s,
                                        stretch(mesh.nodes, b), *neighbours(mesh))
        self._lu = None
        self._preconditioner = None
        self.assembly_time = time.perf_counter() - t0

    @property
    def n_panels(self) -> int:
        return self.mesh.n_panels

    # -- kinematics in the stretched problem ---------------------------------------------
    def _stretched_wind(self, condition: FlightCondition) -> np.ndarray:
        """Relative wind at the panel centroids, lateral components scaled by beta."""
        wind = relative_wind(self.mesh.centroids, condition, self.aircraft.reference)
        return wind * np.array([1.0, self.beta, self.beta])

    # -- linear algebra ---------------------------------------------------------------------
    def doublets(self, conditions: list[FlightCondition]) -> tuple[np.ndarray, dict]:
        """Doublet strengths (K, N) for K conditions, and solver information."""
        winds = [self._stretched_wind(c) for c in conditions]
        sigma = self._sources(winds)
        rhs = -(self.source @ sigma.T)
        info = {}
        if len(conditions) >= LU_FROM or self._lu is not None:
            if self._lu is None:
                t0 = time.perf_counter()
                self._factorized()
                info["factorization_s"] = time.perf_counter() - t0
            mu = lu_solve(self._factorized(), rhs).T
            info["method"] = "LU"
        else:
            precond = self._sparse_preconditioner()
            mu = np.empty_like(sigma)
            iterations = []
            for k in range(len(conditions)):
                count = [0]

                def callback(_):
                    count[0] += 1
                sol, flag = gmres(self.matrix, rhs[:, k], rtol=GMRES_RTOL, atol=0.0,
                                  restart=200, maxiter=2000, M=precond, callback=callback,
                                  callback_type="pr_norm")
                if flag != 0:
                    raise TaillessError(f"GMRES did not converge (flag {flag}) on "
                                        f"{self.n_panels} panels; check the mesh")
                mu[k] = sol
                iterations.append(count[0])
            info.update(method="GMRES", iterations=iterations)
        return mu, {**info, "sigma": sigma, "winds": winds}

    def _sources(self, winds) -> np.ndarray:
        """Source strengths (K, N) for flow tangency under each stretched wind (N, 3)."""
        return np.stack([-np.einsum("ij,ij->i", w, self.normals_s) for w in winds])

    def _factorized(self):
        """The dense LU factorization, computed once."""
        if self._lu is None:
            self._lu = lu_factor(self.matrix)
        return self._lu

    def _sparse_preconditioner(self) -> LinearOperator:
        if self._preconditioner is None:
            rows, cols, vals = kernels.strong_entries(self.matrix, PRECONDITIONER_THRESHOLD)
            strong = csc_matrix((vals, (rows, cols)), shape=self.matrix.shape)
            lu = splu(strong, permc_spec="COLAMD")
            self._preconditioner = LinearOperator(self.matrix.shape, matvec=lu.solve)
        return self._preconditioner

    # -- results --------------------------------------------------------------------------
    def solve(self, condition: FlightCondition) -> AeroResult:
        return self.solve_many([condition])[0]

    def solve_many(self, conditions: list[FlightCondition]) -> list[AeroResult]:
        t0 = time.perf_counter()
        mu, info = self.doublets(conditions)
        t_solve = (time.perf_counter() - t0) / len(conditions)
        out = []
        for k, condition in enumerate(conditions):
            t1 = time.perf_counter()
            result = self._result(condition, mu[k], info["sigma"][k], info["winds"][k])
            result.timings.update(assembly=self.assembly_time, solve=t_solve,
                                  forces=time.perf_counter() - t1)
            result.settings.update(linear_solver=info["method"],
                                   **({"gmres_iterations": info["iterations"][k]}
                                      if "iterations" in info else {}))
            out.append(result)
        return out

    def _surface_flow(self, mu, wind_s, condition):
        """(Cp, stretched surface velocity) on the panels; Cp is quadratic in (mu, wind)."""
        b, n = self.beta, self.normals_s
        tangential = wind_s - np.einsum("ij,ij->i", wind_s, n)[:, None] * n
        q_s = tangential + self.gradient(mu)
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
                              self._image)[2]
        return force.sum(0), moment.sum(0), np.array(drag)

    def _result(self, condition, mu, sigma, wind_s) -> AeroResult:
        b, mesh, ref = self.beta, self.mesh, self.aircraft.reference
        cp, q_s = self._surface_flow(mu, wind_s, condition)
        # physical surface velocity: perturbation (u'/beta^2, v'/beta, w'/beta)
        pert = (q_s - wind_s) * np.array([1.0 / b**2, 1.0 / b, 1.0 / b])
        velocity = relative_wind(mesh.centroids, condition, ref) + pert
        force, moment, drag = self._loads(mu, wind_s, condition, cp)
        qinf = condition.dynamic_pressure
        coeffs = coefficients(force, moment, condition, ref,
                              cdi=float(drag) / (qinf * ref.area), cd0=self.profile_drag[0],
                              cd0_arm_body=self.profile_drag[1])
        surface = {"cp": cp, "velocity": velocity, "doublet": mu / b, "source": sigma / b,
                   "wake_doublet": (mu[self.wake.upper] - mu[self.wake.lower]) / b}
        w = self.wake
        loading = span_loading(*self._trefftz_ends, surface["wake_doublet"], w.chord,
                               condition.V, ref)
        gap = lift_gap(coeffs.CL, loading.CL, lift_gap_floor(ref))
        settings = {"panels": self.n_panels, "wake_panels": len(self.wake), "mach": self.mach,
                    "beta": b, "far_field": kernels.FAR_FIELD,
                    "wake": "flat, along " + ", ".join(f"{v + 0.0:.6g}" for v in w.direction),
                    "lift_gap": gap, "warnings": self.warnings + lift_gap_warning(
                        gap, coeffs.CL, loading.CL, condition.alpha)}
        return AeroResult(coeffs, condition, "panel", mesh, surface, settings, {}, loading)

    def flow_sensitivities(self, condition: FlightCondition) -> dict:
        """Exact d(body coefficients)/dx for the flow variables (:mod:`..sensitivity`): the
        base and the five directions share one LU factorization."""
        ref, lateral = self.aircraft.reference, np.array([1.0, self.beta, self.beta])
        d_wind = {k: v * lateral for k, v in
                  wind_derivatives(self.mesh.centroids, condition, ref).items()}
        base_wind = self._stretched_wind(condition)
        winds = [base_wind] + [d_wind[v] for v in FLOW_VARIABLES]
        mus = lu_solve(self._factorized(), -(self.source @ self._sources(winds).T)).T
        out = {}
        for k, var in enumerate(FLOW_VARIABLES, start=1):
            df, dm, dd = directional(lambda m, w: self._loads(m, w, condition), mus[0], mus[k],
                                     base_wind, d_wind[var], quadratic=True)
            out[var] = body_coefficient_derivatives(df, dm, float(dd), condition, ref,
                                                    self.profile_drag, var)
        return out


def lift_gap(cl: float, cl_trefftz: float, floor: float) -> float:
    """(pressure-integrated CL - the wake's CL) / |the wake's CL|, or / ``floor`` near zero
    lift (:func:`lift_gap_floor`)."""
    return (cl - cl_trefftz) / max(abs(cl_trefftz), floor)


def lift_gap_floor(reference) -> float:
    """The lift of 2 deg of alpha (a scale chosen here) at Helmbold's lift slope
    2 pi A / (2 + sqrt(A^2 + 4)) (DESIGN.md sec. 4) of the reference aspect ratio A = b^2 / S:
    the scale of the lift gap near zero lift, where a
    cambered wing's two lifts are small (a cambered A = 10 wing near its zero-lift alpha had
    its 0.0039 gap read as 7.8 % against a fixed 0.05, and warned)."""
    a = reference.span**2 / reference.area
    return 2 * math.pi * a / (2 + math.sqrt(a * a + 4)) * math.radians(2.0)


def mirror_panels(corners, is_triangle, z0: float) -> np.ndarray:
    """Corners (N, 4, 3) of the panels' mirror images in the plane z = z0 [m], their order
    reversed so that each image keeps the outward normal of the mirrored body (a triangle's
    repeated corner stays last). With the same doublet and source strengths times iZsym they
    make the flow symmetric (iZsym 1) or antisymmetric (-1) about the plane."""
    order = np.where(np.asarray(is_triangle)[:, None], [2, 1, 0, 0], [3, 2, 1, 0])
    return np.take_along_axis(reflect(corners, z0), order[:, :, None], axis=1)


def check_coincident_panels(mesh: SurfaceMesh) -> None:
    """Refuse a mesh in which panels of two components share their centroids (within 1e-9 of
    the mesh's size): the end caps of a surface standing on another's end section (a winglet
    on a wing tip at equal chordwise counts) cross along their mean lines. A doublet panel's
    potential jumps at its own centroid, and the influence matrix is singular."""
    size = np.ptp(mesh.nodes, axis=0).max()
    pairs = cKDTree(mesh.centroids).query_pairs(1e-9 * size, output_type="ndarray")
    if not len(pairs):
        return
    comp = mesh.component[pairs]
    pairs, comp = pairs[comp[:, 0] != comp[:, 1]], comp[comp[:, 0] != comp[:, 1]]
    if len(pairs):
        a, b = (mesh.component_names[k] for k in comp[0])
        raise MeshError(f"panel mesh: {len(pairs)} panel(s) of different components share "
                        f"their centroids (first between '{a}' and '{b}': a surface standing "
                        "on another's end section, their end caps crossing); the panel method "
                        "needs such a junction as one closed surface: give the second surface's "
                        "sections to the first (a surface may turn by up to 90 deg, as from a "
                        "wing to its winglet), or use the vortex lattice (fidelity 'vlm')")


def overlap_warnings(mesh: SurfaceMesh, doublet: np.ndarray) -> list[str]:
    """Warnings for components that reach into one another: panel centroids inside another
    closed component, where the unit doublets of that component's panels (``doublet``, the
    (N, N) potential influence with -1/2 on the diagonal) sum to -1 (0 outside). Each
    component's inside is held at zero perturbation potential, so overlapping volumes make
    the solution void (a fin whose root lay inside a 12 % wing raised CL by 15 % at beta 0)."""
    out, names = [], mesh.component_names
    for k in range(len(names)) if len(names) > 1 else ():
        mine = mesh.component == k
        winding = doublet @ mine.astype(float)
        others = mesh.component[~mine & (winding < -0.5)]
        for j in np.unique(others):
            out.append(f"panel method: {int((others == j).sum())} panel(s) of '{names[j]}' lie "
                       f"inside '{names[k]}': overlapping components make the solution void; "
                       "move the surfaces apart (or end one at the other's surface)")
    return out


def lift_gap_warning(gap: float, cl: float, cl_trefftz: float, alpha: float) -> list[str]:
    """A warning when the :func:`lift_gap` ``gap`` exceeds LIFT_GAP + 1 - cos(alpha) [rad]."""
    if abs(gap) <= LIFT_GAP + 1 - math.cos(alpha):
        return []
    return [f"{LIFT_GAP_WORDS} {cl:.4f} differs from the wake's Trefftz-plane CL "
            f"{cl_trefftz:.4f} by {100 * gap:+.1f} %: the mesh does not resolve the flow (thin "
            "leading edges and deflected controls need finer panels); refine it"]
