"""Mesh export round trips through trimesh."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import trimesh

from origami_spring import Design, InvalidParameterError, fold, write_mesh
from origami_spring.export.mesh import triangulate


@pytest.mark.parametrize("name", ["IOS-4", "RIOS-6", "IOS-8"])
@pytest.mark.parametrize("suffix", [".obj", ".stl", ".glb", ".gltf", ".ply"])
def test_mesh_round_trip(tmp_path: Path, name: str, suffix: str) -> None:
    d = Design.from_type(name, r0_mm=10.0, cells=2)
    f = fold(d, 0.5)
    path = write_mesh(f, tmp_path / f"spring{suffix}")
    top = f.topology
    if suffix in (".glb", ".gltf"):  # one mesh per ribbon: its own vertices and the ribbon's triangles
        scene = trimesh.load(path, process=False, force="scene")
        assert len(scene.geometry) == d.k
        for ribbon in range(d.k):
            tris, _ = triangulate(np.asarray(top.faces_vertices[top.faces_ribbon == ribbon]))
            used = np.unique(tris)
            mesh = scene.geometry[f"ribbon_{ribbon}"]
            np.testing.assert_allclose(mesh.vertices, f.vertices_coords[0][used], atol=1e-5)
            np.testing.assert_allclose(mesh.vertices[mesh.faces], f.vertices_coords[0][tris], atol=1e-5)
    else:
        loaded = trimesh.load(path, process=False, force="mesh")
        tris, _ = triangulate(np.asarray(top.faces_vertices))
        assert len(loaded.faces) == len(tris)
        if suffix == ".stl":  # a triangle soup (float32): compare the corners of every triangle
            np.testing.assert_allclose(loaded.vertices.reshape(-1, 3, 3), f.vertices_coords[0][tris], atol=1e-4)
        else:
            np.testing.assert_allclose(loaded.vertices, f.vertices_coords[0], atol=1e-5)
    assert not list(tmp_path.glob(".*"))  # no temporary file left behind


def test_obj_keeps_polygon_facets_whole(tmp_path: Path) -> None:
    d = Design.from_type("IOS-8", r0_mm=10.0, cells=2)
    f = fold(d, 0.3)
    path = write_mesh(f, tmp_path / "s.obj")
    faces = [line.split()[1:] for line in path.read_text().splitlines() if line.startswith("f ")]
    assert len(faces) == f.topology.n_faces
    assert all(len(face) == 8 for face in faces)
    np.testing.assert_array_equal(
        np.array(faces, dtype=int) - 1, f.topology.faces_vertices[np.argsort(f.topology.faces_ribbon, kind="stable")]
    )


def test_unsupported_suffix(tmp_path: Path) -> None:
    f = fold(Design.from_type("IOS-4", cells=1), 0.2)
    with pytest.raises(InvalidParameterError, match="output"):
        write_mesh(f, tmp_path / "s.xyz")
    assert not list(tmp_path.iterdir())
