"""The compiled narrow phase of the active set (:mod:`origami_spring.solver.contact.narrow`) and the increment
margin (:func:`origami_spring.solver.contact.sweep.least_margin`) against their numpy formulations (the previous
implementations, kept here as the references): the same sides, trust, near decisions and merges, pair for pair,
and the same margins, on candidates of a relaxed spring and of randomly moved states."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from origami_spring import Design
from origami_spring.solver import SolverOptions, relax
from origami_spring.solver.contact import ContactGeometry, ContactLaw
from origami_spring.solver.contact.active import PairSet, edge_sides, merge_pairs, node_sides
from origami_spring.solver.contact.laws import invariant_values
from origami_spring.solver.contact.sweep import keyed_separation, least_margin
from origami_spring.solver.model import build_model


def _node_near_reference(law: ContactLaw, x: np.ndarray, pairs: np.ndarray, side: np.ndarray, margin: float):
    p, a, b, c = (x[pairs[:, i]] for i in range(4))
    n = np.cross(b - a, c - a)
    nn = np.einsum("pi,pi->p", n, n)
    gap = side * np.einsum("pi,pi->p", p - a, n) / np.sqrt(nn)
    r = p - a
    lam_b = np.einsum("pi,pi->p", n, np.cross(r, c - a)) / nn
    lam_c = np.einsum("pi,pi->p", n, np.cross(b - a, r)) / nn
    lam = np.stack([1.0 - lam_b - lam_c, lam_b, lam_c], axis=1)
    opposite = np.stack([c - b, a - c, b - a], axis=1)
    height = np.sqrt(nn)[:, None] / np.linalg.norm(opposite, axis=2)
    reach = np.all(lam >= -(law.fade + margin / height), axis=1)
    return (gap <= law.d0_mm + margin) & reach


def _segment_values(y: np.ndarray, side: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(g, s, t, sin^2) (each (P,)) of edge pairs from the invariants y (P, 6); |n| > 0 assumed."""
    d, a, b, c, e, f = y.T
    nn = a * b - c * c
    return side * d / np.sqrt(nn), (e * b - c * f) / nn, (a * f - e * c) / nn, nn / (a * b)


def _edge_near_reference(law: ContactLaw, x: np.ndarray, pairs: np.ndarray, side: np.ndarray, margin: float):
    p0, p1, q0, q1 = (x[pairs[:, i]] for i in range(4))
    y = invariant_values(p0 - q0, p0 - p1, q1 - q0)
    a, b, c = y[:, 1], y[:, 2], y[:, 3]
    sin2 = (a * b - c * c) / (a * b)
    par = sin2 <= 2.0 * law.parallel
    safe = np.where(par[:, None], np.array([1.0, 1.0, 1.0, 0.0, 0.0, 0.0]), y)
    g, s, t, _ = _segment_values(safe, side)
    reach = (np.abs(s - 0.5) <= 0.5 + law.fade + margin / np.sqrt(a)) & (
        np.abs(t - 0.5) <= 0.5 + law.fade + margin / np.sqrt(b)
    )
    turning = sin2 > 0.5 * law.parallel
    return turning & (par | ((g <= law.d0_mm + margin) & reach))


def _node_sides_reference(x: np.ndarray, pairs: np.ndarray):
    p, a, b, c = (x[pairs[:, i]] for i in range(4))
    return np.where(np.einsum("pi,pi->p", p - a, np.cross(b - a, c - a)) < 0.0, -1.0, 1.0)


def _merge_reference(previous: PairSet, keys: np.ndarray, side: np.ndarray, retake: np.ndarray, same_side: bool):
    """The merge of sorted candidate keys into ``previous`` by ``np.searchsorted``: (continuing, side)."""
    if not previous.size:
        return np.zeros(keys.size, dtype=bool), side
    pos = np.minimum(np.searchsorted(previous.keys, keys), previous.size - 1)
    old = (previous.keys[pos] == keys) & retake
    if same_side:
        old &= previous.side[pos] == side
    return old, np.where(old, previous.side[pos], side)


def _least_margin_reference(x, move, turn, pairs, first, entry, floor, full) -> float:
    """The increment margin by a scan of the pairs in the order of their box separation ``entry``."""
    margin = min(floor, full)
    for q in np.argsort(entry, kind="stable"):
        if entry[q] > margin or margin >= full:
            break
        moves = []
        for t in (None, *turn[pairs[q]]):
            c, s = (1.0, 0.0) if t is None else (np.cos(t), np.sin(t))
            rel = 0.0
            for i in range(first[q]):
                for j in range(first[q], 4):
                    a, b = pairs[q, i], pairs[q, j]
                    dx, dy = x[a, 0] - x[b, 0], x[a, 1] - x[b, 1]
                    rel = max(rel, abs(move[a, 0] - move[b, 0] - ((c - 1.0) * dx - s * dy)))
                    rel = max(rel, abs(move[a, 1] - move[b, 1] - (s * dx + (c - 1.0) * dy)))
                    rel = max(rel, abs(move[a, 2] - move[b, 2]))
            moves.append(rel)
        margin = max(margin, min(full, 2.0 * min(moves)))
    return margin


