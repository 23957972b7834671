"""Continuum stretch-twist kinematics of IOS-2k, vectorised over arrays of z~.

Model (paper, "Shape morphing modeling", Note S2; ERRATA 1-6). Every vertex lies on a cylinder of
radius r; a facet wraps the cylinder once with (k-1) large-pitch edges (helix angle phi) and (k+1)
small-pitch edges (helix angle phi'), each of length a:

* ``z~ = sin(phi)`` (Eq. 2), ``sin(phi') = (k-1)/(k+1) z~`` (S2, S8, S12; ERRATA 1);
* arc angle of a large-pitch edge ``alpha = 2 asin(a cos(phi) / (2 r))`` and of a small-pitch
  edge ``beta = 2 asin(a cos(phi') / (2 r))`` (S3, S4 written with half angles);
* circumference condition ``(k-1) alpha + (k+1) beta = 2 pi`` (S5, S9, S13; ERRATA 1).

Two descriptions of twist and length are offered and always named (ERRATA 5-6):

``paper``
    Eq. 4 / Table S1 generalised, twist per cell ``2k (beta - alpha)``, and Eq. 5,
    ``z = lambda l_f z~`` with Table S1's lambda (the geometric lambda, labelled, for other k).
``geometric``
    The 3D vertex lattice's own values: each layer is the one below rotated by beta, so a cell of
    2k layers twists ``2k beta - 2 pi = (k-1)(beta - alpha)`` and rises ``2k a sin(phi')``.

The radius solve and the vertex formula live in :mod:`origami_spring.geometry.kernel`, generic over
the number type, so that everything downstream is differentiated exactly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from origami_spring.errors import invalid
from origami_spring.geometry.design import (
    DESCRIPTIONS,
    MAX_SIDES,
    Description,
    Design,
    LambdaSource,
    check_description,
    check_design,
)
from origami_spring.geometry.kernel import Lattice, arc_angles, sin_phi_prime
from origami_spring.geometry.numerics import in_chunks
from origami_spring.ranges import check_count

__all__ = [
    "DESCRIPTIONS",
    "Description",
    "Kinematics",
    "arc_angles",
    "check_description",
    "check_z",
    "kinematics",
    "lattice_kinematics",
    "paper_PQ",
    "paper_PQ_printed",
    "radius_ratio",
    "radius_ratio_closed_form",
    "sin_phi_prime",
    "twist_per_cell_paper_closed_form",
]

FloatArray = NDArray[np.float64]


def check_z(z: ArrayLike, name: str = "z", *, upper_inclusive: bool = False) -> FloatArray:
    """Extension ratios z~ = sin(phi) (float or (m,), dimensionless, in [0, 1)) as a (m,) float array, validated."""
    if isinstance(z, (str, bytes, bool)) or z is None:
        raise invalid(name, z, "a number or a 1-D array of numbers in [0, 1)")
    try:
        raw = np.asarray(z)
    except (TypeError, ValueError):
        raise invalid(name, z, "real numbers in [0, 1)") from None
    if raw.dtype.kind not in "iuf" or raw.dtype == np.bool_:  # complex would be silently truncated
        raise invalid(name, z, "real numbers in [0, 1) (not complex, text or objects)")
    arr = np.atleast_1d(raw.astype(np.float64, copy=False))
    if arr.ndim != 1:
        raise invalid(name, z, "a number or a 1-D array of numbers in [0, 1)")
    ok = (arr >= 0) & ((arr <= 1) if upper_inclusive else (arr < 1))  # NaN and +-inf fail too
    if not ok.all():
        first = arr[np.flatnonzero(~ok)[0]]
        raise invalid(name, float(first), "finite numbers in [0, 1]" if upper_inclusive else "finite numbers in [0, 1)")
    return arr


def radius_ratio(k: int, z: ArrayLike) -> FloatArray:
    """r / r0 from the circumference condition for any k (Fig. S6); k = sides / 2, an integer in [2, MAX_SIDES / 2]."""
    k = check_count("k", k, 2, MAX_SIDES // 2, " (half the polygon sides)")
    _, _, r_over_a = arc_angles(k, check_z(z))
    return np.asarray(r_over_a * 2.0 * math.sin(math.pi / (2 * k)), dtype=np.float64)


def radius_ratio_closed_form(k: int, z: ArrayLike) -> FloatArray:
    """The printed closed forms of r / r0: Eq. (3)/(S6) k=2, (S10) k=3, (S14) k=4."""
    return np.asarray(in_chunks(lambda x: (_radius_ratio_closed_form(k, x),), check_z(z))[0])


def _radius_ratio_closed_form(k: int, z: FloatArray) -> FloatArray:
    if k == 2:
        m, n = np.sqrt(1 - z**2), np.sqrt(9 - z**2)
        return np.asarray(n / 6 * np.sqrt(n * (m + n) / 3))
    if k == 3:
        m, n = np.sqrt(3 - 3 * z**2), np.sqrt(3 - z**2)
        return np.asarray(0.5 * np.sqrt((n * (m + 2 * n) - 1) / 2))
    if k == 4:
        m, n = 5 * np.sqrt(1 - z**2), np.sqrt(25 - 9 * z**2)
        lmn = m / n
        smn = 5 - lmn**3 - (1 + lmn - lmn**2) * np.sqrt(5 + 2 * lmn + lmn**2)
        return np.asarray(n / 5 * np.sqrt(2 * (2 - math.sqrt(2)) / smn))
    raise invalid("k", k, "2, 3 or 4 (the paper prints closed forms only for IOS-4, -6, -8)")


def paper_PQ(k: int, z: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """Corrected P = cos(alpha), Q = cos(beta) of Eq. (4) / Table S1 (ERRATA 2-4).

    k = 2: main-text Q4 = 1 - 12/[N4 (M4 + N4)]; k = 3: P6 = 1 - 4 M6^2/(3X), Q6 = 1 - (N6^2+1)/X
    with X = N6 (M6 + 2 N6) - 1; k = 4 as printed.
    """
    p, q = in_chunks(lambda x: _paper_PQ(k, x), check_z(z))
    return p, q


def _paper_PQ(k: int, z: FloatArray) -> tuple[FloatArray, FloatArray]:
    if k == 2:
        m, n = np.sqrt(1 - z**2), np.sqrt(9 - z**2)
        return 1 - 108 * m**2 / (n**3 * (m + n)), 1 - 12 / (n * (m + n))
    if k == 3:
        m, n = np.sqrt(3 - 3 * z**2), np.sqrt(3 - z**2)
        x = n * (m + 2 * n) - 1
        return 1 - 4 * m**2 / (3 * x), 1 - (n**2 + 1) / x
    if k == 4:
        m, n = 5 * np.sqrt(1 - z**2), np.sqrt(25 - 9 * z**2)
        lmn = m / n
        smn = 5 - lmn**3 - (1 + lmn - lmn**2) * np.sqrt(5 + 2 * lmn + lmn**2)
        return 1 - lmn**2 * smn / 4, 1 - smn / 4
    raise invalid("k", k, "2, 3 or 4 (Table S1 gives P, Q only for IOS-4, -6, -8)")


def paper_PQ_printed(k: int, z: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """P, Q exactly as printed in Table S1, misprints included (ERRATA 2-3). Not used by the model.

    Kept so the misprints can be demonstrated: printed Q4(0) = 2/3 and P6(0) = -5.
    """
    z = check_z(z)
    if k == 2:
        m, n = np.sqrt(1 - z**2), np.sqrt(9 - z**2)
        return 1 - 108 * m**2 / (n**3 * (m + n)), 1 - 4 * m**2 / (n * (m + n))
    if k == 3:
        m, n = np.sqrt(3 - 3 * z**2), np.sqrt(3 - z**2)
        x = n * (m + 2 * n) - 1
        return 1 - (3 * n * (m + 2 * n) - 3) / (n**2 + 1), 1 - 4 * m**2 / x
    return paper_PQ(k, z)


def twist_per_cell_paper_closed_form(k: int, z: ArrayLike, *, printed: bool = False) -> FloatArray:
    """Eq. (4) / Table S1: theta~ = 2k arccos(PQ + sqrt(1-P^2) sqrt(1-Q^2)), rad per cell.

    With ``printed=True`` the misprinted Table S1 P, Q are used (values outside [-1, 1] give NaN).
    """
    p, q = (paper_PQ_printed if printed else paper_PQ)(k, z)
    with np.errstate(invalid="ignore"):
        arg = p * q + np.sqrt(1 - p**2) * np.sqrt(1 - q**2)
        return np.asarray(2 * k * np.arccos(np.clip(arg, -1.0, 1.0) if not printed else arg))


@dataclass(frozen=True)
class Kinematics:
    """Stretch-twist state of a spring at m extension ratios. All arrays have shape (m,).

    Attributes
    ----------
    z : extension ratio z~ = sin(phi), dimensionless.
    phi, phi_prime : helix angles of the large- and small-pitch helices, rad.
    radius_mm : cylinder radius r, mm.
    alpha, beta : arc angles of a large- and a small-pitch edge, rad.
    twist_per_cell_paper, twist_per_cell_geometric : twist of one unit cell, rad (ERRATA 5).
    twist_paper, twist_geometric : total twist theta = n theta~, rad (Eq. 1).
    length_paper_mm : z = lambda l_f z~ with the preset lambda (Eq. 5), mm.
    length_geometric_mm : rise of the n cells, 2kn a sin(phi'), mm (ERRATA 6).
    lambda_paper : lambda used by ``paper``; lambda_source says whether it is Table S1's.
    lambda_geometric : lattice lambda.
    """

    z: FloatArray
    phi: FloatArray
    phi_prime: FloatArray
    radius_mm: FloatArray
    alpha: FloatArray
    beta: FloatArray
    twist_per_cell_paper: FloatArray
    twist_per_cell_geometric: FloatArray
    twist_paper: FloatArray
    twist_geometric: FloatArray
    length_paper_mm: FloatArray
    length_geometric_mm: FloatArray
    lambda_paper: float
    lambda_source: LambdaSource
    lambda_geometric: float

    def length_mm(self, description: str = "paper") -> FloatArray:
        """Length z in one description, (m,) mm."""
        return self.length_paper_mm if check_description(description) == "paper" else self.length_geometric_mm

    def twist_rad(self, description: str = "paper") -> FloatArray:
        """Total twist in one description, (m,) rad."""
        return self.twist_paper if check_description(description) == "paper" else self.twist_geometric


def kinematics(design: Design, z: ArrayLike) -> Kinematics:
    """The continuum kinematics of ``design`` at extension ratios z~ (float or (m,) in [0, 1)); arrays (m,)."""
    design = check_design(design)
    return lattice_kinematics(design, Lattice(design.k, design.side_mm, check_z(z)))


def lattice_kinematics(design: Design, lattice: Lattice) -> Kinematics:
    """:func:`kinematics` from the design's vertex lattice at validated z~ (float, (m,)), already solved."""
    k, a, n = design.k, design.side_mm, design.cells
    zz = lattice.z
    alpha, beta = np.asarray(lattice.alpha, float), np.asarray(lattice.beta, float)
    lam, source = design.lambda_for_paper_description
    tpc_paper = 2 * k * (beta - alpha)
    tpc_geo = 2 * k * beta - 2 * math.pi
    sp = lattice.sp
    return Kinematics(
        z=zz,
        phi=np.arcsin(zz),
        phi_prime=np.asarray(np.arcsin(sp), float),
        radius_mm=np.asarray(lattice.r, float),
        alpha=alpha,
        beta=beta,
        twist_per_cell_paper=tpc_paper,
        twist_per_cell_geometric=tpc_geo,
        twist_paper=n * tpc_paper,
        twist_geometric=n * tpc_geo,
        length_paper_mm=np.asarray(design.stretch_mm(zz, 0.0, "paper")),
        length_geometric_mm=np.asarray(2 * k * n * a * sp, float),
        lambda_paper=lam,
        lambda_source=source,
        lambda_geometric=design.lambda_geometric,
    )
