"""Aircraft files: round trips through YAML, TOML and JSON, and messages for bad files."""

import math

import numpy as np
import pytest

import tailless as tl
from tailless.errors import FileFormatError, SchemaError


def _flat_numbers(obj):
    if isinstance(obj, dict):
        return [v for k in sorted(obj) for v in _flat_numbers(obj[k])]
    if isinstance(obj, (list, tuple)):
        return [v for x in obj for v in _flat_numbers(x)]
    return [obj]


@pytest.mark.parametrize("ext", ["yaml", "toml", "json"])
def test_round_trip(tmp_path, ext, ice):
    path = tmp_path / f"ice.{ext}"
    tl.save_aircraft(ice, path)
    back = tl.load_aircraft(path)
    assert back == ice  # degrees written to 12 decimals round-trip exactly for these angles


def test_round_trip_arbitrary_radians(tmp_path, rect_factory):
    ac = rect_factory()
    wing = ac.surfaces[0].model_copy(update={"dihedral": 0.1234567})
    ac = ac.model_copy(update={"surfaces": (wing,)})
    tl.save_aircraft(ac, tmp_path / "a.yaml")
    back = tl.load_aircraft(tmp_path / "a.yaml")
    assert back.surfaces[0].dihedral == pytest.approx(0.1234567, rel=1e-12)
    a = [v for v in _flat_numbers(ac.to_file_dict()) if isinstance(v, float)]
    b = [v for v in _flat_numbers(back.to_file_dict()) if isinstance(v, float)]
    assert np.allclose(a, b, rtol=1e-12)


def test_file_written_in_degrees(tmp_path, ice):
    path = tmp_path / "ice.yaml"
    tl.save_aircraft(ice, path)
    text = path.read_text()
    assert "limits_deg: [0.0, 60.0]" in text and "schema_version: 1" in text


def test_bad_field_names_field_value_and_expectation(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("""
reference: {area: -5, chord: 1, span: 2}
surfaces:
  - name: wing
    sections:
      - {leading_edge: [0, 0, 0], chord: 1}
      - {leading_edge: [0, 1, 0], chord: abc}
""")
    with pytest.raises(SchemaError) as err:
        tl.load_aircraft(path)
    msg = str(err.value)
    assert str(path) in msg
    assert "reference.area: got -5; Input should be greater than 0" in msg
    assert "surfaces.0.sections.1.chord: got 'abc'" in msg
    # one line per fault: not also "sections: too short" for the section that failed
    assert len(msg.splitlines()) == 3 and "too_short" not in msg and "at least" not in msg


def test_syntax_errors_give_the_line(tmp_path):
    y = tmp_path / "bad.yaml"
    y.write_text("reference: {area: 1\nsurfaces: [\n")
    with pytest.raises(FileFormatError, match=r"line \d+, column \d+"):
        tl.load_aircraft(y)
    t = tmp_path / "bad.toml"
    t.write_text("reference = {area = }\n")
    with pytest.raises(FileFormatError, match="not valid TOML"):
        tl.load_aircraft(t)
    j = tmp_path / "bad.json"
    j.write_text("{\"reference\": }")
    with pytest.raises(FileFormatError, match="line 1"):
        tl.load_aircraft(j)


def test_other_file_errors(tmp_path, ice):
    with pytest.raises(FileFormatError, match="unknown aircraft file type"):
        tl.load_aircraft(tmp_path / "a.step")
    with pytest.raises(FileFormatError, match="cannot read"):
        tl.load_aircraft(tmp_path / "missing.yaml")
    with pytest.raises(FileFormatError, match="cannot save"):
        tl.save_aircraft(ice, tmp_path / "a.step")
    (tmp_path / "list.yaml").write_text("- 1\n- 2\n")
    with pytest.raises(SchemaError, match="expected a mapping"):
        tl.load_aircraft(tmp_path / "list.yaml")
    (tmp_path / "v.yaml").write_text("schema_version: 7\n")
    with pytest.raises(SchemaError, match="schema_version: got 7"):
        tl.load_aircraft(tmp_path / "v.yaml")


def test_schema_lists_the_fields():
    schema = tl.io.files.aircraft_schema()
    assert set(schema["required"]) == {"reference", "surfaces"}
    assert "ControlSurface" in schema["$defs"]


def test_twist_in_degrees_in_file(tmp_path):
    path = tmp_path / "w.toml"
    path.write_text("""
[reference]
area = 2.0
chord = 1.0
span = 2.0
[[surfaces]]
name = "wing"
[[surfaces.sections]]
leading_edge = [0.0, 0.0, 0.0]
chord = 1.0
twist_deg = 2.0
airfoil = "NACA 0012"
[[surfaces.sections]]
leading_edge = [0.0, 1.0, 0.0]
chord = 1.0
""")
    ac = tl.load_aircraft(path)
    assert ac.surfaces[0].sections[0].twist == pytest.approx(math.radians(2.0))
    assert ac.surfaces[0].sections[0].airfoil.naca == "0012"
