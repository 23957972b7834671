"""Folded 3D of segmented springs: composed from fold(), mirror symmetry, one run == the uniform spring."""

from __future__ import annotations

import numpy as np
import pytest

from origami_spring import Design, fold
from origami_spring.geometry.segmented import fold_segments
from origami_spring.geometry.segments import SpringDesign
from origami_spring.geometry.topology import SECONDARY

Z = np.array([0.0, 0.35, 0.8])


@pytest.mark.parametrize("name", ["IOS-4", "RIOS-6", "IOS-8"])
def test_one_segment_and_a_split_run_equal_the_uniform_fold(name: str) -> None:
    d = Design.from_type(name, cells=3)
    ref = fold(d, Z)
    one = fold_segments(SpringDesign.uniform(d), Z)
    assert np.array_equal(one.vertices_coords, ref.vertices_coords)
    split = fold_segments(SpringDesign.from_spec(f"{name}:1,{name}:2"), Z)
    assert split.vertices_coords == pytest.approx(ref.vertices_coords, abs=1e-12)
    for key in ("faces_vertices", "edges_vertices", "edges_assignment", "edges_kind", "edges_faces", "faces_index"):
        assert np.array_equal(getattr(split.topology, key), getattr(ref.topology, key)), key
    assert split.joints[0].kind == "ribbon" and split.joints[0].gap_mm.max() < 1e-12


@pytest.mark.parametrize("name", ["IOS-4", "RIOS-6"])
def test_left_chirality_is_the_mirror_image_with_negated_twist(name: str) -> None:
    right = fold_segments(SpringDesign.from_spec(f"{name}:2:right"), Z)
    left = fold_segments(SpringDesign.from_spec(f"{name}:2:left"), Z)
    assert np.array_equal(left.vertices_coords * [1.0, -1.0, 1.0], right.vertices_coords)
    k2 = 2 * right.spring.k
    mm = np.arange(k2)
    assert np.array_equal(left.topology.faces_vertices, right.topology.faces_vertices[:, (-mm) % k2])

    # faces stay counter-clockwise seen from +z: the signed area of the xy projection keeps its sign
    def area(f):  # type: ignore[no-untyped-def]
        p = f.vertices_coords[1][f.topology.faces_vertices]
        return np.sum(p[..., 0] * np.roll(p[..., 1], -1, axis=1) - np.roll(p[..., 0], -1, axis=1) * p[..., 1], axis=1)

    assert np.all(np.sign(area(left)) == np.sign(area(right)))
    from origami_spring.mechanics.series import kinematic_state

    s = kinematic_state(SpringDesign.from_spec(f"{name}:2:left"), Z)
    r = kinematic_state(SpringDesign.from_spec(f"{name}:2:right"), Z)
    assert np.array_equal(s.twist_rad("geometric"), -r.twist_rad("geometric"))


def test_secondary_creases_only_in_rios_segments_and_glued_flip() -> None:
    spring = SpringDesign.from_spec("RIOS-4:1,IOS-4:2,RIOS-4:1:left")
    sf = fold_segments(spring, Z)
    top = sf.topology
    sec = top.edges_kind == SECONDARY
    assert set(sf.faces_segment[top.edges_faces[sec, 0]]) == {0, 2}
    assert sec.sum() == 4 * 2  # 2k faces per cell, one diagonal each, in 2 RIOS cells
    assert [j.kind for j in sf.joints] == ["ribbon", "glued"]
    glued = sf.joints[1]
    assert glued.gap_mm[0] < 1e-12  # folded flat, the glued polygons coincide vertex for vertex
    e = sf.folded().edge_lengths()  # every polygon edge keeps the side a (the kernel's isometry)
    assert np.abs(e[:, top.edges_kind != SECONDARY] - spring.side_mm).max() < 1e-9
