"""The compiled (numba) kernels against the plain-numpy references: 1e-12 relative (max norm),
and the references against closed-form values."""

import math

import numpy as np
import pytest

import tailless as tl
from tailless.aero import kernels
from tailless.aero.kernels import reference
from tailless.aero.vlm.horseshoes import vortex_rows


def both(fn, *args):
    with kernels.use_backend("numpy"):
        ref = fn(*args)
    with kernels.use_backend("numba"):
        fast = fn(*args)
    return ref, fast


def rel(a, b):
    return np.abs(np.asarray(a) - np.asarray(b)).max() / np.abs(np.asarray(a)).max()


@pytest.fixture(scope="module")
def mesh():
    return tl.panel_mesh(tl.ice101(), 6, 8)


def test_panel_influence_agrees(mesh):
    rng = np.random.default_rng(0)
    pts = np.vstack([mesh.centroids + 0.01 * rng.normal(size=mesh.centroids.shape),
                     rng.uniform([-5, -8, -3], [20, 8, 3], size=(200, 3))])
    (d0, s0), (d1, s1) = both(kernels.panel_influence, pts, mesh.corners, mesh.is_triangle)
    assert rel(d0, d1) < 1e-12 and rel(s0, s1) < 1e-12


def test_doublet_potential_agrees(mesh):
    # the free wake's doublet sums (quadrilaterals): compiled against the reference, and the
    # doublet part of panel_influence summed with the same strengths
    quads = mesh.corners[~mesh.is_triangle]
    rng = np.random.default_rng(4)
    pts = np.vstack([quads.mean(1) + 0.01 * rng.normal(size=(len(quads), 3)),
                     rng.uniform([-5, -8, -3], [20, 8, 3], size=(100, 3))])
    strength = rng.normal(size=len(quads))
    slow, fast = both(kernels.doublet_potential, pts, quads, strength)
    assert rel(slow, fast) < 1e-12
    dub, _ = kernels.panel_influence(pts, quads, np.zeros(len(quads), dtype=bool))
    assert rel(dub @ strength, fast) < 1e-12


def test_horseshoe_kernels_agree(ice):
    # the ICE 101's lattice, bent by a 20-deg elevon (its legs follow the deflected rows)
    lattice = tl.vortex_lattice(ice, 6, 8, {"elevon_right": math.radians(20.0)})
    legs = vortex_rows(lattice)
    rng = np.random.default_rng(1)
    centres = lattice.corners.mean(1)
    pts = np.vstack([centres + 0.01 * rng.normal(size=centres.shape),
                     rng.uniform([-5, -8, -3], [20, 8, 3], size=(30, 3))])
    normals = rng.normal(size=pts.shape)
    d = np.array([1.0, 0.0, 0.0])
    gamma = rng.normal(size=len(centres))
    r0, r1 = both(kernels.horseshoe_normalwash, pts, normals, legs, d)
    assert rel(r0, r1) < 1e-12
    v0, v1 = both(kernels.horseshoe_velocity, pts, legs, d, gamma)
    assert rel(v0, v1) < 1e-12
    m = rng.normal(size=(50, 50))
    e0, e1 = both(kernels.strong_entries, m, 0.5)
    assert all(np.array_equal(x, y) for x, y in zip(e0, e1))


def test_mirror_pair_and_matrix_kernels(ice, mesh):
    # the pair kernels give, for each element and its image, the sum and the difference of the
    # whole kernel's two columns (the own panel's doublet -1/2); numba against numpy to 1e-12
    from tailless.aero.potential.symmetry import Mirror
    mirror = Mirror.find(mesh.centroids, 0.0, 20.0, point_sets=(mesh.corners,),
                         vectors=(mesh.normals,), clouds=(mesh.nodes,))
    assert mirror is not None and 2 * len(mirror.right) == mesh.n_panels
    pts = mesh.centroids[mirror.right]
    own = np.arange(len(pts))
    parts0, parts1 = both(kernels.panel_influence_pairs, pts, own, mesh.corners,
                          mesh.is_triangle, mirror.right, mirror.left)
    assert all(rel(a, b) < 1e-12 for a, b in zip(parts0, parts1))
    dub, src = kernels.panel_influence(pts, mesh.corners, mesh.is_triangle)
    dub[own, mirror.right] = -0.5
    for (even, odd), whole in (((parts1[0], parts1[1]), dub), ((parts1[2], parts1[3]), src)):
        assert rel(even, whole[:, mirror.right] + whole[:, mirror.left]) < 1e-14
        assert rel(odd, whole[:, mirror.right] - whole[:, mirror.left]) < 1e-14
    lattice = tl.vortex_lattice(ice, 6, 8)
    legs = vortex_rows(lattice)
    centres = lattice.corners.mean(1)
    lmirror = Mirror.find(centres, 0.0, 20.0)
    normals = np.tile([0.1, 0.2, 1.0], (len(centres), 1))
    d = np.array([1.0, 0.0, 0.0])
    p0, p1 = both(kernels.horseshoe_normalwash_pairs, centres, normals, legs, d, lmirror.right,
                  lmirror.left)
    assert all(rel(a, b) < 1e-12 for a, b in zip(p0, p1))
    m0, m1 = both(kernels.horseshoe_velocity_matrix, centres, legs, d)
    assert m1.shape == (3, len(centres), len(centres)) and rel(m0, m1) < 1e-12
    gamma = np.random.default_rng(2).normal(size=len(centres))
    assert rel(np.einsum("kmn,n->mk", m1, gamma),
               kernels.horseshoe_velocity(centres, legs, d, gamma)) < 1e-12
    v0, v1 = both(kernels.horseshoe_velocity_pairs, centres, legs, d, lmirror.right,
                  lmirror.left)
    assert all(rel(a, b) < 1e-12 for a, b in zip(v0, v1))
    assert rel(v1[0], m1[..., lmirror.right] + m1[..., lmirror.left]) < 1e-14
    wash = np.einsum("kmn,mk->mn", m1, normals)
    assert rel(p1[1], wash[:, lmirror.right] - wash[:, lmirror.left]) < 1e-12


