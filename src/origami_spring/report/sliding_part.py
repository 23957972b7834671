"""Part of the report: the sliding-ribbon model (tie ``ends``) against the tied one, Eq. (8) and the twist.

The paths are long (minutes per design at n = 8), so the report does not solve them: it reads the rows
the study stored (``benchmarks/study_sliding.py --out``, package data
:data:`origami_spring.solver.sliding.SLIDING_STUDY_FILE`) with the command that produced them.
"""

from __future__ import annotations

from origami_spring.report.table import Cell, ReportTable, finite
from origami_spring.solver.sliding import SlidingRow

__all__ = ["sliding_table"]


def sliding_table(command: str, rows: tuple[SlidingRow, ...]) -> ReportTable:
    """The stored sliding study as a report table: one row per design, cell count and tie (r0 = 10 mm)."""
    body: list[tuple[Cell, ...]] = [
        (
            r.design,
            r.cells,
            r.tie,
            r.contact_law,
            r.outcome,
            finite(r.z_end),
            finite(r.stretch_end_mm),
            finite(r.force_end_N),
            finite(r.force_eq8_N),
            finite(r.force_rms_rel),
            finite(r.stretch_at_limit_mm),
            finite(r.twist_rms_paper),
            finite(r.twist_rms_geometric),
            r.max_interpenetrations,
        )
        for r in rows
    ]
    return ReportTable(
        id="solver_sliding",
        title="Sliding ribbons (tie ends, barrier contact) vs tied vertices: force against Eq. 8 and twist, z~0 -> 0.8",
        columns=(
            "type",
            "computed cells n",
            "computed tie",
            "computed contact law",
            "computed outcome",
            "computed z~ reached (paper λ)",
            "computed stretch reached (mm)",
            "computed solver force there (N)",
            "paper Eq. 8 force there (N, Table S2)",
            "computed RMS (F − F_Eq8) / max F_Eq8",
            "computed stretch where F first exceeds 10 N (mm)",
            "computed RMS twist − paper Eq. 4 (rad/cell)",
            "computed RMS twist − geometric (rad/cell)",
            "computed most ribbon-crossing triangle pairs on the path",
        ),
        rows=tuple(body),
        notes="Stored rows of the sliding study (the paths take minutes at n = 8 and are not re-solved here; "
        "an n = 8 row missing did not finish in the session that stored the study): "
        f"`{command}`. Tie ends: ribbons joined only at the glued end polygons, started a sheet thickness apart "
        "where they cross, held by a log-barrier contact (node-triangle and edge-edge), frictionless. "
        "Twist compared at the same physical stretch with each description.",
    )
