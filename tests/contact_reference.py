"""Numpy reference of the contact pair laws, node-triangle and edge-edge, one formulation for every order
(energy, gradient, Hessian), vectorised over pairs.

The laws are those of :mod:`origami_spring.solver.contact.laws` (its module docstring has the equations);
the solver evaluates them with the compiled kernels of :mod:`origami_spring.solver.contact.kernels`. The
tests check these functions by central differences and each kernel equal to them to 1e-12 relative.

Both energies depend on the coordinates only through six invariants
``y = (D, A, B, C, E, F) = (r.(e1 x e2), e1.e1, e2.e2, e1.e2, r.e1, r.e2)``; their first and
second derivatives in y are written out by the chain and quotient rules and chained to the 12
coordinates of the pair (constant maps :data:`_EDGE_MAP`, :data:`_SEGMENT_MAP`).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from origami_spring.solver.contact.laws import ContactLaw

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


def _fade(delta: float) -> Callable[[FloatArray], tuple[FloatArray, FloatArray, FloatArray]]:
    """S(l) = smootherstep((l + delta) / (2 delta)) clamped to [0, 1], with S', S''."""

    def f(lam: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        u = np.clip((lam + delta) / (2.0 * delta), 0.0, 1.0)
        inside = (u > 0.0) & (u < 1.0)
        s = u**3 * (10.0 - 15.0 * u + 6.0 * u**2)
        s1 = np.where(inside, 30.0 * u**2 * (1.0 - u) ** 2, 0.0) / (2.0 * delta)
        s2 = np.where(inside, 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u), 0.0) / (2.0 * delta) ** 2
        return s, s1, s2

    return f


def _outer_fade(delta: float) -> Callable[[FloatArray], tuple[FloatArray, FloatArray, FloatArray]]:
    """The barrier's fade, outside the triangle or edge: S_out(l) = smootherstep((l + delta) / delta) clamped
    to [0, 1] (1 on the triangle or edge, l >= 0; 0 from delta beyond it), with S_out', S_out''
    (:func:`_fade` of half-width delta / 2 shifted out by delta / 2)."""
    fade = _fade(0.5 * delta)
    return lambda lam: fade(lam + 0.5 * delta)


