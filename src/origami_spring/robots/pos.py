"""The parallel origami spring (POS), the ejector's control group (paper Fig. 4, Table S3).

Two zig-zag ribbons (ZO, Fig. 1a) of squares side a, side by side, "with the same size and number
of creases as IOS-4": each ribbon is a chain of 2n squares, so the total primary-crease length is
``2 a n n_pr`` with ``n_pr = 2``, as for IOS-4, and F~ is normalised the same way.

Kinematics of a zig-zag are exact (no twist): with every panel at angle phi to the flat state,
``z = l_f sin(phi) = l_f z~`` with ``l_f = 2 a n`` -- lambda = 1 in both descriptions.

The paper gives no force constants for the POS (Table S2 covers the six IOS/RIOS types only), so
``k_c`` and ``z~0`` must be supplied; :func:`paper_pos` takes IOS-4's Table S2 values (same creases,
same paper) and says so in :attr:`ParallelOrigamiSpring.params_source`. Its compression branch is
Eq. (6) with lambda = 1: ``F = 2 a n n_pr k_c (z~ - z~0)``, stiffness ``dF/dz = 2 a n n_pr k_c / l_f``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

from origami_spring.errors import invalid
from origami_spring.geometry.design import PAPER, Material
from origami_spring.mechanics import TABLE_S3_MASS_G, preset_params
from origami_spring.ranges import CONSTANT_RANGE, Z0_RANGE, check_number

__all__ = ["POS_NAME", "TABLE_S3_POS_MASS_G", "ParallelOrigamiSpring", "paper_pos"]

POS_NAME = "POS"
#: Table S3: mass of the paper's POS (r0 = 10 mm squares, n = 8), g.
TABLE_S3_POS_MASS_G: float = TABLE_S3_MASS_G["POS"]


def _pos_number(name: str, value: float) -> None:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not (math.isfinite(value) and value > 0):
        raise invalid(name, value, "a positive finite number")


@dataclass(frozen=True)
class ParallelOrigamiSpring:
    """Two parallel zig-zag ribbons of 2n squares of side a.

    Attributes
    ----------
    side_mm : float, square side a, mm (IOS-4 with r0 = 10 mm: 10 sqrt 2).
    cells : int, n (each ribbon has 2n squares).
    z0 : float, free extension ratio z~0 in (0, 1).
    k_c_N_per_mm : float, compression constant of Eq. (6) (F~ per unit z~), N/mm.
    params_source : str, where z0 and k_c come from.
    mass_g_given : float or None, measured mass, g (Table S3 for the paper's POS).
    material : Material, for the mass when none is given.
    """

    side_mm: float
    cells: int
    z0: float
    k_c_N_per_mm: float
    params_source: str
    mass_g_given: float | None = None
    material: Material = PAPER

    def __post_init__(self) -> None:
        _pos_number("side", self.side_mm)
        if isinstance(self.cells, bool) or not isinstance(self.cells, int) or self.cells < 1:
            raise invalid("cells", self.cells, "an integer >= 1")
        check_number("z0", self.z0, Z0_RANGE, "a free extension ratio z~0")
        check_number("k_c", self.k_c_N_per_mm, (1e-12, CONSTANT_RANGE[1]), "a compression constant, N/mm")
        if self.mass_g_given is not None:
            _pos_number("mass", self.mass_g_given)

    name: ClassVar[str] = POS_NAME
    ribbons: ClassVar[int] = 2

    @property
    def l_f_mm(self) -> float:
        """Fully unfolded ribbon length 2 a n, mm (lambda = 1: z = l_f z~ exactly)."""
        return 2.0 * self.side_mm * self.cells

    @property
    def primary_crease_length_mm(self) -> float:
        """2 a n n_pr with n_pr = 2, mm (as IOS-4)."""
        return 2.0 * self.side_mm * self.cells * self.ribbons

    @property
    def sheet_area_mm2(self) -> float:
        """Two ribbons of 2n squares, mm^2."""
        return self.ribbons * 2 * self.cells * self.side_mm**2

    @property
    def mass_from_material_g(self) -> float:
        """Area x thickness x density, g."""
        return self.sheet_area_mm2 * self.material.thickness_mm * self.material.density_g_per_mm3

    @property
    def mass_g(self) -> float:
        """The given (measured) mass if any, else :attr:`mass_from_material_g`, g."""
        return self.mass_from_material_g if self.mass_g_given is None else self.mass_g_given

    @property
    def free_length_mm(self) -> float:
        """z0 = l_f z~0, mm."""
        return self.l_f_mm * self.z0

    @property
    def stiffness_N_per_mm(self) -> float:
        """Physical compression stiffness dF/dz = 2 a n n_pr k_c / l_f, N/mm (Eq. 6, lambda = 1)."""
        return self.primary_crease_length_mm * self.k_c_N_per_mm / self.l_f_mm

    @property
    def compression_energy_mJ(self) -> float:
        """Energy released from flat (z = 0) to the free length, 1/2 (dF/dz) z0^2, mJ (= N mm)."""
        return 0.5 * self.stiffness_N_per_mm * self.free_length_mm**2


def paper_pos(*, side_mm: float = 10.0 * math.sqrt(2.0), cells: int = 8) -> ParallelOrigamiSpring:
    """The paper's POS: IOS-4 squares (r0 = 10 mm), n = 8, Table S3 mass at that size.

    z~0 and k_c are IOS-4's Table S2 values (0.242, 0.013 N/mm), an assumption stated in
    ``params_source``: the paper publishes no POS constants.
    """
    p = preset_params("IOS-4")
    paper_size = math.isclose(side_mm, 10.0 * math.sqrt(2.0), rel_tol=1e-9) and cells == 8
    return ParallelOrigamiSpring(
        side_mm=side_mm,
        cells=cells,
        z0=p.z0,
        k_c_N_per_mm=p.k_c_N_per_mm,
        params_source="assumed equal to IOS-4 Table S2 (z~0, k_c): the paper gives no POS constants",
        mass_g_given=TABLE_S3_POS_MASS_G if paper_size else None,
    )
