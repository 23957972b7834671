"""The whole folded spring in 3D, and its folding angles, from the kinematics.

Vertex positions (ERRATA, "How the whole spring is assembled"; S15, S18, S21 generalised)::

    H_s     = (r cos(s beta),          r sin(s beta),          s a sin(phi'))
    L_{t,j} = (r cos(t beta - j alpha), r sin(t beta - j alpha), t a sin(phi') + j a sin(phi))

Every edge has length a at every z~ (the continuum model's first assumption); the facets are not
flat (ERRATA 7). All functions broadcast over an array of z~ values, and the private ``_*`` kernels
accept complex z~ so that derivatives are taken exactly by the complex step.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from origami_spring.constants import COMPLEX_STEP
from origami_spring.geometry.design import Design
from origami_spring.geometry.kinematics import Kinematics, arc_angles, check_z, kinematics, sin_phi_prime
from origami_spring.geometry.topology import Topology, topology

__all__ = ["FoldAngles", "FoldedSpring", "fold", "folding_angle_derivatives", "folding_angles"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class FoldedSpring:
    """The folded spring at m extension ratios.

    Attributes
    ----------
    design : Design
    topology : Topology
    kinematics : Kinematics, arrays of shape (m,)
    vertices_coords : (m, V, 3) float, mm (FOLD's name, one frame per z~); axis along +z, bottom
        lattice vertex H_0 at (r, 0, 0).
    """

    design: Design
    topology: Topology
    kinematics: Kinematics
    vertices_coords: FloatArray

    @property
    def z(self) -> FloatArray:
        return self.kinematics.z

    def faces_coords(self, i: int = 0) -> FloatArray:
        """(F, 2k, 3) float, mm: each facet's vertices at the i-th extension."""
        return self.vertices_coords[i][self.topology.faces_vertices]

    def edge_lengths(self) -> FloatArray:
        """(m, E) float, mm: length of every edge (= a for polygon edges)."""
        e = self.topology.edges_vertices
        return np.asarray(np.linalg.norm(self.vertices_coords[:, e[:, 1]] - self.vertices_coords[:, e[:, 0]], axis=-1))


def _vertices(top: Topology, a: float, z: NDArray[Any]) -> NDArray[Any]:
    """(m, V, 3) coordinates for z of shape (m,); complex-safe."""
    k = top.k
    alpha, beta, r_over_a = arc_angles(k, z)
    r = a * r_over_a
    sp = sin_phi_prime(k, z)
    s = np.where(top.vertices_kind == 0, top.vertices_lattice_index, top.vertices_face)
    j = top.vertices_step
    ang = s[None, :] * beta[:, None] - j[None, :] * alpha[:, None]
    height = a * (s[None, :] * sp[:, None] + j[None, :] * np.asarray(z)[:, None])
    return np.stack([r[:, None] * np.cos(ang), r[:, None] * np.sin(ang), height], axis=-1)


def fold(design: Design, z: ArrayLike) -> FoldedSpring:
    """Fold ``design`` to the extension ratios ``z`` (float or (m,) array in [0, 1)).

    Returns
    -------
    FoldedSpring
        With ``vertices`` of shape (m, V, 3) in mm.
    """
    zz = check_z(z)
    top = topology(design)
    verts = np.asarray(_vertices(top, design.side_mm, zz), dtype=np.float64)
    return FoldedSpring(design=design, topology=top, kinematics=kinematics(design, zz), vertices_coords=verts)


@dataclass(frozen=True)
class FoldAngles:
    """Folding angles of the unit cell, rad, each of shape (m,) (Notes S2.4-S2.6, ERRATA 8).

    Attributes
    ----------
    omega1 : phi + phi', the paper's approximation of the primary-crease angle (Fig. S3).
    omega1_dihedral : true angle between the two facets at a primary crease, measured between the
        half-planes from the crease to each facet's centroid (0 folded flat, pi unfolded).
    omega_b : facet buckling angle, pi - angle(w_0, O, w_k), O the centroid of the crease
        quadrilateral w_0 w_1 w_k w_{k+1} (S16, S19, S22 generalised; meaningful for IOS).
    omega2 : secondary-crease angle, pi - angle(p_{k/2}, O_d, p_{3k/2}), O_d the midpoint of the
        diagonal w_0 w_k and p_s the vertex (or edge midpoint) s steps round the polygon
        (S17, S20, S23 generalised; meaningful for RIOS).
    omega2_dihedral : pi minus the angle between the half-planes from the diagonal to the centroids
        of the two half-polygons.

    Computed from coordinates, so the absolute accuracy is ~1e-15 rad: below z~ ~ 1e-8 the relative
    accuracy of the small angles degrades (they vanish linearly at z~ = 0).
    """

    omega1: FloatArray
    omega1_dihedral: FloatArray
    omega_b: FloatArray
    omega2: FloatArray
    omega2_dihedral: FloatArray


def _angle(u: NDArray[Any], w: NDArray[Any]) -> NDArray[Any]:
    """Angle in [0, pi) between vectors (..., 3); accurate near 0 and complex-safe.

    ``2 atan(|u^ - w^| / |u^ + w^|)`` keeps full precision where ``arccos`` of a dot product
    loses half the digits.
    """
    # divide/over: s = 0 means the angle is exactly pi (arctan(inf)); subnormal lengths near z~ = 0
    with np.errstate(divide="ignore", over="ignore"):
        un = u / np.sqrt(np.sum(u * u, axis=-1))[..., None]
        wn = w / np.sqrt(np.sum(w * w, axis=-1))[..., None]
        d, s = un - wn, un + wn
        return 2.0 * np.arctan(np.sqrt(np.sum(d * d, axis=-1) / np.sum(s * s, axis=-1)))


def _half_plane_angle(p: NDArray[Any], q: NDArray[Any], x: NDArray[Any], y: NDArray[Any]) -> NDArray[Any]:
    """Dihedral angle at line pq between the half-planes through x and through y; complex-safe."""
    e = q - p
    e = e / np.sqrt(np.sum(e * e, axis=-1))[..., None]
    u = x - p
    w = y - p
    u = u - np.sum(u * e, axis=-1)[..., None] * e
    w = w - np.sum(w * e, axis=-1)[..., None] * e
    return _angle(u, w)


def _cell_facets(k: int, a: float, z: NDArray[Any]) -> tuple[NDArray[Any], NDArray[Any]]:
    """Facets t = 0 and t = k (consecutive facets of ribbon 0), each (m, 2k, 3); complex-safe."""
    alpha, beta, r_over_a = arc_angles(k, z)
    r = (a * r_over_a)[:, None]
    sp = sin_phi_prime(k, z)[:, None]
    zz = np.asarray(z)[:, None]

    def facet(t: int) -> NDArray[Any]:
        m_small = np.arange(k + 2)
        j_large = k - 1 - np.arange(1, k - 1)
        s = np.r_[t + m_small, np.full(k - 2, t)]
        j = np.r_[np.zeros(k + 2, dtype=int), j_large]
        ang = s[None, :] * beta[:, None] - j[None, :] * alpha[:, None]
        h = a * (s[None, :] * sp + j[None, :] * zz)
        return np.stack([r * np.cos(ang), r * np.sin(ang), h], axis=-1)

    return facet(0), facet(k)


def _polygon_point(w: NDArray[Any], s2: int) -> NDArray[Any]:
    """Point s2/2 steps round a polygon (m, 2k, 3): vertex for even s2, edge midpoint for odd."""
    n = w.shape[1]
    if s2 % 2 == 0:
        return w[:, (s2 // 2) % n]
    return 0.5 * (w[:, (s2 // 2) % n] + w[:, (s2 // 2 + 1) % n])


def _fold_angles_raw(k: int, a: float, z: NDArray[Any]) -> tuple[NDArray[Any], ...]:
    f0, fk = _cell_facets(k, a, z)
    z = np.asarray(z)
    omega1 = np.arcsin(z) + np.arcsin(sin_phi_prime(k, z))
    # primary crease between facet 0 (edge k) and facet k (edge 0): H_k - H_{k+1}
    p, q = f0[:, k], f0[:, k + 1]
    omega1_d = _half_plane_angle(p, q, f0.mean(axis=1), fk.mean(axis=1))
    quad = f0[:, [0, 1, k, k + 1]]
    o = quad.mean(axis=1)
    omega_b = np.pi - _angle(f0[:, 0] - o, f0[:, k] - o)
    od = 0.5 * (f0[:, 0] + f0[:, k])
    ps, pl = _polygon_point(f0, k), _polygon_point(f0, 3 * k)
    omega2 = np.pi - _angle(ps - od, pl - od)
    half_small = f0[:, : k + 1].mean(axis=1)
    half_large = np.concatenate([f0[:, k:], f0[:, :1]], axis=1).mean(axis=1)
    omega2_d = np.pi - _half_plane_angle(f0[:, 0], f0[:, k], half_small, half_large)
    return omega1, omega1_d, omega_b, omega2, omega2_d


def folding_angles(design: Design, z: ArrayLike) -> FoldAngles:
    """Folding angles of ``design`` at z~ (float or (m,)), rad; computed from the coordinates."""
    zz = check_z(z)
    vals = _fold_angles_raw(design.k, design.side_mm, zz)
    return FoldAngles(*(np.asarray(np.real(v), dtype=np.float64) for v in vals))


def folding_angle_derivatives(design: Design, z: ArrayLike) -> FoldAngles:
    """d(angle)/dz~ of every :class:`FoldAngles` field, rad, exact by the complex step.

    Accurate to round-off (the mechanics model needs 1e-8). Valid for z~ in (0, 1); at z~ = 0
    some angles have a square-root singularity.
    """
    zz = check_z(z)
    k, a = design.k, design.side_mm
    zc = zz + 1j * COMPLEX_STEP
    out = [np.imag(v) / COMPLEX_STEP for v in _fold_angles_raw(k, a, zc)]
    return FoldAngles(*(np.asarray(v, dtype=np.float64) for v in out))
