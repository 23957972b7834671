"""Compiled (numba ``@njit(cache=True)``) contact pair laws, node-triangle and edge-edge.

Each kernel implements, pair by pair with plain float arithmetic, one law of :mod:`.laws` (its module
docstring has the equations) the way its numpy reference in the tests (``tests/contact_reference.py``)
does: the six invariants ``y = (D, A, B, C, E, F)`` of the edge variables ``v = (r, e1, e2)`` and their
Jacobian ``J = dy/dv`` (6, 9), the reduced derivatives ``U_y``, ``U_yy`` by the chain and quotient
rules over the plane coordinates ``q = (g, lambda_b, lambda_c[, sin^2])``, then
``dU/dv = U_y J``, ``d2U/dv2 = J^T U_yy J + sum_k U_y,k d2y_k/dv2`` and the pair dofs through
``v_b = x[plus_b] - x[minus_b]``. The tests check the reference by central differences and each
kernel equal to it to 1e-12 relative on random and near-degenerate (parallel edges) configurations. A
pair without energy (gap above d0, or outside the fades) gets exact zeros without evaluating its
derivatives.

``order`` selects what is filled: 0 the energy (P,), 1 also the gradient (P, 12), 2 also the
Hessian (P, 12, 12); arrays not asked for may be of size 0 in their first axis. Units: mm, N, mJ.
With ``rows`` of size 0 the derivative rows are the pairs' (exact zeros for a pair without energy);
with ``rows`` (P,) the derivatives of the k-th pair with energy go to row k and its index to
``rows[k]`` (the zeros are not written). Each kernel returns the number of pairs with energy.

The ``*_barrier_kernel`` variants are the barrier laws of :mod:`.laws` (``ContactLaw.barrier``:
``U = kappa W b(g + (1 - W) d0)``, W from the outer fades ``S_out``): a pair whose shifted gap is at or
below zero in its footprint
has energy +inf and zero derivatives (the line search rejects such a point).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from origami_spring.solver import aot
from origami_spring.solver.aot import njit

__all__ = ["edge_edge_barrier_kernel", "edge_edge_kernel", "node_triangle_barrier_kernel", "node_triangle_kernel"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
BoolArray = NDArray[np.bool_]
Vec3 = tuple[float, float, float]
#: The work arrays of :func:`_chain_out`: U_y, U_yy, dU/dv, d2U/dv2, U_yy J (:func:`_work`).
Chain = tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]

#: Dof blocks of v = (r, e1, e2) = x[plus] - x[minus]: node-triangle (p, a, b, c) -> (p - a, b - a, c - a).
NODE_TRIANGLE_PLUS = np.array([0, 2, 3], dtype=np.int64)
NODE_TRIANGLE_MINUS = np.array([1, 1, 1], dtype=np.int64)
#: Edge-edge (p0, p1, q0, q1) -> (p0 - q0, p0 - p1, q1 - q0).
EDGE_EDGE_PLUS = np.array([0, 0, 3], dtype=np.int64)
EDGE_EDGE_MINUS = np.array([2, 1, 2], dtype=np.int64)


@njit(cache=True)
def _fade_argument(lam: float, delta: float) -> float:
    """(l + delta) / (2 delta): the smootherstep's argument of S(l); S and its derivatives are 0 at or below 0."""
    return (lam + delta) / (2.0 * delta)


@njit(cache=True)
def _flat(lam: float, delta: float) -> bool:
    """True where S(l) and its derivatives are 0 (at or below l = -delta)."""
    return _fade_argument(lam, delta) <= 0.0


@njit(cache=True)
def _fade(lam: float, delta: float, out: FloatArray) -> None:
    """out = (S, S', S'') of S(l) = smootherstep((l + delta) / (2 delta)) clamped to [0, 1]."""
    u = _fade_argument(lam, delta)
    if u <= 0.0:
        out[0], out[1], out[2] = 0.0, 0.0, 0.0
    elif u >= 1.0:
        out[0], out[1], out[2] = 1.0, 0.0, 0.0
    else:
        w = 2.0 * delta
        out[0] = u**3 * (10.0 - 15.0 * u + 6.0 * u**2)
        out[1] = 30.0 * u**2 * (1.0 - u) ** 2 / w
        out[2] = 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u) / (w * w)


@njit(cache=True)
def _penalty_value(g: float, d0: float) -> float:
    """phi(g) = (d0 - g)^3 / (3 d0) below d0, else 0 (mm^2)."""
    r = d0 - g
    if r < 0.0:
        r = 0.0
    return r**3 / (3.0 * d0)


@njit(cache=True)
def _penalty(g: float, d0: float, out: FloatArray) -> None:
    """out = (phi, phi', phi'') of phi(g) = (d0 - g)^3 / (3 d0) below d0, else 0."""
    r = d0 - g
    if r < 0.0:
        r = 0.0
    out[0] = _penalty_value(g, d0)
    out[1] = -(r**2) / d0
    out[2] = 2.0 * r / d0


