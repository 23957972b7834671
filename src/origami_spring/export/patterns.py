"""Crease-pattern files: :func:`write_pattern` picks the writer of ``PATTERN_FORMATS`` by the suffix: ``.svg``,
``.dxf``, ``.pdf`` draw a :class:`~origami_spring.export.sheet.PatternSheet`; ``.fold`` writes FOLD 1.2.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from origami_spring.errors import invalid
from origami_spring.export.dxf import sheet_to_dxf
from origami_spring.export.fold import write_fold
from origami_spring.export.pdf import PAPER_SIZES_MM, write_sheet_pdf
from origami_spring.export.sheet import RIBBON_GAP_MM, PatternSheet, pattern_sheet
from origami_spring.export.svg import sheet_to_svg
from origami_spring.geometry.design import Design, check_design
from origami_spring.geometry.kinematics import check_z
from origami_spring.geometry.pattern import flat_pattern
from origami_spring.io import atomic_write_text, check_output_path

__all__ = [
    "GLUE_TAB_FRACTION",
    "PATTERN_FORMATS",
    "PatternOptions",
    "build_sheet",
    "default_glue_tab_mm",
    "write_pattern",
    "write_sheet",
]

#: Default glue-tab depth as a fraction of the side a (must stay below 1/2).
GLUE_TAB_FRACTION = 0.4


def default_glue_tab_mm(design: Design) -> float:
    """Default glue-tab depth, mm: ``GLUE_TAB_FRACTION * a``."""
    return GLUE_TAB_FRACTION * design.side_mm


@dataclass(frozen=True)
class PatternOptions:
    """The options of :func:`write_pattern` (same names, units and defaults), checked when built."""

    paper: str = "a4"
    glue_tab_mm: float | None = None
    z: float | None = None
    ribbon: int | None = None
    frames: tuple[float, ...] | None = None
    progress: Callable[[int, int], None] | None = field(default=None, compare=False)

    def __post_init__(self) -> None:
        if not isinstance(self.paper, str) or self.paper.lower() not in PAPER_SIZES_MM:
            raise invalid("paper", self.paper, " or ".join(PAPER_SIZES_MM))
        if self.z is not None:
            check_z(self.z, "z")


def build_sheet(design: Design, options: PatternOptions) -> PatternSheet:
    """The drawing of ``design`` (labels between ribbons need :data:`RIBBON_GAP_MM`)."""
    return pattern_sheet(
        flat_pattern(design, gap_mm=RIBBON_GAP_MM), ribbon=options.ribbon, glue_tab_mm=options.glue_tab_mm
    )


def write_sheet(
    sheet: PatternSheet, path: Path, paper: str = "a4", progress: Callable[[int, int], None] | None = None
) -> Path:
    """Write a drawn sheet to ``path`` (``.svg``, ``.dxf`` or ``.pdf``, by its suffix), atomically."""
    if path.suffix.lower() == ".pdf":
        return write_sheet_pdf(sheet, path, paper.lower(), progress=progress)
    return atomic_write_text(path, {".svg": sheet_to_svg, ".dxf": sheet_to_dxf}[path.suffix.lower()](sheet))


def _drawn(design: Design, path: Path, options: PatternOptions) -> Path:
    return write_sheet(build_sheet(design, options), path, options.paper, options.progress)


def _fold(design: Design, path: Path, options: PatternOptions) -> Path:
    return write_fold(
        design, path, z=options.z, frames=options.frames, ribbon=options.ribbon, glue_tab_mm=options.glue_tab_mm
    )


#: Suffix -> writer(design, path, options) -> path.
PATTERN_FORMATS: dict[str, Callable[[Design, Path, PatternOptions], Path]] = {
    ".svg": _drawn,
    ".dxf": _drawn,
    ".pdf": _drawn,
    ".fold": _fold,
}


def write_pattern(
    design: Design,
    path: str | Path,
    *,
    paper: str = "a4",
    glue_tab_mm: float | None = None,
    z: float | None = None,
    ribbon: int | None = None,
    frames: tuple[float, ...] | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> Path:
    """Write the crease pattern of ``design`` to ``path``; the suffix picks the format.

    Parameters
    ----------
    design : Design
    path : output file ending in .svg, .dxf, .pdf or .fold
    paper : "a4" or "letter" (PDF page size; the pattern is tiled when larger)
    glue_tab_mm : glue-tab depth, mm (0 < depth < a/2), or None
    z : z~ in [0, 1) of the FOLD top-level fold angles; None = the free state z~0 (Table S2)
    ribbon : export one ribbon (0-based) instead of all
    frames : z~ of each FOLD ``foldedForm`` frame (the stretch), or None for one at ``z``
    progress : ``progress(done, total)`` after each PDF page (a PDF has at most ``MAX_PDF_PAGES``)
    """
    design = check_design(design)
    p = check_output_path(path, tuple(PATTERN_FORMATS))
    options = PatternOptions(paper=paper, glue_tab_mm=glue_tab_mm, z=z, ribbon=ribbon, frames=frames, progress=progress)
    return PATTERN_FORMATS[p.suffix.lower()](design, p, options)
