"""The flat crease pattern: each ribbon as a chain of 2n regular 2k-gons, at true scale (mm).

Facet and edge ids are those of :class:`~origami_spring.geometry.topology.Topology`, so a crease can be
followed from the sheet to the folded spring: ``FlatPattern.edges_vertices[e]`` and
``Topology.edges_vertices[e]`` are the same crease, and ``vertices_folded`` maps every flat vertex to the
folded vertex it becomes.

Layout: ribbon i runs along +x with polygon 0 (the base, layer t = i of the folded spring) at the
left, its front (printed) side up; ribbons are stacked in +y, ``gap_mm`` apart. Polygon j is a
regular 2k-gon centred at ``(2 j h, 0)`` with h the apothem; the crease after polygon j is the
vertical segment at ``x = (2j+1) h``. Polygons with odd j are mirror images (the sheet is folded
over at every crease), so their vertex lists, which follow the folded facet's order, run clockwise;
:meth:`FlatPattern.faces_ccw` gives them counter-clockwise.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from origami_spring.errors import invalid
from origami_spring.geometry.design import Design, check_design
from origami_spring.geometry.topology import FREE, Topology, topology

__all__ = ["FlatPattern", "flat_pattern", "regular_polygon"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


def regular_polygon(k: int, side_mm: float) -> FloatArray:
    """(2k, 2) float, mm: polygon 0 of a ribbon, counter-clockwise, centred at the origin.

    Vertex m sits at polar angle ``pi - pi/2k + m pi/k`` and radius r0, so edge 0 (w_0, w_1) is the
    vertical left edge (x = -h) and edge k the vertical right edge (x = +h), the two creases.
    """
    r0 = side_mm / (2.0 * math.sin(math.pi / (2 * k)))
    ang = math.pi - math.pi / (2 * k) + np.arange(2 * k) * math.pi / k
    return np.stack([r0 * np.cos(ang), r0 * np.sin(ang)], axis=-1)


@dataclass(frozen=True)
class FlatPattern:
    """Crease pattern of every ribbon of a design.

    Attributes
    ----------
    design : Design
    topology : Topology (ids shared with the folded model)
    vertices_coords : (Vf, 2) float, mm, laid out as described in the module docstring.
    vertices_ribbon : (Vf,) int.
    vertices_folded : (Vf,) int, id of the folded vertex this flat vertex becomes.
    faces_vertices : (F, 2k) int, flat vertex ids in the folded facet's order (odd polygons clockwise).
    edges_vertices : (E, 2) int, flat vertex ids; edge e is topology edge e.
    ribbon_bounds_mm : (k, 4) float, xmin, ymin, xmax, ymax of each ribbon.
    gap_mm : float, spacing between ribbons.
    """

    design: Design
    topology: Topology
    vertices_coords: FloatArray
    vertices_ribbon: IntArray
    vertices_folded: IntArray
    faces_vertices: IntArray
    edges_vertices: IntArray
    ribbon_bounds_mm: FloatArray
    gap_mm: float

    def faces_ccw(self) -> IntArray:
        """(F, 2k) int: faces with every polygon counter-clockwise in the sheet (by signed area, so a
        mirrored sheet is handled too)."""
        out = self.faces_vertices.copy()
        p = self.vertices_coords[out]
        area2 = np.sum(p[..., 0] * np.roll(p[..., 1], -1, axis=1) - np.roll(p[..., 0], -1, axis=1) * p[..., 1], axis=1)
        cw = area2 < 0
        out[cw] = out[cw, ::-1]
        return out

    def ribbon_vertices(self, ribbon: int) -> IntArray:
        """Flat vertex ids of one ribbon."""
        self._check_ribbon(ribbon)
        return np.flatnonzero(self.vertices_ribbon == ribbon)

    def ribbon_edges(self, ribbon: int) -> IntArray:
        """Edge ids of one ribbon."""
        self._check_ribbon(ribbon)
        return np.flatnonzero(self.topology.edges_ribbon == ribbon)

    def outline(self, ribbon: int) -> IntArray:
        """Flat vertex ids of the ribbon's cut outline, one closed loop, counter-clockwise."""
        e = self.ribbon_edges(ribbon)
        e = e[self.topology.edges_kind[e] == FREE]
        seg = self.edges_vertices[e]
        adj: dict[int, list[int]] = {}
        for u, v in seg:
            adj.setdefault(int(u), []).append(int(v))
            adj.setdefault(int(v), []).append(int(u))
        start = int(seg[0, 0])
        loop = [start]
        prev, cur = -1, start
        while True:
            a, b = adj[cur]
            step = b if a == prev else a
            if step == start:
                break
            loop.append(step)
            prev, cur = cur, step
        ids = np.asarray(loop, dtype=np.int64)
        p = self.vertices_coords[ids]
        area2 = np.sum(p[:, 0] * np.roll(p[:, 1], -1) - np.roll(p[:, 0], -1) * p[:, 1])
        return ids if area2 > 0 else ids[::-1]

    def _check_ribbon(self, ribbon: int) -> None:
        if not (0 <= ribbon < self.design.ribbons):
            raise invalid("ribbon", ribbon, f"an integer in [0, {self.design.ribbons - 1}]")


