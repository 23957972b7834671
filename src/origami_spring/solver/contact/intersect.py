"""Exact triangle-triangle interpenetration test (Moller 1997 with a tolerance), vectorised over pairs.

A broad phase (:func:`.broad.triangle_candidate_pairs`) gives the candidate pairs of fan triangles;
pairs that share a node are dropped (they meet at that node or along an edge by construction; the
two panels of a hinge passing through flat are counted separately, ``hinge_pass_through``). Each
remaining pair gets the exact test of Moller (1997, "A fast triangle-triangle intersection test",
JGT 2(2)):

* signed distances ``d`` of each triangle's vertices to the other's plane (unit normal, mm); a
  distance within ``TRIANGLE_INTERSECTION_TOL_MM`` counts as on the plane;
* non-coplanar: both triangles must straddle the other's plane; each triangle's crossing of the
  other plane is a segment on the line ``L = n_A x n_B``; the triangles interpenetrate when the two
  segments overlap by more than tol;
* coplanar (every ``|d| <= tol``): the separating-axis test in the common plane on the six edge
  normals; they interpenetrate when every projected overlap exceeds tol.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from origami_spring.constants import TRIANGLE_INTERSECTION_TOL_MM
from origami_spring.solver.contact.broad import facet_triangles, triangle_candidate_pairs
from origami_spring.solver.model import SpringModel, check_model

__all__ = ["Interpenetration", "interpenetrations", "triangles_intersect"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
BoolArray = NDArray[np.bool_]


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
    check_model(model)
    tris, facet = facet_triangles(model)
    pairs = triangle_candidate_pairs(x, tris, margin_mm=tol)
    hit, length, depth = triangles_intersect(x[tris[pairs[:, 0]]], x[tris[pairs[:, 1]]], tol)
    p = pairs[hit]
    return Interpenetration(p, facet[p], length[hit], depth[hit], int(pairs.shape[0]))
