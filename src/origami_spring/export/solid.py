"""Printable solids: every facet of the folded spring thickened into a closed, mitred plate.

For the 3D-printed mould or demonstrator: each plate is a prism over one half of a facet. Every
facet is split along its long diagonal w_0 w_k into two plates: for RIOS that is the secondary
crease; for IOS it is where the model's facet buckles (omega_b; the facets are not flat, ERRATA 7,
and for k >= 4 a whole 2k-gon projected on its mean plane is not even star-shaped from w_0). The two
halves are treated as the two sides of a crease. With n the unit (Newell)
normal and c the centroid of the facet polygon, the plate is bounded by

* its two faces, the planes ``n . x = n . c +- t/2`` (t the thickness, mm);
* at a free edge, the plane through the edge perpendicular to the plate;
* at a crease (primary, or the RIOS secondary between the two halves), the bisector plane of the
  two facets, moved ``gap/2`` towards this plate: with u, u' the unit vectors perpendicular to the
  crease pointing into this facet and into its neighbour, the plane ``m . x = m . p + gap/2``,
  ``m = (u - u') / |u - u'|`` (a mitre: the two plates of a crease meet along the bisector with a
  clearance of ``gap`` mm, so neighbours never overlap, however the crease is folded).

Each corner is the intersection of the two face planes with the planes of its two edges (a 3x3
solve per corner). The plates of a ribbon are separate closed bodies (watertight, outward
normals, positive volume), grouped in one mesh per ribbon. Limits: the mitre at a crease folded to
the interior angle w recesses the inner face by ``(t/2)/tan(w/2) + gap/(2 sin(w/2))``; when that
moves a corner more than ``MAX_MITRE_FRACTION`` a, or would turn a plate inside out, :func:`thicken` refuses
the thickness. At
z~ = 0 the spring is folded flat (w = 0) and no thickness is possible. Plates of different
ribbons that lie closer than t at the chosen z~ interpenetrate; :func:`plate_intersections`
counts the pairs (docs/fabrication.md gives the figures at the free state).

Formats (``SOLID_FORMATS``): ``.stl`` (one mesh, triangles grouped by ribbon), ``.3mf`` and
``.glb`` (one object per ribbon). trimesh loads on first use.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from origami_spring.errors import invalid
from origami_spring.export.mesh import ribbon_colors
from origami_spring.geometry.folded import FoldedSpring, check_state_index
from origami_spring.io import atomic_write_bytes, check_output_path

if TYPE_CHECKING:
    import trimesh

__all__ = ["DEFAULT_GAP_MM", "SOLID_FORMATS", "PlateSolid", "plate_intersections", "thicken", "write_solid"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: Default clearance between the two plates of a crease, mm.
DEFAULT_GAP_MM: float = 0.2
#: Largest thickness and gap accepted, as fractions of the side a.
MAX_THICKNESS_FRACTION: float = 0.5
MAX_GAP_FRACTION: float = 0.25
#: Largest distance a plate corner may move from its facet vertex (mitres at tight creases), x a.
MAX_MITRE_FRACTION: float = 1.0
#: Two facets whose inward crease perpendiculars differ by less than this (|u - u'|) are folded flat.
_FLAT_FOLD: float = 1e-6


@dataclass(frozen=True)
class PlateSolid:
    """The thickened spring: closed plates, each a prism of 2p corners.

    Attributes
    ----------
    vertices_coords : (P*2p, 3) float, mm; plate q owns rows ``2p q ... 2p q + 2p - 1`` (its p
        corners on the +n face, then the p on the -n face).
    faces_vertices : (P*(4p-4), 3) int, triangles, outward normals, plate by plate.
    plates_ribbon : (P,) int.
    plates_facet : (P,) int, topology facet id (every facet owns two plates, its halves).
    thickness_mm, gap_mm, z : the parameters used.
    """

    vertices_coords: FloatArray
    faces_vertices: IntArray
    plates_ribbon: IntArray
    plates_facet: IntArray
    thickness_mm: float
    gap_mm: float
    z: float

    @property
    def n_plates(self) -> int:
        return int(self.plates_ribbon.shape[0])

    @property
    def triangles_per_plate(self) -> int:
        return int(self.faces_vertices.shape[0] // self.n_plates)

    @property
    def faces_plate(self) -> IntArray:
        """(T,) int, plate of each triangle."""
        return np.repeat(np.arange(self.n_plates, dtype=np.int64), self.triangles_per_plate)

    def ribbon_mesh(self, ribbon: int) -> tuple[FloatArray, IntArray]:
        """Vertices (V, 3) mm and triangles (T, 3) of one ribbon's plates (indices local)."""
        per_v = self.vertices_coords.shape[0] // self.n_plates
        plates = np.flatnonzero(self.plates_ribbon == ribbon)
        vid = (plates[:, None] * per_v + np.arange(per_v)[None, :]).ravel()
        tri = self.faces_vertices.reshape(self.n_plates, -1, 3)[plates]
        local = tri - (plates * per_v)[:, None, None] + (np.arange(plates.size) * per_v)[:, None, None]
        return self.vertices_coords[vid], local.reshape(-1, 3)


