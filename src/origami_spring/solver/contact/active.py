"""The contact active set: a value returned by :func:`rebuild`, no hidden state.

:class:`ContactGeometry` holds what never changes along a path (the law, the fan triangles and
their edges, which node belongs to which facet). :class:`ActiveSet` holds the active pairs of both
kinds, node-triangle and edge-edge (:class:`PairSet`: sorted keys, node ids, sides). Each increment
:func:`rebuild` returns a new set from the broad phase at ``x`` (boxes grown by d0 plus a margin of
the increment's size, :mod:`.broad`) and a narrow filter, merged with the previous set by the one
routine :func:`merge_pairs` (both kinds): pairs already in the set keep their side ``s`` (an
edge pair retakes it while it is below the parallel fade, where the sign is noise), new ones take
it from the last converged state ``x_side``. It also says whether a new pair already carries
energy at ``x`` (a contact the increment moved into: the caller re-solves).

Pairs (node, triangle) are excluded when the node belongs to the triangle's facet; edge pairs
sharing a node are excluded, and so are two segments of one glued end stack (``ends`` tie). The
``ends`` start is opened by the sheet thickness where ribbons cross (:func:`..model.layer_offset`), so no
two edges of different ribbons meet at zero distance with a round-off side (that mid-surface start
stored 2.8 mJ of self-opposed penalty in IOS-4 n = 2 and released it in a snap-through).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any, TypeVar, cast

import numpy as np
from numpy.typing import NDArray

from origami_spring.solver.contact.broad import facet_segments, facet_triangles
from origami_spring.solver.contact.laws import ContactLaw
from origami_spring.solver.contact.narrow import (
    edge_near_kernel,
    edge_sides_kernel,
    merge_kernel,
    node_near_kernel,
    node_sides_kernel,
)
from origami_spring.solver.contact.sweep import (
    disjoint_box_pairs,
    keyed_rows,
    keyed_separation,
    least_margin,
    node_box_pairs,
)
from origami_spring.solver.contact.terms import EdgeEdgeTerm, LiveWatch, NodeTriangleTerm
from origami_spring.solver.model import SpringModel

__all__ = [
    "CONTACT_REFRESHES",
    "TANGENT_SKIN_RATIO",
    "VERLET_SKIN_RATIO",
    "ActiveSet",
    "CandidateLists",
    "ContactGeometry",
    "PairSet",
    "merge_pairs",
    "rebuild",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
BoolArray = NDArray[np.bool_]

#: Rebuilds of the active set (and re-solves) allowed per increment.
CONTACT_REFRESHES: int = 3
#: Candidate lists are found with a skin of this many times the margin asked for (:func:`rebuild`).
VERLET_SKIN_RATIO: float = 3.0
#: The pairs of the tangent pattern are those with energy under the law with its reach d0 grown by this
#: many times d0 (:meth:`ActiveSet.split`).
TANGENT_SKIN_RATIO: float = 1.0


@dataclass(frozen=True)
class PairSet:
    """Active pairs of one kind.

    Attributes
    ----------
    keys : (P,) int, sorted pair keys (node * T + triangle, or i * S + j for edges i < j).
    pairs : (P, 4) int, node ids ((p, a, b, c) or (p0, p1, q0, q1)).
    side : (P,) float, +-1.
    """

    keys: IntArray
    pairs: IntArray
    side: FloatArray

    @classmethod
    def empty(cls) -> PairSet:
        return cls(np.zeros(0, dtype=np.int64), np.zeros((0, 4), dtype=np.int64), np.zeros(0))

    @property
    def size(self) -> int:
        return int(self.keys.size)

    def select(self, mask: BoolArray) -> PairSet:
        """The pairs where ``mask`` (P,) is True, in order."""
        return PairSet(_rows(mask, self.keys), _rows(mask, self.pairs), _rows(mask, self.side))


_Rows = TypeVar("_Rows", bound=NDArray[Any])


def _rows(mask: BoolArray, a: _Rows) -> _Rows:
    """The rows of ``a`` (P, ...) where ``mask`` (P,) is True, in order: ``a[mask]`` by ``np.compress``, several
    times faster than boolean indexing on the candidate lists' (Q, 4) pairs (50k rows: 0.23 ms against 1.4)."""
    return cast(_Rows, np.compress(mask, a, axis=0))


