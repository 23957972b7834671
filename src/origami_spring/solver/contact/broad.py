"""Broad phase of the contact: the fan triangles, their edges, and overlapping boxes by sort and sweep.

Triangles are the model's fan triangles ``(centre, w_m, w_{m+1})`` of every facet (2k per facet);
segments are their edges (facet boundary and spokes). :func:`triangle_candidate_pairs` gives the
triangle pairs with overlapping axis-aligned boxes and no shared node, :func:`point_box_pairs` all
(point, box) containments: the compiled sorts and sweeps of :mod:`.sweep`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from origami_spring.solver.contact.sweep import disjoint_box_pairs, node_box_pairs
from origami_spring.solver.model import SpringModel

__all__ = [
    "facet_segments",
    "facet_triangles",
    "point_box_pairs",
    "triangle_candidate_pairs",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


def facet_triangles(model: SpringModel) -> tuple[IntArray, IntArray]:
    """The model's fan triangles: node ids (T, 3) ``(centre, w_m, w_{m+1})`` and facet ids (T,)."""
    fn = model.facet_nodes
    nf, p = fn.shape
    m = np.arange(p)
    tris = np.stack([np.repeat(model.facet_centre[:, None], p, axis=1), fn[:, m], fn[:, (m + 1) % p]], axis=-1)
    return tris.reshape(-1, 3).astype(np.int64), np.repeat(np.arange(nf, dtype=np.int64), p)


def point_box_pairs(points: FloatArray, lo: FloatArray, hi: FloatArray) -> tuple[IntArray, IntArray]:
    """All (point, box) pairs with the point (N, 3) mm inside the closed box (B, 3) ``[lo, hi]``: point ids
    (Q,) and box ids (Q,), int, in no particular order (the compiled sweep :func:`.sweep.node_box_pairs`
    with nothing excluded)."""
    pts, lo, hi = (np.asarray(a, dtype=np.float64) for a in (points, lo, hi))
    return node_box_pairs(pts, lo, hi, np.zeros(lo.shape[0], dtype=np.int64), 1, np.zeros(0, dtype=np.int64))


def triangle_candidate_pairs(x: FloatArray, tris: IntArray, margin_mm: float = 0.0) -> IntArray:
    """Broad phase: triangle pairs (P, 2) int whose boxes (grown by ``margin_mm``) overlap and that share no
    node, rows sorted, i < j."""
    v = x[tris]
    pairs = disjoint_box_pairs(v.min(axis=1) - margin_mm, v.max(axis=1) + margin_mm, tris)
    keys = np.sort(pairs[:, 0] * tris.shape[0] + pairs[:, 1])
    return np.stack([keys // tris.shape[0], keys % tris.shape[0]], axis=1)


def facet_segments(triangles: IntArray) -> IntArray:
    """The distinct edges (S, 2) int (sorted node ids) of fan triangles (T, 3)."""
    t = triangles
    segs = np.sort(np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]]), axis=1)
    return np.unique(segs, axis=0).astype(np.int64)
