"""Facet interpenetration check and penalty contact of the structural solver (issue 5, item 5)."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from contact_reference import contact_energy
from fd_pairs import check_pair_derivatives
from origami_spring import Design
from origami_spring.cli import EXIT_BAD_INPUT, main
from origami_spring.constants import TRIANGLE_INTERSECTION_TOL_MM
from origami_spring.solver import SolverOptions, stretch
from origami_spring.solver.contact import (
    ContactLaw,
    facet_triangles,
    interpenetrations,
    point_box_pairs,
    triangle_candidate_pairs,
    triangles_intersect,
)
from origami_spring.solver.model import build_model
from origami_spring.solver.result import Outcome
from origami_spring.solver.results import CSV_COLUMNS, path_table, snap_throughs, summary
from origami_spring.solver.trace import simulate

UNIT = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]


def _hit(a: list[list[float]], b: list[list[float]]) -> bool:
    h1, _, _ = triangles_intersect(np.array([a]), np.array([b]))
    h2, _, _ = triangles_intersect(np.array([b]), np.array([a]))
    assert h1[0] == h2[0]  # symmetric
    return bool(h1[0])


@pytest.mark.parametrize(
    ("other", "expected"),
    [
        ([[0.2, 0.2, -1.0], [0.2, 0.2, 1.0], [0.3, 0.3, 1.0]], True),  # crossing: pierces the interior
        ([[0.3, -0.5, -1.0], [0.3, -0.5, 1.0], [0.3, 2.0, -1.0]], True),  # crossing through two edges
        ([[0.2, 0.2, 0.0], [0.2, 0.2, 1.0], [0.3, 0.3, 1.0]], False),  # touching with a vertex
        ([[0.1, 0.1, 0.0], [0.4, 0.1, 0.0], [0.2, 0.2, 1.0]], False),  # touching with an edge (lies on it)
        ([[0.0, 0.0, 1.0], [1.0, 0.0, 1.0], [0.0, 1.0, 1.0]], False),  # disjoint, parallel
        ([[2.0, 2.0, -1.0], [2.0, 2.0, 1.0], [3.0, 3.0, 1.0]], False),  # disjoint, crossing the plane outside
        ([[0.1, 0.1, 0.0], [1.0, 0.1, 0.0], [0.1, 1.0, 0.0]], True),  # coplanar overlap
        ([[0.1, 0.1, 0.0], [0.3, 0.1, 0.0], [0.1, 0.3, 0.0]], True),  # coplanar, contained
        ([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 1.0, 0.0]], False),  # coplanar, side by side (shared edge)
        ([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]], False),  # shared edge, folded at 90 deg
        ([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 1e-9]], True),  # shared edge, folded shut onto it
        ([[0.0, 0.0, 0.0], [-1.0, 0.0, 0.5], [0.0, -1.0, -0.5]], False),  # shared vertex only
        ([[0.2, 0.2, -1.0], [0.2, 0.2, 1.0], [0.2, 0.2, 0.5]], False),  # degenerate (a segment)
    ],
)
def test_triangle_intersection_hand_cases(other: list[list[float]], expected: bool) -> None:
    assert _hit(UNIT, other) is expected


def test_intersection_tolerance_separates_touching_from_crossing() -> None:
    tol = TRIANGLE_INTERSECTION_TOL_MM
    dipped = [[0.2, 0.2, -10 * tol], [0.2, 0.2, 1.0], [0.3, 0.3, 1.0]]
    grazing = [[0.2, 0.2, -0.1 * tol], [0.2, 0.2, 1.0], [0.3, 0.3, 1.0]]
    assert _hit(UNIT, dipped) and not _hit(UNIT, grazing)
    _, length, depth = triangles_intersect(np.array([UNIT]), np.array([dipped]))
    assert depth[0] == pytest.approx(10 * tol, rel=1e-3) and length[0] > 0


def _segment_hits_triangle(p: np.ndarray, q: np.ndarray, t: np.ndarray) -> bool:
    """Reference: does the open segment p-q cross the triangle t (Moller-Trumbore)?"""
    e1, e2, d = t[1] - t[0], t[2] - t[0], q - p
    h = np.cross(d, e2)
    a = float(e1 @ h)
    if abs(a) < 1e-12:
        return False
    s = p - t[0]
    u = float(s @ h) / a
    qv = np.cross(s, e1)
    v = float(d @ qv) / a
    w = float(e2 @ qv) / a
    return 0 < u < 1 and 0 < v < 1 - u and 0 < w < 1


def _reference_hit(a: np.ndarray, b: np.ndarray) -> bool:
    edges = ((0, 1), (1, 2), (2, 0))
    return any(_segment_hits_triangle(a[i], a[j], b) for i, j in edges) or any(
        _segment_hits_triangle(b[i], b[j], a) for i, j in edges
    )


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**31 - 1))
def test_intersection_matches_edge_piercing_reference_on_random_pairs(seed: int) -> None:
    """In general position two triangles intersect iff an edge of one pierces the other."""
    rng = np.random.default_rng(seed)
    a = rng.normal(size=(60, 3, 3))
    b = rng.normal(size=(60, 3, 3)) * 0.8 + rng.normal(size=(60, 1, 3)) * 0.5
    hit, _, _ = triangles_intersect(a, b)
    ref = np.array([_reference_hit(a[i], b[i]) for i in range(60)])
    np.testing.assert_array_equal(hit, ref)


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**31 - 1), st.integers(0, 40), st.booleans(), st.sampled_from([0.0, 0.3]))
def test_triangle_broad_phase_equals_brute_force_in_sorted_rows(seed: int, n: int, snap: bool, margin: float) -> None:
    """Triangle pairs whose boxes grown by the margin overlap and that share no node, every pair tested
    directly; rows sorted, i < j (the order of ``Interpenetration.triangles``)."""
    rng = np.random.default_rng(seed)
    x = rng.uniform(0, 10, size=(30, 3))
    if snap:  # integer vertices: touching boxes, zero-size extents, identical triangles
        x = np.round(x / 3.0)
    tris = rng.integers(0, 30, size=(n, 3))
    tris[rng.random(n) < 0.1] = tris[0] if n else 0  # repeated triangles
    cand = triangle_candidate_pairs(x, tris, margin_mm=margin)
    lo, hi = x[tris].min(axis=1) - margin, x[tris].max(axis=1) + margin
    brute = [
        [i, j]
        for i in range(n)
        for j in range(i + 1, n)
        if np.all(lo[i] <= hi[j]) and np.all(lo[j] <= hi[i]) and not set(tris[i]) & set(tris[j])
    ]
    assert cand.tolist() == brute


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**31 - 1), st.integers(0, 40), st.integers(0, 30), st.booleans())
def test_point_box_sweep_equals_brute_force(seed: int, n_points: int, n_boxes: int, snap: bool) -> None:
    """The contact active set's node-in-grown-box search = every (point, box) pair tested directly."""
    rng = np.random.default_rng(seed)
    pts = rng.uniform(0, 10, size=(n_points, 3))
    lo = rng.uniform(0, 10, size=(n_boxes, 3))
    hi = lo + rng.uniform(0, 3, size=(n_boxes, 3))
    if snap:  # points exactly on box faces and duplicates
        pts, lo, hi = np.round(pts), np.round(lo), np.round(hi)
    point, box = point_box_pairs(pts, lo, hi)
    found = {(int(p), int(b)) for p, b in zip(point, box, strict=True)}
    brute = {(p, b) for p in range(n_points) for b in range(n_boxes) if np.all((lo[b] <= pts[p]) & (pts[p] <= hi[b]))}
    assert found == brute and len(found) == point.size


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 2**31 - 1))
def test_broad_plus_exact_phase_equals_brute_force_on_triangle_soups(seed: int) -> None:
    rng = np.random.default_rng(seed)
    x = rng.uniform(0, 6, size=(45, 3))
    tris = np.array([rng.choice(45, size=3, replace=False) for _ in range(40)], dtype=np.int64)
    cand = triangle_candidate_pairs(x, tris)
    hit, _, _ = triangles_intersect(x[tris[cand[:, 0]]], x[tris[cand[:, 1]]])
    fast = {(int(i), int(j)) for i, j in cand[hit]}
    i, j = np.triu_indices(tris.shape[0], 1)
    share = np.any(tris[i][:, :, None] == tris[j][:, None, :], axis=(1, 2))
    i, j = i[~share], j[~share]
    brute_hit, _, _ = triangles_intersect(x[tris[i]], x[tris[j]])
    assert fast == {(int(a), int(b)) for a, b in zip(i[brute_hit], j[brute_hit], strict=True)}


