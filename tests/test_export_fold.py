"""FOLD 1.2 files parsed back and checked against the spec and Origami Simulator's constraints.

Origami Simulator reads only the top level: the complete pattern, every required array present,
``edges_foldAngle`` for every edge, upper-case assignments and no ``J``; ``C`` edges would need
``vertices_vertices`` and ``vertices_edges`` (written always). Fold angles are degrees, valley
positive, mountain negative; the folded frame shares the sheet's vertices, edges and faces and
keeps every edge at length a.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from origami_spring import Design, InvalidParameterError, fold, folding_angles
from origami_spring.export.fold import fold_document, write_fold
from origami_spring.export.fold_reader import resolve_frame
from origami_spring.export.patterns import write_pattern
from origami_spring.mechanics.params import TABLE_S2

REQUIRED = [
    "file_spec",
    "file_creator",
    "file_classes",
    "frame_classes",
    "frame_attributes",
    "frame_unit",
    "vertices_coords",
    "edges_vertices",
    "edges_assignment",
    "edges_foldAngle",
    "faces_vertices",
    "vertices_vertices",
    "vertices_edges",
]


def _signed_area(p: np.ndarray) -> float:
    return 0.5 * float(np.sum(p[:, 0] * np.roll(p[:, 1], -1) - np.roll(p[:, 0], -1) * p[:, 1]))


def _check_frame(frame: dict[str, Any], *, planar: bool) -> None:
    xy = np.asarray(frame["vertices_coords"], dtype=float)
    ev = np.asarray(frame["edges_vertices"], dtype=int)
    asg = frame["edges_assignment"]
    ang = np.asarray(frame["edges_foldAngle"], dtype=float)
    assert frame["frame_unit"] == "mm"
    assert len(asg) == len(ang) == len(ev)
    assert set(asg) <= {"M", "V", "B", "F"}
    assert np.all(np.abs(ang) <= 180.0 + 1e-9)
    asg_a = np.asarray(asg)
    assert np.all(ang[asg_a == "V"] >= 0) and np.all(ang[asg_a == "M"] <= 0)
    assert np.all(ang[asg_a == "B"] == 0)
    assert ev.min() >= 0 and ev.max() < len(xy)
    # vertices_vertices / vertices_edges agree with edges_vertices
    for v, (nbrs, eds) in enumerate(zip(frame["vertices_vertices"], frame["vertices_edges"], strict=True)):
        assert len(nbrs) == len(eds)
        for u, e in zip(nbrs, eds, strict=True):
            assert sorted(ev[e]) == sorted((u, v))
    if planar:
        assert xy.shape[1] == 2
        for f in frame["faces_vertices"]:
            assert _signed_area(xy[f]) > 0  # counter-clockwise
        # neighbours counter-clockwise round each vertex
        for v, nbrs in enumerate(frame["vertices_vertices"]):
            d = xy[nbrs] - xy[v]
            t = np.arctan2(d[:, 1], d[:, 0])
            assert np.sum(np.diff(np.r_[t, t[:1]]) < 0) <= 1  # cyclically increasing


@pytest.mark.parametrize("name", ["IOS-4", "RIOS-4", "IOS-6", "RIOS-6", "IOS-8", "RIOS-8"])
def test_fold_file_round_trip(tmp_path: Path, name: str) -> None:
    d = Design.from_type(name, r0_mm=10.0, cells=3)
    z = 0.55
    out = write_pattern(d, tmp_path / "spring.fold", z=z)
    doc = json.loads(out.read_text())
    for key in REQUIRED:
        assert key in doc, key
    assert doc["file_spec"] == 1.2 and "creasePattern" in doc["frame_classes"]
    assert all(k.startswith(("file_", "frame_", "vertices_", "edges_", "faces_", "ospring:")) for k in doc)
    _check_frame(doc, planar=True)
    n, k = d.cells, d.k
    asg = np.asarray(doc["edges_assignment"])
    kind = np.asarray(doc["ospring:edges_kind"])
    faces_ribbon = np.asarray(doc["ospring:faces_ribbon"])
    for i in range(k):
        assert np.sum(faces_ribbon == i) == 2 * n
    assert np.sum(kind == "primary") == k * (2 * n - 1)
    assert np.sum(kind == "secondary") == (2 * n * k if d.rigidized else 0)
    assert set(asg[kind == "free"]) == {"B"} and set(asg[kind != "free"]) <= {"M", "V"}
    # edge lengths in the sheet and in the folded frame are a; same vertices/edges/faces
    frames = doc["file_frames"]
    at = next(i for i, f in enumerate(frames) if "foldedForm" in f["frame_classes"])
    assert frames[at]["frame_parent"] == 0 and frames[at]["frame_inherit"] is True
    assert "edges_vertices" not in frames[at]  # shared with the sheet through inheritance
    folded = resolve_frame(doc, at + 1)
    _check_frame(folded, planar=False)
    assert folded["edges_vertices"] == doc["edges_vertices"]
    assert folded["faces_vertices"] == doc["faces_vertices"]
    assert len(folded["vertices_coords"]) == len(doc["vertices_coords"])
    ev = np.asarray(doc["edges_vertices"])
    polygon = kind != "secondary"
    for coords in (doc["vertices_coords"], folded["vertices_coords"]):
        p = np.asarray(coords, dtype=float)
        np.testing.assert_allclose(np.linalg.norm(p[ev[:, 1]] - p[ev[:, 0]], axis=1)[polygon], d.side_mm, rtol=1e-8)
    # the folded frame is fold(design, z): each sheet vertex sits at its folded vertex
    xyz = fold(d, z).vertices_coords[0][np.asarray(doc["ospring:vertices_folded"])]
    np.testing.assert_allclose(np.asarray(folded["vertices_coords"]), xyz, atol=1e-8)
    # one frame per ribbon alone
    ribbon_frames = [f for f in frames if "ospring:ribbon" in f]
    assert [f["ospring:ribbon"] for f in ribbon_frames] == list(range(k))
    for f in ribbon_frames:
        _check_frame(f, planar=True)
        assert len(f["faces_vertices"]) == 2 * n


def test_fold_angles_are_the_3d_dihedrals_in_degrees() -> None:
    """|edges_foldAngle| of each primary crease = 180 deg minus the facets' dihedral in the folded frame."""
    d = Design.from_type("RIOS-6", r0_mm=10.0, cells=2)
    z = 0.6
    doc = fold_document(d, z=z)
    folded = next(f for f in doc["file_frames"] if "foldedForm" in f["frame_classes"])
    p = np.asarray(folded["vertices_coords"], dtype=float)
    faces = [np.asarray(f) for f in doc["faces_vertices"]]
    ev = np.asarray(doc["edges_vertices"])
    kind = np.asarray(doc["ospring:edges_kind"])
    ang = np.asarray(doc["edges_foldAngle"])
    for e in np.flatnonzero(kind == "primary"):
        u, v = ev[e]
        touching = [f for f in faces if u in f and v in f]
        assert len(touching) == 2
        a, b = p[u], p[v]
        t = (b - a) / np.linalg.norm(b - a)
        h = []
        for f in touching:
            w = p[f].mean(axis=0) - a
            h.append(w - np.dot(w, t) * t)
        interior = math.degrees(math.acos(np.dot(h[0], h[1]) / np.linalg.norm(h[0]) / np.linalg.norm(h[1])))
        assert abs(ang[e]) == pytest.approx(180.0 - interior, abs=1e-6)
    expected = math.degrees(float(folding_angles(d, z).omega2_dihedral[0]))
    np.testing.assert_allclose(np.abs(ang[kind == "secondary"]), expected, rtol=1e-9)


