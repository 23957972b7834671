"""The contact tangent pattern of the pairs near contact only: the pairs out of it keep their energy and
gradient, take no pattern entries, and a path on the reduced pattern is the path on the pattern of the
whole active set (same iterations, same curves)."""

from __future__ import annotations

import numpy as np
import pytest

from origami_spring import Design
from origami_spring.solver import SolverOptions, relax, simulate
from origami_spring.solver.assembly import Assembler
from origami_spring.solver.contact import ActiveSet, EdgeEdgeTerm, NodeTriangleTerm
from origami_spring.solver.model import build_model
from origami_spring.solver.supports import supports
from origami_spring.solver.trace import PathProblem


def _problem_at_free_state(margin_mm: float) -> tuple[PathProblem, np.ndarray]:
    m = build_model(Design.from_type("IOS-4", cells=2))
    x_free, _ = relax(m)
    problem = PathProblem(m, SolverOptions(contact=True))
    problem.whole_tangent = False  # as on a path after its start
    problem.refresh(x_free, x_free, margin_mm)
    return problem, x_free


def test_terms_out_of_the_tangent_keep_energy_and_gradient_and_take_no_pattern() -> None:
    """Split at the free state, evaluated at a state with a pair out of the tangent moved into contact: the four
    terms' energies and residual are those of the two terms of the whole set; the ones out of the tangent
    give no Hessian rows, take no pattern entries, and their watch records their pairs with energy."""
    problem, x = _problem_at_free_state(2.0)
    assert problem.contact is not None
    law = problem.contact.law
    whole = problem.active.terms(law)
    split, far = problem.active.split_terms(law, problem.active.split(law, x, law.d0_mm))
    assert 0 < split[0].pairs.shape[0] + split[1].pairs.shape[0] < problem.active.size
    y = _pushed(problem, x)
    energy = sum(float(t.evaluate(y, 0)[0].sum()) for t in split)
    assert energy == pytest.approx(sum(float(t.evaluate(y, 0)[0].sum()) for t in whole), rel=1e-13)
    live = 0
    for out, index in zip(split[2:], far, strict=True):
        assert not out.in_tangent and out.watch is not None and index.size == out.pairs.shape[0]
        e, rows, g, h = out.evaluate_live(y, 2)
        assert h.shape == (0, 12, 12) and rows.shape[0] == g.shape[0]
        np.testing.assert_array_equal(out.watch.rows, np.flatnonzero(e != 0.0))
        live += out.watch.rows.size
    assert live > 0
    sup = supports(problem.model, x, "free", axial_free=True)
    structural = problem.structural
    plain = Assembler.build(structural, sup)
    with_outside = Assembler.build((*structural, split[2], split[3]), sup)
    np.testing.assert_array_equal(plain.indptr, with_outside.indptr)
    np.testing.assert_array_equal(plain.indices, with_outside.indices)
    full = Assembler.build((*structural, *whole), sup)
    reduced = full.with_terms((*structural, *split))
    assert reduced.indices.size < full.indices.size
    np.testing.assert_allclose(reduced.system(y).residual, full.system(y).residual, rtol=0, atol=1e-9)


def _pushed(problem: PathProblem, x: np.ndarray) -> np.ndarray:
    """``x`` (N, 3) mm with the node of a node-triangle pair out of the tangent at ``x`` (over its triangle, gap
    above d0 + skin) moved to half d0 from the triangle's plane."""
    assert problem.contact is not None
    law = problem.contact.law
    nodes = problem.active.nodes
    over = problem.active.split(law, x, 5.0)[0] & ~problem.active.split(law, x, law.d0_mm)[0]
    q = int(np.flatnonzero(over)[0])
    p, a, b, c = nodes.pairs[q]
    n = np.cross(x[b] - x[a], x[c] - x[a])
    n /= np.linalg.norm(n)
    gap = nodes.side[q] * float((x[p] - x[a]) @ n)
    y = x.copy()
    y[p] -= nodes.side[q] * (gap - 0.5 * law.d0_mm) * n
    return y


def test_widen_moves_the_pairs_with_energy_into_the_tangent() -> None:
    """``stage_at`` a state where a pair out of the tangent has energy moves it in: afterwards no pair out of
    the tangent has energy there, and the tangent at that state is the one of the whole set."""
    problem, x = _problem_at_free_state(2.0)
    assert problem.contact is not None
    law = problem.contact.law
    y = _pushed(problem, x)  # the terms were split at x
    sup = supports(problem.model, y, "free", axial_free=True)
    before = sum(t.pairs.shape[0] for t in _outside(problem))
    stage = problem.stage_at(sup, y)
    assert sum(t.pairs.shape[0] for t in _outside(problem)) < before  # some pairs moved in
    assert not problem.outside_live()
    for t in _outside(problem):
        assert not np.any(t.evaluate(y, 0)[0] != 0.0)
    whole = Assembler.build((*problem.structural, *problem.active.terms(law)), sup).system(y).tangent
    reduced = stage.assembler.system(y).tangent
    np.testing.assert_allclose(reduced.toarray(), whole.toarray(), rtol=0, atol=1e-9 * abs(whole).max())


def _outside(problem: PathProblem) -> list[NodeTriangleTerm | EdgeEdgeTerm]:
    """The problem's contact terms out of the tangent."""
    return [t for t in problem.terms() if isinstance(t, NodeTriangleTerm | EdgeEdgeTerm) and not t.in_tangent]


def _whole_set_in_tangent(self: ActiveSet, law: object, x: np.ndarray, skin_mm: float) -> tuple:
    return np.ones(self.nodes.size, dtype=bool), np.ones(self.edges.size, dtype=bool)


def test_path_on_the_reduced_pattern_is_the_path_on_the_whole_set(monkeypatch: pytest.MonkeyPatch) -> None:
    """IOS-4 n = 2 with contact to z = 0.5: the same Newton iterations per increment and the same force,
    twist and energy curves as with every active pair in the tangent pattern (the previous behaviour)."""
    m = build_model(Design.from_type("IOS-4", r0_mm=10.0, cells=2))
    stretch = m.design.stretch_mm(0.5, m.z0, "paper")
    opts = SolverOptions(steps=30, contact=True)
    widened = [0]
    widen = PathProblem.widen

    def counted(self: PathProblem) -> bool:
        moved = widen(self)
        widened[0] += int(moved)
        return moved

    monkeypatch.setattr(PathProblem, "widen", counted)
    reduced = simulate(m, stretch, opts)
    assert widened[0] > 0  # the path moved pairs into the tangent on the way
    monkeypatch.setattr(ActiveSet, "split", _whole_set_in_tangent)
    whole = simulate(m, stretch, opts)
    assert reduced.complete and whole.complete
    assert [i.iterations for i in reduced.increments] == [i.iterations for i in whole.increments]
    assert reduced.relax_iterations == whole.relax_iterations
    for attr in ("force_N", "twist_rad"):
        a = np.array([getattr(i, attr) for i in reduced.increments])
        b = np.array([getattr(i, attr) for i in whole.increments])
        np.testing.assert_allclose(a, b, rtol=1e-9, atol=1e-9)
    ea = np.array([i.energy.total_mJ for i in reduced.increments])
    eb = np.array([i.energy.total_mJ for i in whole.increments])
    np.testing.assert_allclose(ea, eb, rtol=1e-9, atol=1e-12)
    assert all(i.interpenetrations == 0 for i in reduced.increments[-1:])
