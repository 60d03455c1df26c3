"""Mesh export (VTK PolyData, VTU, legacy VTK, STL) read back, and the CLI."""

import json
import xml.etree.ElementTree as ET

import meshio
import numpy as np
import pytest
from typer.testing import CliRunner

import tailless as tl
from tailless.cli import app
from tailless.io.mesh_files import write_mesh

runner = CliRunner()


@pytest.fixture(scope="module")
def mesh():
    return tl.panel_mesh(tl.ice101("reference"), 6, 8)   # has triangles and quads


def test_vtp_read_back(tmp_path, mesh):
    cp = np.linspace(-1, 1, mesh.n_panels)
    path = write_mesh(mesh, tmp_path / "m.vtp", {"Cp": cp})
    root = ET.parse(path).getroot()
    piece = root.find("PolyData/Piece")
    assert int(piece.get("NumberOfPoints")) == len(mesh.nodes)
    assert int(piece.get("NumberOfPolys")) == mesh.n_panels
    arrays = {a.get("Name"): a for a in root.iter("DataArray")}
    pts = np.array(arrays["Points"].text.split(), dtype=float).reshape(-1, 3)
    assert np.array_equal(pts, mesh.nodes)
    offsets = np.array(arrays["offsets"].text.split(), dtype=int)
    assert offsets[-1] == 4 * (mesh.n_panels - mesh.n_triangles) + 3 * mesh.n_triangles
    assert np.allclose(np.array(arrays["Cp"].text.split(), dtype=float), cp)
    assert np.allclose(np.array(arrays["area"].text.split(), dtype=float), mesh.areas)
    assert arrays["normal"].get("NumberOfComponents") == "3"


@pytest.mark.parametrize("ext", ["vtu", "vtk"])
def test_meshio_formats_read_back(tmp_path, mesh, ext):
    path = write_mesh(mesh, tmp_path / f"m.{ext}")
    back = meshio.read(path)
    n_cells = sum(len(b.data) for b in back.cells)
    assert n_cells == mesh.n_panels and np.allclose(back.points, mesh.nodes)
    area = np.concatenate(back.cell_data["area"])
    assert area.sum() == pytest.approx(mesh.wetted_area)


def test_stl_read_back(tmp_path, mesh):
    back = meshio.read(write_mesh(mesh, tmp_path / "m.stl"))
    tris = back.cells[0].data
    assert len(tris) == 2 * (mesh.n_panels - mesh.n_triangles) + mesh.n_triangles
    p = back.points[tris]
    area = 0.5 * np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1).sum()
    assert area == pytest.approx(mesh.wetted_area, rel=1e-3)   # planar quads: split is exact


def test_export_errors(tmp_path, mesh):
    with pytest.raises(tl.InputError, match="output file: got .*m.obj"):
        write_mesh(mesh, tmp_path / "m.obj")
    with pytest.raises(tl.InputError, match="cell data 'Cp': got '3 rows'"):
        write_mesh(mesh, tmp_path / "m.vtp", {"Cp": [1, 2, 3]})


def test_cli_mesh_writes_files(tmp_path):
    out, png = tmp_path / "ice.vtp", tmp_path / "ice.png"
    result = runner.invoke(app, ["mesh", "--aircraft", "ice101", "--out", str(out),
                                 "--picture", str(png), "--json", "--deflect", "amt_right=30"])
    assert result.exit_code == 0, result.output
    report = json.loads(result.output)
    assert report["reference"]["area"] == 75.125
    assert report["panel mesh"]["panels"] > 1000
    assert report["deflections [deg]"] == {"amt_right": pytest.approx(30.0)}
    assert out.stat().st_size > 10000 and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_cli_errors_are_one_message(tmp_path):
    result = runner.invoke(app, ["mesh", "--deflect", "amt_right=90"])
    assert result.exit_code == 2 and "limits [0, 60] deg" in result.output
    assert "Traceback" not in result.output
    result = runner.invoke(app, ["mesh", "--deflect", "amt_right"])
    assert result.exit_code == 2 and "NAME=DEGREES" in result.output
    result = runner.invoke(app, ["mesh", "--aircraft", str(tmp_path / "none.yaml")])
    assert result.exit_code == 2 and "neither a built-in aircraft" in result.output


def test_cli_convert_avl_to_yaml(tmp_path):
    from tests.test_avl import SAMPLE
    avl = tmp_path / "plane.avl"
    avl.write_text(SAMPLE)
    result = runner.invoke(app, ["convert", str(avl), str(tmp_path / "plane.yaml")])
    assert result.exit_code == 0, result.output
    assert tl.load_aircraft(tmp_path / "plane.yaml") == tl.load_aircraft(avl)


def test_cli_schema():
    result = runner.invoke(app, ["schema"])
    assert result.exit_code == 0 and json.loads(result.output)["title"] == "Aircraft"
