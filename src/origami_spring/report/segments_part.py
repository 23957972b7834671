"""Part of the report: the segmented springs in the structural solver against the series model.

Two small springs (r0 = 10 mm, stretched 6 mm from the free state in 4 increments, twist free): the
transformer's equal-and-opposite chirality flip ``IOS-4:2:right,IOS-4:2:left`` (Fig. 6: the
middle turns, the ends do not) and the mixed ``RIOS-4:1,IOS-4:1`` (the paper's closing proposal
of combining IOSs and RIOSs, no numbers), each against the series model
(:mod:`origami_spring.solver.segments_model`). The series model splits the stretch between IOS and
RIOS segments by the Table S2 force model, the solver by its sheet stiffness: the table's lattice
column (the lattice at the solver's own segment extension) takes that split out.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from origami_spring.geometry.segments import SpringDesign
from origami_spring.report.table import Cell, ReportTable

if TYPE_CHECKING:
    from origami_spring.solver.segments_model import SeriesComparison

__all__ = ["SEGMENT_SPRINGS", "SegmentRun", "run_segments", "segments_figure", "segments_table"]

#: The springs of this part and what the paper says about each.
SEGMENT_SPRINGS: tuple[tuple[str, str], ...] = (
    ("IOS-4:2:right,IOS-4:2:left", "Fig. 6: opposite chiralities glued, the middle turns, the ends do not"),
    ("RIOS-4:1,IOS-4:1", "closing proposal: combine IOSs and RIOSs (no numbers)"),
)
_STRETCH_MM = 6.0
_STEPS = 4


@dataclass(frozen=True)
class SegmentRun:
    """One spring's solver run and its comparison (``comparison`` None when the run did not complete)."""

    spec: str
    paper: str
    complete: bool
    message: str
    comparison: SeriesComparison | None


def run_segments(springs: tuple[tuple[str, str], ...] = SEGMENT_SPRINGS) -> list[SegmentRun]:
    """Trace every spring of :data:`SEGMENT_SPRINGS` (a few seconds in all)."""
    from origami_spring.solver import SolverOptions, simulate
    from origami_spring.solver.segments_model import build_segments_model, compare_with_series

    out: list[SegmentRun] = []
    for spec, paper in springs:
        spring = SpringDesign.from_spec(spec)
        model = build_segments_model(spring)
        r = simulate(model, _STRETCH_MM, SolverOptions(steps=_STEPS))
        cmp = compare_with_series(spring, model, r) if r.complete else None
        out.append(SegmentRun(spec, paper, r.complete, r.message or r.outcome.value, cmp))
    return out


def segments_table(runs: list[SegmentRun]) -> ReportTable:
    """Per segment and in total: solver twist, the lattice at the solver's extension, the series model."""
    rows: list[tuple[Cell, ...]] = []
    for run in runs:
        c = run.comparison
        if c is None:
            rows.append((run.spec, "total", run.paper, False, None, None, None, None, None, None))
            continue
        for i, seg in enumerate(c.spring.segments):
            last = (c.extension_mm[-1, i], c.twist_rad[-1, i], c.lattice_twist_rad[-1, i], c.series_twist_rad[-1, i])
            rows.append((run.spec, f"{i + 1}: {seg.spec}", run.paper, True, *map(float, last), None, None))
        total = (c.twist_rad[-1].sum(), c.lattice_twist_rad[-1].sum(), c.series_twist_rad[-1].sum(), c.force_N[-1])
        ends = map(float, (c.stretch_mm[-1], *total, c.series_force_N[-1]))
        rows.append((run.spec, "total", run.paper, True, *ends))
    return ReportTable(
        id="solver_segments",
        title="Segmented springs in the solver against the series model (6 mm from the free state)",
        columns=(
            "spring",
            "segment",
            "paper",
            "computed complete",
            "computed extension (mm; solver, at the segment's end facets)",
            "computed solver twist (rad)",
            "computed lattice twist at the solver's extension (rad)",
            "computed series-model twist (rad, same end extension)",
            "computed solver force (N)",
            "computed series-model force (N, Table S2)",
        ),
        rows=tuple(rows),
        notes="Bar-and-hinge model of the whole spring (a chirality flip: the two glued end polygons share their "
        "nodes), stiffness from the sheet, r0 = 10 mm, 4 increments, twist free. Twists are measured alike at "
        "both end facets of every segment; the series model is Eqs. 6-8 with the Table S2 presets in series, "
        "geometric description (ERRATA 5-6). The end extension is the end centre's; a segment's extension "
        "is its end facets', which lag the centres as the end facets cone.",
    )


def segments_figure(runs: list[SegmentRun], path: Path) -> Path:
    """Each segment's twist against the end stretch: solver (points), lattice at the solver's extension, series."""
    from origami_spring.viz.backend import pyplot
    from origami_spring.viz.plots import save_figure

    fig, axes = pyplot().subplots(1, len(runs), figsize=(5.2 * len(runs), 3.8), squeeze=False)
    for ax, run in zip(axes[0], runs, strict=True):
        c = run.comparison
        ax.set_title(run.spec, fontsize=9)
        ax.set_xlabel("end stretch from the free state (mm)")
        ax.set_ylabel("twist from the free state (rad)")
        ax.grid(alpha=0.3)
        if c is None:
            ax.text(0.5, 0.5, f"solver did not complete: {run.message}", ha="center", transform=ax.transAxes)
            continue
        for i, seg in enumerate(c.spring.segments):
            col = f"C{i}"
            ax.plot(c.stretch_mm, c.twist_rad[:, i], "o", ms=4, color=col, label=f"{i + 1} {seg.spec} solver")
            ax.plot(c.stretch_mm, c.lattice_twist_rad[:, i], "--", color=col, label="lattice at solver extension")
            ax.plot(c.stretch_mm, c.series_twist_rad[:, i], "-", color=col, label="series model")
        ax.plot(c.stretch_mm, c.twist_rad.sum(axis=1), "s", ms=4, color="k", label="total, solver")
        ax.plot(c.stretch_mm, np.nansum(c.series_twist_rad, axis=1), "-", color="k", label="total, series model")
        ax.legend(fontsize=6)
    fig.tight_layout()
    save_figure(fig, path)
    return path
