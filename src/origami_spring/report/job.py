"""``reproduce``: every table and figure of the paper that a model can produce, into one folder.

Layout of ``out``::

    index.html            self-contained page (figures embedded)
    report.json           every table, the summary, timings, status of the solver and render parts
    tables/<id>.csv       one CSV per table (paper and computed columns side by side)
    figures/<name>.png    the figures

Run it with :func:`reproduce`; ``progress`` is called with the name of each step before it runs
(the CLI shows a rich progress bar). Without the structural solver it takes a few seconds.
"""

from __future__ import annotations

import json
import os
import platform
import time
from collections.abc import Callable
from contextlib import nullcontext
from dataclasses import dataclass, field
from datetime import UTC, datetime
from itertools import pairwise
from pathlib import Path
from typing import Any

import numpy as np

from origami_spring._version import __version__
from origami_spring.errors import invalid
from origami_spring.geometry.design import PAPER_TYPES, Design
from origami_spring.io import atomic_write_text, prepare_output_folder
from origami_spring.mechanics import preset_params
from origami_spring.ranges import MAX_CYCLES, check_count
from origami_spring.report import figures as figs
from origami_spring.report.errata import errata_table
from origami_spring.report.geometry_tables import fig2_table, fold_angle_table, radius_table, table_s1
from origami_spring.report.mechanics_tables import fig3c_table, table_s2, table_s3
from origami_spring.report.page import FigureEntry, Section, render_page
from origami_spring.report.pool import SolverBatch, check_jobs, where_run
from origami_spring.report.robot_tables import cliff_table, crawl_table, ejection_table, transformer_table
from origami_spring.report.solver_part import SolverRun, solver_figures, solver_table
from origami_spring.report.table import Cell, ReportTable, number
from origami_spring.robots import (
    CrawlResult,
    Ejection,
    crawl,
    ejection_ranking,
    transformer_design,
    transformer_motion,
)
from origami_spring.robots.figures import plot_crawl, plot_ejection_ranking, plot_transformer

__all__ = ["STEPS", "ReproduceResult", "reproduce"]

#: Names of the steps, in order (for progress displays).
STEPS: tuple[str, ...] = (
    "Table S1",
    "Fig. 2c/f/i",
    "Figs S6, S10, S11",
    "Tables S2, S3",
    "Fig. 3c",
    "Fig. 4a ejector",
    "Fig. 5b crawler",
    "Fig. 6 transformer",
    "3D render",
    "structural solver",
    "errata",
    "write CSV/JSON/HTML",
)


@dataclass(frozen=True)
class ReproduceResult:
    """What :func:`reproduce` wrote.

    Attributes
    ----------
    out : the output folder.
    index_html : path of the page.
    tables : every table, by id.
    figures : figure file paths (existing files only).
    optional : status text of the 3D render and of the solver part (run or not).
    seconds : wall time, s.
    step_seconds : wall time of each step of :data:`STEPS`, s (with worker processes the solver runs
        go on during the steps before "structural solver", which then only waits for what is left).
    solver_seconds : wall time of each solver run by type, s (in its worker process).
    """

    out: Path
    index_html: Path
    tables: dict[str, ReportTable]
    figures: list[Path]
    optional: dict[str, str]
    seconds: float
    step_seconds: dict[str, float] = field(default_factory=dict)
    solver_seconds: dict[str, float] = field(default_factory=dict)


