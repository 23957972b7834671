"""One assembler for any tuple of energy terms, straight into the reduced CSR pattern.

The reduced system of supports ``x = x_ref + T q`` (:mod:`.supports`) is ``r = T^T dU/dx`` and
``K = T^T (d2U/dx2) T``. The CSR pattern of K (every element's dof pairs, plus the diagonal) and,
for each term, a slot map (P, d, d) -> CSR data index (-1 where a held dof is involved) are built
once (:meth:`Assembler.build`); each evaluation then runs the terms' kernels and one compiled
scatter per term (:func:`.kernels.scatter_system`; a contact term hands over only its pairs with
energy). Terms whose dof arrays are unchanged (a rest-length ramp) keep their slot map
(:meth:`Assembler.with_terms`); a contact active set that changes merges its pairs into the kept
structural pattern (a value, no cache). A term with ``in_tangent`` False (contact pairs far from contact,
:mod:`.contact.terms`) adds energy and gradient only: it takes no pattern entries.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from origami_spring.solver import kernels
from origami_spring.solver.linear import Pattern
from origami_spring.solver.supports import Supports
from origami_spring.solver.terms import EnergyTerm

__all__ = ["ENERGY_GROUPS", "Assembler", "EnergyParts", "Evaluation", "System"]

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
    tangent_data : (nnz,) float, the CSR values of T^T K T on the assembler's :attr:`Assembler.pattern`, N/mm.
    evaluation : the energy split and full gradient at the same configuration.
    """

    energy_mJ: float
    residual: FloatArray
    tangent_data: FloatArray
    evaluation: Evaluation

    @cached_property
    def tangent(self) -> sp.csr_matrix:
        """(n, n) CSR T^T K T, N/mm (built on first use; the solvers take :attr:`tangent_data`)."""
        return self.evaluation.assembler.pattern.matrix(self.tangent_data)


@dataclass(frozen=True)
class Evaluation:
    """What a converged point records of its energy terms, from the assembler that evaluated them.

    Attributes
    ----------
    assembler : the :class:`Assembler` whose terms were evaluated.
    x : (N, 3) float, the configuration, mm.
    parts : EnergyParts, the energy split, mJ.
    full_gradient : (3N,) float, dU/dx including the held dofs (reactions), N.
    energy_mJ : float, the total energy summed term by term (exactly :meth:`Assembler.energy` at ``x``).
    """

    assembler: Assembler
    x: FloatArray
    parts: EnergyParts
    full_gradient: FloatArray
    energy_mJ: float


@dataclass(frozen=True)
class _Base:
    """The CSR pattern of the diagonal plus the terms with dof arrays ``dofs`` (kept by identity).

    Attributes
    ----------
    dofs : tuple of (P, d) int, the terms' dof arrays.
    keys : (nnz,) int, sorted keys row * n + col of the pattern's entries.
    pattern : the pattern as in :class:`Assembler`.
    slots : tuple of (P, d, d) int per dof array, CSR data index (-1 held).
    """

    dofs: tuple[IntArray, ...]
    keys: IntArray
    pattern: Pattern
    slots: tuple[IntArray, ...]

    @classmethod
    def of(cls, dofs: tuple[IntArray, ...], supports: Supports) -> _Base:
        n = supports.n_free
        keys = [np.arange(n, dtype=np.int64) * (n + 1)]  # the diagonal is always in the pattern
        term_keys = [_term_keys(d, supports.column, n) for d in dofs]
        keys.extend(k.ravel() for k in term_keys)
        allk = np.concatenate(keys)
        uniq = _sorted_unique(allk[allk >= 0])
        return cls(dofs, uniq, _pattern(uniq, n), tuple(_slots(k, uniq) for k in term_keys))


