"""Compiled contact kernels equal their numpy references (1e-12 relative), and the active set as a value."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from contact_reference import contact_energy, edge_contact_energy
from origami_spring import Design
from origami_spring.solver.contact import (
    ActiveSet,
    ContactGeometry,
    ContactLaw,
    EdgeEdgeTerm,
    NodeTriangleTerm,
    PairSet,
    kernels,
    merge_pairs,
    rebuild,
)
from origami_spring.solver.model import build_model

LAW = ContactLaw(d0_mm=0.05, stiffness_N_per_mm=170.0)


def _assert_equal_rel(a: np.ndarray, b: np.ndarray, rel: float) -> None:
    scale = max(float(np.abs(b).max()), 1e-300) if b.size else 1.0
    assert np.abs(a - b).max(initial=0.0) <= rel * scale


def _compare(term_cls: type, reference, x: np.ndarray, pairs: np.ndarray, side: np.ndarray) -> int:
    """Kernel vs reference, relative to the largest entry: energies, gradients and Hessians to 1e-12 (also
    for nearly parallel edges: both take |n|^2 and the numerators of s, t from cross products)."""
    term = term_cls(pairs, side, LAW)
    for order in (0, 1, 2):
        e, g, h = term.evaluate(x, order)
        e0, g0, h0 = reference(x, pairs, side, LAW, order=order)
        _assert_equal_rel(e, e0, 1e-12)
        if order >= 1:
            _assert_equal_rel(g, g0, 1e-12)
        if order == 2:
            _assert_equal_rel(h, h0, 1e-12)
    return int(np.count_nonzero(e0 > 0))


def _node_pairs(rng: np.random.Generator, m: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    # well-shaped triangles (a perturbed reference triangle, rotated, scaled): the comparison is then at
    # round-off, not at the conditioning of slivers
    ref = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.5, 0.8, 0.0]])
    q, _ = np.linalg.qr(rng.normal(size=(m, 3, 3)))
    tri = np.einsum("pij,vj->pvi", q, ref) + 0.15 * rng.normal(size=(m, 3, 3))
    tri = tri * rng.uniform(0.5, 2.0, size=(m, 1, 1)) + rng.normal(size=(m, 1, 3))
    w = rng.dirichlet([1, 1, 1], size=m) * 1.3 - 0.1  # inside, in the fade and outside
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    n /= np.linalg.norm(n, axis=1)[:, None]
    side = rng.choice([-1.0, 1.0], size=m)
    gap = rng.uniform(-0.04, 0.06, size=m)
    x = np.empty((4 * m, 3))
    x[0::4] = np.einsum("pv,pvi->pi", w, tri) + (side * gap)[:, None] * n
    x[1::4], x[2::4], x[3::4] = tri[:, 0], tri[:, 1], tri[:, 2]
    return x, np.arange(4 * m).reshape(m, 4), side


def _edge_pairs(rng: np.random.Generator, m: int, max_angle: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Edge pairs crossing at angles up to ``max_angle`` (small: near-parallel, in and below the fade)."""
    d1 = rng.normal(size=(m, 3))
    d1 /= np.linalg.norm(d1, axis=1)[:, None]
    perp = np.cross(d1, rng.normal(size=(m, 3)))
    perp /= np.linalg.norm(perp, axis=1)[:, None]
    ang = rng.uniform(0.0, max_angle, size=m)
    d2 = np.cos(ang)[:, None] * d1 + np.sin(ang)[:, None] * perp
    normal = np.cross(d1, d2)
    nn = np.linalg.norm(normal, axis=1)
    normal = np.where(nn[:, None] > 1e-12, normal / np.maximum(nn, 1e-300)[:, None], perp)
    s, t = rng.uniform(-0.1, 1.1, size=m), rng.uniform(-0.1, 1.1, size=m)
    gap = rng.uniform(-0.04, 0.06, size=m)
    p0 = rng.normal(size=(m, 3))
    p1 = p0 + d1
    q_close = p0 + s[:, None] * d1 + gap[:, None] * normal
    q0 = q_close - t[:, None] * d2
    q1 = q0 + d2
    x = np.empty((4 * m, 3))
    x[0::4], x[1::4], x[2::4], x[3::4] = p0, p1, q0, q1
    side = rng.choice([-1.0, 1.0], size=m)
    return x, np.arange(4 * m).reshape(m, 4), side