def test_segment_biot_savart_closed_form():
    # infinite-line limit: a long segment along y, point at distance h: v = 1 / (2 pi h)
    h = 0.7
    v = reference.segment_velocity(np.array([[h, 0.0, 0.0]]), np.array([[0, -1e6, 0.0]]),
                                   np.array([[0, 1e6, 0.0]]))[0, 0]
    assert np.linalg.norm(v) == pytest.approx(1 / (2 * math.pi * h), rel=1e-9)
    # right-hand rule: vorticity along +y, point at +x -> velocity along -z
    assert v[2] < 0
    # semi-infinite from its end, perpendicular distance h: half the infinite line
    s = reference.semi_infinite_velocity(np.array([[0.0, 0.0, h]]), np.zeros((1, 3)),
                                         np.array([1.0, 0.0, 0.0]))[0, 0]
    assert np.linalg.norm(s) == pytest.approx(1 / (4 * math.pi * h), rel=1e-12)


def test_regularized_segments():
    # the free wake's segments (van Garrel's core): compiled against the reference, the plain
    # segment's velocity away from the line, and h / (2 pi (h^2 + 2 rc^2)) beside a long one
    rng = np.random.default_rng(3)
    points, a, b = rng.normal(size=(40, 3)), rng.normal(size=(25, 3)), rng.normal(size=(25, 3))
    gamma = rng.normal(size=25)
    with kernels.use_backend("numpy"):
        slow = kernels.core_segments_velocity(points, a, b, gamma, 0.05)
    fast = kernels.core_segments_velocity(points, a, b, gamma, 0.05)
    assert np.abs(fast - slow).max() < 1e-12 * np.abs(slow).max()
    plain = np.einsum("mnk,n->mk", reference.segment_velocity(points, a, b), gamma)
    assert np.abs(kernels.core_segments_velocity(points, a, b, gamma, 0.0) - plain).max() < \
        1e-10 * np.abs(plain).max()
    for h, rc in ((0.7, 0.0), (0.01, 0.05), (0.0, 0.05)):
        v = kernels.core_segments_velocity(np.array([[h, 0.0, 0.0]]), np.array([[0, -1e3, 0.0]]),
                                           np.array([[0, 1e3, 0.0]]), np.ones(1), rc)[0]
        assert np.linalg.norm(v) == pytest.approx(h / (2 * math.pi * (h**2 + 2 * rc**2)),
                                                  rel=1e-5, abs=1e-12)


def test_regularized_point_sources():
    # the panel method's free wake takes its source panels as point sources: compiled against
    # the reference; q r / (4 pi |r|^3) without a core (Gauss: outflow q through a sphere);
    # q rc / (4 pi (2 rc^2)^(3/2)) at the core radius rc
    rng = np.random.default_rng(5)
    points, centres, q = rng.normal(size=(30, 3)), rng.normal(size=(20, 3)), rng.normal(size=20)
    with kernels.use_backend("numpy"):
        slow = kernels.core_sources_velocity(points, centres, q, 0.1)
    fast = kernels.core_sources_velocity(points, centres, q, 0.1)
    assert np.abs(fast - slow).max() < 1e-12 * np.abs(slow).max()
    far = kernels.core_sources_velocity(np.array([[0.0, 0.0, 3.0]]), np.zeros((1, 3)),
                                        np.array([2.0]), 0.0)[0]
    assert far == pytest.approx([0.0, 0.0, 2.0 / (4 * math.pi * 9.0)], rel=1e-12, abs=1e-15)
    flux = 4 * math.pi * 3.0**2 * far[2]
    assert flux == pytest.approx(2.0, rel=1e-12)
    at_core = kernels.core_sources_velocity(np.array([[0.1, 0.0, 0.0]]), np.zeros((1, 3)),
                                            np.ones(1), 0.1)[0, 0]
    assert at_core == pytest.approx(0.1 / (4 * math.pi * 0.02**1.5), rel=1e-12)