def _penalty(d0: float) -> Callable[[FloatArray], tuple[FloatArray, FloatArray, FloatArray]]:
    """phi(g) = (d0 - g)^3 / (3 d0) below d0, else 0, with phi', phi''."""

    def f(g: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        r = np.maximum(d0 - g, 0.0)
        return r**3 / (3.0 * d0), -(r**2) / d0, 2.0 * r / d0

    return f


def _barrier(d0: float) -> Callable[[FloatArray], tuple[FloatArray, FloatArray, FloatArray]]:
    """b(g) = -(g - d0)^2 ln(g / d0) on (0, d0), 0 above, +inf at or below 0 (the laws' module docstring), with b', b''
    (NaN at or below 0: never used, the energy there is infinite)."""

    def f(g: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        live = (g > 0.0) & (g < d0)
        gs = np.where(live, g, d0)
        u, lg = gs - d0, np.log(gs / d0)
        b = np.where(live, -(u**2) * lg, 0.0)
        b1 = np.where(live, -2.0 * u * lg - u**2 / gs, 0.0)
        b2 = np.where(live, -2.0 * lg - 4.0 * u / gs + u**2 / gs**2, 0.0)
        dead = g <= 0.0
        return np.where(dead, np.inf, b), np.where(dead, np.nan, b1), np.where(dead, np.nan, b2)

    return f


#: Levi-Civita symbol (3, 3, 3): the triple product r.(e1 x e2) = eps_ijk r_i e1_j e2_k.
_EPS = np.zeros((3, 3, 3))
for _i, _j, _k in ((0, 1, 2), (1, 2, 0), (2, 0, 1)):
    _EPS[_i, _j, _k], _EPS[_i, _k, _j] = 1.0, -1.0

#: (9, 12): the edge variables v = (r, e1, e2) = (p - a, b - a, c - a) from the pair dofs (p, a, b, c).
_EDGE_MAP = np.zeros((9, 12))
for _blk, _col in ((0, 0), (1, 6), (2, 9)):
    _EDGE_MAP[3 * _blk : 3 * _blk + 3, _col : _col + 3] = np.eye(3)
    _EDGE_MAP[3 * _blk : 3 * _blk + 3, 3:6] = -np.eye(3)


def _dot_hessians() -> FloatArray:
    """Constant Hessians (5, 9, 9) over v of A = e1.e1, B = e2.e2, C = e1.e2, E = r.e1, F = r.e2."""
    h = np.zeros((5, 9, 9))
    i3 = np.eye(3)
    r, e1, e2 = slice(0, 3), slice(3, 6), slice(6, 9)
    h[0, e1, e1] = 2.0 * i3
    h[1, e2, e2] = 2.0 * i3
    for k, (u, w) in ((2, (e1, e2)), (3, (r, e1)), (4, (r, e2))):
        h[k, u, w] = i3
        h[k, w, u] = i3
    return h


_DOT_HESSIANS = _dot_hessians()


def _dyadic(u: FloatArray, w: FloatArray) -> FloatArray:
    """Symmetrised outer products u w^T + w u^T of (P, 6) rows, (P, 6, 6)."""
    o = u[:, :, None] * w[:, None, :]
    return np.asarray(o + o.transpose(0, 2, 1))


#: Constant Hessians (6, 6) over y = (D, A, B, C, E, F) of |n|^2 = AB - C^2, N_b = EB - CF and
#: N_c = AF - EC (the numerators of lambda_b, lambda_c).
_H_NN = np.zeros((6, 6))
_H_NN[1, 2] = _H_NN[2, 1] = 1.0
_H_NN[3, 3] = -2.0
_H_NB = np.zeros((6, 6))
_H_NB[2, 4] = _H_NB[4, 2] = 1.0
_H_NB[3, 5] = _H_NB[5, 3] = -1.0
_H_NC = np.zeros((6, 6))
_H_NC[1, 5] = _H_NC[5, 1] = 1.0
_H_NC[3, 4] = _H_NC[4, 3] = -1.0


def _plane_coordinates(
    y: FloatArray, side: FloatArray
) -> tuple[FloatArray, list[FloatArray], list[FloatArray], list[FloatArray]]:
    """q = (g, lambda_b, lambda_c) from the invariants y (P, 9) of :func:`_invariants`: g = s D / |n|,
    lambda_b = N_b / |n|^2, lambda_c = N_c / |n|^2 (|n|^2 = AB - C^2, N_b = EB - CF, N_c = AF - EC, their
    values the conditioned columns 6-8). Returns g (P,), [lambda_b, lambda_c], their gradients [(P, 6)] * 3
    and Hessians [(P, 6, 6)] * 3 over y[:, :6]."""
    m = y.shape[0]
    d, a, b, c, e, f, nn, nb, nc = y.T
    z = np.zeros(m)
    g_nn = np.stack([z, b, a, -2.0 * c, z, z], axis=1)
    g_nb = np.stack([z, z, e, -f, b, -c], axis=1)
    g_nc = np.stack([z, f, z, -e, -c, a], axis=1)
    g_d = np.zeros((m, 6))
    g_d[:, 0] = 1.0
    inv = 1.0 / nn
    rs = np.sqrt(inv)
    # q = (g, lambda_b, lambda_c): gradients (P, 3, 6) and Hessians (P, 3, 6, 6) over y
    gap = side * d * rs
    gap_d, gap_n = side * rs, -0.5 * side * d * rs * inv
    gap_dn, gap_nn = -0.5 * side * rs * inv, 0.75 * side * d * rs * inv * inv
    oo = g_nn[:, :, None] * g_nn[:, None, :]
    grads = [gap_d[:, None] * g_d + gap_n[:, None] * g_nn]
    hessians = [gap_dn[:, None, None] * _dyadic(g_d, g_nn) + gap_nn[:, None, None] * oo + gap_n[:, None, None] * _H_NN]
    lams = []
    for num, g_num, h_num in ((nb, g_nb, _H_NB), (nc, g_nc, _H_NC)):
        lam = num * inv
        l_n = -lam * inv  # d/d|n|^2
        grads.append(inv[:, None] * g_num + l_n[:, None] * g_nn)
        hessians.append(
            -(inv * inv)[:, None, None] * _dyadic(g_num, g_nn)
            + (2.0 * lam * inv * inv)[:, None, None] * oo
            + inv[:, None, None] * h_num
            + l_n[:, None, None] * _H_NN
        )
        lams.append(lam)
    return gap, lams, grads, hessians


def _reduced_law(y: FloatArray, side: FloatArray, law: ContactLaw) -> tuple[FloatArray, FloatArray, FloatArray]:
    """U (P,) mJ, dU/dy (P, 6) and d2U/dy2 (P, 6, 6) from the invariants y (P, 9) of :func:`_invariants`.

    Closed-form chain rule (:func:`contact_energy`): |n|^2, N_b, N_c are quadratic in y (constant
    Hessians); g = s D |n|^-1, lambda_b = N_b / |n|^2, lambda_c = N_c / |n|^2 by the quotient rule;
    U = kappa S(lambda_a) S(lambda_b) S(lambda_c) phi(g) with lambda_a = 1 - lambda_b - lambda_c.
    """
    gap, lams, grads, hessians = _plane_coordinates(y, side)
    fade = _outer_fade(law.fade) if law.barrier else _fade(law.fade)
    sa, sa1, sa2 = fade(1.0 - lams[0] - lams[1])
    sb, sb1, sb2 = fade(lams[0])
    sc, sc1, sc2 = fade(lams[1])
    k = law.stiffness_N_per_mm
    w = sa * sb * sc
    w_b = (sa * sb1 - sa1 * sb) * sc
    w_c = (sa * sc1 - sa1 * sc) * sb
    w_bb = (sa2 * sb - 2.0 * sa1 * sb1 + sa * sb2) * sc
    w_cc = (sa2 * sc - 2.0 * sa1 * sc1 + sa * sc2) * sb
    w_bc = sa2 * sb * sc - sa1 * sb * sc1 - sa1 * sb1 * sc + sa * sb1 * sc1
    qg = np.stack(grads, axis=1)  # (P, 3, 6)
    if law.barrier:
        energy, f1, f2 = _barrier_reduced(gap, w, np.stack([w_b, w_c], axis=1), _sym2(w_bb, w_bc, w_cc), law)
    else:
        ph, ph1, ph2 = _penalty(law.d0_mm)(gap)
        energy = k * w * ph
        f1 = k * np.stack([w * ph1, w_b * ph, w_c * ph], axis=1)  # dU/dq (P, 3)
        f2 = k * np.stack(
            [
                np.stack([w * ph2, w_b * ph1, w_c * ph1], axis=1),
                np.stack([w_b * ph1, w_bb * ph, w_bc * ph], axis=1),
                np.stack([w_c * ph1, w_bc * ph, w_cc * ph], axis=1),
            ],
            axis=1,
        )  # d2U/dq2 (P, 3, 3)
    u_y = np.einsum("pk,pki->pi", f1, qg)
    u_yy = qg.transpose(0, 2, 1) @ f2 @ qg + np.einsum("pk,pkij->pij", f1, np.stack(hessians, axis=1))
    return energy, u_y, u_yy


def _sym2(a: FloatArray, b: FloatArray, c: FloatArray) -> FloatArray:
    """(P, 2, 2) [[a, b], [b, c]]."""
    return np.stack([np.stack([a, b], axis=1), np.stack([b, c], axis=1)], axis=1)


def _barrier_reduced(
    gap: FloatArray, w: FloatArray, w1: FloatArray, w2: FloatArray, law: ContactLaw
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """The barrier pair energy ``U = kappa W b(h)``, ``h = g + (1 - W) d0`` (the laws' module docstring) over
    q = (g, l_1 ... l_m) from the gap (P,), the footprint weight W (P,) and its derivatives W_l (P, m),
    W_ll (P, m, m) in the fade parameters: U (P,) mJ (+inf where W > 0 and h <= 0), dU/dq (P, 1 + m),
    d2U/dq2 (P, 1 + m, 1 + m)::

        U_g = k W b',  U_l = k W_l (b - d0 W b'),  U_gg = k W b'',  U_gl = k W_l (b' - d0 W b''),
        U_lm = k [W_lm (b - d0 W b') - 2 d0 W_l W_m b' + d0^2 W W_l W_m b'']
    """
    k, d0 = law.stiffness_N_per_mm, law.d0_mm
    h = gap + (1.0 - w) * d0
    b, b1, b2 = _barrier(d0)(h)
    dead = h <= 0.0
    b, b1, b2 = (np.where(dead, 0.0, v) for v in (b, b1, b2))
    m = w1.shape[1]
    f1 = np.zeros((gap.size, 1 + m))
    f2 = np.zeros((gap.size, 1 + m, 1 + m))
    f1[:, 0] = k * w * b1
    f1[:, 1:] = k * w1 * (b - d0 * w * b1)[:, None]
    f2[:, 0, 0] = k * w * b2
    f2[:, 0, 1:] = f2[:, 1:, 0] = k * w1 * (b1 - d0 * w * b2)[:, None]
    ww = w1[:, :, None] * w1[:, None, :]
    f2[:, 1:, 1:] = k * (
        w2 * (b - d0 * w * b1)[:, None, None]
        - 2.0 * d0 * ww * b1[:, None, None]
        + d0 * d0 * ww * (w * b2)[:, None, None]
    )
    energy = np.where(dead & (w > 0.0), np.inf, k * w * b)
    return energy, f1, f2


def contact_energy(
    x: FloatArray, pairs: IntArray, side: FloatArray, law: ContactLaw, *, order: int = 2
) -> tuple[FloatArray, FloatArray | None, FloatArray | None]:
    """Penalty energy of node-triangle pairs, vectorised.

    Parameters
    ----------
    x : (N, 3) float, node coordinates, mm.
    pairs : (P, 4) int, node ids (p, a, b, c): the node and the triangle.
    side : (P,) float, +1 or -1, the side of the triangle the node belongs on.
    law : ContactLaw
    order : 0 energy only, 1 also the gradient, 2 also the Hessian.

    Returns
    -------
    energy (P,) mJ; gradient (P, 12) N (order >= 1) and Hessian (P, 12, 12) N/mm (order 2) over
    (p, a, b, c) xyz, else None.

    The energy (the laws' module docstring) depends on the coordinates only through the edge variables
    v = (r, e1, e2) = (p - a, b - a, c - a) and, through them, through six invariants
    y = (D, A, B, C, E, F) = (r.(e1 x e2), e1.e1, e2.e2, e1.e2, r.e1, r.e2): |n|^2 = AB - C^2,
    g = s D / |n|, lambda_b = (EB - CF) / |n|^2, lambda_c = (AF - EC) / |n|^2. U_y (P, 6) and
    U_yy (P, 6, 6) are written out in :func:`_reduced_law`; the chain rule then gives
    dU/dv = U_y J and d2U/dv2 = J^T U_yy J + sum_k U_y,k d2y_k/dv2 (J = dy/dv (6, 9); the
    d2y_k/dv2 are constant except D's, which is linear in v), and the pair dofs by the constant
    map v = M (p, a, b, c).
    """
    pts = x[pairs]  # (P, 4, 3)
    r, e1, e2 = pts[:, 0] - pts[:, 1], pts[:, 2] - pts[:, 1], pts[:, 3] - pts[:, 1]
    y, jac = _invariants(r, e1, e2)
    energy, u_y, u_yy = _reduced_law(y, np.asarray(side, dtype=float), law)
    if order == 0:
        return energy, None, None
    return (energy, *_chain(r, e1, e2, jac, u_y, u_yy if order == 2 else None, _EDGE_MAP))


def _invariants(r: FloatArray, e1: FloatArray, e2: FloatArray) -> tuple[FloatArray, FloatArray]:
    """y (P, 9) = (r.(e1 x e2), e1.e1, e2.e2, e1.e2, r.e1, r.e2, |n|^2, N_b, N_c) and J = dy[:, :6]/dv
    (P, 6, 9), v = (r, e1, e2). The last three are AB - C^2, EB - CF, AF - EC by the Binet-Cauchy identity
    from cross products, n.n, n.(r x e2), n.(e1 x r) (n = e1 x e2): no cancellation when the edges are
    nearly parallel, where AB - C^2 loses 1 / sin^2 of its digits."""
    m = r.shape[0]
    n = np.cross(e1, e2)
    dot = _rowdot
    jac = np.zeros((m, 6, 9))  # dy/dv
    jac[:, 0, 0:3], jac[:, 0, 3:6], jac[:, 0, 6:9] = n, np.cross(e2, r), np.cross(r, e1)
    jac[:, 1, 3:6] = 2.0 * e1
    jac[:, 2, 6:9] = 2.0 * e2
    jac[:, 3, 3:6], jac[:, 3, 6:9] = e2, e1
    jac[:, 4, 0:3], jac[:, 4, 3:6] = e1, r
    jac[:, 5, 0:3], jac[:, 5, 6:9] = e2, r
    cond = [dot(n, n), dot(n, np.cross(r, e2)), dot(n, np.cross(e1, r))]
    y = np.stack([dot(r, n), dot(e1, e1), dot(e2, e2), dot(e1, e2), dot(r, e1), dot(r, e2), *cond], axis=1)
    return y, jac


def _chain(
    r: FloatArray,
    e1: FloatArray,
    e2: FloatArray,
    jac: FloatArray,
    u_y: FloatArray,
    u_yy: FloatArray | None,
    dof_map: FloatArray,
) -> tuple[FloatArray, FloatArray | None]:
    """Gradient (P, 12) and Hessian (P, 12, 12) (None if ``u_yy`` is None) over the pair dofs from
    U_y (P, 6), U_yy (P, 6, 6): dU/dv = U_y J, d2U/dv2 = J^T U_yy J + sum_k U_y,k d2y_k/dv2, then
    through the constant map v = ``dof_map`` (9, 12) @ dofs."""
    grad = (u_y[:, None, :] @ jac)[:, 0, :] @ dof_map  # (P, 12)
    if u_yy is None:
        return grad, None
    m = r.shape[0]
    hv = jac.transpose(0, 2, 1) @ u_yy @ jac
    hv += np.tensordot(u_y[:, 1:], _DOT_HESSIANS, axes=(1, 0))
    hd = np.zeros((m, 9, 9))  # d2D/dv2: (r, e1) eps_ijk e2_k, (r, e2) eps_ijk e1_j, (e1, e2) eps_ijk r_i
    hd[:, 0:3, 3:6] = np.einsum("ijk,pk->pij", _EPS, e2)
    hd[:, 0:3, 6:9] = np.einsum("ijk,pj->pik", _EPS, e1)
    hd[:, 3:6, 6:9] = np.einsum("ijk,pi->pjk", _EPS, r)
    hd += hd.transpose(0, 2, 1)
    hv += u_y[:, 0, None, None] * hd
    return grad, dof_map.T @ hv @ dof_map


#: (9, 12): the variables v = (r, e1, e2) = (p0 - q0, p0 - p1, q1 - q0) of an edge pair from its dofs
#: (p0, p1, q0, q1): the closest points p0 + s (p1 - p0) and q0 + t (q1 - q0) of the two lines are
#: the projection of r on span(e1, e2), so s = lambda_b and t = lambda_c of :func:`_plane_coordinates`
#: and the line-line distance is the plane gap D / |n|.
_SEGMENT_MAP = np.zeros((9, 12))
_SEGMENT_MAP[0:3, 0:3], _SEGMENT_MAP[0:3, 6:9] = np.eye(3), -np.eye(3)
_SEGMENT_MAP[3:6, 0:3], _SEGMENT_MAP[3:6, 3:6] = np.eye(3), -np.eye(3)
_SEGMENT_MAP[6:9, 9:12], _SEGMENT_MAP[6:9, 6:9] = np.eye(3), -np.eye(3)


def _segment_factor(
    delta: float, outer: bool = False
) -> Callable[[FloatArray], tuple[FloatArray, FloatArray, FloatArray]]:
    """F(l) = S(l) S(1 - l) (S of :func:`_fade`): 1 inside [delta, 1 - delta], 0 outside [-delta, 1 + delta];
    with ``outer`` (the barrier) S_out of :func:`_outer_fade`: 1 on [0, 1], 0 outside [-delta, 1 + delta]."""
    fade = _outer_fade(delta) if outer else _fade(delta)

    def f(lam: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        s, s1, s2 = fade(lam)
        t, t1, t2 = fade(1.0 - lam)
        return s * t, s1 * t - s * t1, s2 * t - 2.0 * s1 * t1 + s * t2

    return f


def _parallel_factor(eps: float) -> Callable[[FloatArray], tuple[FloatArray, FloatArray, FloatArray]]:
    """P(q) = smootherstep((q - eps) / eps) on q = sin^2 of the edges' angle: 0 below eps, 1 above 2 eps."""
    fade = _fade(0.5 * eps)
    return lambda q: fade(q - 1.5 * eps)


def _segment_law(
    y: FloatArray, side: FloatArray, law: ContactLaw, order: int
) -> tuple[FloatArray, FloatArray | None, FloatArray | None]:
    """U (P,) mJ, dU/dy (P, 6), d2U/dy2 (P, 6, 6) of edge pairs: U = kappa phi(g) F(s) F(t) P(sin^2).

    Pairs below the parallel fade (sin^2 <= eps, where U and its derivatives vanish identically)
    are not evaluated (their line parameters are ill-conditioned there)."""
    m = y.shape[0]
    prod = y[:, 1] * y[:, 2]
    sin2 = np.where(prod > 0.0, y[:, 6] / np.where(prod > 0.0, prod, 1.0), 0.0)
    ok = sin2 > law.parallel
    energy = np.zeros(m)
    u_y = np.zeros((m, 6)) if order >= 1 else None
    u_yy = np.zeros((m, 6, 6)) if order >= 2 else None
    if not np.any(ok):
        return energy, u_y, u_yy
    yk, sk = y[ok], side[ok]
    seg, par, pen = _segment_factor(law.fade, law.barrier), _parallel_factor(law.parallel), _penalty(law.d0_mm)
    k = law.stiffness_N_per_mm
    gap, lams, grads, hessians = _plane_coordinates(yk, sk)
    # q4 = sin^2 = |n|^2 h, h = 1 / (A B)
    n = yk.shape[0]
    a, b, c = yk[:, 1], yk[:, 2], yk[:, 3]
    z = np.zeros(n)
    nn, h = yk[:, 6], 1.0 / (a * b)
    g_nn = np.stack([z, b, a, -2.0 * c, z, z], axis=1)
    g_h = np.stack([z, -h / a, -h / b, z, z, z], axis=1)
    h_h = np.zeros((n, 6, 6))
    h_h[:, 1, 1], h_h[:, 2, 2] = 2.0 * h / a**2, 2.0 * h / b**2
    h_h[:, 1, 2] = h_h[:, 2, 1] = h * h
    grads.append(h[:, None] * g_nn + nn[:, None] * g_h)
    hessians.append(h[:, None, None] * _H_NN + _dyadic(g_nn, g_h) + nn[:, None, None] * h_h)
    vals = [pen(gap), seg(lams[0]), seg(lams[1]), par(sin2[ok])]
    v0 = np.stack([v[0] for v in vals], axis=1)  # (P, 4) factor values, first and second derivatives
    v1 = np.stack([v[1] for v in vals], axis=1)
    v2 = np.stack([v[2] for v in vals], axis=1)
    if law.barrier:  # W = F(s) F(t) P(sin^2), its derivatives by the product rule
        w = np.prod(v0[:, 1:], axis=1)
        w1 = np.zeros((n, 3))
        w2 = np.zeros((n, 3, 3))
        for i in range(3):
            w1[:, i] = v1[:, 1 + i] * np.prod(np.delete(v0[:, 1:], i, axis=1), axis=1)
            w2[:, i, i] = v2[:, 1 + i] * np.prod(np.delete(v0[:, 1:], i, axis=1), axis=1)
            for j in range(i + 1, 3):
                rest = np.prod(np.delete(v0[:, 1:], [i, j], axis=1), axis=1)
                w2[:, i, j] = w2[:, j, i] = v1[:, 1 + i] * v1[:, 1 + j] * rest
        e_ok, f1, f2 = _barrier_reduced(gap, w, w1, w2, law)
    else:
        f1 = np.zeros((n, 4))
        f2 = np.zeros((n, 4, 4))
        for i in range(4):
            rest_i = np.prod(np.delete(v0, i, axis=1), axis=1)
            f1[:, i] = k * v1[:, i] * rest_i
            f2[:, i, i] = k * v2[:, i] * rest_i
            for j in range(i + 1, 4):
                rest_ij = np.prod(np.delete(v0, [i, j], axis=1), axis=1)
                f2[:, i, j] = f2[:, j, i] = k * v1[:, i] * v1[:, j] * rest_ij
        e_ok = k * np.prod(v0, axis=1)
    qg = np.stack(grads, axis=1)  # (P, 4, 6)
    energy[ok] = e_ok
    if u_y is None:
        return energy, None, None
    u_y[ok] = np.einsum("pk,pki->pi", f1, qg)
    if u_yy is not None:
        u_yy[ok] = qg.transpose(0, 2, 1) @ f2 @ qg + np.einsum("pk,pkij->pij", f1, np.stack(hessians, axis=1))
    return energy, u_y, u_yy


def edge_contact_energy(
    x: FloatArray, pairs: IntArray, side: FloatArray, law: ContactLaw, *, order: int = 2
) -> tuple[FloatArray, FloatArray | None, FloatArray | None]:
    """Penalty energy of edge-edge pairs, vectorised (the laws' module docstring, "edge-edge").

    Parameters
    ----------
    x : (N, 3) float, node coordinates, mm.
    pairs : (P, 4) int, node ids (p0, p1, q0, q1): the two edges.
    side : (P,) float, +1 or -1, the sign of (p0 - q0).((p0 - p1) x (q1 - q0)) the pair belongs at.
    law : ContactLaw
    order : 0 energy only, 1 also the gradient, 2 also the Hessian.

    Returns
    -------
    energy (P,) mJ; gradient (P, 12) N (order >= 1) and Hessian (P, 12, 12) N/mm (order 2) over
    (p0, p1, q0, q1) xyz, else None.

    U = kappa phi(g) F(s) F(t) P(sin^2 theta): g = s_side r.(e1 x e2) / |e1 x e2| the signed
    distance of the two lines, s, t the parameters of their closest points on each edge, theta
    the angle of the edges; (r, e1, e2) = (p0 - q0, p0 - p1, q1 - q0), so the invariants, their
    derivatives and the chain rule are those of :func:`contact_energy` (:data:`_SEGMENT_MAP`).
    """
    pts = x[pairs]  # (P, 4, 3)
    r, e1, e2 = pts[:, 0] - pts[:, 2], pts[:, 0] - pts[:, 1], pts[:, 3] - pts[:, 2]
    y, jac = _invariants(r, e1, e2)
    energy, u_y, u_yy = _segment_law(y, np.asarray(side, dtype=float), law, order)
    if u_y is None:
        return energy, None, None
    return (energy, *_chain(r, e1, e2, jac, u_y, u_yy, _SEGMENT_MAP))


def _rowdot(u: FloatArray, w: FloatArray) -> FloatArray:
    return np.asarray(np.einsum("pi,pi->p", u, w))