@njit(cache=True)
def _barrier(g: float, d0: float, out: FloatArray) -> bool:
    """out = (b, b', b'') of b(g) = -(g - d0)^2 ln(g / d0) on (0, d0), else 0; returns False (out zero)
    at or below zero gap, where b is +inf."""
    if g <= 0.0:
        out[0], out[1], out[2] = 0.0, 0.0, 0.0
        return False
    if g >= d0:
        out[0], out[1], out[2] = 0.0, 0.0, 0.0
        return True
    u = g - d0
    lg = math.log(g / d0)
    out[0] = -u * u * lg
    out[1] = -2.0 * u * lg - u * u / g
    out[2] = -2.0 * lg - 4.0 * u / g + u * u / (g * g)
    return True


@njit(cache=True)
def _edge_variables(x: FloatArray, pair: IntArray, plus: IntArray, minus: IntArray, v: FloatArray) -> None:
    """v (3, 3) rows r, e1, e2 of one pair."""
    for b in range(3):
        for c in range(3):
            v[b, c] = x[pair[plus[b]], c] - x[pair[minus[b]], c]


@njit(cache=True)
def _invariant_values(v: FloatArray, y: FloatArray, full: bool) -> None:
    """y (9,) from v (3, 3) = (r, e1, e2): the six invariants, then (|n|^2, N_b, N_c) = (AB - C^2, EB - CF,
    AF - EC) by the Binet-Cauchy identity, from cross products: n.n, n.(r x e2), n.(e1 x r) (n = e1 x e2;
    no cancellation of near-parallel edges). Without ``full`` only y[0], y[1], y[2] and y[6] (the same
    arithmetic), enough for the gap and the angle of a pair, the tests most pairs of an active set fail."""
    r0, r1, r2 = v[0, 0], v[0, 1], v[0, 2]
    a0, a1, a2 = v[1, 0], v[1, 1], v[1, 2]
    b0, b1, b2 = v[2, 0], v[2, 1], v[2, 2]
    n0, n1, n2 = a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0
    y[0] = r0 * n0 + r1 * n1 + r2 * n2
    y[1] = a0 * a0 + a1 * a1 + a2 * a2
    y[2] = b0 * b0 + b1 * b1 + b2 * b2
    y[6] = n0 * n0 + n1 * n1 + n2 * n2
    if not full:
        return
    y[3] = a0 * b0 + a1 * b1 + a2 * b2
    y[4] = r0 * a0 + r1 * a1 + r2 * a2
    y[5] = r0 * b0 + r1 * b1 + r2 * b2
    y[7] = n0 * (r1 * b2 - r2 * b1) + n1 * (r2 * b0 - r0 * b2) + n2 * (r0 * b1 - r1 * b0)
    y[8] = n0 * (a1 * r2 - a2 * r1) + n1 * (a2 * r0 - a0 * r2) + n2 * (a0 * r1 - a1 * r0)


@njit(cache=True)
def _invariants(v: FloatArray, y: FloatArray, jac: FloatArray) -> None:
    """y (9,) (:func:`_invariant_values`) and J = dy[:6]/dv (6, 9) from v (3, 3) = (r, e1, e2)."""
    _invariant_values(v, y, True)
    r0, r1, r2 = v[0, 0], v[0, 1], v[0, 2]
    a0, a1, a2 = v[1, 0], v[1, 1], v[1, 2]
    b0, b1, b2 = v[2, 0], v[2, 1], v[2, 2]
    n0, n1, n2 = a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0
    jac[:, :] = 0.0
    jac[0, 0], jac[0, 1], jac[0, 2] = n0, n1, n2
    jac[0, 3], jac[0, 4], jac[0, 5] = b1 * r2 - b2 * r1, b2 * r0 - b0 * r2, b0 * r1 - b1 * r0  # e2 x r
    jac[0, 6], jac[0, 7], jac[0, 8] = r1 * a2 - r2 * a1, r2 * a0 - r0 * a2, r0 * a1 - r1 * a0  # r x e1
    for c in range(3):
        jac[1, 3 + c] = 2.0 * v[1, c]
        jac[2, 6 + c] = 2.0 * v[2, c]
        jac[3, 3 + c] = v[2, c]
        jac[3, 6 + c] = v[1, c]
        jac[4, c] = v[1, c]
        jac[4, 3 + c] = v[0, c]
        jac[5, c] = v[2, c]
        jac[5, 6 + c] = v[0, c]


@njit(cache=True)
def _gap(y: FloatArray, side: float) -> float:
    """The gap g of :func:`_plane_values` alone (same arithmetic)."""
    return side * y[0] * math.sqrt(1.0 / y[6])


@njit(cache=True)
def _pair_vectors(
    x: FloatArray, pairs: IntArray, b: int, plus: IntArray, minus: IntArray
) -> tuple[Vec3, Vec3, Vec3, Vec3, float]:
    """r, e1, e2 of pair ``b`` (the rows of :func:`_edge_variables`) as scalars, n = e1 x e2 and |n|^2."""
    p0, p1, p2 = pairs[b, plus[0]], pairs[b, plus[1]], pairs[b, plus[2]]
    m0, m1, m2 = pairs[b, minus[0]], pairs[b, minus[1]], pairs[b, minus[2]]
    r0, r1, r2 = x[p0, 0] - x[m0, 0], x[p0, 1] - x[m0, 1], x[p0, 2] - x[m0, 2]
    a0, a1, a2 = x[p1, 0] - x[m1, 0], x[p1, 1] - x[m1, 1], x[p1, 2] - x[m1, 2]
    b0, b1, b2 = x[p2, 0] - x[m2, 0], x[p2, 1] - x[m2, 1], x[p2, 2] - x[m2, 2]
    n0, n1, n2 = a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0
    return (r0, r1, r2), (a0, a1, a2), (b0, b1, b2), (n0, n1, n2), n0 * n0 + n1 * n1 + n2 * n2