def _fd_check(x: np.ndarray, pairs: np.ndarray, side: np.ndarray, law: ContactLaw) -> None:
    check_pair_derivatives(lambda y: contact_energy(y, pairs, side, law), x, pairs, law.stiffness_N_per_mm, law.d0_mm)


def _node_over_triangles(rng: np.random.Generator, m: int, gap: np.ndarray, bary_lo: float) -> tuple:
    tri = rng.normal(size=(m, 3, 3))
    w = rng.dirichlet([1, 1, 1], size=m) * (1 - 3 * bary_lo) + bary_lo
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    n /= np.linalg.norm(n, axis=1)[:, None]
    side = rng.choice([-1.0, 1.0], size=m)
    p = np.einsum("pv,pvi->pi", w, tri) + (side * gap)[:, None] * n
    x = np.empty((4 * m, 3))
    x[0::4], x[1::4], x[2::4], x[3::4] = p, tri[:, 0], tri[:, 1], tri[:, 2]
    return x, np.arange(4 * m).reshape(m, 4), side


@settings(max_examples=15, deadline=None)
@given(st.integers(0, 2**31 - 1))
def test_contact_gradient_and_hessian_match_finite_differences(seed: int) -> None:
    rng = np.random.default_rng(seed)
    law = ContactLaw(d0_mm=0.05, stiffness_N_per_mm=170.0)
    # inside, in the edge fade (barycentric within +-delta of 0), and through the plane (g < 0)
    x, pairs, side = _node_over_triangles(rng, 40, rng.uniform(-0.03, 0.045, size=40), -0.06)
    _fd_check(x, pairs, side, law)


