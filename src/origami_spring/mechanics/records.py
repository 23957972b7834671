"""JSON-ready records of the mechanics model: ``params``, ``force`` and ``fit`` outputs (Eqs. 6-8, Table S2).

Built here, in the library, so that the CLI, the studio and scripts print the same objects. Numbers
are plain floats; NaN, inf and "not applicable" become None (JSON null), so every record dumps with
``allow_nan=False``.
"""

from __future__ import annotations

import math
from typing import Any

from numpy.typing import ArrayLike

from origami_spring.geometry.design import Design
from origami_spring.geometry.kinematics import check_z
from origami_spring.mechanics.fit import FIT_PARAMETERS, FitResult
from origami_spring.mechanics.model import (
    compression_work_mJ,
    extension_mm,
    force_per_crease_length,
    reduced_energy,
    region,
    stiffness_N_per_mm,
)
from origami_spring.mechanics.params import MechanicsParams, paper_mass_g

__all__ = ["fit_record", "force_records", "json_number", "params_record"]


def json_number(x: float | None) -> float | None:
    """A JSON number, or None for None, NaN and inf."""
    return None if x is None or not math.isfinite(x) else float(x)


def _constants(design: Design, p: MechanicsParams) -> dict[str, Any]:
    """The keys both records start with: type, z~0, k_c (N/mm), k_F, k_B (N/rad)."""
    return {
        "type": design.name,
        "z0": p.z0,
        "k_c_N_per_mm": json_number(p.k_c_N_per_mm),
        "k_F_N_per_rad": json_number(p.k_F_N_per_rad),
        "k_B_N_per_rad": json_number(p.k_B_N_per_rad),
    }


def params_record(design: Design, p: MechanicsParams) -> dict[str, Any]:
    """Model constants of ``design``: z~0, k_c (N/mm), k_F, k_B (N/rad), xi computed and printed, Table S3 mass (g)."""
    return {
        **_constants(design, p),
        "xi_F": {"computed": json_number(p.xi_F), "paper": json_number(p.xi_F_paper)},
        "xi_B": {"computed": json_number(p.xi_B), "paper": json_number(p.xi_B_paper)},
        "angles": p.angles,
        "mass_g_paper": paper_mass_g(design),
        "source": p.source,
    }


def force_records(design: Design, p: MechanicsParams, z: ArrayLike, description: str = "paper") -> list[dict[str, Any]]:
    """One record per z~: force (N), F~ (N/mm, Eq. 8), dF/dz (N/mm), length (mm), energy from z~0 (mJ)."""
    zs = check_z(z)
    ft = force_per_crease_length(design, p, zs, description)
    fn = ft * design.primary_crease_length_mm
    kk = stiffness_N_per_mm(design, p, zs, description)
    ln = extension_mm(design, zs, description)
    reg = region(p, zs)
    # energy from z~0 to each z~: 2 a n n_pr E~(z~), E~ already zero at z~0 (one array operation)
    en = reduced_energy(design, p, zs, description) * design.primary_crease_length_mm
    work = json_number(compression_work_mJ(design, p, description))
    return [
        {
            "type": design.name,
            "z": float(zs[i]),
            "region": str(reg[i]),
            "force_N": json_number(float(fn[i])),
            "force_per_crease_length_N_per_mm": json_number(float(ft[i])),
            "stiffness_N_per_mm": json_number(float(kk[i])),
            "extension_mm": float(ln[i]),
            "energy_mJ": json_number(float(en[i])),
            "compression_work_mJ": work,
            "z0": p.z0,
            "description": description,
        }
        for i in range(zs.size)
    ]


def fit_record(design: Design, res: FitResult, *, residuals: bool = False) -> dict[str, Any]:
    """The fitted constants with standard errors (null: fixed, not applicable or undetermined), RMSE (N)."""
    p = res.params
    rec: dict[str, Any] = {
        **_constants(design, p),
        "xi_F": json_number(p.xi_F),
        "xi_B": json_number(p.xi_B),
        "stderr": {k: json_number(v) for k, v in res.stderr.items()},
        "rmse_N": res.rmse_N,
        "points": res.points,
        "free": list(res.free),
        "fixed": sorted(set(FIT_PARAMETERS) - set(res.free) - ({"k_B"} if design.rigidized else set())),
        "description": res.description,
        "angles": p.angles,
    }
    if residuals:
        rec["residuals_N"] = [float(r) for r in res.residuals_N]
    return rec
