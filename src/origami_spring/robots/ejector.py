"""The origami spring ejector (paper Fig. 4, Eq. 9, Table S3, ERRATA 13).

A spring is compressed from its free length z0 to flat and released; it pushes a projectile (the
origami hexagram, m = 0.362 g, Table S3) that slides to rest against friction mu. Two variants are
computed and always named:

``eq9`` -- Eq. (9) as printed::

    x_ej = z0 (k_c z0 - mu M g) / (2 mu m g)

  i.e. the energy balance ``1/2 k_c z0^2 = mu m g x_ej + 1/2 mu M g z0`` with Table S2's k_c read
  as a physical stiffness in N/mm.

``energy`` -- a dimensionally consistent balance (ERRATA 13). k_c is defined against F~ (force per
  crease length) and z~, so the released energy is the compression work of the mechanics model,
  ``W = compression_work_mJ = 1/2 (dF/dz) z0^2`` with ``dF/dz = k_c 2 a n n_pr / (lambda l_f)``;
  an efficiency eta in (0, 1] scales what reaches the projectile::

    eta W = mu m g x_ej + 1/2 mu M g z0

Lengths z0 = lambda l_f z~0 in the chosen description (``paper`` / ``geometric``); masses in g
(Table S3 for the paper's springs at r0 = 10 mm, n = 8, else ``Design.mass_g`` from the sheet);
g = 9806.65 mm/s^2. A negative x_ej (friction on the spring alone exceeds the energy) is reported
as 0 with ``ejects = False``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from origami_spring.constants import GRAVITY_MM_S2
from origami_spring.errors import invalid
from origami_spring.geometry.design import PAPER, PAPER_TYPES, Design
from origami_spring.geometry.kinematics import Description, check_description
from origami_spring.mechanics import (
    MechanicsParams,
    compression_work_mJ,
    extension_mm,
    paper_mass_g,
    preset_params,
    stiffness_N_per_mm,
)
from origami_spring.ranges import FRICTION_RANGE, MASS_RANGE_G, check_number
from origami_spring.robots.pos import ParallelOrigamiSpring, paper_pos

__all__ = [
    "DEFAULT_MU",
    "DEFAULT_PROJECTILE_G",
    "VARIANTS",
    "Ejection",
    "EjectorSpring",
    "eject",
    "ejection_ranking",
    "ejector_spring",
    "spring_mass_g",
]

#: Table S3: mass of the origami hexagram (the projectile), g.
DEFAULT_PROJECTILE_G: float = 0.362
#: Friction coefficient used when none is given. The paper does not state mu; 0.3 is an
#: assumption (paper on a table top), always printed next to the results.
DEFAULT_MU: float = 0.3
#: Names of the two variants.
VARIANTS: tuple[str, str] = ("eq9", "energy")
#: Gravitational acceleration, N per g of mass (9.80665e-3 N/g).
_G_N_PER_G: float = GRAVITY_MM_S2 * 1e-6


def _paper_size(design: Design) -> bool:
    return (
        design.name in PAPER_TYPES
        and math.isclose(design.r0_mm, 10.0, rel_tol=1e-9)
        and design.cells == 8
        and design.material == PAPER
    )


def spring_mass_g(design: Design) -> tuple[float, str]:
    """Spring mass M, g, and its source: Table S3 for the paper's springs, else ``Design.mass_g``."""
    if _paper_size(design):
        m = paper_mass_g(design)
        if m is not None:
            return m, "Table S3"
    return design.mass_g, "sheet area x thickness x density (Design.mass_g)"


@dataclass(frozen=True)
class EjectorSpring:
    """What the ejector needs to know about a spring.

    Attributes
    ----------
    name : type name (``"RIOS-4"``, ``"POS"``).
    description : 'paper' or 'geometric' (lengths).
    z0_ratio : free extension ratio z~0.
    z0_mm : free length z0, mm.
    k_c_N_per_mm : Table S2 compression constant (F~ per unit z~), N/mm.
    stiffness_N_per_mm : physical compression stiffness dF/dz, N/mm.
    stored_energy_mJ : compression work from z0 to flat, mJ.
    mass_g : spring mass M, g; mass_source says where it comes from.
    params_source : where z~0 and k_c come from.
    """

    name: str
    description: Description
    z0_ratio: float
    z0_mm: float
    k_c_N_per_mm: float
    stiffness_N_per_mm: float
    stored_energy_mJ: float
    mass_g: float
    mass_source: str
    params_source: str