@dataclass(frozen=True)
class CandidateLists:
    """The broad-phase candidates of both kinds found at ``reference`` with boxes grown by ``skin_mm``
    beyond d0 and the fades (a Verlet list, :func:`rebuild`).

    Attributes
    ----------
    reference : (N, 3) float, the coordinates they were found at, mm.
    skin_mm : float, the margin they were found with, mm.
    node_keys, node_pairs : (Q,), (Q, 4) int, node-triangle candidates (keys node * T + triangle, sorted).
    edge_keys, edge_pairs : (R,), (R, 4) int, edge-edge candidates (keys i * S + j, sorted).
    """

    reference: FloatArray
    skin_mm: float
    node_keys: IntArray
    node_pairs: IntArray
    edge_keys: IntArray
    edge_pairs: IntArray

    def covers(self, x: FloatArray, margin_mm: float, factor: float) -> bool:
        """True when every broad-phase candidate at ``x`` with ``margin_mm`` is in the lists: no node moved
        more than ``(skin - margin) / factor`` along any axis since ``reference`` once the moves' common
        translation is taken out (:func:`rebuild`)."""
        if margin_mm > self.skin_mm or x.shape != self.reference.shape:
            return False
        return bool(factor * self.spread_mm(x) + margin_mm <= self.skin_mm)

    def spread_mm(self, x: FloatArray) -> float:
        """h, mm: the largest move of a node along an axis from ``reference`` to ``x`` less the translation that
        makes it least (half the range of the moves on the axis). The box tests are the same for all nodes
        translated together, so the lists hold the candidates at ``x`` as they hold those at ``x - t``."""
        if x.shape[0] == 0:
            return 0.0
        move = x - self.reference
        return 0.5 * float(np.ptp(move, axis=0).max())


@dataclass(frozen=True)
class ActiveSet:
    """The active pairs: ``nodes`` (node-triangle) and ``edges`` (edge-edge), and the candidate lists
    they were filtered from (None for a set not built by :func:`rebuild`)."""

    nodes: PairSet = field(default_factory=PairSet.empty)
    edges: PairSet = field(default_factory=PairSet.empty)
    candidates: CandidateLists | None = None

    @property
    def size(self) -> int:
        """Active pairs, node-triangle plus edge-edge."""
        return self.nodes.size + self.edges.size

    def same_pairs(self, other: ActiveSet) -> bool:
        """True when both kinds hold the same keys with the same sides (the same energy terms)."""
        return all(
            np.array_equal(a.keys, b.keys) and np.array_equal(a.side, b.side)
            for a, b in ((self.nodes, other.nodes), (self.edges, other.edges))
        )

    def terms(self, law: ContactLaw) -> tuple[NodeTriangleTerm, EdgeEdgeTerm]:
        """The set as energy terms (group "contact")."""
        return (
            NodeTriangleTerm(self.nodes.pairs, self.nodes.side, law),
            EdgeEdgeTerm(self.edges.pairs, self.edges.side, law),
        )

    def split(self, law: ContactLaw, x: FloatArray, skin_mm: float) -> tuple[BoolArray, BoolArray]:
        """Which pairs go into the tangent pattern, (P,) and (Q,) bool for nodes and edges: those with energy
        at ``x`` (N, 3) mm under ``law`` with its reach d0 grown by ``skin_mm`` (a superset of the pairs
        with energy under ``law``: the penalty and the barrier only grow with d0 at a given gap). Most of
        a set found with an increment's margin is far from contact: the pattern of all of it took the
        tangent of IOS-8 n = 8 (777 free dofs) from 23k entries to 111k (median of a path; 267k at most)."""
        wide = replace(law, d0_mm=law.d0_mm + skin_mm)
        return (
            NodeTriangleTerm(self.nodes.pairs, self.nodes.side, wide).evaluate(x, 0)[0] != 0.0,
            EdgeEdgeTerm(self.edges.pairs, self.edges.side, wide).evaluate(x, 0)[0] != 0.0,
        )

    def split_terms(
        self, law: ContactLaw, tangent: tuple[BoolArray, BoolArray]
    ) -> tuple[tuple[NodeTriangleTerm, EdgeEdgeTerm, NodeTriangleTerm, EdgeEdgeTerm], tuple[IntArray, IntArray]]:
        """The set as four terms: the pairs of both kinds where ``tangent`` (:meth:`split`) is True, then the
        others out of the tangent (each with a new :class:`.LiveWatch`); and the indices of those others
        in ``nodes`` and ``edges``."""
        nodes, edges = tangent
        far_n, far_e = ~nodes, ~edges
        n, e = self.nodes, self.edges
        terms = (
            NodeTriangleTerm(_rows(nodes, n.pairs), _rows(nodes, n.side), law),
            EdgeEdgeTerm(_rows(edges, e.pairs), _rows(edges, e.side), law),
            NodeTriangleTerm(_rows(far_n, n.pairs), _rows(far_n, n.side), law, watch=LiveWatch()),
            EdgeEdgeTerm(_rows(far_e, e.pairs), _rows(far_e, e.side), law, watch=LiveWatch()),
        )
        far_nodes, far_edges = np.flatnonzero(far_n), np.flatnonzero(far_e)
        return terms, (far_nodes, far_edges)