@njit(cache=True)
def _scalar_gap(side: float, r0: float, r1: float, r2: float, n0: float, n1: float, n2: float, nn: float) -> float:
    """The signed gap side (r . n) / |n| (mm) of :func:`_gap`, on scalars (``nn`` = |n|^2 > 0)."""
    return float(side * (r0 * n0 + r1 * n1 + r2 * n2) * math.sqrt(1.0 / nn))


@njit(cache=True)
def _may_touch(
    x: FloatArray,
    pairs: IntArray,
    b: int,
    plus: IntArray,
    minus: IntArray,
    side: float,
    d0: float,
    delta: float,
    parallel: float,
) -> bool:
    """False when pair ``b`` of ``pairs`` (P, 4) has no penalty energy at ``x`` (N, 3) mm and zero derivatives:
    phi(g) = 0 (the gap at or beyond d0), a fade factor flat at zero (lambda_a, lambda_b, lambda_c at or below
    -delta for a node-triangle pair; s, 1 - s, t or 1 - t for an edge pair), or for an edge pair (``parallel``
    >= 0; a node-triangle pair passes -1) sin^2 of its angle at or below ``parallel``. These are the exits of
    the penalty kernels, with the arithmetic of :func:`_edge_variables`, :func:`_invariant_values`,
    :func:`_gap`, :func:`_penalty_value`, :func:`_plane_values` and :func:`_fade_argument` on scalars (so the
    same decisions) and no work arrays: several times faster for the many pairs of an active set far from
    contact."""
    (r0, r1, r2), (a0, a1, a2), (b0, b1, b2), (n0, n1, n2), nn = _pair_vectors(x, pairs, b, plus, minus)
    edge = parallel >= 0.0
    if edge:
        prod = (a0 * a0 + a1 * a1 + a2 * a2) * (b0 * b0 + b1 * b1 + b2 * b2)
        sin2 = nn / prod if prod > 0.0 else 0.0
        if not sin2 > parallel:
            return False
    if _penalty_value(_scalar_gap(side, r0, r1, r2, n0, n1, n2, nn), d0) == 0.0:
        return False
    inv = 1.0 / nn
    lam_b = (n0 * (r1 * b2 - r2 * b1) + n1 * (r2 * b0 - r0 * b2) + n2 * (r0 * b1 - r1 * b0)) * inv
    lam_c = (n0 * (a1 * r2 - a2 * r1) + n1 * (a2 * r0 - a0 * r2) + n2 * (a0 * r1 - a1 * r0)) * inv
    if edge:  # F(s) = S(s) S(1 - s), F(t) likewise
        return not (
            _flat(lam_b, delta) or _flat(1.0 - lam_b, delta) or _flat(lam_c, delta) or _flat(1.0 - lam_c, delta)
        )
    return not (_flat(1.0 - lam_b - lam_c, delta) or _flat(lam_b, delta) or _flat(lam_c, delta))


@njit(cache=True)
def _plane_values(y: FloatArray, side: float, q: FloatArray) -> None:
    """q[0:3] = (g, lambda_b, lambda_c) alone (the values of :func:`_plane`, same arithmetic)."""
    inv = 1.0 / y[6]
    q[0] = side * y[0] * math.sqrt(inv)
    q[1] = y[7] * inv
    q[2] = y[8] * inv


@njit(cache=True)
def _levi(i: int, j: int, k: int) -> float:
    return (i - j) * (j - k) * (k - i) / 2.0