@dataclass(frozen=True)
class Assembler:
    """Sums ``terms`` under ``supports`` (module docstring).

    Attributes
    ----------
    terms : tuple of EnergyTerm.
    supports : Supports.
    pattern : the reduced tangent's CSR :class:`.linear.Pattern` (sorted columns; int32 arrays below 2^31
        entries, scipy's own index type, so a matrix on it is built without converting them).
    slots : tuple of (P, d, d) int per term, CSR data index of each element-Hessian entry (-1 held).
    base : the structural pattern :meth:`with_terms` merges new terms into (None: evaluation only).
    """

    terms: tuple[EnergyTerm, ...]
    supports: Supports
    pattern: Pattern
    slots: tuple[IntArray, ...]
    base: _Base | None = None

    @classmethod
    def build(cls, terms: tuple[EnergyTerm, ...], supports: Supports) -> Assembler:
        inside = tuple(t for t in terms if _in_tangent(t))
        base = _Base.of(tuple(t.dofs for t in inside), supports)
        asm = cls(inside, supports, base.pattern, base.slots, base)
        return asm if len(inside) == len(terms) else asm.with_terms(tuple(terms))

    def with_terms(self, terms: tuple[EnergyTerm, ...]) -> Assembler:
        """Same supports, other terms: slot maps are kept for terms whose ``dofs`` array is the same object
        (e.g. bars with ramped rest lengths). Terms with new ``dofs`` (a contact active set) are merged into
        the kept structural pattern (the terms whose ``dofs`` are unchanged since the last full build), so the
        pattern is exactly that of :meth:`build` without sorting every structural entry again. When the terms in
        the tangent have the dof arrays of this assembler's (only terms out of it changed) its pattern and slot
        maps are kept."""
        if len(terms) == len(self.terms) and all(a.dofs is b.dofs for a, b in zip(terms, self.terms, strict=True)):
            return Assembler(tuple(terms), self.supports, self.pattern, self.slots, self.base)
        base = self.base
        if base is None:
            return Assembler.build(tuple(terms), self.supports)
        kept = {id(t.dofs): slots for t, slots in zip(self.terms, self.slots, strict=True) if _in_tangent(t)}
        in_tangent = [t for t in terms if _in_tangent(t)]
        if len(in_tangent) == len(kept) and all(id(t.dofs) in kept for t in in_tangent):
            # the same dof arrays in the tangent (contact pairs far from contact changed only): the same pattern
            slots = tuple(kept[id(t.dofs)] if _in_tangent(t) else _no_slots(t) for t in terms)
            return Assembler(tuple(terms), self.supports, self.pattern, slots, base)
        where = {id(d): i for i, d in enumerate(base.dofs)}
        matched = [where.get(id(t.dofs), -1) for t in terms]
        if set(matched) - {-1} != set(range(len(base.dofs))):
            # a structural term left: the structural pattern is rebuilt from the terms still present
            base = _Base.of(tuple(t.dofs for t, m in zip(terms, matched, strict=True) if m >= 0), self.supports)
            where = {id(d): i for i, d in enumerate(base.dofs)}
            matched = [where.get(id(t.dofs), -1) for t in terms]
        # a term out of the tangent (contact pairs far from contact) gets no pattern entries and no slots
        outside = {i: _no_slots(t) for i, t in enumerate(terms) if not _in_tangent(t)}
        extra = [i for i, m in enumerate(matched) if m < 0 and i not in outside]
        if not extra:
            slots = tuple(outside[i] if i in outside else base.slots[m] for i, m in enumerate(matched))
            return Assembler(tuple(terms), self.supports, base.pattern, slots, base)
        n = self.n_free
        sup = self.supports
        # each new term's distinct keys (deduplicated per node pair first) and where its entries take them
        distinct = [_distinct_keys(terms[i].dofs, sup.column, n) for i in extra]
        uk = _sorted_unique(np.concatenate([d[0] for d in distinct]))  # sorted runs: a merge
        keys, slot_of, remap, added = kernels.merge_keys(base.keys, uk)
        if added == 0:
            keys, pattern = base.keys, base.pattern
            kept = {m: base.slots[m] for m in set(matched) - {-1}}
        else:
            pattern = _pattern(keys, n)
            kept = {m: kernels.remap_slots(base.slots[m], remap) for m in set(matched) - {-1}}
        new_slots = {
            i: np.ascontiguousarray(slot_of[kernels.subset_positions(d_keys, uk)][d_inv])
            for i, (d_keys, d_inv) in zip(extra, distinct, strict=True)
        }
        slots = tuple(
            kept[m] if m >= 0 else outside[i] if i in outside else new_slots[i] for i, m in enumerate(matched)
        )
        return Assembler(tuple(terms), sup, pattern, slots, base)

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

    def step_cap(self, x: FloatArray, dx: FloatArray) -> float:
        """Largest step length in (0, 1] along ``dx`` (N, 3) mm the terms allow from ``x``: the smallest
        ``term.step_cap(x, dx)`` of the terms that have one (a barrier's, from its gaps), else 1."""
        cap = 1.0
        for term in self.terms:
            limit = getattr(term, "step_cap", None)
            if limit is not None:
                cap = min(cap, float(limit(x, dx)))
        return cap

    def evaluate(self, x: FloatArray) -> Evaluation:
        """The :class:`Evaluation` at ``x`` (N, 3) mm (energy split by the terms' groups, mJ, and
        :meth:`full_gradient`) from one order-1 evaluation of each term."""
        return self._assemble(x, 1)[2]

    def full_gradient(self, x: FloatArray) -> FloatArray:
        """dU/dx (3N,) N, including the held dofs (reactions)."""
        return self.evaluate(x).full_gradient

    def system(self, x: FloatArray) -> System:
        """Energy, reduced residual and reduced tangent at ``x`` (N, 3) mm, with its :class:`Evaluation`."""
        r, data, ev = self._assemble(x, 2)
        return System(ev.energy_mJ, r, data, ev)

    def _assemble(self, x: FloatArray, order: int) -> tuple[FloatArray, FloatArray, Evaluation]:
        """Reduced residual (n,) N, tangent CSR data (nnz,) N/mm (zeros at order 1) and the Evaluation at
        ``x``: each term evaluated at ``order`` and scattered in one compiled pass
        (:func:`.kernels.scatter_system`)."""
        sup = self.supports
        r = np.zeros(self.n_free)
        data = np.zeros(self.pattern.indices.size if order >= 2 else 0)
        full = np.zeros(sup.column.size)
        sums = dict.fromkeys((*ENERGY_GROUPS, "other"), 0.0)
        total = 0.0
        for term, slots in zip(self.terms, self.slots, strict=True):
            e, rows, g, h = _evaluate(term, x, order)
            energy = kernels.scatter_system(e, g, h, rows, term.dofs, sup.column, sup.coef, slots, r, full, data)
            total += energy
            sums[term.group if term.group in sums else "other"] += energy
        return r, data, Evaluation(self, x, _parts(sums), full, total)

    @property
    def indptr(self) -> NDArray[np.integer]:
        """(n + 1,) int, the pattern's row pointers."""
        return self.pattern.indptr

    @property
    def indices(self) -> NDArray[np.integer]:
        """(nnz,) int, the pattern's column indices."""
        return self.pattern.indices


