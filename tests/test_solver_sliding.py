"""The sliding-ribbon model: tie "ends", contact between ribbons, regularised Coulomb friction."""

from __future__ import annotations

import json

import numpy as np
import pytest

from fd_pairs import check_pair_derivatives
from origami_spring import Design
from origami_spring.cli import EXIT_BAD_INPUT, main
from origami_spring.errors import InvalidParameterError
from origami_spring.geometry.topology import topology
from origami_spring.solver.contact import PairSet
from origami_spring.solver.friction import FrictionTerm, dissipated_work_mJ, friction_term
from origami_spring.solver.model import build_model
from origami_spring.solver.options import SolverOptions
from origami_spring.solver.sliding import SLIDING_MAX_ITERATIONS
from origami_spring.solver.trace import PathProblem, simulate


@pytest.fixture(scope="module")
def design() -> Design:
    return Design.from_type("IOS-4", cells=2)


def test_ends_tie_joins_ribbons_only_on_the_end_polygons() -> None:
    d = Design.from_type("IOS-4", cells=3)
    top = topology(d)
    tied, ends = build_model(d, tie="vertices"), build_model(d, tie="ends")
    assert ends.n_nodes > tied.n_nodes
    last = top.faces_index.max()
    end = (top.faces_index == 0) | (top.faces_index == last)
    fn = ends.facet_nodes
    end_nodes = set(fn[end].ravel())
    for f in range(top.n_faces):
        for g in range(f + 1, top.n_faces):
            if top.faces_ribbon[f] == top.faces_ribbon[g]:
                continue
            # facets of different ribbons meet only at nodes of the glued end polygons
            assert set(fn[f]) & set(fn[g]) <= end_nodes, (f, g)
    assert len(end_nodes) < ends.n_nodes - top.n_faces  # most vertex nodes are on one ribbon only
    # the end polygons of the k ribbons are glued where the tied model shares their vertices
    first = np.flatnonzero(top.faces_index == 0)
    assert set(fn[first[0]]) & set(fn[first[1]])


def test_friction_options_are_validated(design: Design) -> None:
    with pytest.raises(InvalidParameterError, match="friction_mu"):
        SolverOptions(friction_mu=-0.1)
    with pytest.raises(InvalidParameterError, match="friction_mu"):
        SolverOptions(friction_mu=float("nan"))
    with pytest.raises(InvalidParameterError, match="friction_mu"):  # friction needs contact
        PathProblem(build_model(design), SolverOptions(friction_mu=0.3))
    assert PathProblem(build_model(design, tie="ends"), SolverOptions()).contact is not None


@pytest.mark.parametrize("slip", [0.004, 0.05])  # inside the stick regularisation and sliding
def test_friction_gradient_and_hessian_match_finite_differences(slip: float) -> None:
    rng = np.random.default_rng(11)
    m = 30
    x = rng.normal(size=(4 * m, 3))
    pairs = np.arange(4 * m).reshape(m, 4)
    lam = rng.dirichlet([1, 1, 1], size=m)
    weights = np.concatenate([np.ones((m, 1)), -lam], axis=1)
    normal = rng.normal(size=(m, 3))
    normal /= np.linalg.norm(normal, axis=1)[:, None]
    u = rng.normal(size=(m, 3))
    u -= np.einsum("pi,pi->p", u, normal)[:, None] * normal
    u *= (slip / np.linalg.norm(u, axis=1))[:, None]
    offset = np.einsum("pv,pvi->pi", weights, x[pairs]) - u
    term = FrictionTerm(pairs, weights, offset, normal, rng.uniform(0.5, 2.0, size=m), 0.4, 0.02)
    check_pair_derivatives(lambda y: term.evaluate(y, 2), x, pairs, 100.0, 0.02)
    e, _, h = term.evaluate(x, 2)
    assert np.all(e > 0)
    assert np.all(np.linalg.eigvalsh(h) > -1e-9 * np.abs(h).max())  # convex


def test_friction_term_has_no_pairs_without_contact_force(design: Design) -> None:
    from origami_spring.solver.contact import ContactLaw

    m = build_model(design, tie="ends")
    far = PairSet(np.array([0]), np.array([[m.facet_centre[-1], *m.facet_nodes[0, :3]]]), np.array([1.0]))
    term = friction_term(far, ContactLaw.for_model(m), m.x0, 0.3)
    assert term.pairs.shape == (0, 4)
    e, g, h = term.evaluate(m.x0, 2)
    assert e.shape == (0,) and g.shape == (0, 12) and h.shape == (0, 12, 12)


