"""Benchmark of the mechanics model (issue 3, "Mechanics: force-extension models ...").

1. Force curve F(z~) (Eqs. 6-8, Table S2 presets) for 10^6 z~ values, each of the six paper types.
2. Stiffness dF/dz for 10^6 z~ values (IOS-4), which needs second derivatives.
3. A least-squares fit (z~0, k_c, k_F, k_B) on 10^4 noisy synthetic points (IOS-4 and RIOS-6).

Run: ``python benchmarks/bench_mechanics.py``.
"""

from __future__ import annotations

import time

import numpy as np

from origami_spring import PAPER_TYPES, Design
from origami_spring.mechanics import fit_curve, force_N, preset_params, stiffness_N_per_mm


def main() -> None:
    z = np.linspace(0.0, 0.95, 10**6)
    for name in PAPER_TYPES:
        d = Design.from_type(name)
        p = preset_params(d)
        t0 = time.perf_counter()
        f = force_N(d, p, z)
        dt = time.perf_counter() - t0
        print(
            f"force curve, 10^6 z~, {name:<7}: {dt:6.2f} s   "
            f"(F(0.8) = {force_N(d, p, 0.8)[0]:.4f} N, all finite: {bool(np.isfinite(f).all())})"
        )
    d = Design.from_type("IOS-4")
    t0 = time.perf_counter()
    stiffness_N_per_mm(d, preset_params(d), z)
    print(f"stiffness,   10^6 z~, IOS-4  : {time.perf_counter() - t0:6.2f} s")
    rng = np.random.default_rng(0)
    for name in ("IOS-4", "RIOS-6"):
        d = Design.from_type(name)
        p = preset_params(d)
        zz = np.sort(rng.uniform(0.0, 0.8, 10**4))
        ff = force_N(d, p, zz) + rng.normal(0.0, 0.02, zz.size)
        t0 = time.perf_counter()
        r = fit_curve(d, zz, ff)
        dt = time.perf_counter() - t0
        print(
            f"fit, 10^4 points, {name:<7}   : {dt:6.2f} s   (z0 = {r.params.z0:.4f} ± {r.stderr['z0']:.1e}, "
            f"k_F = {r.params.k_F_N_per_rad:.4f} ± {r.stderr['k_F_N_per_rad']:.1e}, rmse {r.rmse_N:.4f} N, "
            f"{r.nfev} evaluations)"
        )


if __name__ == "__main__":
    main()