def test_contact_derivatives_near_the_threshold() -> None:
    """phi is C2 at g = d0: FD agrees on both sides and energy, force and stiffness vanish there."""
    rng = np.random.default_rng(7)
    law = ContactLaw(d0_mm=0.05, stiffness_N_per_mm=170.0)
    for gap in (0.05 - 2e-4, 0.05 - 1e-5):
        x, pairs, side = _node_over_triangles(rng, 20, np.full(20, gap), 0.1)
        _fd_check(x, pairs, side, law)
    x, pairs, side = _node_over_triangles(rng, 20, np.full(20, 0.05 - 1e-4), 0.1)
    e, g, h = contact_energy(x, pairs, side, law)
    assert g is not None and h is not None
    assert np.all(e > 0) and np.all(e < 170 * 1e-12 / 0.15 * 1.01)  # kappa (d0-g)^3 / (3 d0)
    x_out, pairs, side = _node_over_triangles(rng, 20, np.full(20, 0.05 + 1e-6), 0.1)
    e, g, h = contact_energy(x_out, pairs, side, law)
    assert g is not None and h is not None
    assert np.all(e == 0) and np.all(g == 0) and np.all(h == 0)


def test_contact_distance_option_is_validated() -> None:
    from origami_spring.errors import InvalidParameterError

    with pytest.raises(InvalidParameterError, match="contact_distance_mm"):
        SolverOptions(contact=True, contact_distance_mm=-1.0)


