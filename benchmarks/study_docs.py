"""Findings study: prints every derived number quoted in docs/mechanics.md and docs/robots.md
that no single CLI command prints (not a timing benchmark; `make bench` does not run it).

Run: ``.venv/bin/python benchmarks/study_docs.py``

1. The Table S2 findings table of docs/mechanics.md (xi computed vs printed, dF/dz below/above
   z~0, F~(0.8), F(0.8), compression work), r0 = 10 mm, n = 8, paper description.
2. ERRATA 10 details: |dxi/dz~0|, the rounding bound, the z~0 the printed xi_F of RIOS-4/RIOS-6
   would need, xi_F with dihedral angles and without the C terms.
3. Orderings of the Fig. 3c text on 2001 z~ in [0, 0.95]; monotonicity; F~(0).
4. Accuracy of the tension stiffness' second derivative (h = 1e-5) against Richardson.
5. n-dependence of Eq. 6 / Eq. 8 (F at z~ = 0.1, 0.8 and dF/dz for n = 4, 8, 16).
6. Ejector: efficiency eta giving x/z0 = 3 for RIOS-4 at mu = 0.3; k_c z0; POS sheet mass.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import brentq

from origami_spring import PAPER_TYPES, Design
from origami_spring.constants import GRAVITY_MM_S2
from origami_spring.mechanics import (
    TABLE_S2,
    coefficients,
    compression_work_mJ,
    extension_mm,
    force_N,
    force_per_crease_length,
    paper_mass_g,
    preset_params,
    shape_terms,
    stiffness_N_per_mm,
    xi_from_z0,
)
from origami_spring.robots import paper_pos


def _xi_table() -> None:
    print("# 1. Table S2 findings (docs/mechanics.md)")
    print(
        "type    z0     xiF     printed  d       xiB     printed  d       dF/dz<  dF/dz>  ratio F~(.8)  F(.8)  W(z0->0)"
    )
    for name in PAPER_TYPES:
        d = Design.from_type(name, r0_mm=10.0, cells=8)
        p = preset_params(d)
        row = TABLE_S2[name]
        below = stiffness_N_per_mm(d, p, [p.z0 - 0.01])[0]
        above = stiffness_N_per_mm(d, p, [p.z0])[0]
        xb = "   -        -        -    "
        if p.xi_B is not None and row.xi_B is not None:
            xb = f"{p.xi_B:7.4f} {row.xi_B:7.3f} {abs(p.xi_B - row.xi_B):7.5f}"
        assert p.xi_F is not None
        print(
            f"{name:7} {p.z0:.3f} {p.xi_F:7.4f} {row.xi_F:7.3f} {abs(p.xi_F - row.xi_F):7.5f} {xb} "
            f"{below:.4f}  {above:.4f}  {above / below:.2f}  {force_per_crease_length(d, p, [0.8])[0]:.4f}  "
            f"{force_N(d, p, [0.8])[0]:6.3f}  {compression_work_mJ(d, p):6.1f} mJ"
        )


def _errata10() -> None:
    print("\n# 2. ERRATA 10: sensitivity, rounding bound, what the printed xi_F would need")
    worst = 0.0
    for name in PAPER_TYPES:
        d = Design.from_type(name)
        row = TABLE_S2[name]
        h = 1e-4
        hi, lo = xi_from_z0(d, row.z0 + h), xi_from_z0(d, row.z0 - h)
        dfd = (hi[0] - lo[0]) / (2 * h)
        worst = max(worst, abs(dfd))
        text = f"{name:7} dxi_F/dz0 {dfd:7.3f}"
        if hi[1] is not None and lo[1] is not None:
            dbd = (hi[1] - lo[1]) / (2 * h)
            worst = max(worst, abs(dbd))
            text += f"  dxi_B/dz0 {dbd:7.3f}"
        dihedral = preset_params(d, angles="dihedral").xi_F
        text += f"  xi_F dihedral {dihedral:.3f}"
        if d.rigidized:
            need = brentq(lambda z, d=d, t=row.xi_F: xi_from_z0(d, z)[0] - t, 0.2, 0.6)
            c = coefficients(d, np.array([row.z0]))
            text += f"  printed xi_F needs z0 = {need:.3f}; without C terms xi_F = {-c.A1[0] / c.A2[0]:.3f}"
        print(text)
    print(f"max |dxi/dz0| = {worst:.3f}; rounding bound 0.0005 + 0.0005 * max = {0.0005 * (1 + worst):.5f}")


def _orderings() -> None:
    print("\n# 3. Orderings (Fig. 3c text), 2001 z~ in [0, 0.95]")
    z = np.linspace(0.0, 0.95, 2001)
    f = {n: force_per_crease_length(n, preset_params(n), z) for n in PAPER_TYPES}
    ten = z >= max(row.z0 for row in TABLE_S2.values())

    def below(a: str, b: str) -> bool:
        return bool(np.all(f[a][ten] < f[b][ten]))

    print("tension: IOS-4<IOS-6<IOS-8", below("IOS-4", "IOS-6") and below("IOS-6", "IOS-8"))
    print("tension: RIOS-4<RIOS-6<RIOS-8", below("RIOS-4", "RIOS-6") and below("RIOS-6", "RIOS-8"))
    print("tension: RIOS<IOS per shape", all(below(f"RIOS-{k}", f"IOS-{k}") for k in (4, 6, 8)))
    m = (z >= 0.4) & (z <= 0.8)
    gap = {k: float((f[f"IOS-{k}"] - f[f"RIOS-{k}"])[m].mean()) for k in (4, 6, 8)}
    slope = {n: float(np.gradient(f[n], z)[m].mean()) for n in PAPER_TYPES}
    print("mean IOS-RIOS gap of F~ on [0.4, 0.8], N/mm:", {k: round(v, 4) for k, v in gap.items()})
    print("mean dF~/dz~ on [0.4, 0.8], N/mm:", {n: round(v, 4) for n, v in slope.items()})
    print("monotone on [0, 0.95]:", all(bool(np.all(np.diff(v) > 0)) for v in f.values()))
    print("F~(0), N/mm:", {n: round(float(v[0]), 5) for n, v in f.items()})


def _second_derivative() -> None:
    print("\n# 4. g'' by central difference (h = 1e-5) vs Richardson of the exact g' (H = 5e-4)")
    z = np.linspace(0.05, 0.9, 18)
    for name in ("IOS-4", "RIOS-6"):
        d = Design.from_type(name)
        num = shape_terms(d, z, second=True).d2g_F
        assert num is not None

        def cd(h: float, d: Design = d) -> np.ndarray:
            return np.asarray((shape_terms(d, z + h).dg_F - shape_terms(d, z - h).dg_F) / (2 * h))

        ref = (4 * cd(2.5e-4) - cd(5e-4)) / 3
        print(f"{name}: max relative error {np.max(np.abs(num - ref) / np.abs(ref)):.1e}")


def _n_dependence() -> None:
    print("\n# 5. n-dependence (IOS-4): F(0.1), F(0.8) N and dF/dz(0.1) N/mm")
    for n in (4, 8, 16):
        d = Design.from_type("IOS-4", cells=n)
        p = preset_params(d)
        fz = force_N(d, p, [0.1, 0.8])
        k = stiffness_N_per_mm(d, p, [0.1])[0]
        print(f"n = {n:2}: F(0.1) {fz[0]:8.4f}  F(0.8) {fz[1]:.4f}  dF/dz(0.1) {k:.5f}")


def _ejector() -> None:
    print("\n# 6. Ejector (docs/robots.md)")
    mu, m = 0.3, 0.362
    d = Design.from_type("RIOS-4")
    p = preset_params(d)
    z0 = float(extension_mm(d, [p.z0])[0])
    mass = paper_mass_g(d)
    assert mass is not None
    need = (mu * m * GRAVITY_MM_S2 * 3 * z0 + 0.5 * mu * mass * GRAVITY_MM_S2 * z0) * 1e-6  # g mm^2/s^2 -> mJ
    print(f"RIOS-4: efficiency for x/z0 = 3 at mu = 0.3: {need / compression_work_mJ(d, p):.4f}")
    for name in PAPER_TYPES:
        dd = Design.from_type(name)
        pp = preset_params(dd)
        print(f"{name:7} k_c z0 = {pp.k_c_N_per_mm * float(extension_mm(dd, [pp.z0])[0]):.2f} N")
    print(f"POS: sheet mass {paper_pos().mass_from_material_g:.3f} g vs Table S3 0.198 g")


if __name__ == "__main__":
    _xi_table()
    _errata10()
    _orderings()
    _second_derivative()
    _n_dependence()
    _ejector()
