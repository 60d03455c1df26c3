"""Unsteady vortex lattice: vortex rings marched in time behind a rigid aircraft in a prescribed
motion, with a prescribed or a free wake (:func:`time_march`), and the same lattice's small
harmonic oscillations solved in the frequency domain (:func:`harmonic_responses`).

The lattice is the steady one's (:mod:`.solver`): the same bound vortices, control points,
normals and chordwise lines. Each panel carries a vortex ring, its front on the panel's bound
vortex, its back on the next panel's (the last on the trailing edge), its sides along the
lattice's chordwise lines. The wake is rings too, shed from the trailing edge once a step and
carried downstream rigidly, a step's flight (V dt) apart, along the mean freestream (``wake
"freestream"``) or along +x (``"x"``, as the steady lattice lays its legs); the vorticity shed
in the last step lies SHED of a step's flight behind the trailing edge (Katz & Plotkin's
placement, Low-Speed Aerodynamics sec. 13.12: the trailing-edge rings reach a quarter panel
past the edge, V dt a panel long). The newest wake ring has the trailing-edge ring's
circulation of the same step (the Kutta condition, implicit); older ones keep what they had
when shed. A free wake (``"free"``, :mod:`.free_wake`) starts as the freestream one and moves
with the local flow.

Written as horseshoes (each ring the difference of two horseshoes with the same legs), the
panels carry their bound vortices' strengths g (a strip's rings' differences, the steady
lattice's unknowns), and the wake adds, on each of its spanwise lines, a horseshoe of the
vorticity shed there: the difference of the strengths of the two rings it parts. The body's
matrix is the steady lattice's with the first wake line's horseshoes, whose strength holds the
unknown trailing-edge circulation, folded in; it is the same at every step (the body frame)
and is factorized once a run. Once the circulation stops changing, the wake lines carry nothing
but the starting vortex, far downstream, and the solution is the steady lattice's.

Forces (the unsteady Kutta-Joukowski form, Simpson, Palacios & Murua, J. Aircraft 50(5), 2013):
the steady lattice's loads on the bound vortices with the instantaneous relative wind and the
velocity the body and the wake induce there, plus rho dGamma/dt A n on each panel, Gamma its
ring's circulation (the jump of the potential across it), dGamma/dt by the second-order
backward difference (first order at the first step). Compressibility: the steady lattice's
Prandtl-Glauert stretch (quasi-steady in M). A run given a folder keeps its state there every
STORE_EVERY steps, so that a killed run goes on from its last stored step, and writes the body's
and the wake's rings with their circulations as a ParaView time series (:mod:`..run_folder`).

Measured against the exact 2-D results (``tests/validation/test_unsteady.py``; AR 1000, V dt a
chordwise panel): Wagner's impulsive start within 1.8 % at s = 1 and 0.5 % from s = 4 (24
panels a chord); Theodorsen's lift in pitch about the quarter chord and in plunge converges at
first order in the chordwise count, 12 and 16 panels a chord extrapolated within 0.42 % and
0.3 deg at k = 0.1 to 1 (16 alone: 0.04 % / 0.4 deg at k = 0.1, 3.3 % / 1.0 deg at k = 1).
SHED matters: with the shed vorticity a whole step behind the edge the start is 34 % high at
s = 1 (4 panels a chord).

The frequency-domain solve linearizes the lattice about its steady state in the motion's
amplitude: with the wake fixed in the body frame, line r of it carries the trailing-edge
circulation's harmonic times e^(-i w r dt) - e^(-i w (r - 1) dt), so the body's matrix gains
those lines' influence, phase-weighted, and one complex solve per motion, on one factorization
for all motions of a frequency, gives the first harmonics (dGamma/dt exactly i w Gamma). The
far lines are summed in groups (each on one line at its middle, its length at most LUMPING of
its distance behind the trailing edge and an eighth of a wavelength), and the wake's strength
tapers to zero over its last wavelength, the mean of the wakes cut anywhere there, whose
cut-off vortex then cancels to second order: on the AR-1000 wing Theodorsen's lift within
0.23 % and 0.14 deg at 6 wavelengths (0.73 % and 0.6 deg with the wake cut at 3, untapered).
On the ICE 101 (368 vortices) it gives four periods of time marching's first harmonics within
0.12 % and 0.035 deg, on a flying wing with winglets (312) those of rolling, yawing and
sideslipping within 0.13 %; five motions at 1,190 vortices take 0.9 s (every line summed:
16 s, 2.3e-5 apart).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from pathlib import Path

import numpy as np
import scipy.linalg

from ...conditions import FlightCondition
from ...errors import InputError
from ...geometry.aircraft import Aircraft
from ...geometry.mesh import SurfaceMesh
from ...geometry.meshing import vortex_lattice
from .. import kernels
from ..coefficients import HARMONIC, coefficients, harmonic_coefficients
from ..history import RunState, UnsteadyHistory, check_free_wake, check_run, time_step
from ..motion import Motion, Oscillation, SteadyFlight, freestream_geometry, one_frequency
from ..potential.compressibility import beta as pg_beta
from ..potential.compressibility import stretch
from ..potential.options import mesh_counts
from ..run_folder import RunFolder, run_key
from .free_wake import THETA, FreeWake
from .geometry import LatticeGeometry
from .options import VortexLatticeOptions

WAKES = ("freestream", "x", "free")     # "free": .free_wake, laid along the freestream
SHED = 0.25            # the newest shed vorticity's distance behind the trailing edge, in a
                       # step's flight (older lines a step apart behind it; module docstring)
WAVELENGTHS = 6.0      # the harmonic wake's length, in wavelengths of the shed vorticity
LINE_CHUNK = 64        # wake lines per kernel call in the frequency-domain solve
LUMPING = 0.1          # the frequency-domain wake's lumped lines: a group's length over its
                       # distance behind the trailing edge (_lumped_lines; error in the docstring)
BANK_BYTES = 2**32     # the most memory [bytes] the wake lines' stored influence may take
STORE_EVERY = 50       # steps between a run's stored states and snapshots (time_march's folder)
HISTORY = HARMONIC     # the coefficients a run reports at each step


class _Wake:
    """The wake lines: line r (r = 1, 2, ...) the trailing-edge nodes moved r - 1 + SHED
    steps' flight (``step``) along ``d``, in stretched coordinates, each strip a horseshoe
    across it."""

    def __init__(self, te_nodes: list[np.ndarray], step: np.ndarray, d: np.ndarray):
        self.te_nodes, self.step, self.d = te_nodes, step, d

    def legs(self, lines) -> tuple:
        """Horseshoe legs (rows, is_te, at_a, at_b) across the wake lines ``lines`` (line
        numbers; a fractional one lies between its neighbours), strips in the lattice's order
        within each line."""
        rows, at_a = [], []
        offset = 0
        for r in lines:
            for nodes in self.te_nodes:
                rows.append(nodes + (r - 1 + SHED) * self.step)
                at_a.append(offset + np.arange(len(nodes) - 1))
                offset += len(nodes)
        rows = np.concatenate(rows)
        at_a = np.concatenate(at_a)
        return rows, np.ones(len(rows), dtype=bool), at_a, at_a + 1


class RingLattice:
    """The unsteady lattice of ``aircraft`` at ``condition`` (module docstring), in the
    stretched coordinates of its Mach number: the steady lattice's ``geometry``, its control
    points and bound-vortex midpoints (``targets``, those then these), the wake ``lines`` a
    step ``dt`` [s] of flight apart along ``wake``'s direction, the body's horseshoes'
    normalwash ``wash`` (P, P) and velocity at the midpoints ``velocity`` (3, P, P), and those
    of the first wake line's horseshoes per strip, ``first_wash`` (P, S), ``first_velocity``
    (3, P, S); ``sums`` (S, P) turns bound strengths into strip circulations."""

    def __init__(self, aircraft: Aircraft, condition: FlightCondition, dt: float | None,
                 wake: str, options: VortexLatticeOptions | None = None, **settings):
        if wake not in WAKES:
            raise InputError("wake", wake, " or ".join(repr(w) for w in WAKES))
        if aircraft.z_symmetry:
            raise InputError("z_symmetry", aircraft.z_symmetry, "0: the unsteady lattice has "
                             "no image plane yet")
        dt = time_step(aircraft, condition, dt)
        from ..registry import get_fidelity
        opts = get_fidelity("vlm").options(options, **settings)
        n_chord, n_span = mesh_counts(aircraft, opts, per_strip=1)
        self.lattice = lattice = vortex_lattice(aircraft, n_chord, n_span,
                                                condition.deflections)
        self.geometry = g = LatticeGeometry(lattice, opts.trailing_legs)
        self.aircraft, self.condition, self.dt, self.options = aircraft, condition, dt, opts
        self.beta = s = pg_beta(condition.M, "vlm")
        along = (np.array([condition.V, 0.0, 0.0]) if wake == "x"
                 else freestream_geometry(condition))
        d = along / np.linalg.norm(along)
        self.wake_step = condition.V * dt * d      # a step's flight along the wake [m]
        d_s = d * np.array([1.0 / s, 1.0, 1.0])
        d_s /= np.linalg.norm(d_s)
        rows, is_te, at_a, at_b = g.legs
        legs = (stretch(rows, s), is_te, at_a, at_b)
        control, mid = stretch(g.control, s), stretch(g.mid, s)
        self.normal = normal = g.normal * np.array([1.0 / s, 1.0, 1.0])
        self.targets = np.concatenate([control, mid])
        te_nodes = [stretch(surf.grid[:, -1], s) for surf in lattice.surfaces]
        self.lines = _Wake(te_nodes, stretch((condition.V * dt * d)[None], s)[0], d_s)
        self.n_strips = n_strips = sum(len(t) - 1 for t in te_nodes)
        strip_of = np.repeat(np.arange(n_strips), [surf.shape[1] for surf in lattice.surfaces
                                                   for _ in range(surf.shape[0])])
        self.sums = np.zeros((n_strips, g.n))
        self.sums[strip_of, np.arange(g.n)] = 1.0
        first = self.lines.legs(range(1, 2))
        self.legs, self.first_legs, self.first_offset = legs, first, SHED
        self.wash = kernels.horseshoe_normalwash(control, normal, legs, d_s)
        self.first_wash = kernels.horseshoe_normalwash(control, normal, first, d_s)
        self.velocity = kernels.horseshoe_velocity_matrix(mid, legs, d_s)
        self.first_velocity = kernels.horseshoe_velocity_matrix(mid, first, d_s)
        self.centroid = lattice.corners.mean(axis=1)
        self.settings = {"panels": g.n, "n_chord": n_chord, "n_span": n_span, "dt": dt,
                         "wake": wake, "mach": condition.M}

    def rings(self, strength: np.ndarray) -> np.ndarray:
        """(P,) each panel's ring circulation [m^2/s]: its strip's bound strengths summed from
        the leading edge to it (the potential's jump across the panel)."""
        out, panel = [], 0
        for surf in self.lattice.surfaces:
            n_strips, n_chord = surf.shape
            block = strength[panel:panel + n_strips * n_chord]
            out.append(block.reshape(n_strips, n_chord).cumsum(axis=1).ravel())
            panel += n_strips * n_chord
        return np.concatenate(out)

    def snapshot(self, ring: np.ndarray, shed: np.ndarray, n: int,
                 lines: list[np.ndarray] | None = None) -> tuple[SurfaceMesh, dict]:
        """(mesh, cell data) of the body's panels and the wake's rings at step ``n`` (physical
        coordinates): each panel's ring circulation ``ring`` (P,), and behind each strip the
        rings between the trailing edge and wake line 1, then between lines r and r + 1, with
        the circulation ``shed`` (steps + 1, S) at steps n, n - 1, ...; "circulation" [m^2/s],
        component 0 the body, 1 the wake. ``lines``: per surface the trailing edge and lines
        1 .. n (n + 1, m + 1, 3) of a free wake (default: the prescribed wake's)."""
        corners = self.lattice.corners.reshape(-1, 3)
        nodes, panels, circulation = [corners], [np.arange(len(corners)).reshape(-1, 4)], [ring]
        offset, strip = len(corners), 0
        behind = np.concatenate([[0.0], np.arange(n) + SHED])   # TE, lines 1 .. n [steps]
        for k, surf in enumerate(self.lattice.surfaces):
            te = surf.grid[:, -1]                                  # (m + 1, 3)
            m = len(te) - 1
            grid = (te[None] + behind[:, None, None] * self.wake_step if lines is None
                    else lines[k])                                 # (n + 1, m + 1, 3)
            nodes.append(grid.reshape(-1, 3))
            j, i = np.meshgrid(np.arange(n), np.arange(m), indexing="ij")
            first = offset + j * (m + 1) + i
            panels.append(np.stack([first, first + 1, first + m + 2, first + m + 1],
                                   axis=-1).reshape(-1, 4))
            circulation.append(shed[n - np.arange(n), strip:strip + m].ravel())
            offset += grid.shape[0] * grid.shape[1]
            strip += m
        panels = np.concatenate(panels)
        component = np.r_[np.zeros(self.geometry.n, dtype=int),
                          np.ones(len(panels) - self.geometry.n, dtype=int)]
        mesh = SurfaceMesh(np.concatenate(nodes), panels, component, ("body", "wake"))
        return mesh, {"circulation": np.concatenate(circulation)}

    def loads(self, strength, induced, wind, ring_rate) -> tuple[np.ndarray, np.ndarray]:
        """(force [N], moment [N m] about the reference point), geometry axes: the steady
        loads of bound strengths (P,) with the stretched ``induced`` velocity (P, 3) at the
        midpoints and the relative ``wind`` at the force points, plus rho ``ring_rate`` A n
        (the rings' dGamma/dt (P,) [m^2/s^2]); bilinear in (strength, induced + wind) and
        linear in ring_rate, so it serves complex amplitudes too."""
        g, c, ref = self.geometry, self.condition, np.asarray(self.aircraft.reference.point)
        physical = induced.copy()
        physical[:, 0] /= self.beta
        force, moment, _ = g.loads(strength, physical, wind, c, ref, False, None,
                                   trefftz=False)
        pressure = (c.rho * ring_rate * g.area)[:, None] * g.normal
        return (force + pressure.sum(0),
                moment + np.cross(self.centroid - ref, pressure).sum(0))


class _WakeBank:
    """The velocity the wake lines induce at the body's points (T, 3) [stretched]: the wake is
    fixed in the body frame, so each line's influence per unit strength is computed once, when
    it is shed, and kept while the bank fits in BANK_BYTES (else each step sums the lines by the
    kernel again)."""

    def __init__(self, lines: _Wake, targets: np.ndarray, steps: int, n_strips: int):
        self.lines, self.targets = lines, targets
        size = steps * len(targets) * 3 * n_strips * 8
        self.kept = (np.empty((steps, n_strips, len(targets) * 3)) if size <= BANK_BYTES
                     else None)
        self.filled = 0

    def velocity(self, strengths: np.ndarray | None, n: int) -> np.ndarray:
        """At step n, lines 1 .. n with ``strengths`` (n * S,) (None: nothing known yet)."""
        if strengths is None:
            return np.zeros((len(self.targets), 3))
        if self.kept is None:
            return kernels.horseshoe_velocity(self.targets, self.lines.legs(range(1, n + 1)),
                                              self.lines.d, strengths)
        for r in range(self.filled + 1, n + 1):
            unit = kernels.horseshoe_velocity_matrix(self.targets,
                                                     self.lines.legs(range(r, r + 1)),
                                                     self.lines.d)
            self.kept[r - 1] = unit.transpose(2, 1, 0).reshape(len(unit[0, 0]), -1)
        self.filled = max(self.filled, n)
        flat = self.kept[:n].reshape(-1, self.kept.shape[2])
        return (strengths @ flat).reshape(-1, 3)


def time_march(aircraft: Aircraft, motion: Motion, condition: FlightCondition, steps: int,
               dt: float | None = None, options: VortexLatticeOptions | None = None, *,
               wake: str = "freestream",
               progress: Callable[[int, int, str], None] | None = None,
               folder: str | Path | None = None, every: int = STORE_EVERY,
               core: float | None = None, theta: float | None = THETA,
               **settings) -> UnsteadyHistory:
    """March the vortex rings of ``aircraft`` (its lattice at the fidelity 'vlm' options, as
    :func:`tailless.solve` takes them) through ``steps`` steps of ``dt`` [s] (default: the
    flight of 1/16 reference chord at ``condition``'s speed) in ``motion`` (a
    :class:`~tailless.aero.motion.Motion`: relative wind at body points at time t), starting
    from rest with no wake: an impulsive start into the motion at t = dt. ``condition``: the
    mean flight condition (speed, density, Mach number; the wind axes of CL and CD).
    ``progress(done, total, step)`` is called every 10 steps. ``folder``: where the run keeps
    its state and its snapshots every ``every`` steps and at the end (:mod:`..run_folder`):
    a run given the folder of a killed (or shorter) run of the same aircraft, condition,
    settings and motion goes on from its last stored step. ``wake``: "freestream" or "x"
    (prescribed, rigid along that direction), or "free" (:mod:`.free_wake`, its segments'
    core radius ``core`` [m], its sums by the treecode with opening ratio ``theta``, None:
    direct sums)."""
    check_run(motion, steps)
    if isinstance(every, bool) or not isinstance(every, int) or not 1 <= every <= 100_000:
        raise InputError("every", every, "a whole number from 1 to 100,000")
    check_free_wake(wake == "free", core, theta)
    body = RingLattice(aircraft, condition, dt, wake, options, **settings)
    g, ref, dt = body.geometry, aircraft.reference, body.dt
    n_strips, sums, normal = body.n_strips, body.sums, body.normal
    free = FreeWake(body, core, theta) if wake == "free" else None
    march = _March(body, motion, steps, free)
    store = None if folder is None else RunFolder(folder)
    key = run_key(aircraft=aircraft.to_file_dict(), condition=condition.to_file_dict(),
                  options=dataclasses.asdict(body.options), settings=body.settings,
                  core=None if free is None else free.core,
                  theta=None if free is None else free.theta)
    start = 0 if store is None else march.resume(store.load(key), store.path)
    if start >= steps:
        return march.history({**body.settings, "steps": steps, "resumed_at": start})
    lu = scipy.linalg.lu_factor(body.wash - body.first_wash @ sums)
    velocity = body.velocity - np.einsum("kps,sq->kpq", body.first_velocity, sums)
    bank = None if free else _WakeBank(body.lines, body.targets, steps, n_strips)
    for n in range(start + 1, steps + 1):
        t = n * dt
        wind, wind_cp = march.winds(n)
        induced = (free.induced(body.targets, march.shed, n, theta=free.theta_body) if free else
                   bank.velocity(_wake_strengths(march.shed, n), n))
        wash = np.einsum("ij,ij->i", induced[:g.n], normal)
        rhs = -np.einsum("ij,ij->i", wind_cp, g.normal) - wash
        strength = scipy.linalg.lu_solve(lu, rhs)
        march.shed[n] = sums @ strength
        v_mid = np.einsum("kpq,q->pk", velocity, strength) + induced[g.n:]
        ring = body.rings(strength)
        before = march.before
        rate = ((ring - before[0]) if n == 1 else
                (1.5 * ring - 2.0 * before[0] + 0.5 * before[1])) / dt
        march.before = np.stack([ring, before[0]])
        c = coefficients(*body.loads(strength, v_mid, wind, rate), condition, ref, cdi=0.0)
        march.record(n, c)
        lines = None
        if free is not None:
            lines = free.snapshot_lines()
            march.wake_speed[n - 1] = free.convect(strength, march.shed, n,
                                             lambda points: motion.relative_wind(points, t))
        if store is not None and (n % every == 0 or n == steps):
            store.save(key, **march.state(n))
            store.snapshot(n, t, *body.snapshot(ring, march.shed, n, lines))
        if progress and (n % 10 == 0 or n == steps):
            progress(n, steps, f"t = {t:.4g} s")
    return march.history({**body.settings, "steps": steps, "resumed_at": start})


class _March(RunState):
    """The lattice's run state (:class:`~..history.RunState`), with a free wake's lines
    (held by ``free``)."""

    def __init__(self, body: RingLattice, motion: Motion, steps: int, free: FreeWake | None):
        super().__init__(motion, steps, body.n_strips, body.geometry.n, body.dt)
        self.body, self.free = body, free

    def winds(self, n: int) -> tuple[np.ndarray, np.ndarray]:
        """The relative wind at step ``n`` at the force points and at the control points."""
        t, g = n * self.dt, self.body.geometry
        wind, wind_cp = (self.motion.relative_wind(g.force_points, t),
                         self.motion.relative_wind(g.control, t))
        self.digest(n, wind, wind_cp)
        return wind, wind_cp

    def extra(self) -> dict:
        if self.free is None:
            return {}
        return {f"wake_{k}": lines for k, lines in enumerate(self.free.lines)}

    def take(self, state: dict) -> None:
        if self.free is not None:
            self.free.lines = [state[f"wake_{k}"] for k in range(len(self.free.lines))]


def _wake_strengths(shed: np.ndarray, n: int) -> np.ndarray | None:
    """(n * S,) the known strengths of the horseshoes on wake lines 1 .. n at step n (None at
    the first step, where line 1 holds only the unknown): line r parts the rings shed at steps
    n - r + 1 (ahead) and n - r (behind); line 1's ahead ring is this step's (the unknown, in
    the body's matrix), line n's behind ring none."""
    if n == 1:
        return None
    ahead = shed[n - np.arange(1, n + 1) + 1]     # ring between line r - 1 and r: shed at n-r+1
    behind = np.vstack([shed[n - np.arange(1, n) ], np.zeros((1, shed.shape[1]))])
    out = behind - ahead
    out[0] = behind[0]                            # line 1: the unknown part is in the matrix
    return out.ravel()


def harmonic_response(aircraft: Aircraft, motion: Oscillation, condition: FlightCondition,
                      dt: float | None = None, options: VortexLatticeOptions | None = None,
                      **settings) -> dict:
    """The first harmonics of the coefficients in one small harmonic ``motion``
    (:func:`harmonic_responses` of it alone)."""
    return harmonic_responses(aircraft, (motion,), condition, dt, options, **settings)[0]


def harmonic_responses(aircraft: Aircraft, motions, condition: FlightCondition,
                       dt: float | None = None, options: VortexLatticeOptions | None = None, *,
                       wake: str = "freestream", wavelengths: float = WAVELENGTHS,
                       lumping: float = LUMPING, **settings) -> list[dict]:
    """The first harmonics of the coefficients (HISTORY) in each small harmonic motion of
    ``motions`` (Oscillations of one frequency) about ``condition``, each the complex
    amplitude c of Re(c e^(i omega t)), from one factorization: the time-marching lattice (its
    wake lines ``dt`` of flight apart, as :func:`time_march`) linearized in the motion's
    amplitude, its wake's shed vorticity carried as the trailing-edge circulation's harmonic
    e^(-i omega r dt) on line r, over ``wavelengths`` of its wavelength (at least 20
    reference chords), tapered over the last (on the AR-1000 wing at k = 0.1, 3, 6 and 12
    wavelengths give |C_L| within 0.001 %), its far lines lumped by ``lumping``
    (:func:`_lumped_lines`; 0: every line summed)."""
    motions, w = one_frequency(motions)
    if not (isinstance(wavelengths, (int, float)) and 0 < wavelengths <= 100):
        raise InputError("wavelengths", wavelengths, "a wake length from 0 to 100 wavelengths")
    if wake == "free":
        raise InputError("wake", wake, "'freestream' or 'x': the frequency-domain solve "
                         "linearizes about a wake fixed to the body")
    if not (isinstance(lumping, (int, float)) and 0 <= lumping <= 1):
        raise InputError("lumping", lumping, "a lumped line's length from 0 (none) to 1 of its "
                         "distance behind the trailing edge")
    body = RingLattice(aircraft, condition, dt, wake, options, **settings)
    g, ref, dt = body.geometry, aircraft.reference, body.dt
    length = max(wavelengths * 2 * math.pi * condition.V / w, 20.0 * ref.chord)
    n_lines = int(math.ceil(length / (condition.V * dt)))
    taper = 2 * math.pi / (w * dt)     # the wake's last wavelength, in lines
    shed = _harmonic_wake(body, _lumped_lines(n_lines, w * dt, lumping), w, taper)
    n = g.n
    wake_wash = np.einsum("stk,tk->ts", shed[:, :n], body.normal)
    mean_wind = SteadyFlight(condition, ref)
    mean = scipy.linalg.solve(body.wash, -np.einsum(
        "ij,ij->i", mean_wind.relative_wind(g.control), g.normal))
    rhs = np.stack([-np.einsum("ij,ij->i", m.harmonic_wind(g.control), g.normal)
                    for m in motions], axis=1)
    strengths = scipy.linalg.solve(body.wash + wake_wash @ body.sums, rhs)
    mean_mid = np.einsum("kpq,q->pk", body.velocity, mean)
    wind = mean_wind.relative_wind(g.force_points)
    out = []
    for motion, strength in zip(motions, strengths.T):
        induced = (np.einsum("kpq,q->pk", body.velocity, strength)
                   + np.einsum("stk,s->tk", shed[:, n:], body.sums @ strength))
        first = body.loads(strength, mean_mid, wind, 1j * w * body.rings(strength))
        second = body.loads(mean, induced, motion.harmonic_wind(g.force_points), np.zeros(n))
        out.append(harmonic_coefficients(first[0] + second[0], first[1] + second[1],
                                         condition, ref))
    return out


def _lumped_lines(n_lines: int, phase_step: float, lumping: float) -> list[tuple[int, int]]:
    """The wake lines 1 .. n_lines in consecutive groups (first, last), each summed as one
    line at its middle: a group ends once its length (in steps) would pass ``lumping`` times
    the distance of its first line behind the trailing edge, or an eighth of the shed
    vorticity's wavelength (``phase_step`` = omega dt, radians a step). Midpoint summation of
    the lines' smooth influence, second order in the group's length over its distance."""
    most = max(1, int(math.pi / 4 / phase_step))
    groups, first = [], 1
    while first <= n_lines:
        size = max(1, min(most, int(lumping * (first - 1 + SHED))))
        last = min(first + size - 1, n_lines)
        groups.append((first, last))
        first = last + 1
    return groups


def _harmonic_wake(body: RingLattice, groups: list[tuple[int, int]], omega: float,
                   taper: float) -> np.ndarray:
    """(S, T, 3) complex: the stretched velocity at the body's targets of the harmonic wake per
    unit trailing-edge circulation of each strip: line r carries e^(-i omega r dt) -
    e^(-i omega (r - 1) dt) of it, times a weight falling linearly from 1 to 0 over the last
    ``taper`` lines (the mean of the wakes cut anywhere in that span: a cut wake's end acts as
    a vortex of the wake's oscillating strength, whose effect the mean cancels to second
    order); a group of lines (first, last) their sum on one line at the group's middle,
    LINE_CHUNK groups a kernel call."""
    s_count, dt = body.n_strips, body.dt
    n_lines = groups[-1][1]
    r = np.arange(1, n_lines + 1)
    weight = ((np.exp(-1j * omega * r * dt) - np.exp(-1j * omega * (r - 1) * dt))
              * np.clip((n_lines + 0.5 - r) / max(taper, 1), 0.0, 1.0))
    summed = np.concatenate([[0.0], np.cumsum(weight)])
    out = np.zeros((s_count, len(body.targets), 3), dtype=complex)
    for start in range(0, len(groups), LINE_CHUNK):
        chunk = np.array(groups[start:start + LINE_CHUNK])
        unit = kernels.horseshoe_velocity_matrix(body.targets,
                                                 body.lines.legs(chunk.mean(axis=1)),
                                                 body.lines.d)   # (3, T, lines x strips)
        phase = summed[chunk[:, 1]] - summed[chunk[:, 0] - 1]
        out += np.einsum("ktls,l->stk", unit.reshape(3, len(body.targets), len(chunk),
                                                     s_count), phase)
    return out