def _balance(design: Design, mu: float) -> tuple[float, float, np.ndarray]:
    m = build_model(design, tie="ends")
    opts = SolverOptions(steps=10, friction_mu=mu, contact=True, contact_law="penalty")
    r = simulate(m, 10.0, opts)
    assert r.complete
    inc = r.increments
    w = np.array([i.stretch_mm for i in inc])
    f = np.array([i.force_N for i in inc])
    other = np.array([i.energy.other_mJ for i in inc])
    stored = np.array([i.energy.total_mJ for i in inc]) - other
    assert inc[-1].energy.contact_mJ > 0.0  # the ribbons are in contact along the path
    return float(np.trapezoid(f, w)), float(stored[-1] - stored[0]), other


def test_energy_balance_of_the_sliding_model_with_contact_within_1_percent(design: Design) -> None:
    """Work of the end force = stored energy gained (node-triangle and edge-edge contact on, friction off)."""
    work, stored, other = _balance(design, 0.0)
    assert np.all(other == 0.0)
    assert work == pytest.approx(stored, rel=0.01)


def test_friction_dissipates_non_negative_work_that_closes_the_balance(design: Design) -> None:
    work, stored, other = _balance(design, 0.3)
    dissipated = dissipated_work_mJ(other)
    assert np.all(other[1:] >= 0.0) and dissipated[-1] > 0.0
    assert np.all(np.diff(dissipated) >= 0.0)
    assert work == pytest.approx(stored + dissipated[-1], rel=0.02)


def test_cli_tie_ends_with_friction_runs_and_bad_friction_is_refused(tmp_path, capsys) -> None:
    out = tmp_path / "path.csv"
    args = ["simulate", "IOS-4", "--cells", "2", "--stretch", "4", "--steps", "4", "--quiet"]
    summary = tmp_path / "path.json"
    assert main([*args, "--tie", "ends", "--friction", "0.3", "-o", str(out), "--summary", str(summary)]) == 0
    assert out.exists()
    # the sliding ribbons take the sliding study's Newton budget (IOS-8 did not relax with the default 30)
    assert json.loads(summary.read_text())["max_iterations"] == SLIDING_MAX_ITERATIONS
    assert main([*args, "-o", str(out), "--summary", str(summary)]) == 0
    assert json.loads(summary.read_text())["max_iterations"] == SolverOptions.max_iterations
    capsys.readouterr()
    for bad in (["--tie", "ends", "--friction", "-1"], ["--friction", "0.3"]):
        assert main([*args, *bad, "-o", str(tmp_path / "bad.csv")]) == EXIT_BAD_INPUT
        err = capsys.readouterr().err
        assert "--friction" in err and "Traceback" not in err


@pytest.fixture(scope="module")
def barrier_path(design: Design):
    """IOS-4 n = 2, tie ends, barrier contact (node-triangle and edge-edge), 10 mm in 10 increments."""
    m = build_model(design, tie="ends")
    return m, simulate(m, 10.0, SolverOptions(steps=10, contact=True, contact_law="barrier"))


@pytest.mark.parametrize("name", ["IOS-4", "IOS-6", "IOS-8"])  # k = 2, 3, 4 (IOS-8: the tilted w_1 copies)
def test_ends_start_is_opened_by_the_sheet_thickness_where_ribbons_cross(name: str) -> None:
    from origami_spring.geometry.pattern import flat_pattern
    from origami_spring.solver.model import layer_offset

    design = Design.from_type(name, cells=2)
    m = build_model(design, tie="ends")
    t = design.material.thickness_mm
    pat = flat_pattern(design)
    nv = int(m.facet_centre[0])
    disp = layer_offset(pat, m.facet_nodes, np.zeros((nv, 3)) + m.x0[:nv], t)
    moved = np.linalg.norm(disp, axis=1)
    # every vertex node on one ribbon moves by t; the glued end nodes stay
    copies = np.bincount(m.facet_nodes.ravel(), minlength=nv)  # facet incidences of each node
    assert np.allclose(moved[moved > 0], t)
    assert np.all(moved[copies > 2] == 0.0)
    # the start has no pair of ribbons through each other and every barrier pair a positive gap
    from origami_spring.solver.sliding import ribbon_interpenetrations
    from origami_spring.solver.trace import PathProblem

    assert ribbon_interpenetrations(m, m.x0)[0] == 0
    problem = PathProblem(m, SolverOptions(contact=True, contact_law="barrier"))
    problem.refresh(m.x0, m.x0, 1.0)
    energies = [t_.evaluate(m.x0, 0)[0] for t_ in problem.terms()[-2:]]
    assert all(np.all(np.isfinite(e)) for e in energies) and sum(e.size for e in energies) > 0


