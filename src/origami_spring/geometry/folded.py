"""The whole folded spring in 3D, and its folding angles, from the kinematics.

Vertex positions: the lattice P(s, j) of :mod:`origami_spring.geometry.kernel` (ERRATA, "How the
whole spring is assembled"), H_s = P(s, 0) and the large-pitch vertex j steps up from H_t = P(t, j).
Every edge has length a at every z~ (the continuum model's first assumption); the facets are not
flat (ERRATA 7). All functions broadcast over an array of z~ values; the kernel also gives the exact derivatives.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from origami_spring.errors import invalid
from origami_spring.geometry.design import Design, check_design
from origami_spring.geometry.kernel import ANGLE_NAMES, Lattice, cell_angles, lattice_point
from origami_spring.geometry.kinematics import Kinematics, check_z, lattice_kinematics
from origami_spring.geometry.numerics import derivatives
from origami_spring.geometry.topology import Topology, topology
from origami_spring.ranges import check_index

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


def fold(design: Design, z: ArrayLike) -> FoldedSpring:
    """Fold ``design`` to the extension ratios z~ (float or (m,) in [0, 1)): ``vertices_coords`` (m, V, 3) mm."""
    design = check_design(design)
    zz = check_z(z)
    top = topology(design)
    lat = Lattice(design.k, design.side_mm, zz)
    s = np.where(top.vertices_kind == 0, top.vertices_lattice_index, top.vertices_face)
    verts = np.stack(lattice_point(lat.column(), s, top.vertices_step), axis=-1)
    return FoldedSpring(design=design, topology=top, kinematics=lattice_kinematics(design, lat), vertices_coords=verts)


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


def folding_angles(design: Design, z: ArrayLike) -> FoldAngles:
    """Folding angles of ``design`` at z~ (float or (m,)), rad; computed from the coordinates."""
    design = check_design(design)
    zz = check_z(z)
    vals = cell_angles(design.k, design.side_mm, zz)
    return FoldAngles(*(np.asarray(vals[n], dtype=np.float64) for n in ANGLE_NAMES))


def folding_angle_derivatives(design: Design, z: ArrayLike) -> FoldAngles:
    """d(angle)/dz~ of every :class:`FoldAngles` field, rad, exact (forward mode, :func:`derivatives`).

    Accurate to round-off (the mechanics model needs 1e-8). Valid for z~ in (0, 1); at z~ = 0
    some angles have a square-root singularity (the one-sided limit is returned).
    """
    design = check_design(design)
    zz = check_z(z)

    def angles(x: Any) -> tuple[Any, ...]:
        vals = cell_angles(design.k, design.side_mm, x)
        return tuple(vals[n] for n in ANGLE_NAMES)

    out = derivatives(angles, zz)
    return FoldAngles(*(o[1] for o in out))


def check_folded(value: object, name: str = "folded") -> FoldedSpring:
    """``value`` if it is a :class:`FoldedSpring` (or the segmented spring's equivalent), else the project's error."""
    if not isinstance(value, FoldedSpring) and not all(
        hasattr(value, a) for a in ("design", "topology", "vertices_coords", "z")
    ):
        raise invalid(name, value, "a FoldedSpring (from origami_spring.fold(design, z))")
    return value  # type: ignore[return-value]


def check_state_index(folded: FoldedSpring, index: object) -> int:
    """``index`` as an int naming one of the m states (z~ values) of ``folded`` (negative counts from the end, as
    in Python), else the project's error naming ``index``, the value and the range."""
    return check_index("index", index, len(folded.z), "folded states")
