"""Force-extension model of IOS/RIOS: Eq. (6) below z~0, Eqs. (7)-(8) above (ERRATA 9-11).

Energy is the single source of truth: it is written once (:func:`energy_parts`,
:func:`compression_energy_part`) and force, stiffness and the fit's columns are its derivatives
(:func:`origami_spring.geometry.numerics.derivatives`). With ``E~ = E / (2 a n n_pr)`` (N mm per mm of primary
crease) and the physical length ``z = lambda l_f z~`` (mm; ``lambda`` of the chosen description,
``paper`` = Table S1, ``geometric`` = the vertex lattice, ERRATA 6)::

    compression (z~ < z~0):  E~ = 1/2 k_c lambda l_f (z~ - z~0)^2     -> F~ = k_c (z~ - z~0)   (Eq. 6)
    tension     (z~ >= z~0): E~ = k_F z~^xi_F g_F + k_B z~^xi_B g_B - (same at z~0)         (Eq. 7)
                             F~ = dE~/dz = 1/(lambda l_f) [z~^xi_F k_F (A1 + A2 xi_F [+ C1 + C2 xi_F])
                                                           + z~^xi_B k_B (B1 + B2 xi_B)]   (Eq. 8)

``l_f`` is the fully unfolded ribbon length of the whole spring (ERRATA 11, not of one cell), so
``F = 2 a n n_pr F~`` (N) at a given z~ does not depend on the number of cells n, as for springs
in series. xi is computed from z~0 (ERRATA 10), which makes F~ continuous with F~(z~0) = 0.
The folding angles are the paper's (omega1 = phi + phi') unless ``params.angles == "dihedral"``.

Every function takes z as extension ratios z~ (float or (m,) array in [0, 1)) and returns (m,)
arrays; constants that are unknown (None/NaN in :class:`MechanicsParams`) give NaN.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from origami_spring.constants import DERIVATIVE_Z_FLOOR
from origami_spring.geometry.design import Design
from origami_spring.geometry.kinematics import DESCRIPTIONS, Description, check_description, check_z, kinematics
from origami_spring.geometry.numerics import derivatives
from origami_spring.mechanics.geometry import shape_parts
from origami_spring.mechanics.params import MechanicsParams, as_design, check_params

__all__ = [
    "DESCRIPTIONS",
    "Description",
    "compression_energy_part",
    "compression_work_mJ",
    "energy_mJ",
    "energy_parts",
    "extension_mm",
    "force_N",
    "force_per_crease_length",
    "length_scale_mm",
    "reduced_energy",
    "region",
    "stiffness_N_per_mm",
]

FloatArray = NDArray[np.float64]


def length_scale_mm(design: Design, description: str = "paper") -> float:
    """dz/dz~ = lambda l_f of the whole spring, mm: an alias of :meth:`Design.length_scale_mm` (Eq. 5)."""
    return design.length_scale_mm(description)


def extension_mm(design: Design | str, z: ArrayLike, description: str = "paper") -> FloatArray:
    """Spring length z (mm), (m,), from :func:`~origami_spring.geometry.kinematics.kinematics`."""
    d = as_design(design)
    desc = check_description(description)
    return kinematics(d, z).length_mm(desc)


def region(params: MechanicsParams, z: ArrayLike) -> NDArray[np.str_]:
    """(m,) array of ``"compression"`` (z~ < z~0) or ``"tension"`` (z~ >= z~0)."""
    zz = check_z(z)
    return np.where(zz < params.z0, "compression", "tension")


def _nan_if_none(x: float | None) -> float:
    return math.nan if x is None else float(x)


def _tension_constants(design: Design, params: MechanicsParams) -> tuple[float, float, float, float]:
    """(k_F, xi_F, k_B, xi_B) with NaN for unknown; (k_B, xi_B) = (0, 0) for RIOS."""
    k_f, xi_f = _nan_if_none(params.k_F_N_per_rad), _nan_if_none(params.xi_F)
    if design.rigidized:
        return k_f, xi_f, 0.0, 0.0
    return k_f, xi_f, _nan_if_none(params.k_B_N_per_rad), _nan_if_none(params.xi_B)


def energy_parts(z: Any, g_F: Any, g_B: Any, xi_F: float, xi_B: float) -> tuple[Any, Any]:
    """Tension energy per unit constant, ``(z~^xi_F g_F, z~^xi_B g_B)``: E~ = k_F (first) + k_B (second).

    Eq. (7) over 2 a n n_pr with f_k = k z~^xi (ERRATA 9); any number type of
    :mod:`~origami_spring.geometry.numerics` (so F~ and the fit's Jacobian columns are its
    derivatives, never written out). N mm/mm per N/rad.
    """
    return _power_part(z, xi_F, g_F), _power_part(z, xi_B, g_B)


def _power_part(z: Any, xi: float, g: Any) -> Any:
    """``z~^xi g``, one term of :func:`energy_parts` (Eq. 7 with f_k = k z~^xi, ERRATA 9)."""
    return z**xi * g


def compression_energy_part(z: Any, z0: float, length_scale_mm: float) -> Any:
    """Compression energy per unit k_c, ``1/2 lambda l_f (z~ - z~0)^2`` (Eq. 6 integrated), N mm/mm per N/mm."""
    return 0.5 * length_scale_mm * (z - z0) * (z - z0)


def _energy_jet(
    design: Design, params: MechanicsParams, z: ArrayLike, description: str, order: int
) -> list[FloatArray]:
    """``[E~, dE~/dz~, d2E~/dz~2]`` up to ``order``, (m,) each, N mm/mm (Eqs. 6-7, relative to z~0).

    Compression below z~0, tension from z~0 on (at z~0 itself the energy is 0 by definition, even
    with unknown k_F, and the derivatives are the tension branch's).
    """
    params = check_params(params)
    zz = check_z(z)
    scale = design.length_scale_mm(description)
    k_f, xi_f, k_b, xi_b = _tension_constants(design, params)

    def compression(x: Any) -> tuple[Any]:
        return (params.k_c_N_per_mm * compression_energy_part(x, params.z0, scale),)

    def tension(x: Any) -> tuple[Any]:
        g_f, g_b = shape_parts(design, x, params.angles)
        energy = k_f * _power_part(x, xi_f, g_f)
        if k_b != 0.0:  # k_B = 0 (a RIOS: g_B = 0 too, Eq. 7): the term is 0 and left out
            energy = energy + k_b * _power_part(x, xi_b, g_b)
        return (energy,)

    ten = zz > params.z0 if order == 0 else zz >= params.z0
    out = [np.empty_like(zz) for _ in range(order + 1)]
    for mask, fn, floor in ((~ten, compression, 0.0), (ten, tension, DERIVATIVE_Z_FLOOR)):
        if mask.any():
            for o, v in zip(out, derivatives(fn, zz[mask], order, floor=floor)[0], strict=True):
                o[mask] = v
    if order == 0 and ten.any():
        out[0][ten] -= derivatives(tension, np.array([params.z0]), 0)[0][0][0]
    return out


def reduced_energy(
    design: Design | str, params: MechanicsParams, z: ArrayLike, description: str = "paper"
) -> FloatArray:
    """Stored energy per primary-crease length E~(z~) - E~(z~0), (m,), N mm/mm (Eqs. 6-7).

    Zero at z~0 and positive on both sides. Only the compression branch depends on the
    description (through lambda l_f); the tension energy is intrinsic.
    """
    return _energy_jet(as_design(design), params, z, description, 0)[0]


def force_per_crease_length(
    design: Design | str, params: MechanicsParams, z: ArrayLike, description: str = "paper"
) -> FloatArray:
    """F~ = dE~/dz = F / (2 a n n_pr), (m,), N/mm: Eq. (6) for z~ < z~0, Eq. (8) for z~ >= z~0.

    The derivative of :func:`reduced_energy` (forward mode) over dz/dz~ = lambda l_f. Positive in
    tension (force needed to hold the spring stretched), negative in compression.
    """
    d = as_design(design)
    return _energy_jet(d, params, z, description, 1)[1] / d.length_scale_mm(description)


def force_N(design: Design | str, params: MechanicsParams, z: ArrayLike, description: str = "paper") -> FloatArray:
    """Axial force F = 2 a n n_pr F~, (m,), N (Fig. 3c normalisation)."""
    d = as_design(design)
    return force_per_crease_length(d, params, z, description) * d.primary_crease_length_mm


def stiffness_N_per_mm(
    design: Design | str, params: MechanicsParams, z: ArrayLike, description: str = "paper"
) -> FloatArray:
    """dF/dz with z the length in mm (:func:`extension_mm`), (m,), N/mm.

    ``2 a n n_pr d2E~/dz~2 / (lambda l_f)^2``, exact (second-order forward mode). Compression:
    ``2 a n n_pr k_c / (lambda l_f)`` (ERRATA 13). At z~0 the tension value is returned.
    """
    d = as_design(design)
    scale = d.length_scale_mm(description)
    return _energy_jet(d, params, z, description, 2)[2] * (d.primary_crease_length_mm / scale**2)


def energy_mJ(
    design: Design | str, params: MechanicsParams, z_from: float, z_to: float, description: str = "paper"
) -> float:
    """Work ∫ F dz from z~ = z_from to z~ = z_to (lengths from :func:`extension_mm`), mJ (= N mm).

    Closed form from the energy: ``2 a n n_pr [E~(z_to) - E~(z_from)]``. Positive when the
    spring is loaded away from its free state.
    """
    d = as_design(design)
    e = reduced_energy(d, params, np.array([z_from, z_to], dtype=np.float64), description)
    return float((e[1] - e[0]) * d.primary_crease_length_mm)


def compression_work_mJ(design: Design | str, params: MechanicsParams, description: str = "paper") -> float:
    """Work to compress fully from the free state z~0 to z~ = 0, mJ: ½ k_c lambda l_f z~0² · 2 a n n_pr."""
    params = check_params(params)
    return energy_mJ(design, params, params.z0, 0.0, description)