def test_contact_force_at_zero_gap_is_kappa_d0_along_the_normal() -> None:
    law = ContactLaw(d0_mm=0.05, stiffness_N_per_mm=200.0)
    x = np.array([[0.25, 0.25, 0.0], *UNIT])
    e, g, _ = contact_energy(x, np.array([[0, 1, 2, 3]]), np.array([1.0]), law)
    assert g is not None
    assert e[0] == pytest.approx(200.0 * 0.05**2 / 3)
    np.testing.assert_allclose(g[0, :3], [0.0, 0.0, -200.0 * 0.05], atol=1e-12)  # dU/dz: pushes up
    np.testing.assert_allclose(g.reshape(4, 3).sum(axis=0), 0.0, atol=1e-12)  # no net force


def test_free_state_and_stretch_counts_are_recorded_per_increment() -> None:
    m = build_model(Design.from_type("IOS-4", cells=2))
    tris, facet = facet_triangles(m)
    assert tris.shape == (m.facet_nodes.size, 3) and facet.max() == m.facet_nodes.shape[0] - 1
    r = stretch(m, 8.0, SolverOptions(steps=8, check_contact=True))
    cols = path_table(r)
    assert CSV_COLUMNS[-2:] == ("energy_contact_mJ", "hinge_pass_through")
    assert CSV_COLUMNS[CSV_COLUMNS.index("converged") + 1] == "interpenetrations"
    for inc, count in zip(r.increments, cols["interpenetrations"], strict=True):
        assert interpenetrations(m, inc.x).count == count
    # without check_contact only the first and the last rows are checked
    unchecked = path_table(stretch(m, 8.0, SolverOptions(steps=8)))["interpenetrations"]
    assert np.isfinite(unchecked[[0, -1]]).all() and not np.isfinite(unchecked[1:-1]).any()
    s = summary(r)
    json.dumps(s)
    assert {"worst_pairs", "pairs_of_non_adjacent_facets", "z_range"} <= set(s["interpenetration"])  # type: ignore[arg-type]


@pytest.mark.slow
def test_cli_ios4_n2_compressed_with_contact_never_interpenetrates(tmp_path) -> None:
    """IOS-4 n = 2 from z~0 = 0.242 (Table S2) to z~ = 0.18 (-4.2 mm of its 6.8 mm free length) with --contact:
    every increment converged, no intersecting fan triangles and no hinge through flat; the penalty did work.
    (--check-contact: the intersection test runs at every row only when asked; otherwise at the first and
    last.) z~0/2, -8.2 mm on the paper's map, is refused: it would take the top through the base."""
    out, js = tmp_path / "c.csv", tmp_path / "c.json"
    args = ["simulate", "IOS-4", "--cells", "2", "--steps", "20", "--contact", "--check-contact", "-q"]
    assert main([*args, "--to", "0.121", "-o", str(out)]) == EXIT_BAD_INPUT and not out.exists()
    assert main([*args, "--to", "0.18", "-o", str(out), "--summary", str(js)]) == 0
    rows = list(csv.DictReader(out.open()))
    assert tuple(rows[0]) == CSV_COLUMNS and all(r["converged"] == "true" for r in rows)
    assert float(rows[-1]["z"]) == pytest.approx(0.18, abs=1e-9)
    assert min(float(r["length_mm"]) for r in rows) > 2.0
    assert all(r["interpenetrations"] == "0" and r["hinge_pass_through"] == "0" for r in rows)
    assert max(float(r["energy_contact_mJ"]) for r in rows) > 0
    s = json.loads(js.read_text())
    assert s["contact"] is True and s["interpenetration"]["increments_with_interpenetration"] == 0