def ejector_spring(
    spring: Design | ParallelOrigamiSpring,
    *,
    params: MechanicsParams | None = None,
    description: Description = "paper",
    mass_g: float | None = None,
) -> EjectorSpring:
    """Collect z0, k_c, stiffness, stored energy and mass of an IOS/RIOS or a POS.

    ``params`` defaults to Table S2 (:func:`~origami_spring.mechanics.preset_params`); ``mass_g``
    overrides the mass (Table S3 / sheet otherwise).
    """
    desc = check_description(description)
    if mass_g is not None:
        check_number("spring_mass", mass_g, MASS_RANGE_G, "a mass in g")
    if isinstance(spring, ParallelOrigamiSpring):
        m, m_src = spring.mass_g, ("Table S3" if spring.mass_g_given is not None else "sheet area")
        z0_ratio, z0_mm, k_c = spring.z0, spring.free_length_mm, spring.k_c_N_per_mm
        stiffness = spring.stiffness_N_per_mm
        energy, source = spring.compression_energy_mJ, spring.params_source + "; zig-zag kinematics, lambda = 1"
    else:
        p = preset_params(spring) if params is None else params
        if not (math.isfinite(p.k_c_N_per_mm) and p.k_c_N_per_mm > 0):
            raise invalid("k_c", p.k_c_N_per_mm, f"a positive compression constant (none known for {spring.name})")
        m, m_src = spring_mass_g(spring)
        z0_ratio, z0_mm, k_c = p.z0, float(extension_mm(spring, p.z0, desc)[0]), p.k_c_N_per_mm
        stiffness = float(stiffness_N_per_mm(spring, p, 0.0, desc)[0])
        energy, source = compression_work_mJ(spring, p, desc), p.source
    if mass_g is not None:
        m, m_src = float(mass_g), "given"
    return EjectorSpring(spring.name, desc, z0_ratio, z0_mm, k_c, stiffness, energy, m, m_src, source)


@dataclass(frozen=True)
class Ejection:
    """Ejection distance of one spring under both variants.

    Attributes
    ----------
    spring : EjectorSpring
    projectile_g : m, g.  mu : friction coefficient.  efficiency : eta of the ``energy`` variant.
    x_eq9_mm, x_energy_mm : ejection distance, mm (>= 0).
    ejects_eq9, ejects_energy : False where the raw value was <= 0.
    mu_for_ratio_eq9, mu_for_ratio_energy : friction coefficient that would give x_ej / z0 equal to
        ``target_ratio`` (Fig. 4a: just over 3 for RIOS-4), for reading the figure.
    target_ratio : the x_ej / z0 used for the two ``mu_for_ratio`` values.
    """

    spring: EjectorSpring
    projectile_g: float
    mu: float
    efficiency: float
    x_eq9_mm: float
    x_energy_mm: float
    ejects_eq9: bool
    ejects_energy: bool
    mu_for_ratio_eq9: float
    mu_for_ratio_energy: float
    target_ratio: float

    @property
    def ratio_eq9(self) -> float:
        """x_ej / z0 by Eq. (9) as printed."""
        return self.x_eq9_mm / self.spring.z0_mm

    @property
    def ratio_energy(self) -> float:
        """x_ej / z0 by the consistent energy balance."""
        return self.x_energy_mm / self.spring.z0_mm

    def _variant(self, name: str, x_mm: float, ratio: float, ejects: bool, mu: float) -> dict[str, Any]:
        target = {"target": self.target_ratio, "mu": mu}
        return {"name": name, "x_ej_mm": x_mm, "x_ej_over_z0": ratio, "ejects": ejects, "mu_for_x_over_z0": target}

    def to_record(self) -> dict[str, Any]:
        """JSON-ready dict (the ``eject --json`` output)."""
        s = self.spring
        return {
            "type": s.name,
            "description": s.description,
            "z0_ratio": s.z0_ratio,
            "z0_mm": s.z0_mm,
            "k_c_N_per_mm": s.k_c_N_per_mm,
            "stiffness_N_per_mm": s.stiffness_N_per_mm,
            "stored_energy_mJ": s.stored_energy_mJ,
            "spring_mass_g": s.mass_g,
            "spring_mass_source": s.mass_source,
            "params_source": s.params_source,
            "projectile_g": self.projectile_g,
            "mu": self.mu,
            "efficiency": self.efficiency,
            "eq9": self._variant(
                "Eq. 9 as printed: x = z0 (k_c z0 - mu M g) / (2 mu m g)",
                self.x_eq9_mm,
                self.ratio_eq9,
                self.ejects_eq9,
                self.mu_for_ratio_eq9,
            ),
            "energy": self._variant(
                "energy balance: eta W = mu m g x + mu M g z0 / 2, W = compression work (ERRATA 13)",
                self.x_energy_mm,
                self.ratio_energy,
                self.ejects_energy,
                self.mu_for_ratio_energy,
            ),
        }


