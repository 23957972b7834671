"""Report tables of the robots: Fig. 4a (ejection ranking), Fig. 5b/5c (crawler), Fig. 6 (transformer)."""

from __future__ import annotations

import numpy as np

from origami_spring.geometry.design import Design
from origami_spring.geometry.kinematics import twist_per_cell_paper_closed_form
from origami_spring.mechanics import preset_params
from origami_spring.report.table import Cell, ReportTable
from origami_spring.robots import (
    CrawlResult,
    Ejection,
    TransformerMotion,
    cliff_crossing,
    transformer_design,
    transformer_motion,
)

__all__ = ["cliff_table", "crawl_table", "ejection_table", "transformer_table"]

#: What the paper says about each spring in Fig. 4a (it prints no bar values).
_FIG4A_PAPER: dict[str, str] = {
    "RIOS-4": "best; x/z0 just over 3",
    **dict.fromkeys(("RIOS-6", "RIOS-8"), "RIOS better than IOS and POS"),
    **dict.fromkeys(("IOS-4", "IOS-6", "IOS-8"), "below RIOS"),
    "POS": "below RIOS (control group)",
}


def ejection_table(ranking: dict[str, list[Ejection]]) -> ReportTable:
    """Fig. 4a: x_ej / z0 and rank of the six springs plus POS under both variants."""
    rank_e = {e.spring.name: i + 1 for i, e in enumerate(ranking["energy"])}
    rows: list[dict[str, Cell]] = [
        {
            "type": e.spring.name,
            "paper (Fig. 4a, text)": _FIG4A_PAPER[e.spring.name],
            "computed z0 (mm)": e.spring.z0_mm,
            "computed M (g)": e.spring.mass_g,
            "computed stored energy (mJ)": e.spring.stored_energy_mJ,
            "computed x/z0 (Eq. 9 as printed)": e.ratio_eq9,
            "computed rank (Eq. 9)": i + 1,
            "computed x/z0 (energy balance)": e.ratio_energy,
            "computed rank (energy)": rank_e[e.spring.name],
            "computed μ giving x/z0 = 3 (Eq. 9)": e.mu_for_ratio_eq9,
            "computed μ giving x/z0 = 3 (energy)": e.mu_for_ratio_energy,
        }
        for i, e in enumerate(ranking["eq9"])
    ]
    e0 = ranking["eq9"][0]
    return ReportTable.from_records(
        "fig4a_ejection",
        "Fig. 4a — ejection x_ej / z0, Eq. 9 as printed vs consistent energy balance (ERRATA 13)",
        rows,
        f"μ = {e0.mu:g} (assumed; the paper states none), m = {e0.projectile_g:g} g (hexagram, Table S3), "
        f"η = {e0.efficiency:g}, paper lengths (z0 = λ l_f z~0). POS: z~0 and k_c assumed equal to IOS-4 "
        "(the paper gives none), mass 0.198 g (Table S3).",
    )


def crawl_table(results: list[CrawlResult]) -> ReportTable:
    """Fig. 5b: u / z0 of head, tail, centre per cycle, energy per cycle; Fig. 5c cliff bounds."""
    rows: list[dict[str, Cell]] = [
        {
            "case": f"{r.design.name} ρ={r.recovery_ratio:g}",
            "figure": "Fig. 5b",
            "cycle": int(r.cycle[i]),
            "paper": "curve only",
            "computed u/z0 head": float(u["head"][i]),
            "computed u/z0 tail": float(u["tail"][i]),
            "computed u/z0 centre": float(u["centre"][i]),
            "computed free z~ before cycle": float(r.free_z[i]),
            "computed stretch energy in cycle (mJ)": (
                None if (r.energy_per_cycle_mJ is None or i == 0) else float(r.energy_per_cycle_mJ[i - 1])
            ),
        }
        for r in results
        for u in (r.u_over_z0,)
        for i in range(r.cycle.size)
    ]
    return ReportTable.from_records(
        "fig5b_crawler",
        "Fig. 5b/5c — crawler: u / z0 per cycle (IOS-8, stretch to z~ = 0.8) and cliff crossing",
        rows,
        "Stretch with the tail fixed, recover with the head fixed. ρ = recovery ratio (1 = perfect; "
        "the paper's Fig. 5a data are not printed).",
    )


def cliff_table(types: tuple[str, ...] = ("IOS-4", "IOS-6", "IOS-8"), target_z: float = 0.8) -> ReportTable:
    """Fig. 5c: bounds on the gap a step-by-step crawl bridges, in free body lengths L0."""
    rows: list[tuple[Cell, ...]] = []
    for name in types:
        d = Design.from_type(name)
        p = preset_params(d)
        c = cliff_crossing(d, z_free=p.z0, target_z=target_z)
        paper = "1.3 L0 step by step, 2.2 L0 leap (IOS-8)" if name == "IOS-8" else None
        rows.append((name, paper, c.body_length_mm, c.stretched_length_mm, c.gap_reach_ratio, c.gap_balance_ratio))
    return ReportTable(
        id="fig5c_cliff",
        title="Fig. 5c — largest gap bridged step by step (in free body lengths L0)",
        columns=(
            "type",
            "paper (Fig. 5c/d)",
            "computed L0 (mm)",
            "computed L(z~ = 0.8) (mm)",
            "computed reach bound (gap / L0)",
            "computed balance bound (gap / L0)",
        ),
        rows=tuple(rows),
        notes="Reach: the stretched body spans the gap. Balance: no external support, the body's midpoint stays "
        "over a ledge while an end hangs (module robots.crawler). The paper's 1.3 L0 lies between the bounds.",
    )


def transformer_table(motion: TransformerMotion | None = None) -> ReportTable:
    """Fig. 6: z = 96.4 z~ and theta = 4 theta~ (paper) vs computed, for a = 10 mm and r0 = 10 mm."""
    m = motion if motion is not None else transformer_motion(transformer_design(), np.linspace(0.1, 0.9, 9))
    m_r0 = transformer_motion(transformer_design(r0_mm=10.0), m.z)
    eq4 = twist_per_cell_paper_closed_form(2, m.z)
    rows: list[tuple[Cell, ...]] = [
        ("λ l_f (mm)", None, 96.4, None, m.lambda_lf_mm, m_r0.lambda_lf_mm, None, None, "ERRATA 12"),
        *(
            (
                "z, θ at z~",
                float(z),
                96.4 * float(z),
                4 * float(eq4[i]),
                float(m.extension_mm_paper[i]),
                float(m_r0.extension_mm_paper[i]),
                float(m.theta_rad_paper[i]),
                float(m.theta_rad_geometric[i]),
                str(m.configuration[i]),
            )
            for i, z in enumerate(m.z)
        ),
    ]
    return ReportTable(
        id="fig6_transformer",
        title="Fig. 6 — transformer (2 × IOS-4, n = 4): extension and rotation of the middle",
        columns=(
            "row",
            "z~",
            "paper z = 96.4 z~ (mm)",
            "paper θ = 4 θ~ (Eq. 4, rad)",
            "computed z (a = 10 mm)",
            "computed z (r0 = 10 mm reading)",
            "computed θ (paper)",
            "computed θ (geometric)",
            "computed configuration",
        ),
        rows=tuple(rows),
        notes=f"Configuration thresholds: box up to z~ = {m.box_until_z:g}, car from z~ = {m.car_from_z:g} "
        "(assumptions: the paper shows Fig. 6c as photographs only).",
    )
