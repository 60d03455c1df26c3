"""Pictures of meshes: a planform view and a 3-D view, panels coloured by a per-panel value."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402
import numpy as np  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

from ..geometry.mesh import SurfaceMesh  # noqa: E402
from ..errors import InputError


def check_picture_path(path: str | Path) -> Path:
    """``path`` if it names a .png file (not a folder: matplotlib would write 'folder.png'
    beside it)."""
    path = Path(path)
    if path.is_dir() or path.suffix.lower() != ".png":
        raise InputError("picture", str(path), "the path of a .png file"
                         + (" (that is a folder)" if path.is_dir() else ""))
    return path


def render_mesh(mesh: SurfaceMesh, path: str | Path, values=None, label: str = "",
                title: str = "") -> Path:
    """Save a PNG: top view (x aft, y right; geometry frame) and an oblique 3-D view, panels
    coloured by ``values`` (N,) when given (``label`` names them), by component otherwise.
    The colour scale spans the 5th to 95th percentile of the values (the label says so when
    that clips: potential flow has near-singular values at sharp tips)."""
    path = check_picture_path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    polys = [mesh.nodes[p[p >= 0]] for p in mesh.panels]
    if values is None:
        values, label, cmap = mesh.component.astype(float), "", "Pastel1"
    else:
        cmap = "coolwarm_r"
    values = np.asarray(values, dtype=float)
    lo, hi = np.percentile(values, [5, 95]) if label else (values.min(), values.max())
    if label and (lo > values.min() or hi < values.max()):
        label = f"{label} (scale clipped to 5-95 %: full range {values.min():.3g} to " \
                f"{values.max():.3g})"
    norm = plt.Normalize(lo, hi if hi > lo else lo + 1.0)
    colours = plt.get_cmap(cmap)(norm(values))
    fig = plt.figure(figsize=(12, 5.5))
    top = fig.add_subplot(1, 2, 1)
    upward = mesh.normals[:, 2] >= 0
    top.add_collection(PolyCollection([p[:, [1, 0]] for p, u in zip(polys, upward) if u],
                                      facecolors=colours[upward], edgecolors="k",
                                      linewidths=0.15))
    top.autoscale_view()
    top.set_aspect("equal")
    top.invert_yaxis()
    top.set_xlabel("y [m] (right)")
    top.set_ylabel("x [m] (aft)")
    top.set_title("upper surface, top view")
    ax = fig.add_subplot(1, 2, 2, projection="3d")
    # the limits are set below: matplotlib 3.11 autoscales a ragged (quads and triangles)
    # collection over its uninitialized padding, which can give infinite limits
    ax.add_collection3d(Poly3DCollection(polys, facecolors=colours, edgecolors="k",
                                         linewidths=0.1), autolim=False)
    lo, hi = mesh.nodes.min(axis=0), mesh.nodes.max(axis=0)
    centre, half = 0.5 * (lo + hi), 0.5 * (hi - lo).max()
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.view_init(elev=25, azim=-135)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    if label:
        fig.colorbar(plt.cm.ScalarMappable(norm=norm, cmap=cmap), ax=ax, shrink=0.6, label=label)
    fig.suptitle(title or f"{mesh.n_panels} panels ({mesh.n_triangles} triangles)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def lattice_figure(corners: np.ndarray, values: np.ndarray, label: str, title: str):
    """A figure of a vortex lattice from above (geometry axes: x aft, y right): its panels
    ``corners`` (N, 4, 3) [m] coloured by ``values`` (N,) (``label`` names them; the scale
    spans their 5th to 95th percentile)."""
    values = np.asarray(values, dtype=float)
    lo, hi = np.percentile(values, [5, 95])
    norm = plt.Normalize(lo, hi if hi > lo else lo + 1.0)
    fig, ax = plt.subplots(figsize=(8, 7))
    ax.add_collection(PolyCollection([c[:, [1, 0]] for c in corners],
                                     facecolors=plt.get_cmap("viridis")(norm(values)),
                                     edgecolors="k", linewidths=0.15))
    ax.autoscale_view()
    ax.set_aspect("equal")
    ax.invert_yaxis()
    ax.set_xlabel("y [m] (right)")
    ax.set_ylabel("x [m] (aft)")
    ax.set_title(title, fontsize=9)
    fig.colorbar(plt.cm.ScalarMappable(norm=norm, cmap="viridis"), ax=ax, shrink=0.7,
                 label=f"{label} (scale 5-95 %)")
    fig.tight_layout()
    return fig