@settings(max_examples=10, deadline=None)
@given(st.integers(0, 2**31 - 1))
def test_node_triangle_kernel_equals_reference_on_random_pairs(seed: int) -> None:
    x, pairs, side = _node_pairs(np.random.default_rng(seed), 60)
    _compare(NodeTriangleTerm, contact_energy, x, pairs, side)


def test_node_triangle_kernel_equals_reference_with_energy_and_at_the_threshold() -> None:
    rng = np.random.default_rng(3)
    x, pairs, side = _node_pairs(rng, 400)
    assert _compare(NodeTriangleTerm, contact_energy, x, pairs, side) > 100
    # just inside the onset gap: tiny energies, compared relative to their own scale
    tri = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    x = np.array([[0.3, 0.3, 0.05 - 1e-6], *tri])
    _compare(NodeTriangleTerm, contact_energy, x, np.array([[0, 1, 2, 3]]), np.array([1.0]))


@settings(max_examples=10, deadline=None)
@given(st.integers(0, 2**31 - 1), st.sampled_from([1.5, 0.2, 0.14]))
def test_edge_edge_kernel_equals_reference_on_random_and_near_parallel_pairs(seed: int, max_angle: float) -> None:
    """Angles up to 1.5 rad, and up to 0.2 / 0.14 rad: through the parallel fade (sin^2 0.01-0.02,
    5.7-8.1 deg) and below it, where both give exact zeros."""
    x, pairs, side = _edge_pairs(np.random.default_rng(seed), 60, max_angle)
    _compare(EdgeEdgeTerm, edge_contact_energy, x, pairs, side)


def test_edge_edge_kernel_equals_reference_on_exactly_parallel_and_fading_pairs() -> None:
    rng = np.random.default_rng(5)
    x, pairs, side = _edge_pairs(rng, 300, 0.16)
    assert _compare(EdgeEdgeTerm, edge_contact_energy, x, pairs, side) > 10
    x, pairs, side = _edge_pairs(rng, 20, 0.0)  # exactly parallel: zero energy, no NaN
    e, g, h = EdgeEdgeTerm(pairs, side, LAW).evaluate(x, 2)
    assert np.all(e == 0.0) and np.all(g == 0.0) and np.all(h == 0.0)


@pytest.mark.parametrize("kind", ["node", "edge"])
def test_the_kernels_first_exit_skips_only_pairs_without_energy_or_derivatives(kind: str) -> None:
    """``_may_touch`` (the kernels' exit before their work arrays) is False only where the numpy reference has
    zero energy, gradient and Hessian, and skips a good share of random pairs (gap, fades, angle)."""
    rng = np.random.default_rng(11)
    if kind == "node":
        x, pairs, side = _node_pairs(rng, 400)
        e0, g0, h0 = contact_energy(x, pairs, side, LAW, order=2)
        plus, minus, parallel = kernels.NODE_TRIANGLE_PLUS, kernels.NODE_TRIANGLE_MINUS, -1.0
    else:
        x, pairs, side = _edge_pairs(rng, 400, 0.3)
        e0, g0, h0 = edge_contact_energy(x, pairs, side, LAW, order=2)
        plus, minus, parallel = kernels.EDGE_EDGE_PLUS, kernels.EDGE_EDGE_MINUS, LAW.parallel
    gate = np.array(
        [
            kernels._may_touch(x, pairs, b, plus, minus, side[b], LAW.d0_mm, LAW.fade, parallel)
            for b in range(pairs.shape[0])
        ]
    )
    skipped = ~gate
    assert 50 < np.count_nonzero(skipped) < pairs.shape[0] - 50
    assert np.all(e0[skipped] == 0.0) and np.all(g0[skipped] == 0.0) and np.all(h0[skipped] == 0.0)
    assert np.all(gate[e0 > 0.0])


def test_empty_terms_evaluate_to_empty_arrays() -> None:
    x = np.zeros((4, 3))
    for cls in (NodeTriangleTerm, EdgeEdgeTerm):
        e, g, h = cls(np.zeros((0, 4), dtype=np.int64), np.zeros(0), LAW).evaluate(x, 2)
        assert e.shape == (0,) and g.shape == (0, 12) and h.shape == (0, 12, 12)


