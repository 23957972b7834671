"""Sweep scaling: model sweep of 1e6 design x state points serial vs LocalCluster(2); solver sweep of 16
small designs serial vs cluster; inverse design of the README request (wall time, evaluations).

Run: .venv/bin/python benchmarks/bench_sweep.py [--repeats 3]. Serial and cluster runs are interleaved and
the minimum of the repeats is taken; the baseline of the ratio is the serial run of the same code in the
same process (v0.1.0 has no sweeps). The cluster is started once, warmed up (workers import the package)
and its start-up time is printed separately.
"""

from __future__ import annotations

import argparse
import math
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


def timed(fn):  # type: ignore[no-untyped-def]
    t = time.perf_counter()
    out = fn()
    return time.perf_counter() - t, out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    from dask.distributed import Client, LocalCluster

    spec = parse_spec(tomllib.loads(MODEL_SPEC))
    t_start = time.perf_counter()
    cluster = LocalCluster(n_workers=2, processes=True, threads_per_worker=1, dashboard_address=None, silence_logs=40)
    client = Client(cluster)
    try:
        client.run(lambda: __import__("origami_spring.sweep.run"))
        print(f"LocalCluster(2) start + warm-up: {time.perf_counter() - t_start:.1f} s")
        ser, clu = [], []
        for _ in range(args.repeats):
            dt, df = timed(lambda: run_sweep(spec))
            ser.append(dt)
            dt, df2 = timed(lambda: run_sweep(spec, client=client))
            clu.append(dt)
        rows = len(df)
        assert rows == 1_000_000 and df.equals(df2)
        rs, rc = rows / min(ser), rows / min(clu)
        print(
            f"model sweep {rows} rows: serial {rs:,.0f} rows/s ({min(ser):.2f} s) | LocalCluster(2) "
            f"{rc:,.0f} rows/s ({min(clu):.2f} s) | ratio {rc / rs:.2f} (ideal 2.00; {rc / rs / 2:.0%} of ideal)"
        )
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
    req = DesignRequest(twist_rad=math.radians(90), length_mm=60.0, max_force_N=1.0, max_diameter_mm=25.0)
    times = []
    for _ in range(args.repeats):
        dt, res = timed(lambda: inverse_design(req))
        times.append(dt)
    print(
        f"inverse design (--twist 90 --at-length 60 --max-force 1 --max-diameter 25): {min(times):.3f} s, "
        f"{res.evaluations} model evaluations, {res.searched} (type, cells) candidates, {len(res.pareto)} Pareto"
    )


if __name__ == "__main__":
    main()