@dataclass(frozen=True)
class ContactGeometry:
    """What the contact of one model keeps along a path.

    Attributes
    ----------
    law : ContactLaw
    edges : bool, also the edge-edge pairs.
    triangles : (T, 3) int, fan triangles; triangle_facet : (T,) int, their facets.
    segments : (S, 2) int, the triangles' edges (sorted node ids).
    incidence_keys : (I,) int, sorted ``node * F + facet`` of every node on a facet (vertices, centre).
    n_facets : int, F.
    segment_end : (S,) int, 0 / 1 for a segment of the glued bottom / top end stack (tie ``ends``), else -1
        (empty: none); two segments of one stack are never a pair.
    """

    law: ContactLaw
    edges: bool
    triangles: IntArray
    triangle_facet: IntArray
    segments: IntArray
    incidence_keys: IntArray
    n_facets: int
    segment_end: IntArray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))

    @classmethod
    def of(cls, model: SpringModel, law: ContactLaw, *, edges: bool = True) -> ContactGeometry:
        tris, facet = facet_triangles(model)
        fn = model.facet_nodes
        nf = fn.shape[0]
        inc = np.concatenate(
            [
                np.stack([fn.ravel(), np.repeat(np.arange(nf), fn.shape[1])], axis=1),
                np.stack([model.facet_centre, np.arange(nf)], axis=1),
            ]
        )
        segments = facet_segments(tris)
        segment_end = np.zeros(0, dtype=np.int64)
        if model.tie == "ends":
            glued = _glued_incidence(model)
            inc = np.concatenate([inc, glued])
            segment_end = np.full(segments.shape[0], -1, dtype=np.int64)
            for end, facets in enumerate(_end_facets(model)):
                on = np.isin(segments, glued[np.isin(glued[:, 1], facets), 0]).all(axis=1)
                segment_end[on] = end
        keys = np.unique(inc[:, 0] * nf + inc[:, 1]).astype(np.int64)
        return cls(law, edges, tris, facet, segments, keys, nf, segment_end)

    @property
    def verlet_factor(self) -> float:
        """c = 2 + 4 sqrt(3) delta: a candidate at x with margin m is a candidate at x_r with margin
        m + c h when no node moved more than h along any axis (:func:`rebuild`)."""
        return 2.0 + 4.0 * math.sqrt(3.0) * self.law.fade

    def _boxes(self, x: FloatArray, cells: IntArray, fades: float, margin_mm: float) -> tuple[FloatArray, FloatArray]:
        """Boxes lo, hi (C, 3) mm at ``x`` of the triangles or segments ``cells`` (C, m), grown by d0 + margin
        and ``fades`` times delta times the longest spoke (from the first node)."""
        v = x[cells]
        span = np.linalg.norm(v[:, 1:] - v[:, :1], axis=2).max(axis=1)
        grow = (self.law.d0_mm + margin_mm + fades * self.law.fade * span)[:, None]
        return v.min(axis=1) - grow, v.max(axis=1) + grow

    # ---- node-triangle -----------------------------------------------------------------------

    def node_candidates(self, x: FloatArray, margin_mm: float) -> tuple[IntArray, IntArray]:
        """Keys (Q,) (sorted) and pairs (Q, 4) (node, a, b, c): nodes inside a triangle's box grown by d0 +
        margin and the barycentric fade (2 delta times its longest spoke), the node not on the triangle's facet."""
        lo, hi = self._boxes(x, self.triangles, 2.0, margin_mm)
        node, tri = node_box_pairs(x, lo, hi, self.triangle_facet, self.n_facets, self.incidence_keys)
        nodes = np.arange(x.shape[0], dtype=np.int64)[:, None]
        return keyed_rows(node, tri, self.triangles.shape[0], nodes, self.triangles)

    def node_in_boxes(self, x: FloatArray, margin_mm: float, keys: IntArray) -> BoolArray:
        """The test of :meth:`node_candidates` on given candidate keys (Q,): True where the node is in the
        triangle's grown box at ``x``."""
        lo, hi = self._boxes(x, self.triangles, 2.0, margin_mm)
        xc = np.ascontiguousarray(x)
        return keyed_separation(xc, xc, lo, hi, keys, self.triangles.shape[0]) <= 0.0

    def node_near(self, x: FloatArray, pairs: IntArray, side: FloatArray, margin_mm: float) -> BoolArray:
        """Narrow filter: the gap on the pair's side is below d0 + margin (a node through the plane is
        always kept) and each barycentric coordinate of its projection is above
        ``-(delta + margin / h_i)``, h_i the triangle's height over the edge opposite vertex i
        (compiled, :func:`.narrow.node_near_kernel`)."""
        out = np.empty(pairs.shape[0], dtype=bool)
        law = self.law
        xc, pc, sc = np.ascontiguousarray(x), np.ascontiguousarray(pairs), np.ascontiguousarray(side)
        node_near_kernel(xc, pc, sc, law.d0_mm, law.fade, margin_mm, out)
        return out

    # ---- edge-edge ---------------------------------------------------------------------------

    def edge_candidates(self, x: FloatArray, margin_mm: float) -> tuple[IntArray, IntArray]:
        """Keys (Q,) (sorted) and pairs (Q, 4) (p0, p1, q0, q1) of edges whose boxes, grown by d0 + margin and
        the parameter fade, overlap; pairs sharing a node or inside one glued end stack dropped."""
        lo, hi = self._boxes(x, self.segments, 1.0, margin_mm)
        ij = disjoint_box_pairs(lo, hi, self.segments)
        if self.segment_end.size:  # two segments of one glued end stack are never a pair
            ea, eb = self.segment_end[ij[:, 0]], self.segment_end[ij[:, 1]]
            ij = ij[~((ea == eb) & (ea >= 0))]
        first, second = np.ascontiguousarray(ij[:, 0]), np.ascontiguousarray(ij[:, 1])
        return keyed_rows(first, second, self.segments.shape[0], self.segments, self.segments)

    def edges_in_boxes(self, x: FloatArray, margin_mm: float, keys: IntArray) -> BoolArray:
        """The test of :meth:`edge_candidates` on given candidate keys (Q,): True where the grown boxes of
        the two edges overlap at ``x``."""
        lo, hi = self._boxes(x, self.segments, 1.0, margin_mm)
        return keyed_separation(lo, hi, lo, hi, keys, self.segments.shape[0]) <= 0.0

    def increment_margin(
        self, lists: CandidateLists, x: FloatArray, move: FloatArray, floor_mm: float, full_mm: float
    ) -> float:
        """Margin (mm) for an increment expected to move the nodes by ``move`` (N, 3) mm from ``x``: the least
        m >= ``floor_mm`` that is at least twice the largest relative move of the two sides of a candidate pair
        in the boxes grown by m at ``x`` (:meth:`node_in_boxes`, :meth:`edges_in_boxes`), less the pair's common
        turn about the axis (which moves no gap; :func:`.sweep.least_margin`), at most ``full_mm``. A pair
        outside those boxes comes into contact in the increment only when its sides move by more than the gap
        between them, so pairs far apart do not set the margin of the pairs near contact. ``full_mm`` where
        ``lists`` do not cover ``x`` with m."""
        xc, move = np.ascontiguousarray(x), np.ascontiguousarray(move)
        lo, hi = self._boxes(xc, self.triangles, 2.0, 0.0)  # in the boxes grown by m: entry <= m
        node_entry = keyed_separation(xc, xc, lo, hi, lists.node_keys, self.triangles.shape[0])
        edge_entry = np.zeros(0)
        if lists.edge_keys.size:
            lo, hi = self._boxes(xc, self.segments, 1.0, 0.0)
            edge_entry = 0.5 * keyed_separation(lo, hi, lo, hi, lists.edge_keys, self.segments.shape[0])
        moved = xc + move
        turn = np.arctan2(
            xc[:, 0] * moved[:, 1] - xc[:, 1] * moved[:, 0], xc[:, 0] * moved[:, 0] + xc[:, 1] * moved[:, 1]
        )
        margin = least_margin(
            xc, move, turn, lists.node_pairs, node_entry, lists.edge_pairs, edge_entry, floor_mm, full_mm
        )
        return margin if lists.covers(xc, margin, self.verlet_factor) else full_mm

    def candidate_lists(self, x: FloatArray, skin_mm: float) -> CandidateLists:
        """Both kinds' broad-phase candidates at ``x`` with margin ``skin_mm`` (edge-edge only when on), sorted
        by key (so every filtered list is, and :func:`merge_pairs` needs no sort)."""
        nk, npairs = self.node_candidates(x, skin_mm)
        if self.edges:
            ek, epairs = self.edge_candidates(x, skin_mm)
        else:
            ek, epairs = np.zeros(0, dtype=np.int64), np.zeros((0, 4), dtype=np.int64)
        return CandidateLists(x.copy(), float(skin_mm), nk, npairs, ek, epairs)

    def edge_near(self, x: FloatArray, pairs: IntArray, side: FloatArray, margin_mm: float) -> BoolArray:
        """Narrow filter: line gap (on the pair's side) below d0 + margin and closest points within
        ``delta + margin / length`` of each edge; near-parallel pairs (sin^2 below twice the parallel
        fade) kept on the broad phase alone, those below half of it dropped (a pair turning into the
        fade during an increment enters at the rebuild after it and has the increment re-solved;
        compiled, :func:`.narrow.edge_near_kernel`)."""
        out = np.empty(pairs.shape[0], dtype=bool)
        law = self.law
        xc, pc, sc = np.ascontiguousarray(x), np.ascontiguousarray(pairs), np.ascontiguousarray(side)
        edge_near_kernel(xc, pc, sc, law.d0_mm, law.fade, law.parallel, margin_mm, out)
        return out


