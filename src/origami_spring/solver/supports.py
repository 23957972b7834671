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
    coef = np.ones((n, 3))
    held = np.zeros((n, 3), dtype=bool)
    held[model.bottom_centre] = True
    held[model.top_centre, : 2 if axial_free else 3] = True
    anchors = [(model.bottom_anchor, model.bottom_centre)]
    if twist == "locked":
        anchors.append((model.top_anchor, model.top_centre))
    for anchor, centre in anchors:
        rho = _anchor_direction(x, anchor, centre)
        coef[anchor, :2] = rho[:2]
        held[anchor, :2] |= rho[:2] == 0.0
    # number the free columns in node order, one per free direction: an anchor's x and y dofs share one (rho)
    opens = ~held
    for anchor, _ in anchors:
        opens[anchor, 1] &= held[anchor, 0]
    column = np.where(held.reshape(-1), -1, np.cumsum(opens) - 1).astype(np.int64)
    flat_coef = np.where(column >= 0, coef.reshape(-1), 0.0)
    return Supports(column, flat_coef, int(opens.sum()), None if axial_free else 3 * model.top_centre + 2, twist)
