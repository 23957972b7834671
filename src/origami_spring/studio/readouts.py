"""Numbers and curves shown beside the model: kinematics, and mechanics where Table S2 has the type.

Twist, radius and length come from :func:`~origami_spring.geometry.records.shape_record` and
:func:`~origami_spring.geometry.kinematics.kinematics`; force, stiffness and stored energy from the
mechanics model (Eqs. 6-8) with Table S2's constants, which exist for the six paper types only (other
types show none). All values are finite or ``None`` (JSON without NaN).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from origami_spring.geometry.design import DESCRIPTIONS, Design
from origami_spring.geometry.kinematics import kinematics
from origami_spring.geometry.records import shape_record
from origami_spring.mechanics import energy_mJ, force_N, preset_params, stiffness_N_per_mm
from origami_spring.mechanics.params import TABLE_S2, MechanicsParams

__all__ = ["CURVE_POINTS", "MAX_CURVE_Z", "curves", "state"]

#: Points of the model curves (z~ from 0 to MAX_CURVE_Z).
CURVE_POINTS = 120
#: Right end of the model curves.
MAX_CURVE_Z = 0.95


def _finite(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


def _params(design: Design) -> MechanicsParams | None:
    return preset_params(design) if design.name in TABLE_S2 else None


def state(design: Design, z: float, description: str) -> dict[str, Any]:
    """The readouts at z~: :func:`shape_record` plus ``mechanics`` (N, N/mm, mJ, in ``description``).

    ``mechanics`` is ``None`` for a type outside Table S2; its ``energy_mJ`` is the work stored from
    the free state z~0 to z~ (Eqs. 6-7).
    """
    rec = shape_record(design, z)
    rec["description"] = description
    rec["mass_g"] = design.mass_g
    p = _params(design)
    if p is None:
        rec["mechanics"] = None
        rec["mechanics_note"] = f"no force model: {design.name} is not in Table S2"
    else:
        rec["mechanics"] = {
            "z0": p.z0,
            "force_N": _finite(float(force_N(design, p, z, description)[0])),
            "stiffness_N_per_mm": _finite(float(stiffness_N_per_mm(design, p, z, description)[0])),
            "energy_mJ": _finite(energy_mJ(design, p, p.z0, z, description)),
            "source": p.source,
        }
        rec["mechanics_note"] = p.source
    return rec


def _list(a: np.ndarray) -> list[float | None]:
    return [float(v) if math.isfinite(v) else None for v in np.asarray(a, dtype=float)]


def curves(design: Design) -> dict[str, Any]:
    """Model curves on ``CURVE_POINTS`` z~ in [0, MAX_CURVE_Z]: twist (rad, both descriptions),
    radius (mm), length (mm, both), force (N, both; ``None`` without Table S2)."""
    z = np.linspace(0.0, MAX_CURVE_Z, CURVE_POINTS)
    kin = kinematics(design, z)
    p = _params(design)
    out: dict[str, Any] = {
        "z": _list(z),
        "radius_mm": _list(kin.radius_mm),
        "twist_rad": {d: _list(kin.twist_rad(d)) for d in DESCRIPTIONS},
        "length_mm": {d: _list(kin.length_mm(d)) for d in DESCRIPTIONS},
        "force_N": None if p is None else {d: _list(force_N(design, p, z, d)) for d in DESCRIPTIONS},
    }
    return out