def _end_facets(model: SpringModel) -> tuple[IntArray, IntArray]:
    """Facet ids of the bottom and the top glued end stacks (the first and the last facet of every ribbon)."""
    from origami_spring.geometry.topology import topology

    index = topology(model.design).faces_index
    return np.flatnonzero(index == 0), np.flatnonzero(index == index.max())


def _glued_incidence(model: SpringModel) -> IntArray:
    """(I, 2) (node, facet): every node of the glued end polygons of one end (the first, or the last, facet
    of every ribbon, stacked and glued; tie ``ends``) counted on each of that end's facets, so the glued
    stack has no contact with itself."""
    rows = []
    for facets in _end_facets(model):
        nodes = np.unique(np.concatenate([model.facet_nodes[facets].ravel(), model.facet_centre[facets]]))
        rows.append(np.stack([np.repeat(nodes, facets.size), np.tile(facets, nodes.size)], axis=1))
    return np.concatenate(rows).astype(np.int64)


def node_sides(x: FloatArray, pairs: IntArray) -> tuple[FloatArray, BoolArray]:
    """Side (P,) +-1 of node-triangle pairs at ``x`` and where a continuing pair keeps its previous side
    (always: a node's side of a plane is never ambiguous in the way parallel edges are; compiled,
    :func:`.narrow.node_sides_kernel`)."""
    side = np.empty(pairs.shape[0])
    node_sides_kernel(np.ascontiguousarray(x), np.ascontiguousarray(pairs), side)
    return side, np.ones(pairs.shape[0], dtype=bool)


