"""3D mesh export of the folded spring: OBJ (polygon facets kept whole), STL, GLB/glTF, PLY.

Winding: every facet is oriented as in the flat pattern (counter-clockwise seen from the printed
side, :meth:`~origami_spring.geometry.pattern.FlatPattern.faces_ccw`), so within a ribbon the two
facets at a crease traverse it in opposite directions and every normal points out of the printed
side (:func:`oriented_faces`).

Vertex sharing (``weld``, :data:`WELDS`):

* ``"ribbon"`` (default): one vertex per vertex of the flat sheet: shared by the facets of one
  ribbon, duplicated between ribbons. Each ribbon is an orientable two-manifold strip with boundary;
  mesh tools (slicers, repair tools) accept it.
* ``"none"``: every facet has its own vertices (flat shading; no edge is shared).
* ``"all"``: one vertex per lattice vertex of the topology, shared by the k+2 facets (of all k
  ribbons) that meet there. Not two-manifold (an edge where ribbons meet carries more than two
  faces); for analysis only.

Parts: GLB/glTF hold one mesh and material per ribbon (``ribbon_<i>``); OBJ one ``o ribbon_<i>``
object per ribbon; STL and PLY one mesh whose triangles are grouped by ribbon in ribbon order
(``ribbon_triangle_counts`` tells where each ribbon starts). Triangulated formats split each facet
into a fan from w_0; degenerate triangles (area below ``DEGENERATE_AREA_FRACTION a^2``) are never
written (a fan of a facet of the folded spring has none; the check raises if one appears).
"""

from __future__ import annotations

import io as _io
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from origami_spring.errors import invalid
from origami_spring.geometry.folded import FoldedSpring, check_folded, check_state_index
from origami_spring.geometry.pattern import flat_pattern
from origami_spring.io import atomic_write_bytes, check_output_path

if TYPE_CHECKING:
    import trimesh

