"""Report tables of the geometry: Table S1 (k = 2-4, plus k = 5, 6 as ours), Fig. 2c/f/i, S6, S10, S11.

Every number comes from :mod:`origami_spring.geometry.kinematics` / :mod:`origami_spring.geometry.folded`; the
"paper" columns evaluate the formulas exactly as printed (Table S1, Eq. 3/S6/S10/S14, Eq. 4) and,
where ERRATA 2-3 correct a misprint, also the corrected formula.
"""

from __future__ import annotations

import math

import numpy as np

from origami_spring.geometry.design import Design, paper_lambda
from origami_spring.geometry.folded import folding_angles
from origami_spring.geometry.kinematics import (
    kinematics,
    paper_PQ,
    paper_PQ_printed,
    radius_ratio,
    radius_ratio_closed_form,
    twist_per_cell_paper_closed_form,
)
from origami_spring.report.table import Cell, ReportTable

__all__ = ["FIG2_Z", "TABLE_S1_Z", "fig2_table", "fold_angle_table", "radius_table", "table_s1"]

#: z~ at which Table S1's z~-dependent rows are evaluated.
TABLE_S1_Z: float = 0.5
#: z~ values tabulated for the curve figures.
FIG2_Z: tuple[float, ...] = (0.1, 0.25, 0.5, 0.7, 0.9)

#: Table S1 rows a / r0, sin(phi')/z~, l_f/(a n) as printed, keyed by k.
_PRINTED: dict[int, tuple[float, float, float]] = {
    2: (math.sqrt(2), 1 / 3, 2.0),
    3: (1.0, 1 / 2, 2 * math.sqrt(3)),
    4: (math.sqrt(2 - math.sqrt(2)), 3 / 5, 2 * (math.sqrt(2) + 1)),
}


def _f(x: object) -> float:
    return float(np.asarray(x, dtype=float).reshape(-1)[0])


def table_s1(ks: tuple[int, ...] = (2, 3, 4, 5, 6)) -> ReportTable:
    """Table S1, every row, for k = 2, 3, 4 (paper) and k = 5, 6 (ours, general k, ERRATA 1)."""
    z = TABLE_S1_Z
    rows: list[tuple[Cell, ...]] = []
    for k in ks:
        d = Design.from_type(f"IOS-{2 * k}")
        kin = kinematics(d, z)
        paper = k in (2, 3, 4)
        src = "Table S1" if paper else "ours (general k, ERRATA 1; not in the paper)"
        a_r0, sin_r, lf_an = _PRINTED.get(k, (None, None, None))

        def row(q: str, printed: Cell, corrected: Cell, comp: Cell, geo: Cell, note: str, t: str = d.name) -> None:
            rows.append((q, t, printed, corrected, comp, geo, note))

        row("a / r0", a_r0, a_r0, d.side_mm / d.r0_mm, None, src)
        row("sin φ' / sin φ", sin_r, sin_r, _f(np.sin(kin.phi_prime)) / z, None, src + " (ERRATA 1: (k-1)/(k+1))")
        rr = _f(radius_ratio_closed_form(k, z)) if paper else None
        row(f"r / r0 at z~ = {z}", rr, rr, _f(radius_ratio(k, z)), None, src + "; computed = circumference condition")
        if paper:
            p0, q0 = paper_PQ_printed(k, 0.0)
            pc, qc = paper_PQ(k, 0.0)
            kin0 = kinematics(d, 0.0)
            note = {2: "ERRATA 2 (Q4)", 3: "ERRATA 3 (P6, Q6)", 4: "as printed"}[k]
            row("P = cos α at z~ = 0", _f(p0), _f(pc), _f(np.cos(kin0.alpha)), None, note)
            row("Q = cos β at z~ = 0", _f(q0), _f(qc), _f(np.cos(kin0.beta)), None, note)
            tw_p: Cell = _f(twist_per_cell_paper_closed_form(k, z, printed=True))
            tw_c: Cell = _f(twist_per_cell_paper_closed_form(k, z))
        else:
            tw_p = tw_c = None
        row(
            f"θ~ at z~ = {z} (rad/cell)",
            tw_p,
            tw_c,
            _f(kin.twist_per_cell_paper),
            _f(kin.twist_per_cell_geometric),
            "Eq. 4 / Table S1 (NaN: printed P, Q not cosines); geometric = (k-1)(β-α), ERRATA 5",
        )
        row("l_f / (a n)", lf_an, lf_an, d.l_f_mm / (d.side_mm * d.cells), None, src)
        lam = paper_lambda(k)
        row(
            "λ",
            lam,
            lam,
            kin.lambda_paper,
            d.lambda_geometric,
            src
            + ("; computed (paper) = Table S1" if paper else "; paper description falls back to geometric")
            + ", geometric = lattice (ERRATA 6)",
        )
    return ReportTable(
        id="table_s1",
        title="Table S1 — geometric parameters (k = 2, 3, 4 paper; k = 5, 6 ours)",
        columns=(
            "quantity",
            "type",
            "paper (Table S1 as printed)",
            "paper (corrected, ERRATA 2-3)",
            "computed (paper description)",
            "computed (geometric)",
            "source",
        ),
        rows=tuple(rows),
        notes=f"z~-dependent rows at z~ = {z}; r0 = 10 mm, n = 8 (the ratios do not depend on size).",
    )


