"""The report's Fig. 3b-style map: IOS-4 and RIOS-4 stretched by the solver, coloured by energy density."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from origami_spring.report.figures import fig3b_energy_map
from origami_spring.report.solver_part import run_solver


@pytest.mark.slow
def test_energy_map_png(tmp_path: Path) -> None:
    runs, _ = run_solver(("IOS-4", "RIOS-4"), target_z=0.5, steps=6)
    out = fig3b_energy_map(tmp_path / "map.png", runs)
    img = np.asarray(Image.open(out).convert("RGB"), dtype=float)
    assert img.shape[1] > img.shape[0] * 0.8  # two panels side by side and a colour bar
    coloured = np.ptp(img, axis=2) > 40  # viridis facets, not grey lines or white background
    left, right = coloured[:, : img.shape[1] // 2], coloured[:, img.shape[1] // 2 :]
    assert left.sum() > 500 and right.sum() > 500
