"""Flat crease pattern: true-scale polygons, ids shared with the folded spring."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from origami_spring import Design, InvalidParameterError, flat_pattern, fold
from origami_spring.geometry.topology import FREE, PRIMARY, SECONDARY

TYPES = [f"{p}IOS-{2 * k}" for k in range(2, 7) for p in ("", "R")]


@given(name=st.sampled_from(TYPES), cells=st.integers(1, 5), r0=st.floats(2.0, 80.0))
def test_polygons_have_side_a_and_are_regular(name: str, cells: int, r0: float) -> None:
    d = Design.from_type(name, r0_mm=r0, cells=cells)
    p = flat_pattern(d)
    poly = p.vertices_coords[p.faces_ccw()]
    sides = np.linalg.norm(np.roll(poly, -1, axis=1) - poly, axis=-1)
    np.testing.assert_allclose(sides, d.side_mm, rtol=1e-9)
    area = 0.5 * np.sum(poly[..., 0] * np.roll(poly[..., 1], -1, 1) - np.roll(poly[..., 0], -1, 1) * poly[..., 1], 1)
    np.testing.assert_allclose(area, d.facet_area_mm2, rtol=1e-9)
    centre = poly.mean(axis=1)
    np.testing.assert_allclose(np.linalg.norm(poly - centre[:, None], axis=-1), d.r0_mm, rtol=1e-9)


@pytest.mark.parametrize("name", TYPES)
def test_creases_map_one_to_one_onto_folded_creases(name: str) -> None:
    d = Design.from_type(name, r0_mm=10.0, cells=3)
    p = flat_pattern(d)
    t = p.topology
    folded_edges = p.vertices_folded[p.edges_vertices]
    np.testing.assert_array_equal(folded_edges, t.edges_vertices)
    creases = t.edges_kind != FREE
    keys = {
        (int(r), *sorted(map(int, e))) for r, e in zip(t.edges_ribbon[creases], t.edges_vertices[creases], strict=True)
    }
    assert len(keys) == np.count_nonzero(creases)
    # within a ribbon a folded vertex is one flat vertex
    for ribbon in range(d.k):
        ids = p.vertices_folded[p.vertices_ribbon == ribbon]
        assert ids.size == np.unique(ids).size
    # secondary creases are long diagonals (2 r0); primary creases have length a
    length = np.linalg.norm(
        p.vertices_coords[p.edges_vertices[:, 1]] - p.vertices_coords[p.edges_vertices[:, 0]], axis=1
    )
    np.testing.assert_allclose(length[t.edges_kind == PRIMARY], d.side_mm, rtol=1e-12)
    np.testing.assert_allclose(length[t.edges_kind == SECONDARY], 2 * d.r0_mm, rtol=1e-12)


@pytest.mark.parametrize("name", ["IOS-4", "RIOS-6", "IOS-8"])
def test_flat_and_folded_faces_correspond(name: str) -> None:
    d = Design.from_type(name, r0_mm=10.0, cells=2)
    p = flat_pattern(d)
    f = fold(d, 0.4)
    np.testing.assert_array_equal(p.vertices_folded[p.faces_vertices], f.topology.faces_vertices)
    # every edge keeps its length from sheet to fold (isometric edges)
    flat_len = np.linalg.norm(
        p.vertices_coords[p.edges_vertices[:, 1]] - p.vertices_coords[p.edges_vertices[:, 0]], axis=1
    )
    polygon = f.topology.edges_kind != SECONDARY
    np.testing.assert_allclose(f.edge_lengths()[0][polygon], flat_len[polygon], rtol=1e-9)


@pytest.mark.parametrize("name", ["IOS-4", "RIOS-6", "IOS-8"])
def test_outline_is_the_cut_boundary(name: str) -> None:
    d = Design.from_type(name, r0_mm=10.0, cells=3)
    p = flat_pattern(d)
    for ribbon in range(d.k):
        loop = p.outline(ribbon)
        assert loop.size == 2 * d.cells * (2 * d.k - 2) + 2
        pts = p.vertices_coords[loop]
        area = 0.5 * np.sum(pts[:, 0] * np.roll(pts[:, 1], -1) - np.roll(pts[:, 0], -1) * pts[:, 1])
        assert area == pytest.approx(2 * d.cells * d.facet_area_mm2, rel=1e-9)
    b = p.ribbon_bounds_mm
    assert np.all(b[1:, 1] - b[:-1, 3] == pytest.approx(p.gap_mm))


def test_bad_ribbon_and_gap() -> None:
    d = Design.from_type("IOS-4")
    with pytest.raises(InvalidParameterError, match="ribbon"):
        flat_pattern(d).outline(2)
    with pytest.raises(InvalidParameterError, match="gap"):
        flat_pattern(d, gap_mm=-1.0)
