"""A dense influence system C x = r, whole or as the even and odd halves of a mirror-symmetric
one (:mod:`.symmetry`), with its factorization computed once and reused over right-hand sides.

Up to two right-hand sides are solved by GMRES, preconditioned by a sparse LU of the matrix's
strong entries (|a_ij| >= 0.01: an element's own and its near neighbours' influence, about ten a
row, for the panel method); from three on, or when asked, one dense LU serves them and every
later one. On the ICE 101 with 4,176 panels: Jacobi-preconditioned GMRES takes 151 iterations
(0.78 s), the sparse-LU preconditioner 29 (0.28 s with its set-up), a dense LU 0.6 s.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy.linalg import lu_factor, lu_solve
from scipy.sparse import csc_matrix
from scipy.sparse.linalg import LinearOperator, gmres, splu

from ...errors import TaillessError
from .. import kernels
from .symmetry import Mirror

LU_FROM = 3          # right-hand sides from which an LU factorization beats GMRES
GMRES_RTOL = 1e-10
PRECONDITIONER_THRESHOLD = 1e-2   # entries kept in the sparse preconditioner
ZERO_PART = 1e-14    # a part of a right-hand side this small beside the other is zero (the
                     # odd part of a symmetric flow: round-off of the mirrored geometry)
REFINEMENTS = 12     # iterative-refinement steps on a near system's factorization, at most
REFINED = 1e-14      # a correction this small beside the solution ends the refinement
NOISE = 1e-10        # a correction that stops shrinking below this is round-off: the end too


class InfluenceSystem:
    """C (n, n) as one matrix (``mirror`` None) or as the blocks C_RR + C_RL and C_RR - C_RL
    (H, H) of a mirror-symmetric one."""

    def __init__(self, blocks: tuple[np.ndarray, ...], mirror: Mirror | None = None):
        self.blocks, self.mirror = blocks, mirror
        self.n = mirror.n if mirror else len(blocks[0])
        self._lu: list = [None] * len(blocks)
        self._preconditioner: list = [None] * len(blocks)

    def _parts(self, x: np.ndarray) -> tuple[np.ndarray, ...]:
        return self.mirror.even_odd(x) if self.mirror else (x,)

    def _whole(self, parts) -> np.ndarray:
        return self.mirror.join(*parts) if self.mirror else parts[0]

    def matvec(self, x: np.ndarray) -> np.ndarray:
        """C x for x (n,) or (K, n)."""
        return self._whole([(b @ p.T).T for p, b in zip(self._parts(x), self.blocks)])

    def columns(self, index) -> np.ndarray:
        """The columns ``index`` (S,) of the whole matrix C, (n, S)."""
        m = self.mirror
        if not m:
            return self.blocks[0][:, index]
        pair, side = m.halves(index)
        even, odd = self.blocks[0][:, pair], self.blocks[1][:, pair] * side
        out = np.empty((self.n, len(pair)))
        out[m.right], out[m.left] = 0.5 * (even + odd), 0.5 * (even - odd)
        return out

    def dense(self) -> np.ndarray:
        """The whole matrix C (n, n)."""
        m = self.mirror
        if not m:
            return self.blocks[0].copy()
        even, odd = self.blocks
        out = np.empty((self.n, self.n))
        same, other = 0.5 * (even + odd), 0.5 * (even - odd)   # C_RR, C_RL
        out[np.ix_(m.right, m.right)] = out[np.ix_(m.left, m.left)] = same
        out[np.ix_(m.right, m.left)] = out[np.ix_(m.left, m.right)] = other
        return out

    def solve(self, rhs: np.ndarray, direct: bool = False) -> tuple[np.ndarray, dict]:
        """x (K, n) for right-hand sides (K, n), and how: {"method": "LU" or "GMRES",
        "iterations", "residuals" (per right-hand side: GMRES's iterations and final relative
        preconditioned residual, the largest over the halves)}. ``direct``: the LU whatever
        K. A half whose right-hand sides are round-off beside the other's is zero."""
        parts = self._parts(np.atleast_2d(rhs))
        scale = max(float(np.abs(p).max(initial=0.0)) for p in parts)
        live = [float(np.abs(p).max(initial=0.0)) > ZERO_PART * scale for p in parts]
        lu = direct or len(parts[0]) >= LU_FROM or any(f is not None for f in self._lu)
        if lu:
            out = [lu_solve(self._factorized(k), p.T).T if on else np.zeros_like(p)
                   for k, (p, on) in enumerate(zip(parts, live))]
            return self._whole(out), {"method": "LU"}
        out, iterations, residuals = [], np.zeros(len(parts[0]), dtype=int), \
            np.zeros(len(parts[0]))
        for k, (p, on) in enumerate(zip(parts, live)):
            x = np.zeros_like(p)
            if on:
                for j, r in enumerate(p):
                    x[j], its, res = self._gmres(k, r)
                    iterations[j] += its
                    residuals[j] = max(residuals[j], res)
            out.append(x)
        return self._whole(out), {"method": "GMRES", "iterations": iterations.tolist(),
                                  "residuals": residuals.tolist()}

    def _gmres(self, k: int, rhs: np.ndarray) -> tuple[np.ndarray, int, float]:
        history = []
        sol, flag = gmres(self.blocks[k], rhs, rtol=GMRES_RTOL, atol=0.0, restart=200,
                          maxiter=2000, M=self._sparse_preconditioner(k),
                          callback=history.append, callback_type="pr_norm")
        if flag != 0:
            raise TaillessError(f"GMRES did not converge (flag {flag}) on {self.n} "
                                "unknowns; check the mesh")
        return sol, len(history), float(history[-1]) if history else 0.0

    def factorize(self) -> None:
        """Compute the LU factorization of the whole matrix, or of the even half (the one
        every right-hand side of a symmetric flow needs; the odd half waits for one that
        needs it)."""
        self._factorized(0)

    def _factorized(self, k: int):
        """The dense LU factorization of block k, computed once."""
        if self._lu[k] is None:
            self._lu[k] = lu_factor(self.blocks[k])
        return self._lu[k]

    def _sparse_preconditioner(self, k: int) -> LinearOperator:
        if self._preconditioner[k] is None:
            block = self.blocks[k]
            rows, cols, vals = kernels.strong_entries(block, PRECONDITIONER_THRESHOLD)
            lu = splu(csc_matrix((vals, (rows, cols)), shape=block.shape), permc_spec="COLAMD")
            self._preconditioner[k] = LinearOperator(block.shape, matvec=lu.solve)
        return self._preconditioner[k]


