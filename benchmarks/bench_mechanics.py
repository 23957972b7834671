"""Mechanics model throughput against v0.1.0, measured in one run (Eqs. 6-8, Table S2 presets).

1. Force curve F(z~) for 10^6 z~ values, each of the six paper types.
2. Stiffness dF/dz for 10^6 z~ values (IOS-4, RIOS-6): second derivatives of the energy.
3. A least-squares fit (z~0, k_c, k_F, k_B) on 10^4 noisy synthetic points (IOS-4 and RIOS-6).

Each figure the min of 2 calls in a child; children of this version and of v0.1.0 interleaved,
min over 4 rounds (see bench_geometry.py).
Run: ``.venv/bin/python benchmarks/bench_mechanics.py``.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_geometry import best_of, compare, report

TYPES = ("IOS-4", "RIOS-4", "IOS-6", "RIOS-6", "IOS-8", "RIOS-8")


def child() -> dict[str, float]:
    import numpy as np

    from origami_spring import Design
    from origami_spring.mechanics import fit_curve, force_N, preset_params, stiffness_N_per_mm

    z = np.linspace(0.0, 0.95, 10**6)
    out: dict[str, float] = {}
    for name in TYPES:
        d = Design.from_type(name)
        p = preset_params(d)
        out[f"force_{name}"] = best_of(lambda d=d, p=p: force_N(d, p, z), 2)
        out[f"force_{name}_check"] = float(force_N(d, p, 0.8)[0])
    for name in ("IOS-4", "RIOS-6"):
        d = Design.from_type(name)
        p = preset_params(d)
        out[f"stiffness_{name}"] = best_of(lambda d=d, p=p: stiffness_N_per_mm(d, p, z), 2)
        out[f"stiffness_{name}_check"] = float(stiffness_N_per_mm(d, p, 0.6)[0])
    rng = np.random.default_rng(0)
    for name in ("IOS-4", "RIOS-6"):
        d = Design.from_type(name)
        p = preset_params(d)
        zz = np.sort(rng.uniform(0.0, 0.8, 10**4))
        ff = force_N(d, p, zz) + rng.normal(0.0, 0.02, zz.size)
        t0 = time.perf_counter()
        r = fit_curve(d, zz, ff)
        out[f"fit_{name}"] = time.perf_counter() - t0
        out[f"fit_{name}_check"] = float(r.params.z0)
    return out


LABELS = {
    **{f"force_{n}": f"force curve 1e6 z~, {n}" for n in TYPES},
    **{f"stiffness_{n}": f"stiffness 1e6 z~, {n}" for n in ("IOS-4", "RIOS-6")},
    **{f"fit_{n}": f"fit 1e4 points, {n}" for n in ("IOS-4", "RIOS-6")},
    **{f"force_{n}_check": f"check: F(0.8), {n}, N" for n in TYPES},
    **{f"stiffness_{n}_check": f"check: dF/dz(0.6), {n}, N/mm" for n in ("IOS-4", "RIOS-6")},
    **{f"fit_{n}_check": f"check: fitted z~0, {n}" for n in ("IOS-4", "RIOS-6")},
}


def main() -> None:
    if "--child" in sys.argv:
        print(json.dumps(child()))
        return
    new, old = compare(__file__, rounds=4)
    report(new, old, LABELS)


if __name__ == "__main__":
    main()
