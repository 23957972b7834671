"""Compiled narrow phase of the contact active set: the sides and the near filter of candidate pairs.

The loops of :meth:`.active.ContactGeometry.node_near`, :meth:`.active.ContactGeometry.edge_near`,
:func:`.active.node_sides` and :func:`.active.edge_sides`, one pair at a time (``@njit(cache=True)``, no
fast-math), with the arithmetic of their numpy formulation in the same order (dot products summed x, y, z;
cross products as ``a1 b2 - a2 b1``), so every decision is the same (tested equal on paths' states); and the
one-pass merge of sorted pair keys of :func:`.active.merge_pairs`. Units: mm.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from origami_spring.solver import aot
from origami_spring.solver.aot import njit

__all__ = ["edge_near_kernel", "edge_sides_kernel", "merge_kernel", "node_near_kernel", "node_sides_kernel"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
BoolArray = NDArray[np.bool_]


@njit(cache=True)
def _dot(a0: float, a1: float, a2: float, b0: float, b1: float, b2: float) -> float:
    return a0 * b0 + a1 * b1 + a2 * b2


@njit(cache=True)
def _node_plane(x: FloatArray, pair: IntArray) -> tuple[float, ...]:
    """b - a, c - a, p - a and n = (b - a) x (c - a), twelve floats, of a node-triangle pair (p, a, b, c) (4,)."""
    p, ia, ib, ic = pair[0], pair[1], pair[2], pair[3]
    u0, u1, u2 = x[ib, 0] - x[ia, 0], x[ib, 1] - x[ia, 1], x[ib, 2] - x[ia, 2]  # b - a
    v0, v1, v2 = x[ic, 0] - x[ia, 0], x[ic, 1] - x[ia, 1], x[ic, 2] - x[ia, 2]  # c - a
    r0, r1, r2 = x[p, 0] - x[ia, 0], x[p, 1] - x[ia, 1], x[p, 2] - x[ia, 2]  # p - a
    n0, n1, n2 = u1 * v2 - u2 * v1, u2 * v0 - u0 * v2, u0 * v1 - u1 * v0
    return u0, u1, u2, v0, v1, v2, r0, r1, r2, n0, n1, n2


@njit(cache=True)
def node_sides_kernel(x: FloatArray, pairs: IntArray, side: FloatArray) -> None:
    """Side (P,) +-1 (sign of (p - a).((b - a) x (c - a))) of node-triangle pairs (P, 4) = (p, a, b, c) at ``x``
    (N, 3) mm."""
    for q in range(pairs.shape[0]):
        r0, r1, r2, n0, n1, n2 = _node_plane(x, pairs[q])[6:]
        side[q] = -1.0 if _dot(r0, r1, r2, n0, n1, n2) < 0.0 else 1.0


@njit(cache=True)
def merge_kernel(
    previous: IntArray, previous_side: FloatArray, keys: IntArray, side: FloatArray, old: BoolArray, same_side: bool
) -> None:
    """The merge of :func:`.active.merge_pairs` for sorted distinct ``keys`` (Q,) into the sorted distinct
    ``previous`` keys (P,) with their sides (P,): ``old`` (Q,) (True where retaken on entry) stays True where the
    key is in ``previous`` (and, with ``same_side``, its previous side equals ``side``), and there ``side`` (Q,)
    takes the previous side; one pass over both (they are sorted)."""
    j = 0
    for q in range(keys.shape[0]):
        while j < previous.shape[0] and previous[j] < keys[q]:
            j += 1
        found = j < previous.shape[0] and previous[j] == keys[q]
        keep = old[q] and found and (not same_side or previous_side[j] == side[q])
        old[q] = keep
        if keep:
            side[q] = previous_side[j]


@njit(cache=True)
def edge_sides_kernel(x: FloatArray, pairs: IntArray, parallel: float, side: FloatArray, trusted: BoolArray) -> None:
    """Side (P,) +-1 (sign of r.(e1 x e2), r = p0 - q0, e1 = p0 - p1, e2 = q1 - q0) of edge pairs (P, 4) at
    ``x`` (N, 3) mm and ``trusted`` (P,): sin^2 of their angle above ``parallel``."""
    for q in range(pairs.shape[0]):
        p0, p1, q0, q1 = pairs[q, 0], pairs[q, 1], pairs[q, 2], pairs[q, 3]
        u0, u1, u2 = x[p0, 0] - x[p1, 0], x[p0, 1] - x[p1, 1], x[p0, 2] - x[p1, 2]
        v0, v1, v2 = x[q1, 0] - x[q0, 0], x[q1, 1] - x[q0, 1], x[q1, 2] - x[q0, 2]
        n0, n1, n2 = u1 * v2 - u2 * v1, u2 * v0 - u0 * v2, u0 * v1 - u1 * v0
        r0, r1, r2 = x[p0, 0] - x[q0, 0], x[p0, 1] - x[q0, 1], x[p0, 2] - x[q0, 2]
        side[q] = -1.0 if _dot(r0, r1, r2, n0, n1, n2) < 0.0 else 1.0
        sin2 = _dot(n0, n1, n2, n0, n1, n2) / (_dot(u0, u1, u2, u0, u1, u2) * _dot(v0, v1, v2, v0, v1, v2))
        trusted[q] = sin2 > parallel


@njit(cache=True)
def edge_near_kernel(
    x: FloatArray,
    pairs: IntArray,
    side: FloatArray,
    d0: float,
    fade: float,
    parallel: float,
    margin: float,
    out: BoolArray,
) -> None:
    """The near filter of edge pairs (P, 4) with sides (P,) at ``x`` (N, 3) mm into ``out`` (P,), the rule of
    :meth:`.active.ContactGeometry.edge_near`."""
    for q in range(pairs.shape[0]):
        p0, p1, q0, q1 = pairs[q, 0], pairs[q, 1], pairs[q, 2], pairs[q, 3]
        r0, r1, r2 = x[p0, 0] - x[q0, 0], x[p0, 1] - x[q0, 1], x[p0, 2] - x[q0, 2]
        a0, a1, a2 = x[p0, 0] - x[p1, 0], x[p0, 1] - x[p1, 1], x[p0, 2] - x[p1, 2]
        b0, b1, b2 = x[q1, 0] - x[q0, 0], x[q1, 1] - x[q0, 1], x[q1, 2] - x[q0, 2]
        n0, n1, n2 = a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0
        a = _dot(a0, a1, a2, a0, a1, a2)
        b = _dot(b0, b1, b2, b0, b1, b2)
        c = _dot(a0, a1, a2, b0, b1, b2)
        sin2 = (a * b - c * c) / (a * b)
        if not sin2 > 0.5 * parallel:
            out[q] = False
            continue
        if sin2 <= 2.0 * parallel:
            out[q] = True
            continue
        d = _dot(r0, r1, r2, n0, n1, n2)
        e = _dot(r0, r1, r2, a0, a1, a2)
        f = _dot(r0, r1, r2, b0, b1, b2)
        nn = a * b - c * c
        g = side[q] * d / math.sqrt(nn)
        s = (e * b - c * f) / nn
        t = (a * f - e * c) / nn
        reach_s = abs(s - 0.5) <= 0.5 + fade + margin / math.sqrt(a)
        reach_t = abs(t - 0.5) <= 0.5 + fade + margin / math.sqrt(b)
        out[q] = g <= d0 + margin and reach_s and reach_t


@njit(cache=True)
def node_near_kernel(
    x: FloatArray, pairs: IntArray, side: FloatArray, d0: float, fade: float, margin: float, out: BoolArray
) -> None:
    """The near filter of node-triangle pairs (P, 4) with sides (P,) at ``x`` (N, 3) mm into ``out`` (P,), the
    rule of :meth:`.active.ContactGeometry.node_near`."""
    for q in range(pairs.shape[0]):
        ia, ib, ic = pairs[q, 1], pairs[q, 2], pairs[q, 3]
        u0, u1, u2, v0, v1, v2, r0, r1, r2, n0, n1, n2 = _node_plane(x, pairs[q])
        nn = _dot(n0, n1, n2, n0, n1, n2)
        gap = side[q] * _dot(r0, r1, r2, n0, n1, n2) / math.sqrt(nn)
        if not gap <= d0 + margin:
            out[q] = False
            continue
        w0, w1, w2 = r1 * v2 - r2 * v1, r2 * v0 - r0 * v2, r0 * v1 - r1 * v0  # r x (c - a)
        lam_b = _dot(n0, n1, n2, w0, w1, w2) / nn
        w0, w1, w2 = u1 * r2 - u2 * r1, u2 * r0 - u0 * r2, u0 * r1 - u1 * r0  # (b - a) x r
        lam_c = _dot(n0, n1, n2, w0, w1, w2) / nn
        area = math.sqrt(nn)
        ok = True
        for i in range(3):
            if i == 0:  # lambda_a, opposite edge c - b
                lam = 1.0 - lam_b - lam_c
                o0, o1, o2 = x[ic, 0] - x[ib, 0], x[ic, 1] - x[ib, 1], x[ic, 2] - x[ib, 2]
            elif i == 1:  # lambda_b, opposite edge a - c
                lam = lam_b
                o0, o1, o2 = x[ia, 0] - x[ic, 0], x[ia, 1] - x[ic, 1], x[ia, 2] - x[ic, 2]
            else:  # lambda_c, opposite edge b - a
                lam = lam_c
                o0, o1, o2 = u0, u1, u2
            height = area / math.sqrt(_dot(o0, o1, o2, o0, o1, o2))
            if not lam >= -(fade + margin / height):
                ok = False
                break
        out[q] = ok


aot.install(globals(), "contact.narrow")  # the ahead-of-time module's entries, when built from these sources
