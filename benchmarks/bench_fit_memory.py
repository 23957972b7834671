"""Peak memory and time of ``origami-spring fit`` on a large CSV: peak RSS / file size (target <= 3x).

Writes a synthetic IOS-4 force curve of ``--rows`` rows (default 10^7 = ``MAX_FIT_POINTS``, the
largest supported fit, ~174 MiB) and runs, each in a fresh process that reports its own peak RSS
(``VmHWM`` of ``/proc/self/status`` at exit: ``wait4``'s ``ru_maxrss`` would include this parent's
memory at the fork):

1. ``fit`` on the whole file (read + least squares);
2. ``fit`` on the same file with one bad cell in its last row (rejected while streaming the read);
3. ``fit`` on a file without a ``force_N`` column (rejected from its header, before loading);

and, side by side, this version against the v0.1.0 baseline (/tmp/v010, created with
``git worktree add`` of 441ed73 when absent) on ``--baseline-rows`` rows (default 10^6, v0.1.0's
largest), interleaved ``--repeat`` times (min of the times; peak of the first run).

Run: ``nice -n 5 python benchmarks/bench_fit_memory.py [--rows N] [--baseline-rows N] [--repeat N]``.
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import baseline
import numpy as np

ROOT = Path(__file__).resolve().parents[1]

#: Run the CLI in this interpreter and print the process's own peak RSS (kB) as the last stderr line.
WRAPPER = (
    "import sys\n"
    "from origami_spring.cli import main\n"
    "code = main(sys.argv[1:])\n"
    "hwm = [ln.split()[1] for ln in open('/proc/self/status') if ln.startswith('VmHWM')][0]\n"
    "sys.stderr.write(f'\\nPEAK_KB {hwm}\\n')\n"
    "sys.exit(code)\n"
)


def write_curve(path: Path, rows: int) -> int:
    """A noisy IOS-4 curve (Table S2 presets, 5 mN noise) of ``rows`` rows ``z,force_N``, written in blocks; bytes."""
    from origami_spring import Design
    from origami_spring.mechanics import force_N, preset_params

    d = Design.from_type("IOS-4")
    p = preset_params(d)
    rng = np.random.default_rng(0)
    with open(path, "w", encoding="utf-8") as fh:
        fh.write("z,force_N\n")
        block = 10**6
        for start in range(0, rows, block):
            n = min(block, rows - start)
            z = rng.uniform(0.02, 0.85, n)
            f = force_N(d, p, z) + rng.normal(0.0, 0.005, n)
            fh.write("\n".join(f"{a:.6f},{b:.6f}" for a, b in zip(z, f, strict=True)) + "\n")
    return path.stat().st_size


def with_bad_last_cell(src: Path, dst: Path) -> int:
    """``src`` with its last row replaced by ``0.5,oops`` (same row count); bytes."""
    shutil.copyfile(src, dst)
    with open(dst, "r+b") as fh:
        fh.seek(-200, 2)
        tail = fh.read()
        cut = tail.rstrip(b"\n").rfind(b"\n") + 1
        fh.seek(-200 + cut, 2)
        fh.truncate()
        fh.write(b"0.5,oops\n")
    return dst.stat().st_size


def without_force_column(src: Path, dst: Path) -> int:
    """``src`` with the header ``z,F`` (no ``force_N`` column); bytes."""
    with open(src, "rb") as fin, open(dst, "wb") as fout:
        fin.readline()
        fout.write(b"z,F\n")
        shutil.copyfileobj(fin, fout, 1 << 24)
    return dst.stat().st_size


def run_fit(python: Path | str, path: Path) -> tuple[float, float, int, str]:
    """(peak RSS bytes, seconds, exit status, last message line) of ``fit PATH IOS-4`` in a fresh process."""
    t0 = time.perf_counter()
    proc = subprocess.run(
        [str(python), "-c", WRAPPER, "fit", str(path), "IOS-4"], capture_output=True, text=True, check=False
    )
    dt = time.perf_counter() - t0
    lines = [ln for ln in proc.stderr.strip().splitlines() if ln.strip()]
    peak = [ln for ln in lines if ln.startswith("PEAK_KB ")]
    msg = [ln for ln in lines if not ln.startswith("PEAK_KB ")]
    rss = float(peak[-1].split()[1]) * 1024.0 if peak else float("nan")
    return rss, dt, proc.returncode, msg[-1][:110] if msg else ""


def _row(label: str, size: int, rss: float, dt: float, code: int, last: str) -> str:
    return (
        f"  {label:<30} file {size / 2**20:7.1f} MiB  peak {rss / 2**20:7.1f} MiB  = {rss / size:5.2f}x"
        f"  {dt:6.1f} s  exit {code}  {last}"
    )


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--rows", type=int, default=10**7)
    ap.add_argument("--baseline-rows", type=int, default=10**6)
    ap.add_argument("--repeat", type=int, default=2)
    args = ap.parse_args()
    this = sys.executable
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        curve = folder / "curve.csv"
        size = write_curve(curve, args.rows)
        print(f"fit memory, {args.rows:,} rows (peak RSS of the fitting process / file size; target <= 3x)")
        print(_row("fit, whole file", size, *run_fit(this, curve)))
        bad = folder / "bad.csv"
        print(_row("rejected: bad last cell", with_bad_last_cell(curve, bad), *run_fit(this, bad)))
        bad.unlink()
        nocol = folder / "nocol.csv"
        print(_row("rejected: no force_N column", without_force_column(curve, nocol), *run_fit(this, nocol)))
        nocol.unlink()
        curve.unlink()
        base_path = folder / "base.csv"
        size = write_curve(base_path, args.baseline_rows)
        py = Path(baseline.python())
        runs: dict[str, list[tuple[float, float, int, str]]] = {"this": [], "v0.1.0": []}
        for _ in range(args.repeat):
            for who, exe in (("this", this), ("v0.1.0", str(py))):
                runs[who].append(run_fit(exe, base_path))
        print(f"fit of {args.baseline_rows:,} rows, this version and v0.1.0 interleaved (min time of {args.repeat})")
        for who, rs in runs.items():
            dt = min(r[1] for r in rs)
            print(_row(f"{who} fit", size, rs[0][0], dt, rs[0][2], rs[0][3]))
        t_this, t_base = (min(r[1] for r in runs[w]) for w in ("this", "v0.1.0"))
        m_this, m_base = (runs[w][0][0] for w in ("this", "v0.1.0"))
        print(f"  ratio v0.1.0 / this: time {t_base / t_this:.1f}x, peak memory {m_base / m_this:.1f}x")


if __name__ == "__main__":
    main()
