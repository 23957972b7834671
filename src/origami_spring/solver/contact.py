"""Facet interpenetration check and node-triangle and edge-edge penalty contact (issue 5, item 5).

Triangles are the model's fan triangles ``(centre, w_m, w_{m+1})`` of every facet (2k per facet).

**Check** (every increment): a broad phase (axis-aligned boxes, sort and sweep along the axis of
largest spread, numpy) gives the candidate pairs; pairs of triangles that share a node are dropped
(they meet at that node or along an edge by construction; the two panels of a hinge passing
through flat are counted separately, ``hinge_pass_through``). Each remaining pair gets an exact
triangle-triangle test after Moller (1997, "A fast triangle-triangle intersection test", JGT 2(2)):

* signed distances ``d`` of each triangle's vertices to the other's plane (unit normal, mm); a
  distance within ``TRIANGLE_INTERSECTION_TOL_MM`` counts as on the plane;
* non-coplanar: both triangles must straddle the other's plane (a vertex below ``-tol`` and one
  above ``+tol``; a triangle touching the other's plane with a vertex or an edge does not
  penetrate); each triangle's crossing of the other plane is a segment on the line
  ``L = n_A x n_B``; the triangles interpenetrate when the two segments overlap by more than tol;
* coplanar (every ``|d| <= tol``): the separating-axis test in the common plane on the six edge
  normals; they interpenetrate when every projected overlap exceeds tol (touching or side by side
  along a shared edge does not count).

**Penalty contact** (in the spirit of SWOMPS, Zhu & Filipov, node-to-panel penalty): for a node
``p`` and a triangle ``(a, b, c)`` of another facet, with ``n = (b - a) x (c - a)``, the gap is the
signed distance to the triangle's plane on the side the node was on when the pair entered the
active set, ``g = s (p - a).n / |n|``, and the barycentric coordinates of the node's projection
``lambda_b = n.((p - a) x (c - a)) / |n|^2``, ``lambda_c = n.((b - a) x (p - a)) / |n|^2``,
``lambda_a = 1 - lambda_b - lambda_c``. The energy (mJ) is::

    U = kappa W(lambda) phi(g),     phi(g) = (d0 - g)^3 / (3 d0)  for g < d0,  0 otherwise,
    W = S(lambda_a) S(lambda_b) S(lambda_c),   S(l) = smootherstep((l + delta) / (2 delta))

``phi`` is C2 at ``g = d0`` (force and stiffness start from zero); the node is pushed off with
force ``kappa d0`` at zero gap and ``2 kappa`` N/mm of stiffness there, and harder if it goes
through (``phi`` keeps growing for g < 0, so a node that was pushed through is pushed back, not
further). ``W`` fades the penalty out smoothly over ``delta`` (barycentric) around the triangle's
edges, so the energy stays C2 when a node slides off a triangle (neighbouring fan triangles
overlap in their fades). Defaults: ``d0 = 0.5 t`` (:data:`CONTACT_DISTANCE_FRACTION`; the
mid-surfaces of two sheets in contact are t apart, half of it is the onset chosen so that the
relaxed free states carry no contact force), ``kappa = E t`` N/mm
(:data:`CONTACT_STIFFNESS_FACTOR`; the sheet's membrane rigidity: 174 N/mm for the paper's
material, a force of 8.7 N per node at zero gap), ``delta = 0.05``.

**Edge-edge** (``ContactSet(edges=True)``, the default with contact): an edge of one facet can
cut through a neighbouring facet with no node entering it; generically that happens only by an
edge passing through an edge, so every pair of fan-triangle edges (facet boundary and spokes)
sharing no node gets the same law on the distance of the two lines. For edges (p0, p1), (q0, q1),
with ``r = p0 - q0``, ``e1 = p0 - p1``, ``e2 = q1 - q0`` and ``n = e1 x e2``, the closest points
``p0 + s (p1 - p0)`` and ``q0 + t (q1 - q0)`` are the projection of r on span(e1, e2), so
``s = lambda_b``, ``t = lambda_c`` and the signed line distance ``g = s_side r.n / |n|`` are the
node-triangle formulas with (r, e1, e2) relabelled (:func:`edge_contact_energy`)::

    U = kappa phi(g) F(s) F(t) P(sin^2 theta),   F(l) = S(l) S(1 - l),
    P(q) = smootherstep((q - eps) / eps),        sin^2 theta = |n|^2 / (|e1|^2 |e2|^2)

``F`` fades the penalty out as a closest point leaves its edge (over ``delta`` of the edge's
length beyond each end: edges meeting end to end overlap in their fades), ``P`` as the edges turn
parallel (``eps = 0.01``: off below 5.7 deg, full above 8.1 deg), where the line distance and
s, t are ill-conditioned; parallel edges are left to the node-triangle term of their end nodes.
The side ``s_side`` is taken when the pair enters the active set (retaken while the pair is
below the parallel fade, where the sign is noise), as for nodes. Candidates: the edges' boxes,
grown by d0 + margin + delta |e|, through :func:`box_pairs`; narrow filter on the line gap and the
parameters s, t (near-parallel pairs kept on the boxes alone).

Gradient (12,) and Hessian (12, 12) per pair are exact: the energy depends on the coordinates only
through six invariants of the edge vectors (:func:`contact_energy`); its first and second
derivatives in those are written out by the chain and quotient rules (vectorised over pairs) and
chained to the 12 coordinates; the tests check them against finite differences, including at the
threshold.
Pairs (node, triangle) are excluded when the node belongs to the triangle's facet. The active set
is rebuilt each increment from the broad phase (triangle boxes grown by ``d0`` plus a margin of
the increment's size); pairs already in the set keep their side ``s``, new ones take it from the
last converged state, and a converged increment is re-solved if the rebuilt set has a new pair with
energy (a contact the increment moved into).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from origami_spring.constants import TRIANGLE_INTERSECTION_TOL_MM
from origami_spring.solver.model import SpringModel

__all__ = [
    "CONTACT_DISTANCE_FRACTION",
    "CONTACT_EDGE_FADE",
    "CONTACT_PARALLEL_FADE",
    "CONTACT_STIFFNESS_FACTOR",
    "ContactLaw",
    "ContactSet",
    "ContactSnapshot",
    "EdgeEdgeTerm",
    "Interpenetration",
    "NodeTriangleTerm",
    "box_pairs",
    "contact_energy",
    "edge_contact_energy",
    "facet_triangles",
    "interpenetrations",
    "point_box_pairs",
    "triangle_candidate_pairs",
    "triangles_intersect",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
BoolArray = NDArray[np.bool_]

#: Contact onset distance d0 as a fraction of the sheet thickness t.
CONTACT_DISTANCE_FRACTION: float = 0.5
#: Penalty stiffness kappa as a multiple of the membrane rigidity E t, N/mm.
CONTACT_STIFFNESS_FACTOR: float = 1.0
#: Barycentric half-width delta of the smooth fade of the penalty around a triangle's edges.
CONTACT_EDGE_FADE: float = 0.05
#: sin^2 of the angle below which the edge-edge penalty is off (fully on above twice this).
CONTACT_PARALLEL_FADE: float = 0.01
#: Rebuilds of the active set (and re-solves) allowed per increment.
CONTACT_REFRESHES: int = 3


# --------------------------------------------------------------------------------------------
# triangles and broad phase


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
    """All (point, box) pairs with the point (N, 3) mm inside the closed box (B, 3) ``[lo, hi]``.

    Points sorted along their axis of largest spread; each box takes the points whose coordinate
    lies in its interval on that axis (``searchsorted``), then the other two axes are tested.
    Returns point ids (Q,) and box ids (Q,), int, in no particular order.
    """
    if points.shape[0] == 0 or lo.shape[0] == 0:
        return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
    axis = int(np.argmax(np.ptp(points, axis=0)))
    order = np.argsort(points[:, axis], kind="stable")
    coord = points[order, axis]
    start = np.searchsorted(coord, lo[:, axis], side="left")
    count = np.maximum(np.searchsorted(coord, hi[:, axis], side="right") - start, 0)
    box = np.repeat(np.arange(lo.shape[0]), count)
    first = np.repeat(np.cumsum(count) - count, count)
    point = order[np.repeat(start, count) + (np.arange(box.size) - first)]
    keep = np.all((points[point] >= lo[box]) & (points[point] <= hi[box]), axis=1)
    return point[keep].astype(np.int64), box[keep].astype(np.int64)


def _share_node(tris: IntArray, a: IntArray, b: IntArray) -> BoolArray:
    ta, tb = tris[a], tris[b]
    return np.asarray(np.any(ta[:, :, None] == tb[:, None, :], axis=(1, 2)))


def triangle_candidate_pairs(x: FloatArray, tris: IntArray, margin_mm: float = 0.0) -> IntArray:
    """Broad phase: triangle pairs (P, 2) whose boxes (grown by ``margin_mm``) overlap, no shared node."""
    v = x[tris]
    pairs = box_pairs(v.min(axis=1) - margin_mm, v.max(axis=1) + margin_mm)
    return pairs[~_share_node(tris, pairs[:, 0], pairs[:, 1])]


# --------------------------------------------------------------------------------------------
# exact triangle-triangle test


def _unit_normals(t: FloatArray) -> tuple[FloatArray, FloatArray]:
    n = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
    norm = np.linalg.norm(n, axis=1)
    return n / np.where(norm > 0, norm, 1.0)[:, None], norm


def _crossing_interval(t: FloatArray, d: FloatArray, line: FloatArray, tol: float) -> tuple[FloatArray, FloatArray]:
    """Projection on ``line`` (P, 3) of the part of triangles t (P, 3, 3) on the other plane."""
    proj = np.einsum("pvi,pi->pv", t, line)  # (P, 3)
    on = np.abs(d) <= tol
    lo = np.where(on, proj, np.inf).min(axis=1)
    hi = np.where(on, proj, -np.inf).max(axis=1)
    for i, j in ((0, 1), (1, 2), (2, 0)):
        di, dj = d[:, i], d[:, j]
        cross = ((di > tol) & (dj < -tol)) | ((di < -tol) & (dj > tol))
        s = np.where(cross, di / np.where(cross, di - dj, 1.0), 0.0)
        q = proj[:, i] + s * (proj[:, j] - proj[:, i])
        lo = np.where(cross, np.minimum(lo, q), lo)
        hi = np.where(cross, np.maximum(hi, q), hi)
    return lo, hi


def _coplanar_overlap(a: FloatArray, b: FloatArray, normal: FloatArray) -> FloatArray:
    """Smallest separating-axis overlap (P,) mm of coplanar triangles, on their six edge normals."""
    tris = (a, b)
    overlap = np.full(a.shape[0], np.inf)
    for t in tris:
        for i in range(3):
            e = t[:, (i + 1) % 3] - t[:, i]
            u = np.cross(normal, e)
            un = np.linalg.norm(u, axis=1)
            ok = un > 0
            u = u / np.where(ok, un, 1.0)[:, None]
            pa = np.einsum("pvi,pi->pv", a, u)
            pb = np.einsum("pvi,pi->pv", b, u)
            o = np.minimum(pa.max(axis=1), pb.max(axis=1)) - np.maximum(pa.min(axis=1), pb.min(axis=1))
            overlap = np.where(ok, np.minimum(overlap, o), overlap)
    return overlap


def triangles_intersect(
    a: FloatArray, b: FloatArray, tol: float = TRIANGLE_INTERSECTION_TOL_MM
) -> tuple[BoolArray, FloatArray, FloatArray]:
    """Exact interpenetration test of triangle pairs (Moller 1997 with a tolerance; module docstring).

    Parameters
    ----------
    a, b : (P, 3, 3) float, vertex coordinates, mm.
    tol : float, mm (``constants.TRIANGLE_INTERSECTION_TOL_MM``).

    Returns
    -------
    hit : (P,) bool, the triangles' interiors intersect.
    length_mm : (P,) float, length of the intersection segment (non-coplanar) or smallest in-plane
        overlap (coplanar), mm; 0 where ``hit`` is False.
    depth_mm : (P,) float, how far the shallower of the two pokes through the other's plane, mm.
    """
    a = np.asarray(a, dtype=float).reshape(-1, 3, 3)
    b = np.asarray(b, dtype=float).reshape(-1, 3, 3)
    na, area_a = _unit_normals(a)
    nb, area_b = _unit_normals(b)
    scale = np.maximum(np.abs(a).max(axis=(1, 2)), np.abs(b).max(axis=(1, 2))) + 1.0
    proper = (area_a > 1e-14 * scale**2) & (area_b > 1e-14 * scale**2)  # degenerate triangles never hit
    da = np.einsum("pvi,pi->pv", a - b[:, :1], nb)  # A's vertices to B's plane
    db = np.einsum("pvi,pi->pv", b - a[:, :1], na)
    coplanar = proper & (np.all(np.abs(da) <= tol, axis=1) | np.all(np.abs(db) <= tol, axis=1))
    straddle = (da.min(axis=1) < -tol) & (da.max(axis=1) > tol) & (db.min(axis=1) < -tol) & (db.max(axis=1) > tol)
    line = np.cross(na, nb)
    ln = np.linalg.norm(line, axis=1)
    general = proper & ~coplanar & straddle & (ln > 1e-12)
    line = line / np.where(ln > 0, ln, 1.0)[:, None]
    lo_a, hi_a = _crossing_interval(a, da, line, tol)
    lo_b, hi_b = _crossing_interval(b, db, line, tol)
    seg = np.minimum(hi_a, hi_b) - np.maximum(lo_a, lo_b)
    cop = np.zeros(a.shape[0])
    if np.any(coplanar):
        cop[coplanar] = _coplanar_overlap(a[coplanar], b[coplanar], na[coplanar])
    length = np.where(general, seg, np.where(coplanar, cop, 0.0))
    hit = (general | coplanar) & (length > tol)
    poke_a = np.minimum(da.max(axis=1), -da.min(axis=1))
    poke_b = np.minimum(db.max(axis=1), -db.min(axis=1))
    depth = np.where(hit & general, np.minimum(poke_a, poke_b), 0.0)
    return hit, np.where(hit, length, 0.0), depth


@dataclass(frozen=True)
class Interpenetration:
    """Interpenetrating triangle pairs of one configuration.

    Attributes
    ----------
    triangles : (P, 2) int, fan-triangle ids (rows of :func:`facet_triangles`).
    facets : (P, 2) int, their facet ids.
    length_mm : (P,) float, intersection segment length (or coplanar overlap), mm.
    depth_mm : (P,) float, penetration depth through the other's plane, mm.
    candidates : int, pairs tested exactly after the broad phase.
    """

    triangles: IntArray
    facets: IntArray
    length_mm: FloatArray
    depth_mm: FloatArray
    candidates: int

    @property
    def count(self) -> int:
        return int(self.triangles.shape[0])

    def worst(self, n: int = 5) -> list[dict[str, Any]]:
        """The ``n`` deepest pairs (then longest), JSON-ready."""
        order = np.lexsort((-self.length_mm, -self.depth_mm))[:n]
        return [
            {
                "triangles": [int(t) for t in self.triangles[i]],
                "facets": [int(f) for f in self.facets[i]],
                "depth_mm": float(self.depth_mm[i]),
                "length_mm": float(self.length_mm[i]),
            }
            for i in order
        ]


def interpenetrations(model: SpringModel, x: FloatArray, tol: float = TRIANGLE_INTERSECTION_TOL_MM) -> Interpenetration:
    """Interpenetrating pairs of fan triangles (no shared node) at ``x`` (N, 3) mm."""
    tris, facet = facet_triangles(model)
    pairs = triangle_candidate_pairs(x, tris, margin_mm=tol)
    hit, length, depth = triangles_intersect(x[tris[pairs[:, 0]]], x[tris[pairs[:, 1]]], tol)
    p = pairs[hit]
    return Interpenetration(p, facet[p], length[hit], depth[hit], int(pairs.shape[0]))


# --------------------------------------------------------------------------------------------
# penalty energy, gradient and Hessian


Num = Any  # FloatArray (or a float): the component-wise energy law below


def _apply(a: Num, f: Callable[[FloatArray], tuple[FloatArray, FloatArray, FloatArray]]) -> Num:
    return f(np.asarray(a))[0]


def _sqrt(v: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    s = np.sqrt(v)
    return s, 0.5 / s, -0.25 / (s * v)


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


def _penalty(d0: float) -> Callable[[FloatArray], tuple[FloatArray, FloatArray, FloatArray]]:
    """phi(g) = (d0 - g)^3 / (3 d0) below d0, else 0, with phi', phi''."""

    def f(g: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        r = np.maximum(d0 - g, 0.0)
        return r**3 / (3.0 * d0), -(r**2) / d0, 2.0 * r / d0

    return f


def _cross(u: list[Num], w: list[Num]) -> list[Num]:
    return [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]]


