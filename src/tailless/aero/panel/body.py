"""The panel method's body system: the influence of the body's panels and of the first row of
its wake, assembled once per mesh and Mach number, factorized once and reused over right-hand
sides.

Goethert's rule (:mod:`..potential.compressibility`) makes the compressible problem Laplace's
in coordinates stretched along x by 1/beta; everything here lives in that stretched space. The
collocation point of each panel is its centroid, just inside the body (self influence -1/2 of
a unit doublet). :class:`PanelBody` holds the doublet and source potential influences C and B
of the panels and their images in AVL's z image plane, with the influence of a wake's first
row folded into the columns of the panels above and below each shedding edge (its strengths
are mu_upper - mu_lower, the Kutta condition), so that

    (C + C_kutta) mu = -B sigma,

an :class:`~tailless.aero.potential.system.InfluenceSystem`. Rows of known strength behind
the first (time marching) add -C_w mu_w to the right-hand side (:meth:`PanelBody.
wake_influence`). Where the mesh and the wake row are their own mirror images in y = 0 (a
mirrored wing in a flow at beta 0), only the right-hand panels' rows are computed and the
system splits into its even and odd halves (:mod:`..potential.symmetry`).
"""

from __future__ import annotations

import numpy as np

from ...geometry.aircraft import Aircraft
from ...geometry.mesh import SurfaceMesh
from .. import kernels
from ..potential.compressibility import beta as pg_beta
from ..potential.compressibility import stretch
from ..potential.images import add_image, image_plane, reflect
from ..potential.symmetry import Mirror
from ..potential.system import InfluenceSystem
from .checks import check_coincident_panels, overlap_warnings
from .gradient import SurfaceGradient, neighbours
from .wake import Wake