@njit(cache=True)
def _plane(y: FloatArray, side: float, q: FloatArray, qg: FloatArray, qh: FloatArray) -> None:
    """Plane coordinates q[0:3] = (g, lambda_b, lambda_c), their gradients qg[0:3] (6,) and Hessians
    qh[0:3] (6, 6) over y: g = s D / |n|, lambda_b = N_b / |n|^2, lambda_c = N_c / |n|^2 with
    (|n|^2, N_b, N_c) = y[6:9] (:func:`_invariant_values`), by the quotient rule."""
    d, a, b, c, e, f = y[0], y[1], y[2], y[3], y[4], y[5]
    nn, nb, nc = y[6], y[7], y[8]
    g_nn = (0.0, b, a, -2.0 * c, 0.0, 0.0)
    inv = 1.0 / nn
    rs = math.sqrt(inv)
    q[0] = side * d * rs
    gap_d, gap_n = side * rs, -0.5 * side * d * rs * inv
    gap_dn, gap_nn = -0.5 * side * rs * inv, 0.75 * side * d * rs * inv * inv
    for i in range(6):
        qg[0, i] = gap_n * g_nn[i]
        for j in range(6):
            qh[0, i, j] = gap_nn * g_nn[i] * g_nn[j]
    qg[0, 0] += gap_d
    for j in range(6):
        qh[0, 0, j] += gap_dn * g_nn[j]
        qh[0, j, 0] += gap_dn * g_nn[j]
    # H_NN: (1, 2) = (2, 1) = 1, (3, 3) = -2
    qh[0, 1, 2] += gap_n
    qh[0, 2, 1] += gap_n
    qh[0, 3, 3] -= 2.0 * gap_n
    for m in range(2):
        if m == 0:
            num = nb
            g_num = (0.0, 0.0, e, -f, b, -c)
        else:
            num = nc
            g_num = (0.0, f, 0.0, -e, -c, a)
        lam = num * inv
        l_n = -lam * inv
        q[1 + m] = lam
        for i in range(6):
            qg[1 + m, i] = inv * g_num[i] + l_n * g_nn[i]
            for j in range(6):
                qh[1 + m, i, j] = (
                    -inv * inv * (g_num[i] * g_nn[j] + g_nn[i] * g_num[j]) + 2.0 * lam * inv * inv * g_nn[i] * g_nn[j]
                )
        qh[1 + m, 1, 2] += l_n
        qh[1 + m, 2, 1] += l_n
        qh[1 + m, 3, 3] -= 2.0 * l_n
        if m == 0:  # H_NB: (2, 4) = (4, 2) = 1, (3, 5) = (5, 3) = -1
            qh[1, 2, 4] += inv
            qh[1, 4, 2] += inv
            qh[1, 3, 5] -= inv
            qh[1, 5, 3] -= inv
        else:  # H_NC: (1, 5) = (5, 1) = 1, (3, 4) = (4, 3) = -1
            qh[2, 1, 5] += inv
            qh[2, 5, 1] += inv
            qh[2, 3, 4] -= inv
            qh[2, 4, 3] -= inv


@njit(cache=True)
def _work(
    nq: int,
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, Chain]:
    """The work arrays of a kernel with ``nq`` plane coordinates q: v (3, 3), y (9,), J (6, 9), q (nq,), its
    gradients (nq, 6) and Hessians (nq, 6, 6) over y, dU/dq (nq,), d2U/dq2 (nq, nq), and those of
    :func:`_chain_out`: U_y (6,), U_yy (6, 6), dU/dv (9,), d2U/dv2 (9, 9) and U_yy J (6, 9)."""
    chain = (np.empty(6), np.empty((6, 6)), np.empty(9), np.empty((9, 9)), np.empty((6, 9)))
    q, qg, qh = np.empty(nq), np.empty((nq, 6)), np.empty((nq, 6, 6))
    return np.empty((3, 3)), np.empty(9), np.empty((6, 9)), q, qg, qh, np.empty(nq), np.empty((nq, nq)), chain


@njit(cache=True)
def _chain_out(
    b: int,
    v: FloatArray,
    jac: FloatArray,
    f1: FloatArray,
    f2: FloatArray,
    qg: FloatArray,
    qh: FloatArray,
    plus: IntArray,
    minus: IntArray,
    order: int,
    g: FloatArray,
    h: FloatArray,
    chain: Chain,
) -> None:
    """From dU/dq f1 (nq,), d2U/dq2 f2 (nq, nq) and q's derivatives over y: the pair's gradient g[b] (12,)
    and (order 2) Hessian h[b] (12, 12); ``chain`` holds the work arrays u_y, u_yy, gv, hv, uj (:func:`_work`)."""
    nq = f1.shape[0]
    u_y, u_yy, gv, hv, uj = chain
    for i in range(6):
        s = 0.0
        for k in range(nq):
            s += f1[k] * qg[k, i]
        u_y[i] = s
    for i in range(9):
        s = 0.0
        for k in range(6):
            s += u_y[k] * jac[k, i]
        gv[i] = s
    for j in range(12):
        g[b, j] = 0.0
    for blk in range(3):
        for c in range(3):
            g[b, 3 * plus[blk] + c] += gv[3 * blk + c]
            g[b, 3 * minus[blk] + c] -= gv[3 * blk + c]
    if order < 2:
        return
    for i in range(6):
        for j in range(6):
            s = 0.0
            for k in range(nq):
                s += f1[k] * qh[k, i, j]
                for m in range(nq):
                    s += qg[k, i] * f2[k, m] * qg[m, j]
            u_yy[i, j] = s
    # uj = U_yy J (6, 9), then hv = J^T uj (symmetric)
    for k in range(6):
        for j in range(9):
            s = 0.0
            for m in range(6):
                s += u_yy[k, m] * jac[m, j]
            uj[k, j] = s
    for i in range(9):
        for j in range(i, 9):
            s = 0.0
            for k in range(6):
                s += jac[k, i] * uj[k, j]
            hv[i, j] = s
            hv[j, i] = s
    for c in range(3):  # constant Hessians of A = e1.e1, B = e2.e2, C = e1.e2, E = r.e1, F = r.e2
        hv[3 + c, 3 + c] += 2.0 * u_y[1]
        hv[6 + c, 6 + c] += 2.0 * u_y[2]
        hv[3 + c, 6 + c] += u_y[3]
        hv[6 + c, 3 + c] += u_y[3]
        hv[c, 3 + c] += u_y[4]
        hv[3 + c, c] += u_y[4]
        hv[c, 6 + c] += u_y[5]
        hv[6 + c, c] += u_y[5]
    d0 = u_y[0]  # d2D/dv2: D = eps_ijk r_i e1_j e2_k
    for i in range(3):
        for j in range(3):
            for k in range(3):
                eps = _levi(i, j, k)
                if eps == 0.0:
                    continue
                t = d0 * eps
                hv[i, 3 + j] += t * v[2, k]
                hv[3 + j, i] += t * v[2, k]
                hv[i, 6 + k] += t * v[1, j]
                hv[6 + k, i] += t * v[1, j]
                hv[3 + j, 6 + k] += t * v[0, i]
                hv[6 + k, 3 + j] += t * v[0, i]
    for r in range(12):
        for c in range(12):
            h[b, r, c] = 0.0
    for bi in range(3):
        for bj in range(3):
            for ci in range(3):
                for cj in range(3):
                    val = hv[3 * bi + ci, 3 * bj + cj]
                    h[b, 3 * plus[bi] + ci, 3 * plus[bj] + cj] += val
                    h[b, 3 * plus[bi] + ci, 3 * minus[bj] + cj] -= val
                    h[b, 3 * minus[bi] + ci, 3 * plus[bj] + cj] -= val
                    h[b, 3 * minus[bi] + ci, 3 * minus[bj] + cj] += val


