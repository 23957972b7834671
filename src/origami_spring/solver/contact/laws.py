"""Pair laws of the penalty contact, node-triangle and edge-edge: their equations (below) and parameters
(:class:`ContactLaw`), the pair values the active set reads and the barrier's step cap.

The path followers evaluate the laws with the compiled kernels of :mod:`.kernels` (through :mod:`.terms`;
their numpy reference and its tests: :mod:`.kernels`).

**Node-triangle** (in the spirit of SWOMPS, Zhu & Filipov, node-to-panel penalty): for a node
``p`` and a triangle ``(a, b, c)`` of another facet, with ``n = (b - a) x (c - a)``, the gap is the
signed distance to the triangle's plane on the side the node was on when the pair entered the
active set, ``g = s (p - a).n / |n|``, and the barycentric coordinates of the node's projection
``lambda_b = n.((p - a) x (c - a)) / |n|^2``, ``lambda_c = n.((b - a) x (p - a)) / |n|^2``,
``lambda_a = 1 - lambda_b - lambda_c``. The energy (mJ) is::

    U = kappa W(lambda) phi(g),     phi(g) = (d0 - g)^3 / (3 d0)  for g < d0,  0 otherwise,
    W = S(lambda_a) S(lambda_b) S(lambda_c),   S(l) = smootherstep((l + delta) / (2 delta))

``phi`` is C2 at ``g = d0``; the node is pushed off with force ``kappa d0`` at zero gap and harder
if it goes through. ``W`` fades the penalty out smoothly over ``delta`` (barycentric) around the
triangle's edges, so the energy stays C2 when a node slides off a triangle (neighbouring fan
triangles overlap in their fades). Defaults: ``d0 = 0.5 t`` (:data:`CONTACT_DISTANCE_FRACTION`),
``kappa = E t`` N/mm (:data:`CONTACT_STIFFNESS_FACTOR`), ``delta = 0.05``.

**Barrier** (``ContactLaw.barrier``; the log barrier of Li et al. 2020, "Incremental Potential
Contact", ACM TOG 39(4), Eq. 6)::

    U = kappa W b(h),   h = g + (1 - W) d0,
    b(h) = -(h - d0)^2 ln(h / d0)  for 0 < h < d0,   0 for h >= d0,   +inf for h <= 0,
    W = S_out(lambda_a) S_out(lambda_b) S_out(lambda_c),   S_out(l) = smootherstep((l + delta) / delta)

``b`` is C2 at ``h = d0`` (b = b' = b'' = 0) and grows without bound as ``h`` closes. Over the
triangle (every lambda >= 0) W = 1 and ``h = g``: a wall at the plane, everywhere on the triangle
up to and including its edges (the fans' neighbouring triangles leave no seam). Beside it the fade
goes to 0 over ``delta`` and the barrier is moved off by ``(1 - W) d0``: the plane gap of a node
beside a triangle is no distance to it, and a wall on the extended plane would forbid a node going
round an edge (a plain ``W b(g)`` jams there). The edge-edge law likewise with
``W = F_out(s) F_out(t) P(sin^2)``, ``F_out(l) = S_out(l) S_out(1 - l)`` (a wall where both closest
points are on their edges and the edges cross at more than 8.1 deg). The line search rejects any
infinite energy and :func:`barrier_step_cap` caps the step from the gaps of the pairs with W = 1
so it is rarely tried.

**Edge-edge**: for edges (p0, p1), (q0, q1), with ``r = p0 - q0``, ``e1 = p0 - p1``,
``e2 = q1 - q0`` and ``n = e1 x e2``, the closest points ``p0 + s (p1 - p0)`` and
``q0 + t (q1 - q0)`` are the projection of r on span(e1, e2), so ``s = lambda_b``, ``t = lambda_c``
and the signed line distance ``g = s_side r.n / |n|`` are the node-triangle formulas with
(r, e1, e2) relabelled::

    U = kappa phi(g) F(s) F(t) P(sin^2 theta),   F(l) = S(l) S(1 - l),
    P(q) = smootherstep((q - eps) / eps),        sin^2 theta = |n|^2 / (|e1|^2 |e2|^2)

``F`` fades the penalty out as a closest point leaves its edge, ``P`` as the edges turn parallel
(``eps = 0.01``: off below 5.7 deg, full above 8.1 deg), where the line distance and s, t are
ill-conditioned; parallel edges are left to the node-triangle term of their end nodes.

Both energies depend on the coordinates only through six invariants
``y = (D, A, B, C, E, F) = (r.(e1 x e2), e1.e1, e2.e2, e1.e2, r.e1, r.e2)`` (:func:`invariant_values`;
their derivatives: :mod:`.kernels`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from origami_spring.solver.model import SpringModel

__all__ = [
    "CONTACT_DISTANCE_FRACTION",
    "CONTACT_EDGE_FADE",
    "CONTACT_PARALLEL_FADE",
    "CONTACT_STIFFNESS_FACTOR",
    "ContactLaw",
    "barrier_step_cap",
    "invariant_values",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: Contact onset distance d0 as a fraction of the sheet thickness t.
CONTACT_DISTANCE_FRACTION: float = 0.5
#: Penalty stiffness kappa as a multiple of the membrane rigidity E t, N/mm.
CONTACT_STIFFNESS_FACTOR: float = 1.0
#: Barycentric half-width delta of the smooth fade of the penalty around a triangle's edges.
CONTACT_EDGE_FADE: float = 0.05
#: sin^2 of the angle below which the edge-edge penalty is off (fully on above twice this).
CONTACT_PARALLEL_FADE: float = 0.01


@dataclass(frozen=True)
class ContactLaw:
    """Parameters of the node-triangle penalty (module docstring).

    Attributes
    ----------
    d0_mm : float, onset gap d0, mm.
    stiffness_N_per_mm : float, kappa, N/mm.
    fade : float, barycentric half-width delta of the edge fade (also of the edge-edge parameters).
    parallel : float, eps of the edge-edge parallel fade (sin^2 of the angle from eps to 2 eps).
    barrier : bool, the log barrier ``b`` instead of the cubic penalty ``phi`` (module docstring).
    """

    d0_mm: float
    stiffness_N_per_mm: float
    fade: float = CONTACT_EDGE_FADE
    parallel: float = CONTACT_PARALLEL_FADE
    barrier: bool = False

    @classmethod
    def for_model(cls, model: SpringModel) -> ContactLaw:
        """Defaults: d0 = 0.5 t, kappa = E t (:data:`CONTACT_DISTANCE_FRACTION`, ...FACTOR)."""
        t = model.design.material.thickness_mm
        return cls(CONTACT_DISTANCE_FRACTION * t, CONTACT_STIFFNESS_FACTOR * model.stiffness.membrane_N_per_mm)


def invariant_values(r: FloatArray, e1: FloatArray, e2: FloatArray) -> FloatArray:
    """y (P, 6) = (r.(e1 x e2), e1.e1, e2.e2, e1.e2, r.e1, r.e2) of the edge variables r, e1, e2 (P, 3) mm."""
    dot = _rowdot
    return np.stack([dot(r, np.cross(e1, e2)), dot(e1, e1), dot(e2, e2), dot(e1, e2), dot(r, e1), dot(r, e2)], axis=1)


def _rowdot(u: FloatArray, w: FloatArray) -> FloatArray:
    return np.asarray(np.einsum("pi,pi->p", u, w))


#: Fraction of a pair's gap a Newton step may close (:func:`barrier_step_cap`).
BARRIER_STEP_FRACTION: float = 0.8


def barrier_step_cap(
    x: FloatArray, dx: FloatArray, pairs: IntArray, side: FloatArray, law: ContactLaw, *, edges: bool = False
) -> float:
    """Largest step length in (0, 1] along ``dx`` (N, 3) mm from ``x`` that closes at most
    :data:`BARRIER_STEP_FRACTION` of the gap of any pair in its footprint near contact; ``pairs`` (P, 4) int
    with sides (P,): node-triangle (p, a, b, c), or edge-edge (p0, p1, q0, q1) with ``edges``.

    The gaps are the node-triangle plane gaps and the edge-edge line gaps g (module docstring) on their
    pairs' sides, linearised along the step: for ``g(x + a dx)
    ~ g + a g'``, ``a <= fraction g / (-g')`` where ``g' < 0`` (the barrier's filtered step: Li et al.
    2020, Sec. 4, here to first order; the line search still rejects any infinite energy). A pair caps
    only where its barrier is a wall at ``x``: W = 1 (the node over the triangle, or both closest
    points on their edges, the edges at more than twice the parallel fade), ``0 < g < d0 + 2 max|dx|``
    (elsewhere ``h = g + (1 - W) d0`` is left to the line search).
    """
    if pairs.shape[0] == 0:
        return 1.0
    plus, minus = ((0, 0, 3), (2, 1, 2)) if edges else ((0, 2, 3), (1, 1, 1))
    reach = 2.0 * float(np.abs(dx).max()) if dx.size else 0.0
    pts, dpts = x[pairs], dx[pairs]
    r, e1, e2 = (pts[:, i] - pts[:, j] for i, j in zip(plus, minus, strict=True))
    dr, de1, de2 = (dpts[:, i] - dpts[:, j] for i, j in zip(plus, minus, strict=True))
    y = invariant_values(r, e1, e2)
    a, b, c, e, f = y[:, 1], y[:, 2], y[:, 3], y[:, 4], y[:, 5]
    nn = a * b - c * c
    ok = nn > (law.parallel if edges else 1e-12) * a * b
    nn_safe = np.where(ok, nn, 1.0)
    lb, lc = (e * b - c * f) / nn_safe, (a * f - e * c) / nn_safe
    if edges:
        inside = (lb >= 0.0) & (lb <= 1.0) & (lc >= 0.0) & (lc <= 1.0) & (nn >= 2.0 * law.parallel * a * b)
    else:
        inside = (lb >= 0.0) & (lc >= 0.0) & (1.0 - lb - lc >= 0.0)
    norm = np.sqrt(nn_safe)
    n = np.cross(e1, e2)
    g = side * y[:, 0] / norm
    dn = np.cross(de1, e2) + np.cross(e1, de2)
    dg = side * (_rowdot(dr, n) + _rowdot(r, dn)) / norm - g * _rowdot(n, dn) / (norm * norm)
    close = ok & inside & (g > 0.0) & (g < law.d0_mm + reach) & (dg < 0.0)
    if not np.any(close):
        return 1.0
    return min(1.0, float(np.min(BARRIER_STEP_FRACTION * g[close] / -dg[close])))
