"""Surface-mesh export: VTK (.vtp PolyData, .vtu, legacy .vtk) with cell data, and STL.

.vtu, .vtk and .stl are written by meshio. meshio has no writer for VTK XML PolyData (.vtp),
the natural format of a surface for ParaView, so that one small XML writer lives here.
"""

from __future__ import annotations

from pathlib import Path

import meshio
import numpy as np

from ..atomic import write_atomic
from ..errors import InputError
from ..geometry.mesh import SurfaceMesh

FORMATS = (".vtp", ".vtu", ".vtk", ".stl")


def default_cell_data(mesh: SurfaceMesh) -> dict[str, np.ndarray]:
    """Per-panel data every export carries: area [m^2], outward normal, component index."""
    return {"area": mesh.areas, "normal": mesh.normals, "component": mesh.component}


def write_mesh(mesh: SurfaceMesh, path: str | Path,
               cell_data: dict[str, np.ndarray] | None = None) -> Path:
    """Write ``mesh`` to ``path`` (format from the extension, one of :data:`FORMATS`) with
    ``cell_data`` (name -> (N,) or (N, k) array, one row per panel) added to the defaults."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in FORMATS:
        raise InputError("output file", str(path), f"an extension among {', '.join(FORMATS)}")
    data = default_cell_data(mesh)
    for name, values in (cell_data or {}).items():
        values = np.asarray(values)
        if values.shape[0] != mesh.n_panels:
            raise InputError(f"cell data '{name}'", f"{values.shape[0]} rows",
                             f"one per panel ({mesh.n_panels})")
        data[name] = values
    path.parent.mkdir(parents=True, exist_ok=True)
    if suffix == ".vtp":
        _write_vtp(mesh, path, data)
    elif suffix == ".stl":
        meshio.write(path, meshio.Mesh(mesh.nodes, [("triangle", triangulate(mesh))]),
                     binary=True)
    else:
        tri, quad = mesh.is_triangle, ~mesh.is_triangle
        blocks, order = [], []
        if quad.any():
            blocks.append(("quad", mesh.panels[quad]))
            order.append(quad)
        if tri.any():
            blocks.append(("triangle", mesh.panels[tri, :3]))
            order.append(tri)
        cell_data_blocks = {k: [v[m] for m in order] for k, v in data.items()}
        meshio.write(path, meshio.Mesh(mesh.nodes, blocks, cell_data=cell_data_blocks))
    return path


def triangulate(mesh: SurfaceMesh) -> np.ndarray:
    """(T, 3) triangles: each quad split along its 0-2 diagonal, triangles kept."""
    quads = mesh.panels[~mesh.is_triangle]
    tris = mesh.panels[mesh.is_triangle, :3]
    return np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]], tris])


def _write_vtp(mesh: SurfaceMesh, path: Path, data: dict[str, np.ndarray]) -> None:
    sizes = np.where(mesh.is_triangle, 3, 4)
    conn = mesh.panels[mesh.panels >= 0]

    def array(name, values, kind):
        values = np.asarray(values)
        ncomp = 1 if values.ndim == 1 else values.shape[1]
        text = " ".join(map(repr, values.ravel().tolist())) if kind == "Float64" else \
            " ".join(str(int(v)) for v in values.ravel())
        return (f'<DataArray type="{kind}" Name="{name}" NumberOfComponents="{ncomp}" '
                f'format="ascii">{text}</DataArray>')

    cells = "".join(array(k, v, "Int64" if np.issubdtype(np.asarray(v).dtype, np.integer)
                          else "Float64") for k, v in data.items())
    xml = (
        '<?xml version="1.0"?>\n<VTKFile type="PolyData" version="1.0" '
        'byte_order="LittleEndian" header_type="UInt64">\n<PolyData>\n'
        f'<Piece NumberOfPoints="{len(mesh.nodes)}" NumberOfPolys="{mesh.n_panels}">\n'
        f'<Points>{array("Points", mesh.nodes, "Float64")}</Points>\n'
        f'<Polys>{array("connectivity", conn, "Int64")}'
        f'{array("offsets", np.cumsum(sizes), "Int64")}</Polys>\n'
        f'<CellData>{cells}</CellData>\n</Piece>\n</PolyData>\n</VTKFile>\n')
    write_atomic(path, xml)