def edge_sides(x: FloatArray, pairs: IntArray, parallel: float) -> tuple[FloatArray, BoolArray]:
    """Side (P,) +-1 of edge pairs at ``x`` (sign of r.(e1 x e2)) and where it is trustworthy (above the
    parallel fade; below it an old pair keeps its side; compiled, :func:`.narrow.edge_sides_kernel`)."""
    side = np.empty(pairs.shape[0])
    trusted = np.empty(pairs.shape[0], dtype=bool)
    edge_sides_kernel(np.ascontiguousarray(x), np.ascontiguousarray(pairs), parallel, side, trusted)
    return side, trusted


def merge_pairs(
    previous: PairSet,
    keys: IntArray,
    pairs: IntArray,
    side: FloatArray,
    retake: BoolArray,
    *,
    same_side: bool = False,
) -> tuple[PairSet, BoolArray]:
    """The one merge routine of both pair kinds.

    Candidates: keys (Q,), pairs (Q, 4) and their sides at the last converged state (Q,). A candidate
    that was in ``previous`` keeps its previous side where ``retake`` (Q,) is True (its side at the
    last converged state is trustworthy, so the pair is continuing); otherwise it takes the side
    given and counts as new. Returns the merged set (sorted by key) and ``old`` (Q,) bool in that
    order: True for continuing pairs. With ``same_side`` (the barrier law) a candidate continues only
    when its side given equals its previous one; otherwise it takes the side given: no pair in its
    footprint can be through its plane (its barrier energy would be infinite), and one outside its
    footprint may have gone round the triangle's or edge's boundary.
    """
    if keys.size > 1 and not bool(np.all(keys[1:] > keys[:-1])):  # candidate lists come sorted
        order = np.argsort(keys, kind="stable")
        keys, pairs, side, retake = keys[order], pairs[order], side[order], retake[order]
    old = np.array(retake, dtype=bool)  # continuing: retaken and in previous (one pass, :func:`.narrow.merge_kernel`)
    side = np.array(side, dtype=np.float64)
    merge_kernel(previous.keys, previous.side, np.ascontiguousarray(keys), side, old, same_side)
    return PairSet(keys, pairs, side), old