def _edge_sides_reference(x: np.ndarray, pairs: np.ndarray, parallel: float):
    p0, p1, q0, q1 = (x[pairs[:, i]] for i in range(4))
    u, v = p0 - p1, q1 - q0
    n = np.cross(u, v)
    side = np.where(np.einsum("pi,pi->p", p0 - q0, n) < 0.0, -1.0, 1.0)
    sin2 = np.einsum("pi,pi->p", n, n) / (np.einsum("pi,pi->p", u, u) * np.einsum("pi,pi->p", v, v))
    return side, sin2 > parallel


_MODEL = build_model(Design.from_type("IOS-4", cells=2))
_X, _ = relax(_MODEL, SolverOptions())
_GEOMETRY = ContactGeometry.of(_MODEL, ContactLaw.for_model(_MODEL))


@settings(max_examples=20, deadline=None)
@given(st.integers(0, 2**31 - 1), st.sampled_from([0.0, 0.05, 0.5, 3.0]))
def test_compiled_narrow_phase_equals_the_numpy_formulation(seed: int, margin: float) -> None:
    rng = np.random.default_rng(seed)
    x = _X + rng.normal(scale=0.3, size=_X.shape)
    geo, law = _GEOMETRY, _GEOMETRY.law
    _, npairs = geo.node_candidates(x, 5.0)
    _, epairs = geo.edge_candidates(x, 5.0)
    assert npairs.shape[0] > 0 and epairs.shape[0] > 0
    nside = rng.choice([-1.0, 1.0], size=npairs.shape[0])
    eside, trusted = edge_sides(x, epairs, law.parallel)
    ref_side, ref_trusted = _edge_sides_reference(x, epairs, law.parallel)
    np.testing.assert_array_equal(eside, ref_side)
    np.testing.assert_array_equal(trusted, ref_trusted)
    np.testing.assert_array_equal(node_sides(x, npairs)[0], _node_sides_reference(x, npairs))
    eside = rng.choice([-1.0, 1.0], size=epairs.shape[0])
    near = geo.node_near(x, npairs, nside, margin)
    np.testing.assert_array_equal(near, _node_near_reference(law, x, npairs, nside, margin))
    near = geo.edge_near(x, epairs, eside, margin)
    np.testing.assert_array_equal(near, _edge_near_reference(law, x, epairs, eside, margin))
    assert 0 < int(near.sum()) < near.size or margin == 0.0  # the filter decides both ways


@settings(max_examples=20, deadline=None)
@given(st.integers(0, 2**31 - 1), st.booleans())
def test_merge_equals_the_searchsorted_formulation(seed: int, same_side: bool) -> None:
    rng = np.random.default_rng(seed)
    prev_keys = np.unique(rng.integers(0, 400, size=100))
    no_rows = np.zeros((prev_keys.size, 4), dtype=np.int64)
    previous = PairSet(prev_keys, no_rows, rng.choice([-1.0, 1.0], prev_keys.size))
    # half of the candidates continue a previous pair (with one certainly retaken on its side), half are new
    keys = np.unique(np.concatenate([rng.choice(prev_keys, 50), rng.integers(0, 400, size=50)]))
    side = rng.choice([-1.0, 1.0], size=keys.size)
    retake = rng.random(keys.size) < 0.7
    shared = np.flatnonzero(np.isin(keys, prev_keys))[0]
    retake[shared], side[shared] = True, previous.side[np.searchsorted(prev_keys, keys[shared])]
    for prev in (previous, PairSet.empty()):
        rows = np.zeros((keys.size, 4), dtype=np.int64)
        merged, old = merge_pairs(prev, keys, rows, side, retake, same_side=same_side)
        ref_old, ref_side = _merge_reference(prev, keys, side, retake, same_side)
        np.testing.assert_array_equal(old, ref_old)
        np.testing.assert_array_equal(merged.side, ref_side)
        assert int(old.sum()) < keys.size and (old[shared] or not prev.size)


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 2**31 - 1), st.sampled_from([0.01, 0.1, 0.4]), st.sampled_from([0.5, 2.0, 20.0]))
def test_least_margin_equals_the_sorted_scan(seed: int, scale: float, full: float) -> None:
    """The margin found by passes equals the scan in separation order, on the candidates of a relaxed spring
    moved at random (the move scaled so that the margin ends anywhere from the floor to ``full``)."""
    rng = np.random.default_rng(seed)
    geo = _GEOMETRY
    x = _X + rng.normal(scale=0.05, size=_X.shape)
    move = rng.normal(scale=scale, size=_X.shape)
    nkeys, npairs = geo.node_candidates(x, 3.0)
    ekeys, epairs = geo.edge_candidates(x, 3.0)
    lo, hi = geo._boxes(x, geo.triangles, 2.0, 0.0)
    node_entry = keyed_separation(x, x, lo, hi, nkeys, geo.triangles.shape[0])
    lo, hi = geo._boxes(x, geo.segments, 1.0, 0.0)
    edge_entry = 0.5 * keyed_separation(lo, hi, lo, hi, ekeys, geo.segments.shape[0])
    turn = rng.normal(scale=0.05, size=x.shape[0])
    floor = geo.law.d0_mm
    got = least_margin(x, move, turn, npairs, node_entry, epairs, edge_entry, floor, full)
    first = np.concatenate([np.ones(nkeys.size, dtype=np.int64), np.full(ekeys.size, 2, dtype=np.int64)])
    want = _least_margin_reference(
        x, move, turn, np.concatenate([npairs, epairs]), first, np.concatenate([node_entry, edge_entry]), floor, full
    )
    assert got == want