def _summary(
    tables: dict[str, ReportTable],
    ranking: dict[str, list[Ejection]],
    crawls: list[CrawlResult],
    optional: dict[str, str],
) -> list[str]:
    """The findings paragraph: each number read by column name from the tables just built."""
    printed, corrected = "paper (Table S1 as printed)", "paper (corrected, ERRATA 2-3)"
    misprint = [
        r
        for r in tables["table_s1"].records()
        if str(r["quantity"]).startswith(("P =", "Q =")) and r[printed] != r[corrected]
    ]
    mis_txt = ", ".join(
        f"{r['type']} {str(r['quantity'])[0]}(0) printed {number(r[printed]):.3g} vs {number(r[corrected]):.3g}"
        for r in misprint
    )
    evidence = {str(r["erratum"]).split()[0]: str(r["computed evidence"]) for r in tables["errata"].records()}
    masses = [r for r in tables["table_s3"].records() if str(r["structure"]) in PAPER_TYPES]
    mass_dev = max(abs(number(r["computed / paper − 1"])) for r in masses)
    r9 = [e.spring.name for e in ranking["eq9"]]
    re_ = [e.spring.name for e in ranking["energy"]]
    rios4 = next(e for e in ranking["eq9"] if e.spring.name == "RIOS-4")
    c = crawls[0]
    cliff = tables["fig5c_cliff"].records()[-1]
    tr = tables["fig6_transformer"].records()[0]
    return [
        "Kinematics: the printed closed forms of r/r0 (Eq. 3, S6, S10, S14) agree with the general-k "
        f"circumference solve ({evidence['1']}); Table S1 misprints confirmed: {mis_txt}.",
        f"Twist: Eq. 4 is larger than the 3D lattice's twist by 2k/(k-1) ({evidence['5']}); λ of Table S1 is "
        f"empirical ({evidence['6']}). Both descriptions are reported everywhere, never mixed.",
        f"Facets of the continuum model are not flat ({evidence['7']}); ω1 = φ + φ' vs true dihedral: {evidence['8']}.",
        f"Table S2: {evidence['10']}. Octagon prefactor: {evidence['9']}.",
        f"Table S3: sheet-area masses within {100 * mass_dev:.1f}% of the printed IOS/RIOS masses; the printed POS "
        "mass (0.198 g) is half of two 16-square ribbons.",
        f"Ejector (Fig. 4a): Eq. 9 as printed ranks {', '.join(r9)}; the energy balance ranks {', '.join(re_)}. "
        f"Neither reproduces the paper (RIOS-4 best at x/z0 ≈ 3): RIOS-4 gives x/z0 = {rios4.ratio_eq9:.0f} "
        f"(Eq. 9) / {rios4.ratio_energy:.0f} (energy) at μ = {rios4.mu:g}; x/z0 = 3 would need μ = "
        f"{rios4.mu_for_ratio_eq9:.0f} / {rios4.mu_for_ratio_energy:.0f}.",
        f"Crawler (Fig. 5b): {c.design.name} with perfect recovery advances {c.step_mm[0]:.1f} mm = "
        f"{c.step_mm[0] / c.z0_mm:.2f} z0 per cycle (= extension gained from z~0 to 0.8); cliff bounds "
        f"{number(cliff['computed balance bound (gap / L0)']):.2f}–"
        f"{number(cliff['computed reach bound (gap / L0)']):.2f} body lengths bracket the paper's 1.3.",
        f"Transformer (Fig. 6): λ l_f = {number(tr['computed z (a = 10 mm)']):.1f} mm for a = 10 mm (the paper's "
        f"96.4), {number(tr['computed z (r0 = 10 mm reading)']):.1f} mm if r0 = 10 mm (ERRATA 12).",
        "Solver and 3D render: " + "; ".join(f"{k}: {v}" for k, v in optional.items()) + ".",
        *_solver_summary(tables),
    ]


def _solver_summary(tables: dict[str, ReportTable]) -> list[str]:
    t = tables.get("solver_fig2_fig3b")
    if t is None:
        return []
    rows = t.records()

    def num(x: Cell) -> str:
        return "—" if x is None else f"{number(x):.2f}"

    parts = [
        f"{r['type']}: RMS vs Eq. 4 {num(r['computed RMS solver − paper (rad/cell, whole path)'])}, vs lattice "
        f"{num(r['computed RMS solver − geometric (rad/cell, within the lattice)'])} rad/cell (lattice up to "
        f"{num(r['computed stretch the lattice describes (mm)'])} mm)"
        for r in rows
    ]
    strain = [f"{r['type']} {abs(number(r['computed solver max bar strain'])):.3f}" for r in rows]
    force = [
        f"{r['type']} {number(r['computed solver force (N)']):.0f} N vs "
        f"{number(r['computed mechanics force (N, Table S2)']):.1f} N"
        for r in rows
    ]
    return [
        "Solver, twist gained from the free state compared at the same stretch with each description: "
        f"{'; '.join(parts)}.",
        f"Solver max bar strain (Fig. 3b analogue): {', '.join(strain)}; end force solver vs Table S2 model: "
        f"{', '.join(force)}.",
    ]