__all__ = [
    "DEGENERATE_AREA_FRACTION",
    "MESH_FORMATS",
    "WELDS",
    "RibbonMesh",
    "check_weld",
    "oriented_faces",
    "ribbon_colors",
    "ribbon_meshes",
    "ribbon_scene",
    "ribbon_triangle_counts",
    "to_trimesh",
    "triangulate",
    "write_mesh",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: Vertex-sharing choices (module docstring).
WELDS: tuple[str, ...] = ("ribbon", "none", "all")
#: A triangle whose area is below this fraction of a^2 counts as degenerate and is never written.
DEGENERATE_AREA_FRACTION: float = 1e-9

#: Per-ribbon RGBA colours (cycled for k > 8): matplotlib's tab10 blue, orange, green, red, purple, brown, pink, grey.
_PALETTE_HEX = "1f77b4ff ff7f0eff 2ca02cff d62728ff 9467bdff 8c564bff e377c2ff 7f7f7fff"
_PALETTE = np.frombuffer(bytes.fromhex(_PALETTE_HEX), np.uint8).reshape(-1, 4)


def ribbon_colors(k: int) -> NDArray[np.uint8]:
    """(k, 4) uint8 RGBA colour of each ribbon."""
    return _PALETTE[np.arange(k) % len(_PALETTE)]


def triangulate(faces: NDArray[np.int64]) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """Fan-triangulate polygon faces (F, p) -> triangles (F (p-2), 3) and their facet ids."""
    f, p = faces.shape
    j = np.arange(1, p - 1)
    tris = np.stack([np.repeat(faces[:, :1], p - 2, axis=1), faces[:, j], faces[:, j + 1]], axis=-1)
    return tris.reshape(-1, 3), np.repeat(np.arange(f), p - 2)


def oriented_faces(faces: IntArray, faces_index: IntArray) -> IntArray:
    """(F, p) int: facets in the flat pattern's orientation, w_0 first.

    ``faces`` lists each facet counter-clockwise seen from +z (topology order); facets with an odd
    index along their ribbon are mirrored in the sheet, so their order is reversed (w_0, w_{p-1}, ...,
    w_1), keeping w_0 first so that the fan from w_0 keeps the RIOS diagonal w_0 w_k as a triangle edge.
    """
    out = np.array(faces, dtype=np.int64, copy=True)
    odd = np.asarray(faces_index) % 2 == 1
    out[odd, 1:] = out[odd, :0:-1]
    return out


@dataclass(frozen=True)
class RibbonMesh:
    """One ribbon of the folded spring as an indexed polygon mesh.

    Attributes
    ----------
    ribbon : int, 0-based.
    vertices_coords : (V, 3) float, mm.
    faces_vertices : (F, 2k) int, oriented as in the flat pattern (module docstring).
    faces_topology : (F,) int, topology facet id of each face.
    """

    ribbon: int
    vertices_coords: FloatArray
    faces_vertices: IntArray
    faces_topology: IntArray

    def triangles(self) -> IntArray:
        """(F (2k-2), 3) int: the fan triangles, facet by facet."""
        return triangulate(self.faces_vertices)[0]


def check_weld(weld: str) -> str:
    """Validate a :data:`WELDS` choice."""
    if weld not in WELDS:
        raise invalid("weld", weld, ", ".join(WELDS))
    return weld


def ribbon_meshes(folded: FoldedSpring, index: int = 0, weld: str = "ribbon") -> list[RibbonMesh]:
    """One :class:`RibbonMesh` per ribbon at ``folded.z[index]``; ``weld`` from :data:`WELDS`."""
    check_weld(weld)
    top = folded.topology
    xyz = folded.vertices_coords[check_state_index(folded, index)]
    faces = oriented_faces(top.faces_vertices, top.faces_index)  # topology vertex ids
    out: list[RibbonMesh] = []
    if weld == "ribbon":
        pattern = flat_pattern(folded.design)
        flat_faces = oriented_faces(pattern.faces_vertices, top.faces_index)  # sheet vertex ids
    for ribbon in range(folded.design.k):
        fids = np.flatnonzero(top.faces_ribbon == ribbon)
        if weld == "all":
            verts, fv = xyz, faces[fids]
        elif weld == "ribbon":
            used, fv = np.unique(flat_faces[fids], return_inverse=True)  # the ribbon's sheet vertices, renumbered
            verts, fv = xyz[pattern.vertices_folded[used]], fv.reshape(fids.size, -1)
        else:
            p = faces.shape[1]
            verts = xyz[faces[fids].ravel()]
            fv = np.arange(fids.size * p, dtype=np.int64).reshape(fids.size, p)
        out.append(RibbonMesh(ribbon, np.asarray(verts, dtype=np.float64), np.asarray(fv), fids))
    _check_not_degenerate(out, folded.design.side_mm)
    return out


def _check_not_degenerate(parts: list[RibbonMesh], side_mm: float) -> None:
    for part in parts:
        t = part.vertices_coords[part.triangles()]
        area = 0.5 * np.linalg.norm(np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]), axis=1)
        if np.any(area < DEGENERATE_AREA_FRACTION * side_mm**2):
            raise ValueError(f"ribbon {part.ribbon}: a degenerate fan triangle (area {area.min():.3g} mm^2)")


def ribbon_triangle_counts(folded: FoldedSpring) -> IntArray:
    """(k,) int: triangles of each ribbon in the STL/PLY files (written in ribbon order)."""
    top = folded.topology
    per_facet = top.faces_vertices.shape[1] - 2
    return np.bincount(top.faces_ribbon, minlength=folded.design.k).astype(np.int64) * per_facet


def to_trimesh(folded: FoldedSpring, index: int = 0, weld: str = "ribbon") -> trimesh.Trimesh:
    """One triangulated :class:`trimesh.Trimesh` of the whole spring, coloured and grouped by ribbon."""
    import trimesh

    colors = ribbon_colors(folded.design.k)
    parts = ribbon_meshes(folded, index, weld)
    tri_colors = np.concatenate([np.repeat(colors[p.ribbon][None, :], p.triangles().shape[0], axis=0) for p in parts])
    if weld == "all":  # the parts share the vertex array: keep one copy
        verts, faces = parts[0].vertices_coords, np.concatenate([p.triangles() for p in parts])
    else:
        offsets = np.cumsum([0] + [p.vertices_coords.shape[0] for p in parts])
        verts = np.concatenate([p.vertices_coords for p in parts])
        faces = np.concatenate([p.triangles() + o for p, o in zip(parts, offsets, strict=False)])
    return trimesh.Trimesh(vertices=verts, faces=faces, face_colors=tri_colors, process=False)


