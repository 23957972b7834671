"""The two twist descriptions (ERRATA 5-6) for IOS-4, -6, -8, plotted side by side.

Run: ``python examples/twist_descriptions.py [OUTPUT_DIR]``.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

import origami_spring as osp
from origami_spring.viz.plots import plot_quantities


def main(out: Path) -> dict[str, float]:
    out.mkdir(parents=True, exist_ok=True)
    designs = [osp.Design.from_type(n, r0_mm=10.0, cells=8) for n in ("IOS-4", "IOS-6", "IOS-8")]
    ratios = {}
    for d in designs:
        kin = osp.kinematics(d, np.array([0.5]))
        ratios[d.name] = float(kin.twist_per_cell_paper[0] / kin.twist_per_cell_geometric[0])
        print(f"{d.name}: paper/geometric twist = {ratios[d.name]:.4f} (2k/(k-1) = {2 * d.k / (d.k - 1):.4f})")
    png = plot_quantities(designs, ["twist", "length"], out / "twist_descriptions.png")
    print(f"wrote {png}")
    return ratios


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("example-output"))
