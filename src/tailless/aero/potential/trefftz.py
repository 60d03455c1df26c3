"""Trefftz-plane analysis of a trailing wake (Katz & Plotkin sec. 8.2; AVL's Trefftz plane).

The wake far downstream is a set of straight strips in the plane normal to the wake direction
(the geometry x axis, or the freestream; :func:`trefftz_plane` gives the coordinates), each of
constant circulation Gamma (positive as the lift of a bound vortex along +y). Each strip is
equivalent to two trailing point vortices at its ends; their normal wash w at one point of
each strip (its midpoint, or the lattice's strip centre, where AVL takes it) gives the induced
drag D = -(rho/2) sum Gamma w ds, and the Kutta-Joukowski force of
the bound circulation gives lift rho V sum Gamma dy and side force -rho V sum Gamma dz.
"""

from __future__ import annotations

import numpy as np


def trefftz_forces(ends_a, ends_b, gamma, speed: float, rho: float,
                   image: tuple[float, int] | None = None, centre=0.5
                   ) -> tuple[float, float, float]:
    """(lift +z, side force +y, induced drag +x) [N] in geometry axes from wake strips with end
    points (K, 2) as (y, z) [m] and circulations (K,) [m^2/s]. ``image``: (z [m], iZsym) of a
    plane z = const in which the wake has an image of -iZsym times its circulation (AVL's z
    symmetry: 1 for ground effect), whose wash the strips feel too. ``centre`` (K,) or scalar:
    where across each strip its wash is taken (0 at a, 1 at b), as in
    :func:`~tailless.aero.loading.span_loading`."""
    a, b, g = np.asarray(ends_a, float), np.asarray(ends_b, float), np.asarray(gamma, float)
    at = np.broadcast_to(np.asarray(centre, float), g.shape)
    ds = b - a
    length = np.linalg.norm(ds, axis=1)
    keep = length > 0
    a, b, g, ds, length, at = a[keep], b[keep], g[keep], ds[keep], length[keep], at[keep]
    mid = a + at[:, None] * ds
    normal = np.column_stack([-ds[:, 1], ds[:, 0]]) / length[:, None]   # +z for a +y strip
    # vortices along +x of strength g at b, -g at a; v = G/(2 pi r^2) (-dz, dy)
    wash = np.zeros(len(mid))
    vortices = [(b, g), (a, -g)]
    if image is not None:
        z0, iz = image
        mirror = np.array([0.0, 2.0 * z0])
        vortices += [(mirror + b * [1, -1], -iz * g), (mirror + a * [1, -1], iz * g)]
    for ends, strength in vortices:
        d = mid[:, None, :] - ends[None]
        r2 = np.einsum("ijk,ijk->ij", d, d)
        with np.errstate(divide="ignore", invalid="ignore"):
            k = np.where(r2 > 1e-24, strength[None] / (2 * np.pi * r2), 0.0)
        v = np.stack([-d[..., 1] * k, d[..., 0] * k], axis=-1).sum(axis=1)
        wash += np.einsum("ik,ik->i", v, normal)
    drag = -0.5 * rho * np.sum(g * wash * length)
    lift = rho * speed * np.sum(g * ds[:, 0])
    side = -rho * speed * np.sum(g * ds[:, 1])
    return float(lift), float(side), float(drag)


def trefftz_plane(points, direction) -> np.ndarray:
    """(K, 2) coordinates of points (K, 3) [m] in the plane normal to the wake ``direction``
    (geometry axes): along the geometry y axis made normal to it, and along direction x that
    one (geometry y and z for a wake along x)."""
    d = np.asarray(direction, float) / np.linalg.norm(direction)
    across = np.array([0.0, 1.0, 0.0]) - d[1] * d
    across /= np.linalg.norm(across)
    up = np.cross(d, across)
    p = np.asarray(points, float)
    return np.column_stack([p @ across, p @ up])