def reproduce(
    out: str | Path,
    *,
    progress: Callable[[str], None] | None = None,
    crawl_cycles: int = 5,
    solver: bool = False,
    solver_types: tuple[str, ...] = PAPER_TYPES,
    force: bool = False,
    jobs: int | None = 1,
) -> ReproduceResult:
    """Regenerate the paper's tables and figures into ``out`` (created if missing).

    ``out`` is a new or empty folder, or one this toolkit wrote before (it holds its marker file), whose
    files of the same names are replaced atomically; any other non-empty folder needs ``force=True`` (so a
    report never silently replaces someone's ``index.html``). ``progress`` gets each step name of
    :data:`STEPS` before it runs, and detail messages (not in :data:`STEPS`, e.g. ``"solver IOS-4"``) inside
    long steps. ``crawl_cycles`` (>= 1) are the crawler cycles shown (Fig. 5b); ``solver`` runs the
    structural solver for ``solver_types`` (else its part says "not run"), in ``jobs`` worker processes
    (:class:`~.pool.SolverBatch`, [1, MAX_JOBS]; None: the cores this process may use; 1, the default: in
    this process; with more, a calling script needs the ``if __name__ == "__main__":`` guard, as any use of
    :mod:`multiprocessing`).
    """
    t_start = time.perf_counter()
    if not isinstance(out, (str, os.PathLike)):
        raise invalid("out", out, "a folder path")
    check_count("crawl_cycles", crawl_cycles, 1, MAX_CYCLES)  # before any mkdir
    n_jobs = check_jobs(jobs)
    out = prepare_output_folder(out, force=force, name="out")
    fig_dir, tab_dir = out / "figures", out / "tables"
    fig_dir.mkdir(parents=True, exist_ok=True)
    tab_dir.mkdir(parents=True, exist_ok=True)
    # leaving the batch (also on an error) shuts the solver's workers down; its runs start now
    with SolverBatch(solver_types, jobs=n_jobs) if solver else nullcontext() as batch:
        marks: list[tuple[str, float]] = []  # (step, its start time)
        tables: dict[str, ReportTable] = {}
        figures: dict[str, FigureEntry] = {}
        optional: dict[str, str] = {}

        def step(name: str) -> None:
            marks.append((name, time.perf_counter()))
            if progress is not None:
                progress(name)

        def fig(key: str, path: Path, caption: str) -> None:
            figures[key] = FigureEntry(path, caption)

        step("Table S1")
        tables["table_s1"] = table_s1()
        step("Fig. 2c/f/i")
        tables["fig2_twist"] = fig2_table()
        fig("fig2", figs.fig2_twist(fig_dir / "fig2_twist.png"), "Fig. 2c/f/i — θ~ vs z~, both descriptions")
        step("Figs S6, S10, S11")
        tables["fig_s6_radius"] = radius_table()
        tables["fig_s10_s11_angles"] = fold_angle_table()
        fig("s6", figs.fig_s6(fig_dir / "fig_s6_radius.png"), "Fig. S6 — r / r0 vs z~ (IOS-10, IOS-12 ours)")
        fig("s10", figs.fig_s10(fig_dir / "fig_s10_omega_b.png"), "Fig. S10 — ω_B vs z~ (IOS)")
        fig("s11", figs.fig_s11(fig_dir / "fig_s11_omega2.png"), "Fig. S11 — ω_2 vs z~ (RIOS)")
        step("Tables S2, S3")
        tables["table_s2"] = table_s2()
        tables["table_s3"] = table_s3()
        step("Fig. 3c")
        tables["fig3c_force"] = fig3c_table()
        fig("3c", figs.fig3c_force(fig_dir / "fig3c_force.png"), "Fig. 3c — F~ vs z~ from the Table S2 presets")
        step("Fig. 4a ejector")
        ranking = ejection_ranking()
        tables["fig4a_ejection"] = ejection_table(ranking)
        fig(
            "4a",
            plot_ejection_ranking(ranking, fig_dir / "fig4a_ejection.png"),
            "Fig. 4a — x_ej / z0, both variants (log scale); dashed: the paper's ≈ 3",
        )
        step("Fig. 5b crawler")
        ios8 = Design.from_type("IOS-8")
        p8 = preset_params(ios8)
        crawls = [
            crawl(ios8, z_free=p8.z0, cycles=crawl_cycles, target_z=0.8, params=p8, recovery_ratio=rho)
            for rho in (1.0, 0.95)
        ]
        tables["fig5b_crawler"] = crawl_table(crawls)
        tables["fig5c_cliff"] = cliff_table()
        fig(
            "5b",
            plot_crawl(crawls, fig_dir / "fig5b_crawler.png"),
            "Fig. 5b — u / z0 of centre (solid), head (dashed), tail (dotted); ρ = 1 and an illustrative ρ = 0.95",
        )
        step("Fig. 6 transformer")
        tdesign = transformer_design()
        tables["fig6_transformer"] = transformer_table()  # at z~ = 0.1, 0.2, ..., 0.9
        fig(
            "6",
            plot_transformer(transformer_motion(tdesign, np.linspace(0.0, 0.95, 96)), fig_dir / "fig6_transformer.png"),
            "Fig. 6 — rotation of the middle vs extension and rolling distance (a = 10 mm, n = 4, R = 20 mm)",
        )
        step("3D render")
        optional["3D render"] = caption = "3D render of RIOS-4 at z~ = 0.5: iso, side and top views"
        fig("render", figs.render_rios4(fig_dir / "render_rios4.png"), caption)
        step("structural solver")
        runs, optional["structural solver"] = _solver_part(batch, progress, fig_dir, tables, fig)
        from origami_spring.report.sliding_part import sliding_table
        from origami_spring.solver.sliding import load_sliding_study

        tables["solver_sliding"] = sliding_table(*load_sliding_study())  # stored study rows, not re-solved
        step("errata")
        tables["errata"] = errata_table(ranking)
        step("write CSV/JSON/HTML")
        for t in tables.values():
            atomic_write_text(tab_dir / f"{t.id}.csv", t.to_csv())
        summary = _summary(tables, ranking, crawls, optional)
        sections = _sections(tables, figures, optional)
        solver_seconds = {r.design.name: r.seconds for r in runs}
        workers = None if batch is None else batch.workers
        meta = (
            f"origami-spring {__version__} · generated {datetime.now(UTC).strftime('%Y-%m-%d %H:%M UTC')} · "
            f"Python {platform.python_version()} · "
            f"{_timing_text(time.perf_counter() - t_start, solver_seconds, workers)} · "
            "paper: Chen, Feng, Lv, Duan, 'Origami spring-inspired shape morphing for flexible robotics'"
        )
        page = render_page("Origami springs — the paper reproduced", meta, summary, sections)
        index = atomic_write_text(out / "index.html", page)
        marks.append(("", time.perf_counter()))
        step_seconds = {name: t1 - t0 for (name, t0), (_, t1) in pairwise(marks)}
        seconds = time.perf_counter() - t_start
        record: dict[str, Any] = {
            "version": __version__,
            "seconds": seconds,
            "step_seconds": step_seconds,
            "solver_seconds": solver_seconds,
            "solver_workers": workers,
            "summary": summary,
            "optional": optional,
            "figures": {k: (None if f.path is None else f"figures/{f.path.name}") for k, f in figures.items()},
            "tables": {k: t.to_record() for k, t in tables.items()},
        }
        atomic_write_text(out / "report.json", json.dumps(record, indent=1, allow_nan=False, default=_json_default))
        return ReproduceResult(
            out=out,
            index_html=index,
            tables=tables,
            figures=[f.path for f in figures.values() if f.path is not None],
            optional=optional,
            seconds=seconds,
            step_seconds=step_seconds,
            solver_seconds=solver_seconds,
        )


