"""The panel method as a registered fidelity, and its default wake."""

from __future__ import annotations

from ...conditions import FlightCondition
from ...geometry.aircraft import Aircraft
from ...geometry.meshing import panel_mesh
from ..base import Capabilities, Fidelity
from ..motion import freestream_geometry
from ..potential.options import DENSE_COPIES, check_system_size, mesh_counts
from ..potential.viscous import lateral_centroid_height, profile_drag
from .options import PanelOptions
from .steady import PanelSolver
from .wake import surface_in_wake


class PanelMethod(Fidelity):
    """The 3-D source-doublet panel method of the paper's low-fidelity level (:mod:`.steady`).

    Wake: ``"freestream"`` (the default, but over AVL's z image plane and where a surface
    stands behind another's trailing edge, a tail or fin behind a wing, where ``"x"`` is)
    lays the prescribed wake along the condition's freestream, as the steady limit of a shed
    wake; ``"x"`` along the geometry x axis (the linear-theory and AVL choice), so that one
    factorization serves every alpha and beta. A prescribed wake cannot bend round a surface
    in its way, and one through a closed surface voids the solution: a glider's tail 0.05 m
    above its wing's plane, 0.75 m behind it, gives CL 2.06 at 4 deg with the wake along the
    freestream, 0.7085 along x (the lattice: 0.6898). On the ICE 101 (3,080 panels) the
    x-axis wake gives CN -0.15 % at 4 deg, -1.4 % at 12, -3.9 % at 20 and -7.7 % at 28 deg
    against the freestream wake, and turns Cm from -0.0026 to +0.0053 at 20 deg.
    """

    name = "panel"
    title = "source-doublet panel method"
    level = 2
    elements = "panels"
    Options = PanelOptions
    capabilities = Capabilities(batch=True, exact_sensitivities=True,
                                shared_factorization=True, unsteady=True)
    study_resolution = {"default": {"panels": 3000}, "quick": {"panels": 800}}

    def prepare(self, aircraft: Aircraft, options: PanelOptions) -> PanelOptions:
        n_chord, n_span = mesh_counts(aircraft, options, per_strip=2)
        return options.replace(n_chord=n_chord, n_span=n_span, panels=None,
                               wake=default_wake(aircraft, options.wake))

    def shares_solver(self, condition: FlightCondition, options: PanelOptions) -> tuple:
        """Deflections and Mach number; with the wake along the freestream, the flow angles
        too (the wake is laid along each condition's own)."""
        key = super().shares_solver(condition, options)
        if options.wake == "freestream":
            key += (round(condition.alpha, 12), round(condition.beta, 12))
        return key

    def build_solver(self, aircraft: Aircraft, condition: FlightCondition,
                     options: PanelOptions, like: PanelSolver | None = None) -> PanelSolver:
        """The solver for ``condition``'s deflections and Mach number, its wake laid along
        ``condition``'s freestream where the options say so; ``like``: a nearby
        configuration's solver (:class:`~.body.PanelBody`), its mesh reused for the same
        deflections."""
        deflections = dict(condition.deflections)
        mesh = (like.mesh if like is not None and dict(like.deflections) == deflections else
                panel_mesh(aircraft, options.n_chord, options.n_span, deflections,
                           check=like is None))
        check_system_size(mesh.n_panels, f"panels of the mesh (n_chord {options.n_chord}, "
                                         f"n_span {options.n_span})",
                          DENSE_COPIES + (2 if aircraft.z_symmetry else 0))
        profile = profile_drag(aircraft, condition, mesh, options.viscous,
                               lateral_centroid_height(mesh))
        direction = (freestream_geometry(condition) / condition.V
                     if default_wake(aircraft, options.wake) == "freestream" else (1.0, 0.0, 0.0))
        solver = PanelSolver(aircraft, mesh, condition.M, options, profile, direction, like)
        solver.deflections = deflections
        return solver


    def harmonic_responses(self, aircraft: Aircraft, motions, condition: FlightCondition,
                           options: PanelOptions, solver: PanelSolver | None = None
                           ) -> list[dict]:
        """The frequency-domain solve of :mod:`.harmonic` on the condition's steady solver
        (``solver``, or one built)."""
        from .harmonic import harmonic_responses
        if solver is None:
            solver = self.build_solver(aircraft, condition, options)
        return harmonic_responses(aircraft, motions, condition, solver)


def default_wake(aircraft: Aircraft, wake: str | None) -> str:
    """The panel method's wake direction: as given; by default along the freestream, but along
    x over a z image plane and where a surface stands behind another's trailing edge within
    30 deg of it (:func:`~.wake.surface_in_wake`): along the freestream the wake would pass
    through them."""
    if wake is None:
        return "x" if aircraft.z_symmetry or surface_in_wake(aircraft) else "freestream"
    return wake


FIDELITY = PanelMethod()