def test_fold_default_angles_are_the_free_state_table_s2() -> None:
    """Top-level edges_foldAngle at the free state z~0 (Table S2: RIOS-4 0.385), not the flat +-180."""
    d = Design.from_type("RIOS-4", r0_mm=10.0, cells=2)
    doc = fold_document(d)
    z0 = TABLE_S2["RIOS-4"].z0
    assert doc["ospring:z"] == z0
    kind = np.asarray(doc["ospring:edges_kind"])
    ang = np.asarray(doc["edges_foldAngle"])
    fa = folding_angles(d, z0)
    np.testing.assert_allclose(np.abs(ang[kind == "primary"]), 180.0 - math.degrees(fa.omega1_dihedral[0]), rtol=1e-9)
    np.testing.assert_allclose(np.abs(ang[kind == "secondary"]), math.degrees(fa.omega2_dihedral[0]), rtol=1e-9)
    assert np.all(np.abs(ang[kind == "primary"]) < 179.0)
    with pytest.raises(InvalidParameterError, match="Table S2"):
        fold_document(Design.from_type("IOS-10", cells=1))  # no published free state: z must be given


def test_fold_flat_folded_at_zero_is_plus_minus_180() -> None:
    d = Design.from_type("RIOS-4", r0_mm=10.0, cells=2)
    doc = fold_document(d, z=0.0)
    kind = np.asarray(doc["ospring:edges_kind"])
    ang = np.asarray(doc["edges_foldAngle"])
    asg = np.asarray(doc["edges_assignment"])
    prim = kind == "primary"
    np.testing.assert_allclose(ang[prim & (asg == "V")], 180.0, atol=1e-6)
    np.testing.assert_allclose(ang[prim & (asg == "M")], -180.0, atol=1e-6)
    np.testing.assert_allclose(ang[kind == "secondary"], 0.0, atol=1e-6)


