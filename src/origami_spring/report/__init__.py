"""The reproduction report, ``reproduce(out)`` (:mod:`.job`); tables in :mod:`.geometry_tables`,
:mod:`.mechanics_tables`, :mod:`.robot_tables`, :mod:`.errata`; figures in :mod:`.figures`; the page in
:mod:`.page`; the solver runs' worker processes in :mod:`.pool`.

The names below load on first use, so that a worker process importing :mod:`.solver_part` does not
load the whole report (matplotlib, the robots, the figures).
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from origami_spring.report.job import STEPS, ReproduceResult, reproduce
    from origami_spring.report.table import ReportTable

__all__ = ["STEPS", "ReportTable", "ReproduceResult", "reproduce"]

_HOME = {"STEPS": "job", "ReproduceResult": "job", "reproduce": "job", "ReportTable": "table"}


def __getattr__(name: str) -> Any:
    if name in _HOME:
        return getattr(importlib.import_module(f"origami_spring.report.{_HOME[name]}"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
