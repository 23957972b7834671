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
    body: list[dict[str, Cell]] = [
        {
            "type": r.design,
            "computed cells n": r.cells,
            "computed tie": r.tie,
            "computed contact law": r.contact_law,
            "computed outcome": r.outcome,
            "computed z~ reached (paper λ)": finite(r.z_end),
            "computed stretch reached (mm)": finite(r.stretch_end_mm),
            "computed solver force there (N)": finite(r.force_end_N),
            "paper Eq. 8 force there (N, Table S2)": finite(r.force_eq8_N),
            "computed RMS (F − F_Eq8) / max F_Eq8": finite(r.force_rms_rel),
            "computed stretch where F first exceeds 10 N (mm)": finite(r.stretch_at_limit_mm),
            "computed RMS twist − paper Eq. 4 (rad/cell)": finite(r.twist_rms_paper),
            "computed RMS twist − geometric (rad/cell)": finite(r.twist_rms_geometric),
            "computed most ribbon-crossing triangle pairs on the path": r.max_interpenetrations,
        }
        for r in rows
    ]
    return ReportTable.from_records(
        "solver_sliding",
        "Sliding ribbons (tie ends, barrier contact) vs tied vertices: force against Eq. 8 and twist, z~0 -> 0.8",
        body,
        "Stored rows of the sliding study (the paths take minutes at n = 8 and are not re-solved here; "
        "an n = 8 row missing did not finish in the session that stored the study): "
        f"`{command}`. Tie ends: ribbons joined only at the glued end polygons, started a sheet thickness apart "
        "where they cross, held by a log-barrier contact (node-triangle and edge-edge), frictionless. "
        "Twist compared at the same physical stretch with each description.",
    )
