"""tailless: stability and control of tailless aircraft at variable fidelity.

The public API (README.md, Use)::

    import tailless as tl
    ac = tl.ice101()                      # or tl.load_aircraft("my.yaml" | "my.avl")
    mesh = tl.panel_mesh(ac, deflections={"amt_right": tl.deg(30)})
    lattice = tl.vortex_lattice(ac)
    fc = tl.FlightCondition(mach=0.3, alpha=tl.deg(3.76), density=1.10557, temperature=287.371)
    res = tl.solve(ac, fc, fidelity="panel", panels=5000)   # res.CN, res.surface["cp"]
    der = tl.derivatives(ac, fc, fidelity="vlm")            # der["Cm_alpha"], der.table()
    lin = tl.linearize(der, ac.mass, fc)                    # lin.longitudinal.A, lin.lateral.B
    print(lin.modes())
"""

from .aero.base import Capabilities, Fidelity, Solver, SolverOptions
from .aero.coefficients import Coefficients
from .aero.diagnostics import Diagnostics, SolverWarning
from .aero.motion import Motion, Oscillation, SteadyFlight
from .aero.panel.options import PanelOptions
from .aero.registry import fidelities, get_fidelity, register_fidelity
from .aero.result import AeroResult
from .aero.solve import solve
from .aero.vlm.options import VortexLatticeOptions
from .aero.history import UnsteadyHistory
from .aero.panel.unsteady import time_march as panel_time_march
from .aero.vlm.unsteady import harmonic_response, harmonic_responses, time_march
from .conditions import FlightCondition, isa
from .derivatives.compute import derivatives, step_study
from .derivatives.database import AeroDatabase, OutsideDatabase, database
from .derivatives.harmonics import first_harmonic
from .derivatives.table import StabilityDerivatives
from .dynamics.analysis import FlightAnalysis, analyse
from .dynamics.handling import handling_qualities
from .dynamics.linear import LinearModel, linearize
from .dynamics.modes import Mode, ModeSet, modes
from .dynamics.static import static_stability
from .dynamics.trim import sideslip_trim, trim
from .flight_control.allocation import (Allocation, AttainableMoments, Effectors, allocate,
                                        attainable_moments, effectors)
from .flight_control.augmentation import SasDesign, design_sas, root_locus
from .flight_control.responses import Response, linear_response
from .flight_control.jsbsim_export import export_jsbsim
from .flight_control.simulation import SimulationError, nonlinear_response
from .errors import CaseFailed, FileFormatError, InputError, MeshError, SchemaError, TaillessError
from .frames import body_to_geometry, geometry_to_body, vector_geometry_to_body
from .geometry.aircraft import (Aircraft, ControlSurface, LiftingSurface, MassProperties,
                                Reference, Section)
from .geometry.airfoils import Airfoil
from .geometry.ice101 import ice101
from .geometry.mesh import EdgeSet, Lattice, LatticeSurface, SurfaceMesh
from .geometry.meshing import panel_mesh, vortex_lattice
from .geometry.primitives import ellipsoid, sphere
from .geometry.reconstruct import ConstrainedPolynomial, fit_constrained_polynomial
from .io.airfoil_file import load_airfoil
from .io.files import load_aircraft, save_aircraft
from .units import deg, to_deg
from .version import __version__

__all__ = [
    "AeroResult", "Capabilities", "Coefficients", "Diagnostics", "Fidelity", "FlightCondition",
    "PanelOptions", "Solver", "SolverOptions", "SolverWarning", "VortexLatticeOptions",
    "fidelities", "get_fidelity", "isa", "register_fidelity", "solve",
    "FlightAnalysis", "LinearModel", "Mode", "ModeSet", "StabilityDerivatives", "analyse",
    "derivatives", "AeroDatabase", "OutsideDatabase", "database",
    "handling_qualities", "linearize", "modes", "sideslip_trim", "static_stability",
    "step_study", "trim",
    "Allocation", "AttainableMoments", "Effectors", "allocate", "attainable_moments",
    "effectors", "SasDesign", "design_sas", "Response", "linear_response", "root_locus",
    "SimulationError", "nonlinear_response", "export_jsbsim",
    "Motion", "Oscillation", "SteadyFlight", "UnsteadyHistory", "first_harmonic",
    "harmonic_response", "harmonic_responses", "time_march", "panel_time_march",
    "Aircraft", "Airfoil", "ConstrainedPolynomial", "ControlSurface", "EdgeSet",
    "CaseFailed", "FileFormatError", "InputError", "Lattice", "LatticeSurface", "LiftingSurface",
    "MassProperties", "MeshError", "Reference", "SchemaError", "Section", "SurfaceMesh",
    "TaillessError", "body_to_geometry", "deg", "ellipsoid", "fit_constrained_polynomial",
    "geometry_to_body", "ice101", "load_aircraft", "load_airfoil", "panel_mesh",
    "save_aircraft", "sphere", "to_deg", "vector_geometry_to_body", "vortex_lattice",
    "__version__",
]
