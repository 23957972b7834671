"""PDF crease pattern on A4 or Letter at true scale (1 mm of pattern = 1 mm of paper).

Each page is a matplotlib figure of exactly the paper size; the pattern is drawn in an axes whose
data limits span as many mm as the axes is wide and tall, so the scale is exact. A pattern larger
than the printable area is tiled over pages (the orientation that needs fewer pages wins); tiles
overlap by :data:`TILE_OVERLAP_MM` and numbered alignment marks (cross and circle) are drawn in the
overlaps, so a mark printed on two pages is laid over itself when the pages are taped together.
Every page carries its position (row, column), a 10 mm check bar and "print at 100 %".
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.backends.backend_pdf import PdfPages
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure

from ..errors import invalid
from ..io import atomic_path
from .sheet import CUT, LINE_COLORS, LINE_DASHES_MM, SCALE_BAR_MM, PatternSheet

__all__ = ["MARGIN_MM", "PAPER_SIZES_MM", "TILE_OVERLAP_MM", "TileLayout", "tile_layout", "write_sheet_pdf"]

#: Paper name -> (width, height) in mm, portrait.
PAPER_SIZES_MM: dict[str, tuple[float, float]] = {"a4": (210.0, 297.0), "letter": (215.9, 279.4)}
#: Blank margin on every side, mm (most printers cannot print closer to the edge).
MARGIN_MM = 10.0
#: Band at the bottom of the printable area for the page caption and the check bar, mm.
CAPTION_MM = 9.0
#: Overlap between neighbouring tiles, mm.
TILE_OVERLAP_MM = 12.0
_MM_PER_INCH = 25.4
_PT_PER_MM = 72.0 / _MM_PER_INCH
_LINE_PT = 0.6


@dataclass(frozen=True)
class TileLayout:
    """How a sheet is split over pages.

    Attributes
    ----------
    page_mm : (width, height) of the page in its chosen orientation, mm.
    area_mm : (width, height) of the pattern window on each page, mm.
    columns, rows : number of tiles across and down.
    origins_mm : (rows, columns, 2) float, mm: sheet coordinates of each tile's lower-left corner.
    """

    page_mm: tuple[float, float]
    area_mm: tuple[float, float]
    columns: int
    rows: int
    origins_mm: np.ndarray

    @property
    def pages(self) -> int:
        return self.columns * self.rows


def _count(length: float, window: float) -> int:
    if length <= window:
        return 1
    return math.ceil((length - TILE_OVERLAP_MM) / (window - TILE_OVERLAP_MM))


def tile_layout(sheet: PatternSheet, paper: str = "a4") -> TileLayout:
    """Choose orientation and tiles for ``sheet`` on ``paper`` (``"a4"`` or ``"letter"``)."""
    key = paper.lower() if isinstance(paper, str) else paper
    if key not in PAPER_SIZES_MM:
        raise invalid("paper", paper, " or ".join(PAPER_SIZES_MM))
    w, h = PAPER_SIZES_MM[key]
    best: TileLayout | None = None
    for page in ((w, h), (h, w)):
        aw, ah = page[0] - 2 * MARGIN_MM, page[1] - 2 * MARGIN_MM - CAPTION_MM
        cols, rows = _count(sheet.width_mm, aw), _count(sheet.height_mm, ah)
        x0, _, _, y1 = sheet.bounds_mm
        ox = x0 + np.arange(cols) * (aw - TILE_OVERLAP_MM)
        # rows run top to bottom, so page 1 holds the top-left of the pattern
        oy = y1 - ah - np.arange(rows) * (ah - TILE_OVERLAP_MM)
        origins = np.stack(np.broadcast_arrays(ox[None, :], oy[:, None]), axis=-1)
        cand = TileLayout(page_mm=page, area_mm=(aw, ah), columns=cols, rows=rows, origins_mm=origins)
        wider = sheet.width_mm >= sheet.height_mm
        if best is None or cand.pages < best.pages or (cand.pages == best.pages and wider):
            best = cand
    assert best is not None
    return best


def _alignment_marks(layout: TileLayout, sheet: PatternSheet) -> np.ndarray:
    """(M, 2) float, mm: mark centres in the overlaps between neighbouring tiles.

    Two marks per shared tile edge, at 1/4 and 3/4 of the part of that edge the pattern covers.
    """
    aw, ah = layout.area_mm
    x0, y0, x1, y1 = (float(v) for v in sheet.bounds_mm)
    marks = []
    for c in range(1, layout.columns):
        x = layout.origins_mm[0, c, 0] + TILE_OVERLAP_MM / 2
        for r in range(layout.rows):
            lo, hi = max(layout.origins_mm[r, 0, 1], y0), min(layout.origins_mm[r, 0, 1] + ah, y1)
            marks += [(x, lo + 0.25 * (hi - lo)), (x, lo + 0.75 * (hi - lo))]
    for r in range(1, layout.rows):
        y = layout.origins_mm[r - 1, 0, 1] + TILE_OVERLAP_MM / 2
        for c in range(layout.columns):
            lo, hi = max(layout.origins_mm[0, c, 0], x0), min(layout.origins_mm[0, c, 0] + aw, x1)
            marks += [(lo + 0.25 * (hi - lo), y), (lo + 0.75 * (hi - lo), y)]
    return np.asarray(marks, dtype=float).reshape(-1, 2)


def _dashes(code: int) -> tuple[float, tuple[float, ...]] | str:
    dash = LINE_DASHES_MM[code]
    if not dash:
        return "solid"
    return (0.0, tuple(d * _PT_PER_MM / _LINE_PT for d in dash))  # matplotlib dashes scale with line width


def _draw_sheet(ax: plt.Axes, sheet: PatternSheet, marks: np.ndarray) -> None:
    for loop in sheet.outlines_mm:
        closed = np.vstack([loop, loop[:1]])
        ax.plot(closed[:, 0], closed[:, 1], color=LINE_COLORS[CUT], lw=_LINE_PT, solid_joinstyle="miter")
    for code in np.unique(sheet.crease_class):
        segs = sheet.crease_segments_mm[sheet.crease_class == code]
        ax.add_collection(
            LineCollection(
                list(segs), colors=LINE_COLORS[int(code)], linewidths=_LINE_PT, linestyles=_dashes(int(code))
            )
        )
    ax.plot(sheet.scale_bar_mm[:, 0], sheet.scale_bar_mm[:, 1], color="black", lw=1.2, solid_capstyle="butt")
    for code, seg in sheet.legend:
        ax.add_collection(
            LineCollection([seg], colors=LINE_COLORS[code], linewidths=_LINE_PT, linestyles=_dashes(code))
        )
    for lab in sheet.labels:
        ax.text(lab.x_mm, lab.y_mm, lab.text, fontsize=lab.height_mm * _PT_PER_MM, ha="left", va="baseline")
    for n, (x, y) in enumerate(marks):
        ax.plot([x - 3, x + 3], [y, y], color="0.35", lw=0.4)
        ax.plot([x, x], [y - 3, y + 3], color="0.35", lw=0.4)
        ax.add_patch(plt.Circle((x, y), 1.5, fill=False, color="0.35", lw=0.4))
        ax.text(x + 2.0, y + 2.0, str(n + 1), fontsize=5, color="0.35")


def _page(sheet: PatternSheet, layout: TileLayout, row: int, col: int, marks: np.ndarray) -> Figure:
    pw, ph = layout.page_mm
    aw, ah = layout.area_mm
    fig = plt.figure(figsize=(pw / _MM_PER_INCH, ph / _MM_PER_INCH))
    # the pattern window: exactly aw x ah mm of paper showing exactly aw x ah mm of sheet
    ax = fig.add_axes((MARGIN_MM / pw, (MARGIN_MM + CAPTION_MM) / ph, aw / pw, ah / ph))
    ox, oy = layout.origins_mm[row, col]
    ax.set_xlim(ox, ox + aw)
    ax.set_ylim(oy, oy + ah)
    ax.set_axis_off()
    _draw_sheet(ax, sheet, marks)
    # page furniture in page mm
    cap = fig.add_axes((0.0, 0.0, 1.0, 1.0))
    cap.set_xlim(0, pw)
    cap.set_ylim(0, ph)
    cap.set_axis_off()
    cap.patch.set_alpha(0.0)
    y = MARGIN_MM + 2.0
    cap.plot([MARGIN_MM, MARGIN_MM + SCALE_BAR_MM], [y, y], color="black", lw=1.2, solid_capstyle="butt")
    where = f"page {row * layout.columns + col + 1} of {layout.pages}"
    if layout.pages > 1:
        where += f" (row {row + 1}, column {col + 1}; overlap {TILE_OVERLAP_MM:g} mm, align the numbered marks)"
    cap.text(MARGIN_MM + SCALE_BAR_MM + 3.0, y + 0.6, f"{sheet.title()}  |  {where}", fontsize=6.5)
    cap.text(
        MARGIN_MM + SCALE_BAR_MM + 3.0,
        y - 2.6,
        f"print at 100 % (no fit-to-page): the bar on the left must measure {SCALE_BAR_MM:g} mm",
        fontsize=6.5,
    )
    if layout.pages > 1:
        border = plt.Rectangle((MARGIN_MM, MARGIN_MM + CAPTION_MM), aw, ah, fill=False, color="0.75", lw=0.3)
        cap.add_patch(border)
    return fig


def write_sheet_pdf(sheet: PatternSheet, path: str | Path, paper: str = "a4") -> Path:
    """Write ``sheet`` to a PDF at true scale on ``paper``, tiled when needed (atomic)."""
    layout = tile_layout(sheet, paper)
    marks = _alignment_marks(layout, sheet)
    with (
        matplotlib.rc_context({"path.simplify": False, "pdf.fonttype": 42}),
        atomic_path(path) as tmp,
        PdfPages(tmp, metadata={"Title": sheet.title() + " crease pattern", "Creator": "origami-spring"}) as pdf,
    ):
        for row in range(layout.rows):
            for col in range(layout.columns):
                fig = _page(sheet, layout, row, col, marks)
                pdf.savefig(fig)
                plt.close(fig)
    return Path(path)
