"""AVL's own modelling choices, so that a user comparing with AVL on the same ``.avl`` and
``.mass`` files can get AVL's numbers (``avl_compatible=True``, ``--avl-compatible``) or be told
what differs and by how much.

Where tailless and AVL 3.40 choose differently (by default tailless keeps its own):

- the forces on the parts of the trailing legs on the surface: tailless on
  (``trailing_legs=True``), AVL off (its ``T`` option, off by default in 3.40);
- the speed derivatives: tailless puts the compressibility's (M times the Mach derivatives:
  Cm_u moving the aerodynamic centre) in the linear model, AVL none unless a run file gives
  them;
- the apparent mass and inertia of the air (:mod:`.apparent_mass`): AVL adds them to its
  equations of motion (its inertia about the geometry origin, and gravity acting on them),
  tailless does not;
- the reference flight: tailless's linear model flies level (or climbs at gamma) with the
  trimmed alpha; AVL's keeps the body axis at its elevation angle, so its flight path is level
  only where the elevation equals alpha (a comparison sets it so).

Measured on the ICE 101 reference triangle (24 x 24, its mass at 100 m/s, sea level): the
AVL-compatible modes are within 0.29 % of AVL's own (optvl) and every stability-axis derivative
within 0.1 % (``tests/validation/test_avl_modes.py``).
"""

from __future__ import annotations

from ..conditions import G0, FlightCondition
from ..derivatives.table import StabilityDerivatives
from ..errors import InputError
from ..geometry.aircraft import Aircraft
from .analysis import FlightAnalysis, analyse
from .apparent_mass import avl_apparent_mass

CHOICES = ("trailing-leg forces: tailless on, AVL off",
           "speed (u) derivatives: tailless puts compressibility's in the linear model, AVL "
           "none",
           "apparent mass and inertia of the air: AVL adds them (its inertia about the "
           "geometry origin), tailless does not")


def avl_compatible_analysis(aircraft: Aircraft, derivatives: StabilityDerivatives,
                            condition: FlightCondition, gamma: float = 0.0,
                            category: str = "A", g: float = G0) -> FlightAnalysis:
    """The flight-dynamics analysis (:func:`~.analysis.analyse`) as AVL makes it (module
    docstring): no speed terms, AVL's apparent mass of ``aircraft`` at the condition's
    density. ``derivatives`` must be the vortex lattice's without trailing-leg forces
    (``trailing_legs=False``), moments about the c.g."""
    if derivatives.notes.get("trailing_legs") is not False:
        raise InputError("derivatives", derivatives.fidelity or "?",
                         "vortex-lattice derivatives with trailing_legs=False (AVL's "
                         "default) for an AVL-compatible analysis")
    return analyse(derivatives, aircraft.mass, condition, gamma=gamma, category=category,
                   speed_terms=False, apparent_mass=avl_apparent_mass(aircraft, condition.rho),
                   g=g)
