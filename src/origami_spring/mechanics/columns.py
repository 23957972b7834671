"""The ``origami-spring curve`` columns: the geometry's, then the forces of the model.

Types of Table S2 use its preset constants. The unsuffixed columns are in the ``paper`` description
(z = lambda l_f z~ with Table S1's lambda, the one Table S2 was fitted with); F = dE/dz depends on the
length scale, so the same columns in the ``geometric`` description (lattice lambda, same z~ and z~0)
follow with the suffix ``_geometric``. For other types the paper has
no z~0, k_c, k_F or k_B, so the columns are NaN (written as empty CSV cells) rather than invented;
``origami-spring force TYPE --z0 ... --k-c ... --k-f ...`` computes them from given constants.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from origami_spring.geometry.design import Design, check_design
from origami_spring.geometry.kinematics import check_z
from origami_spring.geometry.records import geometry_columns
from origami_spring.mechanics.model import force_per_crease_length, stiffness_N_per_mm
from origami_spring.mechanics.params import TABLE_S2, preset_params

__all__ = ["FORCE_COLUMNS", "curve_columns", "force_columns"]

#: Column names added to the curve CSV.
FORCE_COLUMNS: tuple[str, ...] = (
    "force_N",
    "force_per_crease_length_N_per_mm",
    "stiffness_N_per_mm",
    "force_N_geometric",
    "stiffness_N_per_mm_geometric",
)


def force_columns(design: Design, z: NDArray[np.float64]) -> dict[str, NDArray[np.float64]]:
    """``force_N`` (N), ``force_per_crease_length_N_per_mm`` (N/mm), ``stiffness_N_per_mm`` (N/mm), (m,) each.

    Paper description; ``force_N_geometric`` and ``stiffness_N_per_mm_geometric`` in the geometric one.
    """
    if design.name not in TABLE_S2:
        return dict.fromkeys(FORCE_COLUMNS, np.full(np.shape(z), np.nan))
    p = preset_params(design)
    ft = force_per_crease_length(design, p, z)
    ft_geo = force_per_crease_length(design, p, z, "geometric")
    return {
        "force_N": ft * design.primary_crease_length_mm,
        "force_per_crease_length_N_per_mm": ft,
        "stiffness_N_per_mm": stiffness_N_per_mm(design, p, z),
        "force_N_geometric": ft_geo * design.primary_crease_length_mm,
        "stiffness_N_per_mm_geometric": stiffness_N_per_mm(design, p, z, "geometric"),
    }


def curve_columns(design: Design, z: ArrayLike) -> dict[str, NDArray[np.float64]]:
    """Every per-z~ quantity of the ``curve`` CSV, (m,) each: :func:`geometry_columns` then :data:`FORCE_COLUMNS`."""
    design = check_design(design)
    zz = check_z(z)
    return {**geometry_columns(design, zz), **force_columns(design, zz)}
