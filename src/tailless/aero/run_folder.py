"""The folder of a long unsteady run: its state, kept so that a killed run resumes, and its
snapshots for ParaView.

``state.npz`` holds the run's arrays after its last stored step, written whole or not at all
(:func:`~tailless.atomic.write_atomic`), with the run's ``key`` (what determines its answer:
aircraft, condition, time step, wake, solver options) and one digest per step of what the motion
gave at the body's points: a run resumes only from a state made by the same key and the same
motion up to that step, so another run's folder is refused, never continued. The snapshots are
VTK PolyData files ``snapshot_NNNNNN.vtp`` listed, with their times, in ``run.pvd`` (ParaView's
time series).
"""

from __future__ import annotations

import hashlib
import io
import json
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np

from ..atomic import write_atomic
from ..errors import InputError
from ..geometry.mesh import SurfaceMesh
from ..io.mesh_files import write_mesh

STATE = "state.npz"
SERIES = "run.pvd"


def run_key(**parts) -> str:
    """The SHA-256 of the canonical JSON of ``parts`` (plain data)."""
    text = json.dumps(parts, sort_keys=True, default=float)
    return hashlib.sha256(text.encode()).hexdigest()


def step_digest(*arrays: np.ndarray) -> bytes:
    """16 bytes that change with any bit of ``arrays``: what one step was given."""
    h = hashlib.blake2b(digest_size=16)
    for a in arrays:
        h.update(np.ascontiguousarray(a).tobytes())
    return h.digest()


class RunFolder:
    """A run's folder (made if missing): :meth:`load` and :meth:`save` its state,
    :meth:`snapshot` its surfaces."""

    def __init__(self, path: str | Path):
        self.path = Path(path)
        if self.path.exists() and not self.path.is_dir():
            raise InputError("folder", str(self.path), "a folder (it is a file)")
        self.path.mkdir(parents=True, exist_ok=True)
        self._series: list[tuple[float, str]] = []

    def load(self, key: str) -> dict | None:
        """The stored state's arrays (with ``digests`` (n, 16) uint8 and ``step`` n), or None
        where there is none; refused where it is another run's."""
        file = self.path / STATE
        if not file.exists():
            return None
        with np.load(file) as data:
            state = {k: data[k] for k in data.files}
        if str(state.pop("key")) != key:
            raise InputError("folder", str(self.path), "a folder of this run, or a new one: it "
                             "holds the state of a run with another aircraft, condition, time "
                             "step, wake or options")
        previous = self.path / SERIES
        if previous.exists():
            self._series = _read_series(previous)
        return state

    def save(self, key: str, **arrays) -> None:
        """Store the state ``arrays`` under ``key``, replacing the last."""
        buffer = io.BytesIO()
        np.savez(buffer, key=np.array(key), **arrays)
        write_atomic(self.path / STATE, buffer.getvalue())

    def snapshot(self, step: int, time: float, mesh: SurfaceMesh, cell_data: dict) -> Path:
        """Write ``mesh`` with ``cell_data`` as the snapshot of ``step`` at ``time`` [s] and
        list it in the time series (a resumed run replaces the snapshots it recomputes)."""
        name = f"snapshot_{step:06d}.vtp"
        path = write_mesh(mesh, self.path / name, cell_data)
        self._series = [(t, n) for t, n in self._series if n != name and t < time] + \
            [(time, name)]
        rows = "".join(f"  <DataSet timestep={quoteattr(repr(t))} file={quoteattr(n)}/>\n"
                       for t, n in self._series)
        write_atomic(self.path / SERIES, '<?xml version="1.0"?>\n<VTKFile type="Collection" '
                     f'version="0.1">\n<Collection>\n{rows}</Collection>\n</VTKFile>\n')
        return path


def _read_series(path: Path) -> list[tuple[float, str]]:
    """The (time, file) rows of a ``run.pvd`` written by :meth:`RunFolder.snapshot`."""
    import xml.etree.ElementTree as ET
    return [(float(d.get("timestep")), d.get("file"))
            for d in ET.parse(path).getroot().iter("DataSet")]
