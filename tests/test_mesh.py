"""Mesh export round trips through trimesh."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import trimesh

from origami_spring import Design, InvalidParameterError, fold, write_mesh
from origami_spring.export.mesh import triangulate


@pytest.mark.parametrize("name", ["IOS-4", "RIOS-6", "IOS-8"])
@pytest.mark.parametrize("suffix", [".obj", ".stl", ".glb", ".ply"])
def test_mesh_round_trip(tmp_path: Path, name: str, suffix: str) -> None:
    d = Design.from_type(name, r0_mm=10.0, cells=2)
    f = fold(d, 0.5)
    path = write_mesh(f, tmp_path / f"spring{suffix}")
    loaded = trimesh.load(path, process=False, force="mesh")
    n_tri = f.topology.n_faces * (2 * d.k - 2)
    assert len(loaded.faces) == n_tri
    if suffix == ".stl":  # STL stores a triangle soup (float32): compare the corners of every triangle
        tris, _ = triangulate(np.asarray(f.topology.faces))
        np.testing.assert_allclose(loaded.vertices.reshape(-1, 3, 3), f.vertices[0][tris], atol=1e-4)
    else:
        np.testing.assert_allclose(loaded.vertices, f.vertices[0], atol=1e-5)
    assert not list(tmp_path.glob(".*"))  # no temporary file left behind


def test_obj_keeps_polygon_facets_whole(tmp_path: Path) -> None:
    d = Design.from_type("IOS-8", r0_mm=10.0, cells=2)
    f = fold(d, 0.3)
    path = write_mesh(f, tmp_path / "s.obj")
    faces = [line.split()[1:] for line in path.read_text().splitlines() if line.startswith("f ")]
    assert len(faces) == f.topology.n_faces
    assert all(len(face) == 8 for face in faces)
    np.testing.assert_array_equal(
        np.array(faces, dtype=int) - 1, f.topology.faces[np.argsort(f.topology.face_ribbon, kind="stable")]
    )


def test_unsupported_suffix(tmp_path: Path) -> None:
    f = fold(Design.from_type("IOS-4", cells=1), 0.2)
    with pytest.raises(InvalidParameterError, match="output"):
        write_mesh(f, tmp_path / "s.xyz")
    assert not list(tmp_path.iterdir())
