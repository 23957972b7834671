"""The compiled narrow phase of the active set (:mod:`origami_spring.solver.contact.narrow`) against its
numpy formulation (the previous implementation, kept here as the reference): the same sides, trust and
near decisions, pair for pair, on candidates of a relaxed spring and of randomly moved states."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from origami_spring import Design
from origami_spring.solver import SolverOptions, relax
from origami_spring.solver.contact import ContactGeometry, ContactLaw
from origami_spring.solver.contact.active import edge_sides
from origami_spring.solver.contact.laws import invariant_values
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
    eside = rng.choice([-1.0, 1.0], size=epairs.shape[0])
    near = geo.node_near(x, npairs, nside, margin)
    np.testing.assert_array_equal(near, _node_near_reference(law, x, npairs, nside, margin))
    near = geo.edge_near(x, epairs, eside, margin)
    np.testing.assert_array_equal(near, _edge_near_reference(law, x, epairs, eside, margin))
    assert 0 < int(near.sum()) < near.size or margin == 0.0  # the filter decides both ways
