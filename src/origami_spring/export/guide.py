"""Folding instructions as files: a PDF (A4 or Letter, matplotlib ``PdfPages``) or a self-contained HTML.

The steps come from :func:`~origami_spring.export.instructions.folding_guide`; every picture is drawn
from :func:`~origami_spring.geometry.folded.fold` at the free state z~0 (Table S2; 0.3 for types
outside it) so that the layers can be told apart: facets already placed grey, the facets of the
step in their ribbon's colour (a fold's picture shows the top ``WINDOW_CELLS`` cells of the stack), and
for a fold the ribbon's polygon where it was before the fold
(the previous polygon turned half a turn about the crease, as it lies in the flat zig-zag) dashed,
with an arrow to where it goes. The print and pre-fold steps show the ribbons' crease pattern
(mountain red, valley blue, secondary dashed). The release step is a shaded render of the whole
spring. Layout: a cover page (design, chirality, step count, time, materials, a shaded render),
then ``STEPS_PER_PAGE`` steps per page, so a guide of s steps has ``1 + ceil(s / STEPS_PER_PAGE)``
pages. matplotlib loads on first use.
"""

from __future__ import annotations

import base64
import html
import io as _io
import math
import textwrap
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from origami_spring.export.instructions import Guide, Step, folding_guide
from origami_spring.export.mesh import ribbon_colors
from origami_spring.export.pdf import PAPER_SIZES_MM
from origami_spring.geometry.design import Design
from origami_spring.geometry.folded import FoldedSpring, fold
from origami_spring.geometry.pattern import flat_pattern
from origami_spring.geometry.topology import PRIMARY, SECONDARY
from origami_spring.io import atomic_path, atomic_write_text, check_output_path
from origami_spring.viz.backend import pyplot

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = ["GUIDE_FORMATS", "STEPS_PER_PAGE", "guide_pages", "picture_z", "write_guide"]

FloatArray = NDArray[np.float64]

#: Steps drawn on one page (a 2 x 2 grid).
STEPS_PER_PAGE = 4
#: Suffixes written.
GUIDE_FORMATS: tuple[str, ...] = (".pdf", ".html")
#: A step's picture shows the stack's top this many unit cells (2k layers each), older layers cut off.
WINDOW_CELLS = 1
#: z~ of the pictures for types without a Table S2 free state.
_FALLBACK_Z = 0.3
_LIGHT = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])


def picture_z(design: Design) -> float:
    """z~ of the pictures: the free state z~0 of Table S2, or 0.3 for other types."""
    from origami_spring.mechanics.params import TABLE_S2

    return float(TABLE_S2[design.name].z0) if design.name in TABLE_S2 else _FALLBACK_Z


def guide_pages(guide: Guide) -> int:
    """Pages of the PDF: the cover, then ``STEPS_PER_PAGE`` steps per page."""
    return 1 + math.ceil(len(guide.steps) / STEPS_PER_PAGE)


def _rgb(design: Design) -> FloatArray:
    return np.asarray(ribbon_colors(design.k)[:, :3], dtype=np.float64) / 255.0


def _shaded(color: FloatArray, polys: FloatArray) -> FloatArray:
    """(F, 3) RGB: Lambert shading of each polygon (F, p, 3) by its Newell normal."""
    nrm = np.cross(polys, np.roll(polys, -1, axis=1)).sum(axis=1)
    nrm /= np.linalg.norm(nrm, axis=1, keepdims=True)
    lit = 0.45 + 0.55 * np.abs(nrm @ _LIGHT)
    return np.clip(color * lit[:, None], 0.0, 1.0)


def _frame_axes(ax: Any, points: FloatArray) -> None:
    """Equal-aspect axes around ``points`` (P, 3) mm, centred on the spring's axis."""
    r = float(np.max(np.hypot(points[:, 0], points[:, 1]))) * 1.1
    z0, z1 = float(points[:, 2].min()), float(points[:, 2].max())
    half = max(r, (z1 - z0) / 2)
    mid = (z0 + z1) / 2
    ax.set_xlim(-half, half)
    ax.set_ylim(-half, half)
    ax.set_zlim(mid - half, mid + half)
    ax.set_box_aspect((1, 1, 1), zoom=1.35)
    ax.view_init(elev=28, azim=-60)
    ax.set_axis_off()


