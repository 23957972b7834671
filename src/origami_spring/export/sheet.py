"""The printable crease pattern: every line, label and mark of a design's ribbons, at true scale.

A :class:`PatternSheet` is the one drawing that the SVG, DXF and PDF writers render; it is built
from :func:`~origami_spring.geometry.pattern.flat_pattern` only (vertex positions in mm, edge ids shared
with :func:`~origami_spring.geometry.topology.topology`), so nothing here re-derives geometry. Coordinates
are sheet millimetres with +y up, the printed (front) side of every ribbon facing the reader;
mountain and valley are as seen from that side.

Line classes and the colour convention of crease patterns: cut/boundary ``#000000``, mountain
``#ff0000``, valley ``#0000ff``; secondary (RIOS) creases keep the mountain/valley colour and are
dashed; the glue-tab fold is a mountain fold drawn dash-dotted.

Glue tab (optional): ribbon i >= 1 gets a trapezoidal flap on the free end edge of its base
polygon (polygon 0, edge w_0 w_1, the left end of the ribbon). The flap is folded behind the
printed side (a mountain fold, -180 deg) and glued to the base polygon of ribbon i-1, which lies
directly below it in the folded stack (layers t = i-1 and t = i): k-1 tabs join the k base
polygons. The flap has 45-degree shoulders, so its depth must be below a/2.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from origami_spring.errors import invalid
from origami_spring.geometry.pattern import FlatPattern
from origami_spring.geometry.topology import FREE, PRIMARY, SECONDARY

__all__ = [
    "CUT",
    "GLUE_FOLD",
    "LINE_CLASSES",
    "LINE_COLORS",
    "LINE_DASHES_MM",
    "MOUNTAIN",
    "SECONDARY_MOUNTAIN",
    "SECONDARY_VALLEY",
    "VALLEY",
    "GlueTabs",
    "Label",
    "PatternSheet",
    "glue_tabs",
    "pattern_sheet",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: Line class codes of :attr:`PatternSheet.crease_class` (CUT is used for the outlines).
CUT, MOUNTAIN, VALLEY, SECONDARY_MOUNTAIN, SECONDARY_VALLEY, GLUE_FOLD = range(6)
#: Class code -> name (SVG ``class`` attribute, legend text).
LINE_CLASSES: tuple[str, ...] = ("cut", "mountain", "valley", "secondary-mountain", "secondary-valley", "glue-fold")
#: Class code -> stroke colour (crease-pattern convention).
LINE_COLORS: tuple[str, ...] = ("#000000", "#ff0000", "#0000ff", "#ff0000", "#0000ff", "#ff0000")
#: Class code -> dash pattern (on, off, ...) in mm; empty = solid.
LINE_DASHES_MM: tuple[tuple[float, ...], ...] = ((), (), (), (3.0, 1.5), (3.0, 1.5), (2.0, 1.0, 0.5, 1.0))

#: Text height of ribbon labels, mm.
LABEL_HEIGHT_MM = 3.0
#: Gap between ribbons on the sheet, mm (leaves room for a label line).
RIBBON_GAP_MM = 9.0
#: Length of the scale bar, mm.
SCALE_BAR_MM = 10.0


@dataclass(frozen=True)
class GlueTabs:
    """Glue tabs on the base polygons (see the module docstring).

    Attributes
    ----------
    ribbon : (T,) int, ribbon carrying each tab (1 ... k-1).
    edge : (T,) int, topology edge id of the fold line (edge w_0 w_1 of the ribbon's polygon 0).
    flat_vertices : (T, 2) int, flat vertex ids P, Q of the fold line, in the outline's
        counter-clockwise order.
    corners_mm : (T, 4, 2) float, mm: P, T1, T2, Q; the tab face P T1 T2 Q is counter-clockwise.
    offsets_mm : (T, 2, 2) float, mm: (distance along P->Q, distance out of the polygon) of T1, T2.
    depth_mm : float, tab depth.
    """

    ribbon: IntArray
    edge: IntArray
    flat_vertices: IntArray
    corners_mm: FloatArray
    offsets_mm: FloatArray
    depth_mm: float


@dataclass(frozen=True)
class Label:
    """A line of text on the sheet: position (mm, lower-left of the text), height (mm)."""

    x_mm: float
    y_mm: float
    text: str
    height_mm: float = LABEL_HEIGHT_MM


@dataclass(frozen=True)
class PatternSheet:
    """Everything a writer draws, in sheet mm (+y up).

    Attributes
    ----------
    pattern : FlatPattern, the source of every coordinate.
    ribbons : (R,) int, the ribbons drawn.
    outlines_mm : tuple of R (L_i, 2) float arrays, mm: each ribbon's closed cut loop,
        counter-clockwise, the glue tab included.
    crease_segments_mm : (S, 2, 2) float, mm: fold lines (primary, secondary, glue-tab folds).
    crease_class : (S,) int, MOUNTAIN, VALLEY, SECONDARY_MOUNTAIN, SECONDARY_VALLEY or GLUE_FOLD.
    crease_edge : (S,) int, topology edge id of each fold line.
    tabs : GlueTabs or None.
    labels : tuple of Label (one per ribbon, ``BASE`` marks, the scale-bar and legend texts).
    scale_bar_mm : (2, 2) float, mm: the ends of the 10 mm scale bar.
    legend : tuple of (class code, (2, 2) sample segment in mm).
    bounds_mm : (4,) float, xmin, ymin, xmax, ymax of everything drawn.
    """

    pattern: FlatPattern
    ribbons: IntArray
    outlines_mm: tuple[FloatArray, ...]
    crease_segments_mm: FloatArray
    crease_class: IntArray
    crease_edge: IntArray
    tabs: GlueTabs | None
    labels: tuple[Label, ...]
    scale_bar_mm: FloatArray
    legend: tuple[tuple[int, FloatArray], ...]
    bounds_mm: FloatArray

    @property
    def width_mm(self) -> float:
        return float(self.bounds_mm[2] - self.bounds_mm[0])

    @property
    def height_mm(self) -> float:
        return float(self.bounds_mm[3] - self.bounds_mm[1])

    def title(self) -> str:
        d = self.pattern.design
        return f"{d.name}  r0 = {d.r0_mm:.4g} mm  a = {d.side_mm:.4g} mm  n = {d.cells}"


def check_ribbons(pattern: FlatPattern, ribbon: int | None) -> IntArray:
    """(R,) int: all ribbons for ``None``, else the one asked for (validated)."""
    k = pattern.design.ribbons
    if ribbon is None:
        return np.arange(k, dtype=np.int64)
    if isinstance(ribbon, bool) or not isinstance(ribbon, (int, np.integer)) or not 0 <= ribbon < k:
        raise invalid("ribbon", ribbon, f"an integer in [0, {k - 1}] ({pattern.design.name} has {k} ribbons)")
    return np.array([int(ribbon)], dtype=np.int64)


def glue_tabs(pattern: FlatPattern, depth_mm: float, ribbons: IntArray | None = None) -> GlueTabs:
    """The k-1 glue tabs of ``pattern`` (ribbons 1 ... k-1; only those in ``ribbons`` when given), ``depth_mm``
    deep (0 < depth < a/2)."""
    a = pattern.design.side_mm
    number = not isinstance(depth_mm, bool) and isinstance(depth_mm, (int, float)) and math.isfinite(depth_mm)
    if not (number and 0.0 < depth_mm < a / 2):
        raise invalid("glue_tab_mm", depth_mm, f"a number of mm in (0, {a / 2:.4g}) (half the side a)")
    top = pattern.topology
    carriers = np.arange(1, pattern.design.k, dtype=np.int64)
    ribbons = carriers if ribbons is None else carriers[np.isin(carriers, ribbons)]
    edges = top.faces_edges[ribbons, 0]  # facet t = i is polygon 0 of ribbon i; its edge 0 is free
    flat_pairs = np.empty((ribbons.size, 2), dtype=np.int64)
    corners = np.empty((ribbons.size, 4, 2))
    offsets = np.array([[depth_mm, depth_mm], [a - depth_mm, depth_mm]])
    for n, (i, e) in enumerate(zip(ribbons, edges, strict=True)):
        loop = pattern.outline(int(i))
        u, v = (int(x) for x in pattern.edges_vertices[e])
        nxt = np.roll(loop, -1)
        hit = np.flatnonzero(((loop == u) & (nxt == v)) | ((loop == v) & (nxt == u)))
        p_id, q_id = int(loop[hit[0]]), int(nxt[hit[0]])
        p, q = pattern.vertices_coords[p_id], pattern.vertices_coords[q_id]
        d = (q - p) / np.linalg.norm(q - p)
        out = np.array([d[1], -d[0]])  # right of P->Q: outside a counter-clockwise loop
        flat_pairs[n] = (p_id, q_id)
        corners[n, 0], corners[n, 3] = p, q
        corners[n, 1:3] = p + offsets[:, :1] * d + offsets[:, 1:] * out  # T1, T2
    return GlueTabs(
        ribbon=ribbons,
        edge=edges.astype(np.int64),
        flat_vertices=flat_pairs,
        corners_mm=corners,
        offsets_mm=np.broadcast_to(offsets, (ribbons.size, 2, 2)).copy(),
        depth_mm=float(depth_mm),
    )


def _outline_with_tab(pattern: FlatPattern, ribbon: int, tabs: GlueTabs | None) -> FloatArray:
    loop = pattern.outline(ribbon)
    pts = pattern.vertices_coords[loop]
    if tabs is None or ribbon not in tabs.ribbon:
        return pts
    n = int(np.flatnonzero(tabs.ribbon == ribbon)[0])
    p_id = int(tabs.flat_vertices[n, 0])
    at = int(np.flatnonzero(loop == p_id)[0])
    return np.concatenate([pts[: at + 1], tabs.corners_mm[n, 1:3], pts[at + 1 :]])


def pattern_sheet(
    pattern: FlatPattern,
    *,
    ribbon: int | None = None,
    glue_tab_mm: float | None = None,
    caption: tuple[str, ...] = (),
) -> PatternSheet:
    """Build the drawing of ``pattern`` (all ribbons, or only ``ribbon``, 0-based), with glue tabs
    ``glue_tab_mm`` deep (mm, 0 < depth < a/2) unless None.

    ``pattern`` is usually ``flat_pattern(design, gap_mm=RIBBON_GAP_MM)``, so labels fit between ribbons;
    ``caption`` lines are printed under the legend (e.g. which segments a part holds and how parts are joined).
    """
    ribbons = check_ribbons(pattern, ribbon)
    design, top = pattern.design, pattern.topology
    tabs = None if glue_tab_mm is None else glue_tabs(pattern, glue_tab_mm)

    selected = np.isin(top.edges_ribbon, ribbons)
    kinds, assign = top.edges_kind, top.edges_assignment
    crease_ids = np.flatnonzero(selected & (kinds != FREE))
    cls = np.where(
        kinds[crease_ids] == PRIMARY,
        np.where(assign[crease_ids] == "M", MOUNTAIN, VALLEY),
        np.where(assign[crease_ids] == "M", SECONDARY_MOUNTAIN, SECONDARY_VALLEY),
    )
    assert np.all((kinds[crease_ids] == PRIMARY) | (kinds[crease_ids] == SECONDARY))
    segs = pattern.vertices_coords[pattern.edges_vertices[crease_ids]]
    if tabs is not None:
        tab_edges = tabs.edge[np.isin(tabs.ribbon, ribbons)]
        crease_ids = np.r_[crease_ids, tab_edges]
        cls = np.r_[cls, np.full(tab_edges.size, GLUE_FOLD)]
        segs = np.concatenate([segs, pattern.vertices_coords[pattern.edges_vertices[tab_edges]]])
    outlines = tuple(_outline_with_tab(pattern, int(i), tabs) for i in ribbons)

    labels: list[Label] = []
    h = design.apothem_mm
    for i, outline in zip(ribbons, outlines, strict=True):
        x0, y0, _, y1 = pattern.ribbon_bounds_mm[i]
        text = (
            f"{design.name}  r0 = {design.r0_mm:.4g} mm  n = {design.cells}  "
            f"ribbon {i} of {design.ribbons} (0-based)  base = left end  print side up"
        )
        labels.append(Label(float(min(x0, outline[:, 0].min())), float(y1 + 1.5), text))
        labels.append(Label(float(x0 + 0.25 * h), float(y1 - 0.45 * (y1 - y0)), "BASE", 2.0))

    content = np.concatenate([*outlines, segs.reshape(-1, 2)])
    xmin, ymin = content.min(axis=0)
    xmax = float(content[:, 0].max())
    # scale bar and legend in a band below the ribbons
    y_bar = float(ymin) - 6.0
    bar = np.array([[xmin, y_bar], [xmin + SCALE_BAR_MM, y_bar]])
    labels.append(Label(float(xmin), y_bar + 1.2, f"{SCALE_BAR_MM:g} mm", 2.5))
    legend: list[tuple[int, FloatArray]] = []
    codes = [CUT, MOUNTAIN, VALLEY]
    if design.rigidized:
        codes += [SECONDARY_MOUNTAIN, SECONDARY_VALLEY]
    if tabs is not None:
        codes.append(GLUE_FOLD)
    x = float(xmin) + SCALE_BAR_MM + 8.0
    for code in codes:
        name = "glue-tab fold (mountain)" if code == GLUE_FOLD else LINE_CLASSES[code].replace("-", " ")
        legend.append((code, np.array([[x, y_bar], [x + 8.0, y_bar]])))
        labels.append(Label(x + 9.5, y_bar - 0.9, name, 2.5))
        x += 9.5 + 1.45 * len(name) + 4.0
    labels.append(Label(float(xmin), y_bar - 6.0, "mountain/valley as seen from the printed side", 2.5))
    for n, line in enumerate(caption):
        labels.append(Label(float(xmin), y_bar - 10.0 - 4.0 * n, line, 2.5))

    text_right = max(lab.x_mm + 0.62 * lab.height_mm * len(lab.text) for lab in labels)
    bounds = np.array(
        [
            float(xmin) - 2.0,
            y_bar - 8.0 - 4.0 * len(caption),
            max(xmax, x, text_right) + 2.0,
            max(float(content[:, 1].max()), max(lab.y_mm + lab.height_mm for lab in labels)) + 2.0,
        ]
    )
    return PatternSheet(
        pattern=pattern,
        ribbons=ribbons,
        outlines_mm=outlines,
        crease_segments_mm=segs,
        crease_class=cls.astype(np.int64),
        crease_edge=crease_ids.astype(np.int64),
        tabs=tabs,
        labels=tuple(labels),
        scale_bar_mm=bar,
        legend=tuple(legend),
        bounds_mm=bounds,
    )