def test_treecode_against_direct_sums():
    # the free wake's fast summation (aero/kernels/treecode.py) on a wavy, cambered sheet of
    # 200 x 47 vortex rings (18,952 segments) seen from 9,600 points just off it: measured
    # 4.5e-4, 1.5e-3 and 9.1e-3 of the largest velocity at theta 0.2, 0.3 and 0.5 (second order
    # in theta), and 8.6e-4 at the default 0.25 (5.6e-5 at 0.1); summed directly below
    # TREE_FROM
    lines, nodes = 200, 48
    x = np.repeat(np.arange(lines)[:, None] * 0.05, nodes, axis=1)
    y = np.repeat(np.linspace(-5, 5, nodes)[None], lines, axis=0)
    grid = np.stack([x, y, 0.1 * np.sin(x) + 0.004 * y**2], axis=-1)
    rings = np.sin(np.linspace(0, np.pi, nodes - 1))[None] * (
        1 + 0.2 * np.sin(np.arange(lines - 1)[:, None] * 0.1))
    padded = np.zeros((lines + 1, nodes - 1))
    padded[1:lines] = rings
    side = np.zeros((lines - 1, nodes + 1))
    side[:, 1:-1] = rings
    a = np.concatenate([grid[:, :-1].reshape(-1, 3), grid[:-1].reshape(-1, 3)])
    b = np.concatenate([grid[:, 1:].reshape(-1, 3), grid[1:].reshape(-1, 3)])
    gamma = np.concatenate([(padded[1:] - padded[:-1]).ravel(),
                            (side[:, :-1] - side[:, 1:]).ravel()])
    points = grid.reshape(-1, 3) + 0.01
    direct = kernels.core_segments_velocity(points, a, b, gamma, 0.0125)
    scale = np.linalg.norm(direct, axis=1).max()
    for theta, bound in ((0.2, 6e-4), (0.25, 1.2e-3), (0.5, 1.2e-2)):
        fast = kernels.core_segments_velocity(points, a, b, gamma, 0.0125, theta)
        assert np.linalg.norm(fast - direct, axis=1).max() < bound * scale, theta
    few = slice(0, kernels.TREE_FROM)
    assert np.array_equal(kernels.core_segments_velocity(points, a[few], b[few], gamma[few],
                                                         0.0125, 0.25),
                          kernels.core_segments_velocity(points, a[few], b[few], gamma[few],
                                                         0.0125))


def test_panel_closed_forms():
    # unit square in z = 0, normal +z
    sq = np.array([[[-0.5, -0.5, 0], [0.5, -0.5, 0], [0.5, 0.5, 0], [-0.5, 0.5, 0]]], float)
    tri = np.array([False])
    # on the axis at height z, the solid angle of a square of side 1:
    # Omega = 4 asin(1 / (1 + 4 z^2)) (a/2 = 1/2); doublet potential Omega / 4 pi
    for z in (0.1, 1.0, 3.0):
        dub, src = reference.influence(np.array([[0, 0, z]]), sq, tri, far=1e9)
        assert dub[0, 0] == pytest.approx(4 * math.asin(1 / (1 + 4 * z * z)) / (4 * math.pi),
                                          rel=1e-12)
        below, _ = reference.influence(np.array([[0, 0, -z]]), sq, tri, far=1e9)
        assert below[0, 0] == pytest.approx(-dub[0, 0], rel=1e-12)
    # source potential at the centre of the square: int dA/R = 4 ln(1 + sqrt 2) (side 1)
    _, src = reference.influence(np.array([[0, 0, 0.0]]), sq, tri, far=1e9)
    assert src[0, 0] == pytest.approx(-4 * math.log(1 + math.sqrt(2)) / (4 * math.pi), rel=1e-12)
    # far field: point source and doublet
    p = np.array([[3.0, 4.0, 12.0]])
    d_near, s_near = reference.influence(p, sq, tri, far=1e9)
    assert s_near[0, 0] == pytest.approx(-1 / (4 * math.pi * 13.0), rel=2e-3)
    assert d_near[0, 0] == pytest.approx(12.0 / (4 * math.pi * 13.0**3), rel=5e-3)


def test_closed_body_doublets_sum_to_minus_one_inside(mesh):
    # Gauss: a closed surface's solid angle is -4 pi from inside, 0 outside (normals outward)
    with kernels.use_backend("numba"):
        old = kernels.FAR_FIELD
        kernels.FAR_FIELD = 1e9   # exact everywhere
        try:
            d_in, _ = kernels.panel_influence(np.array([[6.0, 0.0, 0.0]]), mesh.corners,
                                              mesh.is_triangle)
            d_out, _ = kernels.panel_influence(np.array([[6.0, 0.0, 2.0]]), mesh.corners,
                                               mesh.is_triangle)
        finally:
            kernels.FAR_FIELD = old
    assert d_in.sum() == pytest.approx(-1.0, abs=1e-12)
    assert d_out.sum() == pytest.approx(0.0, abs=1e-12)


def test_backend_name_checked():
    with pytest.raises(ValueError, match="backend"):
        with kernels.use_backend("cuda"):
            pass