def _draw_spring(ax: Any, guide: Guide, folded: FoldedSpring, step: Step) -> None:
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    design = guide.design
    top = folded.topology
    polys = folded.faces_coords(0)
    colors = _rgb(design)
    n_layers = top.n_faces
    ax.computed_zorder = False  # drawn in order: the placed stack, this step, then the fold's outline and arrow
    if step.kind == "release":
        grey, moving = np.zeros(0, dtype=int), np.arange(n_layers)
    elif step.kind == "top":
        moving = np.arange(n_layers - design.k, n_layers)
        grey = np.arange(n_layers - design.k)
    else:  # the stack so far, cut to the top WINDOW_CELLS cells so the fold stays readable
        grey = np.arange(max(0, step.placed_before - 2 * WINDOW_CELLS * design.k), step.placed_before)
        moving = np.asarray(step.facets, dtype=int)
    shown = [polys[grey].reshape(-1, 3), polys[moving].reshape(-1, 3)]
    if grey.size:
        ax.add_collection3d(
            Poly3DCollection(
                polys[grey], facecolors=(0.78, 0.78, 0.78, 0.55), edgecolors=(0.45, 0.45, 0.45, 0.6), linewidths=0.3
            )
        )
    if moving.size:
        fc = _shaded(colors[top.faces_ribbon[moving]], polys[moving])
        ax.add_collection3d(Poly3DCollection(polys[moving], facecolors=fc, edgecolors="k", linewidths=0.5))
    if step.kind == "fold":
        t = step.facets[0]
        prev = polys[t - design.k]
        p, q = folded.vertices_coords[0][top.faces_vertices[t, :2]]  # the crease H_t H_{t+1}: facet t's edge 0
        e = (q - p) / np.linalg.norm(q - p)
        foot = p + np.outer((prev - p) @ e, e)
        ghost = 2 * foot - prev  # half a turn about the crease: the polygon as it lay in the zig-zag
        loop = np.vstack([ghost, ghost[:1]])
        ax.plot(loop[:, 0], loop[:, 1], loop[:, 2], "--", color=colors[step.ribbon], linewidth=1.0)
        a, b = ghost.mean(axis=0), polys[t].mean(axis=0)
        d = b - a
        ax.quiver(a[0], a[1], a[2], d[0], d[1], d[2], color="k", linewidth=1.4, arrow_length_ratio=0.25)
        shown.append(ghost)
    _frame_axes(ax, np.concatenate(shown))


def _draw_pattern(ax: Axes, guide: Guide) -> None:
    pattern = flat_pattern(guide.design)
    top = pattern.topology
    xy = pattern.vertices_coords
    colors = _rgb(guide.design)
    for f, face in enumerate(pattern.faces_vertices):
        poly = xy[face]
        ax.fill(poly[:, 0], poly[:, 1], color=colors[top.faces_ribbon[f]], alpha=0.18, linewidth=0)
    for e, (u, v) in enumerate(pattern.edges_vertices):
        kind = top.edges_kind[e]
        if kind in (PRIMARY, SECONDARY):
            color = "#0000ff" if top.edges_assignment[e] == "V" else "#ff0000"
            style = "--" if kind == SECONDARY else "-"
        else:
            color, style = "k", "-"
        ax.plot(xy[[u, v], 0], xy[[u, v], 1], style, color=color, linewidth=0.8)
    for ribbon in range(guide.design.k):
        x0, y0, _, y1 = pattern.ribbon_bounds_mm[ribbon]
        ax.text(x0, (y0 + y1) / 2, f"{ribbon}  ", ha="right", va="center", fontsize=7)
    ax.text(xy[:, 0].min(), xy[:, 1].min(), "BASE", fontsize=6, va="top")
    ax.set_aspect("equal")
    ax.set_axis_off()


def _minutes(m: float) -> str:
    return f"~{m:.0f} min" if m >= 1.5 else ("~1 min" if m >= 0.75 else "<1 min")


def _step_cell(
    fig: Figure, rect: tuple[float, float, float, float], guide: Guide, folded: FoldedSpring, step: Step
) -> None:
    x, y, w, h = rect
    pic = (x, y + 0.36 * h, w, 0.62 * h)
    if step.kind in ("print", "prefold"):
        _draw_pattern(fig.add_axes(pic), guide)
    else:
        _draw_spring(fig.add_axes(pic, projection="3d"), guide, folded, step)
    head = f"Step {step.number} of {len(guide.steps)}: {step.title}  ({_minutes(step.minutes)})"
    fig.text(x + 0.01, y + 0.34 * h, head, fontsize=8.5, weight="bold", va="top")
    body = "\n".join(textwrap.wrap(step.text, 58))
    fig.text(x + 0.01, y + 0.30 * h, body, fontsize=7, va="top")


def _cover(fig: Figure, guide: Guide, folded: FoldedSpring) -> None:
    d = guide.design
    folds = sum(1 for s in guide.steps if s.kind == "fold")
    lines = [
        f"Folding guide: {d.name}",
        "",
        f"{d.k} ribbons of {2 * d.cells} polygons (2k = {2 * d.k} sides, a = {d.side_mm:.3g} mm, "
        f"r0 = {d.r0_mm:.3g} mm), n = {d.cells} unit cells, {2 * d.k * d.cells} layers.",
        f"{len(guide.steps)} steps ({folds} folds), about {guide.minutes:.0f} minutes.",
        f"Chirality: {guide.chirality} (each layer turns {guide.beta_deg:.1f} deg counter-clockwise seen from above).",
        f"Pattern: {guide.pattern_pages} {guide.paper.upper()} page(s), printed at 100 %.",
        "",
        "You need: paper of 80-120 g/m^2, a craft knife or scissors, a ruler, a blunt point",
        "for scoring, glue (stick or PVA).",
        "",
        "Pictures: grey = already placed, colour = this step, dashed + arrow = the fold.",
    ]
    for i, line in enumerate(lines):
        fig.text(0.08, 0.95 - 0.022 * i, line, fontsize=14 if i == 0 else 9, weight="bold" if i == 0 else "normal")
    release = next(s for s in guide.steps if s.kind == "release")
    _draw_spring(fig.add_axes((0.15, 0.08, 0.7, 0.55), projection="3d"), guide, folded, release)
    fig.text(0.5, 0.06, f"the finished spring at its free state z~ = {folded.z[0]:.3g}", ha="center", fontsize=8)


