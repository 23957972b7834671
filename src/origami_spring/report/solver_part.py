"""Part of the report: the structural solver.

For each paper type (r0 = 10 mm, n = 8) the bar-and-hinge solver stretches the spring from its free
state z~0 to z~ = 0.8 (paper lambda, as the FEA's 150 mm, ERRATA 6). The report compares the twist it
finds with both kinematic descriptions at the same physical stretch from the free state (each
description maps the stretch to its own z~ through its own lambda: ``z_paper`` and ``z_geometric``
of the solver CSV; the geometric description ends where z_geometric reaches 1), as twist gained from
the free state, Δθ~ = θ~(z~) − θ~(z~0), so that no description's offset is mixed in. It also compares
the force with the mechanics model and gives, as the Fig. 3b analogue, the largest bar strain and the
energy split at the end. A run that fails is named, with its error, in the solver part's status.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from origami_spring.solver.result import PathResult
from numpy.typing import NDArray

from origami_spring.geometry.design import PAPER_TYPES, Design
from origami_spring.geometry.kinematics import kinematics
from origami_spring.mechanics import force_N, preset_params
from origami_spring.report.table import Cell, ReportTable, finite
from origami_spring.viz.backend import pyplot
from origami_spring.viz.plots import save_figure

__all__ = ["SolverRun", "run_solver", "solve_type", "solver_figures", "solver_table"]

FloatArray = NDArray[np.float64]

#: Fig. 3b, in words (the paper prints no numbers).
_FIG3B_PAPER = "RIOS: lower maximal stress than IOS (Fig. 3b, Mises)"


@dataclass(frozen=True)
class SolverRun:
    """One traced stretch. Arrays (m,) over converged increments.

    Attributes
    ----------
    design : Design.  complete : whether z~ = 0.8 was reached.  seconds : wall time, s.
    z : paper extension ratio of each increment (Eq. 5, preset lambda).
    z_geometric : the lattice's extension ratio at the same length (NaN beyond the lattice).
    stretch_mm : length gained from the free state, mm.
    twist_rad : rotation of the top end from the free state, rad.
    force_N : axial force, N.
    summary : the solver's own JSON summary (max strain, energy, timings).
    energy_mJ : (fold, bend, stretch) at the last increment, mJ.
    path : the solver's result itself (its states draw the energy map without a second solve).
    """

    design: Design
    complete: bool
    seconds: float
    z: FloatArray
    z_geometric: FloatArray
    stretch_mm: FloatArray
    twist_rad: FloatArray
    force_N: FloatArray
    summary: dict[str, Any]
    energy_mJ: tuple[float, float, float]
    path: PathResult = field(repr=False, compare=False)


def solve_type(name: str, target_z: float = 0.8, steps: int = 20) -> SolverRun | str:
    """One traced stretch of the paper type ``name`` to ``target_z`` (paper lambda, Eq. 5) in ``steps``
    nominal increments; a text naming the type and the error when the solver raises.

    A module-level function of plain arguments, so that a worker process of :mod:`report.pool` runs it
    exactly as the serial loop does (the result is the same to the last bit). BLAS runs on one thread
    here: its results depend on its thread count (a dense eigh differs in the last bits between 1 and 2
    OpenBLAS threads), and spinning BLAS threads fight the other workers (that 783 x 783 eigh took 2.9 s
    on one thread and 22.5 s on two on the loaded 2-core machine).
    """
    from threadpoolctl import threadpool_limits

    from origami_spring.solver.model import build_model
    from origami_spring.solver.options import SolverOptions as options
    from origami_spring.solver.result import PathConvergenceError as path_error
    from origami_spring.solver.results import path_table, summary
    from origami_spring.solver.trace import stretch_to

    d = Design.from_type(name)
    t0 = time.perf_counter()
    try:
        with threadpool_limits(limits=1, user_api="blas"):
            model = build_model(d)
            result = stretch_to(model, target_z, options(steps=steps))  # a partial path keeps what converged
    except path_error as exc:
        return f"{name}: {exc}"
    except Exception as exc:
        return f"{name}: {type(exc).__name__}: {exc}"
    cols = path_table(result)
    last = result.increments[-1].energy
    return SolverRun(
        design=d,
        complete=bool(result.complete),
        seconds=time.perf_counter() - t0,
        z=np.asarray(cols["z"], float),
        z_geometric=np.asarray(cols["z_geometric"], float),
        stretch_mm=np.asarray(cols["stretch_mm"], float),
        twist_rad=np.asarray(cols["twist_rad"], float),
        force_N=np.asarray(cols["force_N"], float),
        summary=summary(result),
        energy_mJ=(float(last.fold_mJ), float(last.bend_mJ), float(last.stretch_mJ)),
        path=result,
    )


def run_solver(
    types: tuple[str, ...] = PAPER_TYPES,
    *,
    target_z: float = 0.8,
    steps: int = 20,
    progress: Callable[[str], None] | None = None,
    jobs: int = 1,
) -> tuple[list[SolverRun], str]:
    """Run the solver for each type (in ``jobs`` worker processes when > 1, see :class:`SolverBatch`);
    returns the runs in the order of ``types`` and a status text."""
    from origami_spring.report.pool import SolverBatch

    with SolverBatch(types, jobs=jobs, target_z=target_z, steps=steps) as batch:
        return batch.collect(progress)


def _delta_twist(d: Design, z: FloatArray, z0: float, description: str) -> FloatArray:
    """Δθ~ = θ~(z~) − θ~(z~0) per cell in one description (``paper``: Eq. 4) at that description's own z~,
    rad; NaN where z~ is not below 1 (the geometric description ends with the lattice)."""
    out = np.full(z.shape, np.nan)
    ok = np.isfinite(z) & (z < 1.0)
    if ok.any():
        kin = kinematics(d, np.append(z[ok], z0))  # the free state last
        per_cell = kin.twist_per_cell_paper if description == "paper" else kin.twist_per_cell_geometric
        out[ok] = per_cell[:-1] - per_cell[-1]
    return out


def _rms(a: FloatArray, b: FloatArray) -> float | None:
    ok = np.isfinite(a) & np.isfinite(b)
    return float(np.sqrt(np.mean((a[ok] - b[ok]) ** 2))) if ok.any() else None


def solver_table(runs: list[SolverRun]) -> ReportTable:
    """Fig. 2 solver points and Fig. 3b analogue at the last converged increment of each run."""
    rows: list[dict[str, Cell]] = []
    for r in runs:
        d = r.design
        p = preset_params(d)
        z_end = float(min(r.z[-1], 0.999))
        solver_dt = r.twist_rad / d.cells
        dp = _delta_twist(d, np.minimum(r.z, 0.999), p.z0, "paper")
        dg = _delta_twist(d, r.z_geometric, p.z0, "geometric")
        total = sum(r.energy_mJ)
        rows.append(
            {
                "type": d.name,
                "paper (Fig. 3b)": _FIG3B_PAPER,
                "computed z~ reached (paper λ)": z_end,
                "computed complete": r.complete,
                "computed solver Δθ~ (rad/cell)": float(solver_dt[-1]),
                "computed model Δθ~ paper (Eq. 4, same stretch)": float(dp[-1]),
                "computed model Δθ~ geometric (same stretch; empty beyond the lattice)": finite(dg[-1]),
                "computed solver force (N)": float(r.force_N[-1]),
                "computed mechanics force (N, Table S2)": float(force_N(d, p, z_end)[0]),
                "computed solver max bar strain": float(r.summary["max_bar_strain"]["value"]),
                "computed solver stretch-energy share": r.energy_mJ[2] / total if total > 0 else None,
                "computed solver time (s)": r.seconds,
                "computed RMS solver − paper (rad/cell, whole path)": _rms(solver_dt, dp),
                "computed RMS solver − geometric (rad/cell, within the lattice)": _rms(solver_dt, dg),
                "computed stretch the lattice describes (mm)": (
                    float(r.stretch_mm[np.isfinite(dg)][-1]) if np.isfinite(dg).any() else None
                ),
            }
        )
    return ReportTable.from_records(
        "solver_fig2_fig3b",
        "Solver: twist gained from z~0, force, and the Fig. 3b analogue at z~ = 0.8",
        rows,
        "Bar-and-hinge model, stiffness from the sheet (Filipov et al. 2017), r0 = 10 mm, n = 8, twist free. "
        "Δθ~ is twist gained from the free state per cell; each description is evaluated at the same physical "
        "stretch (its own lambda maps the stretch to its z~). The paper's FEA (Abaqus C3D8R) is not reproduced.",
    )


def solver_figures(runs: list[SolverRun], twist_path: Path, fig3b_path: Path) -> tuple[Path, Path]:
    """Fig. 2 with solver points (Δθ~ from the free state) and a Fig. 3b analogue bar chart."""
    by = {r.design.name: r for r in runs}
    fig, axes = pyplot().subplots(1, 3, figsize=(13, 3.8))
    for ax, k in zip(axes, (2, 3, 4), strict=True):
        for j, prefix in enumerate(("", "R")):
            name = f"{prefix}IOS-{2 * k}"
            d = Design.from_type(name)
            z0 = preset_params(d).z0
            stretch = np.linspace(0.0, d.stretch_mm(0.85, z0, "paper"), 120)
            dp = _delta_twist(d, d.z_from_stretch(stretch, z0, "paper"), z0, "paper")
            dg = _delta_twist(d, d.z_from_stretch(stretch, z0, "geometric"), z0, "geometric")
            ax.plot(stretch, dp, "-", color=f"C{j}", label=f"{name} paper (Eq. 4, Table S1 λ)")
            ax.plot(stretch, dg, "--", color=f"C{j}", label=f"{name} geometric (lattice)")
            if name in by:
                r = by[name]
                ax.plot(r.stretch_mm, r.twist_rad / d.cells, "o", ms=3, color=f"C{j}", label=f"{name} solver")
        ax.set(xlabel="stretch from the free state (mm)", ylabel="Δθ~ from the free state (rad/cell)")
        ax.set_title(f"Fig. 2{'cfi'[k - 2]} with solver points", fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6)
    fig.tight_layout()
    save_figure(fig, twist_path)
    fig, axes = pyplot().subplots(1, 2, figsize=(10, 3.6))
    names = [r.design.name for r in runs]
    colors = ["C1" if n.startswith("R") else "C0" for n in names]
    axes[0].bar(names, [abs(float(r.summary["max_bar_strain"]["value"])) for r in runs], color=colors)
    axes[0].set_ylabel("max |bar strain| at the end")
    axes[0].set_yscale("log")
    axes[0].set_title("Fig. 3b analogue: strain concentration (IOS blue, RIOS orange)", fontsize=9)
    axes[1].bar(names, [r.energy_mJ[2] / max(sum(r.energy_mJ), 1e-300) for r in runs], color=colors)
    axes[1].set_ylabel("stretch-energy share")
    axes[1].set_title("share of membrane (stretch) energy", fontsize=9)
    for ax in axes:
        ax.tick_params(axis="x", rotation=45, labelsize=8)
        ax.grid(alpha=0.3, axis="y")
    fig.tight_layout()
    save_figure(fig, fig3b_path)
    return twist_path, fig3b_path
