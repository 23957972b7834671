"""Report tables of the mechanics: Table S2 (xi computed vs printed, presets), Table S3, Fig. 3c.

All values come from :mod:`origami_spring.mechanics` (Eqs. 6-8, ERRATA 9-11); the paper columns
are Table S2 / S3 as printed.
"""

from __future__ import annotations

import numpy as np

from origami_spring.geometry.design import PAPER_TYPES, Design
from origami_spring.mechanics import TABLE_S2, force_per_crease_length, preset_params, xi_from_z0
from origami_spring.report.table import Cell, ReportTable
from origami_spring.robots.ejector import spring_mass_g
from origami_spring.robots.pos import TABLE_S3_POS_MASS_G, paper_pos

__all__ = ["FIG3C_Z", "fig3c_table", "table_s2", "table_s3"]

#: z~ values tabulated for Fig. 3c.
FIG3C_Z: tuple[float, ...] = (0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8)


def table_s2() -> ReportTable:
    """Table S2: z~0, xi_F / xi_B printed vs computed from z~0 (ERRATA 10), and the presets."""
    rows: list[tuple[Cell, ...]] = []
    for name in PAPER_TYPES:
        row = TABLE_S2[name]
        xi_f, xi_b = xi_from_z0(name, row.z0)
        p = preset_params(name)
        rows.append(("z~0", name, row.z0, p.z0, None, "preset"))
        rows.append(("ξ_F", name, row.xi_F, xi_f, xi_f - row.xi_F, "computed from z~0: F~(z~0) = 0"))
        dxi_b = None if (xi_b is None or row.xi_B is None) else xi_b - row.xi_B
        how_b = "computed from z~0" if xi_b is not None else "RIOS: no buckling term"
        rows.append(("ξ_B", name, row.xi_B, xi_b, dxi_b, how_b))
        rows.append(("k_c (N/mm)", name, row.k_c, p.k_c_N_per_mm, None, "preset (fitted by the paper)"))
        rows.append(("k_F (N/rad)", name, row.k_F, p.k_F_N_per_rad, None, "preset (fitted by the paper)"))
        rows.append(("k_B (N/rad)", name, row.k_B, p.k_B_N_per_rad, None, "preset" if row.k_B else "RIOS: none"))
    return ReportTable(
        id="table_s2",
        title="Table S2 — mechanical parameters: exponents computed from z~0 vs printed",
        columns=("quantity", "type", "paper (Table S2)", "computed", "computed − paper", "how"),
        rows=tuple(rows),
        notes="ERRATA 9-10: the A1…C2 rows of Table S2 are garbled; the model uses ξ computed from the "
        "printed z~0 (so F~ is continuous at z~0). Seven of nine printed ξ reproduce within 0.002.",
    )


def table_s3() -> ReportTable:
    """Table S3 masses vs sheet area x thickness x density (``Design.mass_g``)."""
    rows: list[tuple[Cell, ...]] = []
    for name in PAPER_TYPES:
        d = Design.from_type(name)
        m, src = spring_mass_g(d)
        rows.append((name, m, d.mass_g, d.mass_g / m - 1.0, f"{src}; computed = {d.sheet_area_mm2:.0f} mm² sheet"))
    pos = paper_pos()
    rows.append(
        (
            "POS",
            TABLE_S3_POS_MASS_G,
            pos.mass_from_material_g,
            pos.mass_from_material_g / TABLE_S3_POS_MASS_G - 1.0,
            "two ribbons of 2n squares as IOS-4: the printed mass is half of that sheet",
        )
    )
    rows.append(("origami hexagram (projectile)", 0.362, None, None, "Table S3; not modelled (used as m)"))
    return ReportTable(
        id="table_s3",
        title="Table S3 — masses (g), r0 = 10 mm, n = 8",
        columns=("structure", "paper mass (g)", "computed mass from sheet (g)", "computed / paper − 1", "note"),
        rows=tuple(rows),
        notes="Sheet: 0.1 mm paper, density 6.09e-4 g/mm³ (least-squares fit to the IOS masses, Material).",
    )


def fig3c_table(z_values: tuple[float, ...] = FIG3C_Z) -> ReportTable:
    """Fig. 3c: F~ (N/mm) vs z~ of the six types from the presets, compression and tension branches."""
    rows: list[tuple[Cell, ...]] = []
    zs = np.array(z_values)
    for name in PAPER_TYPES:
        d = Design.from_type(name)
        p = preset_params(d)
        f_paper = force_per_crease_length(d, p, zs, "paper")
        f_geo = force_per_crease_length(d, p, zs, "geometric")
        f0 = float(force_per_crease_length(d, p, p.z0)[0])
        rows.append((name, p.z0, "F~ = 0 at z~0 (free state)", f0, f0, "both branches meet at z~0"))
        for i, z in enumerate(z_values):
            branch = "compression (Eq. 6)" if z < p.z0 else "tension (Eq. 8)"
            rows.append((name, z, "curve only (Fig. 3c)", float(f_paper[i]), float(f_geo[i]), branch))
    return ReportTable(
        id="fig3c_force",
        title="Fig. 3c — force per primary-crease length F~ (N/mm) vs z~, Table S2 presets",
        columns=("type", "z~", "paper", "computed F~ (paper λ)", "computed F~ (geometric λ)", "branch"),
        rows=tuple(rows),
        notes="Tension branch Eq. 8 with the whole spring's λ l_f (ERRATA 11); the paper plots curves only.",
    )