class RefinedSystem:
    """A matrix A close to a factorized system's (``near``: the same layout at a nearby Mach
    number, or with a few elements moved by a small deflection), known by its product
    ``matvec`` and solved by iterative refinement on ``near``'s LU factorization,

        x <- x + C_near^-1 (r - A x),

    each step as costly as a product: the corrections shrink by the factor
    |C_near^-1 (A - C_near)|, about the relative change of the matrix. The refinement ends
    when a correction is round-off (below REFINED of the solution, or no longer shrinking
    below NOISE) or what the contraction leaves after it is (a change of 1e-6 takes two
    steps); a matrix too far from ``near``'s for that within REFINEMENTS steps (a
    correction not halving) gets its own factorization, ``own()`` (an
    :class:`InfluenceSystem`), which then serves every later solve."""

    def __init__(self, matvec: Callable[[np.ndarray], np.ndarray], near: InfluenceSystem,
                 own: Callable[[], InfluenceSystem]):
        self.matvec, self.near, self._own = matvec, near, own
        self.n = near.n
        self._system: InfluenceSystem | None = None

    def solve(self, rhs: np.ndarray, direct: bool = False) -> tuple[np.ndarray, dict]:
        """x (K, n) for right-hand sides (K, n), and how ({"method", "steps"}); ``direct`` is
        implied (refinement or an own LU)."""
        rhs = np.atleast_2d(rhs)
        if self._system is None:
            x, steps = self._refined(rhs)
            if x is not None:
                return x, {"method": "LU of a near system, refined", "steps": steps}
            self._system = self._own()
        return self._system.solve(rhs, direct=True)

    def _refined(self, rhs: np.ndarray) -> tuple[np.ndarray | None, int]:
        """(x, steps) by refinement on the near system's LU; (None, steps) where it does not
        converge."""
        x, _ = self.near.solve(rhs, direct=True)
        previous = np.inf
        for step_count in range(1, REFINEMENTS + 1):
            step, _ = self.near.solve(rhs - self.matvec(x), direct=True)
            size = float(np.abs(step).max(initial=0.0)) / max(float(np.abs(x).max()), 1e-300)
            if size > 0.5 * previous and size > NOISE:
                return None, step_count
            x = x + step
            ratio = size / previous      # the contraction (0 on the first step, not known)
            left = size * ratio / (1.0 - ratio) if ratio else np.inf   # what is left, about
            if size <= REFINED or size > 0.5 * previous or left <= REFINED:
                return x, step_count
            previous = size
        return None, REFINEMENTS


def updated(base: InfluenceSystem, rows, new_rows: np.ndarray, columns,
            new_columns: np.ndarray) -> RefinedSystem:
    """The system whose matrix is ``base``'s with the columns ``columns`` (S,) replaced by
    ``new_columns`` (n, S) and then the rows ``rows`` (R,) by ``new_rows`` (R, n) (the elements
    a deflection moved), solved on ``base``'s factorization: its product is base's plus the
    change of the columns S, the rows R taken anew."""
    rows, columns = np.asarray(rows, dtype=int), np.asarray(columns, dtype=int)
    change = (new_columns - base.columns(columns)).T

    def matvec(x: np.ndarray) -> np.ndarray:
        y = base.matvec(x) + x[..., columns] @ change
        y[..., rows] = x @ new_rows.T
        return y

    def own() -> InfluenceSystem:
        whole = base.dense()
        whole[:, columns] = new_columns
        whole[rows] = new_rows
        return InfluenceSystem((whole,))

    return RefinedSystem(matvec, base, own)