def test_fold_glue_tabs_and_single_ribbon() -> None:
    d = Design.from_type("IOS-6", r0_mm=10.0, cells=2)
    depth = 3.0
    doc = fold_document(d, z=0.4, glue_tab_mm=depth)
    _check_frame(doc, planar=True)
    kind = np.asarray(doc["ospring:edges_kind"])
    assert np.sum(kind == "glue-fold") == d.k - 1 and np.sum(kind == "glue-tab") == 3 * (d.k - 1)
    assert len(doc["faces_vertices"]) == 2 * d.cells * d.k + d.k - 1
    ang = np.asarray(doc["edges_foldAngle"])
    np.testing.assert_allclose(ang[kind == "glue-fold"], -180.0)
    folded = next(f for f in doc["file_frames"] if "foldedForm" in f["frame_classes"])
    ev = np.asarray(doc["edges_vertices"])
    tab = (kind == "glue-tab") | (kind == "glue-fold")
    for coords in (doc["vertices_coords"], folded["vertices_coords"]):
        p = np.asarray(coords, dtype=float)
        lengths = np.linalg.norm(p[ev[tab, 1]] - p[ev[tab, 0]], axis=1)
        tabs = d.k - 1  # shoulders depth*sqrt(2), top a - 2 depth, fold line a: the same folded
        expected = np.sort([depth * math.sqrt(2)] * 2 * tabs + [d.side_mm - 2 * depth] * tabs + [d.side_mm] * tabs)
        np.testing.assert_allclose(np.sort(lengths), expected, rtol=1e-9)
    one = fold_document(d, z=0.3, ribbon=2, glue_tab_mm=depth)
    assert set(one["ospring:faces_ribbon"]) == {2}
    assert len(one["faces_vertices"]) == 2 * d.cells + 1
    assert len(one["file_frames"]) == 2  # the ribbon alone, the folded form


def test_fold_suffix_and_inputs(tmp_path: Path) -> None:
    d = Design.from_type("IOS-4", cells=1)
    with pytest.raises(InvalidParameterError, match="frames"):
        fold_document(d, frames=[0.2, 1.5])
    with pytest.raises(InvalidParameterError, match="frames"):
        fold_document(d, frames=[])
    with pytest.raises(InvalidParameterError, match="fold"):
        write_fold(d, tmp_path / "x.FOLD")
    with pytest.raises(InvalidParameterError, match="z"):
        fold_document(d, z=1.0)
    with pytest.raises(InvalidParameterError, match="ribbon"):
        fold_document(d, ribbon=-1)


@settings(max_examples=12)
@given(
    k=st.integers(2, 6),
    rigid=st.booleans(),
    cells=st.integers(1, 3),
    z=st.floats(0.0, 0.9),
)
def test_fold_document_invariants(k: int, rigid: bool, cells: int, z: float) -> None:
    d = Design.from_type(("R" if rigid else "") + f"IOS-{2 * k}", r0_mm=7.0, cells=cells)
    doc = json.loads(json.dumps(fold_document(d, z=z)))  # JSON-serialisable
    _check_frame(doc, planar=True)
    folded = doc["file_frames"][-1]
    assert "foldedForm" in folded["frame_classes"]
    ev = np.asarray(doc["edges_vertices"])
    kind = np.asarray(doc["ospring:edges_kind"])
    p = np.asarray(folded["vertices_coords"], dtype=float)
    lengths = np.linalg.norm(p[ev[:, 1]] - p[ev[:, 0]], axis=1)
    np.testing.assert_allclose(lengths[kind != "secondary"], d.side_mm, rtol=1e-8)
    assert len(doc["faces_vertices"]) == 2 * k * cells


