"""One assembler for any tuple of energy terms, straight into the reduced CSR pattern.

The reduced system of supports ``x = x_ref + T q`` (:mod:`.supports`) is ``r = T^T dU/dx`` and
``K = T^T (d2U/dx2) T``. The CSR pattern of K (every element's dof pairs, plus the diagonal) and,
for each term, a slot map (P, d, d) -> CSR data index (-1 where a held dof is involved) are built
once (:meth:`Assembler.build`); each evaluation then runs the terms' kernels and one compiled
scatter per term (:func:`.kernels.scatter_tangent`). Terms whose dof arrays are unchanged (a
rest-length ramp) keep their slot map (:meth:`Assembler.with_terms`); a contact active set that
changes builds a new assembler (a value, no cache).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from origami_spring.solver import kernels
from origami_spring.solver.supports import Supports
from origami_spring.solver.terms import EnergyTerm

__all__ = ["ENERGY_GROUPS", "Assembler", "EnergyParts", "System"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
#: Energy buckets reported by :class:`EnergyParts` (a term's ``group``; unknown groups add to "other").
ENERGY_GROUPS: tuple[str, ...] = ("fold", "bend", "stretch", "contact")


@dataclass(frozen=True)
class EnergyParts:
    """Stored energy split by mechanism, mJ (= N mm).

    Attributes
    ----------
    fold_mJ : primary and (RIOS) secondary crease hinges.
    bend_mJ : panel bending hinges.
    stretch_mJ : bars.
    contact_mJ : penalty contact (0 when contact is off).
    other_mJ : terms of any other group (e.g. a friction potential or a support penalty).
    """

    fold_mJ: float
    bend_mJ: float
    stretch_mJ: float
    contact_mJ: float = 0.0
    other_mJ: float = 0.0

    @property
    def total_mJ(self) -> float:
        return self.fold_mJ + self.bend_mJ + self.stretch_mJ + self.contact_mJ + self.other_mJ


@dataclass(frozen=True)
class System:
    """The reduced system at one configuration.

    Attributes
    ----------
    energy_mJ : float, total energy.
    residual : (n,) float, T^T dU/dx, N.
    tangent : (n, n) CSR, T^T K T, N/mm (shares the assembler's pattern arrays).
    """

    energy_mJ: float
    residual: FloatArray
    tangent: sp.csr_matrix


@dataclass(frozen=True)
class Assembler:
    """Sums ``terms`` under ``supports`` (module docstring).

    Attributes
    ----------
    terms : tuple of EnergyTerm.
    supports : Supports.
    indptr, indices : (n + 1,), (nnz,) int, CSR pattern of the reduced tangent (sorted columns).
    slots : tuple of (P, d, d) int per term, CSR data index of each element-Hessian entry (-1 held).
    diagonal : (n,) int, CSR data index of each diagonal entry.
    """

    terms: tuple[EnergyTerm, ...]
    supports: Supports
    indptr: IntArray
    indices: IntArray
    slots: tuple[IntArray, ...]
    diagonal: IntArray

    @classmethod
    def build(cls, terms: tuple[EnergyTerm, ...], supports: Supports) -> Assembler:
        n = supports.n_free
        keys = [np.arange(n, dtype=np.int64) * (n + 1)]  # the diagonal is always in the pattern
        for term in terms:
            keys.append(_term_keys(term.dofs, supports.column, n).ravel())
        allk = np.concatenate(keys)
        uniq = np.unique(allk[allk >= 0])
        rows, cols = uniq // n, uniq % n
        indptr = np.searchsorted(rows, np.arange(n + 1)).astype(np.int64)
        slots = tuple(_slots(_term_keys(t.dofs, supports.column, n), uniq) for t in terms)
        diagonal = np.searchsorted(uniq, np.arange(n, dtype=np.int64) * (n + 1)).astype(np.int64)
        return cls(tuple(terms), supports, indptr, cols.astype(np.int64), slots, diagonal)

    @classmethod
    def for_evaluation(cls, terms: tuple[EnergyTerm, ...], supports: Supports) -> Assembler:
        """Energies and gradients only (no tangent pattern: :meth:`system` is not available), e.g. to
        record a point with the active set it converged with."""
        empty = np.zeros(0, dtype=np.int64)
        return cls(tuple(terms), supports, empty, empty, (), empty)

    def with_terms(self, terms: tuple[EnergyTerm, ...]) -> Assembler:
        """Same supports, other terms: slot maps are kept for terms whose ``dofs`` array is the same object
        (e.g. bars with ramped rest lengths), otherwise the pattern is rebuilt."""
        if len(terms) == len(self.terms) and all(a.dofs is b.dofs for a, b in zip(terms, self.terms, strict=True)):
            return Assembler(tuple(terms), self.supports, self.indptr, self.indices, self.slots, self.diagonal)
        return Assembler.build(tuple(terms), self.supports)

    @property
    def n_free(self) -> int:
        return self.supports.n_free

    def energy(self, x: FloatArray) -> float:
        """Total energy (mJ) at node coordinates ``x`` (N, 3) mm (the line search's merit function)."""
        total = 0.0
        for term in self.terms:
            e, _, _ = term.evaluate(x, 0)
            total += kernels.sum_energy(e)
        return total

    def energy_parts(self, x: FloatArray) -> EnergyParts:
        """Energy split by the terms' groups, mJ."""
        sums = dict.fromkeys((*ENERGY_GROUPS, "other"), 0.0)
        for term in self.terms:
            e, _, _ = term.evaluate(x, 0)
            key = term.group if term.group in sums else "other"
            sums[key] += float(kernels.sum_energy(e))
        return EnergyParts(sums["fold"], sums["bend"], sums["stretch"], sums["contact"], sums["other"])

    def energy_parts_and_gradient(self, x: FloatArray) -> tuple[EnergyParts, FloatArray]:
        """:meth:`energy_parts` and :meth:`full_gradient` from one order-1 evaluation of each term."""
        sums = dict.fromkeys((*ENERGY_GROUPS, "other"), 0.0)
        out = np.zeros(self.supports.column.size)
        for term in self.terms:
            e, g, _ = term.evaluate(x, 1)
            key = term.group if term.group in sums else "other"
            sums[key] += float(kernels.sum_energy(e))
            kernels.scatter_full_gradient(g, term.dofs, out)
        return EnergyParts(sums["fold"], sums["bend"], sums["stretch"], sums["contact"], sums["other"]), out

    def full_gradient(self, x: FloatArray) -> FloatArray:
        """dU/dx (3N,) N, including the held dofs (reactions)."""
        out = np.zeros(self.supports.column.size)
        for term in self.terms:
            _, g, _ = term.evaluate(x, 1)
            kernels.scatter_full_gradient(g, term.dofs, out)
        return out

    def residual(self, x: FloatArray) -> FloatArray:
        """T^T dU/dx (n,) N."""
        out = np.zeros(self.n_free)
        for term in self.terms:
            _, g, _ = term.evaluate(x, 1)
            kernels.scatter_gradient(g, term.dofs, self.supports.column, self.supports.coef, out)
        return out

    def system(self, x: FloatArray) -> System:
        """Energy, reduced residual and reduced tangent at ``x`` (N, 3) mm."""
        r = np.zeros(self.n_free)
        data = np.zeros(self.indices.size)
        total = 0.0
        sup = self.supports
        for term, slots in zip(self.terms, self.slots, strict=True):
            e, g, h = term.evaluate(x, 2)
            total += kernels.sum_energy(e)
            kernels.scatter_gradient(g, term.dofs, sup.column, sup.coef, r)
            kernels.scatter_tangent(h, term.dofs, sup.coef, slots, data)
        n = self.n_free
        k = sp.csr_matrix((data, self.indices, self.indptr), shape=(n, n))
        return System(total, r, k)


def _term_keys(dofs: IntArray, column: IntArray, n: int) -> IntArray:
    """(P, d, d) int keys row * n + col of the reduced entries of each element, -1 where held."""
    c = column[dofs]  # (P, d)
    rows = c[:, :, None]
    cols = c[:, None, :]
    return np.where((rows >= 0) & (cols >= 0), rows * n + cols, -1).astype(np.int64)


def _slots(keys: IntArray, uniq: IntArray) -> IntArray:
    pos = np.searchsorted(uniq, np.maximum(keys, 0))
    return np.ascontiguousarray(np.where(keys >= 0, pos, -1).astype(np.int64))
