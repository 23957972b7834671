"""PDF crease pattern on A4 or Letter at true scale (1 mm of pattern = 1 mm of paper).

Each page is a matplotlib figure of exactly the paper size; the pattern is drawn in axes whose
data limits span as many mm as the axes are wide and tall, so the scale is exact. A pattern
larger than the printable area is cut into windows (:class:`TileLayout`): a pattern that fits the
page height but is too long is cut into strips across the ribbons, stacked several to a page;
otherwise into page-sized tiles. Neighbouring windows overlap by :data:`TILE_OVERLAP_MM` and
numbered alignment marks (cross and circle) are drawn in the overlaps, so a mark printed on two
windows is laid over itself when they are taped together. The orientation needing fewer pages
wins. Every page carries its number, a 10 mm check bar and "print at 100 %".
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from origami_spring.errors import invalid
from origami_spring.export.sheet import CUT, LINE_COLORS, LINE_DASHES_MM, SCALE_BAR_MM, PatternSheet
from origami_spring.io import atomic_path
from origami_spring.viz.backend import pyplot

if TYPE_CHECKING:  # matplotlib loads when a PDF is written
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = [
    "MARGIN_MM",
    "MAX_PDF_PAGES",
    "PAPER_SIZES_MM",
    "STRIP_GAP_MM",
    "TILE_OVERLAP_MM",
    "Tile",
    "TileLayout",
    "tile_layout",
    "write_sheet_pdf",
]

#: Paper name -> (width, height) in mm, portrait.
PAPER_SIZES_MM: dict[str, tuple[float, float]] = {"a4": (210.0, 297.0), "letter": (215.9, 279.4)}
#: Blank margin on every side, mm (most printers cannot print closer to the edge).
MARGIN_MM = 10.0
#: Band at the bottom of the printable area for the page caption and the check bar, mm.
CAPTION_MM = 9.0
#: Most pages of one PDF: a page costs about 1.5 s (IOS-4 with n = 200 cells fills 8 A4 pages in ~12 s,
#: benchmarks/bench_limits.py); larger sheets belong in SVG or DXF (seconds for 10 000 cells).
MAX_PDF_PAGES = 8

#: Overlap between neighbouring tiles, mm.
TILE_OVERLAP_MM = 12.0
_MM_PER_INCH = 25.4
_PT_PER_MM = 72.0 / _MM_PER_INCH
_LINE_PT = 0.6


@dataclass(frozen=True)
class Tile:
    """One window of the sheet placed on one page.

    Attributes
    ----------
    row, column : position in the tiling (row 0 at the top of the pattern).
    origin_mm : (x, y) sheet coordinates of the window's lower-left corner, mm.
    size_mm : (width, height) of the window, mm (the same on paper).
    page : 0-based page number.
    at_mm : (x, y) of the window's lower-left corner on the page, mm.
    """

    row: int
    column: int
    origin_mm: tuple[float, float]
    size_mm: tuple[float, float]
    page: int
    at_mm: tuple[float, float]


@dataclass(frozen=True)
class TileLayout:
    """How a sheet is split over pages: strips stacked on pages, or page-sized tiles (module docstring).

    Attributes
    ----------
    page_mm : (width, height) of the page in its chosen orientation, mm.
    area_mm : (width, height) of the printable area left for the pattern, mm.
    columns, rows : number of tiles across and down the sheet.
    tiles : every tile, in reading order.
    """

    page_mm: tuple[float, float]
    area_mm: tuple[float, float]
    columns: int
    rows: int
    tiles: tuple[Tile, ...]

    @property
    def pages(self) -> int:
        return max(t.page for t in self.tiles) + 1


#: Gap between strips stacked on one page, mm.
STRIP_GAP_MM = 6.0


def _count(length: float, window: float) -> int:
    if length <= window:
        return 1
    return math.ceil((length - TILE_OVERLAP_MM) / (window - TILE_OVERLAP_MM))


def _layout(sheet: PatternSheet, page: tuple[float, float]) -> TileLayout:
    aw, ah = page[0] - 2 * MARGIN_MM, page[1] - 2 * MARGIN_MM - CAPTION_MM
    x0, y0, _, y1 = (float(v) for v in sheet.bounds_mm)
    cols, rows = _count(sheet.width_mm, aw), _count(sheet.height_mm, ah)
    ox = [x0 + c * (aw - TILE_OVERLAP_MM) for c in range(cols)]
    top = MARGIN_MM + CAPTION_MM + ah
    tiles: list[Tile] = []
    if rows == 1:  # strips of the full sheet height, stacked on pages
        hgt = sheet.height_mm
        per_page = max(1, int((ah + STRIP_GAP_MM) // (hgt + STRIP_GAP_MM)))
        for c in range(cols):
            slot = c % per_page
            at = (MARGIN_MM, top - (slot + 1) * hgt - slot * STRIP_GAP_MM)
            tiles.append(Tile(0, c, (ox[c], y0), (aw, hgt), c // per_page, at))
    else:
        for r in range(rows):
            oy = y1 - ah - r * (ah - TILE_OVERLAP_MM)  # row 0 holds the top of the pattern
            for c in range(cols):
                tiles.append(Tile(r, c, (ox[c], oy), (aw, ah), r * cols + c, (MARGIN_MM, MARGIN_MM + CAPTION_MM)))
    return TileLayout(page_mm=page, area_mm=(aw, ah), columns=cols, rows=rows, tiles=tuple(tiles))


def tile_layout(sheet: PatternSheet, paper: str = "a4") -> TileLayout:
    """Choose orientation and tiles for ``sheet`` on ``paper`` (``"a4"`` or ``"letter"``): fewest pages,
    then fewest tiles (fewer joins), landscape on a tie for a wide sheet."""
    key = paper.lower() if isinstance(paper, str) else paper
    if key not in PAPER_SIZES_MM:
        raise invalid("paper", paper, " or ".join(PAPER_SIZES_MM))
    w, h = PAPER_SIZES_MM[key]
    portrait, landscape = _layout(sheet, (w, h)), _layout(sheet, (h, w))
    wide = sheet.width_mm >= sheet.height_mm
    return min((portrait, landscape), key=lambda lay: (lay.pages, len(lay.tiles), (lay is landscape) != wide))


def _alignment_marks(layout: TileLayout, sheet: PatternSheet) -> np.ndarray:
    """(M, 2) float, mm: mark centres in the overlaps between neighbouring tiles.

    Two marks per shared tile edge, at 1/4 and 3/4 of the part of that edge the pattern covers.
    """
    x0, y0, x1, y1 = (float(v) for v in sheet.bounds_mm)
    grid = {(t.row, t.column): t for t in layout.tiles}
    marks = []
    for (r, c), t in grid.items():
        (ox, oy), (tw, th) = t.origin_mm, t.size_mm
        if (r, c + 1) in grid:  # shared vertical edge
            x = grid[(r, c + 1)].origin_mm[0] + TILE_OVERLAP_MM / 2
            lo, hi = max(oy, y0), min(oy + th, y1)
            marks += [(x, lo + 0.25 * (hi - lo)), (x, lo + 0.75 * (hi - lo))]
        if (r + 1, c) in grid:  # shared horizontal edge (row r + 1 is below)
            y = oy + TILE_OVERLAP_MM / 2
            lo, hi = max(ox, x0), min(ox + tw, x1)
            marks += [(lo + 0.25 * (hi - lo), y), (lo + 0.75 * (hi - lo), y)]
    return np.asarray(marks, dtype=float).reshape(-1, 2)


def _lines(ax: Axes, segs: np.ndarray, code: int) -> None:
    """Draw ``segs`` (S, 2, 2) mm in the colour and dashes of line class ``code``."""
    from matplotlib.collections import LineCollection

    dash = LINE_DASHES_MM[code]  # matplotlib dashes scale with the line width
    style = (0.0, tuple(d * _PT_PER_MM / _LINE_PT for d in dash)) if dash else "solid"
    ax.add_collection(LineCollection(list(segs), colors=LINE_COLORS[code], linewidths=_LINE_PT, linestyles=style))


def _in_window(points: np.ndarray, window: tuple[float, float, float, float], pad: float = 1.0) -> np.ndarray:
    """(N,) bool: the bounding box of each of ``points`` (N, M, 2) mm meets ``window`` (x0, y0, x1, y1) mm."""
    lo, hi = points.min(axis=1), points.max(axis=1)
    x0, y0, x1, y1 = window
    return (lo[:, 0] <= x1 + pad) & (hi[:, 0] >= x0 - pad) & (lo[:, 1] <= y1 + pad) & (hi[:, 1] >= y0 - pad)


def _draw_sheet(ax: Axes, sheet: PatternSheet, marks: np.ndarray, window: tuple[float, float, float, float]) -> None:
    """Draw what of ``sheet`` meets ``window`` (x0, y0, x1, y1) mm: each tile only its own lines, so a
    sheet of T tiles costs ~ one sheet, not T sheets."""
    from matplotlib.patches import Circle

    for loop in sheet.outlines_mm:
        if _in_window(loop[None], window)[0]:
            closed = np.vstack([loop, loop[:1]])
            ax.plot(closed[:, 0], closed[:, 1], color=LINE_COLORS[CUT], lw=_LINE_PT, solid_joinstyle="miter")
    x0, y0, x1, y1 = window
    near = _in_window(sheet.crease_segments_mm, window)
    for code in np.unique(sheet.crease_class):
        segs = sheet.crease_segments_mm[(sheet.crease_class == code) & near]
        if len(segs):
            _lines(ax, segs, int(code))
    ax.plot(sheet.scale_bar_mm[:, 0], sheet.scale_bar_mm[:, 1], color="black", lw=1.2, solid_capstyle="butt")
    for code, seg in sheet.legend:
        _lines(ax, seg[None], code)
    for lab in sheet.labels:
        if x0 - 200 <= lab.x_mm <= x1 and y0 - 10 <= lab.y_mm <= y1 + 10:
            ax.text(lab.x_mm, lab.y_mm, lab.text, fontsize=lab.height_mm * _PT_PER_MM, ha="left", va="baseline")
    for n, (x, y) in enumerate(marks):
        ax.plot([x - 3, x + 3], [y, y], color="0.35", lw=0.4)
        ax.plot([x, x], [y - 3, y + 3], color="0.35", lw=0.4)
        ax.add_patch(Circle((x, y), 1.5, fill=False, color="0.35", lw=0.4))
        ax.text(x + 2.0, y + 2.0, str(n + 1), fontsize=5, color="0.35")


def _page(sheet: PatternSheet, layout: TileLayout, page: int, marks: np.ndarray) -> Figure:
    from matplotlib.patches import Rectangle

    pw, ph = layout.page_mm
    fig = pyplot().figure(figsize=(pw / _MM_PER_INCH, ph / _MM_PER_INCH))
    tiles = [t for t in layout.tiles if t.page == page]
    cap = fig.add_axes((0.0, 0.0, 1.0, 1.0))  # page furniture in page mm
    cap.set_xlim(0, pw)
    cap.set_ylim(0, ph)
    cap.set_axis_off()
    cap.patch.set_alpha(0.0)
    several = len(layout.tiles) > 1
    strips = layout.rows == 1 and several
    for t in tiles:
        (ox, oy), (tw, th), (ax0, ay0) = t.origin_mm, t.size_mm, t.at_mm
        # the window: exactly tw x th mm of paper showing exactly tw x th mm of sheet
        ax = fig.add_axes((ax0 / pw, ay0 / ph, tw / pw, th / ph))
        ax.set_xlim(ox, ox + tw)
        ax.set_ylim(oy, oy + th)
        ax.set_axis_off()
        _draw_sheet(ax, sheet, marks, (ox, oy, ox + tw, oy + th))
        if several:
            cap.add_patch(Rectangle((ax0, ay0), tw, th, fill=False, color="0.7", lw=0.3))
            name = f"strip {t.column + 1}" if strips else f"tile row {t.row + 1}, column {t.column + 1}"
            cap.text(ax0 + tw, ay0 + th + 0.8, name, fontsize=5.5, color="0.4", ha="right")
    y = MARGIN_MM + 2.0
    cap.plot([MARGIN_MM, MARGIN_MM + SCALE_BAR_MM], [y, y], color="black", lw=1.2, solid_capstyle="butt")
    lines = [f"{sheet.title()}  |  page {page + 1} of {layout.pages}"]
    tape = f"{TILE_OVERLAP_MM:g} mm: cut along the grey frames, lay the numbered marks on each other and tape"
    if strips:
        lines.append(f"{layout.columns} strips, left to right, each overlapping the next by {tape}")
    elif several:
        lines.append(f"tiles overlap by {tape}")
    lines.append(f"print at 100 % (no fit-to-page): the bar on the left must measure {SCALE_BAR_MM:g} mm")
    for n, text in enumerate(lines):
        cap.text(MARGIN_MM + SCALE_BAR_MM + 3.0, y + 4.2 - 3.0 * n, text, fontsize=6.0)
    return fig


def write_sheet_pdf(
    sheet: PatternSheet,
    path: str | Path,
    paper: str = "a4",
    *,
    progress: Callable[[int, int], None] | None = None,
) -> Path:
    """Write ``sheet`` to a PDF at true scale on ``paper``, tiled when needed (atomic).

    At most :data:`MAX_PDF_PAGES` pages (each costs ~1.5 s); ``progress(done, total)`` is called
    after each page.
    """
    import matplotlib
    from matplotlib.backends.backend_pdf import PdfPages

    layout = tile_layout(sheet, paper)
    if layout.pages > MAX_PDF_PAGES:
        raise invalid(
            "cells",
            f"a pattern of {layout.pages} {paper} pages",
            f"at most {MAX_PDF_PAGES} pages in a PDF (fewer cells, or SVG/DXF for a large sheet)",
        )
    plt = pyplot()
    marks = _alignment_marks(layout, sheet)
    with (
        matplotlib.rc_context({"path.simplify": False, "pdf.fonttype": 42}),
        atomic_path(path) as tmp,
        PdfPages(tmp, metadata={"Title": sheet.title() + " crease pattern", "Creator": "origami-spring"}) as pdf,
    ):
        for page in range(layout.pages):
            fig = _page(sheet, layout, page, marks)
            pdf.savefig(fig)
            plt.close(fig)
            if progress is not None:
                progress(page + 1, layout.pages)
    return Path(path)
