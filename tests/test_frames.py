"""The geometry-to-body transform (docs/conventions.md): x_b = -(x_g - x_ref),
y_b = y_g - y_ref, z_b = -(z_g - z_ref)."""

import numpy as np

import tailless as tl


def test_known_points():
    ref = (7.0, 0.0, 0.5)
    # a point 1 m ahead of the reference, on the right wing, 1 m above it
    g = np.array([6.0, 2.0, 1.5])
    assert np.allclose(tl.geometry_to_body(g, ref), [1.0, 2.0, -1.0])


def test_round_trip_and_vectors():
    rng = np.random.default_rng(0)
    pts = rng.normal(size=(20, 3))
    ref = (1.0, -2.0, 3.0)
    assert np.allclose(tl.body_to_geometry(tl.geometry_to_body(pts, ref), ref), pts)
    # an upward free vector in geometry is negative z_b (z down) and independent of ref
    assert np.allclose(tl.vector_geometry_to_body([0.0, 0.0, 1.0]), [0.0, 0.0, -1.0])
    assert np.allclose(tl.vector_geometry_to_body([1.0, 0.0, 0.0]), [-1.0, 0.0, 0.0])
