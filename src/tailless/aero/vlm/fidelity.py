"""The vortex lattice as a registered fidelity."""

from __future__ import annotations

from ...conditions import FlightCondition
from ...geometry.aircraft import Aircraft
from ...geometry.meshing import vortex_lattice
from ..base import Capabilities, Fidelity
from ..potential.options import check_system_size, mesh_counts
from ..potential.viscous import profile_drag
from .options import VortexLatticeOptions
from .solver import VortexLatticeSolver


class VortexLattice(Fidelity):
    """Horseshoe vortices on the camber surface, as AVL (:mod:`.solver`)."""

    name = "vlm"
    title = "vortex-lattice method"
    level = 1
    elements = "vortices"
    Options = VortexLatticeOptions
    capabilities = Capabilities(batch=True, exact_sensitivities=True,
                                shared_factorization=True, unsteady=True)
    study_resolution = {"default": {"panels": 1200}, "quick": {"panels": 400}}
    blas_threads = 1   # its LU and products are short (1,152 vortices: 576 x 576 halves)
    # beside the kernels, and BLAS's second thread, waiting on after each call, takes a core
    # from them: a derivative set 0.21-0.26 s on two BLAS threads, 0.13-0.15 s on one

    def prepare(self, aircraft: Aircraft, options: VortexLatticeOptions) -> VortexLatticeOptions:
        n_chord, n_span = mesh_counts(aircraft, options, per_strip=1)
        return options.replace(n_chord=n_chord, n_span=n_span, panels=None)

    def build_solver(self, aircraft: Aircraft, condition: FlightCondition,
                     options: VortexLatticeOptions, like: VortexLatticeSolver | None = None
                     ) -> VortexLatticeSolver:
        """The solver for ``condition``'s deflections and Mach number; ``like``: a nearby
        configuration's solver (:class:`~.influence.LatticeInfluence`), its lattice reused for
        the same deflections."""
        deflections = dict(condition.deflections)
        lattice = (like.lattice if like is not None and dict(like.deflections) == deflections
                   else vortex_lattice(aircraft, options.n_chord, options.n_span, deflections))
        check_system_size(lattice.n_panels, f"panels of the mesh (n_chord {options.n_chord}, "
                                            f"n_span {options.n_span})")
        profile = profile_drag(aircraft, condition, None, options.viscous,
                               lattice.corners[..., 2].mean())
        solver = VortexLatticeSolver(aircraft, lattice, condition.M, options, profile, like)
        solver.deflections = deflections
        return solver

    def harmonic_responses(self, aircraft: Aircraft, motions, condition: FlightCondition,
                           options: VortexLatticeOptions, solver=None) -> list[dict]:
        """The frequency-domain solve of :mod:`.unsteady` (its default wake and spacing; its
        ring lattice is its own, so a steady ``solver`` is not used)."""
        from .unsteady import harmonic_responses
        return harmonic_responses(aircraft, motions, condition, options=options)


FIDELITY = VortexLattice()
