"""Benchmark of the geometry kernel (issue "Foundation ...").

1. Kinematics for 10^6 z~ values: the printed closed form for k = 2 (Eq. 3 + corrected P, Q)
   against the general-k Newton path, same run; target: general within 3x of the closed form.
2. Whole-spring geometry for IOS-8, n = 64 (one z~): time per call; target < 10 ms (60 fps viewer).

Run: ``python benchmarks/bench_geometry.py``.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

from origami_spring import Design, fold
from origami_spring.geometry.kinematics import arc_angles, paper_PQ, radius_ratio_closed_form


def best_of(fn: Callable[[], object], repeat: int = 5) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def closed_form_k2(z: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    r = radius_ratio_closed_form(2, z)
    p, q = paper_PQ(2, z)
    return np.arccos(p), np.arccos(q), r


def main() -> dict[str, float]:
    z = np.random.default_rng(0).uniform(0.0, 0.999, 1_000_000)
    t_closed = best_of(lambda: closed_form_k2(z))
    t_general = best_of(lambda: arc_angles(2, z))
    ratio = t_general / t_closed
    print(f"kinematics, 1e6 z~, k=2: closed form {t_closed * 1e3:.1f} ms, general Newton {t_general * 1e3:.1f} ms")
    print(f"  ratio general/closed = {ratio:.2f} (target <= 3)")
    for k in (3, 4, 8):
        print(f"  general path k={k}: {best_of(lambda k=k: arc_angles(k, z)) * 1e3:.1f} ms")
    d = Design.from_type("IOS-8", r0_mm=10.0, cells=64)
    fold(d, 0.5)  # warm the topology cache (built once per design)
    t_fold = best_of(lambda: fold(d, 0.5), repeat=50)
    n_vertices = fold(d, 0.5).vertices_coords.shape[1]
    print(f"whole spring IOS-8 n=64 ({n_vertices} vertices): {t_fold * 1e3:.2f} ms per call (target < 10 ms)")
    return {"closed_s": t_closed, "general_s": t_general, "ratio": ratio, "fold_ms": t_fold * 1e3}


if __name__ == "__main__":
    main()
