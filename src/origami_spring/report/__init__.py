"""The reproduction report: ``reproduce(out)`` writes every table and figure of the paper that the
models produce, paper and computed values side by side, into a self-contained ``index.html`` plus
CSV/JSON (module :mod:`.job`; tables in :mod:`.geometry_tables`, :mod:`.mechanics_tables`,
:mod:`.robot_tables`, :mod:`.errata`; figures in :mod:`.figures`; the page in :mod:`.page`).
"""

from __future__ import annotations

from origami_spring.report.job import STEPS, ReproduceResult, reproduce
from origami_spring.report.table import ReportTable

__all__ = ["STEPS", "ReportTable", "ReproduceResult", "reproduce"]