def _unit(v: FloatArray) -> FloatArray:
    return np.asarray(v / np.linalg.norm(v, axis=-1, keepdims=True), dtype=np.float64)


def _plate_polygons(folded: FoldedSpring) -> tuple[IntArray, IntArray]:
    """Plate corner ids (P, p) in topology vertex ids (counter-clockwise from +z) and facet ids (P,)."""
    top = folded.topology
    fv = np.asarray(top.faces_vertices)
    f = np.arange(top.n_faces, dtype=np.int64)
    k = top.k
    half_small = fv[:, : k + 1]
    half_large = np.concatenate([fv[:, k:], fv[:, :1]], axis=1)
    return np.concatenate([half_small, half_large]), np.r_[f, f]


def _partners(polys: IntArray, ribbon: IntArray, n_vertices: int) -> IntArray:
    """(P, p) int: for each plate edge i (corner i -> i+1), the flat index q*p + i' of the same edge
    in the other plate of the ribbon that has it (a crease), or -1 (a free edge)."""
    a, b = polys, np.roll(polys, -1, axis=1)
    key = (ribbon[:, None] * n_vertices + np.minimum(a, b)) * n_vertices + np.maximum(a, b)
    flat = key.ravel()
    order = np.argsort(flat, kind="stable")
    s = flat[order]
    same = np.flatnonzero(s[1:] == s[:-1])
    out = np.full(flat.size, -1, dtype=np.int64)
    out[order[same]] = order[same + 1]
    out[order[same + 1]] = order[same]
    return out.reshape(polys.shape)


def _check_parameters(folded: FoldedSpring, thickness_mm: float, gap_mm: float) -> None:
    a = folded.design.side_mm
    if not (math.isfinite(thickness_mm) and 0 < thickness_mm <= MAX_THICKNESS_FRACTION * a):
        raise invalid("thickness", thickness_mm, f"a number of mm in (0, {MAX_THICKNESS_FRACTION * a:.4g}] (a/2)")
    if not (math.isfinite(gap_mm) and 0 <= gap_mm <= MAX_GAP_FRACTION * a):
        raise invalid("gap", gap_mm, f"a number of mm in [0, {MAX_GAP_FRACTION * a:.4g}] (a/4)")


