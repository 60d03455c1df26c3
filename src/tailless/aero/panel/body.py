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

an :class:`~tailless.aero.potential.system.InfluenceSystem`. Where the mesh and the wake row
are their own mirror images in y = 0 (a mirrored wing in a flow at beta 0), only the
right-hand panels' rows are computed and the system splits into its even and odd halves
(:mod:`..potential.symmetry`).

A nearby configuration (the same mesh at another Mach number, or with a deflection's panels
moved) is solved on this factorization (``PanelBody(..., near=...)``): a deflection assembles
only the rows and columns of the panels it moves, and both keep the base's choice of which
panel pairs are far enough to be point singularities (FAR_FIELD diameters): where that choice
flips with the geometry, the influence jumps by the far-field formula's error (CL of the ICE
101 at 3,160 panels jumps by about 2e-7 between Mach numbers 0.0025 apart), which a
derivative taken across it would see as a slope.
"""

from __future__ import annotations

import numpy as np
from scipy.sparse import csr_matrix

from ...geometry.aircraft import Aircraft
from ...geometry.mesh import SurfaceMesh
from .. import kernels
from ..potential.compressibility import beta as pg_beta
from ..potential.compressibility import stretch
from ..potential.images import add_image, image_plane, reflect
from ..potential.symmetry import Mirror
from ..potential.system import InfluenceSystem, RefinedSystem, updated
from .checks import check_coincident_panels, overlap_warnings
from .gradient import SurfaceGradient, neighbours
from .wake import Wake


class PanelBody:
    """The influence system of one panel mesh and its Kutta wake row at one Mach number
    (module docstring): the stretched centroids and unit normals, the image plane (Zsym,
    iZsym) or None, the ``mirror`` pairs or None, the ``system`` (C + C_kutta), the
    ``source`` influence B, the surface ``gradient`` operator, and the body's ``warnings``
    (overlapping components)."""

    def __init__(self, aircraft: Aircraft, mesh: SurfaceMesh, mach: float, kutta: Wake,
                 near: "PanelBody | None" = None):
        """``near``: the body of a nearby configuration whose factorization serves this one's
        solves (:class:`~tailless.aero.potential.system.RefinedSystem`) and whose choice of
        far-field pairs this one keeps (the influence then varies smoothly between the two):
        the same mesh at another Mach number (assembled whole), or the same Mach number with
        panels a deflection moved or a wake along another freestream (only the rows and
        columns of the panels that moved or shed it assembled)."""
        if near is not None and not isinstance(near.system, InfluenceSystem):
            near = None   # only a system factorized itself serves another
        moved = moved_panels(mesh, near.mesh) if near is not None else None
        if moved is None:
            check_coincident_panels(mesh)   # (a near body's mesh is a checked one, moved a little)
        self.mesh, self.mach = mesh, mach
        self.beta = b = pg_beta(mach, "panel")
        self.image = image_plane(aircraft, mesh.nodes)
        self.mirror = (mirror_of(mesh, kutta) if moved is None or len(moved) else
                       near.mirror if np.array_equal(kutta.direction, near.wake_direction) else
                       mirror_of(mesh, kutta))
        self.wake_direction = np.array(kutta.direction)
        self.corners_s = corners = stretch(mesh.corners, b)
        self.kutta_s = stretch(kutta.corners(0), b) if len(kutta) else np.zeros((0, 4, 3))
        self.centroids_s = stretch(mesh.centroids, b)
        va = 0.5 * np.cross(corners[:, 2] - corners[:, 0], corners[:, 3] - corners[:, 1])
        self.normals_s = va / np.linalg.norm(va, axis=1, keepdims=True)
        if moved is None or near.kutta_s.shape != self.kutta_s.shape:
            near = None
        self._branch_body = near
        if near is not None and near.mach == mach:
            self.warnings = near.warnings
            shed = np.flatnonzero(np.any(self.kutta_s != near.kutta_s, axis=(1, 2)))
            columns = np.union1d(moved, np.concatenate([kutta.upper[shed], kutta.lower[shed]]))
            self.system, self.source = (
                self._updated(near, mesh.is_triangle, kutta, moved, columns) if len(columns)
                else (near.system, near.source))
        else:
            self.system, self.source = self._assemble(mesh.is_triangle, kutta)
            if near is not None:
                own = self.system
                self.system = RefinedSystem(own.matvec, near.system, lambda: own)
        self.neighbours = near.neighbours if near is not None else neighbours(mesh)
        self.gradient = SurfaceGradient(self.centroids_s, self.normals_s,
                                        stretch(mesh.nodes, b), *self.neighbours)

    def _potentials(self, targets, select, is_tri, pairs=None):
        """:func:`~tailless.aero.kernels.panel_influence` (or, with ``pairs`` (own, right,
        left), its mirror pairs) at the centroids ``targets`` of the panels ``select(body)``
        gives, the far-field choice of the branch body's where there is one."""
        branch = None
        if self._branch_body is not None:
            branch = (self._branch_body.centroids_s[targets], select(self._branch_body))
        points, corners = self.centroids_s[targets], select(self)
        if pairs is None:
            return kernels.panel_influence(points, corners, is_tri, branch)
        return kernels.panel_influence_pairs(points, pairs[0], corners, is_tri, *pairs[1:],
                                             branch=branch)

    def _assemble(self, is_tri, kutta: Wake) -> tuple[InfluenceSystem, InfluenceSystem]:
        """(C + C_kutta, B) of the panels, and the overlap warnings: the whole matrices, or
        the even and odd halves of the right-hand rows."""
        m = self.mirror
        if not m:
            every = np.arange(len(is_tri))
            dub, src = self._entries(is_tri, kutta, every, every)
            self.warnings = overlap_warnings(self.mesh, self._winding([dub]))
            return InfluenceSystem((dub,)), InfluenceSystem((src,))
        own = np.arange(len(m.right))
        de, do, se, so = self._potentials(m.right, lambda body: body.corners_s, is_tri,
                                          (own, m.right, m.left))
        dub, src = [de, do], [se, so]
        self.warnings = overlap_warnings(self.mesh, self._winding(dub))
        if self.image:   # the images carry iZsym times the panels' strengths
            parts = self._potentials(m.right, lambda body: body.images(body.corners_s, is_tri),
                                     is_tri, (np.full(len(m.right), -1), m.right, m.left))
            for total, image in zip(dub + src, parts):
                add_image(total, image, self.image[1])
            del parts
        if len(kutta):
            influence = self._wake_potentials(m.right, np.arange(len(kutta)))
            for panels, sign in ((kutta.upper, 1.0), (kutta.lower, -1.0)):
                self._fold(dub, panels, sign * influence)
        return InfluenceSystem(tuple(dub), m), InfluenceSystem(tuple(src), m)

    def images(self, corners, is_tri) -> np.ndarray:
        """The image panels of ``corners`` (stretched) in the z image plane."""
        return mirror_panels(corners, is_tri, self.image[0])

    def _entries(self, is_tri, kutta: Wake, targets, panels) -> tuple[np.ndarray, np.ndarray]:
        """The entries (T, S) of C + C_kutta and of B in the rows ``targets`` (T,) and the
        columns ``panels`` (S,) of the whole matrices, images included."""
        dub, src = self._potentials(targets, lambda body: body.corners_s[panels], is_tri[panels])
        at = np.full(len(is_tri), -1)
        at[panels] = np.arange(len(panels))
        mine = np.flatnonzero(at[targets] >= 0)
        dub[mine, at[targets[mine]]] = -0.5
        if self.image:
            images = self._potentials(
                targets, lambda body: body.images(body.corners_s[panels], is_tri[panels]),
                is_tri[panels])
            for total, image in zip((dub, src), images):
                add_image(total, image, self.image[1])
        shed = np.flatnonzero((at[kutta.upper] >= 0) | (at[kutta.lower] >= 0))
        if len(shed):
            influence = self._wake_potentials(targets, shed)
            up, low = at[kutta.upper[shed]], at[kutta.lower[shed]]
            add_columns(dub, np.concatenate([up[up >= 0], low[low >= 0]]),
                        np.hstack([influence[:, up >= 0], -influence[:, low >= 0]]))
        return dub, src

    def _updated(self, near: "PanelBody", is_tri, kutta: Wake, moved: np.ndarray,
                 columns: np.ndarray) -> tuple[RefinedSystem, RefinedSystem]:
        """(C + C_kutta, B) as ``near``'s with the rows of the ``moved`` panels and the
        ``columns`` of those and of the panels whose wake panels moved (a deflected trailing
        edge, a wake along another freestream) assembled anew."""
        every = np.arange(len(is_tri))
        dub_rows, src_rows = self._entries(is_tri, kutta, moved, every)
        others = np.setdiff1d(every, moved)      # the moved rows are taken whole above
        dub_columns, src_columns = (np.zeros((len(every), len(columns))) for _ in range(2))
        dub_columns[others], src_columns[others] = self._entries(is_tri, kutta, others, columns)
        return (updated(near.system, moved, dub_rows, columns, dub_columns),
                updated(near.source, moved, src_rows, columns, src_columns))

    def _fold(self, blocks: list, panels: np.ndarray, influence: np.ndarray) -> None:
        """Add ``influence`` (T, W) into the columns of ``panels`` (W,) of the even and odd
        halves of the mirror-symmetric matrix, with the sign of each panel's side."""
        pair, side = self.mirror.halves(panels)
        add_columns(blocks[0], pair, influence)
        add_columns(blocks[1], pair, side * influence)

    def _wake_potentials(self, targets, strips) -> np.ndarray:
        """(T, W) doublet potential at the centroids ``targets`` of the Kutta wake's panels
        ``strips``, images included."""
        plain = np.zeros(len(strips), dtype=bool)
        influence, _ = self._potentials(targets, lambda body: body.kutta_s[strips], plain)
        if self.image:
            add_image(influence, self._potentials(
                targets, lambda body: body.images(body.kutta_s[strips], plain), plain)[0],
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


def add_columns(matrix: np.ndarray, columns: np.ndarray, values: np.ndarray) -> None:
    """matrix[:, columns[k]] += values[:, k] for every k, a column repeating as often as it
    comes (one sparse product: numpy's add.at along a row-major matrix's columns is slow)."""
    used, slot = np.unique(columns, return_inverse=True)
    spread = csr_matrix((np.ones(len(columns)), (slot, np.arange(len(columns)))),
                        shape=(len(used), len(columns)))
    matrix[:, used] += (spread @ values.T).T


def moved_panels(mesh: SurfaceMesh, near: SurfaceMesh) -> np.ndarray | None:
    """The panels (M,) of ``mesh`` whose corners differ from those of ``near``, a mesh of the
    same layout (a deflection moves some; none for the same mesh); None where the layouts
    differ."""
    if mesh.panels.shape != near.panels.shape or not np.array_equal(mesh.panels, near.panels):
        return None
    return np.flatnonzero(np.any(mesh.corners != near.corners, axis=(1, 2)))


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
