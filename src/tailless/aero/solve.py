"""One entry point for every fidelity: ``tl.solve(aircraft, condition, fidelity=...)``.

The fidelity's options come as an options object (``options=tl.PanelOptions(...)``) or as
keywords (``panels=5000, wake="x"``), or both (keywords change the object); each fidelity
lists its own (:func:`~tailless.aero.registry.fidelities`). Several conditions at once are
grouped by what their solvers share (:meth:`~tailless.aero.base.Fidelity.shares_solver`:
deflections and Mach number, and for the panel method's freestream wake the flow angles
too); each group is solved by one assembled solver, on one factorization where the fidelity
has one.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

from ..conditions import FlightCondition
from ..errors import InputError
from ..geometry.aircraft import Aircraft
from .base import Fidelity, SolverOptions
from .registry import get_fidelity, in_fidelity_threads
from .result import AeroResult

Progress = Callable[[int, int, str], None]   # progress(done, total, step)


@in_fidelity_threads
def solve(aircraft: Aircraft, condition: FlightCondition | Sequence[FlightCondition],
          fidelity: str | Fidelity = "vlm", options: SolverOptions | None = None, *,
          progress: Progress | None = None, **settings) -> AeroResult | list[AeroResult]:
    """Solve one condition (returns an AeroResult) or a sequence (returns a list), at
    ``fidelity`` with its ``options`` changed by ``settings`` (module docstring).
    ``progress(done, total, step)`` is called before each group of conditions that shares a
    solver, and once at the end."""
    single = isinstance(condition, FlightCondition)
    conditions = [condition] if single else list(condition)
    if not conditions or not all(isinstance(c, FlightCondition) for c in conditions):
        raise InputError("condition", type(condition).__name__,
                         "a FlightCondition or a sequence of them")
    fid = get_fidelity(fidelity)
    prepared = fid.setup(aircraft, options, **settings)
    groups: dict = {}
    for k, c in enumerate(conditions):
        groups.setdefault(fid.shares_solver(c, prepared), []).append(k)
    results: list[AeroResult | None] = [None] * len(conditions)
    for done, members in enumerate(groups.values()):
        if progress:
            progress(done, len(groups), f"{len(members)} condition(s) from condition "
                                        f"{members[0] + 1}")
        solver = fid.build_solver(aircraft, conditions[members[0]], prepared)
        for k, res in zip(members, solver.solve([conditions[k] for k in members])):
            results[k] = res
    if progress:
        progress(len(groups), len(groups), "done")
    return results[0] if single else results
