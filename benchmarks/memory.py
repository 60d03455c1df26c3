"""Benchmark: peak memory of the solves a user runs at about 8,000 panels (issue 15, point 5),
each case in a process of its own, against the size of one N x N matrix of doubles.

What is kept: the panel method keeps its doublet and source influence matrices and their LU
(as even and odd halves for a mirror-symmetric mesh) and recovers loads from the doublet
gradient on the surface, so it stores no force influence; the vortex lattice also keeps the
velocity its horseshoes induce at the bound vortices (3 N^2 doubles, 1.5 N^2 mirrored) while that
is at most ``STORED_FRACTION`` of the memory, and runs the kernel once per load above it. A dense
system that would not fit (``DENSE_COPIES`` N x N arrays) is refused before assembly, naming
the largest count this machine allows. Run: ``python benchmarks/memory.py``.
"""

from __future__ import annotations

import math
import os
import subprocess
import sys

SOLVE = "tl.solve(ice, fc, 'panel', panels=8000).settings['panels']"
PANEL_SET = "tl.derivatives(ice, fc, 'panel', panels=8000).notes['panels']"
LATTICE_SET = "tl.derivatives(ice, fc, 'vlm', n_chord=80, n_span=50).notes['panels']"
CASES = {   # label: (the call, sideslip deg: 0 keeps the mirror symmetry's halves)
    "panel solve": (SOLVE, 0.0),
    "panel solve, beta 3": (SOLVE, 3.0),
    "panel set": (PANEL_SET, 0.0),
    "panel set, beta 3": (PANEL_SET, 3.0),
    "vlm set": (LATTICE_SET, 0.0),
    "vlm set, beta 3": (LATTICE_SET, 3.0),
}

PROBE = """
import math, resource, time
import tailless as tl
ice = tl.ice101()
fc = tl.FlightCondition(mach=0.3, alpha=math.radians(4.0), beta=math.radians({beta}),
                        altitude=0.0)
t0 = time.perf_counter()
n = {expr}
print(n, time.perf_counter() - t0, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024)
"""


def main():
    from tailless.aero.potential.options import DENSE_COPIES
    from tailless.aero.vlm.influence import STORED_FRACTION
    memory = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    print(f"machine memory {memory / 1e9:.1f} GB; dense systems refused above "
          f"{math.isqrt(memory // (8 * DENSE_COPIES)):,} unknowns ({DENSE_COPIES} N^2 doubles); "
          f"lattice force influence stored up to {STORED_FRACTION:.0%} of the memory")
    print(f"{'case':<22} {'N':>6} {'time s':>7} {'peak GB':>8} {'N^2 GB':>7} {'peak / N^2':>10}")
    for label, (expr, beta) in CASES.items():
        out = subprocess.run([sys.executable, "-c", PROBE.format(expr=expr, beta=beta)], check=True,
                             capture_output=True, text=True).stdout.split()
        n, seconds, peak = int(out[0]), float(out[1]), float(out[2])
        square = 8.0 * n * n
        print(f"{label:<22} {n:>6} {seconds:>7.1f} {peak / 1e9:>8.2f} {square / 1e9:>7.2f} "
              f"{peak / square:>10.1f}")


if __name__ == "__main__":
    main()
