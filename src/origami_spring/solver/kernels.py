"""Compiled (numba ``@njit(cache=True)``) element laws and the scatter into the reduced CSR pattern.

Every kernel loops over elements with plain float arithmetic (no Python objects in the loop) and
implements exactly the law of its numpy reference (in the tests: ``element_reference.py`` for bars and
hinges, whose laws :mod:`.elements` states; ``contact_reference.py`` for the pairs of :mod:`.contact.kernels`);
the tests check each kernel equal to its reference to 1e-12 relative on random and near-degenerate
configurations and the references against finite differences. Units: mm, N, mJ = N mm.

``order`` selects what is filled: 0 the energy (P,), 1 also the gradient (P, d), 2 also the
Hessian (P, d, d); arrays not asked for may be of size 0 in their first axis.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from origami_spring.solver import aot
from origami_spring.solver.aot import njit

__all__ = [
    "bar_kernel",
    "block_inverse",
    "block_keys",
    "cylindrical_predict",
    "fill_pattern",
    "hinge_kernel",
    "merge_keys",
    "remap_slots",
    "scatter_system",
    "subset_positions",
    "sum_energy",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

_TWO_PI = 2.0 * math.pi


@njit(cache=True)
def bar_kernel(
    x: FloatArray,
    nodes: IntArray,
    rest: FloatArray,
    ea: FloatArray,
    order: int,
    e: FloatArray,
    g: FloatArray,
    h: FloatArray,
) -> None:
    """Bars ``U = 1/2 (EA/L0)(L - L0)^2`` (Filipov et al. 2017 Eq. 1): energy (B,), gradient (B, 6),
    Hessian (B, 6, 6) ``[[K, -K], [-K, K]]``, ``K = (EA/L0)[u u^T + (1 - L0/L)(I - u u^T)]``."""
    for b in range(nodes.shape[0]):
        i, j = nodes[b, 0], nodes[b, 1]
        d0 = x[j, 0] - x[i, 0]
        d1 = x[j, 1] - x[i, 1]
        d2 = x[j, 2] - x[i, 2]
        length = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
        stiff = ea[b] / rest[b]
        s = length - rest[b]
        e[b] = 0.5 * stiff * s * s
        if order < 1:
            continue
        u = (d0 / length, d1 / length, d2 / length)
        fs = stiff * s
        for c in range(3):
            g[b, c] = -fs * u[c]
            g[b, 3 + c] = fs * u[c]
        if order < 2:
            continue
        ratio = s / length
        for p in range(3):
            for q in range(3):
                uu = u[p] * u[q]
                v = stiff * (uu + ratio * ((1.0 if p == q else 0.0) - uu))
                h[b, p, q] = v
                h[b, 3 + p, 3 + q] = v
                h[b, p, 3 + q] = -v
                h[b, 3 + p, q] = -v


@njit(cache=True)
def _cross(a: FloatArray, b: FloatArray, out: FloatArray) -> None:
    out[0] = a[1] * b[2] - a[2] * b[1]
    out[1] = a[2] * b[0] - a[0] * b[2]
    out[2] = a[0] * b[1] - a[1] * b[0]


@njit(cache=True)
def _dot(a: FloatArray, b: FloatArray) -> float:
    return float(a[0] * b[0] + a[1] * b[1] + a[2] * b[2])


@njit(cache=True)
def _skew_times_map(v: FloatArray, col_plus: int, col_minus: int, sign: float, out: FloatArray) -> None:
    """out (3, 12) += sign * skew(v) @ D, D = [+I at dof block col_plus, -I at col_minus]."""
    # skew(v) = [[0, -v2, v1], [v2, 0, -v0], [-v1, v0, 0]]
    sk = ((0.0, -v[2], v[1]), (v[2], 0.0, -v[0]), (-v[1], v[0], 0.0))
    for r in range(3):
        for c in range(3):
            out[r, 3 * col_plus + c] += sign * sk[r][c]
            out[r, 3 * col_minus + c] -= sign * sk[r][c]


@njit(cache=True)
def _vec_times_map(v: FloatArray, col_plus: int, col_minus: int, scale: float, out: FloatArray) -> None:
    """out (12,) += scale * v^T D, D = [+I at dof block col_plus, -I at col_minus]."""
    for c in range(3):
        out[3 * col_plus + c] += scale * v[c]
        out[3 * col_minus + c] -= scale * v[c]


@njit(cache=True)
def _dihedral(
    x: FloatArray, ijkl: IntArray, rij: FloatArray, rkj: FloatArray, rkl: FloatArray, m: FloatArray, n: FloatArray
) -> float:
    """Dihedral angle (rad, [0, 2 pi)) of the hinge with nodes ``ijkl`` (4,); fills r_ij, r_kj, r_kl, m, n (3,).

    ``theta = atan2((m . r_kl)|r_kj|, m . n) mod 2 pi`` (Liu & Paulino 2017, Eq. 3 in atan2 form).
    """
    ni, nj, nk, nl = ijkl[0], ijkl[1], ijkl[2], ijkl[3]
    for c in range(3):
        rij[c] = x[ni, c] - x[nj, c]
        rkj[c] = x[nk, c] - x[nj, c]
        rkl[c] = x[nk, c] - x[nl, c]
    _cross(rij, rkj, m)
    _cross(rkj, rkl, n)
    theta = math.atan2(_dot(m, rkl) * math.sqrt(_dot(rkj, rkj)), _dot(m, n))
    theta = theta - _TWO_PI * math.floor(theta / _TWO_PI)
    return theta - _TWO_PI if theta >= _TWO_PI else theta


@njit(cache=True)
def hinge_kernel(
    x: FloatArray,
    nodes: IntArray,
    rest_angle: FloatArray,
    stiffness: FloatArray,
    order: int,
    e: FloatArray,
    g: FloatArray,
    h: FloatArray,
) -> None:
    """Hinges ``U = 1/2 k (theta - theta0)^2``, ``k = kappa L`` (N mm/rad): energy (H,), gradient
    (H, 12), Hessian (H, 12, 12) over (x_i, x_j, x_k, x_l).

    ``theta = atan2((m . r_kl)|r_kj|, m . n) mod 2 pi`` and its gradient by Liu & Paulino 2017
    (Eqs. 3, 9); the Hessian is the product-rule derivative of that gradient (the formulas of the
    tests' numpy reference ``dihedral_gradient_hessian``, written per hinge), symmetrised.
    """
    rij = np.empty(3)
    rkj = np.empty(3)
    rkl = np.empty(3)
    m = np.empty(3)
    n = np.empty(3)
    gt = np.empty(12)
    dm = np.empty((3, 12))
    dn = np.empty((3, 12))
    dc = np.empty(12)
    dmm = np.empty(12)
    dnn = np.empty(12)
    dc2 = np.empty(12)
    dpij = np.empty(12)
    dpkl = np.empty(12)
    da = np.empty(12)
    db = np.empty(12)
    dci = np.empty(12)
    dcl = np.empty(12)
    ht = np.empty((12, 12))
    for p in range(nodes.shape[0]):
        theta = _dihedral(x, nodes[p], rij, rkj, rkl, m, n)
        c2 = _dot(rkj, rkj)
        cl = math.sqrt(c2)
        dtheta = theta - rest_angle[p]
        kp = stiffness[p]
        e[p] = 0.5 * kp * dtheta * dtheta
        if order < 1:
            continue
        mm = _dot(m, m)
        nn = _dot(n, n)
        pij = _dot(rij, rkj)
        pkl = _dot(rkl, rkj)
        a = pij / c2
        b = pkl / c2
        for c in range(3):
            gi = cl / mm * m[c]
            gl = -cl / nn * n[c]
            gt[c] = gi
            gt[9 + c] = gl
            gt[3 + c] = (a - 1.0) * gi - b * gl
            gt[6 + c] = (b - 1.0) * gl - a * gi
        for q in range(12):
            g[p, q] = kp * dtheta * gt[q]
        if order < 2:
            continue
        # Jacobians over the 12 dofs (blocks 0 i, 1 j, 2 k, 3 l): r_ij = x_i - x_j, r_kj = x_k - x_j,
        # r_kl = x_k - x_l; dm = skew(r_ij) D_KJ - skew(r_kj) D_IJ, dn = skew(r_kj) D_KL - skew(r_kl) D_KJ
        dm[:, :] = 0.0
        dn[:, :] = 0.0
        _skew_times_map(rij, 2, 1, 1.0, dm)
        _skew_times_map(rkj, 0, 1, -1.0, dm)
        _skew_times_map(rkj, 2, 3, 1.0, dn)
        _skew_times_map(rkl, 2, 1, -1.0, dn)
        dc[:] = 0.0
        dc2[:] = 0.0
        dpij[:] = 0.0
        dpkl[:] = 0.0
        _vec_times_map(rkj, 2, 1, 1.0 / cl, dc)
        _vec_times_map(rkj, 2, 1, 2.0, dc2)
        _vec_times_map(rkj, 0, 1, 1.0, dpij)
        _vec_times_map(rij, 2, 1, 1.0, dpij)
        _vec_times_map(rkj, 2, 3, 1.0, dpkl)
        _vec_times_map(rkl, 2, 1, 1.0, dpkl)
        for q in range(12):
            dmm[q] = 2.0 * (m[0] * dm[0, q] + m[1] * dm[1, q] + m[2] * dm[2, q])
            dnn[q] = 2.0 * (n[0] * dn[0, q] + n[1] * dn[1, q] + n[2] * dn[2, q])
            da[q] = dpij[q] / c2 - pij / (c2 * c2) * dc2[q]
            db[q] = dpkl[q] / c2 - pkl / (c2 * c2) * dc2[q]
        cm, cn = cl / mm, cl / nn
        for q in range(12):  # the parts of d(g_i)/dq and d(g_l)/dq that do not depend on the row r
            dci[q] = dc[q] / mm - cl / (mm * mm) * dmm[q]
            dcl[q] = dc[q] / nn - cl / (nn * nn) * dnn[q]
        for r in range(3):
            gi = gt[r]
            gl = gt[9 + r]
            for q in range(12):
                dgi = m[r] * dci[q] + cm * dm[r, q]
                dgl = -(n[r] * dcl[q] + cn * dn[r, q])
                ht[r, q] = dgi
                ht[9 + r, q] = dgl
                ht[3 + r, q] = gi * da[q] + (a - 1.0) * dgi - gl * db[q] - b * dgl
                ht[6 + r, q] = gl * db[q] + (b - 1.0) * dgl - gi * da[q] - a * dgi
        for r in range(12):
            for q in range(r, 12):  # symmetric: each pair once (the sums commute, so bit for bit the same)
                v = kp * (gt[r] * gt[q] + dtheta * (0.5 * (ht[r, q] + ht[q, r])))
                h[p, r, q] = v
                h[p, q, r] = v


@njit(cache=True)
def dihedral_kernel(x: FloatArray, nodes: IntArray, out: FloatArray) -> None:
    """Dihedral angles (H,) rad in [0, 2 pi) (Liu & Paulino 2017 Eq. 3, atan2 form)."""
    rij = np.empty(3)
    rkj = np.empty(3)
    rkl = np.empty(3)
    m = np.empty(3)
    n = np.empty(3)
    for p in range(nodes.shape[0]):
        out[p] = _dihedral(x, nodes[p], rij, rkj, rkl, m, n)


@njit(cache=True)
def cylindrical_predict(
    x: FloatArray, others: FloatArray, coef: FloatArray, rate: FloatArray, rate_coef: float, axial_ratio: float
) -> FloatArray:
    """The predicted state (N, 3) mm ``c + sum_i coef_i (c_i - c) + rate_coef c'`` in cylindrical coordinates
    (r, theta, z) about the z axis, back in Cartesian: c of the last state ``x`` (N, 3), c_i of the earlier states
    ``others`` (P, N, 3) with theta_i taken within pi of theta (no 2 pi jump), c' the rate of the Cartesian rate
    ``rate`` (N, 3) at ``x``, r' = (x x' + y y') / r, theta' = (x y' - y x') / r^2, z' = z' (``rate`` of size 0:
    none). Nodes within ``axial_ratio`` of the largest radius of the axis combine in Cartesian coordinates
    (their angle is ill-defined). A rigid turn of a node is so extrapolated exactly (the predictor of
    :class:`.trace.DisplacementControl`)."""
    n, p = x.shape[0], others.shape[0]
    with_rate = rate.shape[0] > 0
    r_max = 0.0
    for a in range(n):
        r_max = max(r_max, math.hypot(x[a, 0], x[a, 1]))
    out = np.empty((n, 3))
    for a in range(n):
        r = math.hypot(x[a, 0], x[a, 1])
        if r < axial_ratio * r_max:
            for c in range(3):
                v = x[a, c]
                for i in range(p):
                    v += coef[i] * (others[i, a, c] - x[a, c])
                if with_rate:
                    v += rate_coef * rate[a, c]
                out[a, c] = v
            continue
        theta = math.atan2(x[a, 1], x[a, 0])
        cr, ct, cz = r, theta, x[a, 2]
        for i in range(p):
            d = np.remainder(math.atan2(others[i, a, 1], others[i, a, 0]) - theta + math.pi, _TWO_PI)
            cr += coef[i] * (math.hypot(others[i, a, 0], others[i, a, 1]) - r)
            ct += coef[i] * (d - math.pi)
            cz += coef[i] * (others[i, a, 2] - x[a, 2])
        if with_rate:
            cr += rate_coef * (x[a, 0] * rate[a, 0] + x[a, 1] * rate[a, 1]) / r
            ct += rate_coef * (x[a, 0] * rate[a, 1] - x[a, 1] * rate[a, 0]) / (r * r)
            cz += rate_coef * rate[a, 2]
        out[a, 0] = cr * math.cos(ct)
        out[a, 1] = cr * math.sin(ct)
        out[a, 2] = cz
    return out


@njit(cache=True)
def sum_energy(e: FloatArray) -> float:
    """Sum of element energies, mJ."""
    s = 0.0
    for v in e:
        s += v
    return s


@njit(cache=True)
def scatter_system(
    e: FloatArray,
    g: FloatArray,
    h: FloatArray,
    rows: IntArray,
    dofs: IntArray,
    column: IntArray,
    coef: FloatArray,
    slots: IntArray,
    r: FloatArray,
    full: FloatArray,
    data: FloatArray,
) -> float:
    """One term's share of the reduced system, in one pass; returns its energy sum, mJ.

    * reduced residual ``r[c] += T[i, c] g_e[i]``: full dof i -> reduced column ``column[i]`` (-1: held) with
      coefficient ``coef[i]`` (each full dof has at most one free direction component), N;
    * full gradient ``full[dofs[e, a]] += g_e[a]`` (3N,), N (the reactions at held dofs included);
    * reduced tangent ``T^T K T`` straight into CSR ``data``: entry (a, b) of element e goes to
      ``slots[e, a, b]`` (-1 when a held dof is involved) times ``coef[i_a] coef[i_b]``, N/mm.

    Row l of ``g`` and ``h`` is element e = ``rows[l]`` (``rows`` of size 0: e = l); ``h`` of size 0 in its
    first axis leaves ``data`` alone (an order-1 evaluation)."""
    total = 0.0
    for v in e:
        total += v
    d = dofs.shape[1]
    tangent = h.shape[0] > 0
    cb = np.empty(d)  # the element's dof coefficients
    for p in range(g.shape[0]):
        el = rows[p] if rows.shape[0] else p
        if tangent:
            for b in range(d):
                cb[b] = coef[dofs[el, b]]
        for a in range(d):
            ia = dofs[el, a]
            full[ia] += g[p, a]
            ca = column[ia]
            if ca >= 0:
                r[ca] += coef[ia] * g[p, a]
            if tangent:
                cia = coef[ia]
                for b in range(d):
                    s = slots[el, a, b]
                    if s >= 0:
                        data[s] += cia * cb[b] * h[p, a, b]
    return total


_EMPTY = np.iinfo(np.int64).min  # a hash-table slot without a key (keys are >= -1)


@njit(cache=True)
def _table(entries: int) -> tuple[IntArray, IntArray, int]:
    """An open-addressing hash table (keys, values, mask) for up to ``entries`` keys, at most half full."""
    size = 16
    while size < 2 * entries:
        size *= 2
    return np.full(size, _EMPTY, dtype=np.int64), np.empty(size, dtype=np.int64), size - 1


@njit(cache=True)
def _intern(keys: IntArray, values: IntArray, mask: int, key: int, count: int) -> tuple[int, int]:
    """The id of ``key`` in the table, a new one (``count``) when absent; returns (id, new count)."""
    h = (np.uint64(key) * np.uint64(0x9E3779B97F4A7C15)) >> np.uint64(29)
    i = int(h) & mask
    while keys[i] != _EMPTY:
        if keys[i] == key:
            return values[i], count
        i = (i + 1) & mask
    keys[i], values[i] = key, count
    return count, count + 1


@njit(cache=True)
def block_keys(nodes: IntArray, column: IntArray, n: int) -> tuple[IntArray, IntArray, IntArray]:
    """Distinct reduced keys ``row * n + col`` (-1 where a held dof is involved) of elements with node lists
    (P, b) and dofs ``3 node + axis``: the keys (K,) in the order found, the node-pair id (P, b, b) of each
    element's node pair and the key id (U, 3, 3) of each node pair's 3 x 3 block (hash tables, no sort)."""
    p, b = nodes.shape
    span = 1
    for q in range(p):
        for i in range(b):
            span = max(span, nodes[q, i] + 1)
    tk, tv, mask = _table(p * b * b)
    pair_id = np.empty((p, b, b), dtype=np.int64)
    first = np.empty((p * b * b, 2), dtype=np.int64)
    u = 0
    for q in range(p):
        for i in range(b):
            for j in range(b):
                k, u2 = _intern(tk, tv, mask, nodes[q, i] * span + nodes[q, j], u)
                if u2 > u:
                    first[u, 0], first[u, 1] = nodes[q, i], nodes[q, j]
                u = u2
                pair_id[q, i, j] = k
    tk, tv, mask = _table(9 * u)
    block_id = np.empty((u, 3, 3), dtype=np.int64)
    found = np.empty(9 * u, dtype=np.int64)
    m = 0
    for a in range(u):
        for i in range(3):
            r = column[3 * first[a, 0] + i]
            for j in range(3):
                c = column[3 * first[a, 1] + j]
                key = r * n + c if r >= 0 and c >= 0 else -1
                k, m2 = _intern(tk, tv, mask, key, m)
                if m2 > m:
                    found[m] = key
                m = m2
                block_id[a, i, j] = k
    return found[:m].copy(), pair_id, block_id


@njit(cache=True)
def block_inverse(pair_id: IntArray, block_id: IntArray, rank: IntArray) -> IntArray:
    """(P, 3 b, 3 b) index of each element entry among the sorted distinct keys: ``rank`` (K,) of the key ids
    of :func:`block_keys`."""
    p, b = pair_id.shape[0], pair_id.shape[1]
    out = np.empty((p, 3 * b, 3 * b), dtype=np.int64)
    for q in range(p):
        for i in range(b):
            for j in range(b):
                blk = pair_id[q, i, j]
                for ii in range(3):
                    for jj in range(3):
                        out[q, 3 * i + ii, 3 * j + jj] = rank[block_id[blk, ii, jj]]
    return out


@njit(cache=True)
def subset_positions(sub: IntArray, keys: IntArray) -> IntArray:
    """Positions (S,) in the sorted distinct ``keys`` (K,) of the sorted distinct ``sub`` (S,), all of them in
    ``keys``: ``np.searchsorted(keys, sub)`` in one pass over both."""
    out = np.empty(sub.shape[0], dtype=np.int64)
    j = 0
    for q in range(sub.shape[0]):
        while keys[j] < sub[q]:
            j += 1
        out[q] = j
    return out


@njit(cache=True)
def merge_keys(base: IntArray, extra: IntArray) -> tuple[IntArray, IntArray, IntArray, int]:
    """Merge the sorted distinct pattern keys ``base`` (K,) (all >= 0) with the sorted distinct keys ``extra``
    (U,) (-1 first where a held dof is involved) in one pass: the merged keys (M,), the merged position
    of each ``extra`` key (U,) (-1 for -1), the merged position of each ``base`` key (K,) and the number
    of ``extra`` keys that were not in ``base`` (0: the merged keys are ``base`` itself)."""
    k, u = base.shape[0], extra.shape[0]
    merged = np.empty(k + u, dtype=np.int64)
    at_extra = np.full(u, -1, dtype=np.int64)
    at_base = np.empty(k, dtype=np.int64)
    i = 0
    j = 0
    while j < u and extra[j] < 0:
        j += 1
    m = 0
    added = 0
    while i < k or j < u:
        if j >= u or (i < k and base[i] < extra[j]):
            merged[m] = base[i]
            at_base[i] = m
            i += 1
        elif i >= k or extra[j] < base[i]:
            merged[m] = extra[j]
            at_extra[j] = m
            j += 1
            added += 1
        else:
            merged[m] = base[i]
            at_base[i] = m
            at_extra[j] = m
            i += 1
            j += 1
        m += 1
    return merged[:m].copy(), at_extra, at_base, added


@njit(cache=True)
def remap_slots(slots: IntArray, remap: IntArray) -> IntArray:
    """A slot map (any shape, int, -1 held) moved to a pattern where entry s became entry ``remap[s]``."""
    flat = slots.ravel()
    out = np.empty(flat.shape[0], dtype=np.int64)
    for q in range(flat.shape[0]):
        s = flat[q]
        out[q] = remap[s] if s >= 0 else -1
    return out.reshape(slots.shape)


@njit(cache=True)
def fill_pattern(keys: IntArray, n: int, indptr: IntArray, indices: IntArray) -> None:
    """Fill the CSR ``indptr`` (n + 1,) and ``indices`` (K,) of the (n, n) pattern of sorted distinct keys
    ``row * n + col`` (K,)."""
    row = 0
    indptr[0] = 0
    for q in range(keys.shape[0]):
        r, c = keys[q] // n, keys[q] % n
        while row < r:
            row += 1
            indptr[row] = q
        indices[q] = c
    while row < n:
        row += 1
        indptr[row] = keys.shape[0]


aot.install(globals(), "kernels")  # the ahead-of-time module's entries, when built from these sources