def test_merge_keeps_the_side_of_continuing_pairs_and_takes_it_for_new_ones() -> None:
    prev = PairSet(np.array([2, 5, 9]), np.arange(12).reshape(3, 4), np.array([1.0, -1.0, 1.0]))
    keys = np.array([9, 1, 5, 2])
    pairs = np.arange(16).reshape(4, 4)
    side = np.array([-1.0, -1.0, 1.0, -1.0])
    retake = np.array([True, True, True, False])  # pair 2 untrustworthy now: treated as new
    merged, old = merge_pairs(prev, keys, pairs, side, retake)
    np.testing.assert_array_equal(merged.keys, [1, 2, 5, 9])
    np.testing.assert_array_equal(merged.side, [-1.0, -1.0, -1.0, 1.0])
    np.testing.assert_array_equal(old, [False, False, True, True])
    np.testing.assert_array_equal(merged.pairs[0], pairs[1])


def test_rebuild_returns_a_new_value_and_leaves_the_previous_set_unchanged() -> None:
    m = build_model(Design.from_type("IOS-4", cells=2), tie="ends")
    geo = ContactGeometry.of(m, ContactLaw.for_model(m))
    empty = ActiveSet()
    first, _ = rebuild(geo, empty, m.x0, m.x0, 0.5)
    assert empty.size == 0 and first.size > 0 and first.edges.size > 0
    again, moved = rebuild(geo, first, m.x0, m.x0, 0.5)
    assert not moved
    np.testing.assert_array_equal(again.nodes.keys, first.nodes.keys)
    np.testing.assert_array_equal(again.nodes.side, first.nodes.side)
    no_edges = ContactGeometry.of(m, ContactLaw.for_model(m), edges=False)
    only_nodes, _ = rebuild(no_edges, empty, m.x0, m.x0, 0.5)
    assert only_nodes.edges.size == 0 and only_nodes.nodes.size == first.nodes.size
    # no pair of a node with a triangle of its own facet
    facet = geo.triangle_facet[first.nodes.keys % geo.triangles.shape[0]]
    node = first.nodes.pairs[:, 0]
    assert not any(n in m.facet_nodes[f] or n == m.facet_centre[f] for n, f in zip(node, facet, strict=True))


def test_contact_pattern_merged_into_the_kept_pattern_equals_a_full_build() -> None:
    """Assembler.with_terms (contact keys deduplicated per node pair) gives the pattern and slot maps of
    Assembler.build on the same terms, with a held dof (locked twist) and a free one."""
    from origami_spring.solver.assembly import Assembler
    from origami_spring.solver.options import SolverOptions
    from origami_spring.solver.supports import supports
    from origami_spring.solver.trace import PathProblem

    for tie, twist in (("vertices", "locked"), ("ends", "free")):
        m = build_model(Design.from_type("IOS-4", cells=2), tie=tie)
        problem = PathProblem(m, SolverOptions(contact=True))
        sup = supports(m, m.x0, twist)
        problem.refresh(m.x0, m.x0, 0.0)
        stage = problem.stage(sup)
        problem.refresh(m.x0, m.x0, 3.0)
        merged, full = stage.assembler.with_terms(problem.terms()), Assembler.build(problem.terms(), sup)
        assert problem.active.size > 0
        np.testing.assert_array_equal(merged.indptr, full.indptr)
        np.testing.assert_array_equal(merged.indices, full.indices)
        for a, b in zip(merged.slots, full.slots, strict=True):
            np.testing.assert_array_equal(a, b)