def _rebuild_kind(
    previous: PairSet,
    candidates: tuple[IntArray, IntArray],
    sides: Callable[[IntArray], tuple[FloatArray, BoolArray]],  # pairs -> (side, trustworthy)
    near: Callable[[PairSet], BoolArray],
    energy: Callable[[PairSet], FloatArray],
    same_side: bool = False,
) -> tuple[PairSet, bool]:
    keys, pairs = candidates
    side, trusted = sides(pairs)
    merged, old = merge_pairs(previous, keys, pairs, side, trusted, same_side=same_side)
    keep = near(merged)
    kept = merged.select(keep)
    new = ~np.compress(keep, old)
    if not np.any(new):
        return kept, False
    e = energy(kept.select(new))
    return kept, bool(np.any(e > 0.0))


def rebuild(
    geometry: ContactGeometry, previous: ActiveSet, x: FloatArray, x_side: FloatArray, margin_mm: float
) -> tuple[ActiveSet, bool]:
    """The active set at ``x`` (N, 3) mm (module docstring); new pairs take their side at ``x_side``.

    The broad phase runs on the candidate lists of ``previous`` while they cover ``x`` (a Verlet list):
    lists found at x_r with margin s hold every candidate at x with margin m when
    ``m + c h <= s``, h the largest displacement of a node along an axis since x_r less a translation
    common to all nodes (:meth:`CandidateLists.spread_mm`; the boxes and the node-in-box tests are the same
    for all nodes translated together) and
    ``c = 2 + 4 sqrt(3) delta`` (:attr:`ContactGeometry.verlet_factor`). Proof: box bounds and node
    coordinates move by at most h; a spoke or edge length by at most 2 sqrt(3) h, so a triangle's
    box (grown by 2 delta times its longest spoke) grows by at most 4 sqrt(3) delta h and an edge's
    by 2 sqrt(3) delta h; a node inside a grown triangle box at x is then inside the box at x_r grown
    by (2 + 4 sqrt(3) delta) h more, and two edge boxes that overlap at x overlap at x_r when each
    is grown by (1 + 2 sqrt(3) delta) h more. The lists are then filtered with the same box test at
    ``x`` and ``margin_mm``, so the candidates are exactly those of a fresh broad phase. Otherwise
    new lists are found at ``x`` with the skin :data:`VERLET_SKIN_RATIO` times the margin.

    Returns the new set and True when a new pair (either kind) already carries energy at ``x``.
    """
    law = geometry.law
    lists = previous.candidates
    if lists is None or not lists.covers(x, margin_mm, geometry.verlet_factor):
        lists = geometry.candidate_lists(x, VERLET_SKIN_RATIO * margin_mm)
    inside = geometry.node_in_boxes(x, margin_mm, lists.node_keys)
    nodes, moved = _rebuild_kind(
        previous.nodes,
        (_rows(inside, lists.node_keys), _rows(inside, lists.node_pairs)),
        lambda p: node_sides(x_side, p),
        lambda s: geometry.node_near(x, s.pairs, s.side, margin_mm),
        lambda s: NodeTriangleTerm(s.pairs, s.side, law).evaluate(x, 0)[0],
        law.barrier,
    )
    edges = PairSet.empty()
    if geometry.edges:
        overlap = geometry.edges_in_boxes(x, margin_mm, lists.edge_keys)
        edges, moved_edges = _rebuild_kind(
            previous.edges,
            (_rows(overlap, lists.edge_keys), _rows(overlap, lists.edge_pairs)),
            lambda p: edge_sides(x_side, p, law.parallel),
            lambda s: geometry.edge_near(x, s.pairs, s.side, margin_mm),
            lambda s: EdgeEdgeTerm(s.pairs, s.side, law).evaluate(x, 0)[0],
            law.barrier,
        )
        moved = moved or moved_edges
    return ActiveSet(nodes, edges, lists), moved