def _newell(p: np.ndarray) -> np.ndarray:
    q = np.roll(p, -1, axis=0)
    n = np.array(
        [
            np.sum((p[:, 1] - q[:, 1]) * (p[:, 2] + q[:, 2])),
            np.sum((p[:, 2] - q[:, 2]) * (p[:, 0] + q[:, 0])),
            np.sum((p[:, 0] - q[:, 0]) * (p[:, 1] + q[:, 1])),
        ]
    )
    return n / np.linalg.norm(n)


@pytest.mark.parametrize("name", ["IOS-4", "RIOS-6", "IOS-8", "IOS-10"])
def test_fold_angle_sign_matches_the_folded_geometry(name: str) -> None:
    """Valley (+) means the faces turn their printed (front) sides towards each other in 3D.

    For edge u->v with face L on its left in the sheet and R on its right, front normals n_L, n_R
    (faces are counter-clockwise in the sheet, so Newell normals of the 3D frame are the front
    normals): valley <=> (n_L x n_R) . (v - u) < 0.
    """
    d = Design.from_type(name, r0_mm=10.0, cells=2)
    doc = fold_document(d, z=0.5)
    folded = doc["file_frames"][-1]
    p = np.asarray(folded["vertices_coords"], dtype=float)
    faces = doc["faces_vertices"]
    kind = np.asarray(doc["ospring:edges_kind"])
    ang = np.asarray(doc["edges_foldAngle"])
    for e in np.flatnonzero(kind == "primary"):
        u, v = doc["edges_vertices"][e]
        left = right = None
        for f in faces:
            for a, b in zip(f, f[1:] + f[:1], strict=True):
                if (a, b) == (u, v):
                    left = f
                elif (a, b) == (v, u):
                    right = f
        assert left is not None and right is not None
        s = np.dot(np.cross(_newell(p[left]), _newell(p[right])), p[v] - p[u])
        assert np.sign(ang[e]) == -np.sign(s)


@pytest.mark.parametrize("name", ["IOS-6", "RIOS-8"])
def test_fold_frames_along_the_stretch(tmp_path: Path, name: str) -> None:
    """--frames A:B:N: one inheriting foldedForm frame per z~; every edge keeps length a in every frame,
    the frames share the sheet's vertices, edges and faces, and each frame's angles are its z~'s."""
    from origami_spring.cli import main

    d = Design.from_type(name, r0_mm=10.0, cells=2)
    out = tmp_path / "s.fold"
    assert main(["pattern", name, "--r0", "10", "--cells", "2", "-o", str(out), "--frames", "0.1:0.9:5"]) == 0
    doc = json.loads(out.read_text())
    zs = [0.1, 0.3, 0.5, 0.7, 0.9]
    folded = [i + 1 for i, f in enumerate(doc["file_frames"]) if "foldedForm" in f["frame_classes"]]
    assert len(folded) == len(zs) and doc["ospring:frames_z"] == pytest.approx(zs)
    ev = np.asarray(doc["edges_vertices"])
    kind = np.asarray(doc["ospring:edges_kind"])
    for index, z in zip(folded, zs, strict=True):
        frame = resolve_frame(doc, index)
        assert frame["ospring:z"] == pytest.approx(z)
        assert frame["edges_vertices"] == doc["edges_vertices"] and frame["faces_vertices"] == doc["faces_vertices"]
        p = np.asarray(frame["vertices_coords"], dtype=float)
        assert p.shape == (len(doc["vertices_coords"]), 3)
        lengths = np.linalg.norm(p[ev[:, 1]] - p[ev[:, 0]], axis=1)
        np.testing.assert_allclose(lengths[kind != "secondary"], d.side_mm, rtol=1e-8)
        expected = 180.0 - math.degrees(float(folding_angles(d, z).omega1_dihedral[0]))
        np.testing.assert_allclose(np.abs(np.asarray(frame["edges_foldAngle"])[kind == "primary"]), expected)
        _check_frame(frame, planar=False)