class PanelBody:
    """The influence system of one panel mesh and its Kutta wake row at one Mach number
    (module docstring): the stretched centroids and unit normals, the image plane (Zsym,
    iZsym) or None, the ``mirror`` pairs or None, the ``system`` (C + C_kutta), the
    ``source`` influence B, the surface ``gradient`` operator, and the body's ``warnings``
    (overlapping components)."""

    def __init__(self, aircraft: Aircraft, mesh: SurfaceMesh, mach: float, kutta: Wake):
        check_coincident_panels(mesh)
        self.mesh, self.mach = mesh, mach
        self.beta = b = pg_beta(mach, "panel")
        self.image = image_plane(aircraft, mesh.nodes)
        self.mirror = mirror_of(mesh, kutta)
        corners = stretch(mesh.corners, b)
        self.centroids_s = stretch(mesh.centroids, b)
        va = 0.5 * np.cross(corners[:, 2] - corners[:, 0], corners[:, 3] - corners[:, 1])
        self.normals_s = va / np.linalg.norm(va, axis=1, keepdims=True)
        self.system, self.source = self._assemble(corners, mesh.is_triangle, kutta)
        self.gradient = SurfaceGradient(self.centroids_s, self.normals_s,
                                        stretch(mesh.nodes, b), *neighbours(mesh))

    def _assemble(self, corners, is_tri, kutta: Wake
                  ) -> tuple[InfluenceSystem, InfluenceSystem]:
        """(C + C_kutta, B) of the stretched panels ``corners``, and the overlap warnings: the
        whole matrices, or the even and odd halves of the right-hand rows."""
        m = self.mirror
        if m:
            own = np.arange(len(m.right))
            de, do, se, so = kernels.panel_influence_pairs(self.centroids_s[m.right], own,
                                                           corners, is_tri, m.right, m.left)
            dub, src = [de, do], [se, so]
        else:
            full_dub, full_src = kernels.panel_influence(self.centroids_s, corners, is_tri)
            np.fill_diagonal(full_dub, -0.5)
            dub, src = [full_dub], [full_src]
        self.warnings = overlap_warnings(self.mesh, self._winding(dub))
        if self.image:   # the images carry iZsym times the panels' strengths
            mirror_corners = mirror_panels(corners, is_tri, self.image[0])
            if m:
                none = np.full(len(m.right), -1)
                parts = kernels.panel_influence_pairs(self.centroids_s[m.right], none,
                                                      mirror_corners, is_tri, m.right, m.left)
            else:
                parts = kernels.panel_influence(self.centroids_s, mirror_corners, is_tri)
            for total, image in zip(dub + src, parts):
                add_image(total, image, self.image[1])
            del parts
        if len(kutta):
            influence = self.wake_influence(kutta.corners(0), m.right if m else None)
            for panels, sign in ((kutta.upper, 1.0), (kutta.lower, -1.0)):
                self._fold(dub, panels, sign * influence)
        return InfluenceSystem(tuple(dub), m), InfluenceSystem(tuple(src), m)

    def _fold(self, blocks: list, panels: np.ndarray, influence: np.ndarray) -> None:
        """Add ``influence`` (T, W) into the columns of ``panels`` (W,) of the matrix: of the
        even and odd halves of a mirror-symmetric one, with the sign of each panel's side."""
        m = self.mirror
        if not m:
            np.add.at(blocks[0].T, panels, influence.T)
            return
        pair = np.empty(m.n, dtype=int)
        pair[m.right], pair[m.left] = np.arange(len(m.right)), np.arange(len(m.left))
        side = np.ones(m.n)
        side[m.left] = -1.0
        np.add.at(blocks[0].T, pair[panels], influence.T)
        np.add.at(blocks[1].T, pair[panels], (side[panels][:, None] * influence.T))

    def wake_influence(self, corners, targets=None) -> np.ndarray:
        """(T, M) doublet potential influence at the collocation points of ``targets``
        (default all) of M unit wake panels with ``corners`` (M, 4, 3) [m] in physical
        space, their images included."""
        points = self.centroids_s if targets is None else self.centroids_s[targets]
        wake_corners = stretch(corners, self.beta)
        plain = np.zeros(len(wake_corners), dtype=bool)
        influence, _ = kernels.panel_influence(points, wake_corners, plain)
        if self.image:
            add_image(influence, kernels.panel_influence(
                points, mirror_panels(wake_corners, plain, self.image[0]), plain)[0],
                      self.image[1])
        return influence

    def _winding(self, dub: list) -> np.ndarray:
        """(N, components): the sum of each component's unit doublets at every centroid (-1
        inside a closed component, 0 outside), from the doublet matrix ``dub`` (whole, or the
        even and odd halves of its right-hand rows)."""
        mesh, m = self.mesh, self.mirror
        onehot = (mesh.component[:, None] == np.arange(len(mesh.component_names))).astype(float)
        if not m:
            return dub[0] @ onehot
        right, left = onehot[m.right], onehot[m.left]
        rows = 0.5 * (dub[0] @ (right + left) + dub[1] @ (right - left))
        images = np.empty(len(mesh.component_names), dtype=int)   # each component's image
        images[mesh.component[m.right]] = mesh.component[m.left]
        out = np.empty((mesh.n_panels, rows.shape[1]))
        out[m.right], out[m.left] = rows, rows[:, images]
        return out


def mirror_of(mesh: SurfaceMesh, kutta: Wake) -> Mirror | None:
    """The mirror pairs of the panels where the mesh and its Kutta wake row are their own
    images in y = 0 (each panel's corners and normal, the nodes, the wake's direction and
    nodes); None otherwise."""
    if abs(kutta.direction[1]) > 1e-12:
        return None
    size = float(np.ptp(mesh.nodes, axis=0).max())
    return Mirror.find(mesh.centroids, 0.0, size, point_sets=(mesh.corners,),
                       vectors=(mesh.normals,), clouds=(mesh.nodes, kutta.nodes.reshape(-1, 3)))


def mirror_panels(corners, is_triangle, z0: float) -> np.ndarray:
    """Corners (N, 4, 3) of the panels' mirror images in the plane z = z0 [m], their order
    reversed so that each image keeps the outward normal of the mirrored body (a triangle's
    repeated corner stays last). With the same doublet and source strengths times iZsym they
    make the flow symmetric (iZsym 1) or antisymmetric (-1) about the plane."""
    order = np.where(np.asarray(is_triangle)[:, None], [2, 1, 0, 0], [3, 2, 1, 0])
    return np.take_along_axis(reflect(corners, z0), order[:, :, None], axis=1)
