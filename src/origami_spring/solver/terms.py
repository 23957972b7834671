"""Energy terms behind one protocol: a small frozen object with its dof index array and ``evaluate``.

Every term (bars, fold hinges, bending hinges, node-triangle and edge-edge contact, friction or
supports added later) has

* ``group`` : the energy bucket it reports to (``"stretch"``, ``"fold"``, ``"bend"``, ``"contact"``,
  ...; :class:`~origami_spring.solver.assembly.EnergyParts` sums by it),
* ``dofs`` : (P, d) int, the global dof ids (3 node + c) of each of its P elements,
* ``evaluate(x, order) -> (e (P,), g (P, d), H (P, d, d))``: energy mJ, gradient N, Hessian N/mm
  at node coordinates ``x`` (N, 3) mm; ``order`` 0 fills only ``e`` (``g``, ``H`` empty), 1 also ``g``,
  2 all three.

The assembler (:mod:`.assembly`) sums any tuple of terms; nothing downstream dispatches on the
kind of a term. Bars and hinges evaluate through the compiled kernels of :mod:`.kernels`
(their numpy references, finite-difference checked, are in ``tests/element_reference.py``).
A new term is a frozen dataclass with these three members (see docs/solver.md, "adding a term").
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import DTypeLike, NDArray

from origami_spring.solver import kernels
from origami_spring.solver.elements import BarSet, HingeSet
from origami_spring.solver.model import BENDING, SpringModel

__all__ = ["BarTerm", "EnergyTerm", "HingeTerm", "evaluation_buffers", "model_terms", "node_dofs"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
Evaluation = tuple[FloatArray, FloatArray, FloatArray]


@runtime_checkable
class EnergyTerm(Protocol):
    """The protocol every energy term follows (module docstring)."""

    @property
    def group(self) -> str: ...

    @property
    def dofs(self) -> IntArray: ...

    def evaluate(self, x: FloatArray, order: int) -> Evaluation: ...


def node_dofs(nodes: IntArray) -> IntArray:
    """(P, 3 c) dof ids ``3 node + axis`` of element node lists (P, c)."""
    nodes = np.asarray(nodes, dtype=np.int64)
    dofs = 3 * nodes[:, :, None] + np.arange(3)[None, None, :]
    return np.ascontiguousarray(dofs.reshape(nodes.shape[0], 3 * nodes.shape[1]))  # P may be 0


def _store_contiguous(term: object, **dtypes: DTypeLike) -> None:
    """Set the named fields of the frozen ``term`` to C-contiguous arrays of the given dtypes (for the kernels)."""
    for name, dtype in dtypes.items():
        object.__setattr__(term, name, np.ascontiguousarray(getattr(term, name), dtype=dtype))


def evaluation_buffers(p: int, d: int, order: int) -> Evaluation:
    """Uninitialised (e (P,), g (P, d), H (P, d, d)) for ``evaluate`` at ``order`` (g, H of size 0 when not asked)."""
    e = np.empty(p)
    g = np.empty((p if order >= 1 else 0, d))
    h = np.empty((p if order >= 2 else 0, d, d))
    return e, g, h


@dataclass(frozen=True)
class BarTerm:
    """Axial bars ``U = 1/2 (EA/L0)(L - L0)^2`` (Filipov et al. 2017 Eq. 1), compiled kernel.

    Attributes
    ----------
    nodes : (B, 2) int; rest_length_mm : (B,) float, L0 mm; ea_N : (B,) float, EA N.
    group : energy bucket, "stretch".
    dofs : (B, 6) int (derived).
    """

    nodes: IntArray
    rest_length_mm: FloatArray
    ea_N: FloatArray
    group: str = "stretch"
    dofs: IntArray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        _store_contiguous(self, nodes=np.int64, rest_length_mm=np.float64, ea_N=np.float64)
        object.__setattr__(self, "dofs", node_dofs(self.nodes))

    @classmethod
    def of(cls, bars: BarSet) -> BarTerm:
        return cls(bars.nodes, bars.rest_length_mm, bars.ea_N)

    def with_rest_lengths(self, rest_length_mm: FloatArray) -> BarTerm:
        """Same bars (same dofs: the assembler's slot map is reused) with other rest lengths, mm."""
        out = replace(self, rest_length_mm=rest_length_mm)
        object.__setattr__(out, "dofs", self.dofs)  # the same object: the assembler compares dofs by identity
        return out

    def evaluate(self, x: FloatArray, order: int) -> Evaluation:
        e, g, h = evaluation_buffers(self.nodes.shape[0], 6, order)
        kernels.bar_kernel(np.ascontiguousarray(x), self.nodes, self.rest_length_mm, self.ea_N, order, e, g, h)
        return e, g, h


@dataclass(frozen=True)
class HingeTerm:
    """Rotational springs ``U = 1/2 kappa L (theta - theta0)^2`` (Liu & Paulino 2017 Eqs. 3-10).

    Attributes
    ----------
    nodes : (H, 4) int (i, j, k, l), axis j-k; rest_angle : (H,) float, rad;
    stiffness_Nmm_per_rad : (H,) float, kappa L (N mm / rad);
    group : energy bucket ("fold" for creases, "bend" for panel bending).
    dofs : (H, 12) int (derived).
    """

    nodes: IntArray
    rest_angle: FloatArray
    stiffness_Nmm_per_rad: FloatArray
    group: str = "fold"
    dofs: IntArray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        _store_contiguous(self, nodes=np.int64, rest_angle=np.float64, stiffness_Nmm_per_rad=np.float64)
        object.__setattr__(self, "dofs", node_dofs(self.nodes))

    @classmethod
    def of(cls, hinges: HingeSet, mask: NDArray[np.bool_], group: str) -> HingeTerm:
        return cls(
            hinges.nodes[mask],
            hinges.rest_angle[mask],
            hinges.stiffness_per_length[mask] * hinges.length_mm[mask],
            group,
        )

    def evaluate(self, x: FloatArray, order: int) -> Evaluation:
        e, g, h = evaluation_buffers(self.nodes.shape[0], 12, order)
        kernels.hinge_kernel(
            np.ascontiguousarray(x), self.nodes, self.rest_angle, self.stiffness_Nmm_per_rad, order, e, g, h
        )
        return e, g, h


def model_terms(model: SpringModel, bars: BarSet | None = None) -> tuple[BarTerm, HingeTerm, HingeTerm]:
    """The structural terms of a model: bars ("stretch"), crease hinges ("fold"), bending hinges ("bend")."""
    bend = model.hinge_kind == BENDING
    return (
        BarTerm.of(model.bars if bars is None else bars),
        HingeTerm.of(model.hinges, ~bend, "fold"),
        HingeTerm.of(model.hinges, bend, "bend"),
    )
