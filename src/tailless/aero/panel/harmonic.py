"""The panel method's small harmonic oscillations, solved in the frequency domain.

Linearized in the motion's amplitude about the steady flow, with the wake fixed to the body
along the steady solver's direction, the first harmonic mu_1 of the doublets solves

    (C + C_w(omega)) mu_1 = -B sigma_1,     sigma_1 = -n . W_1,

W_1 the relative wind's harmonic (:class:`~tailless.aero.motion.Oscillation`), C_w(omega) the
harmonic wake folded into the columns of the panels above and below each trailing edge: at x
behind the edge the wake carries the edge's jump mu_upper - mu_lower shed x / V earlier,
times e^(-i omega x / V). Its panels are laid in rows of growing length (FIRST of the
reference chord behind the edge, each row at most LUMPING of its distance from the edge and an
eighth of the wavelength 2 pi V / omega, out to WAVELENGTHS of it and at least 20 chords): the
first row carries the edge's jump itself, so that no vortex is left on the trailing edge (a
first row at its mean strength, c / 32 long, left one there: Theodorsen's lift 13 % off at 48
panels a chord), every other row the mean of e^(-i omega x / V) over it, tapered to zero over
the last wavelength as the lattice's (:mod:`..vlm.unsteady`). C + C_w differs from the steady system C + C_kutta only in
those columns, a change of rank W (the trailing-edge panels), so the steady factorization
serves it through the Woodbury identity: 2 W real solves and one W x W complex one.

Pressures by the unsteady Bernoulli equation in the body frame (Katz & Plotkin, Low-Speed
Aerodynamics, 2nd ed., sec. 13.8): Cp = (|W|^2 - |q|^2) / V^2 - 2 (d phi / dt) / V^2, its first
harmonic (2 W_0 . W_1 - 2 q_0 . q_1) / V^2 - 2 i omega phi_1 / V^2, q the surface velocity
(the tangential wind and the surface gradient of mu, as the steady solver's) and phi = mu / beta
the perturbation potential on the surface; compressibility quasi-steady (Goethert's rule at
the mean Mach number).
"""

from __future__ import annotations

import math

import numpy as np

from ...conditions import FlightCondition
from ...errors import InputError
from ...geometry.aircraft import Aircraft
from .. import kernels
from ..coefficients import harmonic_coefficients
from ..motion import one_frequency
from ..potential.compressibility import stretch
from .steady import PanelSolver
from .wake import Wake

FIRST = 1.0 / 1024.0   # the first wake row's length, in reference chords
LUMPING = 0.1          # a row's length at most this fraction of its distance from the edge
WAVELENGTHS = 6.0      # the harmonic wake's length, in wavelengths (at least 20 chords)


def harmonic_rows(chord: float, speed: float, omega: float, wavelengths: float = WAVELENGTHS
                  ) -> tuple[np.ndarray, np.ndarray]:
    """(edges (G + 1,) [m] of the wake's rows behind the trailing edge, their strengths (G,)
    complex per unit jump at the edge; ``chord`` [m], ``speed`` [m/s], ``omega`` [rad/s]):
    module docstring."""
    wavelength = 2 * math.pi * speed / omega
    length = max(wavelengths * wavelength, 20.0 * chord)
    edges = [0.0]
    while edges[-1] < length:
        x = edges[-1]
        edges.append(x + min(max(FIRST * chord, LUMPING * x), wavelength / 8))
    x = np.array(edges)
    phase = omega / speed
    mean = (np.exp(-1j * phase * x[:-1]) - np.exp(-1j * phase * x[1:])) / (
        1j * phase * np.diff(x))
    mean[0] = 1.0
    middle = 0.5 * (x[:-1] + x[1:])
    taper = np.clip((x[-1] - middle) / wavelength, 0.0, 1.0)
    return x, mean * taper