@njit(cache=True)
def _sin2_derivatives(y: FloatArray, qg: FloatArray, qh: FloatArray) -> None:
    """Gradient qg[3] (6,) and Hessian qh[3] (6, 6) of sin^2 = (a b - c^2) / (a b) in the invariants
    y (a = y[1], b = y[2], c = y[3]) of an edge pair."""
    a_, b_, c_ = y[1], y[2], y[3]
    nn, hh = y[6], 1.0 / (a_ * b_)
    g_nn = (0.0, b_, a_, -2.0 * c_, 0.0, 0.0)
    g_h = (0.0, -hh / a_, -hh / b_, 0.0, 0.0, 0.0)
    for i in range(6):
        qg[3, i] = hh * g_nn[i] + nn * g_h[i]
        for j in range(6):
            qh[3, i, j] = g_nn[i] * g_h[j] + g_h[i] * g_nn[j]
    qh[3, 1, 2] += hh + nn * hh * hh
    qh[3, 2, 1] += hh + nn * hh * hh
    qh[3, 3, 3] -= 2.0 * hh
    qh[3, 1, 1] += nn * 2.0 * hh / a_**2
    qh[3, 2, 2] += nn * 2.0 * hh / b_**2


@njit(cache=True)
def _product_rule(va: FloatArray, first: int, count: int, scale: float, f1: FloatArray, f2: FloatArray) -> None:
    """First (count,) and second (count, count) derivatives, times ``scale``, of the product of the
    factors ``va[first : first + count, 0]`` with respect to each factor's own variable (each factor's
    derivatives are ``va[k, 1]``, ``va[k, 2]``)."""
    for i in range(count):
        rest = 1.0
        for k in range(count):
            if k != i:
                rest *= va[first + k, 0]
        f1[i] = scale * va[first + i, 1] * rest
        f2[i, i] = scale * va[first + i, 2] * rest
        for j in range(i + 1, count):
            rest_ij = 1.0
            for k in range(count):
                if k != i and k != j:
                    rest_ij *= va[first + k, 0]
            f2[i, j] = scale * va[first + i, 1] * va[first + j, 1] * rest_ij
            f2[j, i] = f2[i, j]


@njit(cache=True)
def _any_flat(va: FloatArray) -> bool:
    """True when a factor of rows 1-3 of ``va`` (value, first, second derivative) is flat at zero (value and
    slope 0: outside its fade, where it and its derivatives vanish, so the pair's gradient and Hessian do)."""
    for i in range(1, 4):
        if va[i, 0] == 0.0 and va[i, 1] == 0.0:
            return True
    return False


@njit(cache=True)
def _output_row(b: int, count: int, dense: bool, rows: IntArray) -> int:
    """The row that pair ``b``'s energy and derivatives go to: ``b`` itself when ``dense``, else the next
    compact row ``count``, whose pair is recorded in ``rows``."""
    if dense:
        return b
    rows[count] = b
    return count


@njit(cache=True)
def _zero_pair(b: int, order: int, dense: bool, g: FloatArray, h: FloatArray) -> None:
    """Exact zeros in pair ``b``'s gradient and (order 2) Hessian rows when the rows are the pairs' (``dense``)."""
    if not dense:
        return
    if order >= 1:
        for j in range(12):
            g[b, j] = 0.0
    if order >= 2:
        for r in range(12):
            for c in range(12):
                h[b, r, c] = 0.0


