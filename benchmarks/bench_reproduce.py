"""``origami-spring reproduce`` end to end against v0.1.0 in the same run (interleaved, min of several).

Run: ``nice -n 5 .venv/bin/python benchmarks/bench_reproduce.py [--repeats N]``

Both versions run the same command, ``origami-spring reproduce --solver --quiet --out DIR`` (v0.1.0's
options: --out, --crawl-cycles, --quiet, --solver/--no-solver; the solver is on by default in both),
each into a fresh folder, alternating new (the default ``--jobs 0``: the solver runs in worker processes, one
per available core, see ``report/pool.py``) / v0.1.0 / new ``--jobs 1`` (all in one process); the figure is
the min of ``--repeats`` runs of each. The new code is warmed once first (numba writes its compiled kernels
to its cache on the first run after an install; that first run is printed too). Prints the wall of
each, the speed-ups, the time of the one-process runs outside their solver runs (wall minus the
solver table's per-type times), the per-step table of each (``report.json``'s ``step_seconds``; with
worker processes the solver runs go on during the steps before "structural solver") and the per-type
solver times, and checks that the tables of the pooled and the serial new runs are equal (all but the
time column). v0.1.0 lives in /tmp/v010/.venv; :func:`baseline.checkout` creates it when absent.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))
import baseline

_TIME_COLUMN = "computed solver time (s)"


def run(python: str, extra: tuple[str, ...] = ()) -> tuple[float, dict[str, Any]]:
    """Wall time of one ``reproduce --solver --quiet`` into a fresh folder, s, and its report.json.

    PYTHONPATH (e.g. a frozen copy of ``src`` for the new code) is passed to the new code only."""
    cli = str(Path(python).parent / "origami-spring")
    env = dict(os.environ)
    if python != sys.executable:
        env.pop("PYTHONPATH", None)
    with tempfile.TemporaryDirectory(prefix="bench-reproduce-") as tmp:
        out = Path(tmp) / "report"  # a new folder, as a user's first run
        t = time.perf_counter()
        subprocess.run(
            [cli, "reproduce", "--solver", "--quiet", "--out", str(out), *extra],
            check=True,
            capture_output=True,
            env=env,
        )
        wall = time.perf_counter() - t
        record = json.loads((out / "report.json").read_text(encoding="utf-8"))
    return wall, record


def _tables_without_times(record: dict[str, Any]) -> dict[str, Any]:
    tables = json.loads(json.dumps(record["tables"]))
    for t in tables.values():
        if _TIME_COLUMN in t["columns"]:
            i = t["columns"].index(_TIME_COLUMN)
            t["rows"] = [r[:i] + r[i + 1 :] for r in t["rows"]]
            t["columns"] = t["columns"][:i] + t["columns"][i + 1 :]
    return tables


def _solver_times(record: dict[str, Any]) -> dict[str, float]:
    t = record["tables"].get("solver_fig2_fig3b")
    if t is None:
        return {}
    i = t["columns"].index(_TIME_COLUMN)
    return {r[0]: r[i] for r in t["rows"]}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=2)
    a = ap.parse_args()
    base = baseline.python()
    variants: dict[str, tuple[str, tuple[str, ...]]] = {
        "new": (sys.executable, ()),
        "v0.1.0": (base, ()),
        "new --jobs 1": (sys.executable, ("--jobs", "1")),
    }
    command = "origami-spring reproduce --solver --quiet --out <fresh folder>"
    print(f"# {command}; new: {sys.executable}; v0.1.0: {base}; min of {a.repeats}, interleaved", flush=True)
    wall, _ = run(sys.executable)
    print(f"warm-up new (numba loads or writes its kernel cache): {wall:.1f} s", flush=True)
    best: dict[str, tuple[float, dict[str, Any]]] = {}
    for i in range(a.repeats):
        for label, (py, extra) in variants.items():
            wall, record = run(py, extra)
            print(f"run {i + 1} {label:14} {wall:6.1f} s", flush=True)
            if label not in best or wall < best[label][0]:
                best[label] = (wall, record)
    old, pooled, serial = best["v0.1.0"][0], best["new"][0], best["new --jobs 1"][0]
    cores = best["new"][1].get("solver_workers")
    print(f"reproduce v0.1.0 {old:.1f} s | new {pooled:.1f} s ({cores} solver workers) | new --jobs 1 {serial:.1f} s")
    print(f"speed-up end to end: default {old / pooled:.2f}x, --jobs 1 (one process) {old / serial:.2f}x")
    rest_old = old - sum(_solver_times(best["v0.1.0"][1]).values())
    rest_new = serial - sum(_solver_times(best["new --jobs 1"][1]).values())
    print(f"one process, outside the solver runs: v0.1.0 {rest_old:.1f} s | new {rest_new:.1f} s")
    steps_old, steps_new = best["v0.1.0"][1]["step_seconds"], best["new"][1]["step_seconds"]
    steps_serial = best["new --jobs 1"][1]["step_seconds"]
    print(f"{'step (s, of the min run)':28} {'v0.1.0':>8} {'new':>8} {'new -j1':>8}")
    renamed = {"3D render": "optional: 3D render", "structural solver": "optional: solver"}  # v0.1.0's names
    for name in steps_new:
        o = steps_old.get(name, steps_old.get(renamed.get(name, ""), float("nan")))
        print(f"{name:28} {o:8.2f} {steps_new[name]:8.2f} {steps_serial.get(name, float('nan')):8.2f}")
    times_old, times_new = _solver_times(best["v0.1.0"][1]), _solver_times(best["new"][1])
    times_serial = _solver_times(best["new --jobs 1"][1])
    for name in times_new:
        print(
            f"{'solver ' + name:28} {times_old.get(name, float('nan')):8.2f} {times_new[name]:8.2f} "
            f"{times_serial.get(name, float('nan')):8.2f}"
        )
    same = _tables_without_times(best["new"][1]) == _tables_without_times(best["new --jobs 1"][1])
    print(f"tables of the pooled and the serial run equal (all but the solver time column): {same}")


if __name__ == "__main__":
    main()
