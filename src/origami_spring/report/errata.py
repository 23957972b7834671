"""ERRATA 1-13, each with the numbers this library computes as evidence (one table row per item)."""

from __future__ import annotations

import math

import numpy as np

from origami_spring.geometry.design import PAPER_TYPES, Design
from origami_spring.geometry.folded import fold, folding_angles
from origami_spring.geometry.kinematics import (
    kinematics,
    paper_PQ,
    paper_PQ_printed,
    radius_ratio,
    radius_ratio_closed_form,
)
from origami_spring.geometry.pattern import regular_polygon
from origami_spring.mechanics import TABLE_S2, length_scale_mm, xi_from_z0
from origami_spring.report.table import Cell, ReportTable
from origami_spring.robots import Ejection, transformer_design, transformer_motion

__all__ = ["errata_table", "facet_flatness_deviation"]


def facet_flatness_deviation(design: Design, z: float) -> float:
    """Largest |distance between two vertices of a facet - same distance in the flat polygon| / a (ERRATA 7)."""
    f = fold(design, z)
    w = f.faces_coords(0)  # (F, 2k, 3)
    n = w.shape[1]
    i, j = np.triu_indices(n, 1)
    d = np.linalg.norm(w[:, i] - w[:, j], axis=-1)
    poly = regular_polygon(design.k, design.side_mm)  # the flat facet of the sheet
    flat = np.linalg.norm(poly[i] - poly[j], axis=-1)
    return float(np.max(np.abs(d - flat)) / design.side_mm)


