"""Issue 20 point 1: tailless's AVL-compatible analysis against AVL 3.40 itself (optvl) on the
same ``.avl`` and ``.mass``: AVL's apparent mass (its amass.f, recomputed from our lattice),
AVL's eigenvalues, and what differs without the switch."""

import math
import sys
from pathlib import Path

import numpy as np
import pytest

import tailless as tl
from tailless.dynamics.apparent_mass import TO_BODY, avl_apparent_mass
from tailless.dynamics.avl_compatible import avl_compatible_analysis

from .wings import avl_level_trim_modes

sys.path.insert(0, str(Path(__file__).parents[2] / "benchmarks"))
import interactive as triangle   # noqa: E402  (the benchmark's reference-triangle files)

pytest.importorskip("optvl")


def _roots(modes) -> np.ndarray:
    """Every eigenvalue of the modes (both of a pair, both roots of a split mode), but the
    heading's zero."""
    out = []
    for m in modes:
        if m.neutral:
            continue
        out += [m.eigenvalue, m.eigenvalue.conjugate()] if m.oscillatory else \
            [m.eigenvalue] + ([m.partner] if m.partner is not None else [])
    return np.array(out)


def _matched(ours: np.ndarray, theirs: np.ndarray) -> float:
    """The largest |ours - theirs| / |theirs| over the roots, each of AVL's with our nearest."""
    return max(abs(ours[np.argmin(abs(ours - t))] - t) / abs(t) for t in theirs)


@pytest.fixture(scope="module")
def triangle_at_trim(tmp_path_factory):
    path = triangle.triangle_files(tmp_path_factory.mktemp("triangle"))
    avl = avl_level_trim_modes(path, triangle.SPEED, triangle.RHO, triangle.G, "elevon",
                               mach=triangle.condition().M)
    ac = tl.load_aircraft(path)
    trim = tl.trim(ac, triangle.condition(), pitch={"elevon": 1.0}, g=triangle.G)
    der = tl.derivatives(ac.about_cg(), trim.condition, "vlm", trailing_legs=False)
    return ac, trim, der, avl


def test_the_apparent_mass_is_avls(triangle_at_trim):
    # AVL's AMASS and AINER (per unit density, its axes) of the same lattice: the heave mass
    # 366.76 m^3 and the roll and pitch inertias 1,345 and 24,019 m^5 (about the apex, AVL's
    # origin), within 0.2 %
    ac, _, _, avl = triangle_at_trim
    ours = avl_apparent_mass(ac, 1.0)
    theirs_mass = np.asarray(avl.get_avl_fort_arr("MASS_R", "AMASS"))
    theirs_inertia = np.asarray(avl.get_avl_fort_arr("MASS_R", "AINER"))
    mass, inertia = TO_BODY @ ours.mass @ TO_BODY, TO_BODY @ ours.inertia @ TO_BODY
    assert mass == pytest.approx(theirs_mass, rel=2e-3, abs=1e-6 * theirs_mass.max())
    assert inertia == pytest.approx(theirs_inertia, rel=2e-3, abs=1e-6 * theirs_inertia.max())


def test_avl_compatible_modes_are_avls(triangle_at_trim):
    # every root within 2 % of AVL's (measured 0.29 %: the short period's unstable root; the
    # phugoid 0.24 %, the others 0.01-0.04 %); tailless's own modelling differs by 20 % (the
    # stable root -1.50 against -1.29: AVL's apparent pitch inertia about the apex)
    ac, trim, der, avl = triangle_at_trim
    theirs = np.asarray(avl.get_eigenvalues())
    theirs = theirs[abs(theirs) > 1e-6]
    compatible = avl_compatible_analysis(ac.about_cg(), der, trim.condition, g=triangle.G)
    assert _matched(_roots(compatible.modes), theirs) < 0.02
    own = tl.analyse(tl.derivatives(ac.about_cg(), trim.condition, "vlm"), ac.mass,
                     trim.condition)
    assert _matched(_roots(own.modes), theirs) > 0.1
    assert math.isclose(math.degrees(trim.alpha), avl.get_variable("alpha"), abs_tol=0.01)


def test_an_avl_compatible_analysis_needs_avls_leg_forces(triangle_at_trim):
    ac, trim, _, _ = triangle_at_trim
    with pytest.raises(tl.InputError, match="trailing_legs=False"):
        avl_compatible_analysis(ac.about_cg(), tl.derivatives(ac.about_cg(), trim.condition),
                                trim.condition)


def test_a_users_flying_wing_with_winglets_against_avl(tmp_path):
    # the swept wing of tests/test_simulation.py (winglets a surface of their own, one AVL
    # component, 2 kg, 18 m/s): AVL-compatible roots within 3 % of AVL's where |lambda| >
    # 0.01 1/s (measured: roll 0.10 %, short period 0.45 %, phugoid 0.02 %, Dutch roll 2.1 %)
    # and within 0.002 1/s below (the spiral: +0.0036 against +0.0045); the apparent mass
    # matters on so light a wing: without it (tailless's own modelling) the roots are 82 % off
    from tests.test_simulation import WING_AVL, WING_MASS
    (tmp_path / "wing.avl").write_text(WING_AVL)
    (tmp_path / "wing.mass").write_text(WING_MASS)
    fc = tl.FlightCondition(speed=18.0, alpha=math.radians(4.0), density=1.225,
                            temperature=288.15)
    avl = avl_level_trim_modes(tmp_path / "wing.avl", fc.V, fc.rho, 9.81, "elevon", mach=fc.M)
    theirs = np.asarray(avl.get_eigenvalues())
    theirs = theirs[abs(theirs) > 1e-6]
    ac = tl.load_aircraft(tmp_path / "wing.avl").about_cg()
    trim = tl.trim(ac, fc, g=9.81)
    der = tl.derivatives(ac, trim.condition, "vlm", trailing_legs=False)
    ours = _roots(avl_compatible_analysis(ac, der, trim.condition, g=9.81).modes)
    for root in theirs:
        near = ours[np.argmin(abs(ours - root))]
        if abs(root) > 0.01:
            assert abs(near - root) < 0.03 * abs(root), root
        else:
            assert abs(near - root) < 0.002, root
    own = _roots(tl.analyse(tl.derivatives(ac, trim.condition, "vlm"), ac.mass,
                            trim.condition, g=9.81).modes)
    assert _matched(own, theirs) > 0.5
