"""Linear solvers of the reduced tangent behind one protocol, each also answering the inertia.

``analyse(pattern)`` does the symbolic work once per CSR :class:`Pattern` (an ordering, a band
map) and returns an analysis; ``factor(data, analysis)`` factors the numeric matrix (n, n) N/mm
given by its CSR values ``data`` (nnz,) on that pattern (no matrix object is built per
factorisation) and returns a :class:`Factor` (``solve(rhs)`` for (n,) or (n, m) right-hand sides,
``negative_pivots``: the number of negative eigenvalues by Sylvester's law of inertia) or None
when the factorisation breaks down (a zero or non-finite pivot).

* :class:`BandedLDL` (``"banded"``, the default): reverse Cuthill-McKee ordering computed once per
  pattern (``scipy.sparse.csgraph.reverse_cuthill_mckee``), then an unpivoted L D L^T within the
  envelope of each row (compiled; cost ~ n b^2 for envelope width b, which depends on the spring's
  cross-section, not on its number of cells). D's signs give the inertia.
* :class:`SparseLU` (``"splu"``): SuperLU ``splu(permc_spec="MMD_AT_PLUS_A")`` in symmetric mode
  (no pivoting, U's diagonal is D), with the pivoted factorisation as a fallback.
* :class:`DenseLU` (``"dense"``): LAPACK; the inertia from the symmetric eigenvalues.

CHOLMOD (scikit-sparse) is not offered: it needs SuiteSparse built on the machine and is not
installed here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Protocol

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import NDArray

from origami_spring.errors import invalid
from origami_spring.solver import aot
from origami_spring.solver.aot import njit

__all__ = [
    "LINEAR_RESIDUAL_RTOL",
    "LINEAR_SOLVERS",
    "BandedLDL",
    "DenseLU",
    "Factor",
    "LinearSolver",
    "Pattern",
    "SparseLU",
    "checked_solve",
    "linear_solver",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
#: Names accepted by :func:`linear_solver` (``SolverOptions.linear_solver``).
LINEAR_SOLVERS: tuple[str, ...] = ("banded", "splu", "dense")
#: Relative residual |K x - b| / |b| accepted from an unpivoted factorisation before falling back.
LINEAR_RESIDUAL_RTOL: float = 1e-8


@dataclass(frozen=True)
class Pattern:
    """A CSR pattern of an (n, n) matrix: ``indptr`` (n + 1,) and ``indices`` (nnz,) int, sorted columns; its
    :attr:`diagonal` is found on first use."""

    indptr: NDArray[np.integer]
    indices: NDArray[np.integer]
    n: int

    @classmethod
    def of(cls, k: sp.csr_matrix) -> Pattern:
        """The pattern of the CSR matrix ``k``."""
        return cls(k.indptr, k.indices, int(k.shape[0]))

    def matrix(self, data: FloatArray) -> sp.csr_matrix:
        """The CSR matrix with values ``data`` (nnz,) on this pattern."""
        return sp.csr_matrix((data, self.indices, self.indptr), shape=(self.n, self.n))

    @cached_property
    def diagonal(self) -> IntArray:
        """(n,) int, the data index of entry (i, i) of each row i; ValueError when a row does not hold it (the
        solver's patterns always do: the regularisation shifts the diagonal)."""
        rows = np.repeat(np.arange(self.n), np.diff(self.indptr))
        found = np.flatnonzero(self.indices == rows)  # at most one per row (distinct columns), in row order
        if found.size != self.n:
            missing = np.setdiff1d(np.arange(self.n), rows[found])
            raise ValueError(f"row {int(missing[0])} of a {self.n} x {self.n} pattern holds no diagonal entry")
        return found.astype(np.int64)

    def shifted(self, data: FloatArray, shift: float) -> FloatArray:
        """The CSR values (nnz,) of the matrix with values ``data`` plus ``shift`` I (a copy)."""
        out = data.copy()
        out[self.diagonal] += shift
        return out


class Factor(Protocol):
    """A numeric factorisation."""

    @property
    def negative_pivots(self) -> int: ...

    def solve(self, rhs: FloatArray) -> FloatArray: ...


class LinearSolver(Protocol):
    """Symbolic analysis once per pattern, numeric factorisation per matrix (module docstring)."""

    @property
    def name(self) -> str: ...

    def analyse(self, pattern: Pattern) -> object: ...

    def factor(self, data: FloatArray, analysis: object) -> Factor | None: ...


# ------------------------------------------------------------------------------------------
# banded (envelope) L D L^T


#: Floating-point flags of the compiled profile kernels: the dot products may be reassociated (vectorised)
#: and fused; NaN and infinity keep their meaning (a non-finite pivot is detected).
_FLAGS = {"reassoc", "contract"}


@njit(cache=True, fastmath=_FLAGS)
def _ldl_profile(prof: FloatArray, start: IntArray, first: IntArray, last: IntArray, n: int) -> int:
    """In-place L D L^T of the profile (skyline) matrix ``prof``: row i holds A_ij for first[i] <= j <= i at
    ``start[i] + j - first[i]`` (the diagonal last); column j reaches rows up to ``last[j]``. On return the
    same places hold L_ij (j < i) and D_i. Returns -1 on success or the index of the first zero/non-finite
    pivot.

    Right-looking: once column j is final (D_j, L_ij = A_ij / D_j), every row i of its reach is updated,
    ``A_ik -= L_ij A_kj`` for j < k <= i, a contiguous stretch of row i with no loop-carried sum."""
    w = 0
    for j in range(n):
        w = max(w, last[j] - j)
    col = np.empty(w)  # col[a] = A_(j+1+a) j before the division (0 outside the row's envelope)
    for j in range(n):
        d = prof[start[j] + j - first[j]]
        if not (d != 0.0 and math.isfinite(d)):
            return j
        inv = 1.0 / d
        reach = last[j] - j
        for a in range(reach):
            i = j + 1 + a
            if first[i] <= j:
                at = start[i] + j - first[i]
                col[a] = prof[at]
                prof[at] = col[a] * inv
            else:
                col[a] = 0.0
        for a in range(reach):
            i = j + 1 + a
            if first[i] <= j:
                at = start[i] + j - first[i]  # row i from column j on
                lij = prof[at]
                # unsigned indices: numba then emits no negative-index wraparound, and LLVM vectorises the
                # loop (1.6-1.8x faster factorisation on IOS-8's tangent; elementwise, so the same results)
                row = np.uint64(at + 1)
                for c in range(np.uint64(a + 1)):
                    prof[row + c] -= lij * col[c]
    return -1


@njit(cache=True, fastmath=_FLAGS)
def _ldl_factor(
    data: FloatArray,
    src: IntArray,
    dst: IntArray,
    prof: FloatArray,
    start: IntArray,
    first: IntArray,
    last: IntArray,
    n: int,
) -> int:
    """Fill the profile ``prof`` with the lower-triangle CSR entries ``data[src]`` at ``dst`` (zeros elsewhere),
    factor it in place (:func:`_ldl_profile`) and return the number of negative pivots of D, or -1 when a pivot
    is zero or not finite."""
    prof[:] = 0.0
    for p in range(src.shape[0]):
        prof[dst[p]] = data[src[p]]
    if _ldl_profile(prof, start, first, last, n) >= 0:
        return -1
    negative = 0
    for i in range(n):
        if prof[start[i] + i - first[i]] < 0.0:
            negative += 1
    return negative


@njit(cache=True, fastmath=_FLAGS)
def _ldl_solve(prof: FloatArray, start: IntArray, first: IntArray, n: int, b: FloatArray) -> None:
    """Solve L D L^T y = b in place for each row of b (m, n), in the permuted order. The loops run over
    slices of a row (``seg``) and of ``y`` (``ys``): indexed through the whole arrays instead, the compiled
    loops were 2-4 times slower (same operations, same order)."""
    for c in range(b.shape[0]):
        y = b[c]
        for i in range(n):  # L y = b
            seg = prof[start[i] : start[i] + i - first[i]]  # L_ij, j = first[i] ... i - 1
            ys = y[first[i] : i]
            s = y[i]
            for j in range(i - first[i]):
                s -= seg[j] * ys[j]
            y[i] = s
        for i in range(n):
            y[i] /= prof[start[i] + i - first[i]]
        for i in range(n - 1, -1, -1):  # L^T x = y
            seg = prof[start[i] : start[i] + i - first[i]]
            ys = y[first[i] : i]
            yi = y[i]
            for j in range(i - first[i]):
                ys[j] -= seg[j] * yi


@njit(cache=True)
def _envelope(
    indptr: NDArray[np.integer], indices: NDArray[np.integer], inv: IntArray, n: int
) -> tuple[IntArray, IntArray, IntArray, IntArray, IntArray]:
    """The envelope of L D L^T of the symmetric CSR pattern (``indptr``, ``indices``) in the order ``inv`` (old
    index -> new): ``first`` (n,), the first column of each new row (no fill outside it); ``last`` (n,), the last
    row whose envelope holds each column; ``start`` (n,), each row's offset in the profile storage; and for the
    lower-triangle entries (new row >= new column), their CSR data indices ``src`` and profile positions ``dst``
    in CSR order."""
    first = np.arange(n)
    lower = 0
    for r in range(n):
        for p in range(indptr[r], indptr[r + 1]):
            i, j = inv[r], inv[indices[p]]
            if i >= j:
                lower += 1
                if j < first[i]:
                    first[i] = j
    start = np.zeros(n, dtype=np.int64)
    for i in range(1, n):
        start[i] = start[i - 1] + i - first[i - 1]  # row i - 1 holds columns first[i - 1] ... i - 1
    last = np.arange(n)
    for i in range(n):  # row i reaches back to column first[i] ...
        if i > last[first[i]]:
            last[first[i]] = i
    for j in range(1, n):  # ... and so every column between
        if last[j - 1] > last[j]:
            last[j] = last[j - 1]
    src = np.empty(lower, dtype=np.int64)
    dst = np.empty(lower, dtype=np.int64)
    q = 0
    for r in range(n):
        for p in range(indptr[r], indptr[r + 1]):
            i, j = inv[r], inv[indices[p]]
            if i >= j:
                src[q] = p
                dst[q] = start[i] + j - first[i]
                q += 1
    return first, last, start, src, dst


@dataclass(frozen=True)
class _BandAnalysis:
    n: int
    size: int  # length of the profile storage
    perm: IntArray  # new position -> old index
    first: IntArray  # (n,) first column of each permuted row's envelope
    last: IntArray  # (n,) last row whose envelope holds each column
    start: IntArray  # (n,) offset of each row in the profile storage
    src: IntArray  # CSR data indices of the lower-triangle entries
    dst: IntArray  # their profile positions


@dataclass(frozen=True)
class _BandFactor:
    analysis: _BandAnalysis
    prof: FloatArray
    negative_pivots: int

    def solve(self, rhs: FloatArray) -> FloatArray:
        a = self.analysis
        b = np.asarray(rhs, dtype=np.float64)
        if b.ndim == 1:
            work = b[a.perm]
            _ldl_solve(self.prof, a.start, a.first, a.n, work[None, :])
            out = np.empty_like(work)
            out[a.perm] = work
            return out
        work = np.ascontiguousarray(b.T[:, a.perm])
        _ldl_solve(self.prof, a.start, a.first, a.n, work)
        out = np.empty_like(work)
        out[:, a.perm] = work
        return np.ascontiguousarray(out.T)


@dataclass(frozen=True)
class BandedLDL:
    """Envelope (profile) L D L^T with a reverse Cuthill-McKee order computed once per pattern (module
    docstring)."""

    name: str = "banded"

    def analyse(self, pattern: Pattern) -> _BandAnalysis:
        from scipy.sparse.csgraph import reverse_cuthill_mckee

        indptr, indices, n = pattern.indptr, pattern.indices, pattern.n
        graph = pattern.matrix(np.ones(indices.size))
        perm = np.asarray(reverse_cuthill_mckee(graph, symmetric_mode=True), dtype=np.int64)
        inv = np.empty(n, dtype=np.int64)
        inv[perm] = np.arange(n)
        first, last, start, src, dst = _envelope(indptr, indices, inv, n)
        size = int(start[-1] + n - first[-1]) if n else 0
        return _BandAnalysis(n, size, perm, first, last, start, src, dst)

    def factor(self, data: FloatArray, analysis: object) -> _BandFactor | None:
        a = analysis
        assert isinstance(a, _BandAnalysis)
        prof = np.empty(a.size)
        negative = _ldl_factor(data, a.src, a.dst, prof, a.start, a.first, a.last, a.n)
        return None if negative < 0 else _BandFactor(a, prof, negative)


# ------------------------------------------------------------------------------------------
# SuperLU and dense


@dataclass(frozen=True)
class _LUFactor:
    lu: object
    negative_pivots: int

    def solve(self, rhs: FloatArray) -> FloatArray:
        return np.asarray(self.lu.solve(np.asarray(rhs, dtype=np.float64)))  # type: ignore[attr-defined]


@dataclass(frozen=True)
class SparseLU:
    """SuperLU, MMD_AT_PLUS_A ordering, symmetric mode (inertia from U's diagonal), pivoted fallback.

    SuperLU redoes its ordering in every call (scipy exposes no reuse of the symbolic analysis)."""

    name: str = "splu"

    def analyse(self, pattern: Pattern) -> Pattern:
        return pattern

    def factor(self, data: FloatArray, analysis: object) -> _LUFactor | None:
        assert isinstance(analysis, Pattern)
        k = analysis.matrix(data)
        kc = k.tocsc()
        try:
            lu = spla.splu(kc, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0, options={"SymmetricMode": True})
            d = lu.U.diagonal()
            if np.all(np.isfinite(d)) and np.all(d != 0.0) and np.array_equal(lu.perm_r, lu.perm_c):
                return _LUFactor(lu, int(np.count_nonzero(d < 0.0)))
        except RuntimeError:
            pass
        try:
            lu = spla.splu(kc, permc_spec="MMD_AT_PLUS_A")
        except RuntimeError:
            return None
        vals = np.linalg.eigvalsh(k.toarray()) if k.shape[0] <= 3000 else np.zeros(0)
        return _LUFactor(lu, int(np.count_nonzero(vals < 0.0)))


@dataclass(frozen=True)
class _DenseFactor:
    lu_piv: tuple[FloatArray, IntArray]
    negative_pivots: int

    def solve(self, rhs: FloatArray) -> FloatArray:
        return np.asarray(sla.lu_solve(self.lu_piv, rhs))


@dataclass(frozen=True)
class DenseLU:
    """LAPACK LU of the dense matrix (a baseline for small systems); inertia from eigvalsh."""

    name: str = "dense"

    def analyse(self, pattern: Pattern) -> Pattern:
        return pattern

    def factor(self, data: FloatArray, analysis: object) -> _DenseFactor | None:
        assert isinstance(analysis, Pattern)
        a = analysis.matrix(data).toarray()
        if not np.all(np.isfinite(a)):
            return None
        try:
            lu_piv = sla.lu_factor(a, check_finite=False)
        except (ValueError, np.linalg.LinAlgError):
            return None
        if np.any(np.diag(lu_piv[0]) == 0.0):
            return None
        return _DenseFactor(lu_piv, int(np.count_nonzero(np.linalg.eigvalsh(a) < 0.0)))


def linear_solver(name: str) -> LinearSolver:
    """The solver named ``name`` (one of :data:`LINEAR_SOLVERS`)."""
    table: dict[str, LinearSolver] = {"banded": BandedLDL(), "splu": SparseLU(), "dense": DenseLU()}
    if name not in table:
        raise invalid("linear_solver", name, "one of " + ", ".join(LINEAR_SOLVERS))
    return table[name]


@njit(cache=True)
def _residual_max(
    data: FloatArray, indices: NDArray[np.integer], indptr: NDArray[np.integer], x: FloatArray, rhs: FloatArray
) -> float:
    """max_i |(K x)_i - rhs_i| of the CSR matrix K (data, indices, indptr) and x, rhs (n,); NaN propagates."""
    worst = 0.0
    for i in range(rhs.shape[0]):
        s = -rhs[i]
        for p in range(indptr[i], indptr[i + 1]):
            s += data[p] * x[np.uint64(indices[p])]  # unsigned: no negative-index wraparound (about 2x faster)
        if not abs(s) <= worst:
            if s != s:
                return s  # NaN
            worst = abs(s)
    return worst


def residual_ok(pattern: Pattern, data: FloatArray, x: FloatArray, rhs: FloatArray) -> bool:
    """Whether x solves k x = rhs (k: ``data`` on ``pattern``) to :data:`LINEAR_RESIDUAL_RTOL` relative to
    max |rhs| (and is finite)."""
    if not rhs.size:
        return True
    scale = max(float(np.abs(rhs).max()), 1e-300)
    if rhs.ndim == 1:
        worst = _residual_max(data, pattern.indices, pattern.indptr, x, rhs)
    else:
        worst = float(np.abs(pattern.matrix(data) @ x - rhs).max())
    return bool(np.all(np.isfinite(x))) and worst <= LINEAR_RESIDUAL_RTOL * scale


def checked_solve(
    solver: LinearSolver, analysis: object, pattern: Pattern, data: FloatArray, rhs: FloatArray
) -> FloatArray | None:
    """k x = rhs (k: CSR values ``data`` on ``pattern``, rhs (n,) or (n, m)) with ``solver`` and its
    ``analysis`` of the pattern, checked by the residual (:func:`residual_ok`); an inaccurate unpivoted solve
    falls back to pivoted SuperLU. None when no factorisation gives a finite solution."""
    f = solver.factor(data, analysis)
    if f is not None:
        x = f.solve(rhs)
        if residual_ok(pattern, data, x, rhs):
            return x
    f = SparseLU().factor(data, pattern)
    if f is None:
        return None
    x = f.solve(rhs)
    return x if bool(np.all(np.isfinite(x))) else None


aot.install(globals(), "linear")  # the ahead-of-time module's entries, when built from these sources