def _solver_part(
    batch: SolverBatch | None,
    progress: Callable[[str], None] | None,
    fig_dir: Path,
    tables: dict[str, ReportTable],
    fig: Callable[[str, Path, str], None],
) -> tuple[list[SolverRun], str]:
    """The solver step: the segmented springs against the series model (:mod:`.segments_part`), in this
    process while the workers run; then the runs (started with the report), their table and figures."""
    if batch is None:
        return [], "not run (pass --solver)"
    from origami_spring.report import segments_part as seg

    if progress is not None:
        progress("solver segmented springs")
    seg_runs = seg.run_segments()
    tables["solver_segments"] = seg.segments_table(seg_runs)
    fig(
        "solver_segments",
        seg.segments_figure(seg_runs, fig_dir / "solver_segments.png"),
        "Segmented springs: each segment's twist, solver vs the lattice and the series model",
    )
    runs, status = batch.collect(progress)
    if runs:
        tables["solver_fig2_fig3b"] = solver_table(runs)
        tw, f3b = solver_figures(runs, fig_dir / "solver_fig2_twist.png", fig_dir / "solver_fig3b.png")
        fig("solver_twist", tw, "Fig. 2c/f/i with solver points: twist gained from the free state (solver)")
        fig("solver_3b", f3b, "Fig. 3b analogue: largest bar strain and membrane-energy share at z~ = 0.8 (solver)")
        if {"IOS-4", "RIOS-4"} <= {r.design.name for r in runs}:  # drawn from the runs' own states
            emap = figs.fig3b_energy_map(fig_dir / "solver_fig3b_map.png", runs)
            fig("solver_3b_map", emap, "Fig. 3b style: IOS-4 and RIOS-4 at z~ = 0.8, coloured by energy density")
    return runs, status