def flat_pattern(design: Design, *, gap_mm: float = 5.0, top: Topology | None = None) -> FlatPattern:
    """Lay out the crease pattern of every ribbon of ``design``, ``gap_mm`` (>= 0) apart.

    ``top`` is the combinatorics to lay out (default ``topology(design)``); a run of a segmented
    spring passes its own (:func:`~origami_spring.geometry.segmented.run_topology`: the same
    facets, secondary creases only in RIOS segments), with ``design``'s k and total cells.
    """
    design = check_design(design)
    if not (math.isfinite(gap_mm) and gap_mm >= 0):
        raise invalid("gap", gap_mm, "a finite number of mm >= 0")
    if top is None:
        top = topology(design)
    elif top.k != design.k or top.cells != design.cells:
        raise invalid("top", f"k={top.k} n={top.cells}", f"the topology of k={design.k}, n={design.cells}")
    k = design.k
    base = regular_polygon(k, design.side_mm)
    h = design.apothem_mm
    height = 2.0 * float(np.max(np.abs(base[:, 1])))
    j = top.faces_index
    pts = np.empty((top.n_faces, 2 * k, 2))
    pts[:, :, 0] = 2.0 * h * j[:, None] + base[None, :, 0]
    sign = np.where(j % 2 == 0, 1.0, -1.0)
    pts[:, :, 1] = sign[:, None] * base[None, :, 1]
    # shift so each ribbon starts at x = 0, y = ribbon * (height + gap)
    pts[:, :, 0] += h
    pts[:, :, 1] += height / 2 + (top.faces_ribbon * (height + gap_mm))[:, None]
    key = top.faces_ribbon[:, None] * top.n_vertices + top.faces_vertices
    uniq, inverse = np.unique(key.ravel(), return_inverse=True)
    faces = inverse.reshape(top.faces_vertices.shape).astype(np.int64)
    verts = np.zeros((uniq.size, 2))
    verts[faces.ravel()] = pts.reshape(-1, 2)
    vertex_ribbon = (uniq // top.n_vertices).astype(np.int64)
    vertex_folded = (uniq % top.n_vertices).astype(np.int64)
    edge_keys = top.edges_ribbon[:, None] * top.n_vertices + top.edges_vertices
    edges = np.searchsorted(uniq, edge_keys).astype(np.int64)
    bounds = np.array(
        [[*verts[vertex_ribbon == i].min(axis=0), *verts[vertex_ribbon == i].max(axis=0)] for i in range(k)]
    )
    return FlatPattern(
        design=design,
        topology=top,
        vertices_coords=verts,
        vertices_ribbon=vertex_ribbon,
        vertices_folded=vertex_folded,
        faces_vertices=faces,
        edges_vertices=edges,
        ribbon_bounds_mm=bounds,
        gap_mm=float(gap_mm),
    )
