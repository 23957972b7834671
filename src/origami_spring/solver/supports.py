"""Eliminated supports of Note S4's loading: ``x = x_ref + T q + e_top w``.

The bottom end facet is held at its centre node (3 dofs) and its rotation about the axis is locked
(its vertex w_0 moves only in the half-plane through the axis); the top end facet's centre node is
moved along the axis (x, y held, z prescribed; free with ``axial_free``, as while relaxing and
under arc-length control). ``twist="free"`` lets the top facet rotate about the axis;
``twist="locked"`` holds its vertex w_0 in its half-plane too (the reaction there is the torque).

Every full dof has at most one free direction component, so T is stored as two arrays: ``column``
(3N,) the reduced column of each full dof (-1 when held) and ``coef`` (3N,) its entry in T. The
reduced tangent ``T^T K T`` is then scattered straight into its CSR pattern (:mod:`.assembly`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from origami_spring.solver.model import SpringModel

__all__ = ["TWIST_MODES", "Supports", "supports"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
TWIST_MODES: tuple[str, ...] = ("free", "locked")


@dataclass(frozen=True)
class Supports:
    """Eliminated constraints.

    Attributes
    ----------
    column : (3N,) int, reduced column of each full dof, -1 when held.
    coef : (3N,) float, T[i, column[i]] (unit direction component), 0 when held.
    n_free : int, number of reduced coordinates q.
    prescribed_dof : int or None, the top centre's z dof (None when it is free: relaxing, arc-length).
    twist : "free" or "locked".
    """

    column: IntArray
    coef: FloatArray
    n_free: int
    prescribed_dof: int | None
    twist: str

    @cached_property
    def basis(self) -> sp.csr_matrix:
        """T (3N, n_free) CSR."""
        rows = np.flatnonzero(self.column >= 0)
        return sp.csr_matrix((self.coef[rows], (rows, self.column[rows])), shape=(self.column.size, self.n_free))

    def expand(self, dq: FloatArray) -> FloatArray:
        """T dq (3N,) from reduced dq (n_free,), mm."""
        out = np.zeros(self.column.size)
        free = self.column >= 0
        out[free] = self.coef[free] * dq[self.column[free]]
        return out

    def reduce(self, g: FloatArray) -> FloatArray:
        """T^T g (n_free,) from a full vector (3N,)."""
        free = self.column >= 0
        return np.bincount(self.column[free], self.coef[free] * g[free], minlength=self.n_free).astype(np.float64)


def _anchor_direction(x: FloatArray, anchor: int, centre: int) -> FloatArray:
    rho = x[anchor] - x[centre]
    rho[2] = 0.0
    return np.asarray(rho / np.linalg.norm(rho))


def supports(model: SpringModel, x: FloatArray, twist: str, *, axial_free: bool = False) -> Supports:
    """The supports of Note S4's loading at configuration ``x`` (N, 3) mm (module docstring)."""
    n = model.n_nodes
    column = np.arange(3 * n, dtype=np.int64).reshape(n, 3)
    coef = np.ones((n, 3))
    held = np.zeros((n, 3), dtype=bool)
    held[model.bottom_centre] = True
    held[model.top_centre, :2] = True
    if not axial_free:
        held[model.top_centre, 2] = True
    anchors = [(model.bottom_anchor, model.bottom_centre)]
    if twist == "locked":
        anchors.append((model.top_anchor, model.top_centre))
    shared = np.zeros((n, 3), dtype=bool)  # the y dof of an anchor shares the x dof's column (rho)
    for anchor, centre in anchors:
        rho = _anchor_direction(x, anchor, centre)
        coef[anchor, :2] = rho[:2]
        shared[anchor, 1] = True
        if rho[0] == 0.0:
            held[anchor, 0] = True
        if rho[1] == 0.0:
            held[anchor, 1] = True
    # number the free columns in node order: one per free direction
    flat_column = np.full(3 * n, -1, dtype=np.int64)
    col = 0
    for node in range(n):
        anchor = shared[node, 1]
        if anchor:  # directions (rho, e_z): x and y dofs on one column
            if not (held[node, 0] and held[node, 1]):
                for c in (0, 1):
                    if not held[node, c]:
                        flat_column[3 * node + c] = col
                col += 1
            if not held[node, 2]:
                flat_column[3 * node + 2] = col
                col += 1
            continue
        for c in range(3):
            if not held[node, c]:
                flat_column[3 * node + c] = col
                col += 1
    del column
    flat_coef = np.where(flat_column >= 0, coef.reshape(-1), 0.0)
    return Supports(flat_column, flat_coef, col, None if axial_free else 3 * model.top_centre + 2, twist)