def fig2_table(z_values: tuple[float, ...] = FIG2_Z) -> ReportTable:
    """Fig. 2c/f/i: twist per cell θ~ vs z~ for IOS-4/6/8 — Eq. 4 closed form vs both descriptions."""
    rows: list[dict[str, Cell]] = []
    for k, panel in ((2, "2c"), (3, "2f"), (4, "2i")):
        d = Design.from_type(f"IOS-{2 * k}")
        kin = kinematics(d, np.array(z_values))
        eq4 = twist_per_cell_paper_closed_form(k, np.array(z_values))
        rows += [
            {
                "figure": f"Fig. {panel}",
                "type": d.name,
                "z~": z,
                "paper θ~ (Eq. 4, corrected P, Q)": float(eq4[i]),
                "computed θ~ (paper description)": float(kin.twist_per_cell_paper[i]),
                "computed θ~ (geometric)": float(kin.twist_per_cell_geometric[i]),
                "computed z / l_f (paper, = λ z~)": float(kin.length_paper_mm[i] / d.l_f_mm),
                "computed z / l_f (geometric)": float(kin.length_geometric_mm[i] / d.l_f_mm),
            }
            for i, z in enumerate(z_values)
        ]
    return ReportTable.from_records(
        "fig2_twist",
        "Fig. 2c/f/i — twist per cell θ~ (rad) and z / l_f vs z~",
        rows,
        "The paper plots these as curves (experiment, FEA, model); the model curve is Eq. 4.",
    )


def radius_table(z_values: tuple[float, ...] = FIG2_Z) -> ReportTable:
    """Fig. S6: r / r0 vs z~ — printed closed forms (Eq. 3, S6, S10, S14) vs the circumference solve."""
    rows: list[tuple[Cell, ...]] = []
    for k in (2, 3, 4, 5, 6):
        zs = np.array(z_values)
        closed = radius_ratio_closed_form(k, zs) if k <= 4 else None
        num = radius_ratio(k, zs)
        for i, z in enumerate(z_values):
            rows.append((f"IOS-{2 * k}", z, None if closed is None else float(closed[i]), float(num[i])))
    return ReportTable(
        id="fig_s6_radius",
        title="Fig. S6 — r / r0 vs z~",
        columns=("type", "z~", "paper r/r0 (closed form S6/S10/S14)", "computed r/r0 (circumference condition)"),
        rows=tuple(rows),
        notes="IOS-10 and IOS-12: ours (the paper has no closed form).",
    )


def fold_angle_table(z_values: tuple[float, ...] = FIG2_Z) -> ReportTable:
    """Figs S10, S11: ω_B (IOS) and ω_2 (RIOS), plus ω_1 = φ + φ' vs the true dihedral (ERRATA 8)."""
    rows: list[dict[str, Cell]] = []
    for name in ("IOS-4", "IOS-6", "IOS-8", "RIOS-4", "RIOS-6", "RIOS-8"):
        d = Design.from_type(name)
        ang = folding_angles(d, np.array(z_values))
        rows += [
            {
                "type": name,
                "z~": z,
                "paper": "curve only (Fig. S10/S11)",
                "computed ω_B (S16/S19/S22)": float(ang.omega_b[i]) if not d.rigidized else None,
                "computed ω_2 (S17/S20/S23)": float(ang.omega2[i]) if d.rigidized else None,
                "computed ω_1 = φ + φ'": float(ang.omega1[i]),
                "computed ω_1 true dihedral (ERRATA 8)": float(ang.omega1_dihedral[i]),
            }
            for i, z in enumerate(z_values)
        ]
    return ReportTable.from_records(
        "fig_s10_s11_angles",
        "Figs S10/S11 — folding angles (rad) vs z~",
        rows,
        "The paper gives these only as curves; values are from the folded 3D coordinates.",
    )