def _dot(u: list[Num], w: list[Num]) -> Num:
    return u[0] * w[0] + u[1] * w[1] + u[2] * w[2]


@dataclass(frozen=True)
class ContactLaw:
    """Parameters of the node-triangle penalty (module docstring).

    Attributes
    ----------
    d0_mm : float, onset gap d0, mm.
    stiffness_N_per_mm : float, kappa, N/mm.
    fade : float, barycentric half-width delta of the edge fade (also of the edge-edge parameters).
    parallel : float, eps of the edge-edge parallel fade (sin^2 of the angle from eps to 2 eps).
    """

    d0_mm: float
    stiffness_N_per_mm: float
    fade: float = CONTACT_EDGE_FADE
    parallel: float = CONTACT_PARALLEL_FADE

    @classmethod
    def for_model(cls, model: SpringModel) -> ContactLaw:
        """Defaults: d0 = 0.5 t, kappa = E t (:data:`CONTACT_DISTANCE_FRACTION`, ...FACTOR)."""
        t = model.design.material.thickness_mm
        return cls(CONTACT_DISTANCE_FRACTION * t, CONTACT_STIFFNESS_FACTOR * model.stiffness.membrane_N_per_mm)


def _pair_law(xs: list[list[Num]], side: FloatArray, law: ContactLaw) -> Num:
    """U (mJ) of pairs from coordinates [p, a, b, c] (each a list of 3 components)."""
    p, a, b, c = xs
    e1 = [b[i] - a[i] for i in range(3)]
    e2 = [c[i] - a[i] for i in range(3)]
    r = [p[i] - a[i] for i in range(3)]
    n = _cross(e1, e2)
    nn = _dot(n, n)
    gap = _dot(r, n) / _apply(nn, _sqrt) * side
    lam_b = _dot(n, _cross(r, e2)) / nn
    lam_c = _dot(n, _cross(e1, r)) / nn
    lam_a = 1.0 - lam_b - lam_c
    fade = _fade(law.fade)
    w = _apply(lam_a, fade) * _apply(lam_b, fade) * _apply(lam_c, fade)
    return w * _apply(gap, _penalty(law.d0_mm)) * law.stiffness_N_per_mm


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
    """q = (g, lambda_b, lambda_c) from the invariants y (P, 6): g = s D / |n|, lambda_b = N_b / |n|^2,
    lambda_c = N_c / |n|^2 (|n|^2 = AB - C^2, N_b = EB - CF, N_c = AF - EC). Returns g (P,),
    [lambda_b, lambda_c], their gradients [(P, 6)] * 3 and Hessians [(P, 6, 6)] * 3 over y."""
    m = y.shape[0]
    d, a, b, c, e, f = y.T
    z = np.zeros(m)
    nn, nb, nc = a * b - c * c, e * b - c * f, a * f - e * c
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
    """U (P,) mJ, dU/dy (P, 6) and d2U/dy2 (P, 6, 6) from the invariants y (P, 6) = (D, A, B, C, E, F).

    Closed-form chain rule (:func:`contact_energy`): |n|^2, N_b, N_c are quadratic in y (constant
    Hessians); g = s D |n|^-1, lambda_b = N_b / |n|^2, lambda_c = N_c / |n|^2 by the quotient rule;
    U = kappa S(lambda_a) S(lambda_b) S(lambda_c) phi(g) with lambda_a = 1 - lambda_b - lambda_c.
    """
    gap, lams, grads, hessians = _plane_coordinates(y, side)
    fade = _fade(law.fade)
    sa, sa1, sa2 = fade(1.0 - lams[0] - lams[1])
    sb, sb1, sb2 = fade(lams[0])
    sc, sc1, sc2 = fade(lams[1])
    ph, ph1, ph2 = _penalty(law.d0_mm)(gap)
    k = law.stiffness_N_per_mm
    w = sa * sb * sc
    w_b = (sa * sb1 - sa1 * sb) * sc
    w_c = (sa * sc1 - sa1 * sc) * sb
    w_bb = (sa2 * sb - 2.0 * sa1 * sb1 + sa * sb2) * sc
    w_cc = (sa2 * sc - 2.0 * sa1 * sc1 + sa * sc2) * sb
    w_bc = sa2 * sb * sc - sa1 * sb * sc1 - sa1 * sb1 * sc + sa * sb1 * sc1
    f1 = k * np.stack([w * ph1, w_b * ph, w_c * ph], axis=1)  # dU/dq (P, 3)
    f2 = k * np.stack(
        [
            np.stack([w * ph2, w_b * ph1, w_c * ph1], axis=1),
            np.stack([w_b * ph1, w_bb * ph, w_bc * ph], axis=1),
            np.stack([w_c * ph1, w_bc * ph, w_cc * ph], axis=1),
        ],
        axis=1,
    )  # d2U/dq2 (P, 3, 3)
    qg = np.stack(grads, axis=1)  # (P, 3, 6)
    u_y = np.einsum("pk,pki->pi", f1, qg)
    u_yy = qg.transpose(0, 2, 1) @ f2 @ qg + np.einsum("pk,pkij->pij", f1, np.stack(hessians, axis=1))
    return k * w * ph, u_y, u_yy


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

    The energy (module docstring) depends on the coordinates only through the edge variables
    v = (r, e1, e2) = (p - a, b - a, c - a) and, through them, through six invariants
    y = (D, A, B, C, E, F) = (r.(e1 x e2), e1.e1, e2.e2, e1.e2, r.e1, r.e2): |n|^2 = AB - C^2,
    g = s D / |n|, lambda_b = (EB - CF) / |n|^2, lambda_c = (AF - EC) / |n|^2. U_y (P, 6) and
    U_yy (P, 6, 6) are written out in :func:`_reduced_law`; the chain rule then gives
    dU/dv = U_y J and d2U/dv2 = J^T U_yy J + sum_k U_y,k d2y_k/dv2 (J = dy/dv (6, 9); the
    d2y_k/dv2 are constant except D's, which is linear in v), and the pair dofs by the constant
    map v = M (p, a, b, c).
    """
    pts = x[pairs]  # (P, 4, 3)
    if order == 0:
        return np.asarray(_pair_law([[pts[:, v, i] for i in range(3)] for v in range(4)], side, law)), None, None
    r, e1, e2 = pts[:, 0] - pts[:, 1], pts[:, 2] - pts[:, 1], pts[:, 3] - pts[:, 1]
    y, jac = _invariants(r, e1, e2)
    energy, u_y, u_yy = _reduced_law(y, np.asarray(side, dtype=float), law)
    return (energy, *_chain(r, e1, e2, jac, u_y, u_yy if order == 2 else None, _EDGE_MAP))


def _invariant_values(r: FloatArray, e1: FloatArray, e2: FloatArray) -> FloatArray:
    """y (P, 6) = (r.(e1 x e2), e1.e1, e2.e2, e1.e2, r.e1, r.e2) alone (no Jacobian)."""
    dot = _rowdot
    return np.stack([dot(r, np.cross(e1, e2)), dot(e1, e1), dot(e2, e2), dot(e1, e2), dot(r, e1), dot(r, e2)], axis=1)


def _invariants(r: FloatArray, e1: FloatArray, e2: FloatArray) -> tuple[FloatArray, FloatArray]:
    """y (P, 6) = (r.(e1 x e2), e1.e1, e2.e2, e1.e2, r.e1, r.e2) and J = dy/dv (P, 6, 9), v = (r, e1, e2)."""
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
    y = np.stack([dot(r, n), dot(e1, e1), dot(e2, e2), dot(e1, e2), dot(r, e1), dot(r, e2)], axis=1)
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


def _segment_factor(delta: float) -> Callable[[FloatArray], tuple[FloatArray, FloatArray, FloatArray]]:
    """F(l) = S(l) S(1 - l) (S of :func:`_fade`): 1 inside [delta, 1 - delta], 0 outside [-delta, 1 + delta]."""
    fade = _fade(delta)

    def f(lam: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        s, s1, s2 = fade(lam)
        t, t1, t2 = fade(1.0 - lam)
        return s * t, s1 * t - s * t1, s2 * t - 2.0 * s1 * t1 + s * t2

    return f


def _parallel_factor(eps: float) -> Callable[[FloatArray], tuple[FloatArray, FloatArray, FloatArray]]:
    """P(q) = smootherstep((q - eps) / eps) on q = sin^2 of the edges' angle: 0 below eps, 1 above 2 eps."""
    fade = _fade(0.5 * eps)
    return lambda q: fade(q - 1.5 * eps)


def _segment_values(y: FloatArray, side: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """(g, s, t, sin^2) (each (P,)) of edge pairs from the invariants y (P, 6); |n| > 0 assumed."""
    d, a, b, c, e, f = y.T
    nn = a * b - c * c
    return side * d / np.sqrt(nn), (e * b - c * f) / nn, (a * f - e * c) / nn, nn / (a * b)


def _segment_law(
    y: FloatArray, side: FloatArray, law: ContactLaw, order: int
) -> tuple[FloatArray, FloatArray | None, FloatArray | None]:
    """U (P,) mJ, dU/dy (P, 6), d2U/dy2 (P, 6, 6) of edge pairs: U = kappa phi(g) F(s) F(t) P(sin^2).

    Pairs below the parallel fade (sin^2 <= eps, where U and its derivatives vanish identically)
    are not evaluated (their line parameters are ill-conditioned there)."""
    m = y.shape[0]
    a, b, c = y[:, 1], y[:, 2], y[:, 3]
    prod = a * b
    sin2 = np.where(prod > 0.0, (prod - c * c) / np.where(prod > 0.0, prod, 1.0), 0.0)
    ok = sin2 > law.parallel
    energy = np.zeros(m)
    u_y = np.zeros((m, 6)) if order >= 1 else None
    u_yy = np.zeros((m, 6, 6)) if order >= 2 else None
    if not np.any(ok):
        return energy, u_y, u_yy
    yk, sk = y[ok], side[ok]
    seg, par, pen = _segment_factor(law.fade), _parallel_factor(law.parallel), _penalty(law.d0_mm)
    k = law.stiffness_N_per_mm
    if order == 0:
        g, s, t, q = _segment_values(yk, sk)
        energy[ok] = k * pen(g)[0] * seg(s)[0] * seg(t)[0] * par(q)[0]
        return energy, None, None
    gap, lams, grads, hessians = _plane_coordinates(yk, sk)
    # q4 = sin^2 = |n|^2 h, h = 1 / (A B)
    n = yk.shape[0]
    a, b, c = yk[:, 1], yk[:, 2], yk[:, 3]
    z = np.zeros(n)
    nn, h = a * b - c * c, 1.0 / (a * b)
    g_nn = np.stack([z, b, a, -2.0 * c, z, z], axis=1)
    g_h = np.stack([z, -h / a, -h / b, z, z, z], axis=1)
    h_h = np.zeros((n, 6, 6))
    h_h[:, 1, 1], h_h[:, 2, 2] = 2.0 * h / a**2, 2.0 * h / b**2
    h_h[:, 1, 2] = h_h[:, 2, 1] = h * h
    grads.append(h[:, None] * g_nn + nn[:, None] * g_h)
    hessians.append(h[:, None, None] * _H_NN + _dyadic(g_nn, g_h) + nn[:, None, None] * h_h)
    vals = [pen(gap), seg(lams[0]), seg(lams[1]), par(nn * h)]
    v0 = np.stack([v[0] for v in vals], axis=1)  # (P, 4) factor values, first and second derivatives
    v1 = np.stack([v[1] for v in vals], axis=1)
    v2 = np.stack([v[2] for v in vals], axis=1)
    f1 = np.zeros((n, 4))
    f2 = np.zeros((n, 4, 4))
    for i in range(4):
        rest_i = np.prod(np.delete(v0, i, axis=1), axis=1)
        f1[:, i] = k * v1[:, i] * rest_i
        f2[:, i, i] = k * v2[:, i] * rest_i
        for j in range(i + 1, 4):
            rest_ij = np.prod(np.delete(v0, [i, j], axis=1), axis=1)
            f2[:, i, j] = f2[:, j, i] = k * v1[:, i] * v1[:, j] * rest_ij
    qg = np.stack(grads, axis=1)  # (P, 4, 6)
    energy[ok] = k * np.prod(v0, axis=1)
    assert u_y is not None
    u_y[ok] = np.einsum("pk,pki->pi", f1, qg)
    if u_yy is not None:
        u_yy[ok] = qg.transpose(0, 2, 1) @ f2 @ qg + np.einsum("pk,pkij->pij", f1, np.stack(hessians, axis=1))
    return energy, u_y, u_yy


def edge_contact_energy(
    x: FloatArray, pairs: IntArray, side: FloatArray, law: ContactLaw, *, order: int = 2
) -> tuple[FloatArray, FloatArray | None, FloatArray | None]:
    """Penalty energy of edge-edge pairs, vectorised (module docstring, "edge-edge").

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
    if order == 0:
        return _segment_law(_invariant_values(r, e1, e2), np.asarray(side, dtype=float), law, 0)
    y, jac = _invariants(r, e1, e2)
    energy, u_y, u_yy = _segment_law(y, np.asarray(side, dtype=float), law, order)
    if u_y is None:
        return energy, None, None
    return (energy, *_chain(r, e1, e2, jac, u_y, u_yy, _SEGMENT_MAP))


def _rowdot(u: FloatArray, w: FloatArray) -> FloatArray:
    return np.asarray(np.einsum("pi,pi->p", u, w))


# --------------------------------------------------------------------------------------------
# active set and assembly


#: An active set as taken by :meth:`ContactSet.snapshot`: node-triangle (keys, pairs, side), then edge-edge.
ContactSnapshot = tuple[IntArray, IntArray, FloatArray, IntArray, IntArray, FloatArray]


@dataclass
class ContactSet:
    """The active node-triangle pairs of the penalty, rebuilt each increment (mutable).

    Attributes
    ----------
    model : SpringModel
    law : ContactLaw
    triangles : (T, 3) int, fan triangles; triangle_facet : (T,) int, their facets.
    pairs : (P, 4) int, (node, a, b, c); keys : (P,) int, node * T + triangle, sorted.
    side : (P,) float, +-1.
    edges : bool, also the edge-edge pairs (:func:`edge_contact_energy`; default True).
    segments : (S, 2) int, the fan triangles' edges (boundary and spokes), sorted node ids.
    segment_pairs : (Q, 4) int, (p0, p1, q0, q1); segment_keys : (Q,) int, i * S + j (i < j), sorted.
    segment_side : (Q,) float, +-1.
    """

    model: SpringModel
    law: ContactLaw
    edges: bool = True
    segments: IntArray = field(init=False)
    segment_keys: IntArray = field(init=False)
    segment_pairs: IntArray = field(init=False)
    segment_side: FloatArray = field(init=False)
    triangles: IntArray = field(init=False)
    triangle_facet: IntArray = field(init=False)
    keys: IntArray = field(init=False)
    pairs: IntArray = field(init=False)
    side: FloatArray = field(init=False)

    def __post_init__(self) -> None:
        self.triangles, self.triangle_facet = facet_triangles(self.model)
        fn = self.model.facet_nodes
        inc = np.concatenate(
            [
                np.stack([fn.ravel(), np.repeat(np.arange(fn.shape[0]), fn.shape[1])], axis=1),
                np.stack([self.model.facet_centre, np.arange(fn.shape[0])], axis=1),
            ]
        )
        self._incidence_keys = np.unique(inc[:, 0] * fn.shape[0] + inc[:, 1])
        self.keys = np.zeros(0, dtype=np.int64)
        self.pairs = np.zeros((0, 4), dtype=np.int64)
        self.side = np.zeros(0)
        t = self.triangles
        segs = np.sort(np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]]), axis=1)
        self.segments = np.unique(segs, axis=0).astype(np.int64)
        self.segment_keys = np.zeros(0, dtype=np.int64)
        self.segment_pairs = np.zeros((0, 4), dtype=np.int64)
        self.segment_side = np.zeros(0)
        self._cache: tuple[FloatArray, FloatArray] | None = None
        self._segment_cache: tuple[FloatArray, FloatArray] | None = None

    def pair_energies(self, x: FloatArray) -> FloatArray:
        """Energy (P,) mJ of each active pair at ``x`` (N, 3) mm; the last evaluation is cached (the
        Newton iteration asks for the energy of the accepted line-search point, then its tangent)."""
        if self._cache is not None and np.array_equal(self._cache[0], x):
            return self._cache[1]
        e, _, _ = contact_energy(x, self.pairs, self.side, self.law, order=0)
        self._cache = (x.copy(), e)
        return e

    def segment_energies(self, x: FloatArray) -> FloatArray:
        """Energy (Q,) mJ of each active edge pair at ``x`` (N, 3) mm (last evaluation cached)."""
        if self._segment_cache is not None and np.array_equal(self._segment_cache[0], x):
            return self._segment_cache[1]
        e, _, _ = edge_contact_energy(x, self.segment_pairs, self.segment_side, self.law, order=0)
        self._segment_cache = (x.copy(), e)
        return e

    def segment_candidates(self, x: FloatArray, margin_mm: float) -> IntArray:
        """(Q, 2) int edge pairs (i < j, rows of ``segments``) whose boxes, grown by d0 + margin and
        the parameter fade, overlap (the broad phase :func:`box_pairs`); pairs sharing a node dropped."""
        v = x[self.segments]  # (S, 2, 3)
        span = np.linalg.norm(v[:, 1] - v[:, 0], axis=1)
        grow = (self.law.d0_mm + margin_mm + self.law.fade * span)[:, None]
        pairs = box_pairs(v.min(axis=1) - grow, v.max(axis=1) + grow)
        sa, sb = self.segments[pairs[:, 0]], self.segments[pairs[:, 1]]
        shared = np.any(sa[:, :, None] == sb[:, None, :], axis=(1, 2))
        return pairs[~shared]

    def _segment_near(self, x: FloatArray, pairs: IntArray, side: FloatArray, margin_mm: float) -> BoolArray:
        """Narrow filter: edge pairs whose line gap (on their side) is below d0 + margin and whose closest
        points lie within ``delta + margin / length`` of each edge; near-parallel pairs (sin^2 below
        twice the parallel fade, ill-conditioned parameters) are kept on the broad phase alone,
        those below half of it dropped (a pair turning into the fade during an increment enters at
        the rebuild after it and has the increment re-solved)."""
        p0, p1, q0, q1 = (x[pairs[:, i]] for i in range(4))
        y = _invariant_values(p0 - q0, p0 - p1, q1 - q0)
        a, b, c = y[:, 1], y[:, 2], y[:, 3]
        sin2 = (a * b - c * c) / (a * b)
        par = sin2 <= 2.0 * self.law.parallel
        safe = np.where(par[:, None], np.array([1.0, 1.0, 1.0, 0.0, 0.0, 0.0]), y)
        g, s, t, _ = _segment_values(safe, side)
        ls, lt = np.sqrt(a), np.sqrt(b)
        reach = (np.abs(s - 0.5) <= 0.5 + self.law.fade + margin_mm / ls) & (
            np.abs(t - 0.5) <= 0.5 + self.law.fade + margin_mm / lt
        )
        turning = sin2 > 0.5 * self.law.parallel  # well below the fade: no energy within an increment
        return np.asarray(turning & (par | ((g <= self.law.d0_mm + margin_mm) & reach)))

    def _rebuild_segments(self, x: FloatArray, x_side: FloatArray, margin_mm: float) -> bool:
        cand = self.segment_candidates(x, margin_mm)
        keys = cand[:, 0] * self.segments.shape[0] + cand[:, 1]
        order = np.argsort(keys)
        keys, cand = keys[order], cand[order]
        pairs = np.concatenate([self.segments[cand[:, 0]], self.segments[cand[:, 1]]], axis=1)
        p0, p1, q0, q1 = (x_side[pairs[:, i]] for i in range(4))
        u, v = p0 - p1, q1 - q0  # e1, e2 of edge_contact_energy
        n = np.cross(u, v)
        side = np.where(np.einsum("pi,pi->p", p0 - q0, n) < 0.0, -1.0, 1.0)
        # an old pair keeps its side unless it was (near) parallel at x_side, where the sign is noise
        sin2 = np.einsum("pi,pi->p", n, n) / (np.einsum("pi,pi->p", u, u) * np.einsum("pi,pi->p", v, v))
        old = np.zeros(keys.size, dtype=bool)
        if self.segment_keys.size:
            pos = np.minimum(np.searchsorted(self.segment_keys, keys), self.segment_keys.size - 1)
            old = (self.segment_keys[pos] == keys) & (sin2 > self.law.parallel)
            side = np.where(old, self.segment_side[pos], side)
        near = self._segment_near(x, pairs, side, margin_mm)
        keys, pairs, side, old = keys[near], pairs[near], side[near], old[near]
        self.segment_keys, self.segment_pairs, self.segment_side = keys, pairs, side
        self._segment_cache = None
        new = ~old
        if not np.any(new):
            return False
        e, _, _ = edge_contact_energy(x, pairs[new], side[new], self.law, order=0)
        return bool(np.any(e > 0.0))

    def candidates(self, x: FloatArray, margin_mm: float) -> IntArray:
        """(Q, 2) int (node, triangle) pairs within d0 + margin of the triangle's grown box."""
        v = x[self.triangles]
        span = np.linalg.norm(v[:, 1:] - v[:, :1], axis=2).max(axis=1)
        grow = (self.law.d0_mm + margin_mm + 2.0 * self.law.fade * span)[:, None]
        node, tri = point_box_pairs(x, v.min(axis=1) - grow, v.max(axis=1) + grow)
        nf = self.model.facet_nodes.shape[0]
        own = np.isin(node * nf + self.triangle_facet[tri], self._incidence_keys)
        return np.stack([node[~own], tri[~own]], axis=1).astype(np.int64)

    def _near(self, x: FloatArray, pairs: IntArray, side: FloatArray, margin_mm: float) -> BoolArray:
        """Narrow filter of the broad phase: pairs the node can reach within ``margin_mm``.

        Kept when the gap on the pair's side is below d0 + margin (a node through the plane is
        always kept) and each barycentric coordinate of its projection is above
        ``-(delta + margin / h_i)``, h_i the triangle's height over the edge opposite vertex i.
        """
        p, a, b, c = (x[pairs[:, i]] for i in range(4))
        n = np.cross(b - a, c - a)
        nn = np.einsum("pi,pi->p", n, n)
        gap = side * np.einsum("pi,pi->p", p - a, n) / np.sqrt(nn)
        r = p - a
        lam_b = np.einsum("pi,pi->p", n, np.cross(r, c - a)) / nn
        lam_c = np.einsum("pi,pi->p", n, np.cross(b - a, r)) / nn
        lam = np.stack([1.0 - lam_b - lam_c, lam_b, lam_c], axis=1)
        opposite = np.stack([c - b, a - c, b - a], axis=1)  # (P, 3, 3): edge opposite vertex i
        height = np.sqrt(nn)[:, None] / np.linalg.norm(opposite, axis=2)
        reach = np.all(lam >= -(self.law.fade + margin_mm / height), axis=1)
        return np.asarray((gap <= self.law.d0_mm + margin_mm) & reach)

    def _signs(self, x: FloatArray, pairs: IntArray) -> FloatArray:
        p, a, b, c = (x[pairs[:, i]] for i in range(4))
        d = np.einsum("pi,pi->p", p - a, np.cross(b - a, c - a))
        return np.where(d < 0.0, -1.0, 1.0)

    def rebuild(self, x: FloatArray, x_side: FloatArray, margin_mm: float) -> bool:
        """Rebuild the set at ``x``; new pairs take their side at ``x_side`` (last converged state).

        Returns True when a new pair (node-triangle or edge-edge) already carries energy at ``x``
        (the solve must be repeated).
        """
        moved = self._rebuild_segments(x, x_side, margin_mm) if self.edges else False
        cand = self.candidates(x, margin_mm)
        n_tri = self.triangles.shape[0]
        keys = cand[:, 0] * n_tri + cand[:, 1]
        order = np.argsort(keys)
        keys, cand = keys[order], cand[order]
        pairs = np.concatenate([cand[:, :1], self.triangles[cand[:, 1]]], axis=1)
        side = self._signs(x_side, pairs)
        old = np.zeros(keys.size, dtype=bool)
        if self.keys.size:
            pos = np.minimum(np.searchsorted(self.keys, keys), self.keys.size - 1)
            old = self.keys[pos] == keys
            side = np.where(old, self.side[pos], side)
        near = self._near(x, pairs, side, margin_mm)
        keys, pairs, side, old = keys[near], pairs[near], side[near], old[near]
        self.keys, self.pairs, self.side = keys, pairs, side
        self._cache = None
        new = ~old
        if not np.any(new):
            return moved
        e, _, _ = contact_energy(x, pairs[new], side[new], self.law, order=0)
        return moved or bool(np.any(e > 0.0))

    def energy(self, x: FloatArray) -> float:
        """Penalty energy (mJ) of the active set: node-triangle plus edge-edge pairs."""
        e = float(self.pair_energies(x).sum()) if self.keys.size else 0.0
        if self.segment_keys.size:
            e += float(self.segment_energies(x).sum())
        return e

    def _live_pairs(self, x: FloatArray, order: int) -> list[tuple[IntArray, FloatArray, FloatArray | None]]:
        """(dofs (P, 12), gradients (P, 12), Hessians (P, 12, 12) or None) of the pairs with energy:
        node-triangle then edge-edge; the energy of each group is added to ``self._live_energy``."""
        out: list[tuple[IntArray, FloatArray, FloatArray | None]] = []
        self._live_energy = 0.0
        groups = [(self.pairs, self.side, self.pair_energies, contact_energy)]
        if self.segment_keys.size:
            groups.append((self.segment_pairs, self.segment_side, self.segment_energies, edge_contact_energy))
        for pairs, side, energies, law in groups:
            if pairs.shape[0] == 0:
                continue
            live = energies(x) > 0.0
            if not np.any(live):
                continue
            pr = pairs[live]
            e, ge, he = law(x, pr, side[live], self.law, order=order)
            assert ge is not None
            self._live_energy += float(e.sum())
            out.append(((3 * pr[:, :, None] + np.arange(3)).reshape(-1, 12), ge, he))
        return out

    def gradient_and_hessian(self, x: FloatArray, n_dofs: int) -> tuple[float, FloatArray, sp.csr_matrix | None]:
        """Energy (mJ), gradient (3N,) N and Hessian (3N, 3N) N/mm (None when no pair is active)."""
        g = np.zeros(n_dofs)
        live = self._live_pairs(x, 2)
        if not live:
            return 0.0, g, None
        dofs = np.concatenate([d for d, _, _ in live])
        ge = np.concatenate([v for _, v, _ in live])
        he = np.concatenate([h for _, _, h in live if h is not None])
        g += np.bincount(dofs.ravel(), ge.ravel(), minlength=n_dofs)
        rows = np.repeat(dofs, 12, axis=1).ravel()
        cols = np.tile(dofs, (1, 12)).ravel()
        k = sp.csr_matrix((he.ravel(), (rows, cols)), shape=(n_dofs, n_dofs))
        return self._live_energy, g, k

    def gradient(self, x: FloatArray, n_dofs: int) -> FloatArray:
        """Gradient (3N,) N of the penalty (no Hessian)."""
        g = np.zeros(n_dofs)
        for dofs, ge, _ in self._live_pairs(x, 1):
            g += np.bincount(dofs.ravel(), ge.ravel(), minlength=n_dofs)
        return g

    def snapshot(self) -> ContactSnapshot:
        """The active set (keys, pairs, side of both kinds), to be put back by :meth:`restore`."""
        return (self.keys, self.pairs, self.side, self.segment_keys, self.segment_pairs, self.segment_side)

    def restore(self, state: ContactSnapshot) -> None:
        """Put back an active set taken by :meth:`snapshot` (e.g. to record a point later)."""
        self.keys, self.pairs, self.side, self.segment_keys, self.segment_pairs, self.segment_side = state
        self._cache = None
        self._segment_cache = None

    def terms(self) -> tuple[NodeTriangleTerm, EdgeEdgeTerm]:
        """The active set as energy terms (values: a later rebuild does not change them)."""
        return (
            NodeTriangleTerm(self.pairs, self.side, self.law),
            EdgeEdgeTerm(self.segment_pairs, self.segment_side, self.law),
        )

    @property
    def size(self) -> int:
        """Active pairs, node-triangle plus edge-edge."""
        return int(self.keys.size + self.segment_keys.size)


@dataclass(frozen=True)
class NodeTriangleTerm:
    """Node-triangle penalty pairs as an energy term (:mod:`.terms` protocol), group "contact".

    Attributes
    ----------
    pairs : (P, 4) int (node, a, b, c); side : (P,) float, +-1; law : ContactLaw; dofs : (P, 12) int.
    """

    pairs: IntArray
    side: FloatArray
    law: ContactLaw
    group: str = "contact"
    dofs: IntArray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        from origami_spring.solver.terms import node_dofs

        object.__setattr__(self, "dofs", node_dofs(self.pairs))

    def evaluate(self, x: FloatArray, order: int) -> tuple[FloatArray, FloatArray, FloatArray]:
        if self.pairs.shape[0] == 0:
            return np.zeros(0), np.zeros((0, 12)), np.zeros((0, 12, 12))
        e, g, h = contact_energy(x, self.pairs, self.side, self.law, order=order)
        return e, g if g is not None else np.zeros((0, 12)), h if h is not None else np.zeros((0, 12, 12))


@dataclass(frozen=True)
class EdgeEdgeTerm:
    """Edge-edge penalty pairs as an energy term (:mod:`.terms` protocol), group "contact".

    Attributes
    ----------
    pairs : (P, 4) int (p0, p1, q0, q1); side : (P,) float, +-1; law : ContactLaw; dofs : (P, 12) int.
    """

    pairs: IntArray
    side: FloatArray
    law: ContactLaw
    group: str = "contact"
    dofs: IntArray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        from origami_spring.solver.terms import node_dofs

        object.__setattr__(self, "dofs", node_dofs(self.pairs))

    def evaluate(self, x: FloatArray, order: int) -> tuple[FloatArray, FloatArray, FloatArray]:
        if self.pairs.shape[0] == 0:
            return np.zeros(0), np.zeros((0, 12)), np.zeros((0, 12, 12))
        e, g, h = edge_contact_energy(x, self.pairs, self.side, self.law, order=order)
        return e, g if g is not None else np.zeros((0, 12)), h if h is not None else np.zeros((0, 12, 12))
