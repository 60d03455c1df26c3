"""A case's convergence at a glance: ``convergence.png`` in its folder, the solver's initial
residual of every field (OpenFOAM's solverInfo) and the force's distance from its final value
against the iteration, so that an engineer opening the folder sees how the case settled."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def residuals(folder: Path) -> dict[str, np.ndarray]:
    """Each field's initial residual per iteration (the latest run's solverInfo), by name."""
    runs = sorted((folder / "postProcessing" / "residuals").glob("*/solverInfo.dat"),
                  key=lambda p: float(p.parent.name))
    if not runs:
        return {}
    lines = runs[-1].read_text().splitlines()
    names = lines[1].lstrip("#").split()
    rows = [line.split() for line in lines[2:] if line.strip() and not line.startswith("#")]
    return {name[:-len("_initial")]: np.array([float(r[k]) for r in rows if len(r) > k])
            for k, name in enumerate(names) if name.endswith("_initial")}


def write_convergence_plot(folder: Path, force: np.ndarray) -> Path:
    """Write ``convergence.png`` into ``folder``: residuals and, of the force history
    ``force`` (iterations, 3) [N], |F - F_last| / |F_last|."""
    fig, (left, right) = plt.subplots(1, 2, figsize=(9, 3.4), constrained_layout=True)
    for name, values in residuals(folder).items():
        left.semilogy(np.arange(1, len(values) + 1), values, label=name)
    left.set(xlabel="iteration", ylabel="initial residual", title="residuals")
    left.legend(fontsize=8)
    final = np.linalg.norm(force[-1])
    gap = np.linalg.norm(force - force[-1], axis=1) / max(final, 1e-300)
    right.semilogy(np.arange(1, len(force)), np.maximum(gap[:-1], 1e-16))
    right.set(xlabel="iteration", ylabel="|F - F_final| / |F_final|", title="force")
    path = folder / "convergence.png"
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path
