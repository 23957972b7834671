"""The log-barrier contact law: compiled kernels equal their numpy references (1e-12 relative), gradients
and Hessians match finite differences, the energy is infinite at zero gap, and the step cap keeps gaps open."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from contact_reference import contact_energy, edge_contact_energy
from fd_pairs import check_pair_derivatives
from origami_spring.solver.contact import ContactLaw, EdgeEdgeTerm, NodeTriangleTerm
from origami_spring.solver.contact.laws import barrier_step_cap
from test_solver_contact_kernels import _assert_equal_rel, _edge_pairs, _node_pairs

LAW = ContactLaw(d0_mm=0.05, stiffness_N_per_mm=170.0, barrier=True)


def _positive_gaps(x: np.ndarray, pairs: np.ndarray, side: np.ndarray, law: ContactLaw, node: bool) -> np.ndarray:
    """Pairs (of ``x``) whose gap on their side is in (0.008, inf) mm: where the barrier is finite and smooth."""
    p = x[pairs]
    if node:
        r, e1, e2 = p[:, 0] - p[:, 1], p[:, 2] - p[:, 1], p[:, 3] - p[:, 1]
    else:
        r, e1, e2 = p[:, 0] - p[:, 2], p[:, 0] - p[:, 1], p[:, 3] - p[:, 2]
    n = np.cross(e1, e2)
    g = side * np.einsum("pi,pi->p", r, n) / np.maximum(np.linalg.norm(n, axis=1), 1e-300)
    return np.asarray(g > 0.008)


@pytest.mark.parametrize("kind", ["node", "edge"])
def test_barrier_kernels_equal_their_numpy_references(kind: str) -> None:
    rng = np.random.default_rng(21)
    if kind == "node":
        x, pairs, side = _node_pairs(rng, 400)
        term, ref = NodeTriangleTerm(pairs, side, LAW), contact_energy
    else:
        x, pairs, side = _edge_pairs(rng, 400, 1.5)
        term, ref = EdgeEdgeTerm(pairs, side, LAW), edge_contact_energy
    for order in (0, 1, 2):
        e, g, h = term.evaluate(x, order)
        e0, g0, h0 = ref(x, pairs, side, LAW, order=order)
        inf = np.isinf(e0)
        assert np.array_equal(inf, np.isinf(e)) and inf.any()  # through the plane inside the footprint
        assert np.all(np.isfinite(e0[~inf]))
        _assert_equal_rel(e[~inf], e0[~inf], 1e-12)
        if order >= 1:
            assert g0 is not None
            _assert_equal_rel(g, g0, 1e-11)
        if order == 2:
            assert h0 is not None
            _assert_equal_rel(h, h0, 1e-11)
    live = (e0 > 0) & ~inf
    assert np.count_nonzero(live) > 50
    # the barrier: zero above d0, positive and growing without bound as the gap closes
    pen = replace(LAW, barrier=False)
    e_pen = ref(x, pairs, side, pen, order=0)[0]
    assert np.all(e_pen[~inf][e0[~inf] > 0] > 0)  # the barrier footprint lies inside the penalty one


@pytest.mark.parametrize("kind", ["node", "edge"])
def test_barrier_gradient_and_hessian_match_finite_differences(kind: str) -> None:
    rng = np.random.default_rng(4)
    if kind == "node":
        x, pairs, side = _node_pairs(rng, 200)
        term_cls = NodeTriangleTerm
    else:
        x, pairs, side = _edge_pairs(rng, 200, 1.5)
        term_cls = EdgeEdgeTerm
    ok = _positive_gaps(x, pairs, side, LAW, kind == "node")
    pairs, side = pairs[ok], side[ok]
    term = term_cls(pairs, side, LAW)
    assert np.count_nonzero(term.evaluate(x, 0)[0] > 0) > 20
    check_pair_derivatives(lambda y: term.evaluate(y, 2), x, pairs, LAW.stiffness_N_per_mm, LAW.d0_mm)


def test_barrier_grows_without_bound_and_is_infinite_through_the_plane() -> None:
    tri = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    gaps = np.array([0.06, 0.05, 0.03, 1e-2, 1e-4, 1e-8, 0.0, -1e-3])
    x = np.concatenate([np.stack([np.full(gaps.size, 0.3), np.full(gaps.size, 0.3), gaps], axis=1), tri])
    m = gaps.size
    pairs = np.stack([np.arange(m), np.full(m, m), np.full(m, m + 1), np.full(m, m + 2)], axis=1)
    e, g, _ = NodeTriangleTerm(pairs, np.ones(m), LAW).evaluate(x, 1)
    assert e[0] == 0.0 and e[1] == 0.0
    assert np.all(np.diff(e[1:6]) > 0.0)  # monotone as the gap closes
    d0, g0 = LAW.d0_mm, gaps[2:6]
    np.testing.assert_allclose(e[2:6], -LAW.stiffness_N_per_mm * (g0 - d0) ** 2 * np.log(g0 / d0), rtol=1e-12)
    assert np.all(np.isinf(e[6:]))
    assert np.all(g[2:6, 2] < 0.0)  # pushes the node off (+z)


def test_step_cap_keeps_every_gap_open_along_a_closing_step() -> None:
    rng = np.random.default_rng(9)
    x, pairs, side = _node_pairs(rng, 200)
    ok = _positive_gaps(x, pairs, side, LAW, True)
    pairs, side = pairs[ok], side[ok]
    dx = rng.normal(size=x.shape) * 0.2
    a = barrier_step_cap(x, dx, pairs, side, LAW)
    assert 0.0 < a < 1.0
    e = NodeTriangleTerm(pairs, side, LAW).evaluate(x + a * dx, 0)[0]
    assert np.all(np.isfinite(e))
    e_full = NodeTriangleTerm(pairs, side, LAW).evaluate(x + dx, 0)[0]
    assert np.any(np.isinf(e_full))  # the uncapped step passes pairs through