def _timing_text(seconds: float, solver_seconds: dict[str, float], workers: int | None) -> str:
    """Wall time of the whole report and how the solver runs shared it (``workers`` None: not run)."""
    if workers is None:
        return f"{seconds:.1f} s (solver not run)"
    where = f"{where_run(workers)} alongside the other steps" if workers else where_run(workers)
    busy = sum(solver_seconds.values())
    return f"{seconds:.1f} s with the solver ({len(solver_seconds)} runs {where}, {busy:.1f} s of solver time)"


def _json_default(o: object) -> object:
    if isinstance(o, np.generic):
        return o.item()
    raise TypeError(f"not JSON serialisable: {type(o).__name__}")


def _sections(tables: dict[str, ReportTable], f: dict[str, FigureEntry], optional: dict[str, str]) -> list[Section]:
    t = tables
    return [
        Section(
            "kinematics",
            "Kinematics: Table S1, Fig. 2, Figs S6/S10/S11",
            "Continuum stretch-twist model for general k. 'paper' = Eq. 4 and Table S1 λ; 'geometric' = the 3D "
            "vertex lattice (ERRATA 5-6).",
            (t["table_s1"], t["fig2_twist"], t["fig_s6_radius"], t["fig_s10_s11_angles"]),
            (f["fig2"], f["s6"], f["s10"], f["s11"]),
        ),
        Section(
            "mechanics",
            "Mechanics: Tables S2, S3, Fig. 3c",
            "Force model Eqs. 6-8 with the Table S2 presets; exponents ξ computed from z~0 (ERRATA 9-11).",
            (t["table_s2"], t["table_s3"], t["fig3c_force"]),
            (f["3c"],),
        ),
        Section(
            "ejector",
            "Ejector: Fig. 4a",
            "Eq. 9 as printed and a dimensionally consistent energy balance (ERRATA 13), six springs plus POS.",
            (t["fig4a_ejection"],),
            (f["4a"],),
        ),
        Section(
            "crawler",
            "Crawler: Fig. 5b, 5c",
            "Stretch to z~ = 0.8 with the tail fixed, recover with the head fixed; energy per cycle from Eqs. 6-8.",
            (t["fig5b_crawler"], t["fig5c_cliff"]),
            (f["5b"],),
        ),
        Section(
            "transformer",
            "Transformer: Fig. 6",
            "Two IOS-4 of opposite chirality; θ = n θ~, z = λ l_f z~ (ERRATA 12).",
            (t["fig6_transformer"],),
            (f["6"],),
        ),
        Section(
            "optional",
            "Solver and fabrication outputs",
            " ".join(f"{k}: {v}." for k, v in optional.items()),
            tuple(t[k] for k in ("solver_fig2_fig3b", "solver_segments", "solver_sliding") if k in t),
            tuple(f[k] for k in ("solver_twist", "solver_3b", "solver_3b_map", "solver_segments", "render") if k in f),
        ),
        Section("errata", "Errata with computed evidence", "", (t["errata"],), ()),
    ]
