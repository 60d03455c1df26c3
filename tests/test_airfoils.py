"""Airfoil families. NACA four-digit values: Abbott & von Doenhoff, Theory of Wing Sections
(1959), sec. 6.4: max thickness t at x/c = 0.30; camber line max m at x/c = p."""

import numpy as np
import pytest

import tailless as tl
from tailless.errors import FileFormatError


def test_naca0012_thickness():
    af = tl.Airfoil.naca4("0012")
    x = np.linspace(0, 1, 20001)
    t = 2 * af.half_thickness(x)
    assert abs(t.max() - 0.12) < 0.0005
    assert abs(x[np.argmax(t)] - 0.30) < 0.01
    assert af.half_thickness(1.0) == pytest.approx(0.0, abs=1e-12)  # closed trailing edge
    assert np.all(af.camber(x) == 0)


def test_naca2412_camber():
    af = tl.Airfoil.naca4("2412")
    x = np.linspace(0, 1, 20001)
    z = af.camber(x)
    assert z.max() == pytest.approx(0.02, abs=1e-6)
    assert x[np.argmax(z)] == pytest.approx(0.4, abs=1e-3)


def _naca_points(digits, n=81):
    af = tl.Airfoil.naca4(digits)
    x = 0.5 * (1 - np.cos(np.linspace(0, np.pi, n)))
    up = np.column_stack([x, af.camber(x) + af.half_thickness(x)])
    lo = np.column_stack([x, af.camber(x) - af.half_thickness(x)])
    return af, up, lo


def test_selig_and_lednicer_files_reproduce_the_section(tmp_path):
    af, up, lo = _naca_points("2412")
    selig = np.vstack([up[::-1], lo[1:]])
    f1 = tmp_path / "selig.dat"
    f1.write_text("NACA 2412 test\n" + "\n".join(f"{x:.8f} {y:.8f}" for x, y in selig))
    f2 = tmp_path / "lednicer.dat"
    f2.write_text("NACA 2412 lednicer\n81. 81.\n\n" +
                  "\n".join(f"{x:.8f} {y:.8f}" for x, y in up) + "\n\n" +
                  "\n".join(f"{x:.8f} {y:.8f}" for x, y in lo))
    x = np.linspace(0.02, 0.98, 49)
    for path in (f1, f2):
        read = tl.load_airfoil(path)
        assert np.max(np.abs(read.camber(x) - af.camber(x))) < 2e-4
        assert np.max(np.abs(read.half_thickness(x) - af.half_thickness(x))) < 2e-4
    assert tl.load_airfoil(f1).name == "NACA 2412 test"


def test_bad_airfoil_inputs(tmp_path):
    with pytest.raises(ValueError, match="four digits"):
        tl.Airfoil.naca4("12")
    bad = tmp_path / "bad.dat"
    bad.write_text("name\n1 0\n0.5 0.1\n")
    with pytest.raises(FileFormatError, match="at least 5"):
        tl.load_airfoil(bad)
    with pytest.raises(FileFormatError, match="cannot read"):
        tl.load_airfoil(tmp_path / "missing.dat")
    zigzag = tmp_path / "zigzag.dat"
    zigzag.write_text("z\n1 0\n0.2 0.05\n0.6 0.06\n0 0\n0.5 -0.05\n1 0\n")
    with pytest.raises(FileFormatError, match="monotonic"):
        tl.load_airfoil(zigzag)


def test_string_shorthand():
    s = tl.Section(leading_edge=(0, 0, 0), chord=1.0, airfoil="NACA 0012")
    assert s.airfoil == tl.Airfoil.naca4("0012")
    assert tl.Section(leading_edge=(0, 0, 0), chord=1.0, airfoil="flat").airfoil.kind == "flat"
