"""Running study cases: finished cases come from the store; the others run in a local process
pool (``workers``) or on a Dask distributed cluster (``scheduler`` address), each stored the
moment it finishes, with a progress bar (counts, elapsed and remaining time). Every case is a
deterministic computation, so the results do not depend on which executor ran it."""

from __future__ import annotations

import multiprocessing
import os
import re
import signal
import threading
import time
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor, as_completed

from rich.progress import (BarColumn, MofNCompleteColumn, Progress, TextColumn,
                           TimeElapsedColumn, TimeRemainingColumn)

from ..errors import InputError
from .cases import Case, CaseId, run_case
from .store import ResultsStore

SCHEDULER = re.compile(r"^(tcp|tls|ws|wss|ucx|inproc)://[^\s/:]+(:\d{1,5})?$")


def check_executor(workers, scheduler) -> None:
    """Refuse a worker count outside 1 .. the machine's cores, or a scheduler that is not a
    Dask address (tcp://host:port), before anything starts."""
    cores = os.cpu_count() or 1
    if isinstance(workers, bool) or not isinstance(workers, int) or not 1 <= workers <= cores:
        raise InputError("workers", workers, f"a whole number from 1 to {cores} (this "
                         "machine's cores)")
    if scheduler is not None and not (isinstance(scheduler, str) and SCHEDULER.match(scheduler)):
        raise InputError("scheduler", scheduler, "a Dask scheduler address such as "
                         "tcp://host:8786")


def run_cases(aircraft_data: dict, cases: list[Case], store: ResultsStore, workers: int = 2,
              scheduler: str | None = None, show_progress: bool = True,
              then: Callable[[CaseId, dict], list[Case]] | None = None
              ) -> dict[CaseId, dict]:
    """Results (plain records) by case id; runs only what the store lacks. ``then(id,
    record)``: the cases a finished (or stored) one's result calls for, run in the same
    pool as soon as it is known (the derivatives at a trim once the trim is done)."""
    check_executor(workers, scheduler)
    results, todo, queue = {}, [], list(cases)
    columns = (TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
               TimeElapsedColumn(), TextColumn("remaining"), TimeRemainingColumn())
    with Progress(*columns, disable=not show_progress, transient=False) as bar:
        task = bar.add_task("cases", total=0)
        total = [0]

        def admit(batch: list[Case]) -> list[Case]:
            """The cases of ``batch`` still to run; the stored ones' results taken (and what
            they call for admitted in turn)."""
            fresh = []
            for case in batch:
                total[0] += 1
                bar.update(task, total=total[0])
                stored = store.get(case.key(aircraft_data))
                if stored is None:
                    fresh.append(case)
                else:
                    results[case.id] = stored
                    bar.advance(task)
                    fresh += admit(then(case.id, stored) if then else [])
            return fresh

        def finish(case, value) -> list[Case]:
            store.put(case.key(aircraft_data), case.label, case.kind, value)
            results[case.id] = value
            bar.advance(task)
            return admit(then(case.id, value) if then else [])

        todo = admit(queue)
        bar.update(task, description=f"cases ({len(results)} from the store)")
        if not todo:
            return results
        if scheduler:
            _run_dask(aircraft_data, todo, scheduler, finish)
        elif workers <= 1:
            while todo:
                case = todo.pop(0)
                todo += finish(case, run_case(aircraft_data, case))
        else:
            # spawn, not fork: numba's thread pool does not survive a fork
            pool = ProcessPoolExecutor(max_workers=workers, initializer=_share_cores,
                                       initargs=(workers,),
                                       mp_context=multiprocessing.get_context("spawn"))
            futures = {pool.submit(run_case, aircraft_data, case): case for case in todo}
            try:
                while futures:
                    done = next(as_completed(futures))
                    case = futures.pop(done)
                    for new in finish(case, done.result()):
                        futures[pool.submit(run_case, aircraft_data, new)] = new
            except BaseException:
                # interrupted (Ctrl-C, SIGTERM) or failed: the running cases are stopped, not
                # waited for; what finished is in the store
                for process in list(getattr(pool, "_processes", {}).values()):
                    process.terminate()
                pool.shutdown(wait=False, cancel_futures=True)
                raise
            pool.shutdown()
    return results


def _share_cores(workers: int) -> None:
    """Worker initializer: split the machine's cores between the workers' numba threads, and
    end the worker when its parent dies (killed, or by the OOM killer), which would otherwise
    leave it computing, its parent gone."""
    import numba
    numba.set_num_threads(max(1, min(numba.config.NUMBA_NUM_THREADS,
                                     (os.cpu_count() or 1) // workers)))
    parent = os.getppid()
    try:   # Linux: the kernel signals the worker when its parent dies
        import ctypes
        signalled = ctypes.CDLL("libc.so.6").prctl(1, signal.SIGKILL) == 0  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        signalled = False
    if os.getppid() != parent:   # died before the signal was asked for
        os._exit(1)
    if not signalled:
        threading.Thread(target=_exit_with, args=(parent,), daemon=True).start()


def _exit_with(parent: int) -> None:
    """Poll the parent once a second and end this process when it is gone (where the kernel
    has no parent-death signal)."""
    while os.getppid() == parent:
        time.sleep(1.0)
    os._exit(1)


def _run_dask(aircraft_data, todo, scheduler, finish):
    from distributed import Client, as_completed as dask_completed
    with Client(scheduler) as client:
        futures = {client.submit(run_case, aircraft_data, case, pure=False): case
                   for case in todo}
        pending = dask_completed(list(futures))
        for future in pending:
            for new in finish(futures.pop(future), future.result()):
                follow = client.submit(run_case, aircraft_data, new, pure=False)
                futures[follow] = new
                pending.add(follow)
