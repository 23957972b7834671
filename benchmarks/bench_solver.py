"""Benchmark of the solver core against v0.1.0 in the same run (interleaved, min of several). Prints figures.

Run: ``.venv/bin/python benchmarks/bench_solver.py [--repeats N] [--sections fine,full,contact,scaling]
[--max-cells N] [--no-baseline] [--scaling-types IOS-8,IOS-4]``

The previous release (v0.1.0, commit 441ed73) runs in its own venv at /tmp/v010/.venv; when that is
absent this script creates it (``git worktree add`` into a temporary folder and ``pip install -e``).

1. fine path: IOS-4, r0 = 10, n = 8, 130 mm in 520 increments (wall, Newton iterations, ms/iteration);
2. full stretch z~0 -> 0.8 (50 nominal increments), IOS-4 and IOS-8 at n = 8;
3. the same with contact (node-triangle + edge-edge), IOS-4 and IOS-8 n = 8 (new code: the time of the contact
   refreshes, active set and pattern, printed apart from the per-iteration time);
4. scaling of the full stretch of IOS-8 and IOS-4 with n = 8 ... 128 (new code only above n = 16, where v0.1.0
   takes minutes): total time, iterations per increment, where the iterations went (full-length increments,
   cut ones, failed attempts) and the force drops, fitted exponents, peak RSS of n = 128;
Sections 1-3 also print the second run of the same path in the same process (numba's one-time set-up, about
0.5-0.8 s, and first-call costs paid by the first run; what the studio, a sweep worker or a notebook sees from
their second path on).
``origami-spring reproduce --solver`` end to end, both versions: ``benchmarks/bench_reproduce.py``.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import resource
import subprocess
import sys

import baseline

_RUN = r"""
import json, sys, time
from origami_spring import Design
from origami_spring.solver.model import build_model
args = json.loads(sys.argv[1])
d = Design.from_type(args["type"], r0_mm=10.0, cells=args["cells"])
m = build_model(d)
stretch = args["stretch"]
new = args["new"]
refresh, refresh_s = [0.0], 0.0
if new:
    from origami_spring.solver import SolverOptions, simulate
    from origami_spring.solver.trace import PathProblem

    def timed(f):  # contact refresh cost: active-set rebuilds, pattern merges and their analyses
        def g(*a):
            t0 = time.perf_counter()
            try:
                return f(*a)
            finally:
                refresh[0] += time.perf_counter() - t0
        return g

    PathProblem.refresh, PathProblem.stage = timed(PathProblem.refresh), timed(PathProblem.stage)

    def path():
        return simulate(m, stretch, SolverOptions(steps=args["steps"], contact=args["contact"]))

    t, c = time.perf_counter(), time.process_time()
    r = path()
    wall, cpu = time.perf_counter() - t, time.process_time() - c
    refresh_s = refresh[0] if args["contact"] else 0.0  # of this first run (without contact: the one stage build)
    done = r.complete
    outcome = r.outcome.value
else:
    from origami_spring.solver.newton import SolverOptions, stretch as run, PathConvergenceError
    t, c = time.perf_counter(), time.process_time()
    try:
        r = run(m, stretch, SolverOptions(steps=args["steps"], contact=args["contact"]))
        done = True
    except PathConvergenceError as exc:
        r, done = exc.partial, False
    wall, cpu = time.perf_counter() - t, time.process_time() - c
    outcome = "completed" if done else "failed"

    def path():
        try:
            return run(m, stretch, SolverOptions(steps=args["steps"], contact=args["contact"]))
        except PathConvergenceError as exc:
            return exc.partial
warm = None
if args["warm"]:  # the same path again in the same process (as in the studio, a sweep worker, a notebook)
    t = time.perf_counter()
    path()
    warm = time.perf_counter() - t
snaps = None
if new and r.increments:  # where the iterations went: full-length increments, short ones, failed attempts
    inc = r.increments[1:]
    nominal = abs(stretch) / args["steps"]
    short = [i for a, i in zip(r.increments, inc) if abs(i.stretch_mm - a.stretch_mm) < 0.5 * nominal]
    drops = sum(1 for a, i in zip(inc, inc[1:]) if i.force_N < a.force_N)
    recorded, short_its = sum(i.iterations for i in inc), sum(i.iterations for i in short)
    snaps = {"force_drops": drops, "short": len(short), "short_its": short_its,
             "regular_its": recorded - short_its, "failed_its": r.newton_iterations - recorded}
