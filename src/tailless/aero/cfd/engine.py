"""Running a case (:mod:`.case`): OpenFOAM's tools one after another in the case's folder,
each with its log (``log.<tool>``), under one time limit, and the checks that say whether it
failed or converged.

A case fails (:class:`~tailless.errors.CaseFailed`, with its folder, the reason and the tail
of the log) where a tool exits with an error or is stopped at the time limit, where checkMesh
does not pass the mesh, where the forces hold a NaN (diverged), or where it ends its
iterations unconverged. Converged (``CaseResult.converged``): ``"residuals"``, every field's
initial residual below the case's residual control (the solver stops itself); ``"settled"``,
stopped by tailless once its forces and moments have settled (:class:`SettledForces`);
``"forces"``, at its last iteration with the force's magnitude varying less than
FORCE_TOLERANCE over the last FORCE_WINDOW iterations. A finished case writes ``result.json``
(force and moment [N, N m] in geometry axes about the reference point, iterations, cells, how
it converged, seconds), which a later solve of the same case reads instead of running again,
and ``convergence.png`` (:mod:`.convergence`), also where it ran unconverged. A case that
took another's mesh (:func:`.case.write_case`) is not meshed again; where it rotates, topoSet
marks its cells as the rotating frame's zone first.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import meshio
import numpy as np

from ...atomic import write_atomic
from ...errors import CaseFailed, InputError
from .case import SOLVER, TOOLS
from .convergence import write_convergence_plot
from .options import EulerOptions

FORCE_WINDOW = 100      # iterations over which a force history must have settled
FORCE_TOLERANCE = 1e-3  # the force magnitude's relative range over that window
SETTLE_WINDOW = 50      # iterations over which a running case's forces must have settled
SETTLE_TOLERANCE = 3e-5  # to stop it early (SettledForces)
POLL = 1.0              # [s] how often a running solver's forces are looked at
TAIL = 20               # lines of a log a failure repeats
ENGINE = "/usr/share/openfoam"   # Debian's OpenFOAM (WM_PROJECT_DIR, where none is set)


@dataclass(frozen=True)
class CaseResult:
    """A finished case: ``force`` and ``moment`` (3,) [N, N m], geometry axes, about the
    reference point; ``iterations``, ``cells``, ``converged`` (``"residuals"`` or
    ``"forces"``), ``mesh_seconds``, ``solve_seconds``."""

    force: tuple
    moment: tuple
    iterations: int
    cells: int
    converged: str
    mesh_seconds: float
    solve_seconds: float
    layers: float = 0.0     # the prism layers snappyHexMesh laid on the body, on average


def engine_missing() -> str | None:
    """Why the engine cannot run here (None where its tools are on the PATH)."""
    missing = [tool for tool in TOOLS if shutil.which(tool) is None]
    if missing:
        return (f"OpenFOAM's {', '.join(missing)} not found on the PATH (Debian: apt-get "
                "install openfoam)")
    return None


def run_case(folder: Path, options: EulerOptions, mesh_from: Path | None = None
             ) -> CaseResult:
    """Mesh and run the case written in ``folder``; its :class:`CaseResult` (read from
    ``result.json`` where it finished before). ``mesh_from``: a finished case whose mesh the
    case took (:func:`.case.write_case`), so that it is not meshed again."""
    done = folder / "result.json"
    if done.exists():
        return CaseResult(**json.loads(done.read_text()))
    why = engine_missing()
    if why:
        raise InputError("fidelity", "euler", why)
    deadline = time.monotonic() + options.time_limit
    t0 = time.monotonic()
    if mesh_from is None:
        for tool in (["blockMesh"], ["surfaceFeatureExtract"], ["snappyHexMesh", "-overwrite"],
                     ["checkMesh"]):
            _tool(folder, tool, deadline)
        check = (folder / "log.checkMesh").read_text()
        if "Mesh OK." not in check:
            raise CaseFailed(folder, "checkMesh failed the mesh",
                             _tail(folder / "log.checkMesh"))
        cells = int(re.search(r"cells:\s+(\d+)", check).group(1))
        laid = re.findall(r"^body\s+\d+\s+([0-9.]+)\s+[0-9.eE+-]+\s+[0-9.]+\s*$",
                          (folder / "log.snappyHexMesh").read_text(), re.M)
        layers = float(laid[-1]) if laid else 0.0
    else:
        earlier = json.loads((mesh_from / "result.json").read_text())
        cells, layers = earlier["cells"], earlier.get("layers", 0.0)
    if (folder / "constant" / "MRFProperties").exists():
        _tool(folder, ["topoSet"], deadline)
    t1 = time.monotonic()
    ranks = options.rank_count
    settled = SettledForces(folder)
    if ranks > 1:
        _tool(folder, ["decomposePar", "-force"], deadline)
        _tool(folder, ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(ranks),
                       SOLVER, "-parallel"], deadline, log=SOLVER, watch=settled)
        _tool(folder, ["reconstructPar", "-latestTime"], deadline)
    else:
        _tool(folder, [SOLVER], deadline, watch=settled)
    settled.restore()
    force, moment = _history(folder, "force"), _history(folder, "moment")
    log = folder / f"log.{SOLVER}"
    if not (np.isfinite(force).all() and np.isfinite(moment).all()):
        raise CaseFailed(folder, "diverged: the forces hold NaN or infinity", _tail(log))
    write_convergence_plot(folder, force)
    if "solution converged" in log.read_text():
        how = "residuals"
    elif settled.stopped:
        how = "settled"
    else:
        magnitude = np.linalg.norm(force[-FORCE_WINDOW:], axis=1)
        spread = float(np.ptp(magnitude) / max(np.abs(magnitude).max(), 1e-300))
        if len(force) < options.iterations or spread > FORCE_TOLERANCE:
            raise CaseFailed(folder, f"not converged in {len(force)} iterations: the force "
                             f"varies {spread:.1e} over the last {FORCE_WINDOW} (tolerance "
                             f"{FORCE_TOLERANCE:g})", _tail(log))
        how = "forces"
    result = CaseResult(tuple(map(float, force[-1])), tuple(map(float, moment[-1])),
                        len(force), cells, how, t1 - t0, time.monotonic() - t1, layers)
    done.write_text(json.dumps(asdict(result), indent=1))
    return result


class SettledForces:
    """Stops a running case (``stopAt writeNow`` in its controlDict, which the solver reads
    again each iteration) once its forces have settled: over the last SETTLE_WINDOW
    iterations every component of the force varies less than SETTLE_TOLERANCE of the force's
    magnitude, and every component of the moment less than that of the force's magnitude times
    the body's length. Measured on the A = 1 delta at 16 deg (coarse mesh, started from the
    15-deg solution): stopped at iteration 283 with the force within 2.7e-5 of where the
    residuals' control (1e-5) ends it, at iteration 464."""

    def __init__(self, folder: Path):
        self.folder, self.stopped = folder, False
        nodes = meshio.read(folder / "constant" / "triSurface" / "body.stl").points
        self.length = float(np.max(np.ptp(nodes, axis=0)))

    def __call__(self) -> bool:
        """Whether it asked the solver to stop (now or before)."""
        if self.stopped:
            return True
        try:
            force, moment = _history(self.folder, "force"), _history(self.folder, "moment")
        except CaseFailed:
            return False
        count = min(len(force), len(moment))
        if count < SETTLE_WINDOW or not np.isfinite(force[-SETTLE_WINDOW:count]).all():
            return False
        scale = np.linalg.norm(force[count - 1])
        ranges = np.concatenate([np.ptp(force[count - SETTLE_WINDOW:count], axis=0),
                                 np.ptp(moment[count - SETTLE_WINDOW:count], axis=0)
                                 / self.length])
        if scale == 0.0 or ranges.max() > SETTLE_TOLERANCE * scale:
            return False
        self._stop_at("writeNow")
        self.stopped = True
        return True

    def restore(self) -> None:
        """Put the case's own end back (``stopAt endTime``), so that a rerun runs."""
        if self.stopped:
            self._stop_at("endTime")

    def _stop_at(self, when: str) -> None:
        """Through a temporary file and a rename: the solver, rereading the file while it
        is written in place, found it empty now and then and stopped with a FATAL IO ERROR
        (seen once in three CI runs, in the 13-case derivative set)."""
        control = self.folder / "system" / "controlDict"
        write_atomic(control, re.sub(r"stopAt\s+\w+;", f"stopAt {when};", control.read_text()))


