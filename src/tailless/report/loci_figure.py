"""The root-locus figure: each mode's eigenvalues at every value of the varied quantity
(:func:`~tailless.dynamics.loci.root_locus_of`), joined in order and labelled at both ends."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from ..dynamics.loci import VARIABLES, LocusPoint  # noqa: E402
from .render import check_picture_path  # noqa: E402


def locus_figure(points: list[LocusPoint], variable: str, path: str | Path,
                 title: str = "") -> Path:
    """Write the locus of ``points`` (one ``variable`` each) as a PNG at ``path``: the
    longitudinal and lateral modes apart, the heading's zero root left out."""
    path = check_picture_path(path)
    fig, axes = plt.subplots(1, 2, figsize=(12, 5))
    for ax, motion in zip(axes, ("longitudinal", "lateral")):
        names = dict.fromkeys(m.name for p in points if p.modes for m in p.modes
                              if m.motion == motion and m.name != "heading")
        for name in names:
            found = [(p.value, m.eigenvalue) for p in points if p.modes for m in p.modes
                     if m.name == name]
            roots = [root for _, root in found]
            line, = ax.plot([r.real for r in roots], [r.imag for r in roots], "o-", ms=3,
                            label=name)
            for value, root in (found[0], found[-1]):
                ax.annotate(f"{value:g}", (root.real, root.imag), fontsize=7,
                            color=line.get_color(), xytext=(3, 3), textcoords="offset points")
        ax.axvline(0.0, color="gray", lw=0.8)
        ax.set_xlabel("real part [1/s]")
        ax.set_ylabel("imaginary part [rad/s]")
        ax.set_title(f"{motion} modes against {VARIABLES[variable]}", fontsize=9)
        ax.grid(alpha=0.3)
        if names:
            ax.legend(fontsize=8)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