@njit(cache=True)
def _triangle_weight(
    q: FloatArray,
    shift: float,
    half: float,
    fa: FloatArray,
    fb: FloatArray,
    fc: FloatArray,
    w1: FloatArray,
    w2: FloatArray,
) -> float:
    """W = S(lambda_a + shift) S(lambda_b + shift) S(lambda_c + shift) of the fades S of half-width ``half``
    (each fade's (S, S', S'') in fa, fb, fc) at the plane coordinates q, and its derivatives over
    (lambda_b, lambda_c) into w1 (2,) and w2 (2, 2) (lambda_a = 1 - lambda_b - lambda_c)."""
    _fade(1.0 - q[1] - q[2] + shift, half, fa)
    _fade(q[1] + shift, half, fb)
    _fade(q[2] + shift, half, fc)
    sa, sa1, sa2 = fa[0], fa[1], fa[2]
    sb, sb1, sb2 = fb[0], fb[1], fb[2]
    sc, sc1, sc2 = fc[0], fc[1], fc[2]
    w1[0] = (sa * sb1 - sa1 * sb) * sc
    w1[1] = (sa * sc1 - sa1 * sc) * sb
    w2[0, 0] = (sa2 * sb - 2.0 * sa1 * sb1 + sa * sb2) * sc
    w2[1, 1] = (sa2 * sc - 2.0 * sa1 * sc1 + sa * sc2) * sb
    w2[0, 1] = sa2 * sb * sc - sa1 * sb * sc1 - sa1 * sb1 * sc + sa * sb1 * sc1
    w2[1, 0] = w2[0, 1]
    return sa * sb * sc


@njit(cache=True)
def _inside_gap(
    x: FloatArray, pairs: IntArray, side: FloatArray, plus: IntArray, minus: IntArray, d0: float
) -> BoolArray:
    """(P,) False where a pair's gap is at or beyond d0 (phi(g) = 0): the gap test of :func:`_may_touch`, with
    its arithmetic, in a loop with one predictable branch. Most pairs of an active set fail it (98 % of IOS-8's
    edge pairs at n = 8), and this loop takes a fifth of the time of :func:`_may_touch` per pair."""
    keep = np.empty(pairs.shape[0], dtype=np.bool_)
    for b in range(pairs.shape[0]):
        (r0, r1, r2), _, _, (n0, n1, n2), nn = _pair_vectors(x, pairs, b, plus, minus)
        if nn > 0.0:
            keep[b] = _penalty_value(_scalar_gap(side[b], r0, r1, r2, n0, n1, n2, nn), d0) != 0.0
        else:  # parallel edges, a degenerate triangle or not finite: _may_touch decides
            keep[b] = True
    return keep


@njit(cache=True)
def _touching(
    x: FloatArray,
    pairs: IntArray,
    side: FloatArray,
    plus: IntArray,
    minus: IntArray,
    d0: float,
    delta: float,
    parallel: float,
    order: int,
    dense: bool,
    e: FloatArray,
    g: FloatArray,
    h: FloatArray,
) -> IntArray:
    """The pairs (sorted indices) that pass :func:`_may_touch`; the others get zero energy (and exact zeros in
    their derivative rows when ``dense``). One tight loop before the kernels' work on the pairs left."""
    out = np.empty(pairs.shape[0], dtype=np.int64)
    count = 0
    inside = _inside_gap(x, pairs, side, plus, minus, d0)
    for b in range(pairs.shape[0]):
        if inside[b] and _may_touch(x, pairs, b, plus, minus, side[b], d0, delta, parallel):
            out[count] = b
            count += 1
        else:
            e[b] = 0.0
            _zero_pair(b, order, dense, g, h)
    return out[:count]


@njit(cache=True)
def _edge_weights(
    q: FloatArray, shift: float, half: float, parallel: float, s_l: FloatArray, s_r: FloatArray, va: FloatArray
) -> None:
    """Rows 1-3 of ``va`` (value, derivative, second derivative): F(s), F(t) with F(l) = S(l + shift)
    S(1 - l + shift) of the fades S of half-width ``half`` (s_l, s_r work arrays), and P(sin^2) (q[3])."""
    for m in range(2):
        _fade(q[1 + m] + shift, half, s_l)
        _fade(1.0 - q[1 + m] + shift, half, s_r)
        va[1 + m, 0] = s_l[0] * s_r[0]
        va[1 + m, 1] = s_l[1] * s_r[0] - s_l[0] * s_r[1]
        va[1 + m, 2] = s_l[2] * s_r[0] - 2.0 * s_l[1] * s_r[1] + s_l[0] * s_r[2]
    _fade(q[3] - 1.5 * parallel, 0.5 * parallel, va[3])