def _tool(folder: Path, command: list[str], deadline: float, log: str | None = None,
          watch: SettledForces | None = None) -> None:
    """Run one tool in ``folder`` into ``log.<tool>``; a failure or the deadline raises.
    ``watch``: called every POLL seconds while it runs (to stop it early)."""
    path = folder / f"log.{log or command[0]}"
    env = {**os.environ, "WM_PROJECT_DIR": os.environ.get("WM_PROJECT_DIR", ENGINE)}
    if deadline - time.monotonic() <= 0:
        raise CaseFailed(folder, f"time limit reached before {command[0]}")
    with open(path, "w") as out:
        process = subprocess.Popen(command, cwd=folder, env=env, stdout=out,
                                   stderr=subprocess.STDOUT)
        try:
            while process.poll() is None:
                left = deadline - time.monotonic()
                if left <= 0:
                    raise subprocess.TimeoutExpired(command, 0)
                try:
                    process.wait(timeout=min(POLL, left))
                except subprocess.TimeoutExpired:
                    if watch is not None:
                        watch()
        except subprocess.TimeoutExpired:
            raise CaseFailed(folder, f"time limit: {command[0]} stopped", _tail(path)) from None
        finally:
            if process.poll() is None:
                process.kill()
                process.wait()
    if process.returncode != 0:
        text = path.read_text(errors="replace")
        reason = ("diverged (floating-point exception)" if re.search(
                      r"sigFpe::sigHandler|on signal 8 \(Floating point exception\)", text)
                  or process.returncode in (-8, 136) else
                  f"{command[0]} exited with code {process.returncode}")
        raise CaseFailed(folder, reason, _tail(path))


def _history(folder: Path, name: str) -> np.ndarray:
    """(iterations, 3) the total force or moment of every iteration (the latest run's); a
    last line the solver is still writing (no newline yet, or short of its numbers) is left
    out (read mid-write, it failed one CI run of the sweep in test_cfd.py)."""
    runs = sorted((folder / "postProcessing" / "forces").glob(f"*/{name}.dat"),
                  key=lambda p: float(p.parent.name))
    if not runs:
        raise CaseFailed(folder, f"no {name} history written", _tail(folder / f"log.{SOLVER}"))
    text = runs[-1].read_text()
    lines = text.splitlines()[:None if text.endswith("\n") else -1]
    rows = []
    for line in lines:
        if line.startswith("#") or not line.strip():
            continue
        numbers = re.findall(r"[-+0-9.eEnaif]+", line.replace("(", " ").replace(")", " "))
        if len(numbers) >= 4:
            rows.append([float(v) for v in numbers[1:4]])
    return np.array(rows, dtype=float).reshape(-1, 3)


def _tail(path: Path) -> str:
    """The last TAIL lines of a log ('' if it is missing)."""
    if not path.exists():
        return ""
    return "\n".join(path.read_text(errors="replace").splitlines()[-TAIL:])
