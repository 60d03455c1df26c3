"""The solver interface: what every fidelity provides and what callers may rely on.

A fidelity (the vortex lattice, the panel method, later Euler and RANS) is one
:class:`Fidelity` object, registered once (:mod:`.registry`): its name, its options type (a
frozen :class:`SolverOptions` dataclass, each default written once with its unit), its
:class:`Capabilities`, and :meth:`Fidelity.build_solver`, which assembles a :class:`Solver` for
one geometry (the aircraft with a condition's control deflections) at one Mach number.
:func:`~tailless.aero.solve.solve`, :func:`~tailless.derivatives.compute.derivatives`,
:func:`~tailless.dynamics.trim.trim` and the study reach every fidelity through this interface
alone, and choose what they do from its capabilities (exact sensitivities or finite
differences, one batch or one solve per condition).
"""

from __future__ import annotations

import contextlib
import dataclasses
from abc import ABC, abstractmethod
from collections.abc import Mapping, Sequence
from types import MappingProxyType
from typing import TYPE_CHECKING, Any, ClassVar

from ..conditions import FlightCondition
from ..errors import InputError
from ..geometry.aircraft import Aircraft

if TYPE_CHECKING:   # annotations only: the result type imports nothing from here
    from .result import AeroResult

FLOW_VARIABLES = ("alpha", "beta", "p", "q", "r")   # of sensitivities: angles [rad], rates
                                                    # nondimensional (p^, q^, r^)


@dataclasses.dataclass(frozen=True)
class Capabilities:
    """What a fidelity's solvers can do.

    batch: many conditions cost about one solve (one factorization serves every right-hand
    side). exact_sensitivities: :meth:`Solver.flow_sensitivities` gives the exact derivatives
    of the coefficients with respect to alpha, beta and the rates. shared_factorization:
    :meth:`Fidelity.build_solver` with ``like`` builds the solver of a nearby configuration
    (the same geometry at another Mach number, or a small deflection) on ``like``'s
    factorization, so Mach and control derivatives and trim iterations need no factorization
    of their own. unsteady: time-accurate
    solutions of a prescribed motion. external: an external engine that runs in a working
    folder, takes minutes and may fail to converge (its results say so in their diagnostics).
    """

    batch: bool
    exact_sensitivities: bool
    shared_factorization: bool = False
    unsteady: bool = False
    external: bool = False

    def words(self) -> list[str]:
        """The capabilities as short phrases, for listings."""
        phrases = {"batch": "many conditions on one factorization",
                   "exact_sensitivities": "exact flow sensitivities",
                   "shared_factorization": "nearby geometries on one factorization",
                   "unsteady": "unsteady", "external": "external engine"}
        return [text for name, text in phrases.items() if getattr(self, name)]


def option(default: Any, help: str, **cli: Any) -> Any:
    """A field of a :class:`SolverOptions` dataclass with its default and its ``help`` (what it
    is, with its unit); ``cli`` may name the command-line flag (``flag="dcd0"``), the type it
    reads there (``type=float``) and its help there (``flag_help``) where they differ from the
    field's, and the allowed values (``choices``)."""
    return dataclasses.field(default=default, metadata={"help": help, **cli})


@dataclasses.dataclass(frozen=True)
class SolverOptions:
    """Base of every fidelity's options: a frozen dataclass whose fields are made with
    :func:`option`; subclasses check their values in ``__post_init__`` and raise
    :class:`~tailless.errors.InputError` naming the field. ``resolution`` names the fields
    that set the mesh size."""

    resolution: ClassVar[tuple[str, ...]] = ()

    def replace(self, **changes) -> "SolverOptions":
        """A copy with fields changed (checked again)."""
        return dataclasses.replace(self, **changes)

    @classmethod
    def fields(cls) -> tuple[dataclasses.Field, ...]:
        return dataclasses.fields(cls)


class Solver(ABC):
    """One assembled problem: an aircraft with one set of control deflections at one Mach
    number. It solves any conditions with those deflections and that Mach number; flow angles
    and rates may differ from the condition it was built for (what depends on them, such as a
    prescribed wake's direction, stays as built)."""

    fidelity: ClassVar[str]
    deflections: Mapping[str, float] = MappingProxyType({})   # [rad] its geometry carries
                                                              # (set by build_solver)
    near_is_exact: ClassVar[bool] = False   # whether one built ``like`` another solves as
                                            # one built on its own would

    @property
    def mirror_symmetric(self) -> bool:
        """Whether its geometry (and what it lays, a wake) is its own mirror image in y = 0,
        so that a flow symmetric about that plane gets a symmetric answer, mirrored controls
        mirrored ones (by default: not known)."""
        return False

    @property
    @abstractmethod
    def n_panels(self) -> int:
        """The number of unknowns' elements (panels, vortices, cells)."""

    @abstractmethod
    def solve(self, conditions: Sequence[FlightCondition]) -> list["AeroResult"]:
        """One result per condition, in order."""

    def solve_one(self, condition: FlightCondition) -> "AeroResult":
        """The result of one condition."""
        return self.solve([condition])[0]

    def flow_sensitivities(self, condition: FlightCondition) -> dict[str, dict[str, float]]:
        """d(CX, CY, CZ, Cl, Cm, Cn, CDi)/dx for x in alpha, beta [rad] and the nondimensional
        rates p^, q^, r^, exact; only where the fidelity's capabilities say so."""
        raise InputError("method", "linear", f"'fd': fidelity '{self.fidelity}' has no exact "
                         "sensitivities")


