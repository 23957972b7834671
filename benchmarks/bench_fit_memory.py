"""Peak memory of ``origami-spring fit`` on a large CSV, as a multiple of the file size (target <= 3x).

Writes a synthetic IOS-4 force curve of ``--rows`` rows (default 10^7, ~260 MB) and runs, each in a
fresh process whose peak RSS is read from ``os.wait4``:

1. ``fit`` on the whole file (read + least squares);
2. ``fit`` on the same file with one bad cell in its last row (rejected after the typed read);
3. ``fit`` on a file without a ``force_N`` column (rejected from its header, before loading);

and, side by side, the v0.1.0 baseline (/tmp/v010, created with ``git worktree add`` of 441ed73
when absent) on case 1 with ``--baseline-rows`` rows (default 10^6: the old reader holds every
row as Python objects, ~14x the file).

Run: ``python benchmarks/bench_fit_memory.py [--rows N] [--baseline-rows N]``.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
BASELINE = Path("/tmp/v010")
BASELINE_COMMIT = "441ed73"


def _baseline_python() -> Path:
    """The v0.1.0 checkout's interpreter, creating the checkout and its venv when absent."""
    py = BASELINE / ".venv" / "bin" / "python"
    if not py.exists():
        if not BASELINE.exists():
            subprocess.run(
                ["git", "-C", str(ROOT), "worktree", "add", "--detach", str(BASELINE), BASELINE_COMMIT], check=True
            )
        subprocess.run([sys.executable, "-m", "venv", str(BASELINE / ".venv")], check=True)
        subprocess.run([str(py), "-m", "pip", "install", "-q", "-e", str(BASELINE)], check=True)
    return py


def write_curve(path: Path, rows: int, *, bad_last: bool = False, columns: tuple[str, str] = ("z", "force_N")) -> int:
    """A noisy IOS-4 curve (Table S2 presets) of ``rows`` rows, written in blocks; returns bytes."""
    from origami_spring import Design
    from origami_spring.mechanics import force_N, preset_params

    d = Design.from_type("IOS-4")
    p = preset_params(d)
    rng = np.random.default_rng(0)
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(",".join(columns) + "\n")
        block = 10**6
        for start in range(0, rows, block):
            n = min(block, rows - start)
            z = rng.uniform(0.02, 0.85, n)
            f = force_N(d, p, z) + rng.normal(0.0, 0.005, n)
            text = "\n".join(f"{a:.6f},{b:.6f}" for a, b in zip(z, f, strict=True))
            if bad_last and start + n >= rows:
                text = text.rsplit("\n", 1)[0] + "\n0.5,oops"
            fh.write(text + "\n")
    return path.stat().st_size


def peak_rss(cmd: list[str]) -> tuple[float, float, int, str]:
    """(peak RSS bytes, seconds, exit status, last stderr line) of one fresh process."""
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    assert proc.stderr is not None
    err = proc.stderr.read()
    _, status, usage = os.wait4(proc.pid, 0)
    proc.returncode = os.waitstatus_to_exitcode(status)
    lines = err.strip().splitlines()
    return usage.ru_maxrss * 1024.0, time.perf_counter() - t0, proc.returncode, lines[-1][:110] if lines else ""


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--rows", type=int, default=10**7)
    ap.add_argument("--baseline-rows", type=int, default=10**6)
    args = ap.parse_args()
    new = [sys.executable, "-m", "origami_spring"]
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        cases = [
            ("fit, whole file", folder / "curve.csv", {}),
            ("rejected: bad last cell", folder / "bad.csv", {"bad_last": True}),
            ("rejected: no force_N column", folder / "nocol.csv", {"columns": ("z", "F")}),
        ]
        print(f"fit memory, {args.rows:,} rows (peak RSS of a fresh process / file size; target <= 3x)")
        for label, path, kw in cases:
            size = write_curve(path, args.rows, **kw)  # type: ignore[arg-type]
            rss, dt, code, last = peak_rss([*new, "fit", str(path), "IOS-4"])
            print(
                f"  {label:<28} file {size / 2**20:7.1f} MiB  peak {rss / 2**20:7.1f} MiB  "
                f"= {rss / size:5.2f}x  {dt:6.1f} s  exit {code}  {last}"
            )
            path.unlink()
        base_path = folder / "base.csv"
        size = write_curve(base_path, args.baseline_rows)
        py = _baseline_python()
        for who, cmd in (("this", new), ("v0.1.0", [str(py.parent / "origami-spring")])):
            rss, dt, code, last = peak_rss([*cmd, "fit", str(base_path), "IOS-4"])
            print(
                f"  {who:<7} fit, {args.baseline_rows:,} rows  file {size / 2**20:6.1f} MiB"
                f"  peak {rss / 2**20:7.1f} MiB"
                f"  = {rss / size:5.2f}x  {dt:6.1f} s  exit {code}  {last}"
            )


if __name__ == "__main__":
    main()
