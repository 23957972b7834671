"""Linear solvers of the reduced tangent behind one protocol, each also answering the inertia.

``analyse(indptr, indices, n)`` does the symbolic work once per CSR pattern (an ordering, a band
map) and returns an analysis; ``factor(k, analysis)`` factors the numeric matrix (n, n) N/mm and
returns a :class:`Factor` (``solve(rhs)`` for (n,) or (n, m) right-hand sides, ``negative_pivots``:
the number of negative eigenvalues by Sylvester's law of inertia) or None when the factorisation
breaks down (a zero or non-finite pivot).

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
from typing import Protocol

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numba import njit
from numpy.typing import NDArray

from origami_spring.errors import invalid

__all__ = [
    "LINEAR_RESIDUAL_RTOL",
    "LINEAR_SOLVERS",
    "BandedLDL",
    "DenseLU",
    "Factor",
    "LinearSolver",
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


class Factor(Protocol):
    """A numeric factorisation."""

    @property
    def negative_pivots(self) -> int: ...

    def solve(self, rhs: FloatArray) -> FloatArray: ...


class LinearSolver(Protocol):
    """Symbolic analysis once per pattern, numeric factorisation per matrix (module docstring)."""

    @property
    def name(self) -> str: ...

    def analyse(self, indptr: IntArray, indices: IntArray, n: int) -> object: ...

    def factor(self, k: sp.csr_matrix, analysis: object) -> Factor | None: ...


# ------------------------------------------------------------------------------------------
# banded (envelope) L D L^T


@njit(cache=True)
def _ldl_envelope(band: FloatArray, first: IntArray, n: int, w: int) -> int:
    """In-place L D L^T of the row-envelope matrix ``band`` (n * (w + 1),), band[i (w+1) + (i - j)] = A_ij
    for first[i] <= j <= i. Returns -1 on success or the index of the first zero/non-finite pivot."""
    tmp = np.empty(w + 1)
    for i in range(n):
        lo = first[i]
        base_i = i * (w + 1)
        # tmp[j - lo] = L_ij D_j for j < i, built left to right
        for j in range(lo, i):
            s = band[base_i + i - j]
            base_j = j * (w + 1)
            k0 = max(lo, first[j])
            for k in range(k0, j):
                s -= tmp[k - lo] * band[base_j + j - k]
            tmp[j - lo] = s
            band[base_i + i - j] = s / band[base_j]
        d = band[base_i]
        for j in range(lo, i):
            d -= tmp[j - lo] * band[base_i + i - j]
        if not (d != 0.0 and math.isfinite(d)):
            return i
        band[base_i] = d
    return -1


@njit(cache=True)
def _ldl_solve(band: FloatArray, first: IntArray, n: int, w: int, b: FloatArray) -> None:
    """Solve L D L^T y = b in place, b (n, m) in the permuted order."""
    m = b.shape[1]
    for i in range(n):  # L y = b
        base_i = i * (w + 1)
        for j in range(first[i], i):
            lij = band[base_i + i - j]
            for c in range(m):
                b[i, c] -= lij * b[j, c]
    for i in range(n):
        d = band[i * (w + 1)]
        for c in range(m):
            b[i, c] /= d
    for i in range(n - 1, -1, -1):  # L^T x = y
        base_i = i * (w + 1)
        for j in range(first[i], i):
            lij = band[base_i + i - j]
            for c in range(m):
                b[j, c] -= lij * b[i, c]


@njit(cache=True)
def _count_negative(band: FloatArray, n: int, w: int) -> int:
    c = 0
    for i in range(n):
        if band[i * (w + 1)] < 0.0:
            c += 1
    return c


@dataclass(frozen=True)
class _BandAnalysis:
    n: int
    width: int
    perm: IntArray  # new position -> old index
    first: IntArray  # (n,) first column of each permuted row's envelope
    src: IntArray  # CSR data indices of the lower-triangle entries
    dst: IntArray  # their flat band positions


@dataclass(frozen=True)
class _BandFactor:
    analysis: _BandAnalysis
    band: FloatArray
    negative_pivots: int

    def solve(self, rhs: FloatArray) -> FloatArray:
        a = self.analysis
        b = np.asarray(rhs, dtype=np.float64)
        col = b.ndim == 1
        work = np.ascontiguousarray((b[:, None] if col else b)[a.perm])
        _ldl_solve(self.band, a.first, a.n, a.width, work)
        out = np.empty_like(work)
        out[a.perm] = work
        return out[:, 0] if col else out


@dataclass(frozen=True)
class BandedLDL:
    """Envelope L D L^T with a reverse Cuthill-McKee order computed once per pattern (module docstring)."""

    name: str = "banded"

    def analyse(self, indptr: IntArray, indices: IntArray, n: int) -> _BandAnalysis:
        from scipy.sparse.csgraph import reverse_cuthill_mckee

        pattern = sp.csr_matrix((np.ones(indices.size), indices, indptr), shape=(n, n))
        perm = np.asarray(reverse_cuthill_mckee(pattern, symmetric_mode=True), dtype=np.int64)
        inv = np.empty(n, dtype=np.int64)
        inv[perm] = np.arange(n)
        rows = np.repeat(np.arange(n), np.diff(indptr))
        pi, pj = inv[rows], inv[indices]
        lower = pi >= pj
        first = np.arange(n, dtype=np.int64)
        np.minimum.at(first, pi[lower], pj[lower])
        # the envelope of L D L^T: row i fills from first[i] on; the width is the largest such span
        width = int((np.arange(n) - first).max()) if n else 0
        src = np.flatnonzero(lower).astype(np.int64)
        dst = (pi[lower] * (width + 1) + (pi[lower] - pj[lower])).astype(np.int64)
        return _BandAnalysis(n, width, perm, first, src, dst)

    def factor(self, k: sp.csr_matrix, analysis: object) -> _BandFactor | None:
        a = analysis
        assert isinstance(a, _BandAnalysis)
        band = np.zeros(a.n * (a.width + 1))
        band[a.dst] = k.data[a.src]
        if _ldl_envelope(band, a.first, a.n, a.width) >= 0:
            return None
        return _BandFactor(a, band, int(_count_negative(band, a.n, a.width)))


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

    def analyse(self, indptr: IntArray, indices: IntArray, n: int) -> None:
        return None

    def factor(self, k: sp.csr_matrix, analysis: object) -> _LUFactor | None:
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

    def analyse(self, indptr: IntArray, indices: IntArray, n: int) -> None:
        return None

    def factor(self, k: sp.csr_matrix, analysis: object) -> _DenseFactor | None:
        a = k.toarray()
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


def residual_ok(k: sp.csr_matrix, x: FloatArray, rhs: FloatArray) -> bool:
    """Whether x solves k x = rhs to :data:`LINEAR_RESIDUAL_RTOL` relative to max |rhs| (and is finite)."""
    if not np.all(np.isfinite(x)):
        return False
    scale = float(np.abs(rhs).max()) if rhs.size else 0.0
    return float(np.abs(k @ x - rhs).max()) <= LINEAR_RESIDUAL_RTOL * max(scale, 1e-300) if rhs.size else True


def checked_solve(solver: LinearSolver, analysis: object, k: sp.csr_matrix, rhs: FloatArray) -> FloatArray | None:
    """k x = rhs (rhs (n,) or (n, m)) with ``solver`` and its ``analysis`` of k's pattern, checked by the
    residual (:func:`residual_ok`); an inaccurate unpivoted solve falls back to pivoted SuperLU. None
    when no factorisation gives a finite solution."""
    f = solver.factor(k, analysis)
    if f is not None:
        x = f.solve(rhs)
        if residual_ok(k, x, rhs):
            return x
    f = SparseLU().factor(k, None)
    if f is None:
        return None
    x = f.solve(rhs)
    return x if bool(np.all(np.isfinite(x))) else None
