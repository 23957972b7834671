"""Force-extension model of IOS/RIOS: Eq. (6) below z~0, Eqs. (7)-(8) above (ERRATA 9-11).

Energy is the single source of truth. With ``E~ = E / (2 a n n_pr)`` (N mm per mm of primary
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

import numpy as np
from numpy.typing import ArrayLike, NDArray

from origami_spring.geometry.design import Design
from origami_spring.geometry.kinematics import DESCRIPTIONS, Description, check_description, check_z, kinematics
from origami_spring.mechanics.geometry import shape_terms
from origami_spring.mechanics.params import MechanicsParams, as_design

__all__ = [
    "DESCRIPTIONS",
    "Description",
    "compression_work_mJ",
    "energy_mJ",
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
    """dz/dz~ = lambda l_f of the whole spring, mm (Eq. 5 / ERRATA 6, 11).

    ``paper``: Table S1 lambda (geometric fallback for k outside 2-4, as the kinematics does);
    ``geometric``: the lattice lambda, so that z = 2kn a sin(phi').
    """
    desc = check_description(description)
    lam = design.lambda_for_paper_description[0] if desc == "paper" else design.lambda_geometric
    return lam * design.l_f_mm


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


def _tension_energy(design: Design, params: MechanicsParams, z: FloatArray) -> FloatArray:
    """k_F z^xi_F g_F + k_B z^xi_B g_B, N (E~ before subtracting the free state), z > 0."""
    t = shape_terms(design, z, params.angles)
    k_f, xi_f, k_b, xi_b = _tension_constants(design, params)
    out = k_f * z**xi_f * t.g_F
    if not design.rigidized:
        out = out + k_b * z**xi_b * t.g_B
    return np.asarray(out, dtype=np.float64)


def reduced_energy(
    design: Design | str, params: MechanicsParams, z: ArrayLike, description: str = "paper"
) -> FloatArray:
    """Stored energy per primary-crease length E~(z~) - E~(z~0), (m,), N mm/mm (Eqs. 6-7).

    Zero at z~0 and positive on both sides. Only the compression branch depends on the
    description (through lambda l_f); the tension energy is intrinsic.
    """
    d = as_design(design)
    zz = check_z(z)
    scale = length_scale_mm(d, description)
    out = 0.5 * params.k_c_N_per_mm * scale * (zz - params.z0) ** 2
    ten = zz > params.z0  # at z~0 itself the energy is 0 by definition (even with unknown k_F)
    if ten.any():
        e0 = _tension_energy(d, params, np.array([params.z0]))[0]
        out[ten] = _tension_energy(d, params, zz[ten]) - e0
    return np.asarray(out, dtype=np.float64)


def force_per_crease_length(
    design: Design | str, params: MechanicsParams, z: ArrayLike, description: str = "paper"
) -> FloatArray:
    """F~ = F / (2 a n n_pr), (m,), N/mm: Eq. (6) for z~ < z~0, Eq. (8) for z~ >= z~0.

    Positive in tension (force needed to hold the spring stretched), negative in compression.
    """
    d = as_design(design)
    zz = check_z(z)
    out = params.k_c_N_per_mm * (zz - params.z0)
    ten = zz >= params.z0
    if ten.any():
        zt = zz[ten]
        t = shape_terms(d, zt, params.angles)
        k_f, xi_f, k_b, xi_b = _tension_constants(d, params)
        bracket = k_f * zt**xi_f * (t.dg_F + xi_f * t.g_F / zt)
        if not d.rigidized:
            bracket = bracket + k_b * zt**xi_b * (t.dg_B + xi_b * t.g_B / zt)
        out[ten] = bracket / length_scale_mm(d, description)
    return np.asarray(out, dtype=np.float64)


def force_N(design: Design | str, params: MechanicsParams, z: ArrayLike, description: str = "paper") -> FloatArray:
    """Axial force F = 2 a n n_pr F~, (m,), N (Fig. 3c normalisation)."""
    d = as_design(design)
    return force_per_crease_length(d, params, z, description) * d.primary_crease_length_mm


def stiffness_N_per_mm(
    design: Design | str, params: MechanicsParams, z: ArrayLike, description: str = "paper"
) -> FloatArray:
    """dF/dz with z the length in mm (:func:`extension_mm`), (m,), N/mm.

    Compression: ``2 a n n_pr k_c / (lambda l_f)`` (ERRATA 13). Tension: the z~-derivative of
    Eq. (8), ``k z^xi [g'' + 2 xi g'/z + xi (xi - 1) g / z^2]`` per term, with g'' a central
    difference of the exact g' (relative error ~1e-9). At z~0 the tension value is returned.
    """
    d = as_design(design)
    zz = check_z(z)
    scale = length_scale_mm(d, description)
    out = np.full_like(zz, params.k_c_N_per_mm / scale)
    ten = zz >= params.z0
    if ten.any():
        zt = zz[ten]
        t = shape_terms(d, zt, params.angles, second=True)
        assert t.d2g_F is not None and t.d2g_B is not None
        k_f, xi_f, k_b, xi_b = _tension_constants(d, params)

        def term(k: float, xi: float, g: FloatArray, dg: FloatArray, d2g: FloatArray) -> FloatArray:
            return np.asarray(k * zt**xi * (d2g + 2 * xi * dg / zt + xi * (xi - 1) * g / zt**2))

        dfd = term(k_f, xi_f, t.g_F, t.dg_F, t.d2g_F)
        if not d.rigidized:
            dfd = dfd + term(k_b, xi_b, t.g_B, t.dg_B, t.d2g_B)
        out[ten] = dfd / scale**2
    return np.asarray(out * d.primary_crease_length_mm, dtype=np.float64)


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
    return energy_mJ(design, params, params.z0, 0.0, description)