def eject(
    spring: EjectorSpring,
    *,
    projectile_g: float = DEFAULT_PROJECTILE_G,
    mu: float = DEFAULT_MU,
    efficiency: float = 1.0,
    target_ratio: float = 3.0,
) -> Ejection:
    """Ejection distance by Eq. (9) and by the consistent energy balance (module docstring)."""
    if not isinstance(spring, EjectorSpring):
        raise invalid("spring", spring, "an EjectorSpring (from origami_spring.ejector_spring(design))")
    check_number("projectile", projectile_g, MASS_RANGE_G, "a mass in g")
    check_number("mu", mu, FRICTION_RANGE, "a friction coefficient")
    if not (isinstance(efficiency, (int, float)) and math.isfinite(efficiency) and 0 < efficiency <= 1):
        raise invalid("efficiency", efficiency, "a number in (0, 1]")
    if not (math.isfinite(target_ratio) and target_ratio > 0):
        raise invalid("target_ratio", target_ratio, "a positive x_ej / z0")
    z0 = spring.z0_mm
    mg = projectile_g * _G_N_PER_G  # N
    big_mg = spring.mass_g * _G_N_PER_G  # N
    raw_eq9 = z0 * (spring.k_c_N_per_mm * z0 - mu * big_mg) / (2 * mu * mg)
    raw_energy = (efficiency * spring.stored_energy_mJ - 0.5 * mu * big_mg * z0) / (mu * mg)
    # x / z0 = R  <=>  mu = k_c z0 / (M g + 2 m g R)  (Eq. 9);  mu = eta W / (z0 (m g R + M g / 2))
    mu_eq9 = spring.k_c_N_per_mm * z0 / (big_mg + 2 * mg * target_ratio)
    mu_energy = efficiency * spring.stored_energy_mJ / (z0 * (mg * target_ratio + 0.5 * big_mg))
    return Ejection(
        spring=spring,
        projectile_g=float(projectile_g),
        mu=float(mu),
        efficiency=float(efficiency),
        x_eq9_mm=max(raw_eq9, 0.0),
        x_energy_mm=max(raw_energy, 0.0),
        ejects_eq9=raw_eq9 > 0,
        ejects_energy=raw_energy > 0,
        mu_for_ratio_eq9=mu_eq9,
        mu_for_ratio_energy=mu_energy,
        target_ratio=float(target_ratio),
    )


def ejection_ranking(
    *,
    projectile_g: float = DEFAULT_PROJECTILE_G,
    mu: float = DEFAULT_MU,
    efficiency: float = 1.0,
    description: Description = "paper",
) -> dict[str, list[Ejection]]:
    """The six paper springs (r0 = 10 mm, n = 8, Table S2/S3) plus POS, ranked by x_ej / z0.

    Returns ``{"eq9": [...], "energy": [...]}``, best first.
    """
    springs: list[Design | ParallelOrigamiSpring] = [*(Design.from_type(t) for t in PAPER_TYPES), paper_pos()]
    results = [
        eject(ejector_spring(s, description=description), projectile_g=projectile_g, mu=mu, efficiency=efficiency)
        for s in springs
    ]
    return {
        "eq9": sorted(results, key=lambda e: -e.ratio_eq9),
        "energy": sorted(results, key=lambda e: -e.ratio_energy),
    }