@njit(cache=True)
def node_triangle_kernel(
    x: FloatArray,
    pairs: IntArray,
    side: FloatArray,
    d0: float,
    kappa: float,
    delta: float,
    order: int,
    e: FloatArray,
    g: FloatArray,
    h: FloatArray,
    rows: IntArray,
) -> int:
    """Node-triangle penalty ``U = kappa S(la) S(lb) S(lc) phi(g)`` of pairs (P, 4) = (p, a, b, c) with
    sides (P,) +-1 (:mod:`.laws`, "node-triangle"): energy (P,) mJ, gradient (P, 12) N, Hessian
    (P, 12, 12) N/mm."""
    v, y, jac, q, qg, qh, f1, f2, chain = _work(3)
    fa, fb, fc, ph = np.empty(3), np.empty(3), np.empty(3), np.empty(3)
    w1, w2 = np.empty(2), np.empty((2, 2))
    dense, count = rows.shape[0] == 0, 0
    # the pairs without energy (gap at or beyond d0, a fade flat at zero) get their zeros first (_touching)
    touching = _touching(
        x, pairs, side, NODE_TRIANGLE_PLUS, NODE_TRIANGLE_MINUS, d0, delta, -1.0, order, dense, e, g, h
    )
    for b in touching:
        _edge_variables(x, pairs[b], NODE_TRIANGLE_PLUS, NODE_TRIANGLE_MINUS, v)
        _invariant_values(v, y, True)
        _penalty(_gap(y, side[b]), d0, ph)
        _plane_values(y, side[b], q)
        w = _triangle_weight(q, 0.0, delta, fa, fb, fc, w1, w2)
        e[b] = kappa * w * ph[0]
        if order < 1:
            continue
        if (fa[0] == 0.0 and fa[1] == 0.0) or (fb[0] == 0.0 and fb[1] == 0.0) or (fc[0] == 0.0 and fc[1] == 0.0):
            _zero_pair(b, order, dense, g, h)
            continue
        _invariants(v, y, jac)
        _plane(y, side[b], q, qg, qh)
        f1[0], f2[0, 0] = kappa * w * ph[1], kappa * w * ph[2]
        for i in range(2):
            f1[1 + i] = kappa * w1[i] * ph[0]
            f2[0, 1 + i] = kappa * w1[i] * ph[1]
            f2[1 + i, 0] = f2[0, 1 + i]
            for j in range(2):
                f2[1 + i, 1 + j] = kappa * w2[i, j] * ph[0]
        out = _output_row(b, count, dense, rows)
        _chain_out(out, v, jac, f1, f2, qg, qh, NODE_TRIANGLE_PLUS, NODE_TRIANGLE_MINUS, order, g, h, chain)
        count += 1
    return count


@njit(cache=True)
def _barrier_reduced(
    w: float,
    w1: FloatArray,
    w2: FloatArray,
    m: int,
    bb: FloatArray,
    kappa: float,
    d0: float,
    f1: FloatArray,
    f2: FloatArray,
) -> None:
    """dU/dq f1 (1 + m,) and d2U/dq2 f2 (1 + m, 1 + m) of ``U = kappa W b(h)``, ``h = g + (1 - W) d0`` from W,
    its derivatives w1 (m,), w2 (m, m) in the fade parameters and bb = (b, b', b'') at h, over q = (g, l_1 ...
    l_m): U_g = kappa W b', U_l = kappa W_l (b - d0 W b'), U_gg = kappa W b'', U_gl = kappa W_l (b' - d0 W b''),
    U_lm = kappa [W_lm (b - d0 W b') - 2 d0 W_l W_m b' + d0^2 W W_l W_m b'']."""
    b0, b1, b2 = bb[0], bb[1], bb[2]
    f1[0] = kappa * w * b1
    f2[0, 0] = kappa * w * b2
    for i in range(m):
        f1[1 + i] = kappa * w1[i] * (b0 - d0 * w * b1)
        f2[0, 1 + i] = kappa * w1[i] * (b1 - d0 * w * b2)
        f2[1 + i, 0] = f2[0, 1 + i]
        for j in range(m):
            ww = w1[i] * w1[j]
            f2[1 + i, 1 + j] = kappa * (w2[i, j] * (b0 - d0 * w * b1) - 2.0 * d0 * ww * b1 + d0 * d0 * ww * w * b2)


@njit(cache=True)
def node_triangle_barrier_kernel(
    x: FloatArray,
    pairs: IntArray,
    side: FloatArray,
    d0: float,
    kappa: float,
    delta: float,
    order: int,
    e: FloatArray,
    g: FloatArray,
    h: FloatArray,
    rows: IntArray,
) -> int:
    """Node-triangle barrier ``U = kappa W b(g + (1 - W) d0)``, ``W = S(la) S(lb) S(lc)`` of pairs (P, 4) =
    (p, a, b, c) with sides (P,) +-1 (``ContactLaw.barrier``, :mod:`.laws`):
    energy (P,) mJ (+inf where W > 0 and the shifted gap is <= 0), gradient (P, 12) N, Hessian
    (P, 12, 12) N/mm."""
    v, y, jac, q, qg, qh, f1, f2, chain = _work(3)
    fa, fb, fc, bb = np.empty(3), np.empty(3), np.empty(3), np.empty(3)
    w1, w2 = np.empty(2), np.empty((2, 2))
    dense, count = rows.shape[0] == 0, 0
    for b in range(pairs.shape[0]):
        _edge_variables(x, pairs[b], NODE_TRIANGLE_PLUS, NODE_TRIANGLE_MINUS, v)
        _invariants(v, y, jac)
        _plane(y, side[b], q, qg, qh)
        hd = 0.5 * delta  # S_out(l) = S(l + delta / 2) of half-width delta / 2
        w = _triangle_weight(q, hd, hd, fa, fb, fc, w1, w2)
        alive = _barrier(q[0] + (1.0 - w) * d0, d0, bb)
        e[b] = kappa * w * bb[0]
        if not alive and w > 0.0:
            e[b] = math.inf
        if order < 1:
            continue
        if bb[0] == 0.0 and bb[1] == 0.0 and bb[2] == 0.0:
            _zero_pair(b, order, dense, g, h)
            continue
        _barrier_reduced(w, w1, w2, 2, bb, kappa, d0, f1, f2)
        out = _output_row(b, count, dense, rows)
        _chain_out(out, v, jac, f1, f2, qg, qh, NODE_TRIANGLE_PLUS, NODE_TRIANGLE_MINUS, order, g, h, chain)
        count += 1
    return count


