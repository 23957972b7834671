"""Geometric coefficients A1 ... C2 of Eq. (8) and the reduced energy shapes of Eq. (7).

Everything here is built from the folding angles of the one geometry kernel
(:func:`origami_spring.geometry.kernel.cell_angles`), written once for any number type; the angle
terms of the energy are formed in that number type and differentiated by
:func:`origami_spring.geometry.numerics.derivatives` (forward mode, a second-order jet for d2/dz~2),
so no derivative is written by hand.

Crease lengths for the 2k-gon (ERRATA 9, derived from Eq. 7 for general k):

* primary creases: each of the ``n_pr = k`` ribbons is a chain of 2n facets joined by creases of
  length a, total ``2 a n n_pr`` (the normalising length of F~ and E~);
* diagonals: each of the ``2 n n_pr`` facets has long diagonals of length ``2 r0`` (vertex to
  opposite vertex), total ``4 r0 n n_pr`` per diagonal family. IOS buckling uses two diagonals per
  facet (the "2 omega_B^2" of Eq. 7); RIOS has one secondary crease per facet.

With ``E~ = E / (2 a n n_pr)`` and ``f(z~) = k z~^xi``, Eq. (7) gives the reduced energies

* ``E~_F1 = 1/2 k_F z~^xi_F omega1^2``,
* ``E~_B  = k_B z~^xi_B (2 r0/a) omega_B^2`` (IOS),
* ``E~_F2 = k_F z~^xi_F (r0/a) omega2^2`` (RIOS),

and ``dE~/dz~ = z~^xi_F k_F (A1 + A2 xi_F [+ C1 + C2 xi_F]) + z~^xi_B k_B (B1 + B2 xi_B)`` with

* ``A1 = omega1 omega1'``, ``A2 = omega1^2 / (2 z~)``,
* ``B1 = (4 r0/a) omega_B omega_B'``, ``B2 = (2 r0/a) omega_B^2 / z~``,
* ``C1 = (2 r0/a) omega2 omega2'``, ``C2 = (r0/a) omega2^2 / z~`` (prime: d/dz~).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from origami_spring.errors import invalid
from origami_spring.geometry.design import Design
from origami_spring.geometry.kernel import cell_angles
from origami_spring.geometry.kinematics import check_z
from origami_spring.geometry.numerics import derivatives

__all__ = [
    "ANGLE_MODELS",
    "AngleModel",
    "Coefficients",
    "ShapeTerms",
    "angle_energy_parts",
    "check_angle_model",
    "coefficients",
    "diagonal_crease_length_mm",
    "shape_parts",
    "shape_terms",
]

FloatArray = NDArray[np.float64]

AngleModel = Literal["paper", "dihedral"]
#: ``paper``: omega1 = phi + phi' (Fig. S3) and omega2 of S17/S20/S23 (the model default);
#: ``dihedral``: the true primary-crease dihedral and the secondary-crease half-plane angle (ERRATA 8).
ANGLE_MODELS: tuple[str, ...] = ("paper", "dihedral")


def check_angle_model(angles: str) -> AngleModel:
    """Validate an angle-model name."""
    if angles not in ANGLE_MODELS:
        raise invalid("angles", angles, "one of " + ", ".join(ANGLE_MODELS))
    return cast(AngleModel, angles)


def diagonal_crease_length_mm(design: Design) -> float:
    """Total length of one family of long facet diagonals, 4 r0 n n_pr, mm (Eq. 7, ERRATA 9)."""
    return 4.0 * design.r0_mm * design.cells * design.ribbons


@dataclass(frozen=True)
class Coefficients:
    """A1 ... C2 of Eq. (8) (ERRATA 9), each (m,) float, dimensionless (rad^2 per unit z~).

    B1, B2 are zero for RIOS and C1, C2 zero for IOS (Eq. 7: E_B = 0 in RIOS, E_F2 = 0 in IOS).
    """

    z: FloatArray
    A1: FloatArray
    A2: FloatArray
    B1: FloatArray
    B2: FloatArray
    C1: FloatArray
    C2: FloatArray


def angle_energy_parts(design: Design, z: Any, angles: AngleModel = "paper") -> tuple[Any, Any, Any]:
    """The angle terms of Eq. (7) over 2 a n n_pr: ``omega1^2/2``, ``(2 r0/a) omega_B^2``, ``(r0/a) omega2^2``.

    ``z`` any number type of :mod:`~origami_spring.geometry.numerics` (shape (m,)); the result has
    that type, rad^2. Only the terms of the spring's energy are formed (IOS: primary creases and
    buckling; RIOS: primary and secondary creases), the other is zero.
    """
    names = ("omega1", "omega_b", "omega2") if angles == "paper" else ("omega1_dihedral", "omega_b", "omega2_dihedral")
    w1, wb, w2 = names
    got = cell_angles(design.k, design.side_mm, z, (w1, w2) if design.rigidized else (w1, wb))
    ra = design.r0_mm / design.side_mm
    zero = 0.0 * got[w1]
    e1 = 0.5 * got[w1] * got[w1]
    if design.rigidized:
        return e1, zero, ra * got[w2] * got[w2]
    return e1, 2.0 * ra * got[wb] * got[wb], zero


def shape_parts(design: Design, z: Any, angles: AngleModel = "paper") -> tuple[Any, Any]:
    """``(g_F, g_B)`` of :class:`ShapeTerms` at z~ of any number type: ``E~ = k_F z~^xi_F g_F + k_B z~^xi_B g_B``."""
    e1, eb, e2 = angle_energy_parts(design, z, angles)
    return (e1 + e2, eb) if design.rigidized else (e1, eb)


@dataclass(frozen=True)
class ShapeTerms:
    """Angle parts of the reduced energy and their z~-derivatives, each (m,) float.

    ``E~ = k_F z~^xi_F g_F + k_B z~^xi_B g_B`` (Eq. 7 / (2 a n n_pr)), with
    ``g_F = omega1^2/2 [+ (r0/a) omega2^2 for RIOS]`` and ``g_B = (2 r0/a) omega_B^2`` (IOS; 0 for
    RIOS), rad^2. ``dg_*`` and (only with ``second=True``) ``d2g_*`` are exact to round-off
    (:func:`~origami_spring.geometry.numerics.derivatives`).
    """

    g_F: FloatArray
    dg_F: FloatArray
    g_B: FloatArray
    dg_B: FloatArray
    d2g_F: FloatArray | None = None
    d2g_B: FloatArray | None = None


def shape_terms(design: Design, z: ArrayLike, angles: str = "paper", *, second: bool = False) -> ShapeTerms:
    """:class:`ShapeTerms` at z~ in [0, 1) (shape (m,)); see the module docstring for Eq. (7)."""
    model = check_angle_model(angles)
    zz = check_z(z)
    (gf, gb) = derivatives(lambda x: shape_parts(design, x, model), zz, 2 if second else 1)
    return ShapeTerms(*gf[:2], *gb[:2], *((gf[2], gb[2]) if second else ()))


def coefficients(design: Design, z: ArrayLike, angles: str = "paper") -> Coefficients:
    """A1 ... C2 of Eq. (8) at extension ratios z~ in (0, 1), shape (m,) each (ERRATA 9).

    Each pair is the derivative and the value over z~ of one angle term of the energy
    (:func:`angle_energy_parts`): A from omega1^2/2, B from (2 r0/a) omega_B^2, C from (r0/a) omega2^2.
    ``z`` float or (m,), z~ > 0 (A2, B2, C2 carry 1/z~); ``angles`` "paper" (omega1 = phi + phi', the
    paper's model) or "dihedral".
    """
    model = check_angle_model(angles)
    zz = check_z(z)
    if np.any(zz <= 0):
        raise invalid("z", float(zz[zz <= 0][0]), "z~ > 0 for the tension coefficients (A2, B2, C2 carry 1/z~)")
    (e1, de1), (eb, deb), (e2, de2) = derivatives(lambda x: angle_energy_parts(design, x, model), zz)
    return Coefficients(z=zz, A1=de1, A2=e1 / zz, B1=deb, B2=eb / zz, C1=de2, C2=e2 / zz)
