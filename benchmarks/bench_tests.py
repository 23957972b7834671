"""Test-suite wall time: v0.1.0's ``pytest -n 2 tests`` vs this version on the same features, and the whole suite.

Three runs, interleaved, each a fresh ``python -m pytest -n 2 ...`` process (wall time, s), the minimum
of ``--repeat`` rounds kept; every run must pass (exit 0), else the script stops and says which:

- ``v0.1.0``: its own ``tests/`` with its own venv, in its own checkout (what its ``make test`` ran);
- ``now, v0.1.0 features``: this version's test files that cover the features v0.1.0 had
  (:func:`same_feature_files`: every file of v0.1.0's ``tests/`` that still exists under its name, and
  the renamed ones in :data:`RENAMED`); the files of features v0.1.0 did not have (segments, sweeps,
  the studio, contact and sliding, solids, folding guide, inverse design, FOLD reader, hostile-input
  reviews, docs limits, compiled solver core) are left out of this run;
- ``now, whole suite``: ``pytest -n 2 tests`` (what ``make test`` runs, new features included).

Target: ``now, v0.1.0 features`` at least a third less wall time than ``v0.1.0`` (ratio <= 0.667).
The CPU time of all the run's processes (``getrusage`` of the children) is printed beside it: on a
machine shared with other work the wall time depends on the load, the CPU time much less.

The v0.1.0 baseline is the checkout at /tmp/v010 with its venv; when absent it is created (``git
worktree add`` of commit 441ed73 into a temporary folder, a venv, ``pip install -e '.[dev]'``).

Run: ``python benchmarks/bench_tests.py [--repeat N] [--no-whole]`` (one round takes ~4-5 min on 2 idle cores).
"""

from __future__ import annotations

import argparse
import resource
import subprocess
import sys
import time
from pathlib import Path

from baseline import checkout

REPO = Path(__file__).resolve().parents[1]

#: v0.1.0 test file -> the file of this version that tests the same feature under another name.
RENAMED: dict[str, str] = {
    # the forward-mode angle kernel of the mechanics became the one geometry kernel; its test now ties
    # the kernel's angles to the solver's rest angles (the kernel's derivatives are in test_folded.py)
    "test_mechanics_angle_kernel.py": "test_kernel_solver_angles.py",
}


def same_feature_files(v010: Path) -> list[str]:
    """This version's test files for v0.1.0's features (paths relative to the repository)."""
    files = []
    for old in sorted(p.name for p in (v010 / "tests").glob("test_*.py")):
        new = RENAMED.get(old, old)
        if not (REPO / "tests" / new).exists():
            raise SystemExit(f"bench_tests: v0.1.0's {old} has no counterpart here; add it to RENAMED")
        files.append(f"tests/{new}")
    return files


def children_cpu_s() -> float:
    """User + system CPU time of the finished child processes so far, s."""
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def timed(cmd: list[str], cwd: Path, label: str) -> tuple[float, float]:
    """Wall time and CPU time (all processes of the run) of one passing pytest run, s."""
    t0, c0 = time.perf_counter(), children_cpu_s()
    proc = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, check=False)
    elapsed, cpu = time.perf_counter() - t0, children_cpu_s() - c0
    if proc.returncode != 0:
        tail = "\n".join(proc.stdout.splitlines()[-15:])
        raise SystemExit(f"bench_tests: {label} failed (exit {proc.returncode}):\n{tail}")
    return elapsed, cpu


def main(repeat: int = 2, whole: bool = True) -> dict[str, float]:
    v010 = checkout(dev=True)
    pytest_args = ["-m", "pytest", "-n", "2", "-q", "-p", "no:cacheprovider"]
    runs = {
        "v0.1.0 (its tests/)": ([str(v010 / ".venv/bin/python"), *pytest_args, "tests"], v010),
        "now, v0.1.0 features": ([sys.executable, *pytest_args, *same_feature_files(v010)], REPO),
        "now, whole suite": ([sys.executable, *pytest_args, "tests"], REPO),
    }
    if not whole:
        del runs["now, whole suite"]
    best: dict[str, float] = {}
    cpu: dict[str, float] = {}
    for _ in range(repeat):  # interleaved: old, same features, whole, old, ...
        for label, (cmd, cwd) in runs.items():
            t, c = timed(cmd, cwd, label)
            best[label] = min(best.get(label, t), t)
            cpu[label] = min(cpu.get(label, c), c)
    base, base_cpu = best["v0.1.0 (its tests/)"], cpu["v0.1.0 (its tests/)"]
    head = f"pytest -n 2 (min of {repeat})"
    print(f"{head:<28} {'wall s':>8} {'vs v0.1.0':>10} {'CPU s':>8} {'vs v0.1.0':>10}")
    for label, t in best.items():
        print(f"{label:<28} {t:>8.1f} {t / base:>9.2f}x {cpu[label]:>8.1f} {cpu[label] / base_cpu:>9.2f}x")
    print(f"v0.1.0 features: {len(same_feature_files(v010))} files (renamed: {RENAMED}); target <= 0.67x")
    return {label: t / base for label, t in best.items()}


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=2, help="interleaved rounds; the minimum is kept")
    parser.add_argument("--no-whole", action="store_true", help="skip the whole-suite run")
    args = parser.parse_args()
    main(args.repeat, whole=not args.no_whole)
