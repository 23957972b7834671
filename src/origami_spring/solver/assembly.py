"""Sparse assembly of the total energy, internal force and tangent stiffness of a model.

Per-element gradients (N, d) and Hessians (N, d, d) from :mod:`.elements` are scattered into a
global vector and a COO matrix that scipy sums into CSR; the dof index arrays are built once.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from origami_spring.solver.elements import BarSet, bar_energy, bar_lengths, dihedral_angles, hinge_energy
from origami_spring.solver.model import BENDING, SpringModel

__all__ = ["Assembler", "EnergyParts"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


@dataclass(frozen=True)
class EnergyParts:
    """Stored energy split by mechanism, mJ (= N mm).

    Attributes
    ----------
    fold_mJ : primary and (RIOS) secondary crease hinges.
    bend_mJ : panel bending hinges.
    stretch_mJ : bars.
    contact_mJ : penalty contact (:mod:`.contact`; 0 when contact is off).
    """

    fold_mJ: float
    bend_mJ: float
    stretch_mJ: float
    contact_mJ: float = 0.0

    @property
    def total_mJ(self) -> float:
        return self.fold_mJ + self.bend_mJ + self.stretch_mJ + self.contact_mJ


def _dofs(nodes: IntArray) -> IntArray:
    """(N, 3 c) dof ids of element node lists (N, c)."""
    return (3 * nodes[:, :, None] + np.arange(3)[None, None, :]).reshape(nodes.shape[0], -1)


@dataclass(frozen=True)
class Assembler:
    """Assembles a :class:`SpringModel`; the bars may be swapped (rest-length ramp while relaxing).

    Attributes
    ----------
    model : SpringModel
    bar_dofs : (B, 6) int; hinge_dofs : (H, 12) int
    slot : (B*36 + H*144,) int, CSR slot of each element-stiffness entry (COO -> CSR map, built once).
    indptr, indices : the CSR pattern of the tangent.
    """

    model: SpringModel
    bar_dofs: IntArray
    hinge_dofs: IntArray
    slot: IntArray
    indptr: IntArray
    indices: IntArray

    @classmethod
    def of(cls, model: SpringModel) -> Assembler:
        bd = _dofs(model.bars.nodes)
        hd = _dofs(model.hinges.nodes)
        rows = np.concatenate([np.repeat(bd, 6, axis=1).ravel(), np.repeat(hd, 12, axis=1).ravel()])
        cols = np.concatenate([np.tile(bd, (1, 6)).ravel(), np.tile(hd, (1, 12)).ravel()])
        n = model.n_dofs
        keys, slot = np.unique(rows.astype(np.int64) * n + cols, return_inverse=True)
        r, c = keys // n, keys % n
        indptr = np.searchsorted(r, np.arange(n + 1)).astype(np.int64)
        return cls(model, bd, hd, slot.astype(np.int64), indptr, c.astype(np.int64))

    def energy(self, x: FloatArray, bars: BarSet | None = None) -> EnergyParts:
        """Energy split of configuration ``x`` (N, 3) mm."""
        b = bar_energy(x, self.model.bars if bars is None else bars, hessian=False)
        h = hinge_energy(x, self.model.hinges, hessian=False)
        bend = self.model.hinge_kind == BENDING
        return EnergyParts(
            fold_mJ=float(h.energy_mJ[~bend].sum()),
            bend_mJ=float(h.energy_mJ[bend].sum()),
            stretch_mJ=float(b.energy_mJ.sum()),
        )

    def total_energy(self, x: FloatArray, bars: BarSet | None = None) -> float:
        """Total stored energy, mJ (energies only: the line search's merit function)."""
        bs = self.model.bars if bars is None else bars
        hs = self.model.hinges
        stretch = bar_lengths(x, bs) - bs.rest_length_mm
        dtheta = dihedral_angles(x, hs.nodes) - hs.rest_angle
        return float(
            0.5 * np.sum(bs.ea_N / bs.rest_length_mm * stretch**2)
            + 0.5 * np.sum(hs.stiffness_per_length * hs.length_mm * dtheta**2)
        )

    def gradient(self, x: FloatArray, bars: BarSet | None = None) -> FloatArray:
        """(3N,) float, N: internal force dU/dx."""
        b = bar_energy(x, self.model.bars if bars is None else bars, hessian=False)
        h = hinge_energy(x, self.model.hinges, hessian=False)
        n = self.model.n_dofs
        return np.asarray(
            np.bincount(self.bar_dofs.ravel(), b.gradient.ravel(), minlength=n)
            + np.bincount(self.hinge_dofs.ravel(), h.gradient.ravel(), minlength=n),
            dtype=np.float64,
        )

    def gradient_and_tangent(
        self, x: FloatArray, bars: BarSet | None = None
    ) -> tuple[float, FloatArray, sp.csr_matrix]:
        """Total energy (mJ), gradient (3N,) N and tangent stiffness (3N, 3N) CSR, N/mm."""
        b = bar_energy(x, self.model.bars if bars is None else bars)
        h = hinge_energy(x, self.model.hinges)
        assert b.hessian is not None and h.hessian is not None
        n = self.model.n_dofs
        g = np.asarray(
            np.bincount(self.bar_dofs.ravel(), b.gradient.ravel(), minlength=n)
            + np.bincount(self.hinge_dofs.ravel(), h.gradient.ravel(), minlength=n),
            dtype=np.float64,
        )
        data = np.concatenate([b.hessian.ravel(), h.hessian.ravel()])
        values = np.bincount(self.slot, data, minlength=self.indices.size)
        k = sp.csr_matrix((values, self.indices, self.indptr), shape=(n, n))
        return float(b.energy_mJ.sum() + h.energy_mJ.sum()), g, k
