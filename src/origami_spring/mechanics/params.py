"""Mechanical parameters: Table S2 presets, Table S3 masses, and the exponents xi from z~0.

The exponents follow from the free state, F~(z~0) = 0 (text after Eq. 8, ERRATA 10)::

    xi_F(IOS)  = -A1(z~0) / A2(z~0)
    xi_B(IOS)  = -B1(z~0) / B2(z~0)
    xi_F(RIOS) = -(A1(z~0) + C1(z~0)) / (A2(z~0) + C2(z~0))

The model always uses the computed exponents (so the force is continuous at z~0); the printed
Table S2 values are kept beside them in ``xi_F_paper`` / ``xi_B_paper``. Seven of the nine
printed values reproduce from the printed z~0; RIOS-4 and RIOS-6 xi_F do not (docs/mechanics.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from origami_spring.errors import invalid
from origami_spring.geometry.design import Design
from origami_spring.mechanics.geometry import AngleModel, check_angle_model, coefficients
from origami_spring.ranges import CONSTANT_RANGE, Z0_RANGE, check_number

__all__ = [
    "TABLE_S2",
    "TABLE_S3_MASS_G",
    "MechanicsParams",
    "as_design",
    "paper_mass_g",
    "params_for",
    "preset_params",
    "xi_from_z0",
    "xi_from_z0_array",
]


@dataclass(frozen=True)
class _TableS2Row:
    z0: float
    xi_F: float
    xi_B: float | None
    k_c: float
    k_F: float
    k_B: float | None


#: Table S2 as printed (z~0, xi_F, xi_B, k_c N/mm, k_F N/rad, k_B N/rad); r0 = 10 mm, n = 8.
TABLE_S2: dict[str, _TableS2Row] = {
    "IOS-4": _TableS2Row(0.242, -2.031, -2.062, 0.013, 2.045, 1.363),
    "RIOS-4": _TableS2Row(0.385, -2.110, None, 0.009, 0.4508, None),
    "IOS-6": _TableS2Row(0.241, -2.030, -1.997, 0.016, 3.091, 1.476),
    "RIOS-6": _TableS2Row(0.319, -2.081, None, 0.012, 1.092, None),
    "IOS-8": _TableS2Row(0.239, -2.030, -1.942, 0.020, 4.577, 1.488),
    "RIOS-8": _TableS2Row(0.302, -2.080, None, 0.015, 1.100, None),
}

#: Table S3: mass of the paper's springs (r0 = 10 mm, n = 8), g; IOS and RIOS share a value.
TABLE_S3_MASS_G: dict[str, float] = {
    "IOS-4": 0.398,
    "RIOS-4": 0.398,
    "IOS-6": 0.795,
    "RIOS-6": 0.795,
    "IOS-8": 1.075,
    "RIOS-8": 1.075,
    "POS": 0.198,
}


@dataclass(frozen=True)
class MechanicsParams:
    """Constants of the force-extension model (Eqs. 6-8, Table S2).

    Attributes
    ----------
    z0 : float
        Free extension ratio z~0 in (0, 1), dimensionless.
    k_c_N_per_mm : float
        Compression constant of Eq. (6), N/mm (F~ in N/mm per unit z~); NaN when unknown.
    k_F_N_per_rad, k_B_N_per_rad : float or None
        Crease-folding and facet-buckling constants of Eq. (7), N/rad. ``k_B`` is None for RIOS
        (no buckling energy); either is None when unknown (the tension force is then NaN).
    xi_F, xi_B : float or None
        Exponents computed from z~0 (ERRATA 10); ``xi_B`` None for RIOS.
    xi_F_paper, xi_B_paper : float or None
        Table S2's printed exponents (None for types not in the paper / not applicable).
    source : str
        Where the numbers come from.
    angles : "paper" | "dihedral"
        Folding angles used (default ``paper``: omega1 = phi + phi', as the paper's model).
    """

    z0: float
    k_c_N_per_mm: float
    k_F_N_per_rad: float | None
    k_B_N_per_rad: float | None
    xi_F: float | None
    xi_B: float | None
    xi_F_paper: float | None
    xi_B_paper: float | None
    source: str
    angles: AngleModel = "paper"


def as_design(design: Design | str) -> Design:
    """A :class:`Design` from a design or a type name (r0 = 10 mm, n = 8, the paper's springs)."""
    if isinstance(design, Design):
        return design
    if not isinstance(design, str):
        raise invalid("design", design, "a Design or a type name such as 'IOS-4'")
    return Design.from_type(design)


def xi_from_z0(design: Design | str, z0: float, angles: str = "paper") -> tuple[float, float | None]:
    """Exponents ``(xi_F, xi_B)`` from F~(z~0) = 0 (Eq. 8, ERRATA 10); xi_B None for RIOS."""
    d = as_design(design)
    check_number("z0", z0, Z0_RANGE, "a free extension ratio z~0")
    xi_f, xi_b = xi_from_z0_array(d, np.array([float(z0)]), angles)
    return float(xi_f[0]), None if xi_b is None else float(xi_b[0])


def xi_from_z0_array(
    design: Design, z0: NDArray[np.float64], angles: str = "paper"
) -> tuple[NDArray[np.float64], NDArray[np.float64] | None]:
    """:func:`xi_from_z0` at m free states: ``z0`` (m,) in (0, 1) -> ``(xi_F, xi_B)`` (m,) each, xi_B None for RIOS."""
    c = coefficients(design, z0, angles)
    if design.rigidized:
        return -(c.A1 + c.C1) / (c.A2 + c.C2), None
    return -c.A1 / c.A2, -c.B1 / c.B2


def _check_constant(name: str, value: float | None) -> None:
    if value is not None:
        v = check_number(name, value, CONSTANT_RANGE, "a model constant (N/mm or N/rad)")
        if 0.0 < v < 1e-12:  # a denormal-sized constant underflows in the energy: 0 or a real value
            raise invalid(name, value, f"0 or a model constant in [1e-12, {CONSTANT_RANGE[1]:g}] (N/mm or N/rad)")


def preset_params(design: Design | str, angles: str = "paper") -> MechanicsParams:
    """Table S2's constants for one of the six paper types, xi computed from the printed z~0.

    The constants are those fitted for r0 = 10 mm, n = 8; they are used unchanged for other sizes
    (F~ is a force per crease length). Raises :class:`InvalidParameterError` for other types.
    """
    d = as_design(design)
    if d.name not in TABLE_S2:
        raise invalid("type", d.name, "a type of Table S2: " + ", ".join(TABLE_S2))
    return params_for(d, angles=angles)


def params_for(
    design: Design | str,
    z0: float | None = None,
    k_c: float | None = None,
    k_F: float | None = None,
    k_B: float | None = None,
    angles: str = "paper",
) -> MechanicsParams:
    """Parameters for any type: Table S2 where the paper has them, overridden by what is given.

    For types outside Table S2, ``z0`` is required (there is no published value); constants not
    given are unknown (``k_c`` NaN, ``k_F``/``k_B`` None). xi is always computed from z~0.
    ``k_B`` for a RIOS is rejected (Eq. 7 has no buckling energy for RIOS).
    """
    d = as_design(design)
    model = check_angle_model(angles)
    for name, value in (("k_c", k_c), ("k_F", k_F), ("k_B", k_B)):
        _check_constant(name, value)
    if d.rigidized and k_B is not None:
        raise invalid("k_B", k_B, "nothing for a RIOS (no facet buckling, Eq. 7)")
    row = TABLE_S2.get(d.name)
    if z0 is not None:
        check_number("z0", z0, Z0_RANGE, "a free extension ratio z~0")
        z0_v = float(z0)
    elif row is not None:
        z0_v = row.z0
    else:
        raise invalid("z0", None, f"a free extension ratio in (0, 1): {d.name} is not in Table S2")
    xi_f, xi_b = xi_from_z0(d, z0_v, model)
    given = [n for n, v in (("z0", z0), ("k_c", k_c), ("k_F", k_F), ("k_B", k_B)) if v is not None]
    if row is not None:
        source = "Table S2 (r0 = 10 mm, n = 8)" + (f" with {', '.join(given)} given" if given else "")
        kc: float = row.k_c if k_c is None else k_c
        kf: float | None = row.k_F if k_F is None else k_F
        kb: float | None = row.k_B if k_B is None else k_B
    else:
        source = "given: " + ", ".join(given)
        kc = math.nan if k_c is None else k_c
        kf, kb = k_F, k_B
    return MechanicsParams(
        z0=z0_v,
        k_c_N_per_mm=float(kc),
        k_F_N_per_rad=None if kf is None else float(kf),
        k_B_N_per_rad=None if (kb is None or d.rigidized) else float(kb),
        xi_F=xi_f,
        xi_B=xi_b,
        xi_F_paper=None if row is None else row.xi_F,
        xi_B_paper=None if row is None else row.xi_B,
        source=source + "; xi computed from z0",
        angles=model,
    )


def paper_mass_g(design: Design | str) -> float | None:
    """Table S3 mass, g (the paper's r0 = 10 mm, n = 8 springs); None for other types."""
    return TABLE_S3_MASS_G.get(as_design(design).name)


def check_params(value: object, name: str = "params") -> MechanicsParams:
    """``value`` if it is :class:`MechanicsParams`, else :class:`InvalidParameterError` (public boundary)."""
    if not isinstance(value, MechanicsParams):
        raise invalid(name, value, "MechanicsParams (e.g. origami_spring.params_for('IOS-4'))")
    return value