def thicken(
    folded: FoldedSpring, index: int = 0, thickness_mm: float = 0.5, gap_mm: float = DEFAULT_GAP_MM
) -> PlateSolid:
    """Thicken the spring at ``folded.z[index]`` into mitred plates (module docstring).

    Parameters
    ----------
    folded : FoldedSpring
    index : int, which z~ of ``folded``.
    thickness_mm : float, plate thickness t, mm, in (0, a/2].
    gap_mm : float, clearance between the plates of a crease, mm, in [0, a/4].

    Raises
    ------
    InvalidParameterError
        For a thickness or gap out of range, z~ = 0 (folded flat), or a thickness whose mitres
        would turn a plate inside out at this z~.
    """
    _check_parameters(folded, thickness_mm, gap_mm)
    index = check_state_index(folded, index)
    z = float(folded.z[index])
    top = folded.topology
    xyz = folded.vertices_coords[index]
    polys, facet = _plate_polygons(folded)
    ribbon = np.asarray(top.faces_ribbon)[facet]
    n_plates, p = polys.shape
    pts = xyz[polys]  # (P, p, 3)
    centre = pts.mean(axis=1)
    nxt = np.roll(pts, -1, axis=1)
    normal = _unit(np.cross(pts, nxt).sum(axis=1))  # Newell normal, (P, 3)
    along = _unit(nxt - pts)  # edge directions (P, p, 3)
    to_c = centre[:, None, :] - pts
    inward = _unit(to_c - np.sum(to_c * along, axis=-1, keepdims=True) * along)  # perpendicular into the plate
    partner = _partners(polys, ribbon, top.n_vertices)
    crease = partner >= 0
    free_plane = _unit(np.cross(normal[:, None, :], along))
    free_plane *= np.sign(np.sum(free_plane * inward, axis=-1, keepdims=True))
    other = inward.reshape(-1, 3)[np.where(crease, partner, 0).ravel()].reshape(inward.shape)
    diff = inward - other
    if np.any(crease & (np.linalg.norm(diff, axis=-1) < _FLAT_FOLD)):
        raise invalid(
            "z", z, "z~ > 0 for a solid: at z~ = 0 the spring is folded flat and plates cannot have a thickness"
        )
    mitre = np.where(crease[..., None], _unit(np.where(crease[..., None], diff, inward)), free_plane)
    offset = np.sum(mitre * pts, axis=-1) + np.where(crease, 0.5 * gap_mm, 0.0)  # (P, p)
    # corner j lies on the planes of edges j-1 and j and on one face plane
    prev_m, prev_o = np.roll(mitre, 1, axis=1), np.roll(offset, 1, axis=1)
    mat = np.stack([np.broadcast_to(normal[:, None, :], mitre.shape), prev_m, mitre], axis=-2)  # (P, p, 3, 3)
    base = np.sum(normal * centre, axis=-1)[:, None]
    faces_xyz = []
    for h in (0.5 * thickness_mm, -0.5 * thickness_mm):
        rhs = np.stack([np.broadcast_to(base + h, offset.shape), prev_o, offset], axis=-1)
        faces_xyz.append(np.linalg.solve(mat, rhs[..., None])[..., 0])
    reach = max(float(np.max(np.linalg.norm(c - pts, axis=-1))) for c in faces_xyz)
    if reach > MAX_MITRE_FRACTION * folded.design.side_mm:
        raise invalid(
            "thickness",
            thickness_mm,
            f"a thinner plate or a larger z~ than {z:g}: the mitres at the creases would move a plate corner "
            f"{reach:.3g} mm, more than {MAX_MITRE_FRACTION:g} a = {MAX_MITRE_FRACTION * folded.design.side_mm:.3g} mm",
        )
    _check_convex(faces_xyz, normal, thickness_mm, gap_mm, z)
    verts = np.concatenate(faces_xyz, axis=1).reshape(-1, 3)  # plate q: p top corners then p bottom
    tri = _prism_triangles(p)
    tris = (np.arange(n_plates, dtype=np.int64)[:, None, None] * 2 * p + tri[None]).reshape(-1, 3)
    return PlateSolid(
        vertices_coords=np.asarray(verts, dtype=np.float64),
        faces_vertices=tris,
        plates_ribbon=ribbon.astype(np.int64),
        plates_facet=facet.astype(np.int64),
        thickness_mm=float(thickness_mm),
        gap_mm=float(gap_mm),
        z=z,
    )


def _check_convex(
    faces_xyz: list[FloatArray], normal: FloatArray, thickness_mm: float, gap_mm: float, z: float
) -> None:
    """Every fan triangle (from corner 0) of both faces keeps its orientation about the plate normal.

    Facets of the folded spring are not flat (ERRATA 7), so their projection may be slightly
    concave; the fan from w_0 must stay valid, which is what the prism's faces are made of.
    """
    for corners in faces_xyz:
        e1 = corners[:, 1:-1] - corners[:, :1]
        e2 = corners[:, 2:] - corners[:, :1]
        turn = np.einsum("pvi,pi->pv", np.cross(e1, e2), normal)
        if np.any(turn <= 0):
            raise invalid(
                "thickness",
                thickness_mm,
                f"a thinner plate (or a smaller gap than {gap_mm:g} mm, or a larger z~ than {z:g}): the mitres at "
                "the creases would turn a plate inside out",
            )


