"""Mechanics of IOS/RIOS: the force-extension model (Eqs. 6-8), Table S2, and curve fitting.

Modules: :mod:`.geometry` (A1 ... C2 and the energy's angle terms from the folded geometry),
:mod:`.params` (Table S2/S3 presets, xi from z~0), :mod:`.model` (force, stiffness, energy),
:mod:`.fit` (least-squares fits of measured curves), :mod:`.columns` (the columns of
``origami-spring curve``: geometry and forces).
"""

from __future__ import annotations

from origami_spring.mechanics.columns import FORCE_COLUMNS, curve_columns, force_columns
from origami_spring.mechanics.fit import FIT_PARAMETERS, FitResult, fit_curve, read_curve_csv
from origami_spring.mechanics.geometry import (
    ANGLE_MODELS,
    Coefficients,
    ShapeTerms,
    coefficients,
    diagonal_crease_length_mm,
    shape_terms,
)
from origami_spring.mechanics.model import (
    DESCRIPTIONS,
    compression_work_mJ,
    energy_mJ,
    extension_mm,
    force_N,
    force_per_crease_length,
    length_scale_mm,
    reduced_energy,
    region,
    stiffness_N_per_mm,
)
from origami_spring.mechanics.params import (
    TABLE_S2,
    TABLE_S3_MASS_G,
    MechanicsParams,
    paper_mass_g,
    params_for,
    preset_params,
    xi_from_z0,
)

__all__ = [
    "ANGLE_MODELS",
    "DESCRIPTIONS",
    "FIT_PARAMETERS",
    "FORCE_COLUMNS",
    "TABLE_S2",
    "TABLE_S3_MASS_G",
    "Coefficients",
    "FitResult",
    "MechanicsParams",
    "ShapeTerms",
    "coefficients",
    "compression_work_mJ",
    "curve_columns",
    "diagonal_crease_length_mm",
    "energy_mJ",
    "extension_mm",
    "fit_curve",
    "force_N",
    "force_columns",
    "force_per_crease_length",
    "length_scale_mm",
    "paper_mass_g",
    "params_for",
    "preset_params",
    "read_curve_csv",
    "reduced_energy",
    "region",
    "shape_terms",
    "stiffness_N_per_mm",
    "xi_from_z0",
]
