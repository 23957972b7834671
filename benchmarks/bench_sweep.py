"""Sweep scaling: model sweep of 1e6 design x state points serial vs LocalCluster(2); solver sweep of 16
small designs serial vs cluster; inverse design of the README request (wall time, evaluations).

Run: .venv/bin/python benchmarks/bench_sweep.py [--repeats 3] [--no-solver]. Serial and cluster runs are
interleaved and the minimum of the repeats is taken; the baseline of the ratio is the serial run of the same
code in the same process (v0.1.0 has no sweeps). The model sweep is timed two ways: rows kept in memory
(returned to the caller) and written to an output folder (the CLI path: parts written where the batch was
evaluated, then read back into the returned DataFrame, summary written). The cluster is started once, warmed
up (workers import the package) and its start-up time is printed separately.
"""

from __future__ import annotations

import argparse
import math
import shutil
import tempfile
import time
import tomllib
from pathlib import Path

from origami_spring.sweep import DesignRequest, inverse_design, load_spec, parse_spec, run_sweep

ROOT = Path(__file__).parents[1]
MODEL_SPEC = """
[parameters]
type = ["IOS-4", "RIOS-4", "IOS-6", "RIOS-6", "IOS-8"]
r0_mm = { min = 3.0, max = 30.0, count = 100 }
cells = { min = 1, max = 10, count = 10 }
[states]
z = { start = 0.02, stop = 0.95, count = 200 }
[outputs]
columns = ["diameter_mm", "twist_rad", "length_mm", "force_N"]
"""
#: the same sweep with all ten model outputs (stiffness and energy are the costly ones).
MODEL_SPEC_ALL = MODEL_SPEC.replace('columns = ["diameter_mm", "twist_rad", "length_mm", "force_N"]', "")


def _batches(text: str, idx: list[int]) -> float:
    """Evaluate the given batches of a spec in this process (after one warm-up batch); seconds."""
    from origami_spring.sweep.run import evaluate_batch, plan
    from origami_spring.sweep.samplers import sample

    spec = parse_spec(tomllib.loads(text))
    designs = sample(spec)
    plan_ = plan(spec, designs)
    evaluate_batch(spec, designs.slice(*plan_[0]))
    t = time.perf_counter()
    for i in idx:
        evaluate_batch(spec, designs.slice(*plan_[i]))
    return time.perf_counter() - t


def machine_scaling(repeats: int) -> None:
    """What two plain processes gain on this machine right now (no Dask): the ceiling of the ratio."""
    from multiprocessing import get_context

    ctx = get_context("spawn")
    one, two = [], []
    for _ in range(repeats):
        with ctx.Pool(1) as p:
            one.append(p.apply(_batches, (MODEL_SPEC_ALL, list(range(20)))))
        with ctx.Pool(2) as p:
            two.append(
                max(
                    p.starmap(
                        _batches, [(MODEL_SPEC_ALL, list(range(0, 20, 2))), (MODEL_SPEC_ALL, list(range(1, 20, 2)))]
                    )
                )
            )
    print(
        f"machine check, 20 batches (all outputs) in 1 vs 2 plain processes: {min(one):.2f} s | {min(two):.2f} s | "
        f"ratio {min(one) / min(two):.2f}"
    )


def timed(fn):  # type: ignore[no-untyped-def]
    t = time.perf_counter()
    out = fn()
    return time.perf_counter() - t, out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--no-solver", action="store_true", help="skip the solver sweep (minutes)")
    args = ap.parse_args()
    from dask.distributed import Client

    from origami_spring.sweep.cluster import local_cluster

    machine_scaling(args.repeats)
    t_start = time.perf_counter()
    cluster = local_cluster(2)
    client = Client(cluster)
    try:
        client.run(lambda: __import__("origami_spring.sweep.run"))
        print(f"LocalCluster(2) start + warm-up: {time.perf_counter() - t_start:.1f} s")
        for label, text in (("4 outputs", MODEL_SPEC), ("all outputs", MODEL_SPEC_ALL)):
            spec = parse_spec(tomllib.loads(text))
            for mode in ("memory", "folder"):
                ser, clu = [], []
                for _ in range(args.repeats):
                    dt, df = timed(lambda m=mode, sp=spec: run_folder(sp, None, m))
                    ser.append(dt)
                    dt, df2 = timed(lambda m=mode, sp=spec: run_folder(sp, client, m))
                    clu.append(dt)
                rows = len(df)
                assert rows == 1_000_000 and df.equals(df2)
                rs, rc = rows / min(ser), rows / min(clu)
                print(
                    f"model sweep {rows} rows, {label} ({mode}): serial {rs:,.0f} rows/s ({min(ser):.2f} s) | "
                    f"LocalCluster(2) {rc:,.0f} rows/s ({min(clu):.2f} s) | ratio {rc / rs:.2f} (ideal 2.00)"
                )
        if not args.no_solver:
            sspec = load_spec(ROOT / "examples" / "sweep_solver.toml")
            ser, clu = [], []
            for _ in range(max(1, args.repeats - 1)):
                ser.append(timed(lambda: run_sweep(sspec))[0])
                clu.append(timed(lambda: run_sweep(sspec, client=client))[0])
            print(
                f"solver sweep 16 designs x 3 states: serial {min(ser):.2f} s | LocalCluster(2) {min(clu):.2f} s | "
                f"speed-up {min(ser) / min(clu):.2f}"
            )
    finally:
        client.close()
        cluster.close()
    inverse(args.repeats)


def run_folder(spec, client, mode):  # type: ignore[no-untyped-def]
    """run_sweep in memory, or into a fresh output folder (removed afterwards)."""
    if mode == "memory":
        return run_sweep(spec, client=client)
    tmp = Path(tempfile.mkdtemp(prefix="bench-sweep-"))
    try:
        return run_sweep(spec, tmp / "out", client=client)
    finally:
        shutil.rmtree(tmp)


def inverse(repeats: int) -> None:
    req = DesignRequest(twist_rad=math.radians(90), length_mm=60.0, max_force_N=1.0, max_diameter_mm=25.0)
    times = []
    for _ in range(repeats):
        dt, res = timed(lambda: inverse_design(req))
        times.append(dt)
    print(
        f"inverse design (--twist 90 --at-length 60 --max-force 1 --max-diameter 25): {min(times):.3f} s, "
        f"{res.evaluations} model evaluations, {res.searched} (type, cells) candidates, {len(res.pareto)} Pareto"
    )


if __name__ == "__main__":
    main()
