"""Compiled broad phase of the contact active set: sort and sweep over the pair kinds' boxes.

Box searches with the pair exclusions done in the loop instead of on the full candidate arrays
(tested equal to brute force):

* :func:`disjoint_box_pairs`: pairs (i < j) of closed boxes that overlap and whose rows of ids (B, m)
  have none in common (segments or triangles sharing a node, the faces of one plate; m = 0: none
  excluded);
* :func:`node_box_pairs`: (node, triangle) pairs with the node inside the triangle's closed box
  and not on the triangle's facet (sorted incidence keys ``node * F + facet``);
* :func:`keyed_rows`: the keys of the pairs found, sorted, with the node ids of each pair's row;
* :func:`keyed_separation`: how far given candidate pairs' boxes are apart (``<= 0``: they overlap, the box
  test of a Verlet list's filter at a new state), and :func:`least_margin`: the
  contact margin of an increment from how far the two sides of the pairs near contact move relative to
  each other, less their common turn about the axis.

Boxes are sorted on one axis by numpy (``argsort``, stable); the loops run in numba
(``@njit(cache=True)``). Output buffers grow by doubling. Units: mm. NaN sorts last (as in numpy) and
overlaps nothing.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from origami_spring.solver import aot
from origami_spring.solver.aot import njit

__all__ = ["disjoint_box_pairs", "keyed_rows", "keyed_separation", "least_margin", "node_box_pairs"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


@njit(cache=True)
def _sorts_before(p: float, q: float) -> bool:
    """``p < q`` in numpy's sort order (NaN last)."""
    return p < q or (q != q and p == p)


@njit(cache=True)
def _bisect(a: NDArray[np.generic], v: float, right: bool) -> int:
    """``np.searchsorted(a, v, side="right" if right else "left")`` for a sorted 1-D ``a``, NaN last (written
    out: numba's own searchsorted, with its side literal, took several seconds to compile)."""
    lo, hi = 0, a.shape[0]
    while lo < hi:
        mid = (lo + hi) // 2
        if (not _sorts_before(v, a[mid])) if right else _sorts_before(a[mid], v):
            lo = mid + 1
        else:
            hi = mid
    return lo


@njit(cache=True)
def _grow(buf: IntArray) -> IntArray:
    out = np.empty((2 * buf.shape[0] + 16, buf.shape[1]), dtype=np.int64)
    for i in range(buf.shape[0]):  # element loops: the slice assignment took numba 8 s to compile
        for j in range(buf.shape[1]):
            out[i, j] = buf[i, j]
    return out


@njit(cache=True)
def _rows_share(ids: IntArray, i: int, j: int) -> bool:
    """Rows i and j of ``ids`` (B, m) have a value in common."""
    for u in range(ids.shape[1]):
        for w in range(ids.shape[1]):
            if ids[i, u] == ids[j, w]:
                return True
    return False


@njit(cache=True)
def _disjoint_sweep(lo: FloatArray, hi: FloatArray, order: IntArray, axis: int, ids: IntArray) -> IntArray:
    n = lo.shape[0]
    out = np.empty((4 * n + 16, 2), dtype=np.int64)
    count = 0
    for a in range(n):
        i = order[a]
        top = hi[i, axis]
        for b in range(a + 1, n):
            j = order[b]
            if lo[j, axis] > top:
                break
            overlap = True
            for c in range(3):  # a loop here: as a called function this test made the sweep 35 % slower
                if not (lo[i, c] <= hi[j, c] and lo[j, c] <= hi[i, c]):  # NaN: no overlap
                    overlap = False
                    break
            if not overlap or _rows_share(ids, i, j):
                continue
            if count == out.shape[0]:
                out = _grow(out)
            out[count, 0], out[count, 1] = min(i, j), max(i, j)
            count += 1
    return out[:count]


def disjoint_box_pairs(lo: FloatArray, hi: FloatArray, ids: IntArray) -> IntArray:
    """Pairs (P, 2) int (i < j, no order) of overlapping closed boxes (B, 3) ``[lo, hi]`` mm whose rows of
    ``ids`` (B, m) int share no value (node ids of segments or triangles; (B, 0): no pair excluded)."""
    if lo.shape[0] < 2:
        return np.zeros((0, 2), dtype=np.int64)
    axis = int(np.argmax(np.ptp(lo + hi, axis=0)))
    order = np.argsort(lo[:, axis], kind="stable").astype(np.int64)
    lo, hi = np.ascontiguousarray(lo, dtype=np.float64), np.ascontiguousarray(hi, dtype=np.float64)
    return np.asarray(_disjoint_sweep(lo, hi, order, axis, np.ascontiguousarray(ids, dtype=np.int64)))


