"""AVL mass files (format: Drela & Youngren, AVL 3.x User Primer, "Mass file"): the items'
sum, units, the ``*`` and ``+`` lines, errors, the file beside an .avl file, and the export.
The sum against AVL's own reading is in tests/validation/test_avl_reference.py."""

import math
import warnings

import pytest

import tailless as tl
from tailless.errors import FileFormatError
from tailless.io.avl_mass import avl_mass_text, parse_avl_mass
from tests.test_avl import SAMPLE

TWO_ITEMS = """# two point masses and a body of its own inertia
Lunit = 1.0 m
Munit = 1.0 kg
Tunit = 1.0 s
g = 9.81
rho = 1.225
#  mass   x     y     z    Ixx   Iyy   Izz  Ixy  Ixz  Iyz
   3.0    1.0   0.0   0.0  0.5   0.6   0.7  0    0.05 0   ! body
   1.0    3.0   0.0   0.4   ! point mass
"""


def test_items_sum_about_their_cg():
    # c.g. x = (3 * 1 + 1 * 3) / 4 = 1.5, z = 0.4 / 4 = 0.1; about it the body sits at
    # (-0.5, -0.1) and the point at (1.5, 0.3): Iyy = 0.6 + 3 (0.25 + 0.01) + (2.25 + 0.09),
    # Ixz = 0.05 + 3 (-0.5)(-0.1) + 1.5 * 0.3 (AVL's integral x z dm, equal in body axes)
    mass, length = parse_avl_mass(TWO_ITEMS)
    assert length == 1.0 and mass.mass == 4.0
    assert mass.cg == pytest.approx((1.5, 0.0, 0.1), abs=1e-15)
    assert mass.Ixx == pytest.approx(0.5 + 3 * 0.01 + 0.09, rel=1e-12)
    assert mass.Iyy == pytest.approx(0.6 + 3 * 0.26 + 2.34, rel=1e-12)
    assert mass.Izz == pytest.approx(0.7 + 3 * 0.25 + 2.25, rel=1e-12)
    assert mass.Ixz == pytest.approx(0.05 + 0.15 + 0.45, rel=1e-12)


def test_units_multipliers_and_adders():
    # inches and pounds: every length times 0.0254, mass times 0.45359237, inertia times both;
    # the '*' line doubles the masses, the '+' line moves x by 10 (file units)
    text = ("Lunit = 0.0254 m\nMunit = 0.45359237 kg\n*  2.0  1.0  1.0  1.0  1.0  1.0  1.0\n"
            "+  0.0  10.0\n 1.0  5.0  0.0  0.0  3.0  4.0  5.0\n")
    mass, length = parse_avl_mass(text)
    assert length == 0.0254
    assert mass.mass == pytest.approx(2 * 0.45359237, rel=1e-12)
    assert mass.cg[0] == pytest.approx(15.0 * 0.0254, rel=1e-12)
    inertia = 0.45359237 * 0.0254**2
    assert (mass.Ixx, mass.Iyy, mass.Izz) == pytest.approx(
        (3 * inertia, 4 * inertia, 5 * inertia), rel=1e-12)


@pytest.mark.parametrize("text, message", [
    ("Lunit = 1 m\nWeight = 3\n1 0 0 0 1 1 1\n", r"line 2: unknown parameter 'Weight'"),
    ("1.0 0 0 0 1 1 one\n", r"line 1: expected mass x y z .*got '1.0 0 0 0 1 1 one'"),
    ("1 2 3 4 5 6 7 8 9 10 11\n", r"line 1: expected .*got 11 numbers"),
    ("# only comments\nLunit = 1 m\n", "no mass rows"),
    ("Munit = -1 kg\n1 0 0 0 1 1 1\n", r"line 1: Munit must be positive"),
    ("-2 0 0 0 1 1 1\n1 0 0 0 1 1 1\n", r"total mass -1"),
    ("1 0 0 0 1 1 5\n", r"mass properties no body has .*triangle"),
])
def test_errors_name_the_line(text, message):
    with pytest.raises(FileFormatError, match=message):
        parse_avl_mass(text, "plane.mass")


def test_asymmetric_terms_are_left_out_with_a_warning():
    text = "1 0 0.2 0 1 1 1\n1 0 -0.1 0 1 1 1 0.01 0 0\n"
    with pytest.warns(UserWarning, match=r"Ixy = 0.0\d*.*c.g. y = 0.05.*symmetric"):
        mass, _ = parse_avl_mass(text, "plane.mass")
    assert mass.cg[1] == 0.0


