"""Geometric coefficients A1 ... C2 of Eq. (8) and the reduced energy shapes of Eq. (7).

Everything here is built from the folding angles of :mod:`origami_spring.geometry.folded` and their exact
d/dz~, evaluated by the forward-mode kernel :mod:`~origami_spring.mechanics.angle_kernel` (the
same vertex formulas and angle operations as ``folded._fold_angles_raw``, about 8x faster than its
complex step); tests pin it to :func:`~origami_spring.geometry.folded.folding_angles` and
:func:`~origami_spring.geometry.folded.folding_angle_derivatives` to 1e-12 relative.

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
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from origami_spring.errors import invalid
from origami_spring.geometry.design import Design
from origami_spring.geometry.folded import FoldAngles
from origami_spring.geometry.kinematics import check_z
from origami_spring.mechanics.angle_kernel import angles_and_derivatives

__all__ = [
    "ANGLE_MODELS",
    "AngleModel",
    "Coefficients",
    "ShapeTerms",
    "check_angle_model",
    "coefficients",
    "diagonal_crease_length_mm",
    "shape_terms",
]

FloatArray = NDArray[np.float64]

AngleModel = Literal["paper", "dihedral"]
#: ``paper``: omega1 = phi + phi' (Fig. S3) and omega2 of S17/S20/S23 (the model default);
#: ``dihedral``: the true primary-crease dihedral and the secondary-crease half-plane angle (ERRATA 8).
ANGLE_MODELS: tuple[str, ...] = ("paper", "dihedral")


def check_angle_model(angles: str) -> AngleModel:
    """Validate an angle-model name."""
    if angles == "paper":
        return "paper"
    if angles == "dihedral":
        return "dihedral"
    raise invalid("angles", angles, "one of " + ", ".join(ANGLE_MODELS))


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


#: z~ values processed per call of the geometry kernel (bounds memory: a few dozen (chunk,) float
#: arrays; 16384 measured fastest, cache-resident, in benchmarks/bench_mechanics.py).
_CHUNK = 16384
#: Step of the central difference of the exact first derivatives used for second derivatives.
_SECOND_DERIVATIVE_STEP = 1e-5
_FIELDS = ("omega1", "omega1_dihedral", "omega_b", "omega2", "omega2_dihedral")


def _values_and_derivatives(design: Design, z: FloatArray) -> tuple[FoldAngles, FoldAngles]:
    """Folding angles and their exact d/dz~ from ONE evaluation of the forward-mode kernel.

    :func:`~origami_spring.mechanics.angle_kernel.angles_and_derivatives` carries (value, d/dz~)
    pairs in real arithmetic through the same geometry as the complex step
    ``f(z + i h) = f(z) + i h f'(z)``; both agree with
    :func:`~folded.folding_angles` / :func:`~folded.folding_angle_derivatives`
    to round-off (checked in tests).
    """
    out = angles_and_derivatives(design.k, design.side_mm, z, _FIELDS)
    return FoldAngles(*(out[n][0] for n in _FIELDS)), FoldAngles(*(out[n][1] for n in _FIELDS))


def _angles(design: Design, z: FloatArray, angles: AngleModel) -> tuple[FloatArray, ...]:
    """(omega1, omega1', omega_b, omega_b', omega2, omega2') at z, rad and rad per unit z~.

    Only the three angles of the model (and, for IOS / RIOS, only the ones Eq. 7 uses) are formed.
    """
    if angles == "paper":
        names = ("omega1", "omega_b", "omega2")
    else:
        names = ("omega1_dihedral", "omega_b", "omega2_dihedral")
    needed = (names[0], names[2]) if design.rigidized else (names[0], names[1])
    zero = np.zeros_like(z)
    parts: list[tuple[FloatArray, ...]] = []
    for start in range(0, max(z.size, 1), _CHUNK):
        zc = z[start : start + _CHUNK]
        got = angles_and_derivatives(design.k, design.side_mm, zc, needed)
        part: list[FloatArray] = []
        for n in names:
            part.extend(got[n] if n in got else (zero[start : start + _CHUNK], zero[start : start + _CHUNK]))
        parts.append(tuple(part))
    return tuple(np.concatenate([p[i] for p in parts]) for i in range(6))


@dataclass(frozen=True)
class ShapeTerms:
    """Angle parts of the reduced energy and their z~-derivatives, each (m,) float.

    ``E~ = k_F z~^xi_F g_F + k_B z~^xi_B g_B`` (Eq. 7 / (2 a n n_pr)), with
    ``g_F = omega1^2/2 [+ (r0/a) omega2^2 for RIOS]`` and ``g_B = (2 r0/a) omega_B^2`` (IOS; 0 for
    RIOS), rad^2. ``dg_*`` are exact (forward mode); ``d2g_*`` (only with ``second=True``) are
    central differences of the exact first derivatives (relative error ~1e-9).
    """

    g_F: FloatArray
    dg_F: FloatArray
    g_B: FloatArray
    dg_B: FloatArray
    d2g_F: FloatArray | None = None
    d2g_B: FloatArray | None = None


def _first(design: Design, z: FloatArray, angles: AngleModel) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    w1, dw1, wb, dwb, w2, dw2 = _angles(design, z, angles)
    ra = design.r0_mm / design.side_mm
    if design.rigidized:
        zero = np.zeros_like(z)
        return 0.5 * w1**2 + ra * w2**2, w1 * dw1 + 2.0 * ra * w2 * dw2, zero, zero
    return 0.5 * w1**2, w1 * dw1, 2.0 * ra * wb**2, 4.0 * ra * wb * dwb


def shape_terms(design: Design, z: ArrayLike, angles: str = "paper", *, second: bool = False) -> ShapeTerms:
    """:class:`ShapeTerms` at z~ in [0, 1) (shape (m,)); see the module docstring for Eq. (7)."""
    model = check_angle_model(angles)
    zz = check_z(z)
    g_f, dg_f, g_b, dg_b = _first(design, zz, model)
    if not second:
        return ShapeTerms(g_f, dg_f, g_b, dg_b)
    h = np.minimum(_SECOND_DERIVATIVE_STEP, 0.5 * np.minimum(zz, 1.0 - zz))
    h = np.where(h > 0, h, _SECOND_DERIVATIVE_STEP)
    lo, hi = np.clip(zz - h, 0.0, None), zz + h
    _, dfl, _, dbl = _first(design, lo, model)
    _, dfh, _, dbh = _first(design, hi, model)
    return ShapeTerms(g_f, dg_f, g_b, dg_b, (dfh - dfl) / (hi - lo), (dbh - dbl) / (hi - lo))


def coefficients(design: Design, z: ArrayLike, angles: str = "paper") -> Coefficients:
    """A1 ... C2 of Eq. (8) at extension ratios z~ in (0, 1), shape (m,) each (ERRATA 9).

    Parameters
    ----------
    design : Design
    z : float or (m,) float
        Extension ratio z~ > 0 (A2, B2, C2 carry 1/z~).
    angles : "paper" | "dihedral"
        Which folding angles enter (default ``paper``: omega1 = phi + phi', the paper's model).
    """
    model = check_angle_model(angles)
    zz = check_z(z)
    if np.any(zz <= 0):
        raise invalid("z", float(zz[zz <= 0][0]), "z~ > 0 for the tension coefficients (A2, B2, C2 carry 1/z~)")
    w1, dw1, wb, dwb, w2, dw2 = _angles(design, zz, model)
    ra = design.r0_mm / design.side_mm
    zero = np.zeros_like(zz)
    ios = not design.rigidized
    return Coefficients(
        z=zz,
        A1=w1 * dw1,
        A2=w1**2 / (2.0 * zz),
        B1=4.0 * ra * wb * dwb if ios else zero,
        B2=2.0 * ra * wb**2 / zz if ios else zero,
        C1=zero if ios else 2.0 * ra * w2 * dw2,
        C2=zero if ios else ra * w2**2 / zz,
    )