def test_cli_contact_options_are_validated(tmp_path, capsys) -> None:
    out = tmp_path / "x.csv"
    args = ["simulate", "IOS-4", "--cells", "2", "--to", "0.2", "-q", "-o", str(out)]
    assert main([*args, "--contact", "--contact-distance", "0"]) == EXIT_BAD_INPUT
    assert "invalid --contact-distance" in capsys.readouterr().err
    assert not out.exists()


@pytest.mark.slow
def test_ios4_n2_compressed_without_contact_interpenetrates() -> None:
    """Without contact the facets pass through each other when IOS-4 n = 2 is compressed towards its base.

    Target -6.5 mm, short of the 6.8 mm free length (z~0/2 on the paper's map, -8.2 mm, is past it). Measured
    on the converged part of the path (interpenetrations counted at every increment): the count is > 0 from
    the third increment (0.98 mm) and reaches 20 fan-triangle pairs (the contact run of the test above keeps
    it at 0). The path does not reach the target: near -6.28 mm a fold crease reaches theta = 0 (folds flat),
    and going on would take the
    hinge across theta = 0, where its energy jumps; the Newton never accepts an energy-raising step,
    so the path stops there with outcome ``min_increment`` and keeps its converged increments. The
    previous release silently accepted such a step and reported > 30 pairs and a hinge through flat
    at z~0/2; that end state was not an equilibrium, so it is no longer the claim. No hinge passes
    through flat on the converged part.

    Newton budget 15 iterations (default 30): every converged increment takes at most 11, so the path is
    the one of the default budget to the last bit (measured: every increment's nodes and every column of
    the table); the budget only bounds the failing attempts at the flat fold, which took 2/3 of this
    test's CPU time (3.6 s with 30, 1.6 s with 15).
    """
    d = Design.from_type("IOS-4", cells=2)
    m = build_model(d)
    target = -6.5
    r = simulate(m, target, SolverOptions(steps=20, contact=False, check_contact=True, max_iterations=15))
    assert r.outcome is Outcome.MIN_INCREMENT and not r.complete
    cols = path_table(r)
    w = np.array([i.stretch_mm for i in r.increments])
    assert w[-1] < 0.9 * target  # most of the way (measured -6.28 of -6.5 mm)
    assert np.all(cols["interpenetrations"] >= 0)  # every increment was checked
    assert np.all(cols["interpenetrations"][3:] > 0) and cols["interpenetrations"].max() >= 15
    assert cols["hinge_pass_through"].max() == 0


@pytest.mark.slow
def test_energy_balance_with_contact_on_within_1_percent() -> None:
    """Work of the end force = stored energy gained, contact included (compression into contact).

    d0 = 1 mm so that the penalty carries most of the energy (> 80 %); the default 0.5 t case is
    checked too (there contact stores < 0.1 % of the energy before the first snap).
    """
    m = build_model(Design.from_type("IOS-4", cells=2))
    r = stretch(m, -1.3, SolverOptions(steps=30, contact=True, contact_distance_mm=1.0))
    cols = path_table(r)
    assert len(snap_throughs(r)) == 0
    assert cols["energy_contact_mJ"][-1] > 0.8 * r.increments[-1].energy.total_mJ
    w = np.r_[0.0, [i.stretch_mm for i in r.increments[1:]]]
    work = float(np.trapezoid(cols["force_N"], w))
    stored = [i.energy.total_mJ for i in r.increments]
    assert work == pytest.approx(stored[-1] - stored[0], rel=0.01)
    r = stretch(m, -3.0, SolverOptions(steps=60, contact=True))
    cols = path_table(r)
    assert len(snap_throughs(r)) == 0 and cols["energy_contact_mJ"][-1] > 0
    w = np.r_[0.0, [i.stretch_mm for i in r.increments[1:]]]
    work = float(np.trapezoid(cols["force_N"], w))
    stored = [i.energy.total_mJ for i in r.increments]
    assert work == pytest.approx(stored[-1] - stored[0], rel=0.01)
