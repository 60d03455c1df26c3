"""The AVL stability-derivative file (derivatives/avl_st.py): AVL's names and units read back."""

import math
import re

import pytest
from typer.testing import CliRunner

import tailless as tl
from tailless.cli import app


def read_st(text: str) -> dict[str, float]:
    """name = value pairs, as scripts read AVL's .st files."""
    return {k: float(v) for k, v in re.findall(r"(\w+'?)\s*=\s*([-+0-9.eE]+)", text)}


def test_an_st_file_holds_the_set_in_avls_names_and_units(tmp_path):
    # flow derivatives per rad, rates per nondimensional rate, controls per degree (AVL's),
    # stability-axis moments; written by 'tailless derivatives --st'
    path = tmp_path / "ice.st"
    result = CliRunner().invoke(app, ["derivatives", "--alpha", "3.76", "--st", str(path)])
    assert result.exit_code == 0, result.output
    values = read_st(path.read_text())
    fc = tl.FlightCondition(mach=0.3, alpha=math.radians(3.76))
    der = tl.derivatives(tl.ice101(), fc, "vlm")
    st = der.stability
    for avl, ours in (("CLa", "CL_alpha"), ("Cma", "Cm_alpha"), ("Clb", "Cl_beta"),
                      ("Cnb", "Cn_beta"), ("Clp", "Cl_p"), ("CLq", "CL_q"), ("Cmq", "Cm_q"),
                      ("Cnr", "Cn_r"), ("CYb", "CY_beta")):
        assert values[avl] == pytest.approx(st[ours], abs=2e-6), avl
    k = der.controls.index("elevon_right") + 1
    assert values[f"CLd{k:02d}"] == pytest.approx(st["CL_elevon_right"] * math.pi / 180,
                                                  abs=2e-6)
    assert values["CLtot"] == pytest.approx(der.base["CL"], abs=1e-5)
    assert values["Alpha"] == pytest.approx(3.76, abs=1e-5)
    assert "elevon_right" in path.read_text()
