"""Identities of a spring: vertices, facets, creases and free edges, independent of z~.

Assembly (ERRATA, "How the whole spring is assembled"): layer t = 0 ... 2kn-1 (bottom to top)
is one facet, of ribbon ``t mod k`` and index ``t // k`` along that ribbon. The small-pitch
lattice vertices ``H_s`` (s = 0 ... 2kn+k) are shared by the k+2 facets s-k-1 ... s that touch
them; each facet also has k-2 large-pitch vertices of its own.

Facet t lists its vertices counter-clockwise seen from +z (the folded spring's axis)::

    w_m = H_{t+m}           m = 0 ... k+1      (small-pitch side)
    w_{k+1+j} = L_{t,k-1-j} j = 1 ... k-2      (large-pitch side, free edges)

Its edge m joins w_m and w_{m+1}. Edge 0 (H_t, H_{t+1}) is the primary crease shared with the
previous facet of the ribbon (t-k); edge k (H_{t+k}, H_{t+k+1}) is the crease with the next (t+k).
Opposite edges of the polygon, as in a zig-zag ribbon. Edges 1 ... k-1 lie along the creases of
the other ribbons (where the FEA tied them); the k-1 large-pitch edges are free. The RIOS
secondary crease is the long diagonal w_0 - w_k; the diagonals of successive facets of a ribbon
meet at H_{t+k} and form the zig-zag of Fig. 3a.

Mountain/valley: seen from the printed (front) side of a ribbon whose polygon 0 has its front
facing +z, the crease after polygon j and the secondary crease in polygon j are both valleys for
even j and mountains for odd j (checked against the folded 3D geometry in the tests).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from numpy.typing import NDArray

from origami_spring.geometry.design import Design, check_design

__all__ = ["EDGE_KINDS", "FREE", "LARGE_PITCH", "LATTICE", "PRIMARY", "SECONDARY", "Topology", "topology"]

IntArray = NDArray[np.int64]

#: Edge kind codes (``Topology.edges_kind``) and their names.
FREE, PRIMARY, SECONDARY = 0, 1, 2
EDGE_KINDS: tuple[str, str, str] = ("free", "primary", "secondary")
#: Vertex kind codes (``Topology.vertex_kind``).
LATTICE, LARGE_PITCH = 0, 1


@dataclass(frozen=True)
class Topology:
    """Combinatorics of a spring; shared by the folded model, the flat pattern and the solver.

    Attributes
    ----------
    k, cells, rigidized : the design's.
    n_lattice : int, number of small-pitch lattice vertices H_s (2kn + k + 1).
    vertices_kind : (V,) int, LATTICE or LARGE_PITCH.
    vertices_lattice_index : (V,) int, s for H_s, -1 for large-pitch vertices.
    vertices_face : (V,) int, owning facet of a large-pitch vertex, -1 for lattice vertices.
    vertices_step : (V,) int, j of L_{t,j} (large-pitch steps from H_t), 0 for lattice vertices.
    faces_vertices : (F, 2k) int, vertex ids of each facet, counter-clockwise seen from +z; F = 2kn.
    faces_ribbon : (F,) int, ribbon of each facet (t mod k).
    faces_index : (F,) int, position j of the facet along its ribbon (t // k).
    faces_edges : (F, 2k) int, edge id of polygon edge m (w_m, w_{m+1}) of each facet.
    faces_secondary : (F,) int, edge id of the facet's secondary crease, -1 for IOS.
    edges_vertices : (E, 2) int, vertex ids; one row per ribbon edge (a lattice segment that is the crease
        of one ribbon is also a free edge of the k-1 facets of other ribbons between, so it appears
        once per ribbon that has it).
    edges_kind : (E,) int, FREE, PRIMARY or SECONDARY.
    edges_assignment : (E,) str, "M", "V" (creases) or "B" (free edges, the cut outline).
    edges_ribbon : (E,) int.
    edges_faces : (E, 2) int, the facets on either side (second -1 for free edges; both the same
        facet for a secondary crease).
    edges_index : (E,) int, for a primary crease the j of "after polygon j", for a secondary crease
        the polygon j, -1 for free edges.
    """

    k: int
    cells: int
    rigidized: bool
    n_lattice: int
    vertices_kind: IntArray
    vertices_lattice_index: IntArray
    vertices_face: IntArray
    vertices_step: IntArray
    faces_vertices: IntArray
    faces_ribbon: IntArray
    faces_index: IntArray
    faces_edges: IntArray
    faces_secondary: IntArray
    edges_vertices: IntArray
    edges_kind: IntArray
    edges_assignment: NDArray[np.str_]
    edges_ribbon: IntArray
    edges_faces: IntArray
    edges_index: IntArray

    @property
    def n_vertices(self) -> int:
        return int(self.vertices_kind.shape[0])

    @property
    def n_faces(self) -> int:
        return int(self.faces_vertices.shape[0])

    @property
    def n_edges(self) -> int:
        return int(self.edges_vertices.shape[0])

    def edges_of(self, kind: int) -> IntArray:
        """Ids of the edges of one kind (FREE, PRIMARY, SECONDARY)."""
        return np.flatnonzero(self.edges_kind == kind)


def topology(design: Design) -> Topology:
    """Build (and cache) the topology of ``design``; depends only on k, cells and rigidization."""
    design = check_design(design)
    return _topology(design.k, design.cells, design.rigidized)


@lru_cache(maxsize=64)
def _topology(k: int, cells: int, rigidized: bool) -> Topology:
    n_layers = 2 * k * cells
    n_lat = n_layers + k + 1
    n_large = n_layers * (k - 2)
    t = np.arange(n_layers)
    faces = np.empty((n_layers, 2 * k), dtype=np.int64)
    faces[:, : k + 2] = t[:, None] + np.arange(k + 2)[None, :]
    if k > 2:
        # w_{k+1+j} = L_{t, k-1-j}; L_{t,j} has id n_lat + t (k-2) + (j-1)
        js = k - 1 - np.arange(1, k - 1)
        faces[:, k + 2 :] = n_lat + t[:, None] * (k - 2) + (js[None, :] - 1)
    vertex_kind = np.r_[np.full(n_lat, LATTICE), np.full(n_large, LARGE_PITCH)].astype(np.int64)
    vertex_lattice_index = np.r_[np.arange(n_lat), np.full(n_large, -1)].astype(np.int64)
    vertex_facet = np.r_[np.full(n_lat, -1), np.repeat(t, k - 2)].astype(np.int64)
    vertex_step = np.r_[np.zeros(n_lat, dtype=np.int64), np.tile(np.arange(1, k - 1), n_layers)].astype(np.int64)

    rows: list[tuple[int, int, int, int, int, int, int]] = []  # per edge: u, v, kind, ribbon, face, other face, index
    face_edges = np.full((n_layers, 2 * k), -1, dtype=np.int64)
    face_secondary = np.full(n_layers, -1, dtype=np.int64)
    per_ribbon = 2 * cells
    for i in range(k):
        for j in range(per_ribbon):
            f = i + j * k
            w = [int(x) for x in faces[f]]
            for m in range(2 * k):
                if m == 0 and j > 0:
                    face_edges[f, 0] = face_edges[f - k, k]
                    continue
                face_edges[f, m] = len(rows)
                if m == k and j < per_ribbon - 1:
                    rows.append((w[m], w[m + 1], PRIMARY, i, f, f + k, j))
                else:
                    rows.append((w[m], w[(m + 1) % (2 * k)], FREE, i, f, -1, -1))
            if rigidized:
                face_secondary[f] = len(rows)
                rows.append((w[0], w[k], SECONDARY, i, f, f, j))
    u, v, kind, ribbon, face, other_face, index = np.asarray(rows, dtype=np.int64).T.copy()  # each (E,)
    # creases after (and in) even polygons are valleys, odd ones mountains; free edges are the outline
    assignment = np.where(kind == FREE, "B", np.where(index % 2 == 0, "V", "M")).astype("<U1")
    return freeze(
        Topology(
            k=k,
            cells=cells,
            rigidized=rigidized,
            n_lattice=n_lat,
            vertices_kind=vertex_kind,
            vertices_lattice_index=vertex_lattice_index,
            vertices_face=vertex_facet,
            vertices_step=vertex_step,
            faces_vertices=faces,
            faces_ribbon=t % k,
            faces_index=t // k,
            faces_edges=face_edges,
            faces_secondary=face_secondary,
            edges_vertices=np.stack([u, v], axis=1),
            edges_kind=kind,
            edges_assignment=assignment,
            edges_ribbon=ribbon,
            edges_faces=np.stack([face, other_face], axis=1),
            edges_index=index,
        )
    )


def freeze(top: Topology) -> Topology:
    """``top`` with every array made read-only (topologies are cached and shared)."""
    for value in vars(top).values():
        if isinstance(value, np.ndarray):
            value.setflags(write=False)
    return top
