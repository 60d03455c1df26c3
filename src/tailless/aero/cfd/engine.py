"""Running a case (:mod:`.case`): OpenFOAM's tools one after another in the case's folder,
each with its log (``log.<tool>``), under one time limit, and the checks that say whether it
failed or converged.

A case fails (:class:`~tailless.errors.CaseFailed`, with its folder, the reason and the tail
of the log) where a tool exits with an error or is stopped at the time limit, where checkMesh
does not pass the mesh, where the forces hold a NaN (diverged), or where it ends its
iterations unconverged. Converged: every field's initial residual below the case's residual
control (the solver stops itself), or else the force's magnitude varying less than
FORCE_TOLERANCE over the last FORCE_WINDOW iterations. A finished case writes ``result.json``
(force and moment [N, N m] in geometry axes about the reference point, iterations, cells, how
it converged, seconds), which a later solve of the same case reads instead of running again,
and ``convergence.png`` (:mod:`.convergence`), also where it ran unconverged.
A case of a geometry already meshed takes that case's mesh (the freestream turned, never the
mesh), so that a derivative's or a sweep's neighbours are solved on the same cells, without
meshing again. They start from the uniform freestream: started from the neighbour's solution
(mapFields), the delta at 12 deg took 505 iterations from 10 deg's against 397 from rest.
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

import numpy as np

from ...errors import CaseFailed, InputError
from .case import SOLVER, TOOLS
from .convergence import write_convergence_plot
from .options import EulerOptions

FORCE_WINDOW = 100      # iterations over which a force history must have settled
FORCE_TOLERANCE = 1e-3  # the force magnitude's relative range over that window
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
    t1 = time.monotonic()
    ranks = options.rank_count
    if ranks > 1:
        _tool(folder, ["decomposePar", "-force"], deadline)
        _tool(folder, ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(ranks),
                       SOLVER, "-parallel"], deadline, log=SOLVER)
        _tool(folder, ["reconstructPar", "-latestTime"], deadline)
    else:
        _tool(folder, [SOLVER], deadline)
    force, moment = _history(folder, "force"), _history(folder, "moment")
    log = folder / f"log.{SOLVER}"
    if not (np.isfinite(force).all() and np.isfinite(moment).all()):
        raise CaseFailed(folder, "diverged: the forces hold NaN or infinity", _tail(log))
    write_convergence_plot(folder, force)
    if "solution converged" in log.read_text():
        how = "residuals"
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


def _tool(folder: Path, command: list[str], deadline: float, log: str | None = None) -> None:
    """Run one tool in ``folder`` into ``log.<tool>``; a failure or the deadline raises."""
    path = folder / f"log.{log or command[0]}"
    env = {**os.environ, "WM_PROJECT_DIR": os.environ.get("WM_PROJECT_DIR", ENGINE)}
    left = deadline - time.monotonic()
    if left <= 0:
        raise CaseFailed(folder, f"time limit reached before {command[0]}")
    with open(path, "w") as out:
        try:
            done = subprocess.run(command, cwd=folder, env=env, stdout=out,
                                  stderr=subprocess.STDOUT, timeout=left)
        except subprocess.TimeoutExpired:
            raise CaseFailed(folder, f"time limit: {command[0]} stopped", _tail(path)) from None
    if done.returncode != 0:
        text = path.read_text(errors="replace")
        reason = ("diverged (floating-point exception)" if re.search(
                      r"sigFpe::sigHandler|on signal 8 \(Floating point exception\)", text)
                  or done.returncode in (-8, 136) else
                  f"{command[0]} exited with code {done.returncode}")
        raise CaseFailed(folder, reason, _tail(path))


def _history(folder: Path, name: str) -> np.ndarray:
    """(iterations, 3) the total force or moment of every iteration (the latest run's)."""
    runs = sorted((folder / "postProcessing" / "forces").glob(f"*/{name}.dat"),
                  key=lambda p: float(p.parent.name))
    if not runs:
        raise CaseFailed(folder, f"no {name} history written", _tail(folder / f"log.{SOLVER}"))
    rows = []
    for line in runs[-1].read_text().splitlines():
        if line.startswith("#") or not line.strip():
            continue
        numbers = re.findall(r"[-+0-9.eEnaif]+", line.replace("(", " ").replace(")", " "))
        rows.append([float(v) for v in numbers[1:4]])
    return np.array(rows).reshape(-1, 3)


def _tail(path: Path) -> str:
    """The last TAIL lines of a log ('' if it is missing)."""
    if not path.exists():
        return ""
    return "\n".join(path.read_text(errors="replace").splitlines()[-TAIL:])
