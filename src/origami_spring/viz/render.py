"""PNG pictures of the folded spring (matplotlib 3D): several views, a colour per ribbon, creases drawn.

Everything drawn comes from :func:`~origami_spring.geometry.folded.fold` (vertex positions, mm) and its
topology (facets, edge kinds and M/V assignments): facets are filled with the ribbon colours of
:func:`~origami_spring.export.mesh.ribbon_colors`; primary creases are drawn in the crease-pattern
colours (mountain red, valley blue, as seen from each ribbon's printed side), secondary creases
dashed, free edges thin black. Black lines from the axis to the lattice vertices H_0 and H_{2kn}
(polar angles 0 and 2kn beta, which differ by the total twist of the geometric description) show
the twist.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from origami_spring.errors import invalid
from origami_spring.export.mesh import ribbon_colors
from origami_spring.geometry.design import Design, check_design
from origami_spring.geometry.folded import FoldedSpring, check_state_index, fold
from origami_spring.geometry.topology import FREE, PRIMARY, SECONDARY
from origami_spring.io import check_output_path
from origami_spring.viz.backend import pyplot, save_figure

if TYPE_CHECKING:
    from matplotlib.figure import Figure
    from mpl_toolkits.mplot3d import Axes3D

__all__ = [
    "VIEWS",
    "Bounds",
    "add_spring_artists",
    "check_size",
    "check_views",
    "draw_spring",
    "panels_figure",
    "render_png",
    "set_spring_axes",
    "spring_bounds",
]

#: View name -> (elevation, azimuth) in degrees (matplotlib's camera angles).
VIEWS: dict[str, tuple[float, float]] = {
    "iso": (24.0, -58.0),
    "side": (0.0, -90.0),
    "top": (90.0, -90.0),
    "bottom": (-90.0, -90.0),
}

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Bounds:
    """Axis-aligned box (mm) that the axes show: lower (3,) and upper (3,) corners."""

    lower: FloatArray
    upper: FloatArray


def spring_bounds(folded: FoldedSpring) -> Bounds:
    """Box containing the spring at every z~ of ``folded`` (fixed axes for animations)."""
    v = folded.vertices_coords.reshape(-1, 3)
    r = float(np.max(np.hypot(v[:, 0], v[:, 1])))
    return Bounds(lower=np.array([-r, -r, float(v[:, 2].min())]), upper=np.array([r, r, float(v[:, 2].max())]))


def check_views(views: Sequence[str]) -> None:
    """Refuse an empty ``views`` or a name not in :data:`VIEWS` (the project's error naming ``views``)."""
    if not views:
        raise invalid("views", list(views), "one or more of " + ", ".join(VIEWS))
    for v in views:
        if v not in VIEWS:
            raise invalid("views", v, ", ".join(VIEWS))


def draw_spring(
    ax: Axes3D,
    folded: FoldedSpring,
    index: int = 0,
    *,
    view: str = "iso",
    bounds: Bounds | None = None,
    alpha: float = 0.92,
) -> None:
    """Draw the spring at ``folded.z[index]`` on a 3D axes, equal scale on x, y, z (mm)."""
    check_views([view])
    add_spring_artists(ax, folded, index, alpha=alpha)
    set_spring_axes(ax, bounds if bounds is not None else spring_bounds(folded), view)


def add_spring_artists(ax: Axes3D, folded: FoldedSpring, index: int = 0, *, alpha: float = 0.92) -> None:
    """The spring's facets, creases, free edges and twist markers at ``folded.z[index]`` (mm), added to ``ax``."""
    from mpl_toolkits.mplot3d.art3d import Line3DCollection, Poly3DCollection

    top = folded.topology
    xyz = folded.vertices_coords[check_state_index(folded, index)]
    colors = ribbon_colors(folded.design.k).astype(float) / 255.0
    polys = xyz[top.faces_vertices]
    # mplot3d sorts collections as wholes; faces first, then every line on top (all creases shown)
    ax.computed_zorder = False
    ax.add_collection3d(
        Poly3DCollection(list(polys), facecolors=colors[top.faces_ribbon], edgecolors="none", alpha=alpha, zorder=1)
    )
    seg = xyz[top.edges_vertices]
    kind, assign = top.edges_kind, top.edges_assignment
    free = kind == FREE
    ax.add_collection3d(Line3DCollection(list(seg[free]), colors="0.15", linewidths=0.35, zorder=2))
    for k_code, style, width in ((PRIMARY, "solid", 1.1), (SECONDARY, "dashed", 0.8)):
        for a_code, colour in (("M", "#ff0000"), ("V", "#0000ff")):
            sel = (kind == k_code) & (assign == a_code)
            if sel.any():
                ax.add_collection3d(
                    Line3DCollection(list(seg[sel]), colors=colour, linewidths=width, linestyles=style, zorder=3)
                )
    # twist markers: axis to H_0 and to H_{2kn}, whose polar angles differ by the total twist
    v_top = top.n_lattice - 1 - top.k
    z_lo, z_hi = float(xyz[0, 2]), float(xyz[v_top, 2])
    for vid, z0 in ((0, z_lo), (v_top, z_hi)):
        ax.plot([0.0, xyz[vid, 0]], [0.0, xyz[vid, 1]], [z0, z0], color="black", lw=1.6, zorder=4)
    ax.plot([0.0, 0.0], [0.0, 0.0], [z_lo, z_hi], color="0.4", lw=0.6, ls=":", zorder=4)


def set_spring_axes(ax: Axes3D, b: Bounds, view: str) -> None:
    """Limits ``b`` (mm), equal scale on x, y, z, the camera of ``view``, ticks and axis labels of ``ax``."""
    from matplotlib.ticker import MaxNLocator

    ax.set_xlim(b.lower[0], b.upper[0])
    ax.set_ylim(b.lower[1], b.upper[1])
    ax.set_zlim(b.lower[2], max(b.upper[2], b.lower[2] + 1e-6))
    span = np.maximum(b.upper - b.lower, 1e-3 * float(np.max(b.upper - b.lower)))
    if view in ("top", "bottom"):  # orthographic from the axis: z extent does not show, keep x:y
        span[2] = 0.05 * max(float(span[0]), float(span[1]))
    ax.set_box_aspect(tuple(float(s) for s in span), zoom=1.0)
    ax.set_proj_type("ortho")
    elev, azim = VIEWS[view]
    ax.view_init(elev=elev, azim=azim)
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_major_locator(MaxNLocator(4))
    ax.set_xlabel("x (mm)", fontsize=7, labelpad=-6)
    ax.set_ylabel("y (mm)", fontsize=7, labelpad=-6)
    ax.set_zlabel("z (mm)", fontsize=7, labelpad=-6)
    ax.tick_params(labelsize=6, pad=-2)
    hidden = {"top": ax.zaxis, "bottom": ax.zaxis, "side": ax.yaxis}.get(view)
    if hidden is not None:  # the axis pointing at the camera: its ticks pile up on one spot
        hidden.set_ticks([])
        hidden.set_label_text("")


def caption(folded: FoldedSpring, index: int = 0) -> str:
    """One line: type, size, z~, r/r0, total twist and height (geometric description, the 3D model's)."""
    d, kin = folded.design, folded.kinematics
    index = check_state_index(folded, index)
    return (
        f"{d.name}  r0 = {d.r0_mm:.4g} mm  n = {d.cells}  z~ = {kin.z[index]:.3g}  "
        f"r/r0 = {kin.radius_mm[index] / d.r0_mm:.3f}  twist = {np.degrees(kin.twist_geometric[index]):.1f} deg  "
        f"height = {kin.length_geometric_mm[index]:.1f} mm (3D model)"
    )


def render_figure(
    design: Design,
    z: float,
    *,
    views: Sequence[str] = ("iso", "side", "top"),
    size_px: tuple[int, int] = (1800, 720),
) -> Figure:
    """A figure with one 3D panel per view of ``design`` folded at ``z`` (z~ in [0, 1))."""
    check_views(views)
    size = check_size(size_px)
    folded = fold(design, z)
    return panels_figure(folded, caption(folded), views, size)


def panels_figure(folded: FoldedSpring, title: str, views: Sequence[str], size_px: tuple[int, int]) -> Figure:
    """One 3D panel per (checked) view of ``folded.z[0]`` and ``title`` above, ``size_px`` pixels at 100 dpi."""
    dpi = 100
    fig = pyplot().figure(figsize=(size_px[0] / dpi, size_px[1] / dpi), dpi=dpi)
    for n, view in enumerate(views):
        ax = fig.add_subplot(1, len(views), n + 1, projection="3d")
        draw_spring(ax, folded, 0, view=view)
        ax.set_title(view, fontsize=9)
    fig.suptitle(title, fontsize=9)
    fig.subplots_adjust(left=0.01, right=0.99, bottom=0.02, top=0.9, wspace=0.05)
    return fig


def check_size(size_px: tuple[int, int]) -> tuple[int, int]:
    """``size_px`` (width, height) as two ints in [64, 8000] pixels, else the project's error naming ``size``."""
    ints = len(size_px) == 2 and all(not isinstance(s, bool) and isinstance(s, (int, np.integer)) for s in size_px)
    if not (ints and all(64 <= s <= 8000 for s in size_px)):
        raise invalid("size", size_px, "two integers (width, height) in pixels, each in [64, 8000]")
    return int(size_px[0]), int(size_px[1])


def render_png(
    design: Design,
    z: float,
    path: str | Path,
    *,
    views: Sequence[str] = ("iso", "side", "top"),
    size_px: tuple[int, int] = (1800, 720),
) -> Path:
    """Write a PNG of exactly ``size_px`` pixels (width, height) of the spring at z~ (atomic)."""
    design = check_design(design)
    p = check_output_path(path, (".png",))
    return save_figure(render_figure(design, z, views=views, size_px=size_px), p, dpi=100)