class Fidelity(ABC):
    """A registered fidelity (module docstring). Subclasses set the class attributes and
    implement :meth:`build_solver`; :meth:`prepare` and :meth:`shares_solver` have defaults."""

    name: ClassVar[str]                       # e.g. "vlm"
    title: ClassVar[str]                      # e.g. "vortex-lattice method"
    level: ClassVar[int]                      # rank from the cheapest (1) up
    elements: ClassVar[str]                   # what its mesh is counted in: "vortices", ...
    Options: ClassVar[type[SolverOptions]]
    capabilities: ClassVar[Capabilities]
    study_resolution: ClassVar[dict[str, dict]]   # the options of the paper's study's mesh,
                                                  # "default" and "quick" (a coarse one)
    fd_steps: ClassVar[dict | None] = None        # its finite-difference derivatives' steps
                                                  # where they are not STEPS (compute.py)
    trim_tolerance: ClassVar[float] = 1e-7        # the CL and Cm errors a trim converges to
    blas_threads: ClassVar[int | None] = None     # BLAS threads while it computes (None: as
                                                  # the process has them; :meth:`threads`)

    def threads(self):
        """A context in which BLAS runs on :attr:`blas_threads` threads (threadpoolctl), for
        a fidelity whose many short BLAS calls sit between the compiled kernels: BLAS's
        threads, waiting on after each call, take the cores from the kernels' threads."""
        if self.blas_threads is None:
            return contextlib.nullcontext()
        from threadpoolctl import threadpool_limits
        return threadpool_limits(limits=self.blas_threads, user_api="blas")

    def options(self, options: SolverOptions | None = None, **settings) -> SolverOptions:
        """This fidelity's options: ``options`` (default: all defaults) with ``settings``
        changed; a setting it does not have is refused, naming the ones it has."""
        if options is not None and not isinstance(options, self.Options):
            raise InputError("options", type(options).__name__,
                             f"{self.Options.__name__} for fidelity '{self.name}'")
        names = [f.name for f in self.Options.fields()]
        for key, value in settings.items():
            if key not in names:
                raise InputError(key, value, f"an option of fidelity '{self.name}' (its "
                                 f"options: {', '.join(names)})")
        base = options if options is not None else self.Options()
        return base.replace(**settings) if settings else base

    def setup(self, aircraft: Aircraft, options: SolverOptions | None = None, **settings
              ) -> SolverOptions:
        """The prepared options for a solve of ``aircraft`` (:meth:`options`, then
        :meth:`prepare`); refuses anything but an Aircraft."""
        if not isinstance(aircraft, Aircraft):
            raise InputError("aircraft", type(aircraft).__name__,
                             "an Aircraft (tl.ice101(), tl.load_aircraft(...))")
        return self.prepare(aircraft, self.options(options, **settings))

    def prepare(self, aircraft: Aircraft, options: SolverOptions) -> SolverOptions:
        """The options with what depends on the aircraft settled (mesh counts for a panel
        budget, a default wake direction), checked against it; called once per solve,
        derivative set or trim."""
        return options

    def shares_solver(self, condition: FlightCondition, options: SolverOptions) -> tuple:
        """A key: conditions with equal keys are solved by one solver (by default those with
        the same deflections and Mach number)."""
        return tuple(sorted(condition.deflections.items())), round(condition.M, 12)

    @abstractmethod
    def build_solver(self, aircraft: Aircraft, condition: FlightCondition,
                     options: SolverOptions, like: Solver | None = None) -> Solver:
        """The solver for ``condition``'s deflections and Mach number with prepared
        ``options``, its ``deflections`` set. ``like``: a solver of this fidelity built for a
        nearby configuration (the same deflections at another Mach number, or other
        deflections at the same one), whose mesh and factorization the new one may reuse
        (``capabilities.shared_factorization``; otherwise ignored)."""

    def harmonic_responses(self, aircraft: Aircraft, motions, condition: FlightCondition,
                           options: SolverOptions, solver: Solver | None = None) -> list[dict]:
        """The first harmonics {coefficient: complex amplitude} of the coefficients in each
        small harmonic motion of ``motions`` (:class:`~tailless.aero.motion.Oscillation` s of
        one frequency) about ``condition``, with prepared ``options``
        (``capabilities.unsteady``; refused otherwise); ``solver``: this fidelity's steady
        solver already built for ``condition``, which it may reuse."""
        raise InputError("fidelity", self.name, "a fidelity with unsteady solutions "
                         "(capabilities.unsteady: vlm, panel)")

    def __str__(self) -> str:
        return f"{self.name}: {self.title} ({', '.join(self.capabilities.words())})"

    def __repr__(self) -> str:
        return f"<fidelity {self.name!r}: {self.title}>"