def _degenerate_boxes(rng: np.random.Generator, lo: np.ndarray, hi: np.ndarray) -> None:
    """In place: some boxes of zero size, some identical to another, some bounds NaN."""
    n = lo.shape[0]
    flat = rng.random(n) < 0.2
    hi[flat] = lo[flat]
    twin, copied = rng.integers(0, n, size=n), rng.random(n) < 0.2
    lo[copied], hi[copied] = lo[twin[copied]], hi[twin[copied]]
    lo[rng.random(lo.shape) < 0.03] = np.nan
    hi[rng.random(hi.shape) < 0.03] = np.nan


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**31 - 1), st.integers(0, 50), st.integers(0, 3), st.booleans(), st.booleans())
def test_disjoint_box_sweep_equals_brute_force(seed: int, n: int, width: int, snap: bool, degenerate: bool) -> None:
    """The compiled sweep = every pair tested in numpy: closed boxes overlap and their id rows (n, width) share
    no value (width 0: nothing excluded); touching faces, duplicates, zero-size boxes, NaN bounds (no overlap)."""
    from origami_spring.solver.contact.sweep import disjoint_box_pairs

    rng = np.random.default_rng(seed)
    lo = rng.uniform(0, 10, size=(n, 3))
    hi = lo + rng.uniform(0, 3, size=(n, 3))
    if snap:  # touching faces, duplicates
        lo, hi = np.round(lo), np.round(hi)
    if degenerate:
        _degenerate_boxes(rng, lo, hi)
    ids = rng.integers(0, n + 2, size=(n, width))
    i, j = np.triu_indices(n, 1)
    overlap = np.all((lo[i] <= hi[j]) & (lo[j] <= hi[i]), axis=1)
    share = np.any(ids[i][:, :, None] == ids[j][:, None, :], axis=(1, 2))
    keep = overlap & ~share
    got = disjoint_box_pairs(lo, hi, ids)
    assert got.shape == (got.shape[0], 2) and np.all(got[:, 0] < got[:, 1])
    found = {(int(a), int(b)) for a, b in got}
    assert found == set(zip(i[keep].tolist(), j[keep].tolist(), strict=True)) and len(found) == got.shape[0]


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 2**31 - 1), st.integers(0, 50), st.booleans(), st.booleans())
def test_node_sweep_equals_brute_force_with_the_exclusions(seed: int, n: int, snap: bool, degenerate: bool) -> None:
    """(node, box) pairs with the point in the closed box and its incidence key not excluded, as tested
    directly; NaN coordinates are in no box."""
    from origami_spring.solver.contact.sweep import node_box_pairs

    rng = np.random.default_rng(seed)
    lo = rng.uniform(0, 10, size=(n, 3))
    hi = lo + rng.uniform(0, 3, size=(n, 3))
    pts = rng.uniform(0, 10, size=(n + 3, 3))
    if snap:  # touching faces, points on faces, duplicates
        lo, hi, pts = np.round(lo), np.round(hi), np.round(pts)
    if degenerate:
        _degenerate_boxes(rng, lo, hi)
        pts[rng.random(pts.shape) < 0.03] = np.nan
    facet = rng.integers(0, 4, size=n)
    incidence = np.unique(rng.integers(0, (n + 3) * 4, size=n))
    inside = [(p, b) for p in range(n + 3) for b in range(n) if np.all((lo[b] <= pts[p]) & (pts[p] <= hi[b]))]
    ref = {(p, b) for p, b in inside if p * 4 + facet[b] not in set(incidence)}
    point, box = node_box_pairs(pts, lo, hi, facet, 4, incidence)
    assert {(int(p), int(b)) for p, b in zip(point, box, strict=True)} == ref and point.size == len(ref)


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**31 - 1), st.integers(0, 30), st.booleans())
def test_compiled_bisect_agrees_with_searchsorted_also_on_nan(seed: int, n: int, right: bool) -> None:
    """The sweeps' bisection = ``np.searchsorted`` on sorted arrays with duplicates and NaN (sorted last)."""
    from origami_spring.solver.contact.sweep import _bisect

    rng = np.random.default_rng(seed)
    a = np.round(rng.uniform(0, 5, size=n))
    a[rng.random(n) < 0.2] = np.nan
    a = np.sort(a)
    side = "right" if right else "left"
    for v in [*np.round(rng.uniform(-1, 6, size=5)), np.nan, -np.inf, np.inf, *a[:3]]:
        assert _bisect(a, float(v), right) == np.searchsorted(a, v, side=side)


