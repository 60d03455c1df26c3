"""The panel method's body system, apart from its wake: the influence of the body's panels,
assembled once per mesh and Mach number, and its factorization, reused over right-hand sides.

Goethert's rule (:mod:`..potential.compressibility`) makes the compressible problem Laplace's
in coordinates stretched along x by 1/beta; everything here lives in that stretched space. The
collocation point of each panel is its centroid, just inside the body (self influence -1/2 of
a unit doublet). :class:`PanelBody` holds the doublet and source potential influences C and B
(N x N) of the panels and their images in AVL's z image plane, and the surface-gradient
operator; :meth:`PanelBody.kutta_system` folds in a wake's first row, whose strengths are
mu_upper - mu_lower (the Kutta condition), and returns the :class:`DoubletSystem`

    (C + C_kutta) mu = -B sigma - C_rest mu_rest,

whose last term is a right-hand side for wake rows of known strength (time marching).

Linear algebra: up to two right-hand sides are solved by GMRES on the dense matrix,
preconditioned by a sparse LU of its strong entries (|a_ij| >= 0.01: the panel's own and its
near neighbours' influence, about ten a row); from three on, one dense LU factorization serves
them all and every later one. On the ICE 101 with 4,176 panels: Jacobi-preconditioned GMRES
takes 151 iterations (0.78 s), the sparse-LU preconditioner 29 (0.28 s with its set-up), a
dense LU 0.6 s.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import lu_factor, lu_solve
from scipy.sparse import csc_matrix
from scipy.sparse.linalg import LinearOperator, gmres, splu

from ...errors import TaillessError
from ...geometry.aircraft import Aircraft
from ...geometry.mesh import SurfaceMesh
from .. import kernels
from ..potential.compressibility import beta as pg_beta
from ..potential.compressibility import stretch
from ..potential.images import add_image, image_plane, reflect
from .checks import check_coincident_panels, overlap_warnings
from .gradient import SurfaceGradient, neighbours
from .wake import Wake

LU_FROM = 3          # right-hand sides from which an LU factorization beats GMRES
GMRES_RTOL = 1e-10
PRECONDITIONER_THRESHOLD = 1e-2   # entries kept in the sparse preconditioner


class PanelBody:
    """The influence system of one panel mesh at one Mach number (module docstring):
    ``doublet`` and ``source`` (N, N), the stretched centroids and unit normals, the image
    plane (Zsym, iZsym) or None, the surface ``gradient`` operator, and the body's
    ``warnings`` (overlapping components)."""

    def __init__(self, aircraft: Aircraft, mesh: SurfaceMesh, mach: float):
        check_coincident_panels(mesh)
        self.mesh, self.mach = mesh, mach
        self.beta = b = pg_beta(mach, "panel")
        self.image = image_plane(aircraft, mesh.nodes)
        corners = stretch(mesh.corners, b)
        is_tri = mesh.is_triangle
        self.centroids_s = stretch(mesh.centroids, b)
        va = 0.5 * np.cross(corners[:, 2] - corners[:, 0], corners[:, 3] - corners[:, 1])
        self.normals_s = va / np.linalg.norm(va, axis=1, keepdims=True)
        dub, src = kernels.panel_influence(self.centroids_s, corners, is_tri)
        np.fill_diagonal(dub, -0.5)
        self.warnings = overlap_warnings(mesh, dub)
        if self.image:   # the images carry iZsym times the panels' strengths
            image_dub, image_src = kernels.panel_influence(
                self.centroids_s, mirror_panels(corners, is_tri, self.image[0]), is_tri)
            add_image(dub, image_dub, self.image[1])
            add_image(src, image_src, self.image[1])
            del image_dub, image_src
        self.doublet, self.source = dub, src
        self.gradient = SurfaceGradient(self.centroids_s, self.normals_s,
                                        stretch(mesh.nodes, b), *neighbours(mesh))

    def wake_influence(self, corners) -> np.ndarray:
        """(N, M) doublet potential influence at the collocation points of M unit wake panels
        with ``corners`` (M, 4, 3) [m] in physical space, their images included."""
        wake_corners = stretch(corners, self.beta)
        plain = np.zeros(len(wake_corners), dtype=bool)
        influence, _ = kernels.panel_influence(self.centroids_s, wake_corners, plain)
        if self.image:
            add_image(influence, kernels.panel_influence(
                self.centroids_s, mirror_panels(wake_corners, plain, self.image[0]),
                plain)[0], self.image[1])
        return influence

    def kutta_system(self, wake: Wake) -> "DoubletSystem":
        """The system with ``wake``'s first row of panels carrying mu_upper - mu_lower: its
        influence goes into the columns of the panels above and below each edge. The body's
        doublet matrix becomes the system's (in place: no second N x N array), so the body
        serves one system."""
        dub, self.doublet = self.doublet, None
        if dub is None:
            raise TaillessError("panel body: its doublet matrix already serves a system")
        if len(wake):
            influence = self.wake_influence(wake.corners(0))
            np.add.at(dub.T, wake.upper, influence.T)
            np.subtract.at(dub.T, wake.lower, influence.T)
        return DoubletSystem(dub, self.source)


class DoubletSystem:
    """C mu = -B sigma for K right-hand sides (module docstring): ``matrix`` C (N, N),
    ``source`` B (N, N)."""

    def __init__(self, matrix: np.ndarray, source: np.ndarray):
        self.matrix, self.source = matrix, source
        self._lu = None
        self._preconditioner = None

    def doublets(self, sigma: np.ndarray, direct: bool = False) -> tuple[np.ndarray, dict]:
        """Doublet strengths (K, N) for source strengths (K, N), and how they were found:
        {"method": "LU" or "GMRES", "iterations", "residuals" (per right-hand side, GMRES's
        final relative preconditioned residual)}. ``direct`` asks for the LU factorization
        whatever K."""
        rhs = -(self.source @ sigma.T)
        if direct or len(sigma) >= LU_FROM or self._lu is not None:
            return lu_solve(self.factorized(), rhs).T, {"method": "LU"}
        precond = self._sparse_preconditioner()
        mu = np.empty_like(sigma)
        iterations, residuals = [], []
        for k in range(len(sigma)):
            history = []
            sol, flag = gmres(self.matrix, rhs[:, k], rtol=GMRES_RTOL, atol=0.0,
                              restart=200, maxiter=2000, M=precond, callback=history.append,
                              callback_type="pr_norm")
            if flag != 0:
                raise TaillessError(f"GMRES did not converge (flag {flag}) on "
                                    f"{len(sigma[k])} panels; check the mesh")
            mu[k] = sol
            iterations.append(len(history))
            residuals.append(float(history[-1]) if history else 0.0)
        return mu, {"method": "GMRES", "iterations": iterations, "residuals": residuals}

    def factorized(self):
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


def mirror_panels(corners, is_triangle, z0: float) -> np.ndarray:
    """Corners (N, 4, 3) of the panels' mirror images in the plane z = z0 [m], their order
    reversed so that each image keeps the outward normal of the mirrored body (a triangle's
    repeated corner stays last). With the same doublet and source strengths times iZsym they
    make the flow symmetric (iZsym 1) or antisymmetric (-1) about the plane."""
    order = np.where(np.asarray(is_triangle)[:, None], [2, 1, 0, 0], [3, 2, 1, 0])
    return np.take_along_axis(reflect(corners, z0), order[:, :, None], axis=1)