def _obj(folded: FoldedSpring, index: int, weld: str) -> bytes:
    d = folded.design
    parts = ribbon_meshes(folded, index, weld)
    lines = [
        f"# origami-spring {d.name} r0={d.r0_mm:.6g} mm side={d.side_mm:.6g} mm cells={d.cells} "
        f"z={folded.z[index]:.6g}; units mm; one polygon face per facet, one object per ribbon; weld={weld}",
    ]
    offset = 0
    if weld == "all":
        lines += [f"v {x:.9g} {y:.9g} {z:.9g}" for x, y, z in parts[0].vertices_coords]
    for part in parts:
        lines.append(f"o ribbon_{part.ribbon}")
        if weld != "all":
            lines += [f"v {x:.9g} {y:.9g} {z:.9g}" for x, y, z in part.vertices_coords]
        for face in part.faces_vertices:
            lines.append("f " + " ".join(str(int(v) + 1 + offset) for v in face))
        if weld != "all":
            offset += part.vertices_coords.shape[0]
    return ("\n".join(lines) + "\n").encode()


def ribbon_scene(folded: FoldedSpring, index: int = 0, weld: str = "ribbon") -> trimesh.Scene:
    """A :class:`trimesh.Scene` with one mesh per ribbon (``ribbon_<i>``), each its own PBR colour.

    glTF has no per-face colours, and vertices shared by ribbons would blend per-vertex ones, so
    each ribbon is a separate triangulated mesh with a double-sided material of its colour.
    """
    import trimesh
    from trimesh.visual import TextureVisuals
    from trimesh.visual.material import PBRMaterial

    colors = ribbon_colors(folded.design.k)
    scene = trimesh.Scene()
    for part in ribbon_meshes(folded, index, weld):
        used, faces = np.unique(part.triangles(), return_inverse=True)  # the vertices the triangles use, renumbered
        name = f"ribbon_{part.ribbon}"
        material = PBRMaterial(name=name, baseColorFactor=colors[part.ribbon], doubleSided=True)
        mesh = trimesh.Trimesh(
            vertices=part.vertices_coords[used],
            faces=faces.reshape(-1, 3),
            visual=TextureVisuals(material=material),
            process=False,
        )
        scene.add_geometry(mesh, node_name=name, geom_name=name)
    return scene


def _mesh_bytes(mesh: trimesh.Trimesh, file_type: str) -> bytes:
    buf = _io.BytesIO()
    mesh.export(buf, file_type=file_type)
    return buf.getvalue()


#: Suffix -> exporter(folded, index, weld) -> bytes: STL and PLY from :func:`to_trimesh`, GLB and glTF from
#: :func:`ribbon_scene`.
MESH_FORMATS: dict[str, Callable[[FoldedSpring, int, str], bytes]] = {
    ".obj": _obj,
    ".stl": lambda folded, index, weld: _mesh_bytes(to_trimesh(folded, index, weld), "stl"),
    ".glb": lambda folded, index, weld: bytes(ribbon_scene(folded, index, weld).export(file_type="glb")),
    ".gltf": lambda folded, index, weld: bytes(
        ribbon_scene(folded, index, weld).export(file_type="gltf", embed_buffers=True)["model.gltf"]
    ),
    ".ply": lambda folded, index, weld: _mesh_bytes(to_trimesh(folded, index, weld), "ply"),
}


def write_mesh(folded: FoldedSpring, path: str | Path, index: int = 0, weld: str = "ribbon") -> Path:
    """Write the spring at ``folded.z[index]`` to ``path`` (format by the suffix: ``.obj``, ``.stl``, ``.glb``,
    ``.gltf``, ``.ply``; parts, ``weld`` and winding as in the module docstring)."""
    folded = check_folded(folded)
    check_weld(weld)
    p = check_output_path(path, tuple(MESH_FORMATS))
    return atomic_write_bytes(p, MESH_FORMATS[p.suffix.lower()](folded, index, weld))
