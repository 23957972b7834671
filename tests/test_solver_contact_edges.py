"""Edge-edge penalty contact (issue 5 follow-up): derivatives against finite differences (inside,
in the parameter fade, near parallel, at the threshold), the force law, the broad phase and the
solver option."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from contact_reference import edge_contact_energy
from fd_pairs import check_pair_derivatives
from origami_spring import Design
from origami_spring.solver import SolverOptions, relax
from origami_spring.solver.contact import ContactGeometry, ContactLaw
from origami_spring.solver.model import build_model
from origami_spring.solver.trace import PathProblem

LAW = ContactLaw(d0_mm=0.05, stiffness_N_per_mm=170.0)


def _edge_pairs(rng: np.random.Generator, m: int, dist: np.ndarray, through: bool, angle: np.ndarray, lo: float):
    """m edge pairs whose lines are ``dist`` apart, closest points at parameters in [lo, 1 - lo] of
    each edge, at ``angle`` (rad) to each other; side such that g = +dist (or -dist if ``through``)."""
    u = rng.normal(size=(m, 3))
    u /= np.linalg.norm(u, axis=1)[:, None]
    w = np.cross(u, rng.normal(size=(m, 3)))
    w /= np.linalg.norm(w, axis=1)[:, None]
    n = np.cross(u, w)
    v = np.cos(angle)[:, None] * u + np.sin(angle)[:, None] * w
    lu, lv = rng.uniform(0.5, 2.0, size=m), rng.uniform(0.5, 2.0, size=m)
    s, t = rng.uniform(lo, 1 - lo, size=m), rng.uniform(lo, 1 - lo, size=m)
    c = rng.normal(size=(m, 3))
    p0 = c - (s * lu)[:, None] * u
    q0 = c + dist[:, None] * n - (t * lv)[:, None] * v
    x = np.empty((4 * m, 3))
    x[0::4], x[1::4], x[2::4], x[3::4] = p0, p0 + lu[:, None] * u, q0, q0 + lv[:, None] * v
    pairs = np.arange(4 * m).reshape(m, 4)
    r, e1, e2 = x[0::4] - x[2::4], x[0::4] - x[1::4], x[3::4] - x[2::4]
    side = np.where(np.einsum("pi,pi->p", r, np.cross(e1, e2)) < 0, -1.0, 1.0)
    return x, pairs, -side if through else side


def _fd_check(x: np.ndarray, pairs: np.ndarray, side: np.ndarray, law: ContactLaw = LAW) -> None:
    e, g, h = edge_contact_energy(x, pairs, side, law)
    assert g is not None and h is not None
    e0, _, _ = edge_contact_energy(x, pairs, side, law, order=0)
    np.testing.assert_allclose(e0, e, rtol=1e-12, atol=1e-15)
    check_pair_derivatives(
        lambda y: edge_contact_energy(y, pairs, side, law),
        x,
        pairs,
        law.stiffness_N_per_mm,
        law.d0_mm,
        differenced=lambda y: edge_contact_energy(y, pairs, side, law, order=1),
    )


@settings(max_examples=15, deadline=None)
@given(st.integers(0, 2**31 - 1), st.booleans())
def test_edge_gradient_and_hessian_match_finite_differences(seed: int, through: bool) -> None:
    """Crossing at a clear angle, closest points inside and in the end fade (parameters to -0.06)."""
    rng = np.random.default_rng(seed)
    x, pairs, side = _edge_pairs(rng, 30, rng.uniform(0.0, 0.045, 30), through, rng.uniform(0.3, 1.5, 30), -0.06)
    _fd_check(x, pairs, side)


def test_edge_derivatives_near_parallel_match_finite_differences() -> None:
    """In the parallel fade (sin^2 between eps and 2 eps) the smoothed law is still FD-exact; below it
    energy, force and stiffness vanish identically (also at exactly parallel edges)."""
    rng = np.random.default_rng(3)
    eps = LAW.parallel
    angle = np.arcsin(np.sqrt(rng.uniform(1.05 * eps, 1.95 * eps, 30)))
    x, pairs, side = _edge_pairs(rng, 30, rng.uniform(0.0, 0.04, 30), False, angle, 0.1)
    e, _, _ = edge_contact_energy(x, pairs, side, LAW)
    assert np.all(e > 0)
    _fd_check(x, pairs, side)
    for a in (np.arcsin(np.sqrt(0.9 * eps)), 0.0):
        x, pairs, side = _edge_pairs(rng, 10, np.full(10, 0.01), False, np.full(10, a), 0.1)
        e, g, h = edge_contact_energy(x, pairs, side, LAW)
        assert g is not None and h is not None
        assert np.all(e == 0) and np.all(g == 0) and np.all(h == 0)
        assert np.all(np.isfinite(g)) and np.all(np.isfinite(h))


def test_edge_derivatives_at_the_threshold() -> None:
    """phi is C2 at g = d0: FD agrees just inside, and energy, force, stiffness vanish just outside."""
    rng = np.random.default_rng(11)
    for dist in (0.05 - 2e-4, 0.05 - 1e-5):
        x, pairs, side = _edge_pairs(rng, 20, np.full(20, dist), False, rng.uniform(0.3, 1.5, 20), 0.1)
        _fd_check(x, pairs, side)
    x, pairs, side = _edge_pairs(rng, 20, np.full(20, 0.05 + 1e-6), False, rng.uniform(0.3, 1.5, 20), 0.1)
    e, g, h = edge_contact_energy(x, pairs, side, LAW)
    assert g is not None and h is not None
    assert np.all(e == 0) and np.all(g == 0) and np.all(h == 0)


def test_edge_force_at_zero_gap_is_kappa_d0_along_the_common_normal() -> None:
    """Two crossing perpendicular edges at zero gap: U = kappa d0^2 / 3, each edge pushed with
    kappa d0 along the common normal (z), split by the closest-point parameter, no net force."""
    law = ContactLaw(d0_mm=0.05, stiffness_N_per_mm=200.0)
    x = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.3, -0.5, 0.0], [0.3, 0.5, 0.0]])
    pairs = np.array([[0, 1, 2, 3]])
    for side in (1.0, -1.0):
        e, g, _ = edge_contact_energy(x, pairs, np.array([side]), law)
        assert g is not None
        assert e[0] == pytest.approx(200.0 * 0.05**2 / 3)
        f = -g[0].reshape(4, 3)
        push = side * -200.0 * 0.05  # e1 x e2 = (p0 - p1) x (q1 - q0) = -z: side +1 pushes P down
        np.testing.assert_allclose(f[:2].sum(axis=0), [0.0, 0.0, push], atol=1e-12)
        np.testing.assert_allclose(f[:, 2], [push * 0.7, push * 0.3, -push * 0.5, -push * 0.5], atol=1e-12)
        np.testing.assert_allclose(f.sum(axis=0), 0.0, atol=1e-12)


def test_edge_broad_phase_equals_brute_force_and_excludes_shared_nodes() -> None:
    """ContactGeometry.edge_candidates = all pairs of fan-triangle edges with overlapping grown boxes
    and no common node (brute force), on the IOS-4 n = 2 start."""
    m = build_model(Design.from_type("IOS-4", cells=2))
    geo = ContactGeometry.of(m, ContactLaw.for_model(m))
    x = m.x0
    margin = 0.3
    keys, pairs = geo.edge_candidates(x, margin)
    n_seg = geo.segments.shape[0]
    cand = {(int(k // n_seg), int(k % n_seg)) for k in keys}
    v = x[geo.segments]
    span = np.linalg.norm(v[:, 1] - v[:, 0], axis=1)
    grow = (geo.law.d0_mm + margin + geo.law.fade * span)[:, None]
    lo, hi = v.min(axis=1) - grow, v.max(axis=1) + grow
    brute = set()
    for i in range(len(lo)):
        for j in range(i + 1, len(lo)):
            if np.all(lo[i] <= hi[j]) and np.all(lo[j] <= hi[i]) and not set(geo.segments[i]) & set(geo.segments[j]):
                brute.add((i, j))
    assert cand == brute and len(cand) > 0
    np.testing.assert_array_equal(pairs[:, :2], geo.segments[keys // n_seg])
    # every fan-triangle edge is a segment, once
    edges = {tuple(sorted((int(t[a]), int(t[b])))) for t in geo.triangles for a, b in ((0, 1), (1, 2), (2, 0))}
    assert len(geo.segments) == len(edges)


def test_contact_edges_option_switches_the_edge_term() -> None:
    """SolverOptions(contact_edges=False) leaves the edge-edge set empty; True (default) fills it, and
    the contact energy of the terms is node-triangle plus edge-edge."""
    m = build_model(Design.from_type("IOS-4", cells=2))
    x_free, _ = relax(m)
    assert SolverOptions().contact_edges is True
    on = PathProblem(m, SolverOptions(contact=True))
    off = PathProblem(m, SolverOptions(contact=True, contact_edges=False))
    on.refresh(x_free, x_free, 5.0)
    off.refresh(x_free, x_free, 5.0)
    assert on.active.edges.size > 0 and off.active.edges.size == 0
    assert on.active.nodes.size == off.active.nodes.size
    nt, ee = on.active.terms(on.contact.law)  # type: ignore[union-attr]
    parts = [float(t.evaluate(x_free, 0)[0].sum()) for t in (nt, ee)]
    total = sum(float(t.evaluate(x_free, 0)[0].sum()) for t in on.terms() if t.group == "contact")
    assert total == pytest.approx(sum(parts)) and min(parts) >= 0.0


def test_ends_start_has_no_coincident_nodes_and_edge_pairs_share_no_node() -> None:
    """The ends tie's copies of a crossing vertex start a sheet thickness apart (no edge pair meets at
    zero distance with a round-off side); candidate edge pairs never share a node."""
    m = build_model(Design.from_type("IOS-4", cells=2), tie="ends")
    assert np.unique(m.x0, axis=0).shape[0] == m.n_nodes
    geo = ContactGeometry.of(m, ContactLaw.for_model(m))
    _, pairs = geo.edge_candidates(m.x0, 0.5)
    assert pairs.shape[0] > 0 and not np.any(pairs[:, :2, None] == pairs[:, None, 2:])