@settings(max_examples=15, deadline=None)
@given(st.integers(0, 2**31 - 1))
def test_keyed_rows_sorts_the_pairs_by_key_with_their_rows(seed: int) -> None:
    """keyed_rows gives the keys first * base + second sorted (stable counting sorts by second, then by first)
    and each pair's two rows in that order, as numpy's argsort and indexing do."""
    from origami_spring.solver.contact.sweep import keyed_rows

    rng = np.random.default_rng(seed)
    n_first, base = int(rng.integers(1, 30)), int(rng.integers(1, 40))
    keys = rng.choice(n_first * base, size=int(rng.integers(0, n_first * base)), replace=False)
    first, second = keys // base, keys % base
    first_rows = rng.integers(0, 100, size=(n_first, 1))
    second_rows = rng.integers(0, 100, size=(base, 3))
    got_keys, got_rows = keyed_rows(first, second, base, first_rows, second_rows)
    order = np.argsort(keys)
    np.testing.assert_array_equal(got_keys, keys[order])
    want = np.concatenate([first_rows[first[order]], second_rows[second[order]]], axis=1)
    np.testing.assert_array_equal(got_rows, want.reshape(-1, 4))


@settings(max_examples=15, deadline=None)
@given(st.integers(0, 2**31 - 1), st.floats(0.0, 1.0))
def test_verlet_lists_hold_every_candidate_while_no_node_moved_past_the_bound(seed: int, fraction: float) -> None:
    """Lists found at x_r with skin s hold every broad-phase candidate at x with margin m when each node
    moved at most (s - m) / c along each axis after a translation common to all nodes is taken out (rebuild's
    proof); a rebuild on them gives the set a fresh broad phase gives."""
    rng = np.random.default_rng(seed)
    m = build_model(Design.from_type("IOS-4", cells=2), tie="ends")
    geo = ContactGeometry.of(m, ContactLaw.for_model(m))
    x_r = m.x0 + rng.normal(scale=0.05, size=m.x0.shape)
    skin, margin = 1.2, 0.3
    lists = geo.candidate_lists(x_r, skin)
    h = fraction * (skin - margin) / geo.verlet_factor
    x = x_r + rng.uniform(-h, h, size=x_r.shape) + rng.normal(scale=3.0, size=3)  # and a common translation
    assert lists.covers(x, margin, geo.verlet_factor)
    node_keys, _ = geo.node_candidates(x, margin)
    edge_keys, _ = geo.edge_candidates(x, margin)
    assert set(node_keys.tolist()) <= set(lists.node_keys.tolist())
    assert set(edge_keys.tolist()) <= set(lists.edge_keys.tolist())
    kept = ActiveSet(candidates=lists)
    reused, _ = rebuild(geo, kept, x, x_r, margin)
    fresh, _ = rebuild(geo, ActiveSet(), x, x_r, margin)
    assert reused.candidates is lists and fresh.candidates is not lists
    assert reused.same_pairs(fresh) and reused.size > 0
    far = x_r + 10.0  # a translation alone moves no node relative to another
    assert lists.covers(far, margin, geo.verlet_factor)
    far[0] += 2.02 * (skin - margin) / geo.verlet_factor  # node 0 against the rest: half of it counts
    assert not lists.covers(far, margin, geo.verlet_factor)


def test_increment_margin_follows_the_relative_move_of_candidate_pairs() -> None:
    """A rigid translation or turn about the axis moves no pair's sides relative to each other: the margin is
    d0; a move of one node of a pair near contact relative to the rest gives twice that move (scaled to the
    step), capped by 2 |dw|."""
    from origami_spring.solver.options import SolverOptions
    from origami_spring.solver.trace import PathProblem

    m = build_model(Design.from_type("IOS-4", cells=2), tie="ends")
    problem = PathProblem(m, SolverOptions(contact=True))
    x = m.x0
    assert problem.increment_margin_mm(x, None, 0.0, 1.0) == 2.0  # no last increment: 2 |dw|
    problem.refresh(x, x, 0.5)
    d0 = problem.contact_margin_mm
    assert problem.increment_margin_mm(x, x - np.array([0.0, 0.0, 0.7]), 0.7, 1.0) == d0
    turn = 0.02  # without the turn taken out, pairs spanning a facet (~10 mm) move 0.2 mm relative
    c, s = np.cos(turn), np.sin(turn)
    turned_back = x @ np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])  # x turned by -turn about z
    assert problem.increment_margin_mm(x, turned_back, 1.0, 1.0) == d0
    geo, lists = problem.contact, problem.active.candidates
    assert geo is not None and lists is not None
    near = lists.node_pairs[geo.node_in_boxes(x, d0, lists.node_keys)]
    assert near.shape[0] > 0
    node = int(near[0, 0])
    x_prev = x.copy()
    x_prev[node, 2] -= 0.1  # an axial move: no turn takes it out
    assert problem.increment_margin_mm(x, x_prev, 0.5, 1.0) == pytest.approx(2.0 * 0.1 * 2.0)
    assert problem.increment_margin_mm(x, x_prev, 0.5, 0.1) == pytest.approx(max(2.0 * 0.1 * 0.2, d0))
    x_prev[node, 2] -= 10.0
    assert problem.increment_margin_mm(x, x_prev, 0.5, 1.0) == 2.0