def errata_table(ranking: dict[str, list[Ejection]]) -> ReportTable:
    """One row per erratum: what the paper prints, what we compute, and how."""
    zs = np.linspace(0.0, 0.95, 96)
    res = max(float(np.max(np.abs(radius_ratio(k, zs) - radius_ratio_closed_form(k, zs)))) for k in (2, 3, 4))
    r0_ok = max(abs(float(radius_ratio(k, 0.0)[0]) - 1.0) for k in range(2, 7))
    q4p, q4c = float(paper_PQ_printed(2, 0.0)[1][0]), float(paper_PQ(2, 0.0)[1][0])
    b0 = float(kinematics(Design.from_type("IOS-4"), 0.0).beta[0])
    p6p, p6c = float(paper_PQ_printed(3, 0.0)[0][0]), float(paper_PQ(3, 0.0)[0][0])
    a0 = float(kinematics(Design.from_type("IOS-6"), 0.0).alpha[0])
    dev, ratios, lam_txt, fea = 0.0, [], [], []
    for k in (2, 3, 4):
        d = Design.from_type(f"IOS-{2 * k}")
        kin, (p, q) = kinematics(d, zs), paper_PQ(k, zs)
        dev = max(dev, float(np.max(np.abs(p - np.cos(kin.alpha)))), float(np.max(np.abs(q - np.cos(kin.beta)))))
        kin = kinematics(d, 0.5)
        ratios.append(f"{float(kin.twist_per_cell_paper[0] / kin.twist_per_cell_geometric[0]):.4f}")
        lam_txt.append(f"{d.lambda_geometric:.4f}")
        z0 = TABLE_S2[d.name].z0
        fea.append(
            f"{d.name}: {length_scale_mm(d, 'paper') * (0.8 - z0):.0f} / "
            f"{length_scale_mm(d, 'geometric') * (0.8 - z0):.0f}"
        )
    flat = [
        f"{n}: {100 * facet_flatness_deviation(Design.from_type(n), 0.5):.1f}%" for n in ("IOS-4", "IOS-6", "IOS-8")
    ]
    ang = folding_angles(Design.from_type("IOS-4"), 0.5)
    r0a = Design.from_type("IOS-8").r0_mm / Design.from_type("IOS-8").side_mm
    ok, bad = 0, []
    for name in PAPER_TYPES:
        row = TABLE_S2[name]
        for label, c, pv in zip(("ξ_F", "ξ_B"), xi_from_z0(name, row.z0), (row.xi_F, row.xi_B), strict=True):
            if c is None or pv is None:
                continue
            if abs(c - pv) <= 0.002:
                ok += 1
            else:
                bad.append(f"{name} {label} {c:.4f} vs {pv}")
    d4 = Design.from_type("IOS-4")
    whole, cell = length_scale_mm(d4, "paper"), length_scale_mm(d4.with_cells(1), "paper")
    m_a = transformer_motion(transformer_design(), [0.5])
    m_r = transformer_motion(transformer_design(r0_mm=10.0), [0.5])
    first9, firste = ranking["eq9"][0], ranking["energy"][0]
    rios4 = next(e for e in ranking["eq9"] if e.spring.name == "RIOS-4")
    r4_rank9 = [e.spring.name for e in ranking["eq9"]].index("RIOS-4") + 1
    r4_ranke = [e.spring.name for e in ranking["energy"]].index("RIOS-4") + 1
    rows: tuple[tuple[Cell, ...], ...] = (
        (
            "1 general k",
            "closed forms Eq. 3, S6, S10, S14 (k = 2, 3, 4)",
            "r/r0 printed closed forms",
            f"max |numeric − closed form| = {res:.1e}; |r(0)/r0 − 1| ≤ {r0_ok:.1e} for k = 2…6",
            "circumference condition (k−1)α + (k+1)β = 2π solved by Newton",
        ),
        (
            "2 Q4 misprint",
            "Table S1 Q4",
            f"Q4(0) = {q4p:.4f}",
            f"main-text Q4(0) = {q4c:.2g}; cos β(0) = {math.cos(b0):.2g}",
            "cos(π/2) = 0 expected",
        ),
        (
            "3 P6/Q6 misprint",
            "Table S1 P6, Q6",
            f"P6(0) = {p6p:.4g}",
            f"corrected P6(0) = {p6c:.4g}; cos α(0) = {math.cos(a0):.4g}",
            "P6 = 1 − 4M6²/(3X)",
        ),
        (
            "4 P, Q are cosines",
            "β_B = 2π − P4 (S15)",
            "angles written as P, Q",
            f"max |P − cos α|, |Q − cos β| = {dev:.1e}",
            "k = 2, 3, 4, z~ ∈ [0, 0.95]",
        ),
        (
            "5 twist Eq. 4",
            "θ~ = 2k|β − α| (Eq. 4)",
            "2k/(k−1) = 4, 3, 2.667 times the lattice",
            "paper/geometric at z~ = 0.5: " + ", ".join(ratios),
            "lattice: 2kβ − 2π = (k−1)(β − α)",
        ),
        (
            "6 λ empirical",
            "λ = 1.205, 1.110, 1.007",
            "FEA: 150 mm stretch from free state to z~ = 0.8",
            "λ_geometric = " + ", ".join(lam_txt) + "; stretch z~0→0.8 (mm, paper λ / geometric λ): " + "; ".join(fea),
            "r0 = 10 mm, n = 8",
        ),
        (
            "7 facets not flat",
            "continuum assumes flat facets",
            "≈ 2%, 13%, 21% of a",
            "max in-facet distance change at z~ = 0.5: " + ", ".join(flat),
            "folded 3D lattice vs regular polygon",
        ),
        (
            "8 ω1 approximation",
            "ω1 = φ + φ'",
            "0.691 vs 0.701 rad (IOS-4, z~ = 0.5)",
            f"φ + φ' = {float(ang.omega1[0]):.4f}, true dihedral = {float(ang.omega1_dihedral[0]):.4f} rad",
            "dihedral from the 3D facets",
        ),
        (
            "9 Table S2 garbled",
            "IOS-8 B2 prefactor 2^(3/4) + 2^(5/4)",
            f"{2**0.75 + 2**1.25:.4f} (implies r0/a = {(2**0.75 + 2**1.25) / 2:.4f})",
            f"2 r0/a = {2 * r0a:.4f} with r0/a = √(1 + 1/√2) = {r0a:.4f}",
            "B2 = (2 r0/a) ω_B²/z~ from Eq. 7",
        ),
        (
            "10 ξ from z~0",
            "Table S2 ξ_F, ξ_B",
            "9 printed values",
            f"{ok} of {ok + len(bad)} reproduce within 0.002; not: " + "; ".join(bad),
            "F~(z~0) = 0, see table_s2",
        ),
        (
            "11 Eq. 8 prefactor",
            "1/(λ l_f|n=1)",
            f"one cell: {cell:.2f} mm (IOS-4)",
            f"whole spring λ l_f = {whole:.2f} mm (factor {whole / cell:.0f} = n)",
            "only rescales k_F, k_B",
        ),
        (
            "12 transformer",
            "z = 96.4 z~ (mm), r0 = 10 mm, n = 4",
            "96.4 mm",
            f"a = 10 mm: {m_a.lambda_lf_mm:.2f} mm; r0 = 10 mm: {m_r.lambda_lf_mm:.2f} mm",
            "λ l_f = 1.205 · 2 a n",
        ),
        (
            "13 ejector Eq. 9",
            "x_ej = z0(k_c z0 − μMg)/(2μmg)",
            "RIOS-4 best, x/z0 just over 3",
            f"first: {first9.spring.name} (Eq. 9, x/z0 = {first9.ratio_eq9:.0f}), {firste.spring.name} (energy, "
            f"x/z0 = {firste.ratio_energy:.0f}); RIOS-4 ranks {r4_rank9} / {r4_ranke}; x/z0 = 3 for RIOS-4 needs "
            f"μ = {rios4.mu_for_ratio_eq9:.1f} (Eq. 9) or {rios4.mu_for_ratio_energy:.1f} (energy, η = 1)",
            f"μ = {first9.mu:g}, m = {first9.projectile_g:g} g",
        ),
    )
    return ReportTable(
        id="errata",
        title="Errata — each item with the computed evidence",
        columns=("erratum", "paper statement", "paper value", "computed evidence", "how"),
        rows=rows,
        notes="Items from /work/shared/paper/ERRATA.md, recomputed by this library at report time.",
    )
