"""3D mesh export of the folded spring: OBJ (polygon facets kept whole), STL, GLB/glTF, PLY.

Format dispatch goes through one table, ``MESH_FORMATS`` (trimesh ``_mesh_exporters`` style).
Triangulated formats split each facet into a fan from its first vertex; GLB and PLY carry a colour
per ribbon (glTF/GLB: one mesh and material per ribbon). Every file is written atomically.
"""

from __future__ import annotations

import io as _io
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from origami_spring.geometry.folded import FoldedSpring
from origami_spring.io import atomic_write_bytes, check_output_path

if TYPE_CHECKING:  # trimesh (and scipy.spatial under it, ~0.8 s) loads in the exporters that need it
    import trimesh

__all__ = ["MESH_FORMATS", "ribbon_colors", "ribbon_scene", "to_trimesh", "triangulate", "write_mesh"]

#: Per-ribbon RGBA colours (cycled for k > 8).
_PALETTE = np.array(
    [
        [31, 119, 180, 255],
        [255, 127, 14, 255],
        [44, 160, 44, 255],
        [214, 39, 40, 255],
        [148, 103, 189, 255],
        [140, 86, 75, 255],
        [227, 119, 194, 255],
        [127, 127, 127, 255],
    ],
    dtype=np.uint8,
)


def ribbon_colors(k: int) -> NDArray[np.uint8]:
    """(k, 4) uint8 RGBA colour of each ribbon."""
    return _PALETTE[np.arange(k) % len(_PALETTE)]


def triangulate(faces: NDArray[np.int64]) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """Fan-triangulate polygon faces (F, p) -> triangles (F (p-2), 3) and their facet ids."""
    f, p = faces.shape
    j = np.arange(1, p - 1)
    tris = np.stack([np.repeat(faces[:, :1], p - 2, axis=1), faces[:, j], faces[:, j + 1]], axis=-1)
    return tris.reshape(-1, 3), np.repeat(np.arange(f), p - 2)


def to_trimesh(folded: FoldedSpring, index: int = 0) -> trimesh.Trimesh:
    """A triangulated :class:`trimesh.Trimesh` of the spring at ``folded.z[index]``, coloured by ribbon."""
    import trimesh

    tris, owner = triangulate(np.asarray(folded.topology.faces_vertices))
    colors = ribbon_colors(folded.design.k)[folded.topology.faces_ribbon[owner]]
    return trimesh.Trimesh(vertices=folded.vertices_coords[index], faces=tris, face_colors=colors, process=False)


def _obj(folded: FoldedSpring, index: int) -> bytes:
    d = folded.design
    lines = [
        f"# origami-spring {d.name} r0={d.r0_mm:.6g} mm side={d.side_mm:.6g} mm cells={d.cells} "
        f"z={folded.z[index]:.6g}; units mm; one polygon face per facet",
    ]
    lines += [f"v {x:.9g} {y:.9g} {z:.9g}" for x, y, z in folded.vertices_coords[index]]
    top = folded.topology
    for ribbon in range(d.k):
        lines.append(f"g ribbon_{ribbon}")
        for face in top.faces_vertices[top.faces_ribbon == ribbon]:
            lines.append("f " + " ".join(str(int(v) + 1) for v in face))
    return ("\n".join(lines) + "\n").encode()


def ribbon_scene(folded: FoldedSpring, index: int = 0) -> trimesh.Scene:
    """A :class:`trimesh.Scene` with one mesh per ribbon (``ribbon_<i>``), each its own PBR colour.

    glTF has no per-face colours, and vertices shared by ribbons would blend per-vertex ones, so
    each ribbon is a separate triangulated mesh with a double-sided material of its colour.
    """
    import trimesh
    from trimesh.visual import TextureVisuals
    from trimesh.visual.material import PBRMaterial

    top = folded.topology
    colors = ribbon_colors(folded.design.k)
    scene = trimesh.Scene()
    for ribbon in range(folded.design.k):
        tris, _ = triangulate(np.asarray(top.faces_vertices[top.faces_ribbon == ribbon]))
        used = np.unique(tris)
        remap = np.full(top.n_vertices, -1, dtype=np.int64)
        remap[used] = np.arange(used.size)
        material = PBRMaterial(name=f"ribbon_{ribbon}", baseColorFactor=colors[ribbon], doubleSided=True)
        mesh = trimesh.Trimesh(
            vertices=folded.vertices_coords[index][used],
            faces=remap[tris],
            visual=TextureVisuals(material=material),
            process=False,
        )
        scene.add_geometry(mesh, node_name=f"ribbon_{ribbon}", geom_name=f"ribbon_{ribbon}")
    return scene


def _gltf(folded: FoldedSpring, index: int) -> bytes:
    import trimesh.exchange.gltf

    files = trimesh.exchange.gltf.export_gltf(ribbon_scene(folded, index), embed_buffers=True)
    return bytes(files["model.gltf"])


def _via_trimesh(file_type: str) -> Callable[[FoldedSpring, int], bytes]:
    def export(folded: FoldedSpring, index: int) -> bytes:
        if file_type == "glb":
            return bytes(ribbon_scene(folded, index).export(file_type="glb"))
        mesh = to_trimesh(folded, index)
        buf = _io.BytesIO()
        mesh.export(buf, file_type=file_type)
        return buf.getvalue()

    return export


#: Suffix -> exporter(folded, index) -> bytes.
MESH_FORMATS: dict[str, Callable[[FoldedSpring, int], bytes]] = {
    ".obj": _obj,
    ".stl": _via_trimesh("stl"),
    ".glb": _via_trimesh("glb"),
    ".gltf": _gltf,
    ".ply": _via_trimesh("ply"),
}


def write_mesh(folded: FoldedSpring, path: str | Path, index: int = 0) -> Path:
    """Write the spring at ``folded.z[index]`` to ``path``; the suffix picks the format.

    Supported: ``.obj`` (polygon faces, one group per ribbon), ``.stl``, ``.glb`` and ``.gltf``
    (embedded buffers; one mesh and colour per ribbon), ``.ply``.
    """
    p = check_output_path(path, tuple(MESH_FORMATS))
    return atomic_write_bytes(p, MESH_FORMATS[p.suffix.lower()](folded, index))
