"""The contact pairs as energy terms (:mod:`origami_spring.solver.terms` protocol), compiled kernels.

A term holds the pairs of one kind of the active set (values: a later rebuild makes new terms) and
evaluates them through :mod:`.kernels`; group ``"contact"``. A term with a :class:`LiveWatch` holds pairs
left out of the tangent pattern (far from contact when the set was split, :meth:`.ActiveSet.split`): it
gives energies and gradients only, and its watch records which of its pairs had energy at its last
evaluation, so the path follower can move them into the pattern before their Hessian is needed.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from origami_spring.solver.contact import kernels
from origami_spring.solver.contact.laws import ContactLaw, barrier_step_cap
from origami_spring.solver.terms import Evaluation, evaluation_buffers, node_dofs

__all__ = ["EdgeEdgeTerm", "LiveWatch", "NodeTriangleTerm"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


_NO_ROWS = np.zeros(0, dtype=np.int64)
_NO_HESSIAN = np.zeros((0, 12, 12))


@dataclass
class LiveWatch:
    """What a term left out of the tangent saw at its last evaluation: ``rows`` (L,) int, its pairs with
    energy there (module docstring; mutable, owned by the path problem that made the term)."""

    rows: IntArray = field(default_factory=lambda: _NO_ROWS)


@dataclass(frozen=True)
class _PairTerm:
    """Shared fields of the two pair terms: pairs (P, 4) int, side (P,) float +-1, the law, and ``watch`` (None:
    the pairs are in the tangent; else their Hessians are not, module docstring); :attr:`dofs` (P, 12)."""

    pairs: IntArray
    side: FloatArray
    law: ContactLaw
    group: str = "contact"
    watch: LiveWatch | None = field(default=None, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "pairs", np.ascontiguousarray(np.reshape(self.pairs, (-1, 4)), dtype=np.int64))
        object.__setattr__(self, "side", np.ascontiguousarray(self.side, dtype=np.float64))

    @cached_property
    def dofs(self) -> IntArray:
        """(P, 12) int, the dof ids of the pairs' nodes; made on first use (one array per term: the assembler
        keys its slot maps on it), never for a term that is only evaluated (the active set's filters)."""
        return node_dofs(self.pairs)

    @property
    def in_tangent(self) -> bool:
        """False for a term whose Hessians are left out of the tangent (``watch`` set): the assembler gives
        it no pattern entries."""
        return self.watch is None

    def evaluate(self, x: FloatArray, order: int) -> Evaluation:
        e, g, h = evaluation_buffers(self.pairs.shape[0], 12, order)
        self._kernel(x, order, e, g, h, _NO_ROWS)
        if self.watch is not None:
            self.watch.rows = np.flatnonzero(e != 0.0)
        return e, g, h

    def evaluate_live(self, x: FloatArray, order: int) -> tuple[FloatArray, IntArray, FloatArray, FloatArray]:
        """Energy (P,) mJ and the derivatives of the pairs with energy only: their indices rows (L,), gradient
        (L, 12) N and Hessian (L, 12, 12) N/mm (order 2; else (0, 12, 12)) — the others' are exact zeros.
        A term out of the tangent (``watch`` set) gives no Hessian rows and records its live pairs."""
        if self.watch is not None:
            order = min(order, 1)
        e, g, h = evaluation_buffers(self.pairs.shape[0], 12, order)
        rows = np.empty(self.pairs.shape[0] if order >= 1 else 0, dtype=np.int64)
        live = self._kernel(x, order, e, g, h, rows)
        if self.watch is not None:
            with_energy = np.flatnonzero(e != 0.0)
            self.watch.rows = np.union1d(with_energy, rows[:live]) if live else with_energy
            return e, rows[:live], g[:live], _NO_HESSIAN
        return e, rows[:live], g[:live], h[:live]

    def _kernel(self, x: FloatArray, order: int, e: FloatArray, g: FloatArray, h: FloatArray, rows: IntArray) -> int:
        raise NotImplementedError

    def step_cap(self, x: FloatArray, dx: FloatArray) -> float:
        """With a barrier law, the step length cap of :func:`.laws.barrier_step_cap` for these pairs; else 1."""
        if not self.law.barrier:
            return 1.0
        return barrier_step_cap(x, dx, self.pairs, self.side, self.law, edges=isinstance(self, EdgeEdgeTerm))


@dataclass(frozen=True)
class NodeTriangleTerm(_PairTerm):
    """Node-triangle pairs, rows (node, a, b, c) (:mod:`.laws`, kernel :func:`.kernels.node_triangle_kernel`,
    or :func:`.kernels.node_triangle_barrier_kernel` when ``law.barrier``)."""

    def _kernel(self, x: FloatArray, order: int, e: FloatArray, g: FloatArray, h: FloatArray, rows: IntArray) -> int:
        law = self.law
        kernel = kernels.node_triangle_barrier_kernel if law.barrier else kernels.node_triangle_kernel
        xc = np.ascontiguousarray(x)
        return int(kernel(xc, self.pairs, self.side, law.d0_mm, law.stiffness_N_per_mm, law.fade, order, e, g, h, rows))


@dataclass(frozen=True)
class EdgeEdgeTerm(_PairTerm):
    """Edge-edge pairs, rows (p0, p1, q0, q1) (:mod:`.laws`, kernel :func:`.kernels.edge_edge_kernel`,
    or :func:`.kernels.edge_edge_barrier_kernel` when ``law.barrier``)."""

    def _kernel(self, x: FloatArray, order: int, e: FloatArray, g: FloatArray, h: FloatArray, rows: IntArray) -> int:
        law = self.law
        kernel = kernels.edge_edge_barrier_kernel if law.barrier else kernels.edge_edge_kernel
        k, xc = law.stiffness_N_per_mm, np.ascontiguousarray(x)
        return int(kernel(xc, self.pairs, self.side, law.d0_mm, k, law.fade, law.parallel, order, e, g, h, rows))
