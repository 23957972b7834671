"""The report's figures (PNG): Figs 2c/f/i, S6, S10, S11, 3c, 4a, 5b, 6, the 3D render and the Fig. 3b-style map.

Curves come from the library (kinematics, folded angles, mechanics presets, robots); the 3D picture
from :mod:`origami_spring.viz.render`; the energy map from the solver (with ``--solver``).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from origami_spring.errors import invalid
from origami_spring.geometry.design import PAPER_TYPES, Design
from origami_spring.geometry.kinematics import kinematics, twist_per_cell_paper_closed_form
from origami_spring.mechanics import force_per_crease_length, preset_params
from origami_spring.viz.backend import pyplot
from origami_spring.viz.plots import plot_quantities, save_figure

if TYPE_CHECKING:
    from origami_spring.report.solver_part import SolverRun

__all__ = ["fig2_twist", "fig3b_energy_map", "fig3c_force", "fig_s6", "fig_s10", "fig_s11", "render_rios4"]


def fig2_twist(path: Path) -> Path:
    """Fig. 2c/f/i: θ~ vs z~ for IOS-4/6/8 — paper description, geometric, Eq. 4 markers.

    Solver points are drawn separately (``solver_part.solver_figures``), against the physical stretch.
    """
    z = np.linspace(0.0, 0.95, 191)
    zm = np.linspace(0.05, 0.95, 10)
    fig, axes = pyplot().subplots(1, 3, figsize=(13, 3.8))
    for ax, (k, panel) in zip(axes, ((2, "c"), (3, "f"), (4, "i")), strict=True):
        d = Design.from_type(f"IOS-{2 * k}")
        kin = kinematics(d, z)
        ax.plot(z, kin.twist_per_cell_paper, "-", label="paper description (Eq. 4)")
        ax.plot(z, kin.twist_per_cell_geometric, "--", label="geometric (lattice, ERRATA 5)")
        ax.plot(zm, twist_per_cell_paper_closed_form(k, zm), "o", ms=4, mfc="none", label="Eq. 4 closed form")
        ax.set_title(f"Fig. 2{panel}: {d.name}", fontsize=10)
        ax.set(xlabel="extension ratio z~", ylabel="twist per cell θ~ (rad)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    return save_figure(fig, path)


def fig_s6(path: Path) -> Path:
    """Fig. S6: r / r0 vs z~ for IOS-4 … IOS-12 (k = 5, 6 ours)."""
    return plot_quantities([Design.from_type(f"IOS-{2 * k}") for k in range(2, 7)], ["radius"], path)


def fig_s10(path: Path) -> Path:
    """Fig. S10: ω_B vs z~ for IOS-4/6/8."""
    return plot_quantities([Design.from_type(n) for n in ("IOS-4", "IOS-6", "IOS-8")], ["omega_b"], path)


def fig_s11(path: Path) -> Path:
    """Fig. S11: ω_2 vs z~ for RIOS-4/6/8."""
    return plot_quantities([Design.from_type(n) for n in ("RIOS-4", "RIOS-6", "RIOS-8")], ["omega2"], path)


def fig3c_force(path: Path) -> Path:
    """Fig. 3c: F~ vs z~ of the six types from Table S2 presets; right panel the compression region."""
    z = np.linspace(0.0, 0.85, 171)
    fig, axes = pyplot().subplots(1, 2, figsize=(11, 4))
    for i, name in enumerate(PAPER_TYPES):
        d = Design.from_type(name)
        p = preset_params(d)
        f = force_per_crease_length(d, p, z)
        style = "--" if d.rigidized else "-"
        axes[0].plot(z, f, style, color=f"C{i // 2}", label=name)
        zc = np.linspace(0.0, p.z0, 20)
        axes[1].plot(zc, force_per_crease_length(d, p, zc), style, color=f"C{i // 2}", label=f"{name} (z~0 = {p.z0})")
    axes[0].set_title("Fig. 3c (left): tension and compression, Eqs. 6, 8", fontsize=10)
    axes[1].set_title("Fig. 3c (right): compression region, Eq. 6", fontsize=10)
    for ax in axes:
        ax.axhline(0, color="k", lw=0.5)
        ax.set(xlabel="extension ratio z~", ylabel="F~ = F / (2 a n n_pr) (N/mm)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    return save_figure(fig, path)


def render_rios4(path: Path) -> Path:
    """3D pictures of RIOS-4 (r0 = 10 mm, n = 8) at z~ = 0.5 by :func:`~origami_spring.viz.render.render_png`."""
    from origami_spring.viz.render import render_png

    return render_png(Design.from_type("RIOS-4"), 0.5, path, views=("iso", "side", "top"), size_px=(1500, 560))


def fig3b_energy_map(path: Path, runs: Sequence[SolverRun]) -> Path:
    """Fig. 3b style: the IOS-4 and RIOS-4 solver runs side by side at their last state, each facet
    coloured by its strain-energy density (mJ/mm^2, one colour scale; ``solver.results.write_energy_map_png``).

    Draws the states of the report's own runs (no second solve). A run that stopped short of its target
    is drawn at its last converged z~, which the panel title states.
    """
    from origami_spring.solver.results import write_energy_map_png

    by = {r.design.name: r for r in runs}
    if not {"IOS-4", "RIOS-4"} <= by.keys():
        raise invalid("runs", sorted(by), "solver runs of IOS-4 and RIOS-4")
    return write_energy_map_png([by["IOS-4"].path, by["RIOS-4"].path], path)
