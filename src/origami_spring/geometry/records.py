"""Tabular views of a design's state: the ``shape`` JSON record and the ``curve`` CSV columns.

Both are built from :func:`~origami_spring.geometry.kinematics.kinematics` and
:func:`~origami_spring.geometry.folded.folding_angles`; nothing here re-derives geometry. The
``curve`` CSV is these columns followed by the force columns,
:func:`origami_spring.mechanics.columns.curve_columns`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from origami_spring.errors import invalid
from origami_spring.geometry.design import Design, check_design
from origami_spring.geometry.folded import folding_angles
from origami_spring.geometry.kinematics import DESCRIPTIONS, check_z, kinematics

__all__ = ["SHAPE_SCALARS", "geometry_columns", "shape_record"]

Columns = dict[str, NDArray[np.float64]]

#: The per-z~ quantities ``shape_record`` gives as plain numbers after ``z`` (angles rad, radius mm).
SHAPE_SCALARS: tuple[str, ...] = (
    "phi_rad",
    "phi_prime_rad",
    "radius_mm",
    "alpha_rad",
    "beta_rad",
    "omega1_rad",
    "omega1_dihedral_rad",
    "omega_b_rad",
    "omega2_rad",
)


def geometry_columns(design: Design, z: ArrayLike) -> Columns:
    """Every geometric per-z~ quantity as named columns of shape (m,); angles rad, lengths mm."""
    design = check_design(design)
    zz = check_z(z)
    kin = kinematics(design, zz)
    ang = folding_angles(design, zz)
    return {
        "z": kin.z,
        "phi_rad": kin.phi,
        "phi_prime_rad": kin.phi_prime,
        "radius_mm": kin.radius_mm,
        "r_over_r0": kin.radius_mm / design.r0_mm,
        "alpha_rad": kin.alpha,
        "beta_rad": kin.beta,
        "omega1_rad": ang.omega1,
        "omega1_dihedral_rad": ang.omega1_dihedral,
        "omega_b_rad": ang.omega_b,
        "omega2_rad": ang.omega2,
        "twist_per_cell_rad_paper": kin.twist_per_cell_paper,
        "twist_per_cell_rad_geometric": kin.twist_per_cell_geometric,
        "twist_rad_paper": kin.twist_paper,
        "twist_rad_geometric": kin.twist_geometric,
        "length_mm_paper": kin.length_paper_mm,
        "length_mm_geometric": kin.length_geometric_mm,
    }


def shape_record(design: Design, z: float) -> dict[str, Any]:
    """The ``origami-spring shape --json`` object at one z~ (angles rad, lengths mm).

    ``twist_per_cell_rad``, ``twist_rad``, ``length_mm`` and ``lambda`` are objects
    ``{"paper": ..., "geometric": ...}`` (ERRATA 5-6); ``lambda_source`` says whether the paper
    value is Table S1's or, for k outside 2-4, the geometric fallback.
    """
    design = check_design(design)
    zz = check_z(z)
    if zz.size != 1:
        raise invalid("z", zz.tolist(), "a single extension ratio z~ in [0, 1)")
    kin = kinematics(design, zz)
    c = {name: float(v[0]) for name, v in geometry_columns(design, zz).items()}
    return {
        "type": design.name,
        "sides": design.sides,
        "ribbons": design.ribbons,
        "rigidized": design.rigidized,
        "r0_mm": design.r0_mm,
        "side_mm": design.side_mm,
        "cells": design.cells,
        "z": c["z"],
        **{name: c[name] for name in SHAPE_SCALARS},
        "twist_per_cell_rad": {d: c[f"twist_per_cell_rad_{d}"] for d in DESCRIPTIONS},
        "twist_rad": {d: c[f"twist_rad_{d}"] for d in DESCRIPTIONS},
        "length_mm": {d: c[f"length_mm_{d}"] for d in DESCRIPTIONS},
        "lambda": {"paper": kin.lambda_paper, "geometric": kin.lambda_geometric},
        "lambda_source": "Table S1"
        if kin.lambda_source == "paper"
        else "geometric (not given by the paper for this k)",
        "l_f_mm": design.l_f_mm,
    }
