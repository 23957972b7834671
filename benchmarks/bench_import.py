"""Start-up time: ``import origami_spring`` and ``origami-spring shape IOS-4 --z 0.5 --json``, v0.1.0 vs now.

Each measurement is a fresh process (wall time, s), the two versions interleaved, the minimum of
``--repeat`` runs kept. ``import`` is also given as Python's own ``-X importtime`` figure for the
``origami_spring`` package (cumulative, s). Targets: both >= 5x faster than v0.1.0; ``shape``
under 0.4 s.

The v0.1.0 baseline is the checkout at /tmp/v010 with its venv; when it is absent it is created
(``git worktree add`` of commit 441ed73 into a temporary folder, a venv, ``pip install -e .``).

Run: ``python benchmarks/bench_import.py [--repeat N]``.
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import time
from pathlib import Path

from baseline import checkout


def wall(cmd: list[str]) -> float:
    """Wall time of one run of ``cmd``, s (it must exit 0)."""
    env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1")
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    return time.perf_counter() - t0


def importtime(python: Path) -> float:
    """Cumulative ``-X importtime`` of the ``origami_spring`` package, s."""
    err = subprocess.run(
        [str(python), "-X", "importtime", "-c", "import origami_spring"], check=True, capture_output=True, text=True
    ).stderr
    times = [int(m.group(1)) for m in re.finditer(r"\|\s*(\d+)\s*\|\s*origami_spring\s*$", err, flags=re.M)]
    return max(times) / 1e6


def main(repeat: int = 7) -> dict[str, float]:
    old_bin = checkout() / ".venv/bin"
    new_bin = Path(sys.executable).parent
    cases = {
        "import origami_spring (wall)": lambda b: wall([str(b / "python"), "-c", "import origami_spring"]),
        "import origami_spring (-X importtime)": lambda b: importtime(b / "python"),
        "shape IOS-4 --z 0.5 --json (wall)": lambda b: wall(
            [str(b / "origami-spring"), "shape", "IOS-4", "--z", "0.5", "--json"]
        ),
    }
    best: dict[tuple[str, str], float] = {}
    for _ in range(repeat):  # interleaved: old, new, old, new ...
        for name, run in cases.items():
            for tag, b in (("v0.1.0", old_bin), ("now", new_bin)):
                t = run(b)
                best[(name, tag)] = min(best.get((name, tag), t), t)
    print(f"{'measurement (min of ' + str(repeat) + ')':<42} {'v0.1.0 s':>9} {'now s':>9} {'speed-up':>9}")
    out: dict[str, float] = {}
    for name in cases:
        old, new = best[(name, "v0.1.0")], best[(name, "now")]
        print(f"{name:<42} {old:>9.3f} {new:>9.3f} {old / new:>8.1f}x")
        out[name] = old / new
    return out


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=7, help="runs of each measurement (the minimum is kept)")
    main(parser.parse_args().repeat)