import resource
print(json.dumps({"wall": wall, "cpu": cpu, "warm": warm, "its": r.newton_iterations + r.relax_iterations,
                  "snaps": snaps,
                  "incr": len(r.increments) - 1,
                  "newton": r.newton_iterations, "refresh_s": refresh_s,
                  "done": done, "outcome": outcome, "dofs": m.n_dofs,
                  "force": r.increments[-1].force_N if r.increments else None,
                  "rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}))
"""


def full_stretch_mm(type_name: str, cells: int) -> float:
    """End displacement of the full stretch z~0 -> 0.8 (Eq. 5, paper lambda), mm."""
    from origami_spring import Design
    from origami_spring.solver.model import build_model

    d = Design.from_type(type_name, r0_mm=10.0, cells=cells)
    return d.stretch_mm(0.8, build_model(d).z0, "paper")


def run(
    python: str, new: bool, type_name: str, cells: int, steps: int, stretch: float | None, contact: bool, warm: bool
) -> dict:
    if stretch is None:
        stretch = full_stretch_mm(type_name, cells)
    args = {"type": type_name, "cells": cells, "steps": steps, "stretch": stretch, "contact": contact, "new": new}
    args["warm"] = warm
    # the baseline imports its own checkout: a PYTHONPATH pointing at the new code is not passed on to it
    env = dict(os.environ) if new else {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    out = subprocess.run([python, "-c", _RUN, json.dumps(args)], capture_output=True, text=True, check=True, env=env)
    return dict(json.loads(out.stdout.strip().splitlines()[-1]))


def pair(base: str, repeats: int, *spec: object, baseline: bool = True, warm: bool = True) -> tuple[dict, dict | None]:
    """min-of-``repeats`` wall of the new code and of v0.1.0, interleaved; with ``warm``, each process runs the path
    a second time and ``warm`` holds the min of those second runs."""
    new_runs, old_runs = [], []
    for _ in range(repeats):
        new_runs.append(run(sys.executable, True, *spec, warm))  # type: ignore[arg-type]
        if baseline:
            old_runs.append(run(base, False, *spec, warm))  # type: ignore[arg-type]

    def best(runs: list[dict]) -> dict:
        out = dict(min(runs, key=lambda r: r["wall"]))
        out["warm"] = min(r["warm"] for r in runs) if warm else None
        return out

    return best(new_runs), (best(old_runs) if old_runs else None)


def line(label: str, new: dict, old: dict | None) -> None:
    ms = 1e3 * new["wall"] / max(new["its"], 1)
    text = f"{label:34} new {new['wall']:7.2f} s {new['its']:6d} its {ms:6.3f} ms/it {new['outcome']}"
    if new.get("refresh_s"):  # contact: refresh (active set, pattern) apart from the iterations
        per = 1e3 * (new["wall"] - new["refresh_s"]) / max(new["its"], 1)
        text += f" (refresh {new['refresh_s']:.2f} s, {per:.3f} ms/it without)"
    if old is not None:
        oms = 1e3 * old["wall"] / max(old["its"], 1)
        text += f" | v0.1.0 {old['wall']:7.2f} s {old['its']:6d} its {oms:6.3f} ms/it"
        text += f" | speed-up {old['wall'] / new['wall']:5.1f}x"
    print(text, flush=True)
    if new.get("warm") is not None:
        text = f"{'':34} second run in the same process: new {new['warm']:7.2f} s"
        if old is not None and old.get("warm") is not None:
            text += f" | v0.1.0 {old['warm']:7.2f} s | speed-up {old['warm'] / new['warm']:5.1f}x"
        print(text, flush=True)


def fitted_exponent(ns: list[int], values: list[float]) -> float:
    """Least-squares slope of log(value) over log(n)."""
    xs, ys = [math.log(n) for n in ns], [math.log(v) for v in values]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys, strict=True)) / sum((x - mx) ** 2 for x in xs)


def scaling(base: str, name: str, max_cells: int, with_baseline: bool) -> None:
    """Section 4 for one type: the full stretch for n = 8 ... max_cells, v0.1.0 up to n = 16; where the Newton
    iterations went (full-length increments, increments cut below half the nominal, failed attempts) and the
    force drops between recorded points (snap-throughs); the fitted exponents of the total time and of the
    iterations of the full-length increments."""
    print(f"# 4. scaling: full stretch of {name}, 50 nominal increments (v0.1.0 only up to n = 16)")
    ns: list[int] = []
    series: dict[str, list[float]] = {"wall": [], "cpu": [], "regular_its": []}
    for n in (n for n in (8, 16, 32, 64, 128) if n <= max_cells):
        new, old = pair(base, 1, name, n, 50, None, False, baseline=with_baseline and n <= 16, warm=False)
        line(f"{name} n={n} ({new['dofs']} dofs, {new['incr']} incr)", new, old)
        per = new["newton"] / max(new["incr"], 1)
        per_old = f" (v0.1.0 {old['newton'] / max(old['incr'], 1):.2f})" if old is not None else ""
        print(
            f"{'':34} CPU {new['cpu']:.2f} s; Newton iterations per increment {per:.2f}{per_old}; "
            f"relaxation {new['its'] - new['newton']}; peak RSS {new['rss_mb']:.0f} MB"
        )
        snaps = new["snaps"]
        print(
            f"{'':34} Newton iterations: {snaps['regular_its']} in full-length increments, {snaps['short_its']} in "
            f"{snaps['short']} increments cut below half the nominal, {snaps['failed_its']} in failed attempts; "
            f"force drops between points {snaps['force_drops']}"
        )
        if new["done"]:  # the fit takes the completed paths only
            ns.append(n)
            for key, values in series.items():
                values.append(new[key] if key in new else snaps[key])
    if len(ns) < 2:
        print("fewer than two completed paths: no exponent")
        return
    for key, values in series.items():
        what = "Newton iterations of the full-length increments" if key == "regular_its" else f"total {key} time"
        if min(values) <= 0:  # no logarithm (a path without full-length increments)
            print(f"no fitted exponent of {what}: a value is 0")
            continue
        ratio = f"; n=64 / n=8 = {values[ns.index(64)] / values[ns.index(8)]:.1f}" if {8, 64} <= set(ns) else ""
        print(f"fitted exponent of {what} in n ({', '.join(map(str, ns))}): {fitted_exponent(ns, values):.2f}{ratio}")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--sections", default="fine,full,contact,scaling")
    ap.add_argument("--max-cells", type=int, default=128, help="largest n of the scaling section (8 ... 128)")
    ap.add_argument("--no-baseline", action="store_true", help="scaling section: the new code only")
    ap.add_argument("--scaling-types", default="IOS-8,IOS-4", help="scaling section: the types, comma-separated")
    a = ap.parse_args()
    sections = set(a.sections.split(","))
    base = baseline.python()
    print(f"# new: {sys.executable}; v0.1.0: {base}; min of {a.repeats}, interleaved", flush=True)
    if "fine" in sections:
        print("# 1. fine path IOS-4 r0=10 n=8, 130 mm in 520 increments")
        line("fine path", *pair(base, a.repeats, "IOS-4", 8, 520, 130.0, False))
    if "full" in sections:
        print("# 2. full stretch z~0 -> 0.8, 50 nominal increments, n = 8")
        for name in ("IOS-4", "IOS-8"):
            line(f"full {name}", *pair(base, a.repeats, name, 8, 50, None, False))
    if "contact" in sections:
        print("# 3. full stretch with contact (node-triangle + edge-edge), n = 8")
        for name in ("IOS-4", "IOS-8"):
            line(f"contact {name}", *pair(base, a.repeats, name, 8, 50, None, True))
    if "scaling" in sections:
        for name in a.scaling_types.split(","):
            scaling(base, name, a.max_cells, not a.no_baseline)
    print(f"# bench process peak RSS {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MB")
    os.environ.pop("_", None)


if __name__ == "__main__":
    main()
