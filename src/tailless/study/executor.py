"""Running study cases: finished cases come from the store; the others run in a local process
pool (``workers``) or on a Dask distributed cluster (``scheduler`` address), each stored the
moment it finishes, with a progress bar (counts, elapsed and remaining time). Every case is a
deterministic computation, so the results do not depend on which executor ran it."""

from __future__ import annotations

import multiprocessing
import os
from concurrent.futures import ProcessPoolExecutor, as_completed

from rich.progress import (BarColumn, MofNCompleteColumn, Progress, TextColumn,
                           TimeElapsedColumn, TimeRemainingColumn)

from .cases import Case, CaseId, run_case
from .store import ResultsStore


def run_cases(aircraft_data: dict, cases: list[Case], store: ResultsStore, workers: int = 2,
              scheduler: str | None = None, show_progress: bool = True) -> dict[CaseId, dict]:
    """Results (plain records) by case id; runs only what the store lacks."""
    keys = {case.id: case.key(aircraft_data) for case in cases}
    results, todo = {}, []
    for case in cases:
        stored = store.get(keys[case.id])
        if stored is None:
            todo.append(case)
        else:
            results[case.id] = stored
    columns = (TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
               TimeElapsedColumn(), TextColumn("remaining"), TimeRemainingColumn())
    with Progress(*columns, disable=not show_progress, transient=False) as bar:
        task = bar.add_task(f"cases ({len(results)} from the store)", total=len(cases),
                            completed=len(results))

        def finish(case, value):
            store.put(keys[case.id], case.label, case.kind, value)
            results[case.id] = value
            bar.advance(task)

        if not todo:
            return results
        if scheduler:
            _run_dask(aircraft_data, todo, scheduler, finish)
        elif workers <= 1:
            for case in todo:
                finish(case, run_case(aircraft_data, case))
        else:
            # spawn, not fork: numba's thread pool does not survive a fork
            with ProcessPoolExecutor(max_workers=workers, initializer=_share_cores,
                                     initargs=(workers,),
                                     mp_context=multiprocessing.get_context("spawn")) as pool:
                futures = {pool.submit(run_case, aircraft_data, case): case for case in todo}
                try:
                    for future in as_completed(futures):
                        finish(futures[future], future.result())
                except BaseException:
                    for future in futures:
                        future.cancel()
                    raise
    return results


def _share_cores(workers: int) -> None:
    """Worker initializer: split the machine's cores between the workers' numba threads."""
    import numba
    numba.set_num_threads(max(1, min(numba.config.NUMBA_NUM_THREADS,
                                     (os.cpu_count() or 1) // workers)))


def _run_dask(aircraft_data, todo, scheduler, finish):
    from distributed import Client, as_completed as dask_completed
    with Client(scheduler) as client:
        futures = {client.submit(run_case, aircraft_data, case, pure=False): case
                   for case in todo}
        for future in dask_completed(list(futures)):
            finish(futures[future], future.result())
