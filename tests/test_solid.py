"""Printable solids: closed mitred plates per facet half, checked with trimesh and the exact triangle test."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import trimesh

from origami_spring import Design, InvalidParameterError, fold
from origami_spring.cli import main
from origami_spring.export.solid import _partners, _plate_polygons, plate_intersections, thicken, write_solid
from origami_spring.mechanics.params import TABLE_S2

TYPES = ["IOS-4", "RIOS-4", "IOS-8", "RIOS-6"]


@pytest.fixture(scope="module", params=TYPES)
def free_state(request: pytest.FixtureRequest) -> tuple[Design, object]:
    d = Design.from_type(request.param, r0_mm=10.0, cells=2)
    return d, fold(d, TABLE_S2[d.name].z0)


def test_each_ribbon_is_a_closed_oriented_solid(free_state: tuple) -> None:
    d, f = free_state
    solid = thicken(f, thickness_mm=0.5, gap_mm=0.2)
    assert solid.n_plates == 2 * f.topology.n_faces  # every facet: two halves split along w_0 w_k
    p = d.k + 1
    for ribbon in range(d.k):
        verts, tris = solid.ribbon_mesh(ribbon)
        mesh = trimesh.Trimesh(verts, tris, process=True)
        assert mesh.is_watertight and mesh.is_winding_consistent and mesh.is_volume
        assert mesh.volume > 0
        assert len(mesh.split(only_watertight=True)) == int(np.sum(solid.plates_ribbon == ribbon))
    assert solid.faces_vertices.shape[0] == solid.n_plates * (4 * p - 4)
    # volume = facet area x t, within what the mitres and the non-flat facets change
    area = f.topology.n_faces * 2 * d.k * d.side_mm**2 / (4 * np.tan(np.pi / (2 * d.k)))
    total = sum(trimesh.Trimesh(*solid.ribbon_mesh(r), process=True).volume for r in range(d.k))
    assert total == pytest.approx(area * 0.5, rel=0.15)


def test_plates_at_a_crease_never_overlap_and_contacts_are_local(free_state: tuple) -> None:
    """Free state: the mitred neighbours of a crease are apart; any interpenetration is between plates
    whose facets already meet at zero thickness (a shared lattice vertex), never between distant parts."""
    _d, f = free_state
    solid = thicken(f, thickness_mm=0.5, gap_mm=0.2)
    pairs = plate_intersections(solid)
    polys, _ = _plate_polygons(f)
    partner = _partners(polys, solid.plates_ribbon, f.topology.n_vertices)
    p = polys.shape[1]
    neighbours = {
        (min(q, int(r) // p), max(q, int(r) // p)) for q in range(polys.shape[0]) for r in partner[q] if r >= 0
    }
    found = {(int(a), int(b)) for a, b in pairs}
    assert not (found & neighbours)
    for a, b in found:
        assert set(polys[a]) & set(polys[b])


def test_zero_thickness_limit_has_no_intersection() -> None:
    """As t -> 0 with a clearance at the creases, the plates of the folded facets do not intersect."""
    d = Design.from_type("IOS-6", r0_mm=10.0, cells=2)
    f = fold(d, TABLE_S2["IOS-6"].z0)
    thin = thicken(f, thickness_mm=1e-4, gap_mm=0.2)
    polys, _ = _plate_polygons(f)
    for a, b in plate_intersections(thin):
        assert set(polys[a]) & set(polys[b])


@pytest.mark.parametrize("suffix", [".stl", ".3mf", ".glb"])
def test_solid_formats_round_trip(tmp_path: Path, suffix: str) -> None:
    d = Design.from_type("RIOS-4", r0_mm=10.0, cells=2)
    f = fold(d, 0.385)
    path = write_solid(f, tmp_path / f"spring{suffix}", thickness_mm=0.4)
    solid = thicken(f, thickness_mm=0.4)
    if suffix == ".stl":
        mesh = trimesh.load(path, force="mesh")
        assert len(mesh.faces) == solid.faces_vertices.shape[0]
        assert len(mesh.split(only_watertight=True)) == solid.n_plates
    else:
        scene = trimesh.load(path, force="scene")
        assert len(scene.geometry) == d.k
        assert sum(len(g.faces) for g in scene.geometry.values()) == solid.faces_vertices.shape[0]
        assert all(g.is_volume for g in scene.geometry.values())


def test_bad_thickness_gap_and_flat_state(tmp_path: Path) -> None:
    f = fold(Design.from_type("IOS-4", r0_mm=10.0, cells=1), 0.3)
    for kw in ({"thickness_mm": 0.0}, {"thickness_mm": float("nan")}, {"thickness_mm": 50.0}):
        with pytest.raises(InvalidParameterError, match="thickness"):
            thicken(f, **kw)
    with pytest.raises(InvalidParameterError, match="gap"):
        thicken(f, thickness_mm=0.5, gap_mm=-1.0)
    with pytest.raises(InvalidParameterError, match="z"):
        thicken(fold(Design.from_type("IOS-4", cells=1), 0.0), thickness_mm=0.5)
    with pytest.raises(InvalidParameterError, match="thickness"):  # mitres deeper than the facet
        thicken(fold(Design.from_type("IOS-4", cells=1), 0.02), thickness_mm=5.0)


def test_cli_mesh_thickness(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "s.3mf"
    assert main(["mesh", "IOS-4", "--cells", "1", "--z", "0.3", "--thickness", "0.5", "-o", str(out)]) == 0
    assert out.stat().st_size > 0
    assert (
        main(["mesh", "IOS-4", "--cells", "1", "--z", "0.3", "--thickness", "0.5", "-o", str(tmp_path / "s.obj")]) == 2
    )
    assert main(["mesh", "IOS-4", "--cells", "1", "--z", "0.3", "--gap", "0.5", "-o", str(tmp_path / "s.stl")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 3 and all(line.startswith("origami-spring: error: invalid") for line in err[1:])
    assert not (tmp_path / "s.obj").exists() and not (tmp_path / "s.stl").exists()