def harmonic_responses(aircraft: Aircraft, motions, condition: FlightCondition,
                       solver: PanelSolver, wavelengths: float = WAVELENGTHS) -> list[dict]:
    """The first harmonics of the coefficients (HARMONIC) in each small harmonic motion of
    ``motions`` (Oscillations of one frequency) about ``condition``, each the complex
    amplitude c of Re(c e^(i omega t)), on ``solver`` (the steady panel solver of the
    condition's deflections and Mach number, whose factorization and wake direction serve)."""
    motions, omega = one_frequency(motions)
    if aircraft.z_symmetry:
        raise InputError("z_symmetry", aircraft.z_symmetry, "0: the panel method's harmonic "
                         "wake has no image plane yet")
    body, kutta, ref = solver.body, solver.wake, aircraft.reference
    b, n = solver.beta, solver.mesh.n_panels
    x, weights = harmonic_rows(ref.chord, condition.V, omega, wavelengths)
    rows = Wake.behind(solver.mesh, kutta.direction)
    for far in x[1:]:
        rows.extend(rows.nodes[0] + far * rows.direction)
    plain = np.zeros(len(kutta), dtype=bool)
    harmonic = np.zeros((n, len(kutta)), dtype=complex)
    for g, weight in enumerate(weights):
        unit, _ = kernels.panel_influence(body.centroids_s, stretch(rows.corners(g), b), plain)
        harmonic += weight * unit
    steady, _ = kernels.panel_influence(body.centroids_s, body.kutta_s, plain)
    change = harmonic - steady                          # (N, W): C_w - C_kutta per wake strip
    fold = np.zeros((len(kutta), n))                    # S: mu -> mu_upper - mu_lower
    fold[np.arange(len(kutta)), kutta.upper] += 1.0
    fold[np.arange(len(kutta)), kutta.lower] -= 1.0
    lateral = np.array([1.0, b, b])
    mean_wind = solver._stretched_wind(condition)
    mu0 = solver._doublets(solver._sources([mean_wind]), direct=True)[0][0]
    winds = [m.harmonic_wind(solver.mesh.centroids) * lateral for m in motions]
    rhs = np.stack([-body.source.matvec(-np.einsum("ij,ij->i", w, body.normals_s))
                    for w in winds])
    mu = _woodbury(body.system, change, fold, rhs)
    _, q0 = solver._surface_flow(mu0, mean_wind, condition)
    out = []
    for wind, mu1 in zip(winds, mu):
        t = body.normals_s
        tangential = wind - np.einsum("ij,ij->i", wind, t)[:, None] * t
        q1 = tangential + body.gradient(mu1)
        cp1 = (2 * np.einsum("ij,ij->i", mean_wind, wind) - 2 * np.einsum("ij,ij->i", q0, q1)
               ) / (condition.V * b) ** 2 - 2j * omega * (mu1 / b) / condition.V**2
        force = -(condition.dynamic_pressure * cp1)[:, None] * solver.mesh.vector_areas
        moment = np.cross(solver.mesh.centroids - np.asarray(ref.point), force)
        out.append(harmonic_coefficients(force.sum(0), moment.sum(0), condition, ref))
    return out


def _woodbury(system, change: np.ndarray, fold: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """(K, N) complex: x solving (A + change fold) x = rhs for complex right-hand sides (K, N),
    A the factorized ``system`` (real: its solves take real and imaginary parts apart)."""
    def solve(v):   # A^-1 v for complex v (M, N)
        both = system.solve(np.concatenate([v.real, v.imag]), direct=True)[0]
        return both[:len(v)] + 1j * both[len(v):]
    a_rhs = solve(rhs)                                  # (K, N)
    a_change = solve(change.T)                          # (W, N): A^-1 change, transposed
    small = np.eye(len(fold)) + fold @ a_change.T       # I + S A^-1 U  (W, W)
    return a_rhs - (a_change.T @ np.linalg.solve(small, fold @ a_rhs.T)).T