@njit(cache=True)
def edge_edge_kernel(
    x: FloatArray,
    pairs: IntArray,
    side: FloatArray,
    d0: float,
    kappa: float,
    delta: float,
    parallel: float,
    order: int,
    e: FloatArray,
    g: FloatArray,
    h: FloatArray,
    rows: IntArray,
) -> int:
    """Edge-edge penalty ``U = kappa phi(g) F(s) F(t) P(sin^2)`` of pairs (P, 4) = (p0, p1, q0, q1) with
    sides (P,) +-1 (:mod:`.laws`, "edge-edge"): energy (P,) mJ, gradient (P, 12) N,
    Hessian (P, 12, 12) N/mm. Pairs at or below the parallel fade are exact zeros."""
    v, y, jac, q, qg, qh, f1, f2, chain = _work(4)
    va = np.empty((4, 3))
    s_l, s_r = np.empty(3), np.empty(3)
    dense, count = rows.shape[0] == 0, 0
    # the pairs without energy (parallel, gap at or beyond d0, a fade flat at zero) get their zeros first
    touching = _touching(x, pairs, side, EDGE_EDGE_PLUS, EDGE_EDGE_MINUS, d0, delta, parallel, order, dense, e, g, h)
    for b in touching:
        _edge_variables(x, pairs[b], EDGE_EDGE_PLUS, EDGE_EDGE_MINUS, v)
        _invariant_values(v, y, True)
        prod = y[1] * y[2]
        sin2 = y[6] / prod if prod > 0.0 else 0.0
        _penalty(_gap(y, side[b]), d0, va[0])
        _plane_values(y, side[b], q)
        q[3] = sin2
        _edge_weights(q, 0.0, delta, parallel, s_l, s_r, va)
        prod_all = va[0, 0] * va[1, 0] * va[2, 0] * va[3, 0]
        e[b] = kappa * prod_all
        if order < 1:
            continue
        if _any_flat(va):
            _zero_pair(b, order, dense, g, h)
            continue
        _invariants(v, y, jac)
        _plane(y, side[b], q, qg, qh)
        _sin2_derivatives(y, qg, qh)
        _product_rule(va, 0, 4, kappa, f1, f2)
        out = _output_row(b, count, dense, rows)
        _chain_out(out, v, jac, f1, f2, qg, qh, EDGE_EDGE_PLUS, EDGE_EDGE_MINUS, order, g, h, chain)
        count += 1
    return count


@njit(cache=True)
def edge_edge_barrier_kernel(
    x: FloatArray,
    pairs: IntArray,
    side: FloatArray,
    d0: float,
    kappa: float,
    delta: float,
    parallel: float,
    order: int,
    e: FloatArray,
    g: FloatArray,
    h: FloatArray,
    rows: IntArray,
) -> int:
    """Edge-edge barrier ``U = kappa W b(g + (1 - W) d0)``, ``W = F(s) F(t) P(sin^2)`` (``ContactLaw.barrier``,
    :mod:`.laws`): energy (P,) mJ (+inf where W > 0 and the shifted gap is
    <= 0), gradient (P, 12) N, Hessian (P, 12, 12) N/mm. Pairs at or below the parallel fade are exact
    zeros."""
    v, y, jac, q, qg, qh, f1, f2, chain = _work(4)
    va = np.empty((4, 3))
    s_l, s_r = np.empty(3), np.empty(3)
    w1, w2, bb = np.empty(3), np.empty((3, 3)), np.empty(3)
    dense, count = rows.shape[0] == 0, 0
    for b in range(pairs.shape[0]):
        _edge_variables(x, pairs[b], EDGE_EDGE_PLUS, EDGE_EDGE_MINUS, v)
        _invariants(v, y, jac)
        prod = y[1] * y[2]
        sin2 = y[6] / prod if prod > 0.0 else 0.0
        if not sin2 > parallel:
            e[b] = 0.0
            _zero_pair(b, order, dense, g, h)
            continue
        _plane(y, side[b], q, qg, qh)
        q[3] = sin2
        _sin2_derivatives(y, qg, qh)
        _edge_weights(q, 0.5 * delta, 0.5 * delta, parallel, s_l, s_r, va)  # F_out(l) = S_out(l) S_out(1 - l)
        w = va[1, 0] * va[2, 0] * va[3, 0]
        alive = _barrier(q[0] + (1.0 - w) * d0, d0, bb)
        e[b] = kappa * w * bb[0]
        if not alive and w > 0.0:
            e[b] = math.inf
        if order < 1:
            continue
        if bb[0] == 0.0 and bb[1] == 0.0 and bb[2] == 0.0:
            _zero_pair(b, order, dense, g, h)
            continue
        _product_rule(va, 1, 3, 1.0, w1, w2)  # W = F(s) F(t) P(sin^2)
        _barrier_reduced(w, w1, w2, 3, bb, kappa, d0, f1, f2)
        out = _output_row(b, count, dense, rows)
        _chain_out(out, v, jac, f1, f2, qg, qh, EDGE_EDGE_PLUS, EDGE_EDGE_MINUS, order, g, h, chain)
        count += 1
    return count


aot.install(globals(), "contact.kernels")  # the ahead-of-time module's entries, when built from these sources