def test_mass_file_beside_the_avl_file_and_its_length_unit(tmp_path):
    (tmp_path / "plane.avl").write_text(SAMPLE)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")   # the sample's fin is a second component
        bare = tl.load_aircraft(tmp_path / "plane.avl")
        assert bare.mass is None
        (tmp_path / "plane.mass").write_text(TWO_ITEMS)
        beside = tl.load_aircraft(tmp_path / "plane.avl")
        assert beside.mass == parse_avl_mass(TWO_ITEMS)[0]
        # a file in feet: AVL scales the .avl lengths by Lunit too
        (tmp_path / "feet.mass").write_text(TWO_ITEMS.replace("Lunit = 1.0 m",
                                                              "Lunit = 0.3048 m"))
        feet = tl.load_aircraft(tmp_path / "plane.avl", mass=tmp_path / "feet.mass")
    assert feet.reference.area == pytest.approx(0.3048**2 * bare.reference.area, rel=1e-12)
    assert feet.reference.point[0] == pytest.approx(0.3048 * bare.reference.point[0])
    assert feet.surfaces[0].semispan == pytest.approx(0.3048 * bare.surfaces[0].semispan)
    assert feet.mass.cg[0] == pytest.approx(1.5 * 0.3048, rel=1e-12)
    assert feet.controls[0].span[1] == pytest.approx(0.3048 * bare.controls[0].span[1])
    with pytest.raises(FileFormatError, match="missing.mass: cannot read"):
        tl.load_aircraft(tmp_path / "plane.avl", mass=tmp_path / "missing.mass")


def test_export_writes_the_mass_file_avl_reads_back(tmp_path):
    ice = tl.ice101()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")   # the spoilers have no AVL counterpart
        tl.save_aircraft(ice, tmp_path / "ice.avl")
        back = tl.load_aircraft(tmp_path / "ice.avl")
    for name in ("mass", "Ixx", "Iyy", "Izz", "Ixz"):
        assert getattr(back.mass, name) == pytest.approx(getattr(ice.mass, name), rel=1e-8)
    assert back.mass.cg == pytest.approx(ice.mass.cg, abs=1e-8)
    # a YAML aircraft takes the mass of an AVL mass file as given, in SI
    yaml_path = tmp_path / "ice.yaml"
    tl.save_aircraft(ice, yaml_path)
    assert tl.load_aircraft(yaml_path, mass=tmp_path / "ice.mass").mass.mass == \
        pytest.approx(ice.mass.mass, rel=1e-8)
    assert math.isclose(back.reference.area, ice.reference.area, rel_tol=1e-8)


def test_avl_trims_our_exported_mass_file(tmp_path):
    # AVL's trim by velocity reads g and rho from the mass file (unset: 1 and 1, and a trim
    # at another speed: 283 m/s for 100 m/s asked, alpha 1.1 deg), so the export writes them
    # (standard gravity, sea level); AVL then trims the ICE 101 at 100 m/s where we do
    # (measured alpha 8.880 / 8.879 deg on the reference triangle, 24 x 24)
    optvl = pytest.importorskip("optvl")
    text = avl_mass_text(tl.ice101().mass, "ICE 101")
    assert "g = 9.80665" in text and "rho = 1.225" in text
    tri = tl.ice101("reference", n_chord=12, n_span=12)
    wing = tri.surfaces[0]
    elevon = tl.ControlSurface(name="elevon", kind="flap", surface=wing.name,
                               span=(0.0, wing.span_coordinates()[-1]), hinge=(0.8, 0.8),
                               side="both")
    path = tl.save_aircraft(tri.model_copy(update={"controls": (elevon,)}),
                            tmp_path / "tri.avl")
    avl = optvl.OVLSolver(geo_file=str(path), mass_file=str(path.with_suffix(".mass")))
    for key, value in (("velocity", 100.0), ("dens", 1.225), ("G", 9.80665)):
        avl.set_trim_condition(key, value)
    avl.set_constraint("elevon", "Cm", 0.0)
    avl.execute_run()
    assert float(avl.get_parameter("velocity")) == pytest.approx(100.0, rel=1e-6)
    ours = tl.trim(tl.load_aircraft(path), tl.FlightCondition(speed=100.0, density=1.225,
                                                              temperature=288.15),
                   pitch={"elevon": 1.0})
    assert math.degrees(ours.alpha) == pytest.approx(avl.get_variable("alpha"), abs=0.02)
