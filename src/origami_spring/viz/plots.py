"""Matplotlib plots of per-z~ quantities (Figs 2c/f/i, S6, S10, S11 style), units on the axes.

All curves come from :func:`~origami_spring.geometry.records.geometry_columns`; files are written atomically.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from origami_spring.errors import invalid
from origami_spring.geometry.design import Design
from origami_spring.geometry.records import geometry_columns
from origami_spring.viz.backend import pyplot, save_figure

__all__ = ["QUANTITIES", "plot_quantities", "save_figure"]

#: quantity name -> (columns plotted, y label). Twist per cell is shown in both descriptions.
QUANTITIES: dict[str, tuple[tuple[str, ...], str]] = {
    "radius": (("r_over_r0",), "r / r0"),
    "twist": (("twist_per_cell_rad_paper", "twist_per_cell_rad_geometric"), "twist per cell θ~ (rad)"),
    "omega_b": (("omega_b_rad",), "ω_B (rad)"),
    "omega2": (("omega2_rad",), "ω_2 (rad)"),
    "omega1": (("omega1_rad", "omega1_dihedral_rad"), "ω_1 (rad)"),
    "length": (("length_mm_paper", "length_mm_geometric"), "length z (mm)"),
}

_STYLE = {"paper": "-", "geometric": "--", "dihedral": ":"}
#: Legend names of columns whose name does not end in their description.
_CURVE_NAMES = {"omega1_rad": "φ+φ′, paper", "omega1_dihedral_rad": "dihedral"}


def plot_quantities(
    designs: Sequence[Design],
    quantities: Sequence[str],
    path: str | Path,
    *,
    z_max: float = 0.95,
    points: int = 191,
) -> Path:
    """One panel per quantity, one curve per design (and per description), saved to ``path``."""
    for q in quantities:
        if q not in QUANTITIES:
            raise invalid("quantities", q, ", ".join(QUANTITIES))
    if isinstance(z_max, bool) or not isinstance(z_max, (int, float)) or not 0 < z_max < 1:
        raise invalid("z_max", z_max, "a number in (0, 1)")
    z = np.linspace(0.0, z_max, points)
    fig, axes = pyplot().subplots(1, len(quantities), figsize=(4.6 * len(quantities), 3.8), squeeze=False)
    for ax, q in zip(axes[0], quantities, strict=True):
        columns, ylabel = QUANTITIES[q]
        for idx, d in enumerate(designs):
            cols = geometry_columns(d, z)
            color = f"C{idx}"
            for c in columns:
                tag = next((t for t in _STYLE if t in c), "paper")
                name = _CURVE_NAMES.get(c, tag if tag != "paper" else c.split("_")[-1])
                label = d.name if len(columns) == 1 else f"{d.name} ({name})"
                ax.plot(cols["z"], cols[c], _STYLE[tag], color=color, label=label)
        ax.set_xlabel("extension ratio z~")
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    return save_figure(fig, path)