def test_barrier_contact_keeps_the_ribbons_apart_along_the_path(barrier_path) -> None:
    from origami_spring.solver.sliding import ribbon_interpenetrations

    m, r = barrier_path
    assert r.complete
    counts = [ribbon_interpenetrations(m, i.x)[0] for i in r.increments]
    assert counts == [0] * len(r.increments)
    assert r.increments[-1].energy.contact_mJ > 0.0  # the ribbons are in contact


def test_energy_balance_of_the_sliding_model_with_barrier_contact_within_1_percent(barrier_path) -> None:
    """Work of the end force = stored energy gained (barrier contact, node-triangle and edge-edge)."""
    _, r = barrier_path
    w = np.array([i.stretch_mm for i in r.increments])
    f = np.array([i.force_N for i in r.increments])
    stored = np.array([i.energy.total_mJ for i in r.increments])
    assert float(np.trapezoid(f, w)) == pytest.approx(stored[-1] - stored[0], rel=0.01)


def test_friction_with_barrier_contact_dissipates_non_negative_work(design: Design) -> None:
    m = build_model(design, tie="ends")
    r = simulate(m, 6.0, SolverOptions(steps=6, contact=True, contact_law="barrier", friction_mu=0.3))
    assert r.complete
    inc = r.increments
    other = np.array([i.energy.other_mJ for i in inc])
    dissipated = dissipated_work_mJ(other)
    assert np.all(other[1:] >= 0.0) and dissipated[-1] > 0.0
    w = np.array([i.stretch_mm for i in inc])
    f = np.array([i.force_N for i in inc])
    stored = np.array([i.energy.total_mJ for i in inc]) - other
    assert float(np.trapezoid(f, w)) >= stored[-1] - stored[0] - 1e-9  # work in >= energy stored


@pytest.mark.slow
def test_ios8_ends_relaxes_from_the_offset_start_without_crossings() -> None:
    """IOS-8 n = 2, tie ends, barrier contact: the start relaxes and the path goes on with no ribbon through
    another (with the bisector-only offset the start had 20 crossing pairs and the relaxation failed at
    rest-length ramp 0 after 100 iterations per try, residual 4.8 N)."""
    from origami_spring.solver.sliding import SLIDING_MAX_ITERATIONS, ribbon_interpenetrations

    m = build_model(Design.from_type("IOS-8", cells=2), tie="ends")
    assert ribbon_interpenetrations(m, m.x0)[0] == 0
    opts = SolverOptions(steps=4, contact=True, contact_law="barrier", max_iterations=SLIDING_MAX_ITERATIONS)
    r = simulate(m, 2.0, opts)
    assert r.outcome.value == "completed", r.message
    assert r.increments[-1].stretch_mm == pytest.approx(2.0)
    assert [ribbon_interpenetrations(m, i.x)[0] for i in r.increments] == [0] * len(r.increments)
    assert r.increments[-1].energy.contact_mJ > 0.0  # the ribbons are in contact


def test_a_solve_that_passed_through_a_pair_outside_the_active_set_is_recognised() -> None:
    """The barrier's converged states are checked for ribbons passed through pairs the active set did not
    hold (the refresh then covers the solve's motion and solves again): a middle facet strip of one ribbon
    moved axially through its neighbours is recognised when it moved more than half the set's margin, not
    when the margin covered the move (no outside pair could be reached), and never with the penalty law."""
    from origami_spring.solver.sliding import ribbon_interpenetrations

    d = Design.from_type("IOS-8", cells=2)
    m = build_model(d, tie="ends")
    top = topology(d)
    middle = (top.faces_ribbon == 0) & (top.faces_index > 0) & (top.faces_index < top.faces_index.max())
    x = m.x0.copy()
    x[np.unique(m.facet_nodes[middle]), 2] += 1.0  # mm
    assert ribbon_interpenetrations(m, x)[0] > ribbon_interpenetrations(m, m.x0)[0] == 0
    barrier = PathProblem(m, SolverOptions(contact=True, contact_law="barrier"))
    assert barrier.passed_through(m.x0, x, 0.5)
    assert not barrier.passed_through(m.x0, x, 2.5)  # 2 x 1 mm <= 2.5 mm: every reachable pair was held
    assert not barrier.passed_through(x, x, 0.5)  # no more crossings than at the reference
    assert not PathProblem(m, SolverOptions(contact=True, contact_law="penalty")).passed_through(m.x0, x, 0.5)
