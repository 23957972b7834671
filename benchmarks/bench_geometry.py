"""Geometry kernel throughput against v0.1.0, measured in one run (issue "One geometry kernel ...").

Workloads (each timed as the min of several repeats inside a child process, children of the two
versions interleaved, min over rounds):

1. kinematics for 10^6 z~: the printed closed form for k = 2 (Eq. 3 + corrected P, Q) and the
   general Newton radius solve for k = 2, 3, 4, 8;
2. whole-spring vertices for IOS-8, n = 64, one z~ (``fold``);
3. folding angles and their d/dz~ for 10^5 z~ (IOS-6, RIOS-8).

The v0.1.0 code runs with its own interpreter (``/tmp/v010/.venv``; created from commit 441ed73
with ``git worktree add`` when absent). Run: ``.venv/bin/python benchmarks/bench_geometry.py``.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from collections.abc import Callable

import baseline

ROUNDS = 3


def best_of(fn: Callable[[], object], repeat: int) -> float:
    """Min wall time of ``repeat`` calls, s."""
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def compare(script: str, rounds: int = ROUNDS) -> tuple[dict[str, float], dict[str, float]]:
    """Run ``script --child`` with this and the v0.1.0 interpreter, interleaved; min per figure."""
    old_py = baseline.python()
    runs: dict[str, list[dict[str, float]]] = {"new": [], "old": []}
    env = {**os.environ, "PYTHONHASHSEED": "0"}
    for _ in range(rounds):
        for tag, py in (("new", sys.executable), ("old", old_py)):
            out = subprocess.run([py, script, "--child"], check=True, capture_output=True, text=True, env=env)
            runs[tag].append(json.loads(out.stdout.strip().splitlines()[-1]))
    new, old = ({k: min(r[k] for r in runs[t]) for k in runs[t][0]} for t in ("new", "old"))
    return new, old


def report(new: dict[str, float], old: dict[str, float], labels: dict[str, str]) -> None:
    """Print each figure beside its v0.1.0 baseline with the speed-up."""
    print(f"{'workload':<52} {'v0.1.0':>10} {'now':>10} {'speed-up':>9}")
    for key, label in labels.items():
        if key.endswith("_check"):
            print(f"{label:<52} {old[key]:>10.6g} {new[key]:>10.6g}")
        else:
            print(f"{label:<52} {old[key] * 1e3:>8.1f}ms {new[key] * 1e3:>8.1f}ms {old[key] / new[key]:>8.2f}x")


def child() -> dict[str, float]:
    """The workloads, written against the API common to v0.1.0 and now."""
    import numpy as np

    from origami_spring import Design, fold, folding_angle_derivatives, folding_angles

    try:
        from origami_spring.geometry.kinematics import arc_angles, paper_PQ, radius_ratio_closed_form
    except ImportError:  # v0.1.0 layout
        from origami_spring.kinematics import arc_angles, paper_PQ, radius_ratio_closed_form  # type: ignore[no-redef]

    z = np.random.default_rng(0).uniform(0.0, 0.999, 1_000_000)

    def closed_form() -> None:
        radius_ratio_closed_form(2, z)
        p, q = paper_PQ(2, z)
        np.arccos(p), np.arccos(q)

    out = {"closed_k2": best_of(closed_form, 3)}
    for k in (2, 3, 4, 8):
        out[f"newton_k{k}"] = best_of(lambda k=k: arc_angles(k, z), 3)
    d8 = Design.from_type("IOS-8", r0_mm=10.0, cells=64)
    fold(d8, 0.5)
    out["fold"] = best_of(lambda: fold(d8, 0.5), 30)
    za = np.linspace(1e-3, 0.95, 100_000)
    for name in ("IOS-6", "RIOS-8"):
        d = Design.from_type(name)
        out[f"angles_{name}"] = best_of(lambda d=d: folding_angles(d, za), 3)
        out[f"dangles_{name}"] = best_of(lambda d=d: folding_angle_derivatives(d, za), 3)
    d6 = Design.from_type("IOS-6")
    out["omega_b_check"] = float(folding_angles(d6, 0.5).omega_b[0])
    out["domega_b_check"] = float(folding_angle_derivatives(d6, 0.5).omega_b[0])
    return out


LABELS = {
    "closed_k2": "kinematics 1e6 z~, k=2 closed form (Eq. 3)",
    "newton_k2": "kinematics 1e6 z~, k=2 Newton radius solve",
    "newton_k3": "kinematics 1e6 z~, k=3 Newton radius solve",
    "newton_k4": "kinematics 1e6 z~, k=4 Newton radius solve",
    "newton_k8": "kinematics 1e6 z~, k=8 Newton radius solve",
    "fold": "fold IOS-8 n=64 (one z~)",
    "angles_IOS-6": "folding_angles 1e5 z~, IOS-6",
    "dangles_IOS-6": "folding_angle_derivatives 1e5 z~, IOS-6",
    "angles_RIOS-8": "folding_angles 1e5 z~, RIOS-8",
    "dangles_RIOS-8": "folding_angle_derivatives 1e5 z~, RIOS-8",
    "omega_b_check": "check: omega_b(0.5), IOS-6, rad",
    "domega_b_check": "check: d omega_b/dz~(0.5), IOS-6, rad",
}


def main() -> None:
    if "--child" in sys.argv:
        print(json.dumps(child()))
        return
    new, old = compare(__file__)
    report(new, old, LABELS)


if __name__ == "__main__":
    main()
