"""Run every ``benchmarks/bench_*.py`` in turn (``make bench``); each prints its own figures."""

from __future__ import annotations

import runpy
import sys
import time
from pathlib import Path

if __name__ == "__main__":
    here = Path(__file__).parent
    only = sys.argv[1:]
    for path in sorted(here.glob("bench_*.py")):
        if only and path.stem.removeprefix("bench_") not in only:
            continue
        print(f"== {path.name} ==", flush=True)
        t0 = time.perf_counter()
        runpy.run_path(str(path), run_name="__main__")
        print(f"   ({time.perf_counter() - t0:.1f} s)\n", flush=True)