_ALL_ROWS = np.zeros(0, dtype=np.int64)


def _parts(sums: dict[str, float]) -> EnergyParts:
    return EnergyParts(sums["fold"], sums["bend"], sums["stretch"], sums["contact"], sums["other"])


def _evaluate(term: EnergyTerm, x: FloatArray, order: int) -> tuple[FloatArray, IntArray, FloatArray, FloatArray]:
    """``term.evaluate`` with the derivative rows' element indices (size 0: row l is element l); a term with
    ``evaluate_live`` (the contact pairs) gives the derivatives of its elements with energy only."""
    live = getattr(term, "evaluate_live", None)
    if live is not None:
        return live(x, order)
    e, g, h = term.evaluate(x, order)
    return e, _ALL_ROWS, g, h


def _in_tangent(term: EnergyTerm) -> bool:
    """False for a term whose Hessians are left out of the tangent (``in_tangent`` False: contact pairs far
    from contact, :mod:`.contact.terms`): it takes no pattern entries."""
    return bool(getattr(term, "in_tangent", True))


def _sorted_unique(keys: IntArray) -> IntArray:
    """The distinct values of ``keys`` (K,) int, sorted: ``np.unique`` by a stable sort (a merge of sorted runs, such
    as the terms' distinct keys concatenated) and a mask: far faster than its hashing at these sizes."""
    if keys.size == 0:
        return keys.astype(np.int64)
    ordered = np.sort(keys, kind="stable")
    first = np.empty(ordered.size, dtype=bool)
    first[0] = True
    np.not_equal(ordered[1:], ordered[:-1], out=first[1:])
    return np.asarray(np.compress(first, ordered), dtype=np.int64)  # = ordered[first], about twice as fast


def _no_slots(term: EnergyTerm) -> IntArray:
    """The empty slot map (0, d, d) of a term out of the tangent."""
    d = term.dofs.shape[1]
    return np.zeros((0, d, d), dtype=np.int64)


def _term_keys(dofs: IntArray, column: IntArray, n: int) -> IntArray:
    """(P, d, d) int keys row * n + col of the reduced entries of each element, -1 where held."""
    c = column[dofs]  # (P, d)
    rows = c[:, :, None]
    cols = c[:, None, :]
    return np.where((rows >= 0) & (cols >= 0), rows * n + cols, -1).astype(np.int64)


def _distinct_keys(dofs: IntArray, column: IntArray, n: int) -> tuple[IntArray, IntArray]:
    """The distinct keys (K,) of a term's reduced entries (:func:`_term_keys`, -1 held) and the index
    (P, d, d) of each entry among them. Dofs in node blocks ``3 node + (0, 1, 2)`` (contact pairs) go through
    the compiled hash tables of :func:`.kernels.block_keys` (node pairs first, then their 3 x 3 keys; only the
    K distinct keys are sorted)."""
    p, d = dofs.shape
    nodes = dofs[:, 0::3] // 3 if d % 3 == 0 else None
    if nodes is None or p == 0 or not np.array_equal(dofs, (3 * nodes[:, :, None] + np.arange(3)).reshape(p, d)):
        keys, inv = np.unique(_term_keys(dofs, column, n), return_inverse=True)
        return keys, inv.reshape(p, d, d)
    found, pair_id, block_id = kernels.block_keys(np.ascontiguousarray(nodes), column, n)
    order = np.argsort(found)
    rank = np.empty(found.size, dtype=np.int64)
    rank[order] = np.arange(found.size, dtype=np.int64)
    return found[order], kernels.block_inverse(pair_id, block_id, rank)


def _slots(keys: IntArray, uniq: IntArray) -> IntArray:
    pos = np.searchsorted(uniq, np.maximum(keys, 0))
    return np.ascontiguousarray(np.where(keys >= 0, pos, -1).astype(np.int64))


def _pattern(keys: IntArray, n: int) -> Pattern:
    """The CSR pattern of sorted ``keys`` (int32 arrays below 2^31 entries, else int64)."""
    index = np.dtype(np.int32 if keys.size < np.iinfo(np.int32).max else np.int64)
    indptr, indices = np.empty(n + 1, dtype=index), np.empty(keys.size, dtype=index)
    kernels.fill_pattern(keys, n, indptr, indices)
    return Pattern(indptr, indices, n)