@njit(cache=True)
def _node_sweep(
    points: FloatArray,
    order: IntArray,
    coord: FloatArray,
    lo: FloatArray,
    hi: FloatArray,
    axis: int,
    box_facet: IntArray,
    n_facets: int,
    incidence: IntArray,
) -> IntArray:
    nb = lo.shape[0]
    out = np.empty((4 * nb + 16, 2), dtype=np.int64)
    count = 0
    n_inc = incidence.shape[0]
    for t in range(nb):
        start = _bisect(coord, lo[t, axis], False)
        end = _bisect(coord, hi[t, axis], True)
        for a in range(start, end):
            p = order[a]
            inside = True
            for c in range(3):
                if not (lo[t, c] <= points[p, c] <= hi[t, c]):  # NaN: not inside
                    inside = False
                    break
            if not inside:
                continue
            key = p * n_facets + box_facet[t]
            k = _bisect(incidence, key, False)
            if k < n_inc and incidence[k] == key:
                continue
            if count == out.shape[0]:
                out = _grow(out)
            out[count, 0], out[count, 1] = p, t
            count += 1
    return out[:count]


def node_box_pairs(
    points: FloatArray, lo: FloatArray, hi: FloatArray, box_facet: IntArray, n_facets: int, incidence: IntArray
) -> tuple[IntArray, IntArray]:
    """(node, box) pairs with the point (N, 3) mm inside the closed box (B, 3) ``[lo, hi]`` and
    ``node * n_facets + box_facet[box]`` not in the sorted ``incidence`` keys. Returns node ids (Q,)
    and box ids (Q,), int, in no particular order."""
    if points.shape[0] == 0 or lo.shape[0] == 0:
        return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
    axis = int(np.argmax(np.ptp(points, axis=0)))
    order = np.argsort(points[:, axis], kind="stable").astype(np.int64)
    coord = np.ascontiguousarray(points[order, axis])
    points, lo, hi = np.ascontiguousarray(points), np.ascontiguousarray(lo), np.ascontiguousarray(hi)
    facet, keys = np.ascontiguousarray(box_facet, dtype=np.int64), np.ascontiguousarray(incidence, dtype=np.int64)
    out = _node_sweep(points, order, coord, lo, hi, axis, facet, int(n_facets), keys)
    return out[:, 0].copy(), out[:, 1].copy()


@njit(cache=True)
def _turned_move(x: FloatArray, move: FloatArray, pair: IntArray, first: int, cos_t: float, sin_t: float) -> float:
    """Largest relative move (along any axis, mm) of a node of the pair's first side against one of the other
    side once the turn (cos_t, sin_t) about the z axis of both sides is taken out."""
    rel = 0.0
    for i in range(first):
        for j in range(first, 4):
            a, b = pair[i], pair[j]
            dx, dy = x[a, 0] - x[b, 0], x[a, 1] - x[b, 1]
            rel = max(rel, abs(move[a, 0] - move[b, 0] - ((cos_t - 1.0) * dx - sin_t * dy)))
            rel = max(rel, abs(move[a, 1] - move[b, 1] - (sin_t * dx + (cos_t - 1.0) * dy)))
            rel = max(rel, abs(move[a, 2] - move[b, 2]))
    return rel


@njit(cache=True)
def _widen_margin(
    x: FloatArray,
    move: FloatArray,
    cos_t: FloatArray,
    sin_t: FloatArray,
    pairs: IntArray,
    first: int,
    entry: FloatArray,
    above: float,
    upto: float,
    margin: float,
    full: float,
) -> float:
    """``margin`` raised to twice the relative move (at most ``full``) of each pair with ``above < entry <= upto``
    (:func:`least_margin`)."""
    for q in range(pairs.shape[0]):
        if margin >= full:
            break
        if not (above < entry[q] <= upto):
            continue
        pair = pairs[q]
        least = _turned_move(x, move, pair, first, 1.0, 0.0)
        for k in range(4):
            if 2.0 * least <= margin:  # this pair does not grow the margin
                break
            least = min(least, _turned_move(x, move, pair, first, cos_t[pair[k]], sin_t[pair[k]]))
        if 2.0 * least > margin:
            margin = min(full, 2.0 * least)
    return margin