@pytest.mark.parametrize("barrier", [False, True])
def test_live_rows_are_the_dense_rows_with_derivatives_and_the_others_are_zero(barrier: bool) -> None:
    """evaluate_live (what the assembler scatters) gives the same energies as evaluate and, for the pairs
    it lists, the same derivative rows; every pair it leaves out has zero gradient and Hessian (and zero
    or, through a barrier, infinite energy)."""
    from dataclasses import replace

    law = replace(LAW, barrier=barrier)
    rng = np.random.default_rng(11)
    for cls, (x, pairs, side) in (
        (NodeTriangleTerm, _node_pairs(rng, 200)),
        (EdgeEdgeTerm, _edge_pairs(rng, 200, 0.3)),
    ):
        term = cls(pairs, side, law)
        for order in (1, 2):
            e, g, h = term.evaluate(x, order)
            e_live, rows, g_live, h_live = term.evaluate_live(x, order)
            np.testing.assert_array_equal(e_live, e)
            assert 0 < rows.size < pairs.shape[0] and np.all(np.diff(rows) > 0)
            np.testing.assert_array_equal(g_live, g[rows])
            dead = np.setdiff1d(np.arange(pairs.shape[0]), rows)
            assert np.all(g[dead] == 0.0) and np.all(e[dead][np.isfinite(e[dead])] == 0.0)
            if order == 2:
                np.testing.assert_array_equal(h_live, h[rows])
                assert np.all(h[dead] == 0.0)


@settings(max_examples=60)
@given(
    n=st.integers(1, 30),
    base_extra=st.sets(st.integers(0, 899), max_size=200),
    new=st.sets(st.integers(-1, 899), max_size=120),
)
def test_pattern_merge_kernels_equal_their_numpy_formulation(n: int, base_extra: set[int], new: set[int]) -> None:
    """The compiled merge of a pattern's keys with a new term's (``merge_keys``), the slot remap, the CSR fill
    (``fill_pattern``) and the pattern's diagonal slots equal searchsorted/insert/where on the same keys (keys
    row * n + col, -1 held)."""
    from origami_spring.solver.kernels import fill_pattern, merge_keys, remap_slots
    from origami_spring.solver.linear import Pattern

    diag = np.arange(n, dtype=np.int64) * (n + 1)
    base = np.unique(np.concatenate([diag, np.array(sorted(base_extra), dtype=np.int64) % (n * n)]))
    extra = np.unique(np.array(sorted(new), dtype=np.int64) % (n * n + 1) - 1)  # -1 (held) possible
    keys, at_extra, at_base, added = merge_keys(base, extra)
    expected = np.union1d(base, extra[extra >= 0])
    np.testing.assert_array_equal(keys, expected)
    assert added == np.setdiff1d(extra[extra >= 0], base).size
    np.testing.assert_array_equal(at_base, np.searchsorted(expected, base))
    np.testing.assert_array_equal(at_extra, np.where(extra >= 0, np.searchsorted(expected, extra), -1))
    slots = np.array([[-1, 0], [base.size - 1, -1]], dtype=np.int64)
    np.testing.assert_array_equal(remap_slots(slots, at_base), np.where(slots >= 0, at_base[slots], -1))
    indptr, indices = np.empty(n + 1, np.int32), np.empty(keys.size, np.int32)
    fill_pattern(keys, n, indptr, indices)
    np.testing.assert_array_equal(indptr, np.searchsorted(keys // n, np.arange(n + 1)))
    np.testing.assert_array_equal(indices, keys % n)
    np.testing.assert_array_equal(Pattern(indptr, indices, n).diagonal, np.searchsorted(keys, diag))
