"""Prandtl-Glauert compressibility for the potential-flow solvers (Goethert's rule).

The linearized compressible potential equation beta^2 phi_xx + phi_yy + phi_zz = 0,
beta = sqrt(1 - M^2), becomes Laplace's equation in coordinates stretched along the wake axis,
x' = x / beta. The solvers evaluate their influence coefficients in the stretched geometry. With
the physical potential phi = phi'/beta, a unit physical singularity induces the stretched
velocity with its x component divided by beta (the VLM uses this form, as AVL does), and the
pressure coefficient is Cp = Cp'/beta^2 with Cp' from the stretched problem whose lateral
kinematic velocities are scaled by beta (the panel method). The boundary condition is exact to
first order in the surface slopes (thin bodies); the approximation fails as M -> 1, so Mach
numbers of 0.95 and above are refused.
"""

from __future__ import annotations

import math

import numpy as np

from ...errors import InputError

MAX_MACH = 0.95


def beta(mach: float, solver: str) -> float:
    """sqrt(1 - M^2); refuses Mach numbers a potential-flow solver cannot represent."""
    if not 0.0 <= mach < MAX_MACH:
        raise InputError("mach", mach, f"a subsonic Mach number below {MAX_MACH} for the "
                         f"potential-flow solver '{solver}' (the 'euler' and 'rans' "
                         "fidelities are set up for subsonic flow below 0.9 today)")
    return math.sqrt(1.0 - mach * mach)


def stretch(points, b: float) -> np.ndarray:
    """Points (..., 3) with x divided by beta."""
    out = np.array(points, dtype=float, copy=True)
    out[..., 0] /= b
    return out
