"""Broad phase of the contact: the fan triangles, their edges, and overlapping boxes by sort and sweep.

Triangles are the model's fan triangles ``(centre, w_m, w_{m+1})`` of every facet (2k per facet);
segments are their edges (facet boundary and spokes). :func:`box_pairs` gives all pairs of
overlapping axis-aligned boxes: sort along the axis of largest spread and sweep with ``searchsorted``
(numpy, no Python loop over pairs); :func:`point_box_pairs` all (point, box) containments (compiled,
:mod:`.sweep`).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from origami_spring.solver.contact.sweep import node_box_pairs
from origami_spring.solver.model import SpringModel

__all__ = [
    "box_pairs",
    "facet_segments",
    "facet_triangles",
    "point_box_pairs",
    "share_node",
    "triangle_candidate_pairs",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
BoolArray = NDArray[np.bool_]


def facet_triangles(model: SpringModel) -> tuple[IntArray, IntArray]:
    """The model's fan triangles: node ids (T, 3) ``(centre, w_m, w_{m+1})`` and facet ids (T,)."""
    fn = model.facet_nodes
    nf, p = fn.shape
    m = np.arange(p)
    tris = np.stack([np.repeat(model.facet_centre[:, None], p, axis=1), fn[:, m], fn[:, (m + 1) % p]], axis=-1)
    return tris.reshape(-1, 3).astype(np.int64), np.repeat(np.arange(nf, dtype=np.int64), p)


def box_pairs(lo: FloatArray, hi: FloatArray) -> IntArray:
    """All pairs (i < j) of overlapping closed boxes (B, 3) ``[lo, hi]``, mm: sort and sweep.

    Boxes are sorted by their lower bound on the axis of largest spread of the box centres; box i
    is swept against the boxes whose lower bound lies in ``[lo_i, hi_i]`` (``searchsorted``), then
    the other two axes are tested. Returns (P, 2) int, rows sorted, i < j.
    """
    n = lo.shape[0]
    if n < 2:
        return np.zeros((0, 2), dtype=np.int64)
    axis = int(np.argmax(np.ptp(lo + hi, axis=0)))
    order = np.argsort(lo[:, axis], kind="stable")
    slo, shi = lo[order, axis], hi[order, axis]
    end = np.searchsorted(slo, shi, side="right")
    count = np.maximum(end - np.arange(n) - 1, 0)
    i = np.repeat(np.arange(n), count)
    start = np.repeat(np.cumsum(count) - count, count)
    j = i + 1 + (np.arange(i.size) - start)
    a, b = order[i], order[j]
    keep = np.all((lo[a] <= hi[b]) & (lo[b] <= hi[a]), axis=1)
    pairs = np.sort(np.stack([a[keep], b[keep]], axis=1), axis=1)
    return pairs[np.lexsort((pairs[:, 1], pairs[:, 0]))].astype(np.int64)


def point_box_pairs(points: FloatArray, lo: FloatArray, hi: FloatArray) -> tuple[IntArray, IntArray]:
    """All (point, box) pairs with the point (N, 3) mm inside the closed box (B, 3) ``[lo, hi]``: point ids
    (Q,) and box ids (Q,), int, in no particular order (the compiled sweep :func:`.sweep.node_box_pairs`
    with nothing excluded)."""
    pts, lo, hi = (np.asarray(a, dtype=np.float64) for a in (points, lo, hi))
    return node_box_pairs(pts, lo, hi, np.zeros(lo.shape[0], dtype=np.int64), 1, np.zeros(0, dtype=np.int64))


def share_node(tris: IntArray, a: IntArray, b: IntArray) -> BoolArray:
    ta, tb = tris[a], tris[b]
    return np.asarray(np.any(ta[:, :, None] == tb[:, None, :], axis=(1, 2)))


def triangle_candidate_pairs(x: FloatArray, tris: IntArray, margin_mm: float = 0.0) -> IntArray:
    """Broad phase: triangle pairs (P, 2) whose boxes (grown by ``margin_mm``) overlap, no shared node."""
    v = x[tris]
    pairs = box_pairs(v.min(axis=1) - margin_mm, v.max(axis=1) + margin_mm)
    return pairs[~share_node(tris, pairs[:, 0], pairs[:, 1])]


def facet_segments(triangles: IntArray) -> IntArray:
    """The distinct edges (S, 2) int (sorted node ids) of fan triangles (T, 3)."""
    t = triangles
    segs = np.sort(np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]]), axis=1)
    return np.unique(segs, axis=0).astype(np.int64)
