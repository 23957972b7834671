"""A value just inside each size/count limit runs within the time its ``--help`` states.

Each command runs in-process (``origami_spring.cli.main``), min of ``--repeat`` runs, printed beside
the stated figure: ``force --z 0:0.9:100000`` (stated ~2 s), ``crawl --cycles 100000`` (~2 s),
``pattern`` IOS-4 n = 200 as an 8-page PDF (~3 s a page), ``animate`` (~0.45 s a frame at 960x540),
``curve`` 10^5 rows. Output goes to a temporary folder.

Run: ``python benchmarks/bench_limits.py [--repeat N]``.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import tempfile
import time
from pathlib import Path

from origami_spring.cli import main
from origami_spring.cli.app import MAX_Z_COUNT
from origami_spring.export.pdf import MAX_PDF_PAGES
from origami_spring.robots.crawler import MAX_CYCLES


def timed(argv: list[str], repeat: int) -> float:
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
            code = main(argv)
        best = min(best, time.perf_counter() - t0)
        assert code == 0, (argv, code)
    return best


def main_() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp)
        cases = [
            (f"force --z 0:0.9:{MAX_Z_COUNT} (text)", ["force", "IOS-4", "--z", f"0:0.9:{MAX_Z_COUNT}"], 2.0, 1),
            (
                f"force --z 0:0.9:{MAX_Z_COUNT} --json",
                ["force", "IOS-4", "--z", f"0:0.9:{MAX_Z_COUNT}", "--json"],
                4.0,
                1,
            ),
            (f"crawl --cycles {MAX_CYCLES}", ["crawl", "IOS-4", "--cycles", str(MAX_CYCLES)], 2.0, 1),
            (f"curve --z 0:0.9:{MAX_Z_COUNT}", ["curve", "IOS-4", "--z", f"0:0.9:{MAX_Z_COUNT}"], 8.0, 1),
            (
                f"pattern IOS-4 -n 200 PDF ({MAX_PDF_PAGES} pages)",
                ["pattern", "IOS-4", "-n", "200", "-o", str(out / "p.pdf")],
                1.5 * MAX_PDF_PAGES,
                1,
            ),
            (
                "animate 10 frames up + 8 back",
                ["animate", "IOS-4", "--to", "0.8", "-o", str(out / "a.gif"), "--frames", "10"],
                0.2 * 18,
                18,
            ),
        ]
        print(f"{'case':<44} {'measured s':>10} {'stated s':>9} {'per item s':>10}")
        for label, argv, stated, items in cases:
            dt = timed(argv, args.repeat)
            print(f"{label:<44} {dt:10.2f} {stated:9.1f} {dt / items:10.3f}")


if __name__ == "__main__":
    main_()
