"""Mesh export read back by trimesh: triangle counts, per-ribbon parts, winding, no degenerate triangles."""

from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np
import pytest
import trimesh

from origami_spring import Design, InvalidParameterError, fold, write_mesh
from origami_spring.export.mesh import ribbon_meshes, ribbon_triangle_counts, triangulate
from origami_spring.geometry.pattern import flat_pattern


def _ribbon_parts(path: Path, suffix: str, counts: np.ndarray) -> list[trimesh.Trimesh]:
    """Each ribbon's triangles as written: scene parts (GLB/glTF/OBJ) or the ribbon-ordered slices (STL/PLY)."""
    if suffix in (".glb", ".gltf", ".obj"):
        kw = {"split_objects": True, "group_material": False} if suffix == ".obj" else {}
        scene = trimesh.load(path, process=False, force="scene", **kw)
        return [scene.geometry[f"ribbon_{i}"] for i in range(counts.size)]
    loaded = trimesh.load(path, process=False, force="mesh")
    assert len(loaded.faces) == counts.sum()
    starts = np.r_[0, np.cumsum(counts)]
    tri = loaded.vertices[loaded.faces]
    return [
        trimesh.Trimesh(vertices=tri[a:b].reshape(-1, 3), faces=np.arange(3 * (b - a)).reshape(-1, 3), process=True)
        for a, b in itertools.pairwise(starts)
    ]


@pytest.mark.parametrize("name", ["IOS-4", "RIOS-6", "IOS-8"])
@pytest.mark.parametrize("suffix", [".obj", ".stl", ".glb", ".gltf", ".ply"])
def test_mesh_round_trip_winding_and_parts(tmp_path: Path, name: str, suffix: str) -> None:
    d = Design.from_type(name, r0_mm=10.0, cells=2)
    f = fold(d, 0.5)
    path = write_mesh(f, tmp_path / f"spring{suffix}")
    counts = ribbon_triangle_counts(f)
    parts = _ribbon_parts(path, suffix, counts)
    assert len(parts) == d.k
    all_tris = triangulate(np.asarray(f.topology.faces_vertices))[0]
    assert sum(len(p.faces) for p in parts) == len(all_tris) == counts.sum()
    for ribbon, part in enumerate(parts):
        assert len(part.faces) == counts[ribbon]
        assert part.is_winding_consistent, f"{suffix} ribbon {ribbon}"
        # every crease edge of the ribbon is shared by exactly two triangles (a two-manifold strip)
        _, mult = np.unique(part.edges_sorted, axis=0, return_counts=True)
        assert mult.max() == 2
        assert np.min(part.area_faces) > 1e-6 * d.side_mm**2  # no degenerate triangles
        # the geometry of the folded spring, not re-derived: every vertex is a folded vertex
        gap = np.min(np.linalg.norm(part.vertices[:, None] - f.vertices_coords[0][None], axis=-1), axis=1)
        assert gap.max() < 1e-4
    assert not list(tmp_path.glob(".*"))  # no temporary file left behind


@pytest.mark.parametrize("name", ["IOS-4", "RIOS-8"])
def test_faces_oriented_as_in_the_flat_pattern(name: str) -> None:
    """Each ribbon face lists the sheet's counter-clockwise polygon, mapped to the folded vertices."""
    d = Design.from_type(name, r0_mm=10.0, cells=2)
    f = fold(d, 0.4)
    pattern = flat_pattern(d)
    ccw = pattern.faces_ccw()
    for part in ribbon_meshes(f, weld="ribbon"):
        flat_ids = pattern.ribbon_vertices(part.ribbon)
        sheet = pattern.vertices_coords[flat_ids][part.faces_vertices]  # (F, 2k, 2)
        area2 = np.sum(
            sheet[..., 0] * np.roll(sheet[..., 1], -1, axis=1) - np.roll(sheet[..., 0], -1, axis=1) * sheet[..., 1],
            axis=1,
        )
        assert np.all(area2 > 0)
        # the same cyclic polygon as faces_ccw (up to the starting vertex)
        for face, topo_face in zip(part.faces_vertices, part.faces_topology, strict=True):
            ref = list(ccw[topo_face])
            got = [int(flat_ids[v]) for v in face]
            i = ref.index(got[0])
            assert got == ref[i:] + ref[:i]


def test_weld_choices() -> None:
    d = Design.from_type("IOS-6", r0_mm=10.0, cells=2)
    f = fold(d, 0.3)
    top = f.topology
    parts = {w: ribbon_meshes(f, weld=w) for w in ("ribbon", "none", "all")}
    assert all(p.vertices_coords.shape[0] == top.n_vertices for p in parts["all"])
    assert sum(p.vertices_coords.shape[0] for p in parts["ribbon"]) == flat_pattern(d).vertices_coords.shape[0]
    for p in parts["none"]:
        assert np.unique(p.faces_vertices).size == p.faces_vertices.size  # nothing shared
    # welding across ribbons is what makes the whole mesh non-manifold: an edge carries > 2 faces
    whole = trimesh.Trimesh(
        parts["all"][0].vertices_coords, np.concatenate([p.triangles() for p in parts["all"]]), process=False
    )
    _, mult = np.unique(whole.edges_sorted, axis=0, return_counts=True)
    assert mult.max() > 2


def test_obj_keeps_polygon_facets_whole(tmp_path: Path) -> None:
    d = Design.from_type("IOS-8", r0_mm=10.0, cells=2)
    f = fold(d, 0.3)
    path = write_mesh(f, tmp_path / "s.obj")
    lines = path.read_text().splitlines()
    faces = [line.split()[1:] for line in lines if line.startswith("f ")]
    assert len(faces) == f.topology.n_faces
    assert all(len(face) == 8 for face in faces)
    assert [line for line in lines if line.startswith("o ")] == [f"o ribbon_{i}" for i in range(d.k)]


def test_unsupported_suffix_and_weld(tmp_path: Path) -> None:
    f = fold(Design.from_type("IOS-4", cells=1), 0.2)
    with pytest.raises(InvalidParameterError, match="output"):
        write_mesh(f, tmp_path / "s.xyz")
    with pytest.raises(InvalidParameterError, match="weld"):
        write_mesh(f, tmp_path / "s.obj", weld="some")
    assert not list(tmp_path.iterdir())
