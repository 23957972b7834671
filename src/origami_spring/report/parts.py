"""Sections that modules add to the report: each is a step name and a function that builds its section.

To add a section, write a module with a function ``build(ctx: PartInput) -> PartOutput`` (its tables,
figures written into ``ctx.fig_dir``, its summary lines) and append one :class:`Part` to
:data:`EXTRA_PARTS`. :func:`~origami_spring.report.job.reproduce` runs the parts in this order after its
own sections (before the errata), shows each step name in its progress, writes each table as
``tables/<id>.csv`` and into ``report.json``, and puts each section on the page.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from origami_spring.report.page import Section

__all__ = ["EXTRA_PARTS", "Part", "PartInput", "PartOutput"]


@dataclass(frozen=True)
class PartInput:
    """What a part gets: ``fig_dir`` the folder for its PNG figures; ``solver`` whether the report runs
    the structural solver (``--solver``; a part whose numbers need the solver says "not run" otherwise)."""

    fig_dir: Path
    solver: bool


@dataclass(frozen=True)
class PartOutput:
    """What a part gives: its page section (tables with paper and computed columns, figures) and the lines
    it adds to the findings paragraph."""

    section: Section
    summary: tuple[str, ...] = ()


@dataclass(frozen=True)
class Part:
    """A report section added by a module: ``step`` is its progress name (unique), ``build`` makes it."""

    step: str
    build: Callable[[PartInput], PartOutput]


#: The added sections, in page order (one line per section module).
EXTRA_PARTS: tuple[Part, ...] = ()