def _prism_triangles(p: int) -> IntArray:
    """(4p - 4, 3) int: outward triangles of a prism with top corners 0..p-1 and bottom p..2p-1."""
    j = np.arange(1, p - 1)
    top = np.stack([np.zeros_like(j), j, j + 1], axis=1)
    bottom = np.stack([np.full_like(j, p), p + j + 1, p + j], axis=1)
    i = np.arange(p)
    i1 = (i + 1) % p
    side_a = np.stack([p + i, p + i1, i1], axis=1)
    side_b = np.stack([p + i, i1, i], axis=1)
    return np.concatenate([top, bottom, side_a, side_b]).astype(np.int64)


def plate_intersections(solid: PlateSolid) -> IntArray:
    """(Q, 2) int: the pairs of plates (i < j) whose triangles interpenetrate.

    Box broad phase, then the solver's exact triangle-triangle test (touching within
    ``constants.TRIANGLE_INTERSECTION_TOL_MM`` does not count).
    """
    from origami_spring.solver.contact import triangles_intersect
    from origami_spring.solver.contact.sweep import disjoint_box_pairs

    v = solid.vertices_coords[solid.faces_vertices]
    owner = solid.faces_plate
    pairs = disjoint_box_pairs(v.min(axis=1), v.max(axis=1), owner[:, None])  # triangles of two plates
    hit = np.zeros(pairs.shape[0], dtype=bool)
    chunk = 200_000
    for s in range(0, pairs.shape[0], chunk):
        block = pairs[s : s + chunk]
        hit[s : s + chunk] = triangles_intersect(v[block[:, 0]], v[block[:, 1]])[0]
    plates = np.sort(owner[pairs[hit]], axis=1)
    return np.unique(plates, axis=0).astype(np.int64) if plates.size else np.zeros((0, 2), dtype=np.int64)


def solid_scene(solid: PlateSolid, k: int) -> trimesh.Scene:
    """A :class:`trimesh.Scene` with one closed mesh per ribbon (``ribbon_<i>``), coloured by ribbon."""
    import trimesh

    scene = trimesh.Scene()
    for ribbon, color in enumerate(ribbon_colors(k)):
        verts, tris = solid.ribbon_mesh(ribbon)
        fc = np.repeat(color[None, :], tris.shape[0], axis=0)
        mesh = trimesh.Trimesh(vertices=verts, faces=tris, face_colors=fc, process=False)
        scene.add_geometry(mesh, node_name=f"ribbon_{ribbon}", geom_name=f"ribbon_{ribbon}")
    return scene


#: Suffix -> exporter(solid, k) -> bytes (STL: the ribbons' meshes concatenated in ribbon order).
SOLID_FORMATS: dict[str, Callable[[PlateSolid, int], bytes]] = {
    ".stl": lambda solid, k: bytes(solid_scene(solid, k).export(file_type="stl")),
    ".3mf": lambda solid, k: bytes(solid_scene(solid, k).export(file_type="3mf")),
    ".glb": lambda solid, k: bytes(solid_scene(solid, k).export(file_type="glb")),
}


def write_solid(
    folded: FoldedSpring,
    path: str | Path,
    *,
    thickness_mm: float,
    gap_mm: float = DEFAULT_GAP_MM,
    index: int = 0,
) -> Path:
    """Thicken the spring at ``folded.z[index]`` (:func:`thicken`), write ``path`` atomically (``SOLID_FORMATS``)."""
    p = check_output_path(path, tuple(SOLID_FORMATS))
    solid = thicken(folded, index, thickness_mm, gap_mm)
    return atomic_write_bytes(p, SOLID_FORMATS[p.suffix.lower()](solid, folded.design.k))
