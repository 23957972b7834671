"""``origami-spring animate`` drawing cost per frame: v0.1.0 vs this version, in the same run.

Each round runs ``animate IOS-4 --to 0.8 --frames 10 -o a.gif`` (18 frames of 960x540, two views)
in-process through ``origami_spring.cli.main`` in a fresh interpreter of each version (after one
warm-up call that loads matplotlib), interleaved; the minimum over ``--repeat`` rounds of the CPU
time and of the wall time per frame is printed beside v0.1.0's. The frames are the same picture:
``tests/test_render.py`` pins the frames against a figure drawn afresh.

Run: ``nice -n 5 python benchmarks/bench_animate.py [--repeat N]``.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys

from baseline import python

FRAMES = 10  # on the way up; the way back adds FRAMES - 2
SNIPPET = f"""
import contextlib, io, json, os, sys, tempfile, time
from origami_spring.cli import main
out = os.path.join(tempfile.mkdtemp(), "a.gif")
argv = ["animate", "IOS-4", "--to", "0.8", "--frames", "{FRAMES}", "-o", out]
with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
    assert main(["animate", "IOS-4", "--to", "0.8", "--frames", "2", "-o", out]) == 0
    c0, t0 = time.process_time(), time.perf_counter()
    assert main(argv) == 0
    cpu, wall = time.process_time() - c0, time.perf_counter() - t0
n = 2 * {FRAMES} - 2
print(json.dumps({{"cpu": cpu / n, "wall": wall / n}}))
"""


def per_frame(interpreter: str) -> dict[str, float]:
    """CPU and wall time (s) per frame of one ``animate`` call in a fresh interpreter."""
    proc = subprocess.run([interpreter, "-c", SNIPPET], capture_output=True, text=True, check=True)
    return json.loads(proc.stdout.strip().splitlines()[-1])


def main(repeat: int = 3) -> None:
    runs = {"v0.1.0": python(), "now": sys.executable}
    best: dict[str, dict[str, float]] = {k: {"cpu": float("inf"), "wall": float("inf")} for k in runs}
    for _ in range(repeat):
        for label, interpreter in runs.items():
            got = per_frame(interpreter)
            best[label] = {k: min(best[label][k], got[k]) for k in got}
    base = best["v0.1.0"]
    head = f"animate, s per 960x540 frame (min of {repeat})"
    print(f"{head:<42} {'CPU s':>8} {'vs v0.1.0':>10} {'wall s':>8} {'vs v0.1.0':>10}")
    for label, b in best.items():
        cpu, wall = b["cpu"], b["wall"]
        print(f"{label:<42} {cpu:>8.3f} {cpu / base['cpu']:>9.2f}x {wall:>8.3f} {wall / base['wall']:>9.2f}x")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3, help="interleaved rounds; the minimum is kept")
    main(parser.parse_args().repeat)