def _pdf(guide: Guide, path: Path) -> Path:
    from matplotlib.backends.backend_pdf import PdfPages

    plt = pyplot()
    folded = fold(guide.design, picture_z(guide.design))
    size = tuple(mm / 25.4 for mm in PAPER_SIZES_MM[guide.paper])  # inches
    cells = [(0.02, 0.5, 0.48, 0.46), (0.5, 0.5, 0.48, 0.46), (0.02, 0.03, 0.48, 0.46), (0.5, 0.03, 0.48, 0.46)]
    with atomic_path(path) as tmp, PdfPages(tmp) as pdf:
        fig = plt.figure(figsize=size)
        _cover(fig, guide, folded)
        pdf.savefig(fig)
        plt.close(fig)
        for start in range(0, len(guide.steps), STEPS_PER_PAGE):
            fig = plt.figure(figsize=size)
            for cell, step in zip(cells, guide.steps[start : start + STEPS_PER_PAGE], strict=False):
                _step_cell(fig, cell, guide, folded, step)
            footer = f"{guide.design.name} folding guide, page {2 + start // STEPS_PER_PAGE} of {guide_pages(guide)}"
            fig.text(0.5, 0.01, footer, ha="center", fontsize=7)
            pdf.savefig(fig)
            plt.close(fig)
    return path


def _picture_uri(guide: Guide, folded: FoldedSpring, step: Step) -> str:
    """The step's picture as an embedded PNG (a ``data:`` URI), 4 x 3 inches at 90 dpi."""
    fig = pyplot().figure(figsize=(4.0, 3.0))
    if step.kind in ("print", "prefold"):
        _draw_pattern(fig.add_axes((0.02, 0.02, 0.96, 0.96)), guide)
    else:
        _draw_spring(fig.add_axes((0, 0, 1, 1), projection="3d"), guide, folded, step)
    buf = _io.BytesIO()
    fig.savefig(buf, format="png", dpi=90)
    pyplot().close(fig)
    return "data:image/png;base64," + base64.b64encode(buf.getvalue()).decode("ascii")


def _html(guide: Guide, path: Path) -> Path:
    folded = fold(guide.design, picture_z(guide.design))
    d = guide.design
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        f"<title>{html.escape(d.name)} folding guide</title>",
        "<style>body{font-family:sans-serif;max-width:900px;margin:auto;padding:1em}"
        "section{display:flex;gap:1em;align-items:center;border-top:1px solid #ccc;padding:.6em 0}"
        "img{width:360px;flex:none}h2{font-size:1.05em;margin:.2em 0}</style></head><body>",
        f"<h1>Folding guide: {html.escape(d.name)}</h1>",
        f"<p>{d.k} ribbons of {2 * d.cells} polygons (a = {d.side_mm:.3g} mm, r0 = {d.r0_mm:.3g} mm), n = {d.cells}; "
        f"{len(guide.steps)} steps, about {guide.minutes:.0f} minutes. Chirality: {guide.chirality} (each layer "
        f"turns {guide.beta_deg:.1f} deg counter-clockwise seen from above). Pattern: {guide.pattern_pages} "
        f"{guide.paper.upper()} page(s) at 100 %.</p>",
        "<p>Pictures: grey = already placed, colour = this step, dashed outline and arrow = the fold.</p>",
    ]
    for step in guide.steps:
        parts.append(
            f'<section id="step-{step.number}"><img alt="step {step.number}" src="{_picture_uri(guide, folded, step)}">'
            f"<div><h2>Step {step.number} of {len(guide.steps)}: {html.escape(step.title)} "
            f"({_minutes(step.minutes)})</h2><p>{html.escape(step.text)}</p></div></section>"
        )
    parts.append("</body></html>")
    return atomic_write_text(path, "\n".join(parts) + "\n")


def write_guide(design: Design, path: str | Path, paper: str = "a4") -> Path:
    """Write the folding guide of ``design`` to ``path`` (``.pdf`` on ``paper`` "a4"/"letter", or ``.html``)."""
    p = check_output_path(path, GUIDE_FORMATS)
    guide = folding_guide(design, paper)
    return _pdf(guide, p) if p.suffix.lower() == ".pdf" else _html(guide, p)