@njit(cache=True)
def least_margin(
    x: FloatArray,
    move: FloatArray,
    turn: FloatArray,
    node_pairs: IntArray,
    node_entry: FloatArray,
    edge_pairs: IntArray,
    edge_entry: FloatArray,
    floor: float,
    full: float,
) -> float:
    """The contact margin of an increment, mm: the least m in [floor, full] that is at least twice the
    relative move of every pair whose boxes are at most m apart (``node_entry`` (Q,), ``edge_entry`` (R,) mm,
    :func:`keyed_separation`), or ``full``.

    A pair's relative move is the largest (along any axis, mm) of a node of its first side (the node of a
    node-triangle row of ``node_pairs`` (Q, 4), the first edge of an edge row of ``edge_pairs`` (R, 4)) against a
    node of its other side when the nodes at ``x`` (N, 3) mm move by ``move`` (N, 3) mm, less a turn common to
    both sides about the z axis (which closes no gap): the least over no turn and the turn ``turn`` (N,) rad of
    each of its four nodes. The margin is found from below by passes over the pairs: each takes up the pairs
    the last one brought within the margin (the first: those within ``floor``) and stops when no pair grows it,
    so every pair is measured at most once (the paths' margins took at most five passes)."""
    cos_t, sin_t = np.empty(turn.shape[0]), np.empty(turn.shape[0])
    for i in range(turn.shape[0]):
        cos_t[i], sin_t[i] = math.cos(turn[i]), math.sin(turn[i])
    margin, above = min(floor, full), -math.inf
    while margin < full:
        upto = margin
        margin = _widen_margin(x, move, cos_t, sin_t, node_pairs, 1, node_entry, above, upto, margin, full)
        margin = _widen_margin(x, move, cos_t, sin_t, edge_pairs, 2, edge_entry, above, upto, margin, full)
        if margin == upto:
            break
        above = upto
    return margin


@njit(cache=True)
def keyed_separation(
    alo: FloatArray, ahi: FloatArray, blo: FloatArray, bhi: FloatArray, keys: IntArray, base: int
) -> FloatArray:
    """(Q,) the largest separation (mm) along an axis of closed box ``a = key // base`` of (A, 3) ``[alo, ahi]``
    and box ``b = key % base`` of (B, 3) ``[blo, bhi]`` for each candidate key (Q,), negative where they overlap:
    the boxes overlap once grown by that much in all (one of them grown by all of it, or each by half)."""
    out = np.empty(keys.shape[0])
    for q in range(keys.shape[0]):
        i, j = keys[q] // base, keys[q] % base
        gap = -math.inf
        for c in range(3):
            gap = max(gap, alo[i, c] - bhi[j, c], blo[j, c] - ahi[i, c])
        out[q] = gap
    return out


@njit(cache=True)
def _counting_order(digit: IntArray, order: IntArray, size: int) -> IntArray:
    """``order`` (Q,) stably re-sorted by ``digit[order]`` (values in [0, size)): a counting sort."""
    start = np.zeros(size + 1, dtype=np.int64)
    for q in range(digit.shape[0]):
        start[digit[q] + 1] += 1
    for i in range(size):
        start[i + 1] += start[i]
    out = np.empty(order.shape[0], dtype=np.int64)
    for q in order:
        out[start[digit[q]]] = q
        start[digit[q]] += 1
    return out


@njit(cache=True)
def keyed_rows(
    first: IntArray, second: IntArray, base: int, first_rows: IntArray, second_rows: IntArray
) -> tuple[IntArray, IntArray]:
    """Keys ``first * base + second`` (Q,) int of distinct pairs (first (Q,) in [0, F), second (Q,) in [0, base)),
    sorted, and each pair's row in that order: ``first_rows[first]`` (F, a) then ``second_rows[second]`` (G, b),
    (Q, a + b) int (the candidate lists of :meth:`.active.ContactGeometry.candidate_lists`). Sorted by two stable
    counting sorts (least significant digit first: by ``second``, then by ``first``), O(Q + F + base)."""
    by_second = _counting_order(second, np.arange(second.shape[0]), base)
    order = _counting_order(first, by_second, first_rows.shape[0])
    a, b = first_rows.shape[1], second_rows.shape[1]
    keys = np.empty(first.shape[0], dtype=np.int64)
    rows = np.empty((first.shape[0], a + b), dtype=np.int64)
    for k in range(order.shape[0]):
        q = order[k]
        keys[k] = first[q] * base + second[q]
        for c in range(a):
            rows[k, c] = first_rows[first[q], c]
        for c in range(b):
            rows[k, a + c] = second_rows[second[q], c]
    return keys, rows


aot.install(globals(), "contact.sweep")  # the ahead-of-time module's entries, when built from these sources
